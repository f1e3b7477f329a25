//! The field's standard laws beside the GSMC, each against its own paper's claim, and the two
//! rules they share: the exact feed-forward (`controllers::feedforward`) and the matched
//! linearization of their default gains (`controllers::matched`).
//!
//! The Lyapunov tests run each law as a continuous feedback inside the ODE (no zero-order
//! hold), integrated with RK4 at 1 ms: a Lyapunov function that the law makes non-increasing
//! in continuous time then decreases at every step up to the integration error, which for
//! RK4 at this step is far below the 1e-9 slack allowed (measured below 1e-12).

use crate::common;

use common::{EPS, unit_quat, vec3};
use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::controllers::feedforward::feed_forward;
use geosmc::controllers::{GeometricSo3, HybridQuaternion, MrpFeedback, QuaternionPd};
use geosmc::plant::{euler_dynamics, kinematics, pack};
use geosmc::rk4::{System, rk4_step};
use geosmc::s3::{exp, identity, rotation};
use geosmc::*;
use nalgebra::{Matrix3, SVector, Vector3, Vector4};
use proptest::prelude::*;

const OMEGA_D: Vector3<f64> = Vector3::new(0.0, 0.0, 0.1);

/// A law as a continuous feedback of the body `m`, tracking `q_d(t) = exp(t ω_d)`.
struct Continuous<L> {
    law: L,
    m: Inertia<f64>,
    omega_d: Vector3<f64>,
}

impl<L: Controller<f64> + Copy> Continuous<L> {
    fn desired(&self, t: f64) -> Desired<f64> {
        Desired::new(exp(&(self.omega_d * t)), self.omega_d, Vector3::zeros(), t)
    }

    fn error(&self, t: f64, x: &SVector<f64, 7>) -> TrackingError<f64> {
        let (q, w) = split(x);
        TrackingError::new(&q, &w, &self.desired(t).q_d, &self.omega_d)
    }

    /// Integrates from `x0` for `seconds` and returns `f(t, x)` at every 1 ms step.
    fn trajectory(
        &self,
        x0: SVector<f64, 7>,
        seconds: f64,
        f: impl Fn(f64, &SVector<f64, 7>) -> f64,
    ) -> Vec<f64> {
        let dt = 1e-3;
        let mut x = x0;
        let mut out = vec![f(0.0, &x)];
        for k in 0..(seconds / dt).round() as usize {
            x = rk4_step(self, k as f64 * dt, &x, dt);
            let q = Vector4::new(x[0], x[1], x[2], x[3]).normalize();
            x.fixed_rows_mut::<4>(0).copy_from(&q);
            out.push(f((k + 1) as f64 * dt, &x));
        }
        out
    }
}

impl<L: Controller<f64> + Copy> System<f64, 7> for Continuous<L> {
    fn rhs(&self, t: f64, x: &SVector<f64, 7>) -> SVector<f64, 7> {
        let (q, w) = split(x);
        let mut law = self.law;
        let tau = law.command(&q, &w, &self.desired(t)).tau;
        pack(&kinematics(&q, &w), &euler_dynamics(&self.m, &w, &tau))
    }
}

fn split(x: &SVector<f64, 7>) -> (Vector4<f64>, Vector3<f64>) {
    (
        x.fixed_rows::<4>(0).into_owned(),
        x.fixed_rows::<3>(4).into_owned(),
    )
}

/// A start at `q0,e = q0e` about a fixed axis, at rest relative to the reference.
fn start(q0e: f64) -> SVector<f64, 7> {
    let axis = Vector3::new(1.0, -2.0, 0.5).normalize() * (1.0 - q0e * q0e).sqrt();
    let q = Vector4::new(q0e, axis[0], axis[1], axis[2]);
    pack(&q, &(rotation(&q).transpose() * OMEGA_D))
}

/// The largest increase of a sequence (0 if it never increases).
fn worst_increase(v: &[f64]) -> f64 {
    v.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max)
}

fn m_quad(m: &Inertia<f64>, w: &Vector3<f64>) -> f64 {
    0.5 * w.dot(&(m.matrix() * w))
}

proptest! {
    /// feedforward: with `M̂ = M` and `τ = FB + FF`, the error dynamics are `M ω̇_e = FB`,
    /// where `ω̇_e = ω̇ − v̇` and `v̇ = −ω × v + R_eᵀ ω̇_d` (the derivation in
    /// `controllers/feedforward.rs`). The terms summed are ≤ λmax(M)(1 + ‖ω‖)² + ‖FB‖, rounded at
    /// a few ε each: 64 ε times that bounds the difference.
    #[test]
    fn feed_forward_leaves_the_feedback_alone(
        q in unit_quat(), q_d in unit_quat(), w in vec3(2.0), w_d in vec3(1.0),
        w_d_dot in vec3(1.0), fb in vec3(3.0), (m, _) in common::any_inertia_and_m0()
    ) {
        let e = TrackingError::new(&q, &w, &q_d, &w_d);
        let tau = fb + feed_forward(&m, &w, &e, &w_d_dot);
        let w_dot = euler_dynamics(&m, &w, &tau);
        let v_dot = -w.cross(&e.v) + e.rt * w_d_dot;
        let lhs = m.matrix() * (w_dot - v_dot);
        let scale = m.lambda_max() * (1.0 + w.norm() + w_d.norm()).powi(2) + fb.norm();
        prop_assert!((lhs - fb).norm() <= 64.0 * EPS * scale, "{lhs:?} vs {fb:?}");
    }
}

/// feedforward: `v̇ = −ω × v + R_eᵀ ω̇_d` along the true motion, by central differences of
/// `v(t) = R_eᵀ(t) ω_d(t)` over a free rotation and a sinusoidal reference. The difference
/// quotient errs by O(h²) ≈ 1e-10 at h = 1e-5 (and rounds at ε/h ≈ 1e-11).
#[test]
fn the_reference_rate_derivative_is_the_one_the_feed_forward_cancels() {
    let m = common::paper_inertia();
    let profile = Profile::sinusoid(OMEGA_D, Vector3::new(0.3, -0.2, 0.1), 0.7).unwrap();
    let body = RigidBody::new(m);
    let (q0, w0) = (
        exp(&Vector3::new(0.4, -0.3, 0.2)),
        Vector3::new(0.2, 0.1, -0.3),
    );
    let q_d0 = exp(&Vector3::new(-0.1, 0.5, 0.0));
    let h = 1e-5;
    let state = |t: f64| -> (Vector4<f64>, Vector3<f64>, Vector4<f64>) {
        // Enough RK4 substeps that the motion itself is exact to round-off.
        let n = 2000;
        let (mut q, mut w) = (q0, w0);
        let mut r = Reference::new(q_d0, profile).unwrap();
        for k in 0..n {
            (q, w) = body.step(&q, &w, &Vector3::zeros(), t / n as f64);
            r.advance((k + 1) as f64 * t / n as f64);
        }
        (q, w, r.desired().q_d)
    };
    let v_at = |t: f64| {
        let (q, w, q_d) = state(t);
        TrackingError::new(&q, &w, &q_d, &profile.rate(t).0).v
    };
    let t = 0.8;
    let numeric = (v_at(t + h) - v_at(t - h)) / (2.0 * h);
    let (q, w, q_d) = state(t);
    let (w_d, w_d_dot) = profile.rate(t);
    let e = TrackingError::new(&q, &w, &q_d, &w_d);
    let formula = -w.cross(&e.v) + e.rt * w_d_dot;
    assert!(
        (numeric - formula).norm() < 1e-7,
        "{numeric:?} vs {formula:?}"
    );
}

/// Wen & Kreutz-Delgado: `V = k_p ‖q_e − 1̄‖² + ½ ω_eᵀ M ω_e` has `V̇ = −ω_eᵀ k_d ω_e ≤ 0` along
/// the tracking loop; from `q0,e = −0.9` the law converges to `+1̄`, the long way round.
#[test]
fn quaternion_pd_lyapunov_and_unwinding() {
    let m = common::paper_inertia();
    let law = QuaternionPd::table1(m);
    let sys = Continuous {
        law,
        m,
        omega_d: OMEGA_D,
    };
    let v = sys.trajectory(start(-0.9), 100.0, |t, x| {
        let e = sys.error(t, x);
        law.attitude_gain() * (e.q_e - identity::<f64>()).norm_squared() + m_quad(&m, &e.omega_e)
    });
    assert!(
        worst_increase(&v) < 1e-9,
        "V increased by {:e}",
        worst_increase(&v)
    );
    assert!(v[v.len() - 1] < 1e-3 * v[0]);
    let q0e_end = sys.trajectory(start(-0.9), 100.0, |t, x| sys.error(t, x).q_e[0]);
    assert!(q0e_end[q0e_end.len() - 1] > 0.999, "ends at +1̄ (unwound)");
}

/// Mayhew, Sanfelice & Teel: between jumps `V_h = k_p ‖q_e − h 1̄‖² + ½ ω_eᵀ M ω_e` does not
/// increase; a jump (at `h q0,e < −δ`) lowers it by `4 k_p |q0,e| > 4 k_p δ`. From
/// `q0,e = −0.9` the law jumps once, at once, and converges to `−1̄` (the short way).
#[test]
fn hybrid_lyapunov_jump_and_no_unwinding() {
    let m = common::paper_inertia();
    let mut law = HybridQuaternion::table1(m);
    let x0 = start(-0.9);
    let (q0, w0) = split(&x0);
    let d0 = Desired::new(identity(), OMEGA_D, Vector3::zeros(), 0.0);
    let before = 0.6
        * (TrackingError::new(&q0, &w0, &identity(), &OMEGA_D).q_e - identity::<f64>())
            .norm_squared();
    let _ = law.command(&q0, &w0, &d0);
    assert_eq!(law.h(), -1.0, "one jump at the start");
    let after = 0.6
        * (TrackingError::new(&q0, &w0, &identity(), &OMEGA_D).q_e + identity::<f64>())
            .norm_squared();
    assert!(
        before - after > 4.0 * 0.6 * 0.1,
        "the jump lowers V by more than 4 k_p δ"
    );
    // With h = −1 held (no further jump from this start), V_h along the flow.
    let sys = Continuous {
        law,
        m,
        omega_d: OMEGA_D,
    };
    let v = sys.trajectory(x0, 100.0, |t, x| {
        let e = sys.error(t, x);
        0.6 * (e.q_e + identity::<f64>()).norm_squared() + m_quad(&m, &e.omega_e)
    });
    assert!(worst_increase(&v) < 1e-9);
    let q0e = sys.trajectory(x0, 100.0, |t, x| sys.error(t, x).q_e[0]);
    assert!(q0e[q0e.len() - 1] < -0.999, "ends at −1̄ (no unwinding)");
    assert!(
        q0e.iter().all(|&c| c < 0.1),
        "never crosses to the other hemisphere"
    );
}

/// Lee: `V = ½ e_Ωᵀ M e_Ω + k_R Ψ`, `Ψ = ½ tr(I − R_dᵀ R)`, has `V̇ = −e_Ωᵀ k_Ω e_Ω ≤ 0`; the
/// law converges from 130° (Ψ < 2, inside its almost-global domain).
#[test]
fn geometric_so3_lyapunov() {
    let m = common::paper_inertia();
    let law = GeometricSo3::table1(m);
    let sys = Continuous {
        law,
        m,
        omega_d: OMEGA_D,
    };
    let x0 = start((65.0f64).to_radians().cos()); // 130°
    let v = sys.trajectory(x0, 100.0, |t, x| {
        let e = sys.error(t, x);
        let psi = 0.5 * (3.0 - e.rt.trace());
        law.attitude_gain() * psi + m_quad(&m, &e.omega_e)
    });
    assert!(
        worst_increase(&v) < 1e-9,
        "V increased by {:e}",
        worst_increase(&v)
    );
    assert!(v[v.len() - 1] < 1e-3 * v[0]);
}

/// Lee's law on SO(3) has an undesired equilibrium at every 180° error: there `e_R = 0`, and
/// with `e_Ω = 0` and `ω_d = 0` the body stays where it is. (The quaternion laws move it.)
#[test]
fn geometric_so3_stays_at_the_180_degree_equilibrium() {
    let m = common::paper_inertia();
    let half_turn = Vector4::new(0.0, 0.6, 0.0, 0.8);
    let reference =
        Reference::new(identity(), Profile::constant(Vector3::zeros()).unwrap()).unwrap();
    let options = Options::from_duration(60.0, 1e-3)
        .unwrap()
        .with_record_every(60_000)
        .unwrap();
    for (name, mut law, stays) in [
        (
            "geometric_so3",
            AnyController::from(GeometricSo3::table1(m)),
            true,
        ),
        ("quaternion_pd", QuaternionPd::table1(m).into(), false),
    ] {
        let mut last = Last(None);
        run(
            &RigidBody::new(m),
            &mut law,
            &reference,
            &half_turn,
            &Vector3::zeros(),
            &options,
            &mut last,
        )
        .unwrap();
        let x = last.0.unwrap();
        let moved = (x.q - half_turn).norm();
        assert_eq!(moved < 1e-12, stays, "{name}: moved by {moved:e}");
    }
}

/// Schaub & Junkins: `V = ½ ω_eᵀ M ω_e + 2K ln(1 + σᵀσ)` has `V̇ = −ω_eᵀ P ω_e ≤ 0` (the
/// gyroscopic term `v × M̂ω` differs from the feed-forward's by a workless `−ω_e × M̂ω`), and
/// the shadow set keeps `‖σ‖ ≤ 1` along the whole run, from 160°.
#[test]
fn mrp_lyapunov_and_shadow_set() {
    let m = common::paper_inertia();
    let law = MrpFeedback::table1(m);
    let sys = Continuous {
        law,
        m,
        omega_d: OMEGA_D,
    };
    let x0 = start((80.0f64).to_radians().cos()); // 160°
    let sigma_norm = |t: f64, x: &SVector<f64, 7>| {
        let e = sys.error(t, x);
        let h = if e.q_e[0] < 0.0 { -1.0 } else { 1.0 };
        MrpFeedback::sigma(&e, h).norm()
    };
    let v = sys.trajectory(x0, 100.0, |t, x| {
        let e = sys.error(t, x);
        let s = sigma_norm(t, x);
        m_quad(&m, &e.omega_e) + 2.0 * law.k() * (1.0 + s * s).ln()
    });
    assert!(
        worst_increase(&v) < 1e-9,
        "V increased by {:e}",
        worst_increase(&v)
    );
    assert!(v[v.len() - 1] < 1e-3 * v[0]);
    let sigmas = sys.trajectory(x0, 100.0, sigma_norm);
    assert!(sigmas.iter().all(|&s| s <= 1.0 + 1e-12));
}

struct Last(Option<Sample<f64>>);
impl Recorder<f64> for Last {
    fn record(&mut self, s: &Sample<f64>) {
        self.0 = Some(*s);
    }
}

/// MRP integral feedback rejects a constant disturbance: with `K_i = 0.01` the offset of the
/// sign-free attitude error decays (about 15× per 100 s here: 3.3e-6 at 400 s, measured);
/// without integral action it stays at 0.041, as for every other law here. (Larger gains,
/// `K_i = 0.05` and `0.1`, did not settle within 600 s in this loop: measured, not tested.)
#[test]
fn mrp_integral_action_rejects_a_constant_disturbance() {
    let m = common::paper_inertia();
    let reference = Reference::new(identity(), Profile::constant(OMEGA_D).unwrap()).unwrap();
    let options = Options::from_duration(400.0, 1e-3)
        .and_then(|o| o.with_record_every(400_000))
        .and_then(|o| o.with_disturbance(Vector3::new(0.02, -0.01, 0.01)))
        .unwrap();
    let q0 = exp(&Vector3::new(0.5, 0.2, -0.3));
    let offset = |law: MrpFeedback<f64>| {
        let mut last = Last(None);
        let mut law = AnyController::from(law);
        run(
            &RigidBody::new(m),
            &mut law,
            &reference,
            &q0,
            &OMEGA_D,
            &options,
            &mut last,
        )
        .unwrap();
        let x = last.0.unwrap();
        x.q_err.min((x.q_e + identity::<f64>()).norm())
    };
    let plain = offset(MrpFeedback::table1(m));
    let integral = offset(MrpFeedback::table1(m).with_integral(0.01, None).unwrap());
    assert!(
        plain > 1e-2,
        "without integral action the offset stays: {plain:e}"
    );
    assert!(
        integral < 1e-3 * plain,
        "with it, it goes: {integral:e} vs {plain:e}"
    );
}

/// The integral is limited entrywise, and a reset clears it.
#[test]
fn mrp_integral_limit_and_reset() {
    let m = common::paper_inertia();
    let mut law = MrpFeedback::table1(m)
        .with_integral(0.1, Some(0.05))
        .unwrap();
    let q = exp(&Vector3::new(1.0, -1.0, 0.5));
    for k in 0..1000 {
        let d = Desired::new(
            identity(),
            Vector3::zeros(),
            Vector3::zeros(),
            k as f64 * 0.1,
        );
        let _ = law.command(&q, &Vector3::zeros(), &d);
    }
    assert!(law.integral().iter().all(|x| x.abs() <= 0.05));
    assert!(
        law.integral().iter().any(|x| x.abs() == 0.05),
        "the limit was reached"
    );
    law.reset();
    assert_eq!(*law.integral(), Vector3::zeros());
}

/// The matched linearization (`controllers::matched`): from a small error (3°) with ω_d = 0,
/// every law's attitude-error angle `2 acos|q0,e|` follows the GSMC's. The laws differ only at
/// the next order in θ (q⃗_e = sin(θ/2)n, e_R = sin θ n, σ = tan(θ/4)n, the GSMC's q0,e² − 1 ≈
/// −θ²/4): relative O(θ²) ≲ 3e-3 at θ = 3° (measured: 1.2e-5 to 1.0e-4, printed with
/// `--nocapture`). The bound is 1e-3, while mismatched gains (k_p doubled) differ by tens of
/// percent: the check can tell.
#[test]
fn matched_gains_follow_the_gsmc_at_small_angles() {
    let m = common::paper_inertia();
    let theta0 = 3.0f64.to_radians();
    let q0 = exp(&(Vector3::new(1.0, -2.0, 0.5).normalize() * theta0));
    let reference =
        Reference::new(identity(), Profile::constant(Vector3::zeros()).unwrap()).unwrap();
    let options = Options::from_duration(60.0, 1e-3)
        .unwrap()
        .with_record_every(100)
        .unwrap();
    struct Angles(Vec<f64>);
    impl Recorder<f64> for Angles {
        fn record(&mut self, s: &Sample<f64>) {
            self.0.push(2.0 * s.q_e[0].abs().min(1.0).acos());
        }
    }
    let angles = |mut law: AnyController<f64>| {
        let mut rec = Angles(Vec::new());
        run(
            &RigidBody::new(m),
            &mut law,
            &reference,
            &q0,
            &Vector3::zeros(),
            &options,
            &mut rec,
        )
        .unwrap();
        rec.0
    };
    let gsmc = angles(AnyController::table1("gsmc", m).unwrap());
    for name in AnyController::<f64>::NAMES
        .iter()
        .filter(|n| !["gsmc", "euclidean_smc"].contains(n))
    {
        let other = angles(AnyController::table1(name, m).unwrap());
        let worst = gsmc
            .iter()
            .zip(&other)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
            / theta0;
        println!("{name}: max |θ − θ_gsmc| / θ0 = {worst:.2e}");
        assert!(worst < 1e-3, "{name}: {worst:e}");
    }
    let detuned = QuaternionPd::new(m, 1.2, *QuaternionPd::table1(m).rate_gain()).unwrap();
    let other = angles(detuned.into());
    let worst = gsmc
        .iter()
        .zip(&other)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / theta0;
    assert!(worst > 0.1, "a doubled k_p must show: {worst:e}");
}

/// The matched gains themselves (the table in `controllers/matched.rs`).
#[test]
fn matched_gains_are_the_documented_ones() {
    use geosmc::controllers::matched;
    assert!((matched::LAMBDA_K - matched::LAMBDA * matched::K).abs() <= EPS);
    let m = common::paper_inertia();
    let rate = Matrix3::identity() * 3.0 + m.matrix() * 0.1;
    let pd = QuaternionPd::table1(m);
    assert!((pd.attitude_gain() - 0.6).abs() < 1e-15 && (pd.rate_gain() - rate).norm() < 1e-15);
    let so3 = GeometricSo3::table1(m);
    assert!((so3.attitude_gain() - 0.3).abs() < 1e-15 && (so3.rate_gain() - rate).norm() < 1e-15);
    let mrp = MrpFeedback::table1(m);
    assert!((mrp.k() - 1.2).abs() < 1e-15 && (mrp.p() - rate).norm() < 1e-15);
    assert_eq!(mrp.ki(), None);
    assert_eq!(HybridQuaternion::table1(m).delta(), 0.1);
}

proptest! {
    /// MRP feedback's Basilisk options mean what they mean in Basilisk (`mrpFeedback.c`),
    /// each against its own formula at a random state:
    /// - `Ki = 0` is no integral action: the torque of the law without it, bit for bit;
    /// - `integral_limit = 0` holds `K∫σ dt` at zero, leaving `z = M̂ω_e`: the torque gains
    ///   `−P K_i z + (K_i z) × M̂ω` over the law without integral action;
    /// - `gyroscopic = Body` (controlLawType 1) is `−Kσ − Pω_e + FF`, the shared
    ///   feed-forward's own gyroscopic term;
    /// - a known torque `L` is cancelled: `τ(L) = τ(0) − L`, bit for bit.
    ///
    /// To 1e-12 N m where the formula reorders the sums.
    #[test]
    fn mrp_feedback_options_are_basilisks(
        q in unit_quat(), w in vec3(0.5), w_d in vec3(0.2), l in vec3(0.1),
    ) {
        let m = common::paper_inertia();
        let d = Desired::new(identity(), w_d, Vector3::zeros(), 0.0);
        let plain = MrpFeedback::<f64>::table1(m);
        let tau = |c: MrpFeedback<f64>| {
            let mut c = c;
            c.command(&q, &w, &d).tau
        };
        prop_assert_eq!(tau(plain.with_integral(0.0, None).unwrap()), tau(plain));
        let ki = 0.01;
        let held = plain.with_integral(ki, Some(0.0)).unwrap();
        let mut c = held;
        for k in 0..5 {
            let dk = Desired { t: f64::from(k) * 0.1, ..d };
            c.command(&q, &w, &dk);
        }
        prop_assert_eq!(*c.integral(), Vector3::zeros());
        let e = TrackingError::new(&q, &w, &d.q_d, &d.omega_d);
        let z = m.matrix() * e.omega_e * ki;
        let expected = tau(plain) - plain.p() * z + z.cross(&(m.matrix() * w));
        prop_assert!((tau(held) - expected).norm() < 1e-12);
        let body = plain.with_gyroscopic(controllers::mrp_feedback::Gyroscopic::Body);
        let sigma = MrpFeedback::sigma(&e, if e.q_e[0] < 0.0 { -1.0 } else { 1.0 });
        let expected = -sigma * plain.k() - plain.p() * e.omega_e
            + feed_forward(&m, &w, &e, &d.omega_d_dot);
        prop_assert!((tau(body) - expected).norm() < 1e-12);
        prop_assert_eq!(tau(plain.with_known_torque(l).unwrap()), tau(plain) - l);
    }
}
