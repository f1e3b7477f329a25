//! The batch engine's first slice, measured: `RigidBody::step` (RK4 of eq:KinQ/eq:DynB under a
//! held torque, q renormalized) of `L` runs side by side in SIMD lanes, against the same runs
//! one by one, side by side in one run. Each benchmark advances `L` runs by 1000 steps and
//! reports lane-steps per second (`Throughput::Elements`), so the times compare per lane-step.
//!
//! - `scalar`: `L` runs one after another in `f64` / `f32`;
//! - `lanesL`: simba's `AutoSimd` arrays compiled for the build's baseline (SSE2 on x86-64);
//! - `lanesL_avx2`, `lanesL_avx512`: the same generic code inside a `#[target_feature]`
//!   function chosen at run time (`is_x86_feature_detected!`), without FMA, so the lanes
//!   stay bit-identical to the scalar runs (tests/rust/batch.rs).
//!
//! Then the whole engine (`batch_monte_carlo/gsmc`): the closed loop with the Monte Carlo
//! metrics, per lane-step, at every width and instruction set, in f64 and f32.
//!
//! `cargo bench --bench batch`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use geosmc::monte_carlo::{Draw, Spread, Study};
use geosmc::precision::Cast;
use geosmc::{AnyController, Inertia, Options, Profile, RigidBody};
use geosmc_batch::{Engine, Isa, Lanes};
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4, convert};
use simba::simd::{AutoF32x8, AutoF32x16, AutoF64x4, AutoF64x8};

const STEPS: usize = 1000;

fn m<T: RealField + Copy>() -> Matrix3<T> {
    Matrix3::new(
        3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484,
    )
    .map(convert::<f64, T>)
}

/// `n` steps of one body (or one batch of bodies), in place.
#[inline(always)]
fn steps<T>(body: &RigidBody<T>, q: &mut Vector4<T>, w: &mut Vector3<T>, tau: &Vector3<T>, dt: T)
where
    T: SimdRealField + Copy,
    T::Element: RealField + Copy,
{
    for _ in 0..STEPS {
        (*q, *w) = body.step(q, w, tau, dt);
    }
}

/// `steps` compiled for `$feature`, to be called only where the CPU has it.
macro_rules! dispatched {
    ($name:ident, $feature:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        fn $name<T>(b: &RigidBody<T>, q: &mut Vector4<T>, w: &mut Vector3<T>, t: &Vector3<T>, dt: T)
        where
            T: SimdRealField + Copy,
            T::Element: RealField + Copy,
        {
            steps(b, q, w, t, dt);
        }
    };
}
dispatched!(steps_avx2, "avx2");
dispatched!(steps_avx512, "avx512f");

/// One step function of the dispatched ones, as a pointer.
type Steps<T> = unsafe fn(&RigidBody<T>, &mut Vector4<T>, &mut Vector3<T>, &Vector3<T>, T);

/// The start of every lane: Table 1's inertia, q = (0.8, 0.6, 0, 0), a small rate and torque.
fn start<T>() -> (RigidBody<T>, Vector4<T>, Vector3<T>, Vector3<T>, T)
where
    T: SimdRealField + Copy,
    T::Element: RealField + Copy,
{
    let c = |x: f64| T::splat(convert::<f64, T::Element>(x));
    let scalar = Inertia::<T::Element>::new(m()).expect("eq:M is valid");
    let lanes = vec![scalar; T::LANES];
    let body = RigidBody::new(Inertia::<T>::from_lanes(&lanes).expect("one per lane"));
    let q = Vector4::new(c(0.8), c(0.6), c(0.0), c(0.0));
    (
        body,
        q,
        Vector3::new(c(0.1), c(-0.2), c(0.3)),
        Vector3::new(c(0.01), c(0.0), c(-0.02)),
        c(1e-3),
    )
}

fn lanes<T>(c: &mut Criterion, group: &str, scalar_lanes: usize)
where
    T: SimdRealField + Copy,
    T::Element: RealField + Copy,
{
    let mut g = c.benchmark_group(group);
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.throughput(Throughput::Elements((STEPS * scalar_lanes) as u64));
    let l = T::LANES;
    let (body, q0, w0, tau, dt) = start::<T::Element>();
    g.bench_function("scalar", |b| {
        b.iter(|| {
            for _ in 0..scalar_lanes {
                let (mut q, mut w) = (q0, w0);
                steps(black_box(&body), &mut q, &mut w, &tau, dt);
                black_box((q, w));
            }
        })
    });
    let (body, q0, w0, tau, dt) = start::<T>();
    g.bench_function(format!("lanes{l}"), |b| {
        b.iter(|| {
            let (mut q, mut w) = (q0, w0);
            steps(black_box(&body), &mut q, &mut w, &tau, dt);
            black_box((q, w));
        })
    });
    #[cfg(target_arch = "x86_64")]
    {
        let variants: [(&str, bool, Steps<T>); 2] = [
            ("avx2", is_x86_feature_detected!("avx2"), steps_avx2::<T>),
            (
                "avx512",
                is_x86_feature_detected!("avx512f"),
                steps_avx512::<T>,
            ),
        ];
        for (feature, _, run) in variants.into_iter().filter(|v| v.1) {
            g.bench_function(format!("lanes{l}_{feature}"), |b| {
                b.iter(|| {
                    let (mut q, mut w) = (q0, w0);
                    // SAFETY: the CPU has the feature `run` is compiled for (detected above).
                    unsafe { run(black_box(&body), &mut q, &mut w, &tau, dt) };
                    black_box((q, w));
                })
            });
        }
    }
    g.finish();
}

/// The whole engine: 16 runs of 1 s at 1 ms of a GSMC Monte Carlo study (uniform starts,
/// ±30 % models, metrics only) on one thread, per lane-step, at every width and instruction
/// set the engine has, in `f64` and in the same study rounded to `f32`. `scalar` is
/// `lanes=1` in `f64`, the reference of the ratios.
fn engine(c: &mut Criterion) {
    const RUNS: u64 = 16;
    let m = Inertia::new(m::<f64>()).expect("eq:M is valid");
    let spread = Spread::new(Draw::Uniform, Draw::Fixed(Vector4::new(1.0, 0.0, 0.0, 0.0)))
        .and_then(|s| s.with_inertia_spread(0.3))
        .expect("a valid spread");
    let study = Study::new(
        m,
        AnyController::table1("gsmc", m).expect("in the registry"),
        spread,
        Profile::constant(Vector3::new(0.0, 0.0, 0.1)).expect("finite"),
        Options::new(1e-3, STEPS).expect("dt > 0"),
        0,
    );
    let single = study.cast::<f32>();
    let mut g = c.benchmark_group("batch_monte_carlo/gsmc");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sample_size(20);
    g.throughput(Throughput::Elements(RUNS * STEPS as u64));
    for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
        for &w in [1].iter().chain(f64::widths(isa)) {
            if w == 1 && isa != Isa::Baseline {
                continue;
            }
            let engine = Engine::new::<f64>(w, isa).expect("a width of the engine");
            let name = if w == 1 {
                "scalar".into()
            } else {
                format!("f64x{w}_{}", isa.name())
            };
            g.bench_function(name, |b| {
                b.iter(|| black_box(engine.run(&study, 0..RUNS, &|| false)))
            });
        }
        for &w in [1].iter().chain(f32::widths(isa)) {
            if w == 1 && isa != Isa::Baseline {
                continue;
            }
            let engine = Engine::new::<f32>(w, isa).expect("a width of the engine");
            g.bench_function(format!("f32x{w}_{}", isa.name()), |b| {
                b.iter(|| black_box(engine.run(&single, 0..RUNS, &|| false)))
            });
        }
    }
    g.finish();
}

fn batch(c: &mut Criterion) {
    lanes::<AutoF64x4>(c, "batch_rigid_body_step/f64x4", 4);
    lanes::<AutoF64x8>(c, "batch_rigid_body_step/f64x8", 8);
    lanes::<AutoF32x8>(c, "batch_rigid_body_step/f32x8", 8);
    lanes::<AutoF32x16>(c, "batch_rigid_body_step/f32x16", 16);
    engine(c);
}

criterion_group!(benches, batch);
criterion_main!(benches);
