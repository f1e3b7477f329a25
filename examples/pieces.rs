//! Instruction counts of the pieces of a closed-loop step, for profiling with callgrind:
//!
//! ```text
//! cargo build --profile dist --example pieces
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/dist/examples/pieces gsmc 1000
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/dist/examples/pieces gsmc 11000
//! ```
//! (difference of the totals) / 10000 = instructions per call. Pieces: any registry name
//! (`gsmc`, `euclidean_smc`, …: one command of that law through the registry), `err` (one
//! tracking error), `rk4` (one plant step), `ref` (one reference advance), `norm` (one
//! normalization), `study` (one Monte Carlo run of N/1000 s).

use std::hint::black_box;

use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{Matrix3, Vector3, Vector4};

fn main() -> Result<(), ParamError> {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_default();
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    let inertia = Inertia::new(m)?;
    let body = RigidBody::new(inertia);
    let omega_d = Vector3::new(0.0, 0.0, 0.1);
    let mut reference = Reference::new(identity(), Profile::constant(omega_d)?)?;
    let d = reference.desired();
    let mut q = Vector4::new(0.5, 0.5, 0.5, 0.5);
    let mut w = Vector3::new(0.1, 0.2, 0.3);
    let mut acc = Vector3::zeros();
    if which == "study" {
        let study = Study::new(
            inertia,
            AnyController::table1("gsmc", inertia).expect("gsmc is in the registry"),
            Spread::new(Draw::Uniform, Draw::Fixed(identity()))?.with_inertia_spread(0.3)?,
            Profile::constant(omega_d)?,
            Options::new(1e-3, n)?,
            0,
        );
        let o = study.run(black_box(0));
        println!("{:?}", o.metrics.map(|x| x.q_err_final));
        return Ok(());
    }
    let mut law = AnyController::table1(&which, inertia);
    for k in 0..n {
        match (which.as_str(), law.as_mut()) {
            (_, Some(c)) => acc += c.command(black_box(&q), black_box(&w), black_box(&d)).tau,
            ("err", _) => {
                acc += TrackingError::new(black_box(&q), black_box(&w), &d.q_d, &d.omega_d).v;
            }
            ("rk4", _) => (q, w) = body.step(black_box(&q), black_box(&w), &Vector3::zeros(), 1e-3),
            ("ref", _) => {
                reference.advance(black_box(k as f64 * 1e-3));
                acc[0] += reference.desired().q_d[0];
            }
            ("norm", _) => q = geosmc::s3::normalize(black_box(&q)).unwrap_or(q),
            _ => {}
        }
    }
    println!("{acc:?} {q:?} {w:?}");
    Ok(())
}
