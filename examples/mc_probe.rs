use geosmc::batch::{Engine, Isa};
use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::{AnyController, Inertia, Options, Profile};
use nalgebra::{Matrix3, Vector3};
use std::time::Instant;
fn main() {
    let m = Inertia::new(Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    ))
    .unwrap();
    let law = std::env::args().nth(1).unwrap_or("gsmc".into());
    let study = Study::new(
        m,
        AnyController::table1(&law, m).unwrap(),
        Spread::new(
            Draw::Uniform,
            Draw::Fixed(nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0)),
        )
        .unwrap()
        .with_inertia_spread(0.3)
        .unwrap(),
        Profile::constant(Vector3::new(0.0, 0.0, 0.1)).unwrap(),
        Options::from_duration(10.0, 1e-3).unwrap(),
        0,
    );
    let only: Option<usize> = std::env::args().nth(2).map(|s| s.parse().unwrap());
    for (w, isa) in [
        (1, Isa::Baseline),
        (2, Isa::Baseline),
        (4, Isa::Baseline),
        (8, Isa::Baseline),
        (4, Isa::Avx2),
        (8, Isa::Avx2),
    ] {
        if only.is_some_and(|o| o != w || isa != Isa::Baseline) {
            continue;
        }
        let e = Engine::new::<f64>(w, isa).unwrap();
        let t = Instant::now();
        let out = e.run(&study, 0..32, &|| false);
        let el = t.elapsed().as_secs_f64();
        println!(
            "{law} w={w} {:?}: {:.1} ns/lane-step  {:?}",
            isa,
            el / (32.0 * 10000.0) * 1e9,
            out[3].metrics.map(|m| m.q_err_final)
        );
    }
}
