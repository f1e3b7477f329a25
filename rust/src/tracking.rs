//! The intrinsic tracking error on TS³ and its Lagrangian model (eq:gErr … eq:Tff).
//!
//! With the desired motion `(q_d, ω_d)` and `q̇_d = ½ J(q_d) ω_d`:
//! `q_e = Qᵀ(q_d) q = q_d⁻¹ ⊗ q`, `ω_e = ω − Rᵀ(q_e) ω_d`, `q̇_e = ½ J(q_e) ω_e`, and the error
//! obeys `D(q_e) q̈_e + C(q_e, q̇_e; w_r) q̇_e = ½ J(q_e) τ_c` (eq:ER-model).

use nalgebra::{convert, Matrix3, RealField, Vector3, Vector4};

use crate::inertia::Inertia;
use crate::plant::kinematics;
use crate::s3::{conj, qmul, rotation};
use crate::ts3::{Tangent, Ts3};

/// The tracking error of a state `(q, ω)` against a desired `(q_d, ω_d)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingError<T: RealField + Copy> {
    /// eq:qErr — `q_e = Qᵀ(q_d) q`.
    pub q_e: Vector4<T>,
    /// `ω_e = ω − Rᵀ(q_e) ω_d` (below eq:qErrp).
    pub omega_e: Vector3<T>,
    /// eq:qErrp — `q̇_e = ½ J(q_e) ω_e`.
    pub qdot_e: Vector4<T>,
    /// `v = Rᵀ(q_e) ω_d`, the desired rate seen in the body frame.
    pub v: Vector3<T>,
    /// `Rᵀ(q_e)`.
    pub rt: Matrix3<T>,
}

impl<T: RealField + Copy> TrackingError<T> {
    /// eq:qErr, eq:qErrp — the error of `(q, ω)` against `(q_d, ω_d)`.
    #[must_use]
    pub fn new(q: &Vector4<T>, omega: &Vector3<T>, q_d: &Vector4<T>, omega_d: &Vector3<T>) -> Self {
        // Qᵀ(q_d) q = Q(q_d*) q = q_d* ⊗ q (eq:Q).
        let q_e = qmul(&conj(q_d), q);
        let rt = rotation(&q_e).transpose();
        let v = rt * omega_d;
        let omega_e = omega - v;
        Self {
            q_e,
            omega_e,
            qdot_e: kinematics(&q_e, &omega_e),
            v,
            rt,
        }
    }

    /// eq:w — `w_r = M ω_e − (tr(M) I3 − 2M) Rᵀ(q_e) ω_d`, the `h` of the error model's
    /// `C(q_e, q̇_e)` (eq:Cveps).
    #[must_use]
    pub fn w_r(&self, inertia: &Inertia<T>) -> Vector3<T> {
        let m = inertia.matrix();
        // = M (ω_e + 2v) − tr(M) v: one product by M instead of forming tr(M) I3 − 2M.
        m * (self.omega_e + self.v * convert::<f64, T>(2.0)) - self.v * m.trace()
    }

    /// eq:Tff — `τ_c = (M v)^ v − M Rᵀ(q_e) ω̇_d + τ`, the torque that drives the error model.
    #[must_use]
    pub fn tau_c(
        &self,
        inertia: &Inertia<T>,
        tau: &Vector3<T>,
        omega_d_dot: &Vector3<T>,
    ) -> Vector3<T> {
        let m = inertia.matrix();
        (m * self.v).cross(&self.v) - m * (self.rt * omega_d_dot) + tau
    }

    /// eq:Tff solved for the applied torque: `τ = τ_c − (M v)^ v + M Rᵀ(q_e) ω̇_d`.
    #[must_use]
    pub fn applied_torque(
        &self,
        inertia: &Inertia<T>,
        tau_c: &Vector3<T>,
        omega_d_dot: &Vector3<T>,
    ) -> Vector3<T> {
        let m = inertia.matrix();
        let gyro = tau_c - (m * self.v).cross(&self.v);
        // M Rᵀ(q_e) ω̇_d is exactly zero for a constant ω_d; skip its two products then.
        if omega_d_dot.iter().all(|x| *x == T::zero()) {
            gyro
        } else {
            gyro + m * (self.rt * omega_d_dot)
        }
    }
}

/// eq:gErr for rigid-body motions: `g = (q, ½ J(q) ω)`, `g_d = (q_d, ½ J(q_d) ω_d)` (eq:KinQ),
/// then [`group_error`].
#[must_use]
pub fn motion_group_error<T: RealField + Copy>(
    ts3: &Ts3<T>,
    q: &Vector4<T>,
    omega: &Vector3<T>,
    q_d: &Vector4<T>,
    omega_d: &Vector3<T>,
) -> Tangent<T> {
    let g = Tangent::new(*q, kinematics(q, omega));
    let g_d = Tangent::new(*q_d, kinematics(q_d, omega_d));
    group_error(ts3, &g, &g_d)
}

/// eq:gErr — the intrinsic error `g_e = g_d⁻¹ · g = (q_e, p_e)` on TS³ of `g = (q, q̇)` and
/// `g_d = (q_d, q̇_d)`, with the group law eq:GPct of parameter `λ`. Its first component is
/// `q_e`; `p_e` differs from `q̇_e` by the λ-terms of eq:gErr.
#[must_use]
pub fn group_error<T: RealField + Copy>(
    ts3: &Ts3<T>,
    g: &Tangent<T>,
    g_d: &Tangent<T>,
) -> Tangent<T> {
    ts3.mul(&ts3.inv(g_d), g)
}
