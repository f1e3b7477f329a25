//! The Euclidean sliding-mode baseline of §5 (eq:s0) — a RECONSTRUCTION.
//!
//! The paper compares against "controller (37)" of Espindola & Tang's earlier four-DOF
//! Lagrangian paper, whose text is not available here. This is the Slotine–Li form that
//! matches eq:s0, as fixed in NOTES:
//! `q̇_r = q̇_d − Λ(q − q_d)`, `s0 = q̇ − q̇_r`,
//! `τ̄ = D(q) q̈_r + C(q, q̇) q̇_r − K_s s0`, `τ = 2 Jᵀ(q) τ̄`,
//! with `q̇_d = ½ J(q_d) ω_d` and `q̈_d = ½ J(q̇_d) ω_d + ½ J(q_d) ω̇_d`.

use nalgebra::{convert, Matrix4, RealField, Vector3, Vector4};

use crate::controller::{Command, Controller, Desired};
use crate::error::ParamError;
use crate::inertia::check_gain4;
use crate::lagrange::{tau_from_bar, Lagrangian};
use crate::s3::jmap;

/// The Euclidean sliding-mode controller (reconstruction) with its model `M̂`, `m0`, `Λ`, `K_s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EuclideanSmc<T: RealField + Copy> {
    /// The controller's Lagrangian model (`M̂` and `m0`).
    pub model: Lagrangian<T>,
    /// `Λ = Λᵀ > 0` of eq:s0.
    pub lambda: Matrix4<T>,
    /// `K_s = K_sᵀ > 0`.
    pub k_s: Matrix4<T>,
}

/// `(q̇, q̇_d, q̈_d)` from the measurement and the reference (eq:KinQ and its derivative).
fn rates<T: RealField + Copy>(
    q: &Vector4<T>,
    omega: &Vector3<T>,
    d: &Desired<T>,
) -> (Vector4<T>, Vector4<T>, Vector4<T>) {
    let half: T = convert(0.5);
    let qdot = jmap(q) * omega * half;
    let qdot_d = jmap(&d.q_d) * d.omega_d * half;
    let qddot_d = (jmap(&qdot_d) * d.omega_d + jmap(&d.q_d) * d.omega_d_dot) * half;
    (qdot, qdot_d, qddot_d)
}

impl<T: RealField + Copy> EuclideanSmc<T> {
    /// The baseline; `Λ` and `K_s` must be symmetric positive definite (then symmetrized).
    pub fn new(
        model: Lagrangian<T>,
        lambda: Matrix4<T>,
        k_s: Matrix4<T>,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            model,
            lambda: check_gain4(&lambda)?,
            k_s: check_gain4(&k_s)?,
        })
    }

    /// eq:s0 — `s0 = q̇ − q̇_d + Λ(q − q_d)`.
    #[must_use]
    pub fn s0(&self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Vector4<T> {
        let (qdot, qdot_d, _) = rates(q, omega, d);
        qdot - qdot_d + self.lambda * (q - d.q_d)
    }
}

impl<T: RealField + Copy> Controller<T> for EuclideanSmc<T> {
    /// eq:s0 and the Slotine–Li law `τ̄ = D q̈_r + C q̇_r − K_s s0`, `τ = 2 Jᵀ(q) τ̄` (eq:bTau).
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let (qdot, qdot_d, qddot_d) = rates(q, omega, d);
        let qdot_r = qdot_d - self.lambda * (q - d.q_d);
        let qddot_r = qddot_d - self.lambda * (qdot - qdot_d);
        let s0 = qdot - qdot_r;
        let h = self.model.inertia.matrix() * omega;
        let tau_bar = self.model.d_mul_plus_c_mul(q, &qddot_r, &qdot, &h, &qdot_r) - self.k_s * s0;
        Command {
            tau: tau_from_bar(q, &tau_bar),
            s: s0,
            error: None,
        }
    }

    fn sliding_variable(&self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Vector4<T> {
        self.s0(q, omega, d)
    }
}
