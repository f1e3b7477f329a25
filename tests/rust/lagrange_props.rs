//! The 4-DOF Lagrangian model (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau) and lem2.
//!
//! Inputs: q ∈ S³, q̇ ∈ T_qS³ with entries ≤ 2 before projection (|ω| ≲ 8 rad/s), τ ≤ 10,
//! M either eq:M or random SPD with eigenvalues in [1, 10], m0 ∈ [λmin(M), λmax(M)].
//!
//! Tolerances are `c ε · scale`, where `scale` bounds the sum of absolute values of the
//! terms being compared (so the rounding error of each side is ≲ (terms) ε · scale, Higham
//! Thm 3.5), and c = 64–256 covers the term counts of the 4×4 products; an error in a formula
//! gives a discrepancy of order `scale`.

use crate::common;

use common::{EPS, any_body, any_inertia_and_m0, max_abs, quat_and_tangent, unit_quat, vec3, vec4};
use geosmc::Lagrangian;
use geosmc::lagrange::{body_rate, tau_bar, tau_from_bar};
use geosmc::plant::{euler_dynamics, kinematics};
use geosmc::s3::jmap;
use nalgebra::{Matrix4, SymmetricEigen, Vector4};
use proptest::prelude::*;

/// The spectral-norm bound ‖A‖ ≤ ‖A‖_F used to scale tolerances.
fn fro(a: &Matrix4<f64>) -> f64 {
    a.norm()
}

/// Ḋ along q̇, exactly: D is quadratic in q and J is linear, so
/// `Ḋ = J(q̇) M Jᵀ(q) + J(q) M Jᵀ(q̇) + m0 (q̇ qᵀ + q q̇ᵀ)`.
fn d_dot(model: &Lagrangian<f64>, q: &Vector4<f64>, qd: &Vector4<f64>) -> Matrix4<f64> {
    let m = model.inertia().matrix();
    jmap(qd) * m * jmap(q).transpose()
        + jmap(q) * m * jmap(qd).transpose()
        + (qd * q.transpose() + q * qd.transpose()) * model.m0()
}

proptest! {
    /// lem2 (1) — D(q) is symmetric and `λmin(M) I ≤ D(q) ≤ λmax(M) I`. In fact, for unit q
    /// the columns of J(q) are orthonormal and orthogonal to q, so the spectrum of D is
    /// exactly `spec(M) ∪ {m0}`; that is checked too. The reference spectrum of M is not the
    /// core's (see `common::any_body`), so this tests D alone. The floating-point M is within
    /// 8 ε λmax of its reference spectrum (Weyl), D adds a few ε λmax of rounding and the
    /// symmetric eigensolver is backward stable (error ≲ c ε ‖D‖, ‖D‖ ≤ λmax ≤ 10), hence the
    /// `64 ε λmax` slack.
    #[test]
    fn lem2_d_symmetric_with_eigenvalue_bounds(b in any_body(), q in unit_quat()) {
        let model = Lagrangian::new(b.inertia, b.m0).expect("m0 in range");
        let [lmin, _, lmax] = b.spectrum;
        let d = model.d(&q);
        let tol = 64.0 * EPS * lmax;
        prop_assert!(max_abs(&(d - d.transpose())) <= tol);
        let mut eig: Vec<f64> = SymmetricEigen::new(d).eigenvalues.iter().copied().collect();
        eig.sort_by(f64::total_cmp);
        prop_assert!(eig[0] >= lmin - tol, "{eig:?}, λmin = {lmin}");
        prop_assert!(eig[3] <= lmax + tol, "{eig:?}, λmax = {lmax}");
        let mut expect = b.spectrum.to_vec();
        expect.push(b.m0);
        expect.sort_by(f64::total_cmp);
        for (x, y) in eig.iter().zip(&expect) {
            prop_assert!((x - y).abs() <= tol, "{eig:?} vs {expect:?}");
        }
    }

    /// Ḋ by the exact formula agrees with the central difference of D(q + t q̇) in t. Since
    /// D is quadratic in q, the central difference is exact for any t (no truncation error),
    /// so at t = 1/2 only rounding remains: ≲ 16 ε ‖D(q ± t q̇)‖ / t ≲ 32 ε λmax (1 + |q̇|)².
    #[test]
    fn d_dot_formula_matches_central_difference(
        (m, m0) in any_inertia_and_m0(), (q, qd) in quat_and_tangent(2.0),
    ) {
        let model = Lagrangian::new(m, m0).expect("m0 in range");
        let t = 0.5;
        let fd = (model.d(&(q + qd * t)) - model.d(&(q - qd * t))) / (2.0 * t);
        let tol = 256.0 * EPS * m.lambda_max() * (1.0 + qd.norm()).powi(2);
        prop_assert!(max_abs(&(fd - d_dot(&model, &q, &qd))) <= tol);
    }

    /// lem2 (2) — `Ḋ − 2C` is skew: `xᵀ(Ḋ − 2C)x = 0` for every x, and
    /// `(Ḋ − 2C) + (Ḋ − 2C)ᵀ = 0`, with the plant's `h = M ω`.
    #[test]
    fn lem2_d_dot_minus_two_c_is_skew(
        (m, m0) in any_inertia_and_m0(), (q, qd) in quat_and_tangent(2.0), x in vec4(3.0),
    ) {
        let model = Lagrangian::new(m, m0).expect("m0 in range");
        let n = d_dot(&model, &q, &qd) - model.c_plant(&q, &qd) * 2.0;
        let scale = fro(&d_dot(&model, &q, &qd)) + 2.0 * fro(&model.c_plant(&q, &qd));
        let sym = n + n.transpose();
        prop_assert!(max_abs(&sym) <= 64.0 * EPS * scale, "sym part {sym:?}");
        prop_assert!(x.dot(&(n * x)).abs() <= 64.0 * EPS * scale * x.norm_squared());
    }

    /// The same for any `h` (the error model uses `h = w_r`): `−J h^ Jᵀ` is skew for every h.
    #[test]
    fn lem2_skew_for_any_h(
        (m, m0) in any_inertia_and_m0(), (q, qd) in quat_and_tangent(2.0), h in vec3(20.0),
    ) {
        let model = Lagrangian::new(m, m0).expect("m0 in range");
        let c = model.c(&q, &qd, &h);
        let n = d_dot(&model, &q, &qd) - c * 2.0;
        let scale = fro(&d_dot(&model, &q, &qd)) + 2.0 * fro(&c);
        prop_assert!(max_abs(&(n + n.transpose())) <= 64.0 * EPS * scale);
    }

    /// The Lagrangian model gives exactly the q̈ of Euler's equations on S³: with
    /// `q̇ = ½ J(q) ω` and ω̇ from eq:DynB, `q̈ = ½ J(q̇) ω + ½ J(q) ω̇` must equal
    /// `D⁻¹(τ̄ − C(q, q̇; Mω) q̇)` with `τ̄ = ½ J(q) τ`. The Cholesky solve of D (condition
    /// number ≤ λmax/λmin ≤ 10) has relative error ≲ c · cond · ε, so the tolerance is
    /// `256 ε · (‖τ̄‖ + ‖C‖ ‖q̇‖) / λmin` plus the rounding of the Euler side.
    #[test]
    fn lagrangian_qddot_equals_euler(
        (m, m0) in any_inertia_and_m0(), q in unit_quat(), w in vec3(4.0), tau in vec3(10.0),
    ) {
        let model = Lagrangian::new(m, m0).expect("m0 in range");
        let qd = kinematics(&q, &w);
        let wd = euler_dynamics(&m, &w, &tau);
        let euler = (jmap(&qd) * w + jmap(&q) * wd) * 0.5;
        let h = m.matrix() * body_rate(&q, &qd);
        let lag = model.qddot(&q, &qd, &h, &tau_bar(&q, &tau));
        let c = model.c_plant(&q, &qd);
        prop_assert!(max_abs(&(c - model.c(&q, &qd, &h))) == 0.0);
        let scale = (tau_bar(&q, &tau).norm() + fro(&c) * qd.norm()) / m.lambda_min()
            + qd.norm() * w.norm()
            + wd.norm();
        prop_assert!(
            max_abs(&(lag - euler)) <= 256.0 * EPS * scale,
            "lagrange {lag:?} vs euler {euler:?} (diff {:e}, scale {scale:e})",
            max_abs(&(lag - euler))
        );
    }

    /// eq:bTau — `τ = 2 Jᵀ(q) τ̄` inverts `τ̄ = ½ J(q) τ` on S³ (property 3 of J), and
    /// `ω = 2 Jᵀ(q) q̇` inverts `q̇ = ½ J(q) ω`. The factors ½ and 2 are exact, so the error
    /// is that of `Jᵀ(q) J(q) = I3` applied to τ: a few ε ‖τ‖.
    #[test]
    fn tau_from_bar_inverts_tau_bar(q in unit_quat(), tau in vec3(10.0), w in vec3(5.0)) {
        prop_assert!(max_abs(&(tau_from_bar(&q, &tau_bar(&q, &tau)) - tau)) <= 16.0 * EPS * tau.norm());
        prop_assert!(max_abs(&(body_rate(&q, &kinematics(&q, &w)) - w)) <= 16.0 * EPS * w.norm());
        // τ̄ and q̇ are tangent.
        prop_assert!(q.dot(&tau_bar(&q, &tau)).abs() <= 16.0 * EPS * tau.norm());
    }

    /// The plant's generalized force is tangent: `qᵀ(D q̈ + C q̇) = qᵀ τ̄ = 0`, so the
    /// solution q̈ keeps ‖q‖ = 1 to second order: `qᵀ q̈ = −‖q̇‖²`.
    #[test]
    fn qddot_preserves_the_constraint(
        (m, m0) in any_inertia_and_m0(), q in unit_quat(), w in vec3(4.0), tau in vec3(10.0),
    ) {
        let model = Lagrangian::new(m, m0).expect("m0 in range");
        let qd = kinematics(&q, &w);
        let qdd = model.qddot(&q, &qd, &(m.matrix() * w), &tau_bar(&q, &tau));
        let scale = (tau.norm() + m.lambda_max() * w.norm_squared()) / m.lambda_min();
        prop_assert!((q.dot(&qdd) + qd.norm_squared()).abs() <= 256.0 * EPS * scale);
    }
}

#[test]
fn lagrangian_rejects_m0_out_of_range() {
    let m = common::paper_inertia();
    assert!(Lagrangian::new(m, m.lambda_min() * 0.99).is_err());
    assert!(Lagrangian::new(m, m.lambda_max() * 1.01).is_err());
    assert!(Lagrangian::new(m, f64::NAN).is_err());
    assert!(Lagrangian::new(m, 6.0).is_ok());
}

/// lem2 needs λmin(M) and λmax(M) (the admissible range of m0, and the bounds of D), and
/// `Inertia` must report them to round-off — also for an axisymmetric or nearly
/// axisymmetric body (two equal or close principal inertias, the common case in practice)
/// in a rotated frame.
///
/// Tolerance: the test matrices `R diag(a, b, c) Rᵀ` are built in floating point, so they
/// are the exact matrices perturbed by a symmetric E with ‖E‖ ≲ 8 ε λmax; by Weyl's theorem
/// their eigenvalues are within ‖E‖ of `a, b, c`. A backward-stable eigensolver adds another
/// few ε λmax, hence `64 ε λmax`.
///
/// This failed against the core of commit 4b675c2, whose closed-form trigonometric
/// `inertia::symmetric_eigenvalues` computes φ = acos(r)/3 with r = det(C)/2, and r → ±1 as
/// two eigenvalues merge, where acos has an infinite derivative. An O(ε) rounding error in r
/// becomes an eigenvalue error ≈ ε p²/gap (p the spread of the spectrum), saturating at
/// ≈ √ε p for an exactly repeated eigenvalue: ≈ 7·10⁻⁸ absolute (3·10⁷ ε relative to λmax)
/// for spec (1, 10, 10). nalgebra's `SymmetricEigen::try_new(m, ε, n)` (no std, no
/// allocation for a `Matrix3`) stays within 10 ε on the same matrices.
#[test]
fn lem2_inertia_eigenvalues_accurate_for_near_repeated_spectra() {
    use geosmc::s3::rotation;
    use nalgebra::{Matrix3, Vector3};
    // Rigid bodies' spectra (λ3 ≤ λ1 + λ2), with a repeated or nearly repeated pair at
    // either end; the flat plates (equality) included.
    let spectra = [
        [5.0, 5.0, 10.0],
        [1.0, 10.0, 10.0],
        [3.6, 3.6, 7.2],
        [5.0, 5.0 + 1e-4, 10.0],
        [1.0, 10.0 - 1e-3, 10.0],
    ];
    let mut worst = 0.0f64;
    let mut worst_case = None;
    for k in 0..200 {
        let a = k as f64 * 0.37;
        let q =
            Vector4::new(a.cos(), (1.3 * a).sin(), (0.7 * a).cos(), (2.1 * a).sin()).normalize();
        let r = rotation(&q);
        for spectrum in spectra {
            let m = r * Matrix3::from_diagonal(&Vector3::from(spectrum)) * r.transpose();
            let m = (m + m.transpose()) * 0.5;
            let inertia = geosmc::Inertia::new(m).expect("SPD");
            let ev = (inertia.lambda_min(), inertia.lambda_max());
            let err = (ev.0 - spectrum[0]).abs().max((ev.1 - spectrum[2]).abs()) / spectrum[2];
            if err > worst {
                worst = err;
                worst_case = Some((spectrum, q, ev));
            }
        }
    }
    assert!(
        worst <= 64.0 * EPS,
        "relative eigenvalue error {worst:e} (= {:.0} ε) at (spectrum, q, (λmin, λmax)) = {worst_case:?}",
        worst / EPS
    );
}

/// The user-visible consequence of the defect above: lem2 admits `m0 = λmax(M)`, but for
/// `M = diag(1, 9.999, 10)` with a 10⁻¹² off-diagonal entry (true eigenvalues 1, 9.999, 10
/// to within 10⁻²¹) the core reports λmax = 9.999999999997005 (1350 ε low) and
/// `Lagrangian::new(M, 10)` returns `M0OutOfRange`, beyond `check_m0`'s slack of 1000 ε.
/// (Failed against the core of commit 4b675c2; see the test above.)
#[test]
fn lem2_admits_m0_at_the_ends_of_a_nearly_axisymmetric_spectrum() {
    use nalgebra::Matrix3;
    let mut m = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 9.999, 10.0));
    m[(0, 1)] = 1e-12;
    m[(1, 0)] = 1e-12;
    let inertia = geosmc::Inertia::new(m).expect("SPD");
    assert!(
        Lagrangian::new(inertia, 1.0).is_ok(),
        "m0 = λmin(M) = 1 refused; core λmin = {:.17}",
        inertia.lambda_min()
    );
    assert!(
        Lagrangian::new(inertia, 10.0).is_ok(),
        "m0 = λmax(M) = 10 refused; core λmax = {:.17}",
        inertia.lambda_max()
    );
}
