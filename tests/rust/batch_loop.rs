//! The batch engine's closed loop (`Study::run_lanes`, `closed_loop::run_lanes`): every lane
//! equals the scalar run of its index, bit for bit, for every controller of the registry and
//! every sign mode, at every width, in f64 and f32.
//!
//! The studies are built so that lanes fall on both sides of what would branch in a scalar
//! run: uniform start attitudes put `q0,e` of about half the lanes below zero (the sign rules
//! choose `h = −1` there and `+1` elsewhere), the hysteresis margin is crossed by some lanes
//! and not others, a torque limit saturates some lanes' torques and not others', a sinusoidal
//! reference makes `ω̇_d ≠ 0` (the feed-forward branch), and a noisy study draws each lane's
//! noise from its own stream. Outcomes compare by their `Debug` text, which is the shortest
//! round-trip form of every float, so equal text means equal bits (NaN aside; none occurs).

use geosmc::actuators::drive::{Fault, WheelDrive};
use geosmc::actuators::friction::Friction;
use geosmc::actuators::wheels::{WheeledBody, Wheels};
use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::run;
use geosmc::controllers::MrpFeedback;
use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::precision::Cast;
use geosmc::{
    AnyController, Gsmc, Inertia, NoiseLevel, Options, Profile, Recorder, Reference, RigidBody,
    Sample, SignMode,
};
use geosmc_batch::{Batch, Engine, Isa, Lanes, Start, simulate};
use nalgebra::{Matrix3, RealField, Vector3, Vector4, convert};

fn m<T: RealField + Copy>() -> Inertia<T> {
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    Inertia::new(m.map(convert::<f64, T>)).expect("eq:M is valid")
}

/// The controllers under test: every registry law at its Table 1 gains, the GSMC in both
/// switching modes and the MRP law with (limited) integral action.
fn controllers<T: RealField + Copy>() -> Vec<(String, AnyController<T>)> {
    let mut out: Vec<(String, AnyController<T>)> = AnyController::<T>::NAMES
        .iter()
        .map(|name| (name.to_string(), AnyController::table1(name, m()).unwrap()))
        .collect();
    for mode in [SignMode::Memoryless, SignMode::Hysteresis] {
        let g = Gsmc::table1(m())
            .with_sign_mode(mode, convert(0.1))
            .unwrap();
        out.push((format!("gsmc/{}", mode.name()), g.into()));
    }
    let mrp = MrpFeedback::table1(m())
        .with_integral(convert(0.002), Some(convert(0.5)))
        .unwrap();
    out.push(("mrp_feedback/integral".into(), mrp.into()));
    out
}

/// A study whose lanes differ: uniform starts, ±20 % inertia models, rates, and the options.
/// The references start from uniform attitudes too, so each lane has its own.
fn study<T: RealField + Copy>(c: AnyController<T>, options: Options<T>) -> Study<T> {
    study_from(c, options, Draw::Uniform)
}

/// [`study`] with the references' starts drawn from `q_d0`: `Draw::Fixed` gives every lane
/// one shared reference, which the loop advances once and broadcasts.
fn study_from<T: RealField + Copy>(
    c: AnyController<T>,
    options: Options<T>,
    q_d0: Draw<T>,
) -> Study<T> {
    let spread = Spread::new(Draw::Uniform, q_d0)
        .unwrap()
        .with_inertia_spread(convert(0.2))
        .unwrap()
        .with_omega0(Vector3::zeros(), convert(0.3))
        .unwrap();
    let profile = Profile::sinusoid(
        Vector3::new(0.0, 0.0, 0.1).map(convert),
        Vector3::new(0.05, 0.0, 0.02).map(convert),
        convert(0.7),
    )
    .unwrap();
    Study::new(m(), c, spread, profile, options, 2024)
}

/// The option sets: plain; saturated at 0.2 N m (Table 1's laws exceed it at the start of
/// most runs, not all); noisy; flight sensors through the MEKF.
fn option_sets<T: RealField + Copy>() -> Vec<(&'static str, Options<T>)> {
    use geosmc::estimation::MekfSettings;
    use geosmc::sensors::{Gyro, Sensors, StarTracker};
    let base = Options::new(convert(1e-3), 3000).unwrap();
    let sensors = Sensors {
        star_tracker: StarTracker::new(3e-5, 2e-4, [0.0, 0.0, 1.0], 0.05)
            .unwrap()
            .with_latency(3)
            .with_outage(1.0, 1.5)
            .unwrap(),
        gyro: Gyro::new(2e-5, 5e-7, [1e-3, -2e-3, 5e-4]).unwrap(),
    };
    let settings = MekfSettings::new(1e-2, 1e-3).unwrap();
    vec![
        ("plain", base),
        ("saturated", base.with_tau_max(convert(0.2)).unwrap()),
        (
            "noisy",
            base.with_noise(NoiseLevel::PAPER, 11)
                .with_record_every(7)
                .unwrap(),
        ),
        (
            "flight",
            base.with_sensors(sensors, settings, 12)
                .unwrap()
                .with_record_every(7)
                .unwrap(),
        ),
    ]
}

/// Every width of `T` on every instruction set this CPU has: the engine's outcomes equal the
/// scalar runs of their indices, for every controller and option set. The loop is compiled in
/// the library, once per (width, instruction set, precision), and only run from here.
fn lanes_equal_scalar<T: Lanes>(runs: u64) {
    for (name, c) in controllers::<T>() {
        for (which, options) in option_sets::<T>() {
            // The saturated and flight studies share one reference (advanced once and
            // broadcast); the others give each lane its own.
            let q_d0 = match which {
                "saturated" | "flight" => {
                    Draw::Fixed(Vector4::new(0.5, 0.5, -0.5, 0.5).map(convert))
                }
                _ => Draw::Uniform,
            };
            let study = study_from(c, options, q_d0);
            let scalar: Vec<_> = (0..runs).map(|i| study.run(i)).collect();
            let mut sides = [0_usize; 2];
            for s in &scalar {
                // q0,e = (q_d* ⊗ q)₀ = q_d · q at t = 0.
                let q0e_negative = s.spec.q0.dot(&s.spec.q_d0) < nalgebra::zero();
                sides[usize::from(q0e_negative)] += 1;
            }
            assert!(
                sides[0] > 0 && sides[1] > 0,
                "lanes on both sides of q0,e = 0"
            );
            for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
                for &width in T::widths(isa) {
                    let engine = Engine::new::<T>(width, isa).unwrap();
                    let out = engine.run(&study, 0..runs, &|| false);
                    for (i, o) in out.iter().enumerate() {
                        assert_eq!(
                            format!("{o:?}"),
                            format!("{:?}", scalar[i]),
                            "{name}, {which}, {width} lanes on {}, run {i}",
                            isa.name()
                        );
                    }
                }
            }
        }
    }
}

/// `f64` at every width (19 runs: a partial last batch at every width).
#[test]
fn f64_lanes_equal_the_scalar_runs() {
    lanes_equal_scalar::<f64>(19);
}

/// `f32` at every width: the `f64` study rounded to `f32` is what
/// `monte_carlo(precision="f32")` runs.
#[test]
fn f32_lanes_equal_the_scalar_runs() {
    lanes_equal_scalar::<f32>(19);
}

/// Every sample's state, torque, errors and sliding variable, in order.
#[derive(Clone, Default)]
struct Trace(Vec<f64>);

impl Recorder<f64> for Trace {
    fn record(&mut self, s: &Sample<f64>) {
        self.0.extend([s.t, s.q_err, s.q_err_measured, s.energy]);
        self.0
            .extend(s.q.iter().chain(&s.omega).chain(&s.tau).chain(&s.q_d));
        self.0.extend(s.diagnostics.s.iter().flatten());
        self.0.extend(s.diagnostics.h);
        if let Some(e) = &s.estimate {
            self.0
                .extend(e.q_hat.iter().chain(&e.omega_hat).chain(&e.omega_gyro));
            self.0
                .extend(e.bias_hat.iter().chain(&e.bias).chain(&e.attitude_error));
            self.0.extend(e.sigma_attitude.iter().chain(&e.sigma_bias));
            self.0.extend([e.nees, e.nis]);
        }
    }
}

/// The options of run `i` of the batch: its own seed.
fn seeded(options: &Options<f64>, i: u64) -> Options<f64> {
    match options.flight() {
        Some(f) => options
            .with_sensors(*f.sensors(), *f.settings(), 100 + i)
            .unwrap(),
        None if options.noise().is_some() => options.with_noise(NoiseLevel::PAPER, 100 + i),
        None => *options,
    }
}

/// `batch::simulate`: each of 7 runs (a partial last batch at every width) from its own start,
/// reference and noise seed equals the scalar `closed_loop::run` of it, on every instruction
/// set this CPU has, for every controller and option set.
#[test]
fn simulate_equals_scalar_runs() {
    let profile = Profile::sinusoid(
        Vector3::new(0.0, 0.0, 0.1),
        Vector3::new(0.05, 0.0, 0.02),
        0.7,
    )
    .unwrap();
    let starts = |options: &Options<f64>| -> Vec<Start<f64>> {
        (0..7)
            .map(|i| {
                let a = 0.9 * i as f64;
                let q0 = Vector4::new(a.cos(), a.sin() * 0.6, -a.sin() * 0.8, 0.0);
                let q_d0 = Vector4::new(1.0, 0.0, 0.1 * i as f64, 0.0).normalize();
                Start {
                    q0,
                    omega0: Vector3::new(0.05 * i as f64, -0.1, 0.02),
                    reference: Reference::new(q_d0, profile).unwrap(),
                    noise: seeded(options, i).noise_source(0),
                }
            })
            .collect()
    };
    for (name, c) in controllers::<f64>() {
        for (which, options) in option_sets::<f64>() {
            let starts = starts(&options);
            for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
                let mut traces = vec![Trace::default(); starts.len()];
                let batch = Batch {
                    body: m(),
                    wheels: None,
                    controller: &c,
                    options: &options,
                };
                let out = simulate(isa, &batch, &starts, &mut traces).unwrap();
                for (i, s) in starts.iter().enumerate() {
                    let mut alone = Trace::default();
                    let options = &seeded(&options, i as u64);
                    let end = run(
                        &RigidBody::new(m()),
                        &mut c.clone(),
                        &s.reference,
                        &s.q0,
                        &s.omega0,
                        options,
                        &mut alone,
                    );
                    let what = format!("{name}, {which}, {}, run {i}", isa.name());
                    assert_eq!(format!("{:?}", out[i]), format!("{end:?}"), "{what}");
                    assert_eq!(
                        format!("{:?}", traces[i].0),
                        format!("{:?}", alone.0),
                        "{what}"
                    );
                }
            }
        }
    }
}

/// The cast study is the same study in `f32`: the same draws (rounded), and its runs end
/// near the `f64` runs. The bound 1e-4 on `‖q_e − 1̄‖` at 3 s is measured, not tuned: the
/// largest difference over these laws and runs is printed; `tests/f32.rs` finds 1.8e-5 on
/// the 100 s Table 1 run, and a 3 s run has not converged, so its error is larger and still
/// moving.
#[test]
fn the_cast_study_is_the_same_study_in_f32() {
    let mut worst = 0.0f64;
    for (name, c) in controllers::<f64>() {
        let s64 = study(c, option_sets::<f64>()[0].1);
        let s32 = s64.cast::<f32>();
        for i in 0..8 {
            let (a, b) = (s64.run(i), s32.run(i));
            assert_eq!(b.spec.q0, a.spec.q0.map(|x| x as f32), "{name}, run {i}");
            assert_eq!(
                b.spec.q_d0,
                a.spec.q_d0.map(|x| x as f32),
                "{name}, run {i}"
            );
            let (ma, mb) = (a.metrics.unwrap(), b.metrics.unwrap());
            let d = (f64::from(mb.q_err_final) - ma.q_err_final).abs();
            worst = worst.max(d);
            assert!(d < 1e-4, "{name}, run {i}: |Δ q_err_final| = {d:e}");
            assert_eq!(b.cast::<f64>().index, a.index);
        }
    }
    println!("largest |Δ q_err_final| between f64 and f32 runs: {worst:e}");
}

/// A halted study returns at once: the batches not yet begun are skipped, not each begun and
/// stopped (10⁷ runs took 3.6 s to answer a Ctrl-C before; issue "Hardening, second pass" 6).
#[test]
fn a_halted_study_skips_the_runs_it_has_not_begun() {
    let options = Options::from_duration(100.0, 1e-3).unwrap();
    let s = study(AnyController::table1("gsmc", m()).unwrap(), options);
    let halted = geosmc_batch::parallel::run_batch(
        &s,
        0,
        10_000_000,
        Some(2),
        Engine::auto::<f64>(),
        &|| true,
    );
    assert!(halted.unwrap().is_empty());
    // Not halted, the same call runs (a short range, to the end).
    let short = Options::from_duration(0.01, 1e-3).unwrap();
    let s = study(AnyController::table1("gsmc", m()).unwrap(), short);
    let all =
        geosmc_batch::parallel::run_batch(&s, 0, 9, Some(2), Engine::auto::<f64>(), &|| false)
            .unwrap();
    assert_eq!(
        all.iter().map(|o| o.index).collect::<Vec<_>>(),
        (0..9).collect::<Vec<_>>()
    );
}

/// The four-wheel pyramid of the benchmark's scenarios, with friction, under limits that the
/// Table 1 laws hit (0.05 N m, 60 rad/s: the wheels saturate in torque and in speed), spun
/// up unevenly, one wheel unpowered from step 800 and one stuck from step 1900.
fn wheels<T: RealField + Copy>() -> WheelDrive<T> {
    let c = |x: f64| convert::<f64, T>(x);
    let w = Wheels::pyramid(c(0.6154797087), c(1.2e-3), c(0.05), c(60.0))
        .and_then(|w| w.with_friction(&[Friction::new(c(2e-4), c(1e-6)).unwrap(); 4]))
        .unwrap();
    let body = WheeledBody::new(m(), w).unwrap();
    let speeds = [10.0, -20.0, 5.0, 0.0].map(c);
    WheelDrive::new(body, &speeds)
        .and_then(|d| d.with_failure(1, 800, Fault::Unpowered))
        .and_then(|d| d.with_failure(3, 1900, Fault::Seized))
        .unwrap()
}

/// Every width and instruction set on the wheels: each outcome of a study on reaction wheels
/// equals the scalar run of its index, for every law and option set, in f64 and f32 (the
/// f64 study rounded). The scalar run is the wheel loop of `simulate` (`AnyVehicle::Wheels`).
fn wheel_lanes_equal_scalar<T: Lanes>(runs: u64) {
    let drive = wheels::<f64>();
    for (name, c) in controllers::<f64>() {
        for (which, options) in option_sets::<f64>() {
            let study64 = study(c, options).with_wheels(drive).unwrap();
            let study = study64.cast::<T>();
            let scalar: Vec<_> = (0..runs).map(|i| study.run(i)).collect();
            for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
                for &width in T::widths(isa) {
                    let engine = Engine::new::<T>(width, isa).unwrap();
                    let out = engine.run(&study, 0..runs, &|| false);
                    for (i, o) in out.iter().enumerate() {
                        assert_eq!(
                            format!("{o:?}"),
                            format!("{:?}", scalar[i]),
                            "{name}, {which}, on wheels, {width} lanes on {}, run {i}",
                            isa.name()
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn f64_lanes_on_wheels_equal_the_scalar_runs() {
    wheel_lanes_equal_scalar::<f64>(9);
}

#[test]
fn f32_lanes_on_wheels_equal_the_scalar_runs() {
    wheel_lanes_equal_scalar::<f32>(9);
}

/// Each run of a study on wheels is the closed loop of `simulate` on them (the study adds
/// nothing but the draws), and the wheels change the runs: they are not the rigid body's.
#[test]
fn a_study_on_wheels_runs_the_wheel_loop() {
    let c = AnyController::table1("gsmc", m()).unwrap();
    let options = Options::new(1e-3, 3000).unwrap();
    let rigid = study(c, options);
    let s = rigid.with_wheels(wheels()).unwrap();
    for i in 0..3 {
        let o = s.run(i);
        let mut c = c.with_inertia(o.spec.inertia_model);
        let profile = Profile::sinusoid(
            Vector3::new(0.0, 0.0, 0.1),
            Vector3::new(0.05, 0.0, 0.02),
            0.7,
        )
        .unwrap(); // study()'s
        let reference = Reference::new(o.spec.q_d0, profile).unwrap();
        let mut metrics = geosmc::monte_carlo::MetricsRecorder::default();
        let end = run(
            &AnyVehicle::Wheels(wheels()),
            &mut c,
            &reference,
            &o.spec.q0,
            &o.spec.omega0,
            &options,
            &mut metrics,
        );
        assert_eq!(o.metrics, metrics.finished(end, &options), "run {i}");
        assert_ne!(o.metrics, rigid.run(i).metrics, "run {i}");
    }
}

/// `batch::simulate` on wheels: each of 7 runs equals the scalar `closed_loop::run` of its
/// start on the same wheels, on every instruction set, with the wheel speeds and motor torques
/// in every sample.
#[test]
fn simulate_on_wheels_equals_scalar_runs() {
    #[derive(Clone, Default)]
    struct Wheeled(Vec<f64>);
    impl Recorder<f64> for Wheeled {
        fn record(&mut self, s: &Sample<f64>) {
            self.0.extend([s.t, s.q_err]);
            self.0.extend(s.q.iter().chain(&s.omega).chain(&s.tau));
            let w = s.wheels.expect("wheels in every sample");
            self.0.extend(w.speed.iter().chain(&w.torque));
        }
    }
    let drive = wheels::<f64>();
    let profile = Profile::constant(Vector3::new(0.0, 0.0, 0.1)).unwrap();
    let starts: Vec<Start<f64>> = (0..7)
        .map(|i| {
            let a = 0.9 * i as f64;
            Start {
                q0: Vector4::new(a.cos(), a.sin() * 0.6, -a.sin() * 0.8, 0.0),
                omega0: Vector3::new(0.05 * i as f64, -0.1, 0.02),
                reference: Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), profile).unwrap(),
                noise: None,
            }
        })
        .collect();
    for (name, c) in controllers::<f64>() {
        let options = Options::new(1e-3, 2500)
            .unwrap()
            .with_record_every(5)
            .unwrap();
        for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
            let mut traces = vec![Wheeled::default(); starts.len()];
            let batch = Batch {
                body: m(),
                wheels: Some(&drive),
                controller: &c,
                options: &options,
            };
            let out = simulate(isa, &batch, &starts, &mut traces).unwrap();
            for (i, s) in starts.iter().enumerate() {
                let mut alone = Wheeled::default();
                let end = run(
                    &AnyVehicle::Wheels(drive),
                    &mut c.clone(),
                    &s.reference,
                    &s.q0,
                    &s.omega0,
                    &options,
                    &mut alone,
                );
                let what = format!("{name}, on wheels, {}, run {i}", isa.name());
                assert_eq!(format!("{:?}", out[i]), format!("{end:?}"), "{what}");
                assert_eq!(
                    format!("{:?}", traces[i].0),
                    format!("{:?}", alone.0),
                    "{what}"
                );
            }
        }
    }
}
