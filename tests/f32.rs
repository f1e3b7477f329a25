//! The core in `f32`: the 100 s Table 1 runs (ideal, dt = 1 ms) of the GSMC and of the
//! baseline in `f32` follow the `f64` runs to 1e-4 in `‖q_e − 1̄‖` at every recorded sample
//! (every 100th step).

mod common;

use geosmc::closed_loop::{recorded_samples, run, Options, Recorder, Sample};
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{convert, Matrix4, RealField, Vector3, Vector4};

fn c<T: RealField + Copy>(x: f64) -> T {
    convert::<f64, T>(x)
}

fn model<T: RealField + Copy>() -> (Inertia<T>, Lagrangian<T>) {
    let inertia = common::paper_inertia_in::<T>();
    (inertia, Lagrangian::new(inertia, c(6.0)).expect("m0 = 6"))
}

/// `(t, ‖q_e − 1̄‖)` of every recorded sample, in `f64`.
struct QErr(Vec<(f64, f64)>);

impl<T: RealField + Copy + Into<f64>> Recorder<T> for QErr {
    fn record(&mut self, s: &Sample<T>) {
        self.0.push((s.t.into(), s.q_err.into()));
    }
}

const STEPS: usize = 100_000;
const EVERY: usize = 100;

/// The ideal Table 1 run of `controller` in `T`: 100 s at 1 ms, every 100th sample.
fn table1<T, C>(controller: &mut C) -> Vec<(f64, f64)>
where
    T: RealField + Copy + Into<f64>,
    C: Controller<T>,
{
    let (inertia, _) = model::<T>();
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let q0 = Vector4::new(0.0, u[0], u[1], u[2]).map(c::<T>);
    let mut reference = Reference::new(
        identity(),
        Profile::Constant(Vector3::new(0.0, 0.0, 0.1).map(c::<T>)),
    );
    let mut options = Options {
        dt: c(1e-3),
        steps: STEPS,
        record_every: EVERY,
        noise: None,
        disturbance: Vector3::zeros(),
        tau_max: None,
    };
    let mut rec = QErr(Vec::with_capacity(recorded_samples(STEPS, EVERY)));
    run(
        &RigidBody::new(inertia),
        controller,
        &mut reference,
        &q0,
        &Vector3::zeros(),
        &mut options,
        &mut rec,
    )
    .expect("finite run");
    rec.0
}

fn gsmc<T: RealField + Copy>() -> Gsmc<T> {
    Gsmc::new(
        model::<T>().1,
        c(0.1),
        Matrix4::identity() * c::<T>(3.0),
        SignMode::None,
    )
    .unwrap()
}

fn baseline<T: RealField + Copy>() -> EuclideanSmc<T> {
    EuclideanSmc::new(
        model::<T>().1,
        Matrix4::identity() * c::<T>(0.1),
        Matrix4::identity() * c::<T>(3.0),
    )
    .unwrap()
}

/// Checks `|q_err_f32 − q_err_f64| ≤ 1e-4` at every sample; prints the largest difference
/// and where it is (`cargo test --test f32 -- --nocapture`).
fn agree(name: &str, single: &[(f64, f64)], double: &[(f64, f64)]) {
    assert_eq!(single.len(), recorded_samples(STEPS, EVERY));
    assert_eq!(single.len(), double.len());
    let (mut worst, mut at) = (0.0f64, 0usize);
    for (k, (a, b)) in single.iter().zip(double).enumerate() {
        assert!(
            (a.0 - b.0).abs() <= 1e-6 * b.0.max(1.0),
            "{name}: sample {k} times differ"
        );
        let d = (a.1 - b.1).abs();
        if d > worst {
            (worst, at) = (d, k);
        }
    }
    let (t, e) = double[at];
    let every_10s: Vec<String> = (0..single.len())
        .step_by(100)
        .map(|k| {
            format!(
                "{:.0}s {:.1e}",
                double[k].0,
                (single[k].1 - double[k].1).abs()
            )
        })
        .collect();
    println!(
        "{name}: |q_err f32 - f64| every 10 s: {}",
        every_10s.join(", ")
    );
    println!(
        "{name}: max |q_err f32 - f64| = {worst:.3e} at t = {t:.1} s (q_err f64 = {e:.3e}); \
         final f64 {:.3e}, f32 {:.3e}",
        double[double.len() - 1].1,
        single[single.len() - 1].1
    );
    assert!(
        worst <= 1e-4,
        "{name}: f32 and f64 differ by {worst:e} in q_err at t = {t} s"
    );
}

#[test]
fn gsmc_in_f32_follows_f64() {
    let double = table1::<f64, _>(&mut gsmc::<f64>());
    let single = table1::<f32, _>(&mut gsmc::<f32>());
    agree("gsmc", &single, &double);
}

#[test]
fn baseline_in_f32_follows_f64() {
    let double = table1::<f64, _>(&mut baseline::<f64>());
    let single = table1::<f32, _>(&mut baseline::<f32>());
    agree("baseline", &single, &double);
}
