//! The closed loop on reaction wheels (`geosmc::actuators::{allocation, drive}`): the
//! allocation's minimum norm, the limits, a failure, the laws' wheel term, and the invariants
//! of the whole loop.

use geosmc::actuators::allocation::Allocation;
use geosmc::actuators::drive::{Fault, WheelDrive};
use geosmc::actuators::wheels::{WheeledBody, Wheels};
use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::vehicle::Vehicle;
use geosmc::*;
use nalgebra::{Matrix3, Vector3, Vector4};
use proptest::prelude::*;

use super::common::{paper_inertia, vec3};

/// The four-wheel pyramid of `wheels.rs` with limits `u_max` (N m) and `Ω_max` (rad/s).
fn pyramid(max_torque: f64, max_speed: f64) -> Wheels<f64> {
    let cant = (1.0f64 / 3f64.sqrt()).asin();
    Wheels::pyramid(cant, 0.01, max_torque, max_speed).unwrap()
}

/// `[I_RW] = M − Σ J_s ĝ ĝᵀ`: the inertia the laws' model stands for on wheels.
fn hub_inertia(wheels: &Wheels<f64>) -> Inertia<f64> {
    let mut m = *paper_inertia().matrix();
    for i in 0..wheels.len() {
        let w = wheels.wheel(i).unwrap();
        m -= w.axis * w.axis.transpose() * w.spin_inertia;
    }
    Inertia::new(m).unwrap()
}

/// Table 1's slew: from the half-turn about (1, 2, 3)/√14, `ω_d = (0, 0, 0.1)`.
fn table1() -> (Vector4<f64>, Reference<f64>) {
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let r = Reference::new(
        Vector4::new(1.0, 0.0, 0.0, 0.0),
        Profile::constant(Vector3::new(0.0, 0.0, 0.1)).unwrap(),
    )
    .unwrap();
    (Vector4::new(0.0, u[0], u[1], u[2]), r)
}

struct Keep(Vec<Sample<f64>>);
impl Recorder<f64> for Keep {
    fn record(&mut self, s: &Sample<f64>) {
        self.0.push(*s);
    }
}

/// The run of `law` on `drive` for `t_final` s at 1 ms, every sample kept.
fn fly<V: Vehicle<f64>>(
    drive: &V,
    law: &str,
    speeds_m: Option<Inertia<f64>>,
    t: f64,
) -> Vec<Sample<f64>> {
    let (q0, r) = table1();
    let model = speeds_m.unwrap_or_else(paper_inertia);
    let mut c = AnyController::table1(law, model).unwrap();
    let mut keep = Keep(Vec::new());
    let options = Options::from_duration(t, 1e-3).unwrap();
    run(
        drive,
        &mut c,
        &r,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut keep,
    )
    .unwrap();
    keep.0
}

proptest! {
    /// The allocation delivers any command exactly when the wheels span 3-D, and its motor
    /// torques are the minimum-norm ones: orthogonal to every motor torque the hub does not
    /// feel (the null space of `[G_s]`), so adding one only makes `‖u‖` larger. To round-off
    /// (1e-14 relative to the command).
    #[test]
    fn the_allocation_is_the_minimum_norm_one(tau in vec3(1.0), cant in 0.2f64..1.3) {
        let wheels = Wheels::pyramid(cant, 0.01, 1.0, 600.0).unwrap();
        let u = Allocation::new(&wheels, 0b1111).motor_torques(&tau);
        let g = |i: usize| wheels.wheel(i).unwrap().axis;
        let delivered: Vector3<f64> = (0..4).map(|i| -g(i) * u[i]).sum();
        prop_assert!((delivered - tau).norm() <= 1e-14 * tau.norm().max(1e-300) * 10.0);
        // The pyramid's null space: ĝ₀ + ĝ₂ and ĝ₁ + ĝ₃ are both (0, 0, 2 sin cant),
        // so n = (1, −1, 1, −1) moves no torque onto the hub.
        let n = [1.0, -1.0, 1.0, -1.0];
        let moved: Vector3<f64> = (0..4).map(|i| g(i) * n[i]).sum();
        prop_assert!(moved.norm() < 1e-15);
        let along: f64 = (0..4).map(|i| u[i] * n[i]).sum();
        prop_assert!(along.abs() <= 1e-15 * tau.norm().max(1e-300) * 10.0, "uᵀn = {along:e}");
    }
}

/// Three orthogonal wheels: the allocation is `u = −τ_c`, bit for bit (the identity's
/// inverse), and without wheel 0 the x component cannot be delivered at all: the damped least
/// squares gives the others `−τ_c/(1 + δ)`, `δ = √ε tr(GGᵀ) = 2√ε` (its documented accuracy
/// against the pseudo-inverse), and wheel 0 nothing.
#[test]
fn orthogonal_wheels_allocate_axis_by_axis() {
    let wheels = Wheels::<f64>::orthogonal(0.01, 1.0, 600.0).unwrap();
    let tau = Vector3::new(0.3, -0.2, 0.1);
    assert_eq!(
        Allocation::new(&wheels, 0b111).motor_torques(&tau),
        [-0.3, 0.2, -0.1, 0.0]
    );
    let two = Allocation::new(&wheels, 0b110);
    assert!(!two.spans());
    let u = two.motor_torques(&tau);
    let shrink = 1.0 / (1.0 + 2.0 * f64::EPSILON.sqrt());
    assert!(u[0] == 0.0);
    assert!((u[1] - 0.2 * shrink).abs() < 1e-16 && (u[2] + 0.1 * shrink).abs() < 1e-16);
}

/// Within the motors' limits the wheels deliver exactly what the law commands: the record's
/// torque is the command (to 1e-14 N m, the allocation's round-off), and the GSMC converges
/// on the wheels as on the ideal body of inertia `[I_RW]`: ‖q_e − 1̄‖ after 80 s within
/// 1 % of the ideal run's, and below 1e-3 (it is 6e-3 at 60 s on either).
#[test]
fn within_the_limits_the_wheels_deliver_the_command() {
    let wheels = pyramid(10.0, 1e4);
    let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
    let drive = WheelDrive::new(body, &[0.0; 4]).unwrap();
    let run = fly(&drive, "gsmc", Some(hub_inertia(&wheels)), 80.0);
    let ideal = fly(
        &RigidBody::new(hub_inertia(&wheels)),
        "gsmc",
        Some(hub_inertia(&wheels)),
        80.0,
    );
    let (a, b) = (run.last().unwrap().q_err, ideal.last().unwrap().q_err);
    assert!(
        (a - b).abs() < 1e-2 * b && a < 1e-3,
        "wheels {a:e}, ideal {b:e}"
    );
    // The GSMC of Table 1 has no internal state: its command at a sample is recomputed.
    let mut law = AnyController::table1("gsmc", hub_inertia(&wheels)).unwrap();
    for s in &run {
        let w = s.wheels.expect("a wheeled run records its wheels");
        let h = drive.momentum(&s.omega, &w.speed).unwrap();
        let d = Desired::new(s.q_d, s.omega_d, Vector3::zeros(), s.t);
        let commanded = law.command_with_momentum(&s.q, &s.omega, &h, &d).tau;
        assert!((commanded - s.tau).norm() < 1e-14, "step {}", s.step);
    }
}

/// The whole loop conserves the inertial angular momentum of body and wheels when there is
/// no disturbance, whatever the law commands: the motors only move momentum between the
/// hub and the wheels. RK4's round-off over 60 000 steps: 1e-10 relative, as the open-loop
/// check in `wheels.rs`.
#[test]
fn the_closed_loop_conserves_the_momentum_of_body_and_wheels() {
    let wheels = pyramid(0.05, 600.0);
    let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
    let drive = WheelDrive::new(body, &[50.0, -20.0, 10.0, 0.0]).unwrap();
    for law in AnyController::<f64>::NAMES {
        let run = fly(&drive, law, None, 60.0);
        let h = |s: &Sample<f64>| body.momentum(&s.q, &s.omega, &s.wheels.unwrap().speed);
        let h0 = h(&run[0]);
        let drift = run.iter().map(|s| (h(s) - h0).norm()).fold(0.0, f64::max) / h0.norm();
        assert!(drift < 1e-10, "{law}: drift {drift:e}");
        // The loop did turn the body (the check is not of a body at rest).
        assert!(run.last().unwrap().q_err < 0.5 * run[0].q_err, "{law}");
    }
}

/// The torque limit holds at every sample, and a wheel at its speed limit gets no torque
/// that would spin it faster: under a constant disturbance that fills the wheels (0.01 N m
/// about z, the axis of `ω_d`, so that it stays fixed in inertial space: 3 N m s in 300 s,
/// 130 rad/s per wheel against Ω_max = 100 rad/s), no wheel ever exceeds Ω_max by more than
/// one step's spin-up, `u_max dt / J_s` plus the body's coupling (1e-3 rad/s here).
#[test]
fn the_limits_hold_and_a_full_wheel_stops_spinning_up() {
    let (u_max, s_max) = (0.02, 100.0);
    let wheels = pyramid(u_max, s_max);
    let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
    let drive = WheelDrive::new(body, &[0.0; 4]).unwrap();
    let (q0, r) = table1();
    let mut c = AnyController::table1("quaternion_pd", paper_inertia()).unwrap();
    let mut keep = Keep(Vec::new());
    let options = Options::from_duration(300.0, 1e-3)
        .unwrap()
        .with_disturbance(Vector3::new(0.0, 0.0, 0.01))
        .unwrap();
    run(
        &drive,
        &mut c,
        &r,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut keep,
    )
    .unwrap();
    let mut peak: f64 = 0.0;
    let mut held = 0;
    for s in &keep.0 {
        let w = s.wheels.unwrap();
        for i in 0..4 {
            assert!(
                w.torque[i].abs() <= u_max,
                "step {}: u = {}",
                s.step,
                w.torque[i]
            );
            if w.speed[i].abs() >= s_max {
                assert!(
                    w.torque[i] * w.speed[i] <= 0.0,
                    "step {}: wheel {i} spun up",
                    s.step
                );
                held += 1;
            }
            peak = peak.max(w.speed[i].abs());
        }
    }
    assert!(
        held > 0,
        "the wheels never reached their limit (peak {peak}): the check did not run"
    );
    assert!(
        peak <= s_max + u_max * 1e-3 / 0.01 + 1e-3,
        "peak speed {peak}"
    );
}

/// An unpowered wheel gets no torque from its failure on, and, without friction, keeps its
/// momentum `h_s = J_s (ĝᵀω + Ω)` constant (its motor is the only torque about its axis):
/// to 1e-12 N m s over the rest of the run. The other three still span 3-D, and the GSMC
/// converges.
#[test]
fn a_failed_wheel_coasts_and_the_others_take_over() {
    let wheels = pyramid(0.1, 600.0);
    let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
    let fail = 5000;
    let drive = WheelDrive::new(body, &[0.0; 4])
        .unwrap()
        .with_failure(1, fail, Fault::Unpowered)
        .unwrap();
    assert_eq!(drive.underactuated_from(), None);
    let run = fly(&drive, "gsmc", Some(hub_inertia(&wheels)), 80.0);
    let momentum = |s: &Sample<f64>| wheels.momenta(&s.omega, &s.wheels.unwrap().speed)[1];
    let h_fail = momentum(&run[fail]);
    assert!(h_fail.abs() > 1e-4, "the wheel had no momentum to keep");
    for s in &run[fail..] {
        assert_eq!(s.wheels.unwrap().torque[1], 0.0, "step {}", s.step);
        assert!((momentum(s) - h_fail).abs() < 1e-12, "step {}", s.step);
    }
    assert!(
        run.last().unwrap().q_err < 1e-3,
        "q_err = {:e}",
        run.last().unwrap().q_err
    );
}

/// The laws' wheel term (`Controller::command_with_momentum`) is what lets a law track on
/// wheels that store momentum. With the wheels spun to ±300 rad/s (a momentum bias of
/// 3 N m s per wheel) the quaternion PD with the term tracks Table 1's reference as it does
/// without the bias, within 1e-6 in ‖q_e − 1̄‖ over the run (what the sampling leaves of
/// the continuous-time cancellation); the same law with the term left out is off by more
/// than 1e-2.
#[test]
fn the_wheel_term_cancels_the_stored_momentum() {
    let wheels = pyramid(10.0, 1e4);
    let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
    let model = hub_inertia(&wheels);
    let at_rest = fly(
        &WheelDrive::new(body, &[0.0; 4]).unwrap(),
        "quaternion_pd",
        Some(model),
        40.0,
    );
    let biased = WheelDrive::new(body, &[300.0, -300.0, 300.0, -300.0]).unwrap();
    let with_term = fly(&biased, "quaternion_pd", Some(model), 40.0);
    let gap = |run: &[Sample<f64>]| {
        run.iter()
            .zip(&at_rest)
            .map(|(a, b)| (a.q_err - b.q_err).abs())
            .fold(0.0, f64::max)
    };
    assert!(
        gap(&with_term) < 1e-6,
        "with the term: {:e}",
        gap(&with_term)
    );
    let blind = Blind(AnyController::table1("quaternion_pd", model).unwrap());
    let (q0, r) = table1();
    let mut keep = Keep(Vec::new());
    let options = Options::from_duration(40.0, 1e-3).unwrap();
    run(
        &biased,
        &mut { blind },
        &r,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut keep,
    )
    .unwrap();
    assert!(gap(&keep.0) > 1e-2, "without the term: {:e}", gap(&keep.0));
}

/// A law that ignores the wheels' momentum (the default's term left out).
struct Blind(AnyController<f64>);
impl Controller<f64> for Blind {
    fn command(&mut self, q: &Vector4<f64>, w: &Vector3<f64>, d: &Desired<f64>) -> Command<f64> {
        self.0.command(q, w, d)
    }
    fn command_with_momentum(
        &mut self,
        q: &Vector4<f64>,
        w: &Vector3<f64>,
        _h: &Vector3<f64>,
        d: &Desired<f64>,
    ) -> Command<f64> {
        self.0.command(q, w, d)
    }
    fn diagnostics(
        &self,
        q: &Vector4<f64>,
        w: &Vector3<f64>,
        d: &Desired<f64>,
    ) -> Diagnostics<f64> {
        self.0.diagnostics(q, w, d)
    }
    fn reset(&mut self) {
        self.0.reset();
    }
}

/// MRP feedback with wheels is Basilisk's `mrpFeedback` with its wheel term (controlLawType
/// 0, `mrpFeedback.c`): `L_r` gains `−(ω_r + K_i z) × [G_s] h_s`, so the torque gains
/// `(v + K_i z) × Σ h_s,i ĝᵢ`, with and without integral action. Written here from
/// Basilisk's equations, term by term in its own order, to 1e-15 N m.
#[test]
fn mrp_feedback_has_basilisks_wheel_term() {
    let m = Inertia::new(Matrix3::new(
        1000.0, 0.0, 0.0, 0.0, 800.0, 0.0, 0.0, 0.0, 800.0,
    ))
    .unwrap();
    let q_d = Vector4::new(1.0, 0.0, 0.0, 0.0);
    let d = Desired::new(q_d, Vector3::new(0.01, -0.01, 0.005), Vector3::zeros(), 0.0);
    let q = Vector4::new(0.9, 0.3, -0.2, 0.1).normalize();
    let w = Vector3::new(0.02, -0.01, 0.03);
    let h = Vector3::new(0.8, -0.3, 0.5);
    let mut c = AnyController::table1("mrp_feedback", m).unwrap();
    let plain = c.command(&q, &w, &d).tau;
    c.reset();
    let wheeled = c.command_with_momentum(&q, &w, &h, &d).tau;
    // Basilisk, no integral action: Lr += −ω_RN_B × (G_s h_s), torque = −Lr, with
    // ω_RN_B = Rᵀ(q_e) ω_d = v.
    let e = TrackingError::new(&q, &w, &d.q_d, &d.omega_d);
    let basilisk_term = e.v.cross(&h);
    assert!(
        (wheeled - plain - basilisk_term).norm() < 1e-15,
        "{:e}",
        (wheeled - plain - basilisk_term).norm()
    );
    assert!(basilisk_term.norm() > 1e-3);
}
