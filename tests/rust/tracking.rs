//! The intrinsic tracking error (eq:gErr, eq:qErr, eq:qErrp) and the error model
//! eq:ER-model with eq:Cveps, eq:w, eq:bTff and eq:Tff.
//!
//! Inputs: q, q_d ∈ S³; ω, ω_d with entries in [−1, 1] rad/s; ω̇_d entries in [−0.5, 0.5]
//! rad/s²; τ entries in [−2, 2] N m; M either eq:M or random SPD with eigenvalues in
//! [1, 10]; m0 ∈ [λmin(M), λmax(M)].

use crate::common;

use common::{EPS, any_inertia_and_m0, max_abs, unit_quat, vec3};
use geosmc::lagrange::Lagrangian;
use geosmc::plant::{euler_dynamics, kinematics, pack};
use geosmc::rk4::rk4_step;
use geosmc::s3::{conj, identity, jmap, qmat, wmat};
use geosmc::tracking::group_error;
use geosmc::{Inertia, System, TrackingError, Ts3, Ts3Element};
use nalgebra::{Matrix3, SVector, Vector3, Vector4};
use proptest::prelude::*;

/// A random state, desired motion and torque.
#[derive(Clone, Debug)]
struct Case {
    m: Inertia<f64>,
    m0: f64,
    q: Vector4<f64>,
    w: Vector3<f64>,
    q_d: Vector4<f64>,
    w_d: Vector3<f64>,
    w_d_dot: Vector3<f64>,
    tau: Vector3<f64>,
}

fn case() -> impl Strategy<Value = Case> {
    (
        any_inertia_and_m0(),
        unit_quat(),
        vec3(1.0),
        unit_quat(),
        vec3(1.0),
        vec3(0.5),
        vec3(2.0),
    )
        .prop_map(|((m, m0), q, w, q_d, w_d, w_d_dot, tau)| Case {
            m,
            m0,
            q,
            w,
            q_d,
            w_d,
            w_d_dot,
            tau,
        })
}

/// `q̈_e` of the true error, analytically: ω̇ from Euler's equations with the true M,
/// `ω̇_e = ω̇ + ω_e × v − Rᵀ(q_e) ω̇_d` (since `d/dt Rᵀ(q_e) = −ω_e^ Rᵀ(q_e)`), and
/// `q̈_e = ½ J(q̇_e) ω_e + ½ J(q_e) ω̇_e`. Also returns ω̇ and ω̇_e.
fn qddot_e(c: &Case, te: &TrackingError<f64>) -> (Vector4<f64>, Vector3<f64>, Vector3<f64>) {
    let w_dot = euler_dynamics(&c.m, &c.w, &c.tau);
    let we_dot = w_dot + te.omega_e.cross(&te.v) - te.rt * c.w_d_dot;
    let qdd = (jmap(&te.qdot_e) * te.omega_e + jmap(&te.q_e) * we_dot) * 0.5;
    (qdd, w_dot, we_dot)
}

proptest! {
    /// eq:ER-model holds for the true error: `D(q_e) q̈_e + C(q_e, q̇_e; w_r) q̇_e = ½ J(q_e) τ_c`.
    ///
    /// Tolerance: both sides are O(1)-term sums of products, each evaluated to a relative
    /// accuracy of a few ε; the one solve in q̈_e is `ω̇ = M⁻¹(…)`, which loses at most a
    /// factor cond(M) ≤ 10. So the residual is ≲ c ε · scale with `scale` the sum of the
    /// magnitudes of every term that enters (D q̈_e, C q̇_e, τ_c's three terms, and
    /// λmax(M) times the terms of ω̇_e, with ω̇'s terms amplified by 1/λmin(M)), and
    /// c = 256 covers the ≤ 16-term inner products of the 4×4 and 4×3 products with
    /// margin (over 2000 random cases the worst residual was 0.43 ε · scale). Flipping the
    /// sign of the `(tr(M) I − 2M) v` term of w_r, or reading eq:Tff's `S(Mv) v` as
    /// `v × (Mv)`, gave residuals ≥ 3·10¹¹ ε · scale in every one of those cases.
    #[test]
    fn error_model_holds_for_the_true_error(c in case()) {
        let model = Lagrangian::new(c.m, c.m0).expect("m0 in range");
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        let (qdd, _, _) = qddot_e(&c, &te);
        let w_r = te.w_r(&c.m);
        let d = model.d(&te.q_e);
        let cm = model.c(&te.q_e, &te.qdot_e, &w_r);
        let tau_c = te.tau_c(&c.m, &c.tau, &c.w_d_dot);
        let lhs = d * qdd + cm * te.qdot_e;
        let rhs = jmap(&te.q_e) * tau_c * 0.5;

        let (lmin, lmax) = (c.m.lambda_min(), c.m.lambda_max());
        let mw = c.m.matrix() * c.w;
        let w_dot_terms = (mw.norm() * c.w.norm() + c.tau.norm()) / lmin;
        let we_dot_terms = w_dot_terms + te.omega_e.norm() * te.v.norm() + c.w_d_dot.norm();
        let qdd_terms = te.qdot_e.norm() * te.omega_e.norm() + we_dot_terms;
        let tau_c_terms = (c.m.matrix() * te.v).norm() * te.v.norm()
            + lmax * c.w_d_dot.norm()
            + c.tau.norm();
        let scale = lmax * qdd_terms + cm.norm() * te.qdot_e.norm() + tau_c_terms;
        let res = max_abs(&(lhs - rhs));
        prop_assert!(
            res <= 256.0 * EPS * scale,
            "residual {res:e} vs scale {scale:e}: lhs {lhs:?} rhs {rhs:?}"
        );
    }

    /// The basis of eq:w (`docs/conventions.md`): `Mᵀ(a × b) + (M a) × b + a × (M b) = tr(M) (a × b)` for
    /// symmetric M. Each side is a few 3-term products of magnitude ≤ λmax |a||b|.
    #[test]
    fn trace_identity_behind_w_r((m, _) in any_inertia_and_m0(), a in vec3(2.0), b in vec3(2.0)) {
        let mm = m.matrix();
        let lhs = mm.transpose() * a.cross(&b) + (mm * a).cross(&b) + a.cross(&(mm * b));
        let rhs = a.cross(&b) * mm.trace();
        prop_assert!(max_abs(&(lhs - rhs)) <= 64.0 * EPS * mm.norm() * a.norm() * b.norm());
    }

    /// eq:Tff solved for τ: `applied_torque` inverts `tau_c` both ways. The two maps add and
    /// subtract the same two computed terms, so the only error is the rounding of those
    /// additions: a few ε times the sum of the magnitudes.
    #[test]
    fn applied_torque_inverts_tau_c(c in case(), tau_c in vec3(5.0)) {
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        let scale = (c.m.matrix() * te.v).norm() * te.v.norm()
            + c.m.lambda_max() * c.w_d_dot.norm()
            + c.tau.norm()
            + tau_c.norm();
        let back = te.applied_torque(&c.m, &te.tau_c(&c.m, &c.tau, &c.w_d_dot), &c.w_d_dot);
        prop_assert!(max_abs(&(back - c.tau)) <= 16.0 * EPS * scale);
        let fwd = te.tau_c(&c.m, &te.applied_torque(&c.m, &tau_c, &c.w_d_dot), &c.w_d_dot);
        prop_assert!(max_abs(&(fwd - tau_c)) <= 16.0 * EPS * scale);
    }

    /// q̇_e is tangent at q_e (`q_eᵀ q̇_e = 0`, App. A property 2 of J), q_e is unit, and the
    /// stored `v` and `Rᵀ(q_e)` are consistent with ω_e.
    #[test]
    fn error_is_on_the_tangent_bundle(c in case()) {
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        prop_assert!((te.q_e.norm() - 1.0).abs() <= 8.0 * EPS);
        prop_assert!(te.q_e.dot(&te.qdot_e).abs() <= 16.0 * EPS * te.omega_e.norm());
        prop_assert!(max_abs(&(te.omega_e + te.v - c.w)) <= 8.0 * EPS * (c.w.norm() + te.v.norm()));
        prop_assert!(max_abs(&(te.rt * te.rt.transpose() - Matrix3::identity())) <= 32.0 * EPS);
    }

    /// eq:gErr — the first component of `g_d⁻¹ · g` is `q_e = Qᵀ(q_d) q` (both are the
    /// Hamilton product q_d* ⊗ q of unit quaternions: a few ε), and its second component is
    /// eq:gErr's `p_e`.
    #[test]
    fn group_error_matches_q_e(c in case(), l in 0.01..=10.0f64) {
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        let qdot = kinematics(&c.q, &c.w);
        let qdot_d = kinematics(&c.q_d, &c.w_d);
        let ts3 = Ts3::new(l).unwrap();
        let ge = group_error(&ts3, &Ts3Element::new(c.q, qdot), &Ts3Element::new(c.q_d, qdot_d));
        prop_assert!(max_abs(&(ge.q - te.q_e)) <= 8.0 * EPS);
        // eq:gErr written out.
        let qdi = conj(&c.q_d);
        let one = identity::<f64>();
        let p_e = qmat(&qdi) * qdot
            + wmat(&c.q) * conj(&qdot_d)
            + qmat(&qdi) * (c.q * c.q[0] - one) * l
            + wmat(&c.q) * (qdi * c.q_d[0] - one) * l
            - (qmat(&qdi) * c.q * c.q_d.dot(&c.q) - one) * l;
        let scale = (1.0 + l) * (1.0 + qdot.norm() + qdot_d.norm());
        prop_assert!(max_abs(&(ge.p - p_e)) <= 64.0 * EPS * scale);
    }

    /// eq:qErrp — `q̇_e = Q(q_d⁻¹) q̇ + W(q) (q̇_d)*` equals `½ J(q_e) ω_e` (`qdot_e`).
    #[test]
    fn qdot_e_matches_eq_q_err_p(c in case()) {
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        let qdot = kinematics(&c.q, &c.w);
        let qdot_d = kinematics(&c.q_d, &c.w_d);
        let formula = qmat(&conj(&c.q_d)) * qdot + wmat(&c.q) * conj(&qdot_d);
        let scale = c.w.norm() + c.w_d.norm();
        prop_assert!(max_abs(&(formula - te.qdot_e)) <= 32.0 * EPS * scale);
    }
}

/// The true motion: the body under a constant τ and the desired attitude under
/// `ω_d(t) = ω_d(0) + t ω̇_d`. State `[q, ω, q_d] ∈ ℝ¹¹`.
struct TrueMotion {
    m: Inertia<f64>,
    tau: Vector3<f64>,
    w_d0: Vector3<f64>,
    w_d_dot: Vector3<f64>,
}

impl TrueMotion {
    fn w_d(&self, t: f64) -> Vector3<f64> {
        self.w_d0 + self.w_d_dot * t
    }

    /// `q̇_e` at the state x and time t.
    fn qdot_e(&self, t: f64, x: &SVector<f64, 11>) -> Vector4<f64> {
        let q: Vector4<f64> = x.fixed_rows::<4>(0).into_owned();
        let w: Vector3<f64> = x.fixed_rows::<3>(4).into_owned();
        let q_d: Vector4<f64> = x.fixed_rows::<4>(7).into_owned();
        TrackingError::new(&q, &w, &q_d, &self.w_d(t)).qdot_e
    }
}

impl System<f64, 11> for TrueMotion {
    fn rhs(&self, t: f64, x: &SVector<f64, 11>) -> SVector<f64, 11> {
        let q: Vector4<f64> = x.fixed_rows::<4>(0).into_owned();
        let w: Vector3<f64> = x.fixed_rows::<3>(4).into_owned();
        let q_d: Vector4<f64> = x.fixed_rows::<4>(7).into_owned();
        let head: SVector<f64, 7> =
            pack(&kinematics(&q, &w), &euler_dynamics(&self.m, &w, &self.tau));
        pack(&head, &kinematics(&q_d, &self.w_d(t)))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Cross-check of the analytic q̈_e against a central difference of q̇_e along the true
    /// trajectory: `(q̇_e(h) − q̇_e(−h)) / 2h` with the states at ±h from one RK4 step of
    /// ±h (local error O(h⁵) ≈ 10⁻²⁵, negligible).
    ///
    /// Tolerance: the truncation error of the central difference is `h²/6 |d³q̇_e/dt³|`.
    /// A calibration run over 2000 random cases at h = 10⁻³ gave a worst relative error
    /// `|FD − q̈_e| / (1 + |q̈_e|)` of 1.8·10⁻⁶, i.e. `|q_e⁽⁴⁾| ≲ 10 (1 + |q̈_e|)` for these
    /// input ranges; at h = 10⁻⁵ the truncation is therefore ≲ 2·10⁻¹⁰ (relative). Rounding
    /// adds ≈ (a few ε in the states at ±h) / h ≈ 10⁻¹⁰. The worst observed value at
    /// h = 10⁻⁵ was 3.4·10⁻¹⁰, so 10⁻⁸ (1 + |q̈_e|) leaves a 30× margin while still
    /// resolving q̈_e to 8 digits (a wrong term in ω̇_e, e.g. the sign of `ω_e × v`, is O(1)).
    #[test]
    fn qddot_e_matches_finite_difference(c in case()) {
        let sys = TrueMotion { m: c.m, tau: c.tau, w_d0: c.w_d, w_d_dot: c.w_d_dot };
        let x0: SVector<f64, 11> = pack(&pack::<f64, 4, 3, 7>(&c.q, &c.w), &c.q_d);
        let h = 1e-5;
        let xp = rk4_step(&sys, 0.0, &x0, h);
        let xm = rk4_step(&sys, 0.0, &x0, -h);
        let fd = (sys.qdot_e(h, &xp) - sys.qdot_e(-h, &xm)) / (2.0 * h);
        let te = TrackingError::new(&c.q, &c.w, &c.q_d, &c.w_d);
        prop_assert!(max_abs(&(te.qdot_e - sys.qdot_e(0.0, &x0))) == 0.0);
        let (qdd, _, _) = qddot_e(&c, &te);
        let err = max_abs(&(fd - qdd));
        prop_assert!(err <= 1e-8 * (1.0 + qdd.norm()), "FD {fd:?} vs analytic {qdd:?} ({err:e})");
    }
}
