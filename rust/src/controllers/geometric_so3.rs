//! Geometric tracking on SO(3) (Lee, "Geometric tracking control of the attitude dynamics of a
//! rigid body on SO(3)", ACC 2011; Lee, Leok & McClamroch, CDC 2010):
//!
//! `e_R = ½ (R_dᵀ R − Rᵀ R_d)^∨`, `e_Ω = ω − Rᵀ R_d ω_d`,
//! `τ = −k_R e_R − k_Ω e_Ω + ω × M̂ω − M̂(ω^ Rᵀ R_d ω_d − Rᵀ R_d ω̇_d)`.
//!
//! With `R_dᵀ R = R(q_e)` this is `e_Ω = ω_e` and the last terms are exactly the shared
//! feed-forward ([`feed_forward`]). The attitude error lives on SO(3), so `q_e` and `−q_e` are
//! the same point: no unwinding. In exchange `e_R = 2 q0,e q⃗_e` vanishes at every 180° error
//! (`q0,e = 0`), an undesired equilibrium from which the law does not move the body.

use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::params::{Args, Kind, Param};
use super::{Command, ControlLaw, Controller, Desired, Diagnostics, Value, matched};
use crate::error::{ParamError, positive};
use crate::fixed::{add, mat_vec, neg, scale, sub, transpose};
use crate::lanes::{field, gather, gather_matrix};
use crate::inertia::{Inertia, check_gain};
use crate::so3::attitude_error_to_identity;
use crate::tracking::TrackingError;
use crate::precision::{Cast, round};

/// Lee's law with its model `M̂`, `k_R > 0` and `k_Ω` (3×3 SPD).
///
/// # Examples
/// ```
/// use geosmc::{controllers::GeometricSo3, ControlLaw, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = GeometricSo3::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// // A 180° error at rest: e_R = 0, e_Ω = 0, so no torque at all.
/// let tau = c.command(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(), &d).tau;
/// assert!(tau.norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeometricSo3<T: SimdRealField + Copy> {
    inertia: Inertia<T>,
    k_r: T,
    k_omega: Matrix3<T>,
}

impl<T: RealField + Copy> GeometricSo3<T> {
    /// The law with model `M̂`, `k_R` (`k_R`) and `k_Ω` (`k_Omega`).
    ///
    /// # Errors
    /// `k_R` not finite or not positive; `k_Omega` not finite, symmetric or positive definite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::GeometricSo3, Inertia};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(GeometricSo3::new(m, 1.0, -Matrix3::identity()).unwrap_err().param, "k_Omega");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, k_r: T, k_omega: Matrix3<T>) -> Result<Self, ParamError> {
        Ok(Self {
            inertia,
            k_r: positive(k_r, "k_R")?,
            k_omega: check_gain(&k_omega, "k_Omega")?,
        })
    }

}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i`.
impl<T: SimdRealField + Copy> GeometricSo3<T> {
    /// `L` controllers side by side, lane `i` holding `lanes[i]` (`M̂`, `k_R`, `k_Ω` per lane). `None`
    /// unless there is one per lane.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::GeometricSo3;
    /// use geosmc::{ControlLaw, Inertia};
    /// use simba::simd::AutoF64x2;
    /// let c = GeometricSo3::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity() * 6.0)?);
    /// assert!(GeometricSo3::<AutoF64x2>::from_lanes(&[c, c]).is_some());
    /// assert!(GeometricSo3::<AutoF64x2>::from_lanes(&[c]).is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[GeometricSo3<T::Element>]) -> Option<Self>
    where
        T::Element: RealField + Copy,
    {
        Some(Self {
            inertia: Inertia::from_lanes(&field::<T, _, _>(lanes, |l| l.inertia)?)?,
            k_r: gather(|i| lanes[i].k_r),
            k_omega: gather_matrix(|i| lanes[i].k_omega),
        })
    }

    /// `k_R`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::GeometricSo3, ControlLaw, Inertia};
    /// let c = GeometricSo3::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert!((c.k_r() - 0.3).abs() < 1e-15); // λ K, matched to Table 1's GSMC
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn k_r(&self) -> T {
        self.k_r
    }

    /// `k_Ω`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::GeometricSo3, ControlLaw, Inertia};
    /// use nalgebra::Matrix3;
    /// let c = GeometricSo3::<f64>::table1(Inertia::new(Matrix3::identity() * 10.0)?);
    /// assert_eq!(*c.k_omega(), Matrix3::identity() * 4.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn k_omega(&self) -> &Matrix3<T> {
        &self.k_omega
    }
}

impl<T: SimdRealField + Copy> Controller<T> for GeometricSo3<T> {
    /// `τ = −k_R e_R − k_Ω e_Ω + FF`, with `e_R` of `R_dᵀ R = R(q_e) = (R_eᵀ)ᵀ`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let e_r = attitude_error_to_identity(&transpose(&e.rt));
        // −k_R e_R − K_Ω e_Ω + FF
        let feedback = sub(&scale(&neg(&e_r), self.k_r), &mat_vec(&self.k_omega, &e.omega_e));
        let tau = add(&feedback, &feed_forward(&self.inertia, omega, &e, &d.omega_d_dot));
        Command {
            tau,
            diagnostics: Some(Diagnostics::default()),
            error: Some(e),
        }
    }

    /// The law has neither a sliding variable nor a sign.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics::default()
    }

    /// No internal state.
    fn reset(&mut self) {}
}

impl<T: RealField + Copy> ControlLaw<T> for GeometricSo3<T> {
    const NAME: &'static str = "geometric_so3";
    const LABEL: &'static str = "Geometric SO(3) (Lee 2011)";
    const CLASS: &'static str = "GeometricSO3";
    const SUMMARY: &'static str = "Geometric tracking on SO(3) (Lee, ACC 2011): \
        e_R = ½(R_dᵀR − RᵀR_d)^∨, e_Ω = ω − RᵀR_d ω_d, \
        τ = −k_R e_R − k_Ω e_Ω + ω × M̂ω − M̂(ω^ RᵀR_d ω_d − RᵀR_d ω̇_d). No unwinding, but an \
        undesired equilibrium at every 180° error (e_R = 0 there).";
    const PARAMS: &'static [Param] = &[
        Param {
            name: "k_R",
            kind: Kind::Real,
            default: "None",
            doc: "k_R > 0; default matched to Table 1's GSMC, λK = 0.3",
        },
        Param {
            name: "k_Omega",
            kind: Kind::Gain3,
            default: "None",
            doc: "k_Ω, symmetric positive definite (a scalar k is k·I3); default matched to \
                  Table 1's GSMC, K I3 + λ M̂",
        },
    ];

    fn from_params(inertia: Inertia<T>, args: &Args<'_, T>) -> Result<Self, ParamError> {
        let d = Self::table1(inertia);
        let (k_r, k_omega) = (args.real("k_R")?, args.matrix3("k_Omega")?);
        Self::new(inertia, k_r.unwrap_or(d.k_r), k_omega.unwrap_or(d.k_omega))
    }

    /// Matched to Table 1's GSMC ([`matched`]): `k_R = λK = 0.3`, `k_Ω = K I3 + λ M̂`.
    fn table1(inertia: Inertia<T>) -> Self {
        Self {
            k_r: matched::attitude_gain(1.0),
            k_omega: matched::rate_gain(&inertia),
            inertia,
        }
    }

    fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        Self { inertia, ..*self }
    }

    type Lanes<W: SimdRealField<Element = T> + Copy> = GeometricSo3<W>;

    fn lanes<W: SimdRealField<Element = T> + Copy>(lanes: &[Self]) -> Option<GeometricSo3<W>> {
        GeometricSo3::from_lanes(lanes)
    }

    fn visit_params(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
        visit("k_R", Value::Scalar(self.k_r));
        visit("k_Omega", Value::Matrix3(self.k_omega));
    }
}

impl<T: RealField + Copy> Cast for GeometricSo3<T> {
    type In<U: RealField + Copy> = GeometricSo3<U>;

    fn cast<U: RealField + Copy>(&self) -> GeometricSo3<U> {
        GeometricSo3 {
            inertia: self.inertia.cast(),
            k_r: round(self.k_r),
            k_omega: self.k_omega.map(round),
        }
    }
}
