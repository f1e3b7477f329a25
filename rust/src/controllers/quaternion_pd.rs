//! Quaternion PD with the exact tracking feed-forward (Wen & Kreutz-Delgado, "The attitude
//! control problem", IEEE TAC 36(10), 1991):
//!
//! `τ = −k_p q⃗_e − k_d ω_e + FF` ([`feed_forward`]).
//!
//! With `M̂ = M` the error dynamics are `M ω̇_e = −k_p q⃗_e − k_d ω_e`, and
//! `V = k_p ‖q_e − 1̄‖² + ½ ω_eᵀ M ω_e` has `V̇ = −ω_eᵀ k_d ω_e`: the law drives `q_e` to `+1̄`
//! from every start except `q_e = −1̄` exactly. From `q0,e < 0` it therefore turns the long
//! way round (unwinding), like the GSMC's paper law.

use geosmc_derive::Law;
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::{Command, Controller, Desired, Diagnostics, matched};
use crate::error::{ParamError, positive};
use crate::fixed::mat_vec;
use crate::inertia::{Inertia, check_gain};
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
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "quaternion_pd",
    class = "QuaternionPD",
    label = "Quaternion PD (Wen & Kreutz-Delgado 1991)",
    summary = "Quaternion PD with the exact tracking feed-forward (Wen & Kreutz-Delgado, \
               IEEE TAC 36(10), 1991): τ = −k_p q⃗_e − k_d ω_e + FF, \
               FF = ω × M̂ω − M̂(ω × v) + M̂ R_eᵀ ω̇_d. It always drives q_e to +1̄, so it unwinds."
)]
pub struct QuaternionPd<T: SimdRealField + Copy> {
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
            k_d: check_gain(k_d, "k_d")?,
        })
    }

    /// Matched to Table 1's GSMC ([`matched`]): `k_p = 2λK = 0.6`, `k_d = K I3 + λ M̂`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::QuaternionPd, Inertia};
    /// use nalgebra::Matrix3;
    /// let pd = QuaternionPd::<f64>::table1(Inertia::new(Matrix3::identity() * 10.0)?);
    /// assert!((pd.k_p() - 0.6).abs() < 1e-15); // 2 λ K
    /// assert_eq!(*pd.k_d(), Matrix3::identity() * 4.0); // K + λ M̂
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            k_p: matched::attitude_gain(2.0),
            k_d: matched::rate_gain(&inertia),
            inertia,
        }
    }
}

/// The PD feedback `−k_p h q⃗_e − k_d ω_e` for the sign `h` (the hybrid law shares it).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub(crate) fn feedback<T: SimdRealField + Copy>(
    k_p: T,
    k_d: &Matrix3<T>,
    e: &TrackingError<T>,
    h: T,
) -> Vector3<T> {
    -vec_part(&e.q_e) * (k_p * h) - mat_vec(k_d, &e.omega_e)
}

impl<T: SimdRealField + Copy> Controller<T> for QuaternionPd<T> {
    /// `τ = −k_p q⃗_e − k_d ω_e + FF`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let tau = feedback(self.k_p, &self.k_d, &e, T::one())
            + feed_forward(&self.inertia, omega, &e, &d.omega_d_dot);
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
