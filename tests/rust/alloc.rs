//! The core never allocates: a counting global allocator (this test binary only) checks that
//! every law of the registry (a contract: a new law is checked without an edit here), the
//! plant step, a whole noisy closed-loop run and a Monte Carlo run make zero heap
//! allocations.
//!
//! libtest runs tests on several threads at once and allocates on its own threads, so the
//! allocator counts only on a thread that has switched counting on ([`count`]), in a
//! thread-local counter: each measurement sees exactly the allocations of its own closure.

use crate::common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{RealField, Vector3, Vector4, convert};

thread_local! {
    /// Whether allocations on this thread are being counted.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    /// The allocations (alloc, alloc_zeroed, realloc) counted on this thread.
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// `System`, counting the allocations of threads that have switched counting on.
struct Counting;

fn note() {
    // `try_with`: during thread teardown the thread-locals may be gone; never panic here.
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            let _ = COUNT.try_with(|n| n.set(n.get() + 1));
        }
    });
}

// SAFETY: every call is forwarded unchanged to `System`; the bookkeeping touches only
// const-initialized thread-local `Cell`s, which neither allocate nor unwind.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: the caller upholds `GlobalAlloc::alloc`'s contract, which `System` shares.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: as for `alloc`.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was returned by `System` (every allocation goes through it).
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: as for `dealloc`; the caller upholds `realloc`'s contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` with counting on for this thread; returns its result and the number of heap
/// allocations it made.
fn count<R>(f: impl FnOnce() -> R) -> (R, usize) {
    COUNT.with(|n| n.set(0));
    COUNTING.with(|on| on.set(true));
    let r = f();
    COUNTING.with(|on| on.set(false));
    (r, COUNT.with(Cell::get))
}

fn c<T: RealField + Copy>(x: f64) -> T {
    convert::<f64, T>(x)
}

fn table1_q0<T: RealField + Copy>() -> Vector4<T> {
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    Vector4::new(0.0, u[0], u[1], u[2]).map(c::<T>)
}

fn reference<T: RealField + Copy>() -> Reference<T> {
    let omega_d = Vector3::new(0.0, 0.0, 0.1).map(c::<T>);
    Reference::new(identity(), Profile::constant(omega_d).unwrap()).unwrap()
}

/// Pushes every sample into a `Vec` sized beforehand, so pushing never reallocates.
struct Keep<T: RealField + Copy>(Vec<Sample<T>>);

impl<T: RealField + Copy> Recorder<T> for Keep<T> {
    fn record(&mut self, s: &Sample<T>) {
        self.0.push(*s);
    }
}

#[test]
fn the_counter_sees_allocations() {
    let (v, n) = count(|| black_box(Vec::<u64>::with_capacity(16)));
    assert_eq!(n, 1, "one Vec::with_capacity is one allocation");
    drop(v);
    let (mut v, n) = count(|| black_box(vec![1u8]));
    assert_eq!(n, 1);
    let ((), n) = count(|| v.reserve(1 << 20));
    assert_eq!(n, 1, "a growing reserve is one realloc");
    let ((), n) = count(|| black_box(()));
    assert_eq!(n, 0);
}

fn kernels<T: RealField + Copy>() {
    let inertia = common::paper_inertia_in::<T>();
    let body = RigidBody::new(inertia);
    let lagrange_body = LagrangeBody::new(Lagrangian::new(inertia, c(6.0)).unwrap());
    let mut r = reference::<T>();
    r.advance(c(1.0));
    let d = r.desired();
    let q = Vector4::new(0.3, 0.5, 0.6, 0.55).normalize().map(c::<T>);
    let omega = Vector3::new(0.02, -0.03, 0.05).map(c::<T>);
    let tau = Vector3::new(0.1, -0.2, 0.05).map(c::<T>);

    for (name, mut law) in common::every_law(inertia) {
        let (_, n) = count(|| black_box(law.command(black_box(&q), black_box(&omega), &d)));
        assert_eq!(n, 0, "{name}: command");
        let (_, n) = count(|| black_box(law.diagnostics(black_box(&q), black_box(&omega), &d)));
        assert_eq!(n, 0, "{name}: diagnostics");
        let (_, n) = count(|| black_box(law.with_inertia(black_box(inertia))));
        assert_eq!(n, 0, "{name}: with_inertia");
    }
    let (_, n) = count(|| black_box(body.step(black_box(&q), &omega, &tau, c(1e-3))));
    assert_eq!(n, 0, "RigidBody::step");
    let (_, n) = count(|| black_box(lagrange_body.advance(black_box(&q), &omega, &tau, c(1e-3))));
    assert_eq!(n, 0, "LagrangeBody::advance");
    let (_, n) = count(|| r.advance(black_box(c(1.001))));
    assert_eq!(n, 0, "Reference::advance");
    let mut noise = Noise::new(NoiseLevel::PAPER, 7, 0);
    let (_, n) = count(|| black_box(noise.measure(black_box(&q), &omega)));
    assert_eq!(n, 0, "Noise::measure");

    let (sensors, settings) = flight();
    let mut mekf =
        geosmc::estimation::Mekf::<T>::new(q, Vector3::zeros(), c(1e-3), c(1e-4), c(2e-5), c(5e-7));
    let r = sensors.star_tracker.covariance::<T>();
    let (_, n) = count(|| {
        mekf.propagate(black_box(&omega), c(1e-3));
        mekf.capture();
        mekf.propagate(black_box(&omega), c(1e-3));
        black_box(mekf.update(black_box(&q), &r))
    });
    assert_eq!(n, 0, "Mekf: propagate, capture, update");
    let flight = geosmc::estimation::Flight::new(sensors, settings, 1e-3).unwrap();
    let mut stage = Noise::flight(flight, 7, 0);
    let (_, n) = count(|| {
        for _ in 0..300 {
            black_box(stage.measure(black_box(&q), &omega));
        }
        black_box(stage.estimate::<T>())
    });
    assert_eq!(n, 0, "the flight stage");
}

/// A star tracker (10 Hz, 5 ms late) and a gyro with a bias, and the MEKF's start.
fn flight() -> (geosmc::sensors::Sensors, geosmc::estimation::MekfSettings) {
    use geosmc::sensors::{Gyro, Sensors, StarTracker};
    let sensors = Sensors {
        star_tracker: StarTracker::new(3e-5, 2e-4, [0.0, 0.0, 1.0], 0.1)
            .unwrap()
            .with_latency(5),
        gyro: Gyro::new(2e-5, 5e-7, [1e-4, -2e-4, 5e-5]).unwrap(),
    };
    (
        sensors,
        geosmc::estimation::MekfSettings::new(1e-3, 1e-4).unwrap(),
    )
}

#[test]
fn one_command_and_one_step_do_not_allocate() {
    kernels::<f64>();
    kernels::<f32>();
}

/// Table 1 for `steps` steps with the paper's noise, or the flight sensors, every sample
/// kept.
fn noisy_run<T: RealField + Copy>(
    name: &str,
    controller: &mut AnyController<T>,
    steps: usize,
    sensors: bool,
) {
    let body = RigidBody::new(common::paper_inertia_in::<T>());
    let r = reference::<T>();
    let options = Options::new(c(1e-3), steps).unwrap();
    let options = if sensors {
        let (sensors, settings) = flight();
        options.with_sensors(sensors, settings, 1).unwrap()
    } else {
        options.with_noise(NoiseLevel::PAPER, 1)
    };
    let samples = options.recorded_samples();
    let mut keep = Keep(Vec::with_capacity(samples));
    let (result, n) = count(|| {
        run(
            &body,
            controller,
            &r,
            &table1_q0(),
            &Vector3::zeros(),
            &options,
            &mut keep,
        )
    });
    assert!(result.is_ok(), "{name}");
    assert_eq!(keep.0.len(), samples, "{name}: every sample recorded");
    assert_eq!(keep.0.capacity(), samples, "{name}: the Vec never grew");
    assert_eq!(n, 0, "{name}: closed_loop::run allocated {n} times");
}

#[test]
fn a_noisy_closed_loop_run_does_not_allocate() {
    for sensors in [false, true] {
        for (name, mut law) in common::every_law(common::paper_inertia_in::<f64>()) {
            noisy_run::<f64>(&name, &mut law, 10_000, sensors);
        }
        for (name, mut law) in common::every_law(common::paper_inertia_in::<f32>()) {
            noisy_run::<f32>(&name, &mut law, 10_000, sensors);
        }
    }
}

fn study<T: RealField + Copy>(controller: AnyController<T>) -> Study<T> {
    let omega_d = Vector3::new(0.0, 0.0, 0.1).map(c::<T>);
    Study::new(
        common::paper_inertia_in(),
        controller,
        Spread::new(Draw::Uniform, Draw::Uniform)
            .and_then(|s| s.with_inertia_spread(c(0.3)))
            .and_then(|s| s.with_omega0(Vector3::zeros(), c(0.1)))
            .unwrap(),
        Profile::constant(omega_d).unwrap(),
        Options::new(c(1e-3), 100_000)
            .unwrap()
            .with_noise(NoiseLevel::PAPER, 3),
        3,
    )
}

#[test]
fn a_monte_carlo_run_does_not_allocate() {
    for (name, law) in common::every_law(common::paper_inertia_in::<f64>()) {
        let s = study::<f64>(law);
        let (outcome, n) = count(|| s.run(black_box(5)));
        assert!(outcome.metrics.is_ok(), "{name}");
        assert_eq!(n, 0, "{name}: Study::run allocated {n} times");
    }
}
