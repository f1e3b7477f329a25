//! The exact tracking feed-forward shared by the quaternion PD, hybrid, SO(3) and MRP laws:
//!
//! `FF = ω × M̂ω − M̂(ω × v) + M̂ R_eᵀ ω̇_d`, with `R_e = R(q_e)`, `v = R_eᵀ ω_d`, `ω_e = ω − v`.
//!
//! **Derivation.** `q̇_e = ½ J(q_e) ω_e` gives `Ṙ_e = R_e ω_e^`, so
//! `d/dt(R_eᵀ) = −ω_e^ R_eᵀ` and `v̇ = −ω_e × v + R_eᵀ ω̇_d = −ω × v + R_eᵀ ω̇_d` (as
//! `v × v = 0`). With Euler's equation eq:DynB, `M ω̇ = (Mω) × ω + τ`, the error obeys
//! `M ω̇_e = M ω̇ − M v̇ = (Mω) × ω + τ + M(ω × v) − M R_eᵀ ω̇_d`. A torque `τ = FB + FF` with
//! `M̂ = M` cancels the last three terms exactly (`(Mω) × ω + ω × Mω = 0`), leaving
//! `M ω̇_e = FB`: the error dynamics are the feedback's alone, whatever ω_d(t). The laws then
//! differ only in their feedback `FB(q_e, ω_e)`.
//!
//! (The GSMC's eq:Tff is the same cancellation written for its 4-DOF error model; the
//! baseline works in ℝ⁴ and has its own.)

use nalgebra::{SimdBool, SimdRealField, Vector3};

use crate::fixed::{add, cross, mat_vec, sub};
use crate::lanes::{all_zero, select};

use crate::inertia::Inertia;
use crate::tracking::TrackingError;

/// `FF = ω × M̂ω − M̂(ω × v) + M̂ R_eᵀ ω̇_d` for the measured `ω` and its error `e` (see the
/// module documentation).
///
/// # Examples
/// ```
/// use geosmc::{controllers::feedforward::feed_forward, Inertia, TrackingError};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
/// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
/// let (w_d, w_d_dot) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.0, 0.05, 0.0));
/// // On the reference (q = q_d, ω = ω_d) it is Euler's torque for ω̇ = ω̇_d.
/// let ff = feed_forward(&m, &w_d, &TrackingError::new(&q, &w_d, &q, &w_d), &w_d_dot);
/// let euler = m.matrix() * w_d_dot - (m.matrix() * w_d).cross(&w_d);
/// assert!((ff - euler).norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn feed_forward<T: SimdRealField + Copy>(
    inertia: &Inertia<T>,
    omega: &Vector3<T>,
    e: &TrackingError<T>,
    omega_d_dot: &Vector3<T>,
) -> Vector3<T> {
    let m = inertia.matrix();
    // ω × M̂ω − M̂ (ω × v), with `fixed`'s element-wise operators (its module doc says why).
    let ff = sub(
        &cross(omega, &mat_vec(m, omega)),
        &mat_vec(m, &cross(omega, &e.v)),
    );
    // M̂ R_eᵀ ω̇_d is exactly zero for a constant ω_d; skip its two products then (lane by
    // lane, as in `TrackingError::applied_torque`).
    let constant = all_zero(omega_d_dot);
    if constant.all() {
        ff
    } else {
        select(
            constant,
            &ff,
            &add(&ff, &mat_vec(m, &mat_vec(&e.rt, omega_d_dot))),
        )
    }
}
