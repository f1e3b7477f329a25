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

use geosmc_derive::Law;
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::{Command, Controller, Desired, Diagnostics, matched};
use crate::error::{ParamError, positive};
use crate::fixed::{add, mat_vec, neg, scale, sub, transpose};
use crate::inertia::{Inertia, check_gain};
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
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "geometric_so3",
    class = "GeometricSO3",
    label = "Geometric SO(3) (Lee 2011)",
    summary = "Geometric tracking on SO(3) (Lee, ACC 2011): \
        e_R = ½(R_dᵀR − RᵀR_d)^∨, e_Ω = ω − RᵀR_d ω_d, \
        τ = −k_R e_R − k_Ω e_Ω + ω × M̂ω − M̂(ω^ RᵀR_d ω_d − RᵀR_d ω̇_d). No unwinding, but an \
        undesired equilibrium at every 180° error (e_R = 0 there)."
)]
pub struct GeometricSo3<T: SimdRealField + Copy> {
    /// The controller's model `M̂`.
    #[law(model)]
    inertia: Inertia<T>,
    /// k_R > 0; default matched to Table 1's GSMC, λK = 0.3
    #[law(param = "k_R", rule = positive)]
    k_r: T,
    /// k_Ω, symmetric positive definite (a scalar k is k·I3); default matched to Table 1's
    /// GSMC, K I3 + λ M̂
    #[law(param = "k_Omega", rule = check_gain)]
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
            k_omega: check_gain(k_omega, "k_Omega")?,
        })
    }

    /// Matched to Table 1's GSMC ([`matched`]): `k_R = λK = 0.3`, `k_Ω = K I3 + λ M̂`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::GeometricSo3, Inertia};
    /// use nalgebra::Matrix3;
    /// let c = GeometricSo3::<f64>::table1(Inertia::new(Matrix3::identity() * 10.0)?);
    /// assert!((c.k_r() - 0.3).abs() < 1e-15); // λ K
    /// assert_eq!(*c.k_omega(), Matrix3::identity() * 4.0); // K + λ M̂
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            k_r: matched::attitude_gain(1.0),
            k_omega: matched::rate_gain(&inertia),
            inertia,
        }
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
