//! Instruction counts of the pieces of a closed-loop step, for profiling with callgrind:
//!
//! ```text
//! cargo build --release --example pieces
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/pieces gsmc 1000
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/pieces gsmc 11000
//! ```
//! (difference of the totals) / 10000 = instructions per call. Pieces: `gsmc` (one GSMC
//! command), `err` (one tracking error), `rk4` (one plant step), `ref` (one reference
//! advance), `norm` (one normalization), `study` (Monte Carlo runs of N/1000 s each).

use std::hint::black_box;

use geosmc::monte_carlo::{ControllerSpec, Draw, Spread, Study};
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_default();
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    let (Ok(inertia), true) = (Inertia::new(m), true) else {
        return;
    };
    let Ok(model) = Lagrangian::new(inertia, 6.0) else {
        return;
    };
    let Ok(mut g) = Gsmc::new(model, 0.1, Matrix4::identity() * 3.0, SignMode::None) else {
        return;
    };
    let body = RigidBody::new(inertia);
    let omega_d = Vector3::new(0.0, 0.0, 0.1);
    let mut reference = Reference::new(identity(), Profile::Constant(omega_d));
    let d = reference.desired();
    let mut q = Vector4::new(0.5, 0.5, 0.5, 0.5);
    let mut w = Vector3::new(0.1, 0.2, 0.3);
    let mut acc = Vector3::zeros();
    if which == "study" {
        let study = Study {
            plant: inertia,
            controller: ControllerSpec::Gsmc {
                m0: 6.0,
                lambda: 0.1,
                k_r: Matrix4::identity() * 3.0,
                sign_mode: SignMode::None,
            },
            spread: Spread {
                inertia_model: inertia,
                inertia_spread: 0.3,
                q0: Draw::Uniform,
                omega0_max: 0.0,
                omega0: Vector3::zeros(),
                q_d0: Draw::Fixed(identity()),
            },
            profile: Profile::Constant(omega_d),
            noise: None,
            seed: 0,
            dt: 1e-3,
            steps: n,
            tau_max: None,
            disturbance: Vector3::zeros(),
        };
        let o = study.run(black_box(0));
        println!("{:?}", o.metrics.map(|x| x.q_err_final));
        return;
    }
    for k in 0..n {
        match which.as_str() {
            "gsmc" => acc += g.command(black_box(&q), black_box(&w), black_box(&d)).tau,
            "err" => acc += TrackingError::new(black_box(&q), black_box(&w), &d.q_d, &d.omega_d).v,
            "rk4" => (q, w) = body.step(black_box(&q), black_box(&w), &Vector3::zeros(), 1e-3),
            "ref" => {
                reference.advance(black_box(k as f64 * 1e-3));
                acc[0] += reference.desired().q_d[0];
            }
            "norm" => q = geosmc::s3::normalize(black_box(&q)).unwrap_or(q),
            _ => {}
        }
    }
    println!("{acc:?} {q:?} {w:?}");
}
