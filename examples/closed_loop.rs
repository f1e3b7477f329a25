//! Runs N steps (first argument, default 100000) of the Table 1 closed loop at dt = 1 ms
//! with the law named by the second argument (default `gsmc`; any registry name) and prints
//! the final state. Made for counting instructions per step:
//!
//! ```text
//! cargo build --profile dist --example closed_loop
//! valgrind --tool=callgrind target/dist/examples/closed_loop 1000
//! valgrind --tool=callgrind target/dist/examples/closed_loop 101000
//! ```
//! (difference of the two totals) / 100000 = instructions per closed-loop step.

use geosmc::closed_loop::run;
use geosmc::s3::identity;
use geosmc::{AnyController, Inertia, Options, Profile, Recorder, Reference, RigidBody, Sample};
use nalgebra::{Matrix3, Vector3, Vector4};

/// Keeps only the last sample: no allocation in the loop.
struct Last(Option<Sample<f64>>);

impl Recorder<f64> for Last {
    fn record(&mut self, s: &Sample<f64>) {
        self.0 = Some(*s);
    }
}

fn main() -> Result<(), geosmc::ParamError> {
    let mut args = std::env::args().skip(1);
    let steps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let name = args.next().unwrap_or_else(|| "gsmc".into());
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    );
    let inertia = Inertia::new(m)?;
    let Some(mut law) = AnyController::table1(&name, inertia) else {
        eprintln!(
            "unknown controller {name:?}; known: {:?}",
            AnyController::<f64>::NAMES
        );
        std::process::exit(2);
    };
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let q0 = Vector4::new(0.0, u[0], u[1], u[2]);
    let reference = Reference::new(identity(), Profile::constant(Vector3::new(0.0, 0.0, 0.1))?)?;
    let options = Options::new(1e-3, steps)?.with_record_every(steps.max(1))?;
    let mut last = Last(None);
    match run(
        &RigidBody::new(inertia),
        &mut law,
        &reference,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut last,
    ) {
        Ok((q, omega)) => {
            println!("{name}: steps {steps}  t = {:.3} s", steps as f64 * 1e-3);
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
            Ok(())
        }
        Err(e) => {
            eprintln!("state became non-finite at step {} (t = {} s)", e.step, e.t);
            std::process::exit(1);
        }
    }
}
