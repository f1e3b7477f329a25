//! The Euclidean sliding-mode baseline of §5 (eq:s0) — a RECONSTRUCTION.
//!
//! The paper compares against "controller (37)" of Espindola & Tang's earlier four-DOF
//! Lagrangian paper, whose text is not available here. This is the Slotine–Li form that
//! matches eq:s0 (`docs/decisions.md`):
//! `q̇_r = q̇_d − Λ(q − q_d)`, `s0 = q̇ − q̇_r`,
//! `τ̄ = D(q) q̈_r + C(q, q̇) q̇_r − K_s s0`, `τ = 2 Jᵀ(q) τ̄`,
//! with `q̇_d = ½ J(q_d) ω_d` and `q̈_d = ½ J(q̇_d) ω_d + ½ J(q_d) ω̇_d`.
//!
//! The API spells `Λ` as `lam`, like the GSMC's `λ`: it is the matrix form of the same gain
//! (a scalar `lam` means `lam I4`).

use geosmc_derive::Law;
use nalgebra::{Matrix4, RealField, SimdRealField, Vector3, Vector4, convert};

use super::{Command, Controller, Desired, Diagnostics};
use crate::error::ParamError;
use crate::fixed::{add, mat_vec, scale, sub};
use crate::inertia::{Inertia, check_gain};
use crate::lagrange::{Lagrangian, tau_from_bar};
use crate::s3::jmap;

/// The Euclidean sliding-mode controller (reconstruction) with its model (`M̂`, `m0`), `Λ`
/// and `K_s`.
///
/// # Examples
/// ```
/// use geosmc::{Controller, Desired, EuclideanSmc, Inertia, Lagrangian};
/// use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
/// let model = Lagrangian::new(Inertia::new(Matrix3::identity() * 6.0)?, 6.0)?;
/// let mut c = EuclideanSmc::new(model, Matrix4::identity() * 0.1, Matrix4::identity() * 3.0)?;
/// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
/// let d = Desired::new(q, Vector3::zeros(), Vector3::zeros(), 0.0);
/// assert_eq!(c.command(&q, &Vector3::zeros(), &d).tau, Vector3::zeros());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "euclidean_smc",
    class = "EuclideanSMC",
    label = "Euclidean SMC (eq:s0, reconstruction)",
    summary = "The Euclidean sliding-mode baseline, a RECONSTRUCTION of \
        \"controller (37)\" of Espindola & Tang's four-DOF paper (not available): \
        s0 = q̇ − q̇_d + Λ(q − q_d) (eq:s0), τ̄ = D q̈_r + C q̇_r − K_s s0, τ = 2 Jᵀ(q) τ̄."
)]
pub struct EuclideanSmc<T: SimdRealField + Copy> {
    /// the model's m0, in [λmin(M̂), λmax(M̂)] (lem2); default Table 1's 6, clamped into the
    /// range
    #[law(model, param = "m0")]
    model: Lagrangian<T>,
    /// Λ, symmetric positive definite (a scalar k is k·I4); default Table 1's 0.1·I4
    #[law(param = "lam", rule = check_gain)]
    lambda: Matrix4<T>,
    /// K_s, symmetric positive definite (a scalar k is k·I4); default Table 1's 3·I4
    #[law(param, rule = check_gain)]
    k_s: Matrix4<T>,
}

#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn rates<T: SimdRealField + Copy>(
    q: &Vector4<T>,
    omega: &Vector3<T>,
    d: &Desired<T>,
) -> (Vector4<T>, Vector4<T>, Vector4<T>) {
    let half: T = convert(0.5);
    // `fixed`'s element-wise operators (its module doc says why).
    let qdot = scale(&mat_vec(&jmap(q), omega), half);
    let qdot_d = scale(&mat_vec(&jmap(&d.q_d), &d.omega_d), half);
    // (J(q̇_d) ω_d + J(q_d) ω̇_d) / 2
    let qddot_d = scale(
        &add(&mat_vec(&jmap(&qdot_d), &d.omega_d), &mat_vec(&jmap(&d.q_d), &d.omega_d_dot)),
        half,
    );
    (qdot, qdot_d, qddot_d)
}

impl<T: RealField + Copy> EuclideanSmc<T> {
    /// The baseline; `Λ` (`lam`) and `K_s` (`k_s`) must be symmetric positive definite (then
    /// symmetrized).
    ///
    /// # Errors
    /// `lam` or `k_s` not finite, not symmetric or not positive definite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{EuclideanSmc, Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Matrix4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::identity() * 6.0)?, 6.0)?;
    /// let e = EuclideanSmc::new(model, Matrix4::identity() * 1e308 * 10.0, Matrix4::identity()).unwrap_err();
    /// assert_eq!(e.param, "lam");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(
        model: Lagrangian<T>,
        lambda: Matrix4<T>,
        k_s: Matrix4<T>,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            model,
            lambda: check_gain(lambda, "lam")?,
            k_s: check_gain(k_s, "k_s")?,
        })
    }

    /// Table 1: `m0 = 6` (clamped into `[λmin(M̂), λmax(M̂)]`), `Λ = 0.1 I4`, `K_s = 3 I4`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{EuclideanSmc, Inertia};
    /// use nalgebra::Matrix4;
    /// let c = EuclideanSmc::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity() * 6.0)?);
    /// assert_eq!((c.model().m0(), *c.lambda()), (6.0, Matrix4::identity() * 0.1));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            model: Lagrangian::clamped(inertia, convert(6.0)),
            lambda: Matrix4::identity() * convert::<f64, T>(0.1),
            k_s: Matrix4::identity() * convert::<f64, T>(3.0),
        }
    }
}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i`.
impl<T: SimdRealField + Copy> EuclideanSmc<T> {
    /// eq:s0 — `s0 = q̇ − q̇_d + Λ(q − q_d)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Desired, EuclideanSmc, Inertia};
    /// use nalgebra::{Vector3, Vector4};
    /// let c = EuclideanSmc::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let d = Desired::new(q, Vector3::z(), Vector3::zeros(), 0.0);
    /// assert_eq!(c.s0(&q, &Vector3::z(), &d), Vector4::zeros());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn s0(&self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Vector4<T> {
        let (qdot, qdot_d, _) = rates(q, omega, d);
        // q̇ − q̇_d + Λ (q − q_d)
        add(&sub(&qdot, &qdot_d), &mat_vec(&self.lambda, &sub(q, &d.q_d)))
    }
}

impl<T: SimdRealField + Copy> Controller<T> for EuclideanSmc<T> {
    /// eq:s0 and the Slotine–Li law `τ̄ = D q̈_r + C q̇_r − K_s s0`, `τ = 2 Jᵀ(q) τ̄` (eq:bTau).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let (qdot, qdot_d, qddot_d) = rates(q, omega, d);
        let correction = mat_vec(&self.lambda, &sub(q, &d.q_d)); // Λ (q − q_d)
        let qdot_r = sub(&qdot_d, &correction);
        let qddot_r = sub(&qddot_d, &mat_vec(&self.lambda, &sub(&qdot, &qdot_d)));
        // s0 = q̇ − q̇_r, written as eq:s0 prints it (the same rounding as `s0()`).
        let s0 = add(&sub(&qdot, &qdot_d), &correction);
        let h = mat_vec(self.model.inertia().matrix(), omega);
        // τ̄ = D q̈_r + C q̇_r − K_s s0
        let model_terms = self.model.d_mul_plus_c_mul(q, &qddot_r, &qdot, &h, &qdot_r);
        let tau_bar = sub(&model_terms, &mat_vec(&self.k_s, &s0));
        Command {
            tau: tau_from_bar(q, &tau_bar),
            diagnostics: Some(Diagnostics {
                s: Some(s0),
                h: None,
            }),
            error: None,
        }
    }

    /// eq:s0.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics {
            s: Some(self.s0(q, omega, d)),
            h: None,
        }
    }

    /// The baseline has no internal state.
    fn reset(&mut self) {}
}
