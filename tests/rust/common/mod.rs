//! Shared proptest strategies and helpers for the integration tests.
//!
//! Every test module uses it (`use crate::common;`); each uses only part of it, hence
//! the `dead_code` allowance.
#![allow(dead_code)]

use geosmc::Inertia;
use geosmc::s3::rotation;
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

/// eq:M as a validated [`Inertia`] in any scalar type (`f64`, `f32`).
pub fn paper_inertia_in<T: nalgebra::RealField + Copy>() -> Inertia<T> {
    Inertia::new(paper_m().map(nalgebra::convert::<f64, T>)).expect("eq:M is SPD in f32 and f64")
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

/// A random rigid body's inertia `R diag(a, b, c) Rᵀ`: principal moments `a = y + z`,
/// `b = x + z`, `c = x + y` of mass second moments `x, y, z ∈ [0.5, 5]` (so `a, b, c ∈ [1, 10]`
/// and they satisfy the triangle inequality, as every body's do), a random rotation `R`,
/// symmetrized exactly (so [`Inertia::new`] keeps it as it is), with its spectrum sorted
/// ascending. The floating-point matrix differs from the exact one by a symmetric E with
/// ‖E‖ ≲ 8 ε max(a, b, c), so (Weyl) its eigenvalues are within that of the spectrum.
pub fn spd_with_spectrum() -> impl Strategy<Value = (Matrix3<f64>, [f64; 3])> {
    (unit_quat(), prop::array::uniform3(0.5..=5.0f64)).prop_map(|(q, [x, y, z])| {
        let e = [y + z, x + z, x + y];
        let r = rotation(&q);
        let m = r * Matrix3::from_diagonal(&Vector3::from(e)) * r.transpose();
        let mut e = e;
        e.sort_by(f64::total_cmp);
        ((m + m.transpose()) * 0.5, e)
    })
}

/// A random SPD matrix (see [`spd_with_spectrum`]).
pub fn spd_matrix() -> impl Strategy<Value = Matrix3<f64>> {
    spd_with_spectrum().prop_map(|(m, _)| m)
}

/// A random validated inertia (see [`spd_matrix`]).
pub fn inertia() -> impl Strategy<Value = Inertia<f64>> {
    spd_matrix().prop_map(|m| Inertia::new(m).expect("spd_matrix is SPD"))
}

/// A body for the Lagrangian model: an inertia M, a virtual inertia m0 and a reference
/// spectrum of M (ascending) computed independently of the core.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    /// The validated inertia M.
    pub inertia: Inertia<f64>,
    /// m0 ∈ [λmin(M), λmax(M)] (lem2), endpoints included.
    pub m0: f64,
    /// The eigenvalues of M, ascending, not computed by the core.
    pub spectrum: [f64; 3],
}

/// `m0 = λmin + t (λmax − λmin)` in the intersection of the reference range and the range
/// the core reports, so that [`Lagrangian::new`](geosmc::Lagrangian::new) accepts it even
/// where the core's eigenvalues are less accurate than the reference (see
/// `lem2_inertia_eigenvalues_accurate_for_near_repeated_spectra` in lagrange_props.rs).
fn body(inertia: Inertia<f64>, spectrum: [f64; 3], t: f64) -> Body {
    let lo = spectrum[0].max(inertia.lambda_min());
    let hi = spectrum[2].min(inertia.lambda_max());
    let m0 = (lo + t * (hi - lo)).clamp(lo, hi);
    Body {
        inertia,
        m0,
        spectrum,
    }
}

/// The paper's inertia eq:M (reference spectrum by nalgebra's backward-stable symmetric
/// eigensolver; its eigenvalues are well separated), or a random one, each with an
/// admissible m0.
pub fn any_body() -> impl Strategy<Value = Body> {
    prop_oneof![
        (0.0..=1.0f64).prop_map(|t| {
            let mut e: Vec<f64> = nalgebra::SymmetricEigen::new(paper_m())
                .eigenvalues
                .iter()
                .copied()
                .collect();
            e.sort_by(f64::total_cmp);
            body(paper_inertia(), [e[0], e[1], e[2]], t)
        }),
        (spd_with_spectrum(), 0.0..=1.0f64).prop_map(|((m, e), t)| {
            body(Inertia::new(m).expect("spd_with_spectrum is SPD"), e, t)
        }),
    ]
}

/// A random (not the paper's) inertia with an admissible m0, as `(M, m0)`.
pub fn inertia_and_m0() -> impl Strategy<Value = (Inertia<f64>, f64)> {
    (spd_with_spectrum(), 0.0..=1.0f64).prop_map(|((m, e), t)| {
        let b = body(Inertia::new(m).expect("spd_with_spectrum is SPD"), e, t);
        (b.inertia, b.m0)
    })
}

/// [`any_body`] as `(M, m0)`.
pub fn any_inertia_and_m0() -> impl Strategy<Value = (Inertia<f64>, f64)> {
    any_body().prop_map(|b| (b.inertia, b.m0))
}

/// The max-abs entry of a matrix or vector (a norm that every entry error is bounded by).
pub fn max_abs<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    a: &nalgebra::Matrix<f64, R, C, S>,
) -> f64 {
    a.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Every law of the registry with its Table 1 gains and model `inertia`, plus the sign modes
/// of the GSMC: the cases every contract test runs over. A new law of the registry is in
/// this list without any edit.
pub fn every_law<T: nalgebra::RealField + Copy>(
    inertia: Inertia<T>,
) -> Vec<(String, geosmc::AnyController<T>)> {
    use geosmc::{AnyController, Gsmc, SignMode};
    let mut out: Vec<(String, AnyController<T>)> = AnyController::<T>::NAMES
        .iter()
        .map(|name| {
            let law = AnyController::table1(name, inertia).expect("a registry name");
            ((*name).to_string(), law)
        })
        .collect();
    for mode in [SignMode::Memoryless, SignMode::Hysteresis] {
        let g = Gsmc::table1(inertia)
            .with_sign_mode(mode, nalgebra::convert(0.1))
            .expect("δ = 0.1 is valid");
        out.push((format!("gsmc/{}", mode.name()), g.into()));
    }
    out
}

/// Any `f64`, weighted to the ones that break arithmetic: NaN, ±∞, ±0, the extremes and a
/// subnormal (the fuzz tests of the core and of the C API).
pub fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(f64::MAX),
        Just(f64::MIN_POSITIVE),
        Just(5e-324),
        -10.0..10.0,
        any::<f64>(),
    ]
}
