//! Reaction wheels on the hub (`geosmc::actuators::wheels`), Schaub & Junkins §4.5: the
//! invariants of the equations of motion, and the rigid body when there are no wheels.

use geosmc::actuators::friction::Friction;
use geosmc::actuators::wheels::{MAX_WHEELS, Wheel, WheeledBody, Wheels};
use geosmc::{Inertia, RigidBody};
use nalgebra::{Matrix3, RealField, Vector3, Vector4};
use proptest::prelude::*;

use super::common::{paper_inertia, paper_inertia_in, vec3};

/// A small satellite's four-wheel pyramid (J_s = 0.01 kg m², 0.1 N m, 600 rad/s) at the cant
/// whose axes load the three body axes equally.
fn pyramid<T: RealField + Copy>() -> Wheels<T> {
    let cant = (1.0f64 / 3f64.sqrt()).asin();
    Wheels::pyramid(
        nalgebra::convert(cant),
        nalgebra::convert(0.01),
        nalgebra::convert(0.1),
        nalgebra::convert(600.0),
    )
    .unwrap()
}

/// No external torque, motor torques held on every wheel: the inertial angular momentum stays
/// as it was over 10⁵ steps (100 s at 1 ms). RK4's truncation error, not the equations, is
/// what remains: 1.1 × 10⁻¹³ relative (measured), against 0.83 with the wheels' gyroscopic
/// term `ω × Σ J_s Ω ĝ` left out (tried); the bound 10⁻¹⁰ is the plant's own
/// (`plant::energy_and_momentum_are_conserved`).
#[test]
fn the_inertial_momentum_is_conserved_under_motor_torques() {
    let body = WheeledBody::new(paper_inertia(), pyramid()).unwrap();
    let (mut q, mut w) = (
        Vector4::new(0.5, 0.5, -0.5, 0.5),
        Vector3::new(0.2, -0.1, 0.3),
    );
    let mut speeds = [100.0, -50.0, 20.0, 0.0];
    let u = [0.01, -0.02, 0.005, 0.001];
    let h0 = body.momentum(&q, &w, &speeds);
    let mut drift: f64 = 0.0;
    for _ in 0..100_000 {
        (q, w, speeds) = body.step(&q, &w, &speeds, &u, &Vector3::zeros(), 1e-3);
        drift = drift.max((body.momentum(&q, &w, &speeds) - h0).norm() / h0.norm());
    }
    assert!(drift <= 1e-10, "relative momentum drift {drift:e}");
    // The motors did work: the wheels spun up (the check is not of a body at rest).
    assert!((speeds[0] - 100.0).abs() > 10.0);
}

proptest! {
    /// The energy's rate from the equations of motion is the motor work plus the external
    /// torque's power, `Ṫ = Σ uᵢ Ωᵢ + ωᵀ L`: an identity of the equations of motion, so to round-off
    /// (1e-9 relative to the largest term).
    #[test]
    fn the_energy_rate_is_the_motor_work(
        w in vec3(1.0),
        s in prop::array::uniform4(-500.0f64..500.0),
        u in prop::array::uniform4(-0.1f64..0.1),
        l in vec3(0.1),
    ) {
        let body = WheeledBody::new(paper_inertia(), pyramid()).unwrap();
        let (w_dot, s_dot) = body.rates(&w, &s, &u, &l);
        // Ṫ = ωᵀ [I_RW] ω̇ + Σ J_s (ĝᵀω + Ω)(ĝᵀω̇ + Ω̇), written out independently of `energy`.
        let mut hub = *paper_inertia().matrix();
        let mut rate = 0.0;
        for i in 0..MAX_WHEELS {
            let wheel = body.wheels().wheel(i).unwrap();
            let g = wheel.axis;
            hub -= g * g.transpose() * wheel.spin_inertia;
            rate += wheel.spin_inertia * (g.dot(&w) + s[i]) * (g.dot(&w_dot) + s_dot[i]);
        }
        rate += w.dot(&(hub * w_dot));
        let work: f64 = (0..MAX_WHEELS).map(|i| u[i] * s[i]).sum::<f64>() + w.dot(&l);
        let scale = 1.0 + (0..MAX_WHEELS).map(|i| (u[i] * s[i]).abs()).sum::<f64>();
        prop_assert!((rate - work).abs() <= 1e-9 * scale, "{rate} vs {work}");
    }
}

proptest! {
    /// With bearing friction the energy's rate gains the friction's power, which only
    /// dissipates: `Ṫ = Σ (uᵢ + u_f,i) Ωᵢ + ωᵀ L` with `u_f,i Ωᵢ ≤ 0` (1e-9 relative, as
    /// above).
    #[test]
    fn friction_dissipates_the_energy(
        w in vec3(1.0),
        s in prop::array::uniform4(-500.0f64..500.0),
        u in prop::array::uniform4(-0.1f64..0.1),
        coulomb in 0.0f64..2e-3,
        viscous in 0.0f64..1e-5,
    ) {
        let f = Friction::new(coulomb, viscous).unwrap();
        let wheels = pyramid::<f64>().with_friction(&[f; 4]).unwrap();
        let body = WheeledBody::new(paper_inertia(), wheels).unwrap();
        let (w_dot, s_dot) = body.rates(&w, &s, &u, &Vector3::zeros());
        let mut hub = *paper_inertia().matrix();
        let mut rate = 0.0;
        for i in 0..MAX_WHEELS {
            let wheel = body.wheels().wheel(i).unwrap();
            let g = wheel.axis;
            hub -= g * g.transpose() * wheel.spin_inertia;
            rate += wheel.spin_inertia * (g.dot(&w) + s[i]) * (g.dot(&w_dot) + s_dot[i]);
        }
        rate += w.dot(&(hub * w_dot));
        let lost: f64 = (0..MAX_WHEELS).map(|i| f.torque(s[i]) * s[i]).sum();
        prop_assert!(lost <= 0.0);
        let work: f64 = (0..MAX_WHEELS).map(|i| u[i] * s[i]).sum::<f64>() + lost;
        let scale = 1.0 + (0..MAX_WHEELS).map(|i| (u[i] * s[i]).abs() + lost.abs()).sum::<f64>();
        prop_assert!((rate - work).abs() <= 1e-9 * scale, "{rate} vs {work}");
    }
}

/// Friction is internal to the spacecraft: the inertial momentum of body and wheels is still
/// conserved (1e-10 relative over 10⁵ steps, as without friction), while the wheels spin down
/// (the check is not of a frictionless run).
#[test]
fn friction_keeps_the_momentum_and_spins_the_wheels_down() {
    let f = Friction::new(1e-3, 1e-5).unwrap();
    let body =
        WheeledBody::new(paper_inertia(), pyramid().with_friction(&[f; 4]).unwrap()).unwrap();
    let (mut q, mut w) = (
        Vector4::new(1.0, 0.0, 0.0, 0.0),
        Vector3::new(0.01, 0.0, -0.02),
    );
    let mut speeds = [100.0, -80.0, 60.0, 40.0];
    let h0 = body.momentum(&q, &w, &speeds);
    let mut drift: f64 = 0.0;
    for _ in 0..100_000 {
        (q, w, speeds) = body.step(&q, &w, &speeds, &[0.0; 4], &Vector3::zeros(), 1e-3);
        drift = drift.max((body.momentum(&q, &w, &speeds) - h0).norm() / h0.norm());
    }
    assert!(drift <= 1e-10, "relative momentum drift {drift:e}");
    assert!(speeds[0].abs() < 90.0, "wheel 0 still at {}", speeds[0]);
}

/// Zero wheels is today's plant, bit for bit, in both precisions, over 1000 steps.
#[test]
fn no_wheels_is_the_rigid_body_bit_for_bit() {
    fn check<T: RealField + Copy>() {
        let m: Inertia<T> = paper_inertia_in();
        let wheeled = WheeledBody::new(m, Wheels::none()).unwrap();
        let rigid = RigidBody::new(m);
        let c = nalgebra::convert::<f64, T>;
        let tau = Vector3::new(c(0.01), c(-0.02), c(0.005));
        let (mut a, mut b) = (
            (
                Vector4::new(c(0.6), c(0.0), c(0.8), c(0.0)),
                Vector3::new(c(0.1), c(0.2), c(-0.3)),
            ),
            (
                Vector4::new(c(0.6), c(0.0), c(0.8), c(0.0)),
                Vector3::new(c(0.1), c(0.2), c(-0.3)),
            ),
        );
        let zero = [T::zero(); MAX_WHEELS];
        for _ in 0..1000 {
            let (q, w, _) = wheeled.step(&a.0, &a.1, &zero, &zero, &tau, c(1e-3));
            a = (q, w);
            b = rigid.step(&b.0, &b.1, &tau, c(1e-3));
            assert_eq!(a, b);
        }
    }
    check::<f64>();
    check::<f32>();
}

/// Each rule of the wheels' constructors, named.
#[test]
fn bad_wheels_are_refused_by_name() {
    let w = Wheel {
        axis: Vector3::x(),
        spin_inertia: 0.01,
        max_torque: 0.1,
        max_speed: 600.0,
    };
    let e = |r: Result<Wheels<f64>, geosmc::ParamError>| r.unwrap_err().to_string();
    assert_eq!(e(Wheels::new(&[w; 5])), "axes: must hold at most 4 entries");
    let zero = Wheel {
        axis: Vector3::zeros(),
        ..w
    };
    assert_eq!(e(Wheels::new(&[zero])), "axes: must be a nonzero vector");
    let nan = Wheel {
        axis: Vector3::new(f64::NAN, 0.0, 0.0),
        ..w
    };
    assert!(e(Wheels::new(&[nan])).starts_with("axes: must be finite"));
    for (name, bad) in [
        (
            "spin_inertia",
            Wheel {
                spin_inertia: 0.0,
                ..w
            },
        ),
        (
            "max_torque",
            Wheel {
                max_torque: -1.0,
                ..w
            },
        ),
        (
            "max_speed",
            Wheel {
                max_speed: f64::INFINITY,
                ..w
            },
        ),
    ] {
        assert!(e(Wheels::new(&[bad])).starts_with(name), "{name}");
    }
    let tiny = Inertia::new(Matrix3::identity() * 0.005).unwrap();
    let heavy = WheeledBody::new(tiny, Wheels::orthogonal(0.01, 0.1, 600.0).unwrap());
    assert_eq!(heavy.unwrap_err().param, "spin_inertia");
}
