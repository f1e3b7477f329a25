//! The Rust side of the C API's equality test: the Table 1 run of every registry controller
//! through the core's own `closed_loop::run`, printed as `embedded/c/table1.c` prints the C
//! loop's samples (every number as the hex of its IEEE bits).
//!
//! `cargo run --release -p geosmc-capi-check --bin table1_reference -- <steps_f32>
//! <steps_f64> <every>`; scripts/embedded.sh compares its output with the host C test's and
//! with the firmware's.

use geosmc::closed_loop::run;
use geosmc::{AnyController, Inertia, Options, Profile, Recorder, Reference, RigidBody, Sample};
use nalgebra::{Matrix3, RealField, Vector3, Vector4, convert};

/// The IEEE bits of a scalar, as hex of its width.
trait Hex: RealField + Copy {
    const NAME: &'static str;
    fn hex(self) -> String;
}

impl Hex for f32 {
    const NAME: &'static str = "f32";
    fn hex(self) -> String {
        format!("{:08x}", self.to_bits())
    }
}

impl Hex for f64 {
    const NAME: &'static str = "f64";
    fn hex(self) -> String {
        format!("{:016x}", self.to_bits())
    }
}

/// Prints each recorded sample as a `state` line.
struct Lines(&'static str);

impl<T: Hex> Recorder<T> for Lines {
    fn record(&mut self, s: &Sample<T>) {
        let mut line = format!("state {} {} {}", T::NAME, self.0, s.step);
        for x in s.q.iter().chain(s.omega.iter()).chain(s.tau.iter()) {
            line.push(' ');
            line.push_str(&x.hex());
        }
        println!("{line}");
    }
}

/// The Table 1 run of `name` in precision `T`: the constants as the C loop has them (decimal
/// literals rounded to `T`).
fn table1<T: Hex>(name: &'static str, steps: usize, every: usize) {
    let c = |x: f64| convert::<f64, T>(x);
    let m = Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    )
    .map(c);
    let m = Inertia::new(m).expect("Table 1's inertia is valid");
    let q0 = Vector4::new(
        0.0,
        0.2672612419124244,
        0.5345224838248488,
        0.8017837257372732,
    )
    .map(c);
    let profile = Profile::constant(Vector3::new(0.0, 0.0, 0.1).map(c)).expect("finite");
    let reference = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0).map(c), profile).expect("unit");
    let options = Options::new(c(1e-3), steps)
        .and_then(|o| o.with_record_every(every))
        .expect("valid options");
    let mut controller = AnyController::table1(name, m).expect("a registry name");
    run(
        &RigidBody::new(m),
        &mut controller,
        &reference,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut Lines(name),
    )
    .expect("a finite run");
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a count"))
        .collect();
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let (steps_f32, steps_f64, every) = (arg(0, 1000), arg(1, 1000), arg(2, 100));
    for name in AnyController::<f64>::NAMES {
        table1::<f32>(name, steps_f32, every);
        table1::<f64>(name, steps_f64, every);
    }
}
