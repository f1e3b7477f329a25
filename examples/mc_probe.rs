//! Times the batch engine per lane-step against the scalar path, one thread, side by side:
//! 32 runs of 10 s at 1 ms of a Monte Carlo study (uniform starts, ±30 % inertia models) with
//! the law named by the first argument (default `gsmc`), at each width and instruction set.
//! Then the same study with every number rounded to f32 (`Cast`), at f32's widths.
//! A second argument `w` runs only width `w`, on the instruction set it is built for (for
//! callgrind or `perf record`; `0` for every width), a third (`f64` or `f32`; `all` for
//! both) only that precision, and a fourth, `flight`, the same study on the benchmark's
//! flight sensors through the MEKF (a 5″/40″ star tracker at 5 Hz, 20 samples late, and a
//! STIM300-grade gyro), or `wheels`, on the benchmark's four-wheel pyramid.
//!
//! `cargo run --profile dist --example mc_probe [law] [w] [f64|f32|all] [flight|wheels]` (the
//! wheel's code generation; `--release` is the faster build of `pip install .`).

use std::time::Instant;

use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::precision::Cast;
use geosmc::{AnyController, Inertia, Options, Profile};
use geosmc_batch::{Engine, Isa, Lanes};
use nalgebra::{Matrix3, Vector3, Vector4};

const RUNS: u64 = 32;
const STEPS: u64 = 10_000;

fn main() {
    let m = Inertia::new(Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    ))
    .expect("eq:M is valid");
    let law = std::env::args().nth(1).unwrap_or_else(|| "gsmc".into());
    let only: Option<usize> = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .filter(|&w| w != 0);
    let precision = std::env::args().nth(3);
    let (f64_only, f32_only) = (
        precision.as_deref() == Some("f64"),
        precision.as_deref() == Some("f32"),
    );
    let Some(controller) = AnyController::table1(&law, m) else {
        eprintln!(
            "unknown law {law}; one of {:?}",
            AnyController::<f64>::NAMES
        );
        std::process::exit(2);
    };
    let spread = Spread::new(Draw::Uniform, Draw::Fixed(Vector4::new(1.0, 0.0, 0.0, 0.0)))
        .and_then(|s| s.with_inertia_spread(0.3))
        .expect("a valid spread");
    let profile = Profile::constant(Vector3::new(0.0, 0.0, 0.1)).expect("finite");
    let mut options = Options::new(1e-3, STEPS as usize).expect("dt > 0");
    if std::env::args().nth(4).as_deref() == Some("flight") {
        use geosmc::estimation::MekfSettings;
        use geosmc::sensors::{Gyro, Sensors, StarTracker};
        let (arcsec, deg_h) = (std::f64::consts::PI / 648_000.0, 1f64.to_radians() / 3600.0);
        let sensors = Sensors {
            star_tracker: StarTracker::new(5.0 * arcsec, 40.0 * arcsec, [0.0, 0.0, 1.0], 0.2)
                .expect("a star tracker")
                .with_latency(20),
            gyro: Gyro::new(
                0.15f64.to_radians() / 60.0,
                1e-7,
                [10.0 * deg_h, -10.0 * deg_h, 5.0 * deg_h],
            )
            .expect("a gyro"),
        };
        let settings = MekfSettings::new(0.1f64.to_radians(), 20.0 * deg_h).expect("a start");
        options = options
            .with_sensors(sensors, settings, 0)
            .expect("the grid");
    }
    let mut study = Study::new(m, controller, spread, profile, options, 0);
    if std::env::args().nth(4).as_deref() == Some("wheels") {
        use geosmc::actuators::drive::WheelDrive;
        use geosmc::actuators::wheels::{WheeledBody, Wheels};
        // The benchmark's pyramid (`geosmc.benchmark.WHEELS`), at rest.
        let wheels = Wheels::pyramid(
            0.6154797087,
            1.2e-3,
            0.05,
            6000.0 * std::f64::consts::PI / 30.0,
        )
        .expect("a pyramid");
        let body = WheeledBody::new(m, wheels).expect("the body");
        let drive = WheelDrive::new(body, &[0.0; 4]).expect("the drive");
        study = study.with_wheels(drive).expect("wheels");
    }
    // The scalar path and every width built (one per instruction set, `lane_table!`; f32 on
    // AVX-512 is its AVX2 copy).
    let configs = [
        (1, Isa::Baseline),
        (2, Isa::Baseline),
        (4, Isa::Avx2),
        (8, Isa::Avx512),
    ];
    for (w, isa) in configs {
        if only.is_some_and(|o| o != w) || f32_only {
            continue;
        }
        let Ok(engine) = Engine::new::<f64>(w, isa) else {
            println!("{law} f64 {w} lanes, {}: not available here", isa.name());
            continue;
        };
        time(&law, "f64", &study, engine);
    }
    // The same study with every number rounded to f32 (`Cast`), at f32's widths.
    let study32 = study.cast::<f32>();
    let configs32 = [(1, Isa::Baseline), (4, Isa::Baseline), (8, Isa::Avx2)];
    for (w, isa) in configs32 {
        if only.is_some_and(|o| o != w) || f64_only {
            continue;
        }
        let Ok(engine) = Engine::new::<f32>(w, isa) else {
            println!("{law} f32 {w} lanes, {}: not available here", isa.name());
            continue;
        };
        time(&law, "f32", &study32, engine);
    }
}

/// Runs the study's first `RUNS` runs on `engine` and prints the time per lane-step.
fn time<T: Lanes + std::fmt::Debug>(law: &str, precision: &str, study: &Study<T>, engine: Engine) {
    let start = Instant::now();
    let out = engine.run(study, 0..RUNS, &|| false);
    let ns = start.elapsed().as_secs_f64() / (RUNS * STEPS) as f64 * 1e9;
    let q_err = out[3].metrics.map(|x| x.q_err_final);
    println!(
        "{law} {precision} {} lanes, {}: {ns:.1} ns per lane-step (run 3: {q_err:?})",
        engine.width(),
        engine.isa().name()
    );
}
