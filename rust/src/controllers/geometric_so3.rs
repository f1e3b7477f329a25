//! Geometric tracking on SO(3) (Lee, "Geometric tracking control of the attitude dynamics of a
//! rigid body on SO(3)", ACC 2011; Lee, Leok & McClamroch, CDC 2010):
//!
//! `e_R = ½ (R_dᵀ R − Rᵀ R_d)^∨`, `e_Ω = ω − Rᵀ R_d ω_d`,
//! `τ = −k_R e_R − k_Ω e_Ω + ω × M̂ω − M̂(ω^ Rᵀ R_d ω_d − Rᵀ R_d ω̇_d)`.
//!
//! With `R_dᵀ R = R(q_e)` this is `e_Ω = ω_e` and the last terms are exactly the shared
//! feed-forward: the [`Feedback`] law on the error `e_R`. The attitude error lives on SO(3),
//! so `q_e` and `−q_e` are the same point: no unwinding. In exchange `e_R = 2 q0,e q⃗_e` vanishes at every 180° error
//! (`q0,e = 0`), an undesired equilibrium from which the law does not move the body.

use nalgebra::{SimdRealField, Vector3};

use super::feedback::{AttitudeError, Feedback};
use crate::fixed::transpose;
use crate::so3::attitude_error_to_identity;
use crate::tracking::TrackingError;

/// Lee's law with its model `M̂`, `k_R > 0` and `k_Ω` (3×3 SPD).
///
/// # Examples
/// ```
/// use geosmc::{controllers::GeometricSo3, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = GeometricSo3::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// // A 180° error at rest: e_R = 0, e_Ω = 0, so no torque at all.
/// let tau = c.command(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(), &d).tau;
/// assert!(tau.norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub type GeometricSo3<T> = Feedback<T, So3>;

/// The attitude error `e_R = ½(R_dᵀ R − Rᵀ R_d)^∨` on SO(3) (Lee's law), with
/// `R_dᵀ R = R(q_e)`.
///
/// # Examples
/// ```
/// use geosmc::controllers::feedback::AttitudeError;
/// use geosmc::controllers::geometric_so3::So3;
/// use geosmc::TrackingError;
/// use nalgebra::{Vector3, Vector4};
/// let one = Vector4::new(1.0, 0.0, 0.0, 0.0);
/// let e = TrackingError::new(&Vector4::new(0.8, 0.6, 0.0, 0.0), &Vector3::zeros(), &one, &Vector3::zeros());
/// assert!((So3::error(&e) - Vector3::new(0.96, 0.0, 0.0)).norm() < 1e-15); // 2 q0,e q⃗_e
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct So3;

impl AttitudeError for So3 {
    const NAME: &'static str = "geometric_so3";
    const CLASS: &'static str = "GeometricSO3";
    const LABEL: &'static str = "Geometric SO(3) (Lee 2011)";
    const SUMMARY: &'static str = "Geometric tracking on SO(3) (Lee, ACC 2011): \
        e_R = ½(R_dᵀR − RᵀR_d)^∨, e_Ω = ω − RᵀR_d ω_d, \
        τ = −k_R e_R − k_Ω e_Ω + ω × M̂ω − M̂(ω^ RᵀR_d ω_d − RᵀR_d ω̇_d). No unwinding, but an \
        undesired equilibrium at every 180° error (e_R = 0 there).";
    const ATTITUDE_GAIN: &'static str = "k_R";
    const ATTITUDE_GAIN_DOC: &'static str = "k_R > 0; default matched to Table 1's GSMC, λK = 0.3";
    const RATE_GAIN: &'static str = "k_Omega";
    const RATE_GAIN_DOC: &'static str = "k_Ω, symmetric positive definite (a scalar k is k·I3); \
        default matched to Table 1's GSMC, K I3 + λ M̂";
    const MATCHED: f64 = 1.0;

    /// `e_R` of `R_dᵀ R = R(q_e) = (R_eᵀ)ᵀ`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn error<T: SimdRealField + Copy>(e: &TrackingError<T>) -> Vector3<T> {
        attitude_error_to_identity(&transpose(&e.rt))
    }
}
