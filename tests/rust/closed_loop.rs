//! Trajectory tests of §4–§5: lem5, lem6, thm1, Remark 1 (corrected), the two plant forms in
//! closed loop, and seeded noise.

use crate::common;

use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::plant::{euler_dynamics, kinematics, pack};
use geosmc::rk4::{System, rk4_step};
use geosmc::s3::{exp, identity, qmul};
use geosmc::vehicle::Vehicle;
use geosmc::*;
use nalgebra::{Matrix4, SVector, Vector3, Vector4};

fn table1_q0() -> Vector4<f64> {
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    Vector4::new(0.0, u[0], u[1], u[2])
}

const OMEGA_D: Vector3<f64> = Vector3::new(0.0, 0.0, 0.1);

fn gsmc(k_r: Matrix4<f64>, mode: SignMode) -> Gsmc<f64> {
    let model = Lagrangian::new(common::paper_inertia(), 6.0).unwrap();
    Gsmc::new(model, 0.1, k_r)
        .and_then(|g| g.with_sign_mode(mode, 0.1))
        .unwrap()
}

/// The sliding variable of a sample (every law of these tests has one).
fn s_of(x: &Sample<f64>) -> Vector4<f64> {
    x.diagnostics.s.expect("a law with a sliding variable")
}

/// A non-diagonal symmetric positive-definite K_r (Gershgorin: every row is diagonally
/// dominant, so its eigenvalues lie in [1.6, 4.2]); its λmin is computed in the test.
fn k_r_full() -> Matrix4<f64> {
    Matrix4::new(
        3.0, 0.5, 0.0, 0.2, //
        0.5, 2.5, 0.3, 0.0, //
        0.0, 0.3, 3.5, 0.4, //
        0.2, 0.0, 0.4, 2.8,
    )
}

struct Keep(Vec<Sample<f64>>);
impl Recorder<f64> for Keep {
    fn record(&mut self, s: &Sample<f64>) {
        self.0.push(*s);
    }
}

fn options(dt: f64, t_final: f64) -> Options<f64> {
    Options::from_duration(t_final, dt).unwrap()
}

/// Runs the sampled-data loop (`docs/decisions.md`) of Table 1 from `(q0, ω0)` with `q_d(0) = 1̄`.
fn sampled<C: Controller<f64> + ?Sized, P: Vehicle<f64>>(
    plant: &P,
    c: &mut C,
    q0: &Vector4<f64>,
    w0: &Vector3<f64>,
    opts: Options<f64>,
) -> Vec<Sample<f64>> {
    let reference = Reference::new(identity(), Profile::constant(OMEGA_D).unwrap()).unwrap();
    let mut rec = Keep(Vec::with_capacity(opts.recorded_samples()));
    run(plant, c, &reference, q0, w0, &opts, &mut rec).expect("finite run");
    rec.0
}

/// The GSMC as a continuous feedback law inside the ODE (no sample-and-hold), for the
/// constant ω_d of Table 1 with `q_d(t) = exp(t ω_d)`: the closed loop of lem6 itself.
struct Continuous {
    c: Gsmc<f64>,
    m: Inertia<f64>,
}

impl Continuous {
    fn error(&self, t: f64, x: &SVector<f64, 7>) -> TrackingError<f64> {
        let q: Vector4<f64> = x.fixed_rows::<4>(0).into_owned();
        let w: Vector3<f64> = x.fixed_rows::<3>(4).into_owned();
        TrackingError::new(&q, &w, &exp(&(OMEGA_D * t)), &OMEGA_D)
    }
}

impl System<f64, 7> for Continuous {
    fn rhs(&self, t: f64, x: &SVector<f64, 7>) -> SVector<f64, 7> {
        let q: Vector4<f64> = x.fixed_rows::<4>(0).into_owned();
        let w: Vector3<f64> = x.fixed_rows::<3>(4).into_owned();
        let (tau, _) = self.c.law(&self.error(t, x), &Vector3::zeros());
        pack(&kinematics(&q, &w), &euler_dynamics(&self.m, &w, &tau))
    }
}

fn lambda_min_4(k: &Matrix4<f64>) -> f64 {
    k.symmetric_eigenvalues().min()
}

/// lem6 in continuous time: `‖s(t)‖ ≤ (λmax(M)/λmin(M))^½ ‖s(0)‖ e^{−λmin(K_r) t/λmax(M)}` at
/// every step of 1 ms over 100 s, for K_r = 3 I4 and for a non-diagonal K_r.
#[test]
fn lem6_bound_holds_along_the_continuous_closed_loop() {
    let m = common::paper_inertia();
    for k_r in [Matrix4::identity() * 3.0, k_r_full()] {
        let sys = Continuous {
            c: gsmc(k_r, SignMode::None),
            m,
        };
        let rate = lambda_min_4(&k_r) / m.lambda_max();
        let factor = (m.lambda_max() / m.lambda_min()).sqrt();
        let mut x = pack::<f64, 4, 3, 7>(&table1_q0(), &Vector3::zeros());
        let s0 = sys.c.s_of(&sys.error(0.0, &x)).norm();
        let dt = 1e-3;
        for k in 1..=100_000 {
            x = rk4_step(&sys, (k - 1) as f64 * dt, &x, dt);
            let t = k as f64 * dt;
            let s = sys.c.s_of(&sys.error(t, &x)).norm();
            let bound = factor * s0 * (-rate * t).exp();
            // s is formed from O(1) quantities, each rounded to ~1e-16, so it has an absolute
            // floor of a few 1e-16 that the bound (≈ 1e-15 at 100 s) eventually meets.
            assert!(s <= bound + 1e-14, "t = {t}: ‖s‖ = {s:e} > bound {bound:e}");
        }
    }
}

fn max_excess(rec: &[Sample<f64>], rate: f64, factor: f64) -> (f64, Option<f64>) {
    let s0 = s_of(&rec[0]).norm();
    let mut worst = 0.0_f64;
    let mut first = None;
    for x in rec {
        let excess = s_of(x).norm() - factor * s0 * (-rate * x.t).exp();
        if excess > 0.0 && first.is_none() {
            first = Some(x.t);
        }
        worst = worst.max(excess);
    }
    (worst, first)
}

/// lem6 along the sampled-data loop of `simulate` (dt = 1 ms): the bound holds until ‖s‖
/// reaches the floor that the zero-order hold leaves (≈ 1e-7 here, where the bound has
/// fallen by 6 orders), and the excess beyond the bound vanishes as dt → 0.
#[test]
fn lem6_bound_along_the_sampled_data_loop_up_to_the_hold_floor() {
    let m = common::paper_inertia();
    let rate = 3.0 / m.lambda_max();
    let factor = (m.lambda_max() / m.lambda_min()).sqrt();
    let mut excess = Vec::new();
    for dt in [1e-3, 5e-4] {
        let mut c = gsmc(Matrix4::identity() * 3.0, SignMode::None);
        let rec = sampled(
            &RigidBody::new(m),
            &mut c,
            &table1_q0(),
            &Vector3::zeros(),
            options(dt, 100.0),
        );
        let (worst, first) = max_excess(&rec, rate, factor);
        if dt == 1e-3 {
            // Before 40 s the bound holds strictly at every recorded step.
            assert!(
                first.is_none_or(|t| t > 40.0),
                "bound broken at t = {first:?}"
            );
            // What remains is at most 1e-6 of ‖s(0)‖: a floor of the hold, not a trend.
            assert!(worst < 1e-6 * s_of(&rec[0]).norm(), "excess {worst:e}");
        }
        excess.push(worst);
    }
    // Halving dt must at least halve the excess (it is the hold's error, O(dt) or better).
    assert!(
        excess[1] < 0.5 * excess[0],
        "excess {excess:?} does not shrink with dt"
    );
}

/// lem5: started on H (s = 0), the loop stays near H and `V = 1 − q0,e` obeys
/// `V̇ = −λ(1 + q0,e) V`, whose solution is `V(t) = 2 V0 / (V0 + (2 − V0) e^{2λt})`.
#[test]
fn lem5_sliding_on_h_follows_the_reduced_dynamics() {
    let m = common::paper_inertia();
    let lam = 0.1;
    // q_e(0) with q0,e = 0.3 and q̇_e(0) = −λ(q0,e q_e − 1̄), so s(0) = 0; q_d(0) = 1̄.
    let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
    let half = 0.3_f64.acos();
    let qe0 = Vector4::new(
        half.cos(),
        axis[0] * half.sin(),
        axis[1] * half.sin(),
        axis[2] * half.sin(),
    );
    let qdot_e0 = -(qe0 * qe0[0] - identity::<f64>()) * lam;
    let omega_e0 = geosmc::lagrange::body_rate(&qe0, &qdot_e0);
    let w0 = omega_e0 + geosmc::s3::rotation(&qe0).transpose() * OMEGA_D;
    let mut c = gsmc(Matrix4::identity() * 3.0, SignMode::None);
    let rec = sampled(&RigidBody::new(m), &mut c, &qe0, &w0, options(1e-3, 60.0));
    assert!(s_of(&rec[0]).norm() < 1e-15);
    let v0 = 1.0 - qe0[0];
    for x in &rec {
        let q_e = qmul(&geosmc::s3::conj(&x.q_d), &x.q);
        // The hold perturbs s by O(dt · ṡ-forcing) ≈ 1e-5 at most here (measured 4e-6).
        let s = s_of(x).norm();
        assert!(s < 1e-5, "t = {}: ‖s‖ = {s:e}", x.t);
        let v = 1.0 - q_e[0];
        let exact = 2.0 * v0 / (v0 + (2.0 - v0) * (2.0 * lam * x.t).exp());
        // |V − V_exact| is driven by the small s above, integrated at rate ≤ 2λ: ≤ 1e-4.
        assert!(
            (v - exact).abs() < 1e-4,
            "t = {}: V = {v}, reduced = {exact}",
            x.t
        );
    }
}

/// thm1 from the Table 1 start: ‖q_e − 1̄‖ < 1e-3 at 100 s in the ideal case, still
/// decreasing; with the ±30 % inertia models both runs converge into a residual ball: thm1
/// assumes M̂ = M, and the mismatched feed-forward (eq:Tff with M̂) leaves a constant torque
/// error, so ‖q_e − 1̄‖ levels off (measured: 8.2e-4 for 1.3 M, 7.4e-4 for 0.7 M by 150 s).
#[test]
fn thm1_table1_converges_ideal_and_uncertain() {
    let m = common::paper_inertia();
    for scale in [1.0, 1.3, 0.7] {
        // The uncertain models are built as simulate builds them: with_inertia.
        let mut c = Gsmc::table1(m).with_inertia(m.scaled(scale).unwrap());
        let rec = sampled(
            &RigidBody::new(m),
            &mut c,
            &table1_q0(),
            &Vector3::zeros(),
            options(1e-3, 100.0),
        );
        let last = rec.last().unwrap();
        let at_80 = rec[80_000].q_err;
        if scale == 1.0 {
            assert!(
                last.q_err < 1e-3,
                "ideal: final ‖q_e − 1̄‖ = {:e}",
                last.q_err
            );
            // Converging, not merely small: the ideal loop contracts at rate ≈ 2λ·½ = 0.1/s.
            assert!(
                last.q_err < 0.5 * at_80,
                "ideal: {at_80:e} at 80 s, {:e} at 100 s",
                last.q_err
            );
        } else {
            // Converged: three orders below the start (√2) and no longer growing.
            assert!(
                last.q_err < 1.5e-3,
                "M̂ = {scale} M: final ‖q_e − 1̄‖ = {:e}",
                last.q_err
            );
            assert!(last.q_err < 1.2 * at_80);
        }
    }
}

/// Remark 1 (corrected): the law on `h q_e` is tangent (`(h q_e)ᵀ s = 0`) and, from
/// `q0,e < 0`, drives `q_e` to `−1̄`; the paper's law drives it to `+1̄`.
#[test]
fn remark1_memoryless_sign_is_tangent_and_stabilises_minus_identity() {
    let m = common::paper_inertia();
    let axis = Vector3::new(1.0, -2.0, 0.5).normalize();
    // q0,e = −0.9: a 52° error written with the "wrong" sign.
    let q0 = {
        let v = axis * (1.0 - 0.81_f64).sqrt();
        Vector4::new(-0.9, v[0], v[1], v[2])
    };
    for (mode, target) in [(SignMode::Memoryless, -1.0), (SignMode::None, 1.0)] {
        let mut c = gsmc(Matrix4::identity() * 3.0, mode);
        let rec = sampled(
            &RigidBody::new(m),
            &mut c,
            &q0,
            &Vector3::zeros(),
            options(1e-3, 100.0),
        );
        for x in rec.iter().step_by(100) {
            let q_e = qmul(&geosmc::s3::conj(&x.q_d), &x.q);
            let h = if matches!(mode, SignMode::Memoryless) && q_e[0] < 0.0 {
                -1.0
            } else {
                1.0
            };
            // s is a combination of O(1) terms: tangency to round-off.
            assert!((q_e * h).dot(&s_of(x)).abs() < 1e-12);
        }
        let last = rec.last().unwrap();
        let q_e = qmul(&geosmc::s3::conj(&last.q_d), &last.q);
        assert!(
            (q_e - identity::<f64>() * target).norm() < 1e-3,
            "{mode:?}: q_e = {q_e:?}"
        );
    }
}

/// The closed loop with the Lagrangian plant equals the closed loop with the Euler plant:
/// both integrate the same ODE (`docs/conventions.md`: the Lagrangian q̈ is Euler's q̈ exactly) with RK4, so
/// they differ by the RK4 truncation of two equivalent coordinates, O(dt⁴) per unit time.
#[test]
fn closed_loop_lagrange_plant_equals_euler_plant() {
    let m = common::paper_inertia();
    let euler = RigidBody::new(m);
    let lagrange = LagrangeBody::new(Lagrangian::new(m, 6.0).unwrap());
    for which in 0..2 {
        // Through `dyn Controller` on purpose: the loop takes any controller.
        let name = AnyController::<f64>::NAMES[which];
        let law = AnyController::table1(name, m).unwrap();
        let (mut a, mut b): (Box<dyn Controller<f64>>, Box<dyn Controller<f64>>) =
            (Box::new(law), Box::new(law));
        let ra = sampled(
            &euler,
            a.as_mut(),
            &table1_q0(),
            &Vector3::zeros(),
            options(1e-3, 20.0),
        );
        let rb = sampled(
            &lagrange,
            b.as_mut(),
            &table1_q0(),
            &Vector3::zeros(),
            options(1e-3, 20.0),
        );
        for (x, y) in ra.iter().zip(&rb) {
            assert!(
                (x.q - y.q).norm() < 1e-9,
                "t = {}: q differs by {:e}",
                x.t,
                (x.q - y.q).norm()
            );
            assert!((x.omega - y.omega).norm() < 1e-9);
            assert!((x.tau - y.tau).norm() < 1e-9);
        }
    }
}

fn noisy_run(seed: u64) -> Vec<Sample<f64>> {
    let m = common::paper_inertia();
    let mut c = gsmc(Matrix4::identity() * 3.0, SignMode::None);
    let opts = options(1e-3, 5.0).with_noise(NoiseLevel::PAPER, seed);
    sampled(
        &RigidBody::new(m),
        &mut c,
        &table1_q0(),
        &Vector3::zeros(),
        opts,
    )
}

/// Same seed → identical records; different seed → different noise.
#[test]
fn noise_is_reproducible_per_seed() {
    let (a, b, c) = (noisy_run(7), noisy_run(7), noisy_run(8));
    assert_eq!(a, b);
    assert_ne!(a[1].tau, c[1].tau);
}

/// A run is a pure function of its arguments: running the same controller, reference and
/// options twice gives the same record (the loop resets the controller, restarts the
/// reference and draws its noise from a fresh generator).
#[test]
fn a_second_run_repeats_the_first() {
    let m = common::paper_inertia();
    let body = RigidBody::new(m);
    let reference = Reference::new(identity(), Profile::constant(OMEGA_D).unwrap()).unwrap();
    let options = options(1e-3, 2.0).with_noise(NoiseLevel::PAPER, 3);
    let mut c = gsmc(Matrix4::identity() * 3.0, SignMode::Hysteresis);
    let (mut first, mut second) = (Keep(Vec::new()), Keep(Vec::new()));
    run(
        &body,
        &mut c,
        &reference,
        &table1_q0(),
        &Vector3::zeros(),
        &options,
        &mut first,
    )
    .unwrap();
    run(
        &body,
        &mut c,
        &reference,
        &table1_q0(),
        &Vector3::zeros(),
        &options,
        &mut second,
    )
    .unwrap();
    assert_eq!(first.0, second.0);
}
