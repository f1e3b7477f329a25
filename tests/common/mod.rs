//! Shared proptest strategies and helpers for the integration tests.
//!
//! Every test file includes this module with `mod common;`; each uses only part of it, hence
//! the `dead_code` allowance.
#![allow(dead_code)]

use geosmc::s3::rotation;
use geosmc::Inertia;
use nalgebra::{Matrix3, Vector3, Vector4};
use proptest::prelude::*;

/// Machine epsilon of `f64`, the unit of every tolerance in these tests.
pub const EPS: f64 = f64::EPSILON;

/// The inertia tensor of the paper's simulations (eq:M), in kg m².
pub fn paper_m() -> Matrix3<f64> {
    Matrix3::new(
        3.6046, -0.0706, 0.1491, //
        -0.0706, 8.6868, 0.0449, //
        0.1491, 0.0449, 9.3484,
    )
}

/// eq:M as a validated [`Inertia`].
pub fn paper_inertia() -> Inertia<f64> {
    Inertia::new(paper_m()).expect("eq:M is symmetric positive definite")
}

/// A vector in ℝ⁴ with entries in `[-scale, scale]`.
pub fn vec4(scale: f64) -> impl Strategy<Value = Vector4<f64>> {
    prop::array::uniform4(-scale..=scale).prop_map(Vector4::from)
}

/// A vector in ℝ³ with entries in `[-scale, scale]`.
pub fn vec3(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-scale..=scale).prop_map(Vector3::from)
}

/// A unit quaternion, uniformly distributed on S³: a point of the cube `[-1, 1]⁴` is kept
/// if its norm lies in `[0.1, 1]` (bounded away from 0, so the division is well
/// conditioned; inside the ball, so the direction is uniform), then normalized.
pub fn unit_quat() -> impl Strategy<Value = Vector4<f64>> {
    vec4(1.0).prop_filter_map("norm outside [0.1, 1]", |x| {
        let n = x.norm();
        (0.1..=1.0).contains(&n).then(|| x / n)
    })
}

/// The tangent part at `q ∈ S³` of a vector: `v − (qᵀv) q`.
pub fn project_tangent(q: &Vector4<f64>, v: &Vector4<f64>) -> Vector4<f64> {
    v - q * q.dot(v)
}

/// A pair `(q, p)` with `q ∈ S³` and `p ∈ T_qS³`, the entries of `p` before projection in
/// `[-scale, scale]`.
pub fn quat_and_tangent(scale: f64) -> impl Strategy<Value = (Vector4<f64>, Vector4<f64>)> {
    (unit_quat(), vec4(scale)).prop_map(|(q, v)| (q, project_tangent(&q, &v)))
}

/// A random symmetric positive definite `R diag(a, b, c) Rᵀ` with `a, b, c ∈ [1, 10]` and a
/// random rotation `R`, symmetrized exactly (so [`Inertia::new`] keeps it as it is).
pub fn spd_matrix() -> impl Strategy<Value = Matrix3<f64>> {
    (unit_quat(), prop::array::uniform3(1.0..=10.0f64)).prop_map(|(q, e)| {
        let r = rotation(&q);
        let m = r * Matrix3::from_diagonal(&Vector3::from(e)) * r.transpose();
        (m + m.transpose()) * 0.5
    })
}

/// A random validated inertia (see [`spd_matrix`]).
pub fn inertia() -> impl Strategy<Value = Inertia<f64>> {
    spd_matrix().prop_map(|m| Inertia::new(m).expect("spd_matrix is SPD"))
}

/// A random inertia and a virtual inertia `m0 ∈ [λmin(M), λmax(M)]` (lem2), endpoints
/// included.
pub fn inertia_and_m0() -> impl Strategy<Value = (Inertia<f64>, f64)> {
    (inertia(), 0.0..=1.0f64).prop_map(|(m, t)| {
        let m0 = m.lambda_min() + t * (m.lambda_max() - m.lambda_min());
        (m, m0.clamp(m.lambda_min(), m.lambda_max()))
    })
}

/// The paper's inertia eq:M, or a random one, each with an admissible `m0`.
pub fn any_inertia_and_m0() -> impl Strategy<Value = (Inertia<f64>, f64)> {
    prop_oneof![
        (0.0..=1.0f64).prop_map(|t| {
            let m = paper_inertia();
            let m0 = m.lambda_min() + t * (m.lambda_max() - m.lambda_min());
            (m, m0.clamp(m.lambda_min(), m.lambda_max()))
        }),
        inertia_and_m0(),
    ]
}

/// The max-abs entry of a matrix or vector (a norm that every entry error is bounded by).
pub fn max_abs<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    a: &nalgebra::Matrix<f64, R, C, S>,
) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}
