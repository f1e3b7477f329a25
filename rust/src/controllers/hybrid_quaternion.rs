//! Hysteretic hybrid quaternion feedback (Mayhew, Sanfelice & Teel, "Quaternion-based hybrid
//! control for robust global attitude tracking", IEEE TAC 56(11), 2011):
//!
//! `τ = −k_p h q⃗_e − k_d ω_e + FF` ([`feed_forward`]),
//!
//! with the sign `h ∈ {+1, −1}` starting at `+1` and flipping only when `h q0,e < −δ` — the
//! same rule and state as the GSMC's hysteresis mode ([`sign`](super::sign)). It drives `q_e`
//! to whichever of `±1̄` is nearer (no unwinding) and, unlike a memoryless switch, it does not
//! chatter under measurement noise smaller than δ.

use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::quaternion_pd::QuaternionPd;
use super::sign::{Sign, SignMode};
use super::params::{Args, Kind, Param};
use super::{Command, ControlLaw, Controller, Desired, Diagnostics, Value};
use crate::error::ParamError;
use crate::inertia::Inertia;
use crate::lanes::field;
use crate::tracking::TrackingError;
use crate::precision::Cast;

/// The hybrid law: the PD feedback on `h q_e` with a hysteretic sign.
///
/// # Examples
/// ```
/// use geosmc::{controllers::HybridQuaternion, ControlLaw, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = HybridQuaternion::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let far = Vector4::new(-0.8, 0.6, 0.0, 0.0); // q0,e = −0.8 < −δ: flip to h = −1
/// let tau = c.command(&far, &Vector3::zeros(), &d).tau;
/// assert_eq!(c.h(), -1.0);
/// assert!(tau[0] > 0.0); // the short way, towards −1̄
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HybridQuaternion<T: SimdRealField + Copy> {
    pd: QuaternionPd<T>,
    sign: Sign<T>,
}

impl<T: RealField + Copy> HybridQuaternion<T> {
    /// The law with model `M̂`, `k_p`, `k_d` and the hysteresis width `δ` (`delta`).
    ///
    /// # Errors
    /// `k_p`, `k_d` as for the PD law; `delta` must lie in (0, 1).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::HybridQuaternion, Inertia};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert!(HybridQuaternion::new(m, 1.0, Matrix3::identity(), 0.1).is_ok());
    /// assert_eq!(HybridQuaternion::new(m, 1.0, Matrix3::identity(), 0.0).unwrap_err().param, "delta");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, k_p: T, k_d: Matrix3<T>, delta: T) -> Result<Self, ParamError> {
        Ok(Self {
            pd: QuaternionPd::new(inertia, k_p, k_d)?,
            sign: Sign::new(SignMode::Hysteresis, delta).map_err(|e| e.named("delta"))?,
        })
    }

}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i`.
impl<T: SimdRealField + Copy> HybridQuaternion<T> {
    /// `L` controllers side by side, lane `i` holding `lanes[i]` (the PD gains, `M̂`, δ and `h` per lane). `None`
    /// unless there is one per lane, all with one sign mode.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::HybridQuaternion;
    /// use geosmc::{ControlLaw, Inertia};
    /// use simba::simd::AutoF64x2;
    /// let c = HybridQuaternion::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity() * 6.0)?);
    /// assert!(HybridQuaternion::<AutoF64x2>::from_lanes(&[c, c]).is_some());
    /// assert!(HybridQuaternion::<AutoF64x2>::from_lanes(&[c]).is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[HybridQuaternion<T::Element>]) -> Option<Self>
    where
        T::Element: RealField + Copy,
    {
        Some(Self {
            pd: QuaternionPd::from_lanes(&field::<T, _, _>(lanes, |l| l.pd)?)?,
            sign: Sign::from_lanes(&field::<T, _, _>(lanes, |l| l.sign)?)?,
        })
    }

    /// The current sign `h`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::HybridQuaternion, ControlLaw, Inertia};
    /// assert_eq!(HybridQuaternion::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?).h(), 1.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn h(&self) -> T {
        self.sign.h()
    }

    /// The hysteresis width δ.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::HybridQuaternion, ControlLaw, Inertia};
    /// assert_eq!(HybridQuaternion::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?).delta(), 0.1);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn delta(&self) -> T {
        self.sign.delta()
    }
}

impl<T: SimdRealField + Copy> Controller<T> for HybridQuaternion<T> {
    /// Updates `h` from the measured `q0,e`, then `τ = −k_p h q⃗_e − k_d ω_e + FF`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let h = self.sign.update(e.q_e[0]);
        let tau = self.pd.feedback(&e, h) + feed_forward(&self.pd.inertia, omega, &e, &d.omega_d_dot);
        Command {
            tau,
            diagnostics: Some(Diagnostics { s: None, h: Some(h) }),
            error: Some(e),
        }
    }

    /// The current sign; the law has no sliding variable.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics {
            s: None,
            h: Some(self.sign.h()),
        }
    }

    fn reset(&mut self) {
        self.sign.reset();
    }
}

impl<T: RealField + Copy> ControlLaw<T> for HybridQuaternion<T> {
    const NAME: &'static str = "hybrid_quaternion";
    const LABEL: &'static str = "Hybrid quaternion (Mayhew, Sanfelice & Teel 2011)";
    const CLASS: &'static str = "HybridQuaternion";
    const SUMMARY: &'static str = "Hysteretic hybrid quaternion feedback (Mayhew, Sanfelice & \
        Teel, IEEE TAC 56(11), 2011): τ = −k_p h q⃗_e − k_d ω_e + FF, with h starting at +1 \
        and flipping when h q0,e < −delta (the GSMC's hysteresis rule). No unwinding, no \
        chattering under noise smaller than delta.";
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
        Param {
            name: "delta",
            kind: Kind::Real,
            default: "0.1",
            doc: "the hysteresis width δ, in (0, 1)",
        },
    ];

    fn from_params(inertia: Inertia<T>, args: &Args<'_, T>) -> Result<Self, ParamError> {
        let d = Self::table1(inertia);
        let (k_p, k_d) = (args.real("k_p")?, args.matrix3("k_d")?);
        let delta = args.real("delta")?.unwrap_or(d.sign.delta());
        Self::new(inertia, k_p.unwrap_or(d.pd.k_p()), k_d.unwrap_or(*d.pd.k_d()), delta)
    }

    /// The PD law's matched gains ([`matched`](super::matched)) and δ = 0.1, the GSMC's
    /// default hysteresis.
    fn table1(inertia: Inertia<T>) -> Self {
        Self {
            pd: QuaternionPd::table1(inertia),
            sign: Sign::paper().with_mode(SignMode::Hysteresis),
        }
    }

    fn inertia(&self) -> &Inertia<T> {
        self.pd.inertia()
    }

    fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        Self {
            pd: self.pd.with_inertia(inertia),
            sign: self.sign,
        }
    }

    type Lanes<W: SimdRealField<Element = T> + Copy> = HybridQuaternion<W>;

    fn lanes<W: SimdRealField<Element = T> + Copy>(lanes: &[Self]) -> Option<HybridQuaternion<W>> {
        HybridQuaternion::from_lanes(lanes)
    }

    fn visit_params(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
        self.pd.visit_params(visit);
        visit("delta", Value::Scalar(self.sign.delta()));
    }

    fn visit_state(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
        self.sign.visit_state(visit);
    }

    fn set_state(&mut self, name: &str, value: Value<T>) -> Result<(), ParamError> {
        self.sign.set_state(name, value)
    }
}

impl<T: RealField + Copy> Cast for HybridQuaternion<T> {
    type In<U: RealField + Copy> = HybridQuaternion<U>;

    fn cast<U: RealField + Copy>(&self) -> HybridQuaternion<U> {
        HybridQuaternion {
            pd: self.pd.cast(),
            sign: self.sign.cast(),
        }
    }
}
