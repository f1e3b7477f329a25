//! Hysteretic hybrid quaternion feedback (Mayhew, Sanfelice & Teel, "Quaternion-based hybrid
//! control for robust global attitude tracking", IEEE TAC 56(11), 2011):
//!
//! `τ = −k_p h q⃗_e − k_d ω_e + FF` ([`feed_forward`]),
//!
//! with the sign `h ∈ {+1, −1}` starting at `+1` and flipping only when `h q0,e < −δ` — the
//! same rule and state as the GSMC's hysteresis mode ([`sign`]). It drives `q_e`
//! to whichever of `±1̄` is nearer (no unwinding) and, unlike a memoryless switch, it does not
//! chatter under measurement noise smaller than δ.

use geosmc_derive::Law;
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::quaternion_pd::{self, QuaternionPd};
use super::sign::{self, SignMode};
use super::{Command, Controller, Desired, Diagnostics};
use crate::error::{ParamError, in_open_unit_interval, positive};
use crate::inertia::{Inertia, check_gain};
use crate::tracking::TrackingError;

/// The hybrid law: the PD feedback on `h q_e` with a hysteretic sign.
///
/// # Examples
/// ```
/// use geosmc::{controllers::HybridQuaternion, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = HybridQuaternion::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let far = Vector4::new(-0.8, 0.6, 0.0, 0.0); // q0,e = −0.8 < −δ: flip to h = −1
/// let tau = c.command(&far, &Vector3::zeros(), &d).tau;
/// assert_eq!(c.h(), -1.0);
/// assert!(tau[0] > 0.0); // the short way, towards −1̄
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "hybrid_quaternion",
    class = "HybridQuaternion",
    label = "Hybrid quaternion (Mayhew, Sanfelice & Teel 2011)",
    summary = "Hysteretic hybrid quaternion feedback (Mayhew, Sanfelice & \
        Teel, IEEE TAC 56(11), 2011): τ = −k_p h q⃗_e − k_d ω_e + FF, with h starting at +1 \
        and flipping when h q0,e < −delta (the GSMC's hysteresis rule). No unwinding, no \
        chattering under noise smaller than delta."
)]
pub struct HybridQuaternion<T: SimdRealField + Copy> {
    /// The controller's model `M̂`.
    #[law(model)]
    inertia: Inertia<T>,
    /// k_p > 0; default matched to Table 1's GSMC, 2λK = 0.6
    #[law(param, rule = positive)]
    k_p: T,
    /// k_d, symmetric positive definite (a scalar k is k·I3); default matched to Table 1's
    /// GSMC, K I3 + λ M̂
    #[law(param, rule = check_gain)]
    k_d: Matrix3<T>,
    /// the hysteresis width δ, in (0, 1)
    #[law(param, default = "0.1", rule = in_open_unit_interval)]
    delta: T,
    /// The current sign `h`, `±1`.
    #[law(state, rule = Self::check_h)]
    h: T,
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
        let pd = QuaternionPd::new(inertia, k_p, k_d)?;
        Ok(Self {
            inertia,
            k_p: pd.attitude_gain(),
            k_d: *pd.rate_gain(),
            delta: in_open_unit_interval(delta, "delta")?,
            h: T::one(),
        })
    }

    /// The PD law's matched gains ([`matched`](super::matched)) and δ = 0.1, the GSMC's
    /// default hysteresis.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::HybridQuaternion, Inertia};
    /// let c = HybridQuaternion::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert_eq!((c.delta(), c.h()), (0.1, 1.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        let pd = QuaternionPd::table1(inertia);
        Self {
            inertia,
            k_p: pd.attitude_gain(),
            k_d: *pd.rate_gain(),
            delta: nalgebra::convert(0.1),
            h: T::one(),
        }
    }

    /// `h` as a restored state: `±1`.
    fn check_h(&self, h: T, name: &'static str) -> Result<T, ParamError> {
        sign::check_h(SignMode::Hysteresis, h, name)
    }
}

impl<T: SimdRealField + Copy> Controller<T> for HybridQuaternion<T> {
    /// Updates `h` from the measured `q0,e`, then `τ = −k_p h q⃗_e − k_d ω_e + FF`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        self.h = sign::next(SignMode::Hysteresis, self.delta, self.h, e.q_e[0]);
        let tau = quaternion_pd::feedback(self.k_p, &self.k_d, &e, self.h)
            + feed_forward(&self.inertia, omega, &e, &d.omega_d_dot);
        Command {
            tau,
            diagnostics: Some(Diagnostics {
                s: None,
                h: Some(self.h),
            }),
            error: Some(e),
        }
    }

    /// The current sign; the law has no sliding variable.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics {
            s: None,
            h: Some(self.h),
        }
    }

    fn reset(&mut self) {
        self.h = T::one();
    }
}
