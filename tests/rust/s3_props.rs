//! Properties of the maps J, L, Q, W of the paper (eq:J, eq:L, eq:Q, App. A and Lemma PtyQ)
//! and of the S³ helpers (Hamilton product, conjugate, R(q), exp/log, normalize).
//!
//! Tolerances. Every identity below compares two ways of evaluating a polynomial of degree
//! ≤ 3 in entries of size ≤ `a`. Each evaluated entry is a sum of at most 16 products, so its
//! rounding error is at most `γ_16 · Σ|products| ≈ 16 ε · (number of terms) · a^deg` by the
//! standard bound for inner products (Higham, Thm 3.5). The tolerances are `c ε · scale`,
//! with `scale` the product of the input norms that bounds `Σ|products|` and `c` a small
//! constant (16–64) that covers the term counts; an implementation error (a sign, a swapped
//! index) gives an error of order `scale` itself, i.e. `1/ε ≈ 10¹⁶` times larger.

use crate::common;

use common::{EPS, max_abs, project_tangent, unit_quat, vec3, vec4};
use geosmc::s3::{
    conj, exp, hat, identity, jmap, lmap, log, normalize, pure, qmat, qmul, rotation, vec_part,
    wmat,
};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use proptest::prelude::*;

/// `|a − b|_∞ ≤ c ε scale`.
fn close<R: nalgebra::Dim, C: nalgebra::Dim, S1, S2>(
    a: &nalgebra::Matrix<f64, R, C, S1>,
    b: &nalgebra::Matrix<f64, R, C, S2>,
    c: f64,
    scale: f64,
) -> bool
where
    S1: nalgebra::RawStorage<f64, R, C>,
    S2: nalgebra::RawStorage<f64, R, C>,
{
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| (x - y).abs() <= c * EPS * scale)
}

// ---------------------------------------------------------------------------------------
// App. A — properties of J and L (for all x, y ∈ ℝ⁴, not only unit ones).
// ---------------------------------------------------------------------------------------

proptest! {
    /// Property 1 of J and L: `Jᵀ(x) y = −Jᵀ(y) x`.
    #[test]
    fn j_and_l_transpose_antisymmetry(x in vec4(2.0), y in vec4(2.0)) {
        let s = x.norm() * y.norm();
        prop_assert!(close(&(jmap(&x).transpose() * y), &(-jmap(&y).transpose() * x), 16.0, s));
        prop_assert!(close(&(lmap(&x).transpose() * y), &(-lmap(&y).transpose() * x), 16.0, s));
    }

    /// Property 2 of J and L: `Jᵀ(x) (k x) = 0`.
    #[test]
    fn j_and_l_annihilate_their_argument(x in vec4(2.0), k in -5.0..5.0f64) {
        let y = x * k;
        let s = x.norm() * y.norm();
        prop_assert!(close(&(jmap(&x).transpose() * y), &Vector3::zeros(), 16.0, s));
        prop_assert!(close(&(lmap(&x).transpose() * y), &Vector3::zeros(), 16.0, s));
    }

    /// Property 3 of J and L: `Jᵀ(x) J(x) = ‖x‖² I3`.
    #[test]
    fn j_and_l_have_orthogonal_columns(x in vec4(2.0)) {
        let n2 = x.norm_squared();
        let expect = Matrix3::identity() * n2;
        prop_assert!(close(&(jmap(&x).transpose() * jmap(&x)), &expect, 16.0, n2));
        prop_assert!(close(&(lmap(&x).transpose() * lmap(&x)), &expect, 16.0, n2));
    }

    /// The columns of J(x) and L(x) are orthogonal to x, and `Q = [x J]`, `W = [x L]` (eq:Q).
    #[test]
    fn q_and_w_are_built_from_j_and_l(x in vec4(2.0)) {
        let (q, w) = (qmat(&x), wmat(&x));
        prop_assert_eq!(q.column(0).into_owned(), x);
        prop_assert_eq!(w.column(0).into_owned(), x);
        prop_assert_eq!(q.fixed_columns::<3>(1).into_owned(), jmap(&x));
        prop_assert_eq!(w.fixed_columns::<3>(1).into_owned(), lmap(&x));
    }
}

// ---------------------------------------------------------------------------------------
// Lemma PtyQ — the nine properties of Q and W.
// ---------------------------------------------------------------------------------------

proptest! {
    /// Property 1: `Q(x) ∈ SO(4)` for unit x (orthogonal with determinant +1).
    #[test]
    fn pty_q1_q_of_unit_is_special_orthogonal(x in unit_quat()) {
        let q = qmat(&x);
        prop_assert!(close(&(q.transpose() * q), &Matrix4::identity(), 16.0, 1.0));
        prop_assert!(close(&(q * q.transpose()), &Matrix4::identity(), 16.0, 1.0));
        // det of an orthogonal matrix is ±1; the sign is what is being tested.
        prop_assert!((q.determinant() - 1.0).abs() <= 64.0 * EPS);
        let w = wmat(&x);
        prop_assert!(close(&(w.transpose() * w), &Matrix4::identity(), 16.0, 1.0));
        prop_assert!((w.determinant() - 1.0).abs() <= 64.0 * EPS);
    }

    /// Property 2: `Q(y) Qᵀ(x) = J(y) Jᵀ(x) + y xᵀ`.
    #[test]
    fn pty_q2_product_splits(x in vec4(2.0), y in vec4(2.0)) {
        let lhs = qmat(&y) * qmat(&x).transpose();
        let rhs = jmap(&y) * jmap(&x).transpose() + y * x.transpose();
        prop_assert!(close(&lhs, &rhs, 16.0, x.norm() * y.norm()));
    }

    /// Property 3, forward: for unit x ⟂ y, `Q(y) Qᵀ(x)` is skew, so `uᵀ Q(y) Qᵀ(x) u = 0`.
    #[test]
    fn pty_q3_orthogonal_gives_skew(
        x in unit_quat(), v in vec4(1.0), u in vec4(3.0),
    ) {
        let t = project_tangent(&x, &v);
        prop_assume!(t.norm() > 0.1);
        let y = t / t.norm();
        let a = qmat(&y) * qmat(&x).transpose();
        prop_assert!(close(&(a + a.transpose()), &Matrix4::zeros(), 32.0, 1.0));
        prop_assert!((u.dot(&(a * u))).abs() <= 64.0 * EPS * u.norm_squared());
    }

    /// Property 3, both directions at once: for unit x, y the symmetric part of
    /// `Q(y) Qᵀ(x)` is `(yᵀx) I4`, so `uᵀ Q(y) Qᵀ(x) u = (yᵀx) ‖u‖²` for every u. It vanishes
    /// for all u iff `yᵀx = 0`; in particular, when `yᵀx ≠ 0` it is nonzero at every u ≠ 0.
    #[test]
    fn pty_q3_quadratic_form_is_inner_product(x in unit_quat(), y in unit_quat(), u in vec4(3.0)) {
        let a = qmat(&y) * qmat(&x).transpose();
        let sym = (a + a.transpose()) * 0.5;
        prop_assert!(close(&sym, &(Matrix4::identity() * y.dot(&x)), 32.0, 1.0));
        let form = u.dot(&(a * u));
        prop_assert!((form - y.dot(&x) * u.norm_squared()).abs() <= 64.0 * EPS * u.norm_squared());
        if y.dot(&x).abs() > 1e-3 && u.norm() > 1e-3 {
            prop_assert!(form != 0.0);
        }
    }

    /// Property 4: `Q(Q(x) y) = Q(x) Q(y)`.
    #[test]
    fn pty_q4_q_is_a_homomorphism(x in vec4(2.0), y in vec4(2.0)) {
        let lhs = qmat(&(qmat(&x) * y));
        prop_assert!(close(&lhs, &(qmat(&x) * qmat(&y)), 32.0, x.norm() * y.norm()));
    }

    /// Property 5: `Q(Qᵀ(x) y) = Qᵀ(x) Q(y)`.
    #[test]
    fn pty_q5_transpose_homomorphism(x in vec4(2.0), y in vec4(2.0)) {
        let lhs = qmat(&(qmat(&x).transpose() * y));
        let rhs = qmat(&x).transpose() * qmat(&y);
        prop_assert!(close(&lhs, &rhs, 32.0, x.norm() * y.norm()));
    }

    /// Property 6: `Q([0, w]) ∈ so(4)` — exactly skew (entries are negated, not computed).
    #[test]
    fn pty_q6_q_of_pure_is_skew(w in vec3(5.0)) {
        let q = qmat(&pure(&w));
        prop_assert_eq!(q + q.transpose(), Matrix4::zeros());
        let wm = wmat(&pure(&w));
        prop_assert_eq!(wm + wm.transpose(), Matrix4::zeros());
    }

    /// Property 7: `Q(x) y = W(y) x`.
    #[test]
    fn pty_q7_left_equals_right(x in vec4(2.0), y in vec4(2.0)) {
        prop_assert!(close(&(qmat(&x) * y), &(wmat(&y) * x), 16.0, x.norm() * y.norm()));
    }

    /// Property 8: `Q(x) W(y) = W(y) Q(x)` (left and right multiplications commute).
    #[test]
    fn pty_q8_q_and_w_commute(x in vec4(2.0), y in vec4(2.0)) {
        let (q, w) = (qmat(&x), wmat(&y));
        prop_assert!(close(&(q * w), &(w * q), 32.0, x.norm() * y.norm()));
    }

    /// Property 9: `W(Q(x) y) = W(y) W(x)`.
    #[test]
    fn pty_q9_w_is_an_antihomomorphism(x in vec4(2.0), y in vec4(2.0)) {
        let lhs = wmat(&(qmat(&x) * y));
        prop_assert!(close(&lhs, &(wmat(&y) * wmat(&x)), 32.0, x.norm() * y.norm()));
    }
}

// ---------------------------------------------------------------------------------------
// The Hamilton product, conjugate and rotation matrix.
// ---------------------------------------------------------------------------------------

proptest! {
    /// `a ⊗ b = Q(a) b = W(b) a`, and `J(q) ω = q ⊗ [0, ω]`, `L(q) ω = [0, ω] ⊗ q`.
    #[test]
    fn qmul_is_q_and_w(a in vec4(2.0), b in vec4(2.0), w in vec3(2.0)) {
        let s = a.norm() * b.norm();
        prop_assert!(close(&qmul(&a, &b), &(qmat(&a) * b), 16.0, s));
        prop_assert!(close(&qmul(&a, &b), &(wmat(&b) * a), 16.0, s));
        let s = a.norm() * w.norm();
        prop_assert!(close(&(jmap(&a) * w), &qmul(&a, &pure(&w)), 16.0, s));
        prop_assert!(close(&(lmap(&a) * w), &qmul(&pure(&w), &a), 16.0, s));
    }

    /// The Hamilton product is associative.
    #[test]
    fn qmul_is_associative(a in vec4(2.0), b in vec4(2.0), c in vec4(2.0)) {
        let lhs = qmul(&qmul(&a, &b), &c);
        let rhs = qmul(&a, &qmul(&b, &c));
        prop_assert!(close(&lhs, &rhs, 64.0, a.norm() * b.norm() * c.norm()));
    }

    /// `R(q) ∈ SO(3)` for unit q, and `R(−q) = R(q)` (double cover).
    #[test]
    fn rotation_is_special_orthogonal(q in unit_quat()) {
        let r = rotation(&q);
        prop_assert!(close(&(r.transpose() * r), &Matrix3::identity(), 32.0, 1.0));
        prop_assert!((r.determinant() - 1.0).abs() <= 64.0 * EPS);
        prop_assert!(close(&rotation(&(-q)), &r, 0.0, 1.0));
    }

    /// `R(a ⊗ b) = R(a) R(b)`: R is a group homomorphism S³ → SO(3).
    #[test]
    fn rotation_is_a_homomorphism(a in unit_quat(), b in unit_quat()) {
        let lhs = rotation(&qmul(&a, &b));
        prop_assert!(close(&lhs, &(rotation(&a) * rotation(&b)), 64.0, 1.0));
        prop_assert!(close(&rotation(&conj(&a)), &rotation(&a).transpose(), 16.0, 1.0));
    }

    /// `R(q) v = vec(q ⊗ [0, v] ⊗ q*)`: R maps body to inertial coordinates.
    #[test]
    fn rotation_is_conjugation(q in unit_quat(), v in vec3(5.0)) {
        let rotated = qmul(&qmul(&q, &pure(&v)), &conj(&q));
        prop_assert!(rotated[0].abs() <= 32.0 * EPS * v.norm());
        prop_assert!(close(&(rotation(&q) * v), &vec_part(&rotated), 64.0, v.norm()));
    }

    /// `hat(u) v = u × v`.
    #[test]
    fn hat_is_the_cross_product(u in vec3(3.0), v in vec3(3.0)) {
        prop_assert!(close(&(hat(&u) * v), &u.cross(&v), 4.0, u.norm() * v.norm()));
    }
}

// ---------------------------------------------------------------------------------------
// exp and log.
// ---------------------------------------------------------------------------------------

/// A rotation vector of norm < 2π − 0.1 whose magnitude spans 10⁻³⁰⁰…6, so both the Taylor
/// branches (‖θ‖ < 10⁻⁴ in exp, ‖q⃗‖ < 10⁻⁸ in log), the closed forms, and magnitudes whose
/// squares underflow (< 10⁻¹⁵⁴) are exercised.
fn rotation_vector() -> impl Strategy<Value = Vector3<f64>> {
    let max = 2.0 * std::f64::consts::PI - 0.1;
    (vec3(1.0), -300.0..=0.0f64, 0.0..=1.0f64).prop_filter_map(
        "direction too short",
        move |(d, log_scale, t)| {
            let n = d.norm();
            if n < 0.1 {
                return None;
            }
            // Half of the cases on a log scale, half uniform in (0, max).
            let mag = if t < 0.5 {
                max * 10f64.powf(log_scale)
            } else {
                max * (t - 0.5) * 2.0
            };
            (mag > 0.0).then(|| d / n * mag)
        },
    )
}

/// A unit quaternion that is either random, or a small perturbation of ±1̄ (where log has its
/// Taylor branch and its singular axis), down to vector parts of 10⁻³⁰⁰ whose squares
/// underflow.
fn any_unit_quat() -> impl Strategy<Value = Vector4<f64>> {
    prop_oneof![
        unit_quat(),
        (vec3(1.0), -300.0..=-1.0f64, any::<bool>()).prop_map(|(d, e, neg)| {
            let s = if neg { -1.0 } else { 1.0 };
            let x = Vector4::new(s, 0.0, 0.0, 0.0) + pure(&(d * 10f64.powf(e)));
            x / x.norm()
        }),
    ]
}

proptest! {
    /// `exp(log q) = q` for every unit q, including q0 < 0 (the long way round) and q near
    /// ±1̄. Both maps are compositions of O(1) well-conditioned steps (norm, atan2, sin/cos,
    /// division by ‖q⃗‖ which is undone by the multiplication by sin(‖θ‖/2)/‖θ‖), so the
    /// error is a few ε; 64 ε leaves a wide margin.
    #[test]
    fn exp_of_log_is_identity(q in any_unit_quat()) {
        let back = exp(&log(&q));
        prop_assert!(close(&back, &q, 64.0, 1.0), "q = {q:?}, exp(log q) = {back:?}");
    }

    /// `log(exp θ) = θ` for ‖θ‖ < 2π − 0.1, relative to ‖θ‖: the relative error of each
    /// step is a few ε. The worst conditioning is near ‖θ‖ = 2π − 0.1, where ‖q⃗‖ =
    /// sin(π − 0.05) ≈ 0.05 and the relative error of q⃗ (not its absolute error) is what
    /// matters, so it stays a few ε there too.
    #[test]
    fn log_of_exp_is_identity(theta in rotation_vector()) {
        let back = log(&exp(&theta));
        prop_assert!(
            close(&back, &theta, 64.0, theta.norm()),
            "θ = {theta:?}, log(exp θ) = {back:?}"
        );
    }

    /// On the hemisphere q0 ≥ 0, log returns a rotation vector of angle ≤ π.
    #[test]
    fn log_is_short_on_the_upper_hemisphere(q in any_unit_quat()) {
        let q = if q[0] < 0.0 { -q } else { q };
        prop_assert!(log(&q).norm() <= std::f64::consts::PI * (1.0 + 4.0 * EPS));
    }

    /// `R(exp θ) = exp(θ^)`, by Rodrigues: `I + sin‖θ‖ K + (1 − cos‖θ‖) K²`, `K = hat(θ/‖θ‖)`.
    /// Both sides are O(1) matrices built from O(1) terms in a few operations.
    #[test]
    fn rotation_of_exp_is_matrix_exponential(theta in rotation_vector()) {
        let a = theta.norm();
        prop_assume!(a > 1e-6);
        let k = hat(&(theta / a));
        let expected = Matrix3::identity() + k * a.sin() + k * k * (1.0 - a.cos());
        prop_assert!(close(&rotation(&exp(&theta)), &expected, 64.0, 1.0));
    }

    /// exp lands on S³.
    #[test]
    fn exp_is_unit(theta in rotation_vector()) {
        prop_assert!((exp(&theta).norm() - 1.0).abs() <= 8.0 * EPS);
    }
}

#[test]
fn exp_log_special_points() {
    // exp(0) = 1̄ exactly; log(1̄) = 0 exactly.
    assert_eq!(exp(&Vector3::<f64>::zeros()), identity());
    assert_eq!(log(&identity::<f64>()), Vector3::zeros());
    // log(−1̄) is documented as [2π, 0, 0], and exp of it is −1̄ to round-off.
    let m1 = -identity::<f64>();
    assert_eq!(log(&m1), Vector3::new(2.0 * std::f64::consts::PI, 0.0, 0.0));
    assert!((exp(&log(&m1)) - m1).norm() <= 4.0 * EPS);
    // A rotation by π about z: q = [0, 0, 0, 1], log = [0, 0, π].
    let z = Vector4::new(0.0, 0.0, 0.0, 1.0);
    let l = log(&z);
    assert!((l - Vector3::new(0.0, 0.0, std::f64::consts::PI)).norm() <= 4.0 * EPS);
}

// ---------------------------------------------------------------------------------------
// normalize.
// ---------------------------------------------------------------------------------------

#[test]
fn normalize_rejects_zero_and_non_finite() {
    assert_eq!(normalize(&Vector4::<f64>::zeros()), None);
    assert_eq!(normalize(&Vector4::new(-0.0, 0.0, -0.0, 0.0)), None);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..4 {
            let mut x = Vector4::new(1.0, 2.0, 3.0, 4.0);
            x[i] = bad;
            assert_eq!(normalize(&x), None, "entry {i} = {bad}");
        }
    }
}

#[test]
fn normalize_handles_extreme_magnitudes() {
    let dir = Vector4::new(1.0, -2.0, 3.0, 0.5);
    let unit = dir / dir.norm();
    // 1e-200: the squares (1e-400) underflow to 0, 1e200: the squares overflow to ∞;
    // a naive x / ‖x‖ fails in both cases. 1e-310 is subnormal.
    for s in [1e-200, 1e200, 1e-310, 1e300, 1.0] {
        let u: Vector4<f64> = normalize(&(dir * s)).unwrap_or_else(|| panic!("scale {s} refused"));
        // Scaling by the largest entry is exact only for powers of two, so allow a few ε.
        // At 1e-310 the input itself is subnormal: its smallest entry (5e-311) is stored to
        // within the subnormal spacing 4.9e-324, a relative error ≤ 1e-13, so allow 1e-12.
        let tol = if s < 1e-300 { 1e-12 } else { 8.0 * EPS };
        assert!(max_abs(&(u - unit)) <= tol, "scale {s}: {u:?}");
        assert!((u.norm() - 1.0).abs() <= 4.0 * EPS, "scale {s}");
    }
    // A single tiny or huge entry.
    let u = normalize(&Vector4::new(0.0, 0.0, 1e-200, 0.0)).unwrap();
    assert_eq!(u, Vector4::new(0.0, 0.0, 1.0, 0.0));
    let u = normalize(&Vector4::new(0.0, -1e200, 0.0, 0.0)).unwrap();
    assert_eq!(u, Vector4::new(0.0, -1.0, 0.0, 0.0));
    // The largest finite value is accepted.
    let u = normalize(&Vector4::new(f64::MAX, f64::MAX, 0.0, 0.0)).unwrap();
    assert!((u - Vector4::new(1.0, 1.0, 0.0, 0.0) / 2f64.sqrt()).norm() <= 4.0 * EPS);
}

proptest! {
    /// normalize returns a unit vector with the direction of x, at any magnitude.
    #[test]
    fn normalize_is_scale_invariant(x in vec4(1.0), e in -250.0..250.0f64) {
        let n = x.norm();
        prop_assume!(n > 1e-3);
        let s = 10f64.powf(e);
        let u = normalize(&(x * s)).expect("finite nonzero");
        prop_assert!((u.norm() - 1.0).abs() <= 4.0 * EPS);
        prop_assert!(close(&u, &(x / n), 16.0, 1.0));
    }
}
