//! The Rust side of the C API's equality test: the Table 1 run of every registry controller
//! through the core's own `closed_loop::run`, printed as `embedded/c/table1.c` prints the C
//! loop's samples (every number as the hex of its IEEE bits), and for the controllers the C
//! loop also runs on wheels (`table1_on_wheels` in `embedded/c/table1.c`), the same run on the
//! four-wheel pyramid through `closed_loop::run` with a `WheelDrive`, and for the controllers
//! it runs on the MEKF (`table1_on_mekf`), the law on the estimate of the core's `Mekf` fed as
//! the C loop feeds it (`Estimated`, a controller that runs the filter before the law).
//!
//! `cargo run --release -p geosmc-capi-check --bin table1_reference -- <steps_f32>
//! <steps_f64> <every>`; scripts/embedded.sh compares its output with the host C test's and
//! with the firmware's.

use geosmc::actuators::drive::WheelDrive;
use geosmc::actuators::wheels::{Wheel, WheeledBody, Wheels};
use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::run;
use geosmc::controllers::{Command, Controller, Desired, Diagnostics};
use geosmc::estimation::Mekf;
use geosmc::s3::unit;
use geosmc::sensors::star_tracker::covariance;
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

/// The controllers whose run the C loop repeats on wheels (`table1_on_wheels`).
const ON_WHEELS: [&str; 2] = ["gsmc", "mrp_feedback"];

/// The controllers whose run the C loop repeats on the MEKF (`table1_on_mekf`).
const ON_MEKF: [&str; 1] = ["gsmc"];

/// The C loop's flight stage (`table1_estimate` in `embedded/c/table1_impl.h`) in front of a
/// law: at each step the gyro reads `ω + b`, the filter propagates with it (after step 0),
/// takes the true `q` every 100 steps, and the law sees `(q̂, ω̂)`. The C API's calls are the
/// core's (`unit` on the quaternions they take), so these are the same operations.
struct Estimated<'a, T: Hex> {
    law: AnyController<T>,
    mekf: Mekf<T>,
    r: Matrix3<T>,
    k: usize,
    hat: &'a core::cell::Cell<[T; 4]>,
}

impl<'a, T: Hex> Estimated<'a, T> {
    fn new(law: AnyController<T>, q0: &Vector4<T>, hat: &'a core::cell::Cell<[T; 4]>) -> Self {
        let c = |x: f64| convert::<f64, T>(x);
        // The C loop's constants, rounded to `T` as its `(REAL)` casts round them, and the
        // covariance as `geosmc_star_tracker_covariance_*` forms it.
        let r = covariance(
            c(2.42406840554768e-5),
            c(1.939254724438144e-4),
            &Vector3::new(T::zero(), T::zero(), T::one()),
        )
        .expect("a star tracker");
        let q0 = unit(q0, "q0").expect("a unit quaternion");
        let mekf = Mekf::new(q0, Vector3::zeros(), c(1e-3), c(1e-2), c(1e-5), c(1e-7));
        Self {
            law,
            mekf,
            r,
            k: 0,
            hat,
        }
    }
}

impl<T: Hex> Controller<T> for Estimated<'_, T> {
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, desired: &Desired<T>) -> Command<T> {
        let c = |x: f64| convert::<f64, T>(x);
        let gyro = omega + Vector3::new(c(1e-3), c(-2e-3), c(5e-4));
        if self.k > 0 {
            self.mekf.propagate(&gyro, c(1e-3));
        }
        if self.k % 100 == 0 {
            let q = unit(q, "q").expect("a unit quaternion");
            self.mekf
                .update(&q, &self.r)
                .expect("a positive-definite S");
        }
        self.k += 1;
        let (q_hat, omega_hat) = (self.mekf.attitude(), self.mekf.rate(&gyro));
        self.hat.set(q_hat.into());
        self.law.command(&q_hat, &omega_hat, desired)
    }

    fn diagnostics(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Diagnostics<T> {
        self.law.diagnostics(q, omega, desired)
    }

    fn reset(&mut self) {
        self.law.reset();
    }
}

/// The length of a run on wheels for a run of `steps` without (`table1_steps_on_wheels`):
/// a tenth, at least 1,100 steps or all of them if fewer.
fn steps_on_wheels(steps: usize) -> usize {
    (steps / 10).max(steps.min(1100))
}

/// Prints each recorded sample as a `state` line (on wheels: the name with `+rw`, and the
/// wheel speeds after the torque; on the MEKF: `+mekf`, and the estimate `q̂` the law saw,
/// which `Estimated` hands it in `hat`).
struct Lines<'a, T>(String, Option<&'a core::cell::Cell<[T; 4]>>);

impl<T: Hex> Recorder<T> for Lines<'_, T> {
    fn record(&mut self, s: &Sample<T>) {
        let mut line = format!("state {} {} {}", T::NAME, self.0, s.step);
        let speeds = s.wheels.map(|w| w.speed);
        let hat = self.1.map(|c| c.get());
        let speeds = match (&speeds, &hat) {
            (Some(v), _) => &v[..],
            (None, Some(h)) => &h[..],
            _ => &[][..],
        };
        for x in
            s.q.iter()
                .chain(s.omega.iter())
                .chain(s.tau.iter())
                .chain(speeds)
        {
            line.push(' ');
            line.push_str(&x.hex());
        }
        println!("{line}");
    }
}

/// The C loop's wheels (`embedded/c/table1_impl.h`): the benchmark's pyramid, axes
/// `(±1, ±1, 1)/√3`, 1.2e-3 kg m², 0.05 N m, 6000 rpm, at rest.
fn wheels<T: Hex>(m: Inertia<T>) -> WheelDrive<T> {
    let c = |x: f64| convert::<f64, T>(x);
    let wheel = |x: f64, y: f64| Wheel {
        axis: Vector3::new(x, y, 1.0).map(c),
        spin_inertia: c(1.2e-3),
        max_torque: c(0.05),
        max_speed: c(628.3185307179587),
    };
    let set = [
        wheel(1.0, 1.0),
        wheel(-1.0, 1.0),
        wheel(-1.0, -1.0),
        wheel(1.0, -1.0),
    ];
    let wheels = Wheels::new(&set).expect("valid wheels");
    let body = WheeledBody::new(m, wheels).expect("a hub inertia");
    WheelDrive::new(body, &[T::zero(); 4]).expect("four speeds")
}

/// The Table 1 run of `name` in precision `T`, on the C loop's wheels if `wheeled`, on the
/// MEKF's estimate if `estimated`: the constants as the C loop has them (decimal literals
/// rounded to `T`).
fn table1<T: Hex>(name: &'static str, wheeled: bool, estimated: bool, steps: usize, every: usize) {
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
    let (vehicle, label) = if wheeled {
        (AnyVehicle::Wheels(wheels(m)), format!("{name}+rw"))
    } else {
        (AnyVehicle::Rigid(RigidBody::new(m)), name.to_string())
    };
    let hat = core::cell::Cell::new([T::zero(); 4]);
    let omega0 = Vector3::zeros();
    let outcome = if estimated {
        let mut flight = Estimated::new(controller, &q0, &hat);
        let mut lines = Lines(format!("{label}+mekf"), Some(&hat));
        run(
            &vehicle,
            &mut flight,
            &reference,
            &q0,
            &omega0,
            &options,
            &mut lines,
        )
    } else {
        let mut lines = Lines(label, None);
        run(
            &vehicle,
            &mut controller,
            &reference,
            &q0,
            &omega0,
            &options,
            &mut lines,
        )
    };
    outcome.expect("a finite run");
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a count"))
        .collect();
    let arg = |i: usize, default: usize| args.get(i).copied().unwrap_or(default);
    let (steps_f32, steps_f64, every) = (arg(0, 1000), arg(1, 1000), arg(2, 100));
    for name in AnyController::<f64>::NAMES {
        for wheeled in [false, true] {
            if wheeled && !ON_WHEELS.contains(name) {
                continue;
            }
            let n = |steps| {
                if wheeled {
                    steps_on_wheels(steps)
                } else {
                    steps
                }
            };
            table1::<f32>(name, wheeled, false, n(steps_f32), every);
            table1::<f64>(name, wheeled, false, n(steps_f64), every);
        }
        if ON_MEKF.contains(name) {
            table1::<f32>(name, false, true, steps_on_wheels(steps_f32), every);
            table1::<f64>(name, false, true, steps_on_wheels(steps_f64), every);
        }
    }
}
