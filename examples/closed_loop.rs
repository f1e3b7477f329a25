//! Runs N steps (first argument, default 100000) of the Table 1 GSMC closed loop at
//! dt = 1 ms and prints the final state. Made for counting instructions per step:
//!
//! ```text
//! cargo build --release --example closed_loop
//! valgrind --tool=callgrind target/release/examples/closed_loop 1000
//! valgrind --tool=callgrind target/release/examples/closed_loop 101000
//! ```
//! (difference of the two totals) / 100000 = instructions per closed-loop step.

use geosmc::closed_loop::{run, Options, Recorder, Sample};
use geosmc::s3::identity;
use geosmc::{Gsmc, Inertia, Lagrangian, Profile, Reference, RigidBody, SignMode};
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};

/// Keeps only the last sample: no allocation in the loop.
struct Last(Option<Sample<f64>>);

impl Recorder<f64> for Last {
    fn record(&mut self, s: &Sample<f64>) {
        self.0 = Some(*s);
    }
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100_000);
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    let Ok(inertia) = Inertia::new(m) else {
        eprintln!("eq:M must be symmetric positive definite");
        std::process::exit(1);
    };
    let Ok(model) = Lagrangian::new(inertia, 6.0) else {
        eprintln!("m0 = 6 must lie in [λmin(M), λmax(M)]");
        std::process::exit(1);
    };
    let Ok(mut gsmc) = Gsmc::new(model, 0.1, Matrix4::identity() * 3.0, SignMode::None) else {
        eprintln!("invalid GSMC parameters");
        std::process::exit(1);
    };
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let q0 = Vector4::new(0.0, u[0], u[1], u[2]);
    let mut reference = Reference::new(identity(), Profile::Constant(Vector3::new(0.0, 0.0, 0.1)));
    let mut options = Options {
        dt: 1e-3,
        steps,
        record_every: steps.max(1),
        noise: None,
        disturbance: Vector3::zeros(),
        tau_max: None,
    };
    let mut last = Last(None);
    match run(
        &RigidBody::new(inertia),
        &mut gsmc,
        &mut reference,
        &q0,
        &Vector3::zeros(),
        &mut options,
        &mut last,
    ) {
        Ok((q, omega)) => {
            println!("steps {steps}  t = {:.3} s", steps as f64 * 1e-3);
            println!(
                "q     = [{:.9}, {:.9}, {:.9}, {:.9}]",
                q[0], q[1], q[2], q[3]
            );
            println!(
                "omega = [{:.9}, {:.9}, {:.9}]",
                omega[0], omega[1], omega[2]
            );
            if let Some(s) = last.0 {
                println!("|q_e - 1| = {:.3e}  E = {:.6}", s.q_err, s.energy);
            }
        }
        Err(e) => {
            eprintln!("state became non-finite at step {} (t = {} s)", e.step, e.t);
            std::process::exit(1);
        }
    }
}
