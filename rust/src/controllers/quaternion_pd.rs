//! Quaternion PD with the exact tracking feed-forward (Wen & Kreutz-Delgado, "The attitude
//! control problem", IEEE TAC 36(10), 1991):
//!
//! `τ = −k_p q⃗_e − k_d ω_e + FF` ([`feed_forward`]).
//!
//! With `M̂ = M` the error dynamics are `M ω̇_e = −k_p q⃗_e − k_d ω_e`, and
//! `V = k_p ‖q_e − 1̄‖² + ½ ω_eᵀ M ω_e` has `V̇ = −ω_eᵀ k_d ω_e`: the law drives `q_e` to `+1̄`
//! from every start except `q_e = −1̄` exactly. From `q0,e < 0` it therefore turns the long
//! way round (unwinding), like the GSMC's paper law.

use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::params::{Args, Kind, Param};
use super::{Command, ControlLaw, Controller, Desired, Diagnostics, Value, matched};
use crate::error::{ParamError, positive};
use crate::fixed::mat_vec;
use crate::lanes::{field, gather, gather_matrix};
use crate::inertia::{Inertia, check_gain};
use crate::s3::vec_part;
use crate::tracking::TrackingError;
use crate::precision::{Cast, round};

/// The quaternion PD law with its model `M̂`, `k_p > 0` and `k_d` (3×3 SPD).
///
/// # Examples
/// ```
/// use geosmc::{controllers::QuaternionPd, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let mut pd = QuaternionPd::new(m, 1.0, Matrix3::identity() * 2.0)?;
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let tau = pd.command(&Vector4::new(0.8, 0.6, 0.0, 0.0), &Vector3::zeros(), &d).tau;
/// assert!((tau - Vector3::new(-0.6, 0.0, 0.0)).norm() < 1e-15); // −k_p q⃗_e
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuaternionPd<T: SimdRealField + Copy> {
    /// `M̂` (read by the hybrid law, which wraps this one).
    pub(super) inertia: Inertia<T>,
    k_p: T,
    k_d: Matrix3<T>,
}

impl<T: RealField + Copy> QuaternionPd<T> {
    /// The law with model `M̂`, `k_p` and `k_d`.
    ///
    /// # Errors
    /// `k_p` not finite or not positive; `k_d` not finite, symmetric or positive definite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::QuaternionPd, Inertia};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(QuaternionPd::new(m, 0.0, Matrix3::identity()).unwrap_err().param, "k_p");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, k_p: T, k_d: Matrix3<T>) -> Result<Self, ParamError> {
        Ok(Self {
            inertia,
            k_p: positive(k_p, "k_p")?,
            k_d: check_gain(&k_d, "k_d")?,
        })
    }

}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i`.
impl<T: SimdRealField + Copy> QuaternionPd<T> {
    /// `L` controllers side by side, lane `i` holding `lanes[i]` (`M̂`, `k_p`, `K_d` per lane). `None`
    /// unless there is one per lane.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::QuaternionPd;
    /// use geosmc::{ControlLaw, Inertia};
    /// use simba::simd::AutoF64x2;
    /// let c = QuaternionPd::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity() * 6.0)?);
    /// assert!(QuaternionPd::<AutoF64x2>::from_lanes(&[c, c]).is_some());
    /// assert!(QuaternionPd::<AutoF64x2>::from_lanes(&[c]).is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[QuaternionPd<T::Element>]) -> Option<Self>
    where
        T::Element: RealField + Copy,
    {
        Some(Self {
            inertia: Inertia::from_lanes(&field::<T, _, _>(lanes, |l| l.inertia)?)?,
            k_p: gather(|i| lanes[i].k_p),
            k_d: gather_matrix(|i| lanes[i].k_d),
        })
    }

    /// `k_p`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::QuaternionPd, ControlLaw, Inertia};
    /// let pd = QuaternionPd::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert!((pd.k_p() - 0.6).abs() < 1e-15); // 2 λ K, matched to Table 1's GSMC
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn k_p(&self) -> T {
        self.k_p
    }

    /// `k_d`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::QuaternionPd, ControlLaw, Inertia};
    /// use nalgebra::Matrix3;
    /// let pd = QuaternionPd::<f64>::table1(Inertia::new(Matrix3::identity() * 10.0)?);
    /// assert_eq!(*pd.k_d(), Matrix3::identity() * 4.0); // K + λ M̂
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn k_d(&self) -> &Matrix3<T> {
        &self.k_d
    }

    /// The feedback `−k_p h q⃗_e − k_d ω_e` for the sign `h` (the hybrid law shares it).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub(crate) fn feedback(&self, e: &TrackingError<T>, h: T) -> Vector3<T> {
        -vec_part(&e.q_e) * (self.k_p * h) - mat_vec(&self.k_d, &e.omega_e)
    }
}

impl<T: SimdRealField + Copy> Controller<T> for QuaternionPd<T> {
    /// `τ = −k_p q⃗_e − k_d ω_e + FF`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let tau = self.feedback(&e, T::one()) + feed_forward(&self.inertia, omega, &e, &d.omega_d_dot);
        Command {
            tau,
            diagnostics: Some(Diagnostics::default()),
            error: Some(e),
        }
    }

    /// The PD law has neither a sliding variable nor a sign.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics::default()
    }

    /// No internal state.
    fn reset(&mut self) {}
}

impl<T: RealField + Copy> ControlLaw<T> for QuaternionPd<T> {
    const NAME: &'static str = "quaternion_pd";
    const LABEL: &'static str = "Quaternion PD (Wen & Kreutz-Delgado 1991)";
    const CLASS: &'static str = "QuaternionPD";
    const SUMMARY: &'static str = "Quaternion PD with the exact tracking feed-forward (Wen & \
        Kreutz-Delgado, IEEE TAC 36(10), 1991): τ = −k_p q⃗_e − k_d ω_e + FF, \
        FF = ω × M̂ω − M̂(ω × v) + M̂ R_eᵀ ω̇_d. It always drives q_e to +1̄, so it unwinds.";
    const PARAMS: &'static [Param] = &[
        Param {
            name: "k_p",
            kind: Kind::Real,
            default: "None",
            doc: "k_p > 0; default matched to Table 1's GSMC, 2λK = 0.6",
        },
        Param {
            name: "k_d",
            kind: Kind::Gain3,
            default: "None",
            doc: "k_d, symmetric positive definite (a scalar k is k·I3); default matched to \
                  Table 1's GSMC, K I3 + λ M̂",
        },
    ];

    fn from_params(inertia: Inertia<T>, args: &Args<'_, T>) -> Result<Self, ParamError> {
        let d = Self::table1(inertia);
        let (k_p, k_d) = (args.real("k_p")?, args.matrix3("k_d")?);
        Self::new(inertia, k_p.unwrap_or(d.k_p), k_d.unwrap_or(d.k_d))
    }

    /// Matched to Table 1's GSMC ([`matched`]): `k_p = 2λK = 0.6`, `k_d = K I3 + λ M̂`.
    fn table1(inertia: Inertia<T>) -> Self {
        Self {
            k_p: matched::attitude_gain(2.0),
            k_d: matched::rate_gain(&inertia),
            inertia,
        }
    }

    fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        Self { inertia, ..*self }
    }

    type Lanes<W: SimdRealField<Element = T> + Copy> = QuaternionPd<W>;

    fn lanes<W: SimdRealField<Element = T> + Copy>(lanes: &[Self]) -> Option<QuaternionPd<W>> {
        QuaternionPd::from_lanes(lanes)
    }

    fn visit_params(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
        visit("k_p", Value::Scalar(self.k_p));
        visit("k_d", Value::Matrix3(self.k_d));
    }
}

impl<T: RealField + Copy> Cast for QuaternionPd<T> {
    type In<U: RealField + Copy> = QuaternionPd<U>;

    fn cast<U: RealField + Copy>(&self) -> QuaternionPd<U> {
        QuaternionPd {
            inertia: self.inertia.cast(),
            k_p: round(self.k_p),
            k_d: self.k_d.map(round),
        }
    }
}
