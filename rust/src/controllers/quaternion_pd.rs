//! Quaternion PD with the exact tracking feed-forward (Wen & Kreutz-Delgado, "The attitude
//! control problem", IEEE TAC 36(10), 1991):
//!
//! `τ = −k_p q⃗_e − k_d ω_e + FF` (the [`Feedback`] law on the error `q⃗_e`).
//!
//! With `M̂ = M` the error dynamics are `M ω̇_e = −k_p q⃗_e − k_d ω_e`, and
//! `V = k_p ‖q_e − 1̄‖² + ½ ω_eᵀ M ω_e` has `V̇ = −ω_eᵀ k_d ω_e`: the law drives `q_e` to `+1̄`
//! from every start except `q_e = −1̄` exactly. From `q0,e < 0` it therefore turns the long
//! way round (unwinding), like the GSMC's paper law.

use nalgebra::{Matrix3, SimdRealField, Vector3};

use super::feedback::{AttitudeError, Feedback};
use crate::fixed::mat_vec;
use crate::s3::vec_part;
use crate::tracking::TrackingError;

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
pub type QuaternionPd<T> = Feedback<T, Quaternion>;

/// The attitude error `q⃗_e` (the quaternion PD law).
///
/// # Examples
/// ```
/// use geosmc::controllers::feedback::AttitudeError;
/// use geosmc::controllers::quaternion_pd::Quaternion;
/// use geosmc::TrackingError;
/// use nalgebra::{Vector3, Vector4};
/// let one = Vector4::new(1.0, 0.0, 0.0, 0.0);
/// let e = TrackingError::new(&Vector4::new(0.8, 0.6, 0.0, 0.0), &Vector3::zeros(), &one, &Vector3::zeros());
/// assert_eq!(Quaternion::error(&e), Vector3::new(0.6, 0.0, 0.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quaternion;

impl AttitudeError for Quaternion {
    const NAME: &'static str = "quaternion_pd";
    const CLASS: &'static str = "QuaternionPD";
    const LABEL: &'static str = "Quaternion PD (Wen & Kreutz-Delgado 1991)";
    const SUMMARY: &'static str = "Quaternion PD with the exact tracking feed-forward (Wen & \
        Kreutz-Delgado, IEEE TAC 36(10), 1991): τ = −k_p q⃗_e − k_d ω_e + FF, \
        FF = ω × M̂ω − M̂(ω × v) + M̂ R_eᵀ ω̇_d. It always drives q_e to +1̄, so it unwinds.";
    const ATTITUDE_GAIN: &'static str = "k_p";
    const ATTITUDE_GAIN_DOC: &'static str = "k_p > 0; default matched to Table 1's GSMC, 2λK = 0.6";
    const RATE_GAIN: &'static str = "k_d";
    const RATE_GAIN_DOC: &'static str = "k_d, symmetric positive definite (a scalar k is k·I3); \
        default matched to Table 1's GSMC, K I3 + λ M̂";
    const MATCHED: f64 = 2.0;

    /// `q⃗_e`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn error<T: SimdRealField + Copy>(e: &TrackingError<T>) -> Vector3<T> {
        vec_part(&e.q_e)
    }
}

/// The PD feedback `−k_p h q⃗_e − k_d ω_e` for the sign `h` (the hybrid law's).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub(crate) fn feedback<T: SimdRealField + Copy>(
    k_p: T,
    k_d: &Matrix3<T>,
    e: &TrackingError<T>,
    h: T,
) -> Vector3<T> {
    -vec_part(&e.q_e) * (k_p * h) - mat_vec(k_d, &e.omega_e)
}
