//! The core in `f32`, a contract of every law of the registry: the 100 s Table 1 run (ideal,
//! dt = 1 ms) of each law in `f32` follows its `f64` run to 1e-4 in `‖q_e − 1̄‖` at every
//! recorded sample (every 100th step).
//!
//! Why 1e-4: f32 rounds at ε ≈ 1.2e-7 per operation; the loop is contracting, so the error
//! does not grow with the number of steps but settles at the rounding of one step amplified
//! by the loop's sensitivity (the transient, where ‖q_e − 1̄‖ ~ 1, is where it peaks). The
//! measured worst case is ~2e-5 (printed with `--nocapture`); a law with a wrong f32 path
//! (a constant rounded to zero, an overflow) misses by orders of magnitude.

use crate::common;

use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::s3::identity;
use geosmc::*;
use nalgebra::{RealField, Vector3, Vector4, convert};

fn c<T: RealField + Copy>(x: f64) -> T {
    convert::<f64, T>(x)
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

/// The ideal Table 1 run of the law `name` in `T`: 100 s at 1 ms, every 100th sample.
fn table1<T>(name: &str) -> Vec<(f64, f64)>
where
    T: RealField + Copy + Into<f64>,
{
    let inertia = common::paper_inertia_in::<T>();
    let mut controller = AnyController::table1(name, inertia).expect("a registry name");
    let u = Vector3::new(1.0, 2.0, 3.0).normalize();
    let q0 = Vector4::new(0.0, u[0], u[1], u[2]).map(c::<T>);
    let omega_d = Vector3::new(0.0, 0.0, 0.1).map(c::<T>);
    let reference = Reference::new(identity(), Profile::constant(omega_d).unwrap()).unwrap();
    let options = Options::new(c(1e-3), STEPS)
        .and_then(|o| o.with_record_every(EVERY))
        .unwrap();
    let mut rec = QErr(Vec::with_capacity(options.recorded_samples()));
    run(
        &RigidBody::new(inertia),
        &mut controller,
        &reference,
        &q0,
        &Vector3::zeros(),
        &options,
        &mut rec,
    )
    .expect("finite run");
    rec.0
}

/// Checks `|q_err_f32 − q_err_f64| ≤ 1e-4` at every sample; prints the largest difference
/// and where it is (`cargo test --test integration f32:: -- --nocapture`).
fn agree(name: &str, single: &[(f64, f64)], double: &[(f64, f64)]) {
    assert_eq!(single.len(), STEPS / EVERY + 1);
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
fn every_law_in_f32_follows_f64() {
    for name in AnyController::<f64>::NAMES {
        let double = table1::<f64>(name);
        let single = table1::<f32>(name);
        agree(name, &single, &double);
    }
}

/// The constant-rate reference in f32 follows its closed form `q_d0 ⊗ exp(ω_d t)` (in f64)
/// over 100 s of 1 ms steps. On an f32 time grid `(k+1) dt − k dt` differs from `dt` by up
/// to ~1 % at t ~ 100 s, and the reference must take that rounding as the same step with a
/// small residual (`Reference::advance`), neither re-evaluating sines every step nor
/// dropping the residual (which drifted 7e-4 rad in 1000 steps). The bound: at most 100
/// products between anchors in f32, each rounding at ~2ε = 2.4e-7 (2.4e-5 if every rounding
/// went the same way), and q_d(t) itself at the f32 `t` (|ω_d| ulp(t) ≤ 5e-6 rad at 100 s);
/// measured 2.7e-6 and 4.6e-6 (`--nocapture`), 1e-5 allowed.
#[test]
fn the_f32_reference_follows_its_closed_form() {
    for omega in [Vector3::new(0.0, 0.0, 0.1), Vector3::new(0.3, -0.2, 0.5)] {
        let profile = Profile::constant(omega.map(|x| x as f32)).unwrap();
        let mut r = Reference::new(Vector4::new(1.0f32, 0.0, 0.0, 0.0), profile).unwrap();
        let mut worst = 0.0f64;
        for k in 1..=STEPS {
            let t1 = k as f32 * 1e-3_f32;
            r.advance(t1);
            let exact = s3::exp(&(omega * f64::from(t1)));
            let got = r.desired().q_d.map(f64::from);
            worst = worst.max((got - exact).norm().min((got + exact).norm()));
        }
        println!(
            "|ω_d| = {:.2}: max |q_d f32 − closed form| = {worst:.2e}",
            omega.norm()
        );
        assert!(worst <= 1e-5, "the f32 reference drifts by {worst:e}");
    }
}
