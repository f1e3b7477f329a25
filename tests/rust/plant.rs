//! The rigid-body plant in its two forms (eq:KinQ + eq:DynB, and eq:EL-model), and the RK4
//! integrator: agreement of the two forms, observed order, conservation laws, the unit-norm
//! projection over a long run, and the `f32` instantiation.
//!
//! These are deterministic runs (no proptest): each is a long trajectory whose cost is the
//! number of steps, not the number of cases.

use crate::common;

use common::{EPS, paper_inertia, paper_m};
use geosmc::lagrange::{Lagrangian, body_rate};
use geosmc::plant::{EulerPlant, LagrangePlant, kinematics, pack};
use geosmc::s3::rotation;
use geosmc::{Inertia, RigidBody, Rk4};
use nalgebra::{Matrix3, SVector, Vector3, Vector4};

/// Table 1's initial attitude `q(0) = [0, ū]`, `ū = [1, 2, 3]/‖[1, 2, 3]‖`.
fn q_table1() -> Vector4<f64> {
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    Vector4::new(0.0, u[0], u[1], u[2])
}

/// A tumbling initial rate, |ω| ≈ 1 rad/s, with a component on every principal axis.
fn omega0() -> Vector3<f64> {
    Vector3::new(0.4, -0.7, 0.6)
}

/// A simple time-varying torque (N m), held over each step by the caller.
fn torque(t: f64) -> Vector3<f64> {
    Vector3::new(0.3 * (0.5 * t).sin(), -0.2 * (0.3 * t).cos(), 0.1)
}

fn split7(x: &SVector<f64, 7>) -> (Vector4<f64>, Vector3<f64>) {
    (
        x.fixed_rows::<4>(0).into_owned(),
        x.fixed_rows::<3>(4).into_owned(),
    )
}

fn split8(x: &SVector<f64, 8>) -> (Vector4<f64>, Vector4<f64>) {
    (
        x.fixed_rows::<4>(0).into_owned(),
        x.fixed_rows::<4>(4).into_owned(),
    )
}

/// Integrates Euler's equations and the Lagrangian model side by side over 10 s
/// (dt = 1 ms, RK4 with renormalization), with the same torque held over each step, and
/// returns the largest differences in q and in ω = 2Jᵀ(q)q̇ over the run.
fn euler_vs_lagrange(tau_of_t: impl Fn(f64) -> Vector3<f64>) -> (f64, f64) {
    let m = paper_inertia();
    let model = Lagrangian::new(m, 6.0).expect("m0 = 6 is in range");
    let rk4 = Rk4 { renormalize: true };
    let (dt, steps) = (1e-3, 10_000);
    let (q0, w0) = (q_table1(), omega0());
    let mut xe: SVector<f64, 7> = pack(&q0, &w0);
    let mut xl: SVector<f64, 8> = pack(&q0, &kinematics(&q0, &w0));
    let (mut dq, mut dw) = (0.0f64, 0.0f64);
    for k in 0..steps {
        let t = k as f64 * dt;
        let tau = tau_of_t(t);
        xe = rk4.step(&EulerPlant { inertia: m, tau }, t, &xe, dt);
        xl = rk4.step(&LagrangePlant { model, tau }, t, &xl, dt);
        let (qe, we) = split7(&xe);
        let (ql, qdl) = split8(&xl);
        dq = dq.max((qe - ql).amax());
        dw = dw.max((we - body_rate(&ql, &qdl)).amax());
    }
    (dq, dw)
}

/// Tolerance for `euler_vs_lagrange`. The two forms are the same ODE on S³ (checked to
/// round-off in lagrange_props.rs), written in different coordinates, so each RK4 solution
/// differs from the exact one by its own global truncation error `C T dt⁴` plus rounding.
/// `rk4_observed_order_is_four` measures `C ≈ 4·10⁻⁴` for this body (error 7.8·10⁻¹⁰ at
/// dt = 0.025 over 5 s), so the truncation error here is ≈ 4·10⁻⁴ · 10 · 10⁻¹² ≈ 4·10⁻¹⁵.
/// Rounding dominates: each step perturbs the O(1) state by a few ε, so N = 10⁴ steps give
/// at most ≈ 10⁴ · 4 ε ≈ 10⁻¹¹ (linear worst case; ≈ 10⁻¹³ is observed), and perturbations
/// of a torque-free or gently driven body grow at most linearly, by a factor ≲ 10 over 10 s.
/// Hence 10⁻¹⁰. A modelling error (a wrong term in C or D) changes q̈ by O(1) and the
/// trajectories by ≫ 10⁻³ over 10 s.
const EULER_VS_LAGRANGE_TOL: f64 = 1e-10;

#[test]
fn euler_and_lagrange_agree_under_constant_torque() {
    let (dq, dw) = euler_vs_lagrange(|_| Vector3::new(0.1, -0.2, 0.3));
    assert!(dq <= EULER_VS_LAGRANGE_TOL, "max |Δq| = {dq:e}");
    assert!(dw <= EULER_VS_LAGRANGE_TOL, "max |Δω| = {dw:e}");
}

#[test]
fn euler_and_lagrange_agree_under_time_varying_torque() {
    let (dq, dw) = euler_vs_lagrange(torque);
    assert!(dq <= EULER_VS_LAGRANGE_TOL, "max |Δq| = {dq:e}");
    assert!(dw <= EULER_VS_LAGRANGE_TOL, "max |Δω| = {dw:e}");
}

#[test]
fn euler_and_lagrange_agree_torque_free() {
    let (dq, dw) = euler_vs_lagrange(|_| Vector3::zeros());
    assert!(dq <= EULER_VS_LAGRANGE_TOL, "max |Δq| = {dq:e}");
    assert!(dw <= EULER_VS_LAGRANGE_TOL, "max |Δω| = {dw:e}");
}

/// The torque-free body integrated over [0, T] with a fixed step and no projection.
fn torque_free(dt: f64, t_end: f64) -> SVector<f64, 7> {
    let plant = EulerPlant {
        inertia: paper_inertia(),
        tau: Vector3::zeros(),
    };
    let rk4 = Rk4 { renormalize: false };
    let n = (t_end / dt).round() as usize;
    assert!((n as f64 * dt - t_end).abs() < 1e-12, "dt must divide T");
    let mut x = pack(&q_table1(), &omega0());
    for k in 0..n {
        x = rk4.step(&plant, k as f64 * dt, &x, dt);
    }
    x
}

/// RK4 has order 4: with T = 5 s, |ω| ≈ 1 rad/s and dt ∈ {0.1, 0.05, 0.025} the global
/// errors are ≈ 2·10⁻⁷, 10⁻⁸, 8·10⁻¹⁰, far above round-off (N ε ≲ 10⁻¹³; the reference run
/// has N = 3200 steps), and the step is small enough
/// against the body's time scale (≈ 1 s) to be in the asymptotic regime. The observed order
/// is measured twice: against a reference at dt = 0.025/16 (whose own error is 16⁴ ≈ 6·10⁴
/// times smaller than at 0.025), and by Richardson from the three runs alone.
#[test]
fn rk4_observed_order_is_four() {
    let t_end = 5.0;
    let dts = [0.1, 0.05, 0.025];
    let reference = torque_free(0.025 / 16.0, t_end);
    let sols: Vec<_> = dts.iter().map(|&dt| torque_free(dt, t_end)).collect();
    let errs: Vec<f64> = sols.iter().map(|x| (x - reference).norm()).collect();
    for e in &errs {
        assert!(
            *e > 1e6 * EPS,
            "error {e:e} too close to round-off to measure an order"
        );
    }
    for i in 0..2 {
        let p = (errs[i] / errs[i + 1]).log2();
        assert!(
            (p - 4.0).abs() <= 0.25,
            "order vs reference {p} (errors {errs:?})"
        );
    }
    let p_rich = ((sols[0] - sols[1]).norm() / (sols[1] - sols[2]).norm()).log2();
    assert!((p_rich - 4.0).abs() <= 0.25, "Richardson order {p_rich}");
}

/// The torque-free body conserves the kinetic energy ½ωᵀMω and the inertial angular
/// momentum R(q) M ω. Over 10 s at dt = 1 ms, RK4's global truncation error is
/// ≈ C T dt⁴ ≈ 4·10⁻¹⁵ (C measured in `rk4_observed_order_is_four`), rounding adds at most
/// ≈ N · 4 ε ≈ 10⁻¹¹ (≈ 10⁻¹⁴ is observed), and the projection of q onto S³ only removes an
/// O(dt⁵) normal component. The bound 10⁻¹⁰ (the required one) is 10× the worst case.
#[test]
fn energy_and_momentum_are_conserved() {
    let m = paper_inertia();
    let mm = paper_m();
    let body = RigidBody::new(m);
    let (mut q, mut w) = (q_table1(), omega0());
    let energy = |w: &Vector3<f64>| 0.5 * w.dot(&(mm * w));
    let momentum = |q: &Vector4<f64>, w: &Vector3<f64>| rotation(q) * (mm * w);
    let (e0, l0) = (energy(&w), momentum(&q, &w));
    let (mut de, mut dl) = (0.0f64, 0.0f64);
    for _ in 0..10_000 {
        (q, w) = body.step(&q, &w, &Vector3::zeros(), 1e-3);
        de = de.max((energy(&w) - e0).abs() / e0);
        dl = dl.max((momentum(&q, &w) - l0).norm() / l0.norm());
    }
    assert!(de <= 1e-10, "relative energy drift {de:e}");
    assert!(dl <= 1e-10, "relative momentum drift {dl:e}");
}

/// After 10⁶ renormalized steps q is still unit to 10⁻¹²: each step ends with
/// `normalize`, whose result has |‖q‖ − 1| ≤ a few ε, so the error cannot accumulate.
/// (About 10 s in a debug build; 10⁶ steps of 1 ms = 1000 s of tumbling.)
#[test]
fn renormalized_norm_stays_one_over_a_million_steps() {
    let body = RigidBody::new(paper_inertia());
    let (mut q, mut w) = (q_table1(), omega0() * 2.0);
    let mut worst = 0.0f64;
    for k in 0..1_000_000u32 {
        (q, w) = body.step(&q, &w, &Vector3::zeros(), 1e-3);
        if k % 1000 == 0 {
            worst = worst.max((q.norm() - 1.0).abs());
        }
    }
    worst = worst.max((q.norm() - 1.0).abs());
    assert!(worst < 1e-12, "|‖q‖ − 1| = {worst:e}");
    assert!(w.iter().all(|v| v.is_finite()));
}

/// Without renormalization the norm drifts (RK4 does not preserve quadratic invariants),
/// which is why the projection exists: a sanity check that the test above is not vacuous.
#[test]
fn unprojected_norm_drifts_measurably() {
    let x = torque_free(0.05, 5.0);
    let drift = (x.fixed_rows::<4>(0).norm() - 1.0).abs();
    assert!(drift > 1e-12, "drift {drift:e}");
}

/// The core is generic over the scalar: an `f32` body agrees with the `f64` one over 1 s.
/// f32 has ε ≈ 1.2·10⁻⁷; 1000 steps accumulate at most ≈ 1000 · 4 ε ≈ 5·10⁻⁴ in the worst
/// (linear) case, ≈ √1000 · 4 ε ≈ 1.5·10⁻⁵ typically, and the rounding of M and of the
/// initial state to f32 (≈ 6·10⁻⁸ relative) grows by at most e^{L T} = O(1) over 1 s.
/// The tolerance is the worst-case 5·10⁻⁴.
#[test]
fn f32_agrees_with_f64_over_a_short_run() {
    let m64 = paper_m();
    let m32: Matrix3<f32> = m64.cast();
    let b64 = RigidBody::new(paper_inertia());
    let b32 = RigidBody::new(Inertia::<f32>::new(m32).expect("eq:M in f32"));
    let (mut q64, mut w64) = (q_table1(), omega0());
    let (mut q32, mut w32): (Vector4<f32>, Vector3<f32>) = (q64.cast(), w64.cast());
    for k in 0..1000 {
        let tau = torque(k as f64 * 1e-3);
        (q64, w64) = b64.step(&q64, &w64, &tau, 1e-3);
        (q32, w32) = b32.step(&q32, &w32, &tau.cast(), 1e-3f32);
    }
    let dq = (q32.cast::<f64>() - q64).amax();
    let dw = (w32.cast::<f64>() - w64).amax();
    assert!(dq <= 5e-4, "f32 vs f64: |Δq| = {dq:e}");
    assert!(dw <= 5e-4, "f32 vs f64: |Δω| = {dw:e}");
    assert!((q32.norm() - 1.0).abs() <= 4.0 * f32::EPSILON);

    // The Lagrangian plant instantiates in f32 as well.
    let model = Lagrangian::<f32>::new(Inertia::new(m32).expect("eq:M"), 6.0).expect("m0");
    let plant = LagrangePlant {
        model,
        tau: Vector3::new(0.1f32, -0.2, 0.3),
    };
    let q0: Vector4<f32> = q_table1().cast();
    let mut x: SVector<f32, 8> = pack(&q0, &kinematics(&q0, &omega0().cast()));
    for k in 0..100 {
        x = Rk4::default().step(&plant, k as f32 * 1e-3, &x, 1e-3);
    }
    assert!(x.iter().all(|v| v.is_finite()));
    assert!((x.fixed_rows::<4>(0).norm() - 1.0).abs() <= 4.0 * f32::EPSILON);
}
