//! Criterion benchmarks of the core, each in `f64` and `f32`:
//!
//! - `command/<law>`: one `Controller::command` of every law of the registry (`gsmc`:
//!   eq:CtrlS1 + eq:Tff; `euclidean_smc`: eq:s0; …), through `AnyController`, as the closed
//!   loop calls it;
//! - `plant_rhs`: one `System::rhs` of `EulerPlant` (eq:KinQ, eq:DynB);
//! - `rigid_body_step`: one `RigidBody::step` (RK4 under a held torque, then renormalize q);
//! - `closed_loop_step`: one step of the sampled-data loop (measure → GSMC → RK4 →
//!   renormalize → advance q_d), timed three ways: `closed_loop::run` over 1000 steps
//!   recording only t = 0 and t_N (`run1000_record_ends`), the same recording every step
//!   into a recorder that keeps nothing (`run1000_record_every`), and a hand-written per-step
//!   closure (`direct`). The `run1000_*` times are per 1000 steps (`Throughput::Elements`);
//!   divide by 1000 for one step;
//! - `table1_100s/<law>`: the whole 100 s Table 1 run of every law (100 000 steps,
//!   dt = 1 ms, ideal).
//!
//! Table 1: q(0) = [0, ū], ū = [1,2,3]/‖·‖, ω(0) = 0, q_d(0) = 1̄, ω_d = [0,0,0.1] constant,
//! m0 = 6, K_r = 3 I4, λ = 0.1, baseline K_s = 3 I4, Λ = 0.1 I4, M of eq:M.
//!
//! `cargo bench --bench core` (a few minutes on 2 cores).

use std::hint::black_box;
use std::time::Duration;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main};
use geosmc::closed_loop::{Options, Recorder, Sample, run};
use geosmc::plant::{EulerPlant, pack};
use geosmc::s3::identity;
use geosmc::{AnyController, Controller, Desired, Inertia, Profile, Reference, RigidBody, System};
use nalgebra::{Matrix3, RealField, SVector, Vector3, Vector4, convert};

/// The sample time of Table 1 (s).
const DT: f64 = 1e-3;
/// 100 s at 1 ms.
const STEPS_100S: usize = 100_000;

/// Everything of Table 1 in the scalar `T`, with the law `law` of the registry.
struct Table1<T: RealField + Copy> {
    inertia: Inertia<T>,
    law: AnyController<T>,
    body: RigidBody<T>,
    reference: Reference<T>,
    q0: Vector4<T>,
    omega0: Vector3<T>,
    dt: T,
}

fn c<T: RealField + Copy>(x: f64) -> T {
    convert::<f64, T>(x)
}

impl<T: RealField + Copy> Table1<T> {
    fn new(law: &str) -> Self {
        let m = Matrix3::new(
            3.6046, -0.0706, 0.1491, //
            -0.0706, 8.6868, 0.0449, //
            0.1491, 0.0449, 9.3484,
        )
        .map(c::<T>);
        let inertia = Inertia::new(m).expect("eq:M is SPD");
        let law = AnyController::table1(law, inertia).expect("a registry name");
        let omega_d = Vector3::new(0.0, 0.0, 0.1).map(c::<T>);
        let u = Vector3::new(1.0, 2.0, 3.0).normalize();
        Self {
            inertia,
            law,
            body: RigidBody::new(inertia),
            reference: Reference::new(identity(), Profile::constant(omega_d).expect("finite"))
                .expect("a unit q_d(0)"),
            q0: Vector4::new(0.0, u[0], u[1], u[2]).map(c::<T>),
            omega0: Vector3::zeros(),
            dt: c(DT),
        }
    }

    /// A representative mid-transient state (not the special ω = 0 of t = 0) and the
    /// reference at t = 1 s.
    fn point(&self) -> (Vector4<T>, Vector3<T>, Desired<T>) {
        let q = Vector4::new(0.3, 0.5, 0.6, 0.55).normalize().map(c::<T>);
        let omega = Vector3::new(0.02, -0.03, 0.05).map(c::<T>);
        let mut r = self.reference;
        r.advance(c(1.0));
        (q, omega, r.desired())
    }

    fn options(&self, steps: usize, record_every: usize) -> Options<T> {
        Options::new(self.dt, steps)
            .and_then(|o| o.with_record_every(record_every))
            .expect("valid options")
    }
}

/// Keeps nothing; `black_box` makes the compiler build every sample it is given.
struct Discard;

impl<T: RealField + Copy> Recorder<T> for Discard {
    fn record(&mut self, sample: &Sample<T>) {
        black_box(sample);
    }
}

type Group<'a> = BenchmarkGroup<'a, WallTime>;

/// One command of the law `law` at a mid-transient point.
fn command<T: RealField + Copy>(g: &mut Group, name: &str, law: &str) {
    let mut s = Table1::<T>::new(law);
    let (q, omega, d) = s.point();
    g.bench_function(name, |b| {
        b.iter(|| {
            s.law
                .command(black_box(&q), black_box(&omega), black_box(&d))
        });
    });
}

fn plant_rhs<T: RealField + Copy>(g: &mut Group, name: &str) {
    let s = Table1::<T>::new("gsmc");
    let (q, omega, _) = s.point();
    let plant = EulerPlant {
        inertia: s.inertia,
        tau: Vector3::new(0.1, -0.2, 0.05).map(c::<T>),
    };
    let x: SVector<T, 7> = pack(&q, &omega);
    g.bench_function(name, |b| {
        b.iter(|| black_box(&plant).rhs(black_box(T::zero()), black_box(&x)));
    });
}

fn rigid_body_step<T: RealField + Copy>(g: &mut Group, name: &str) {
    let s = Table1::<T>::new("gsmc");
    let (q, omega, _) = s.point();
    let tau = Vector3::new(0.1, -0.2, 0.05).map(c::<T>);
    g.bench_function(name, |b| {
        b.iter(|| {
            s.body.step(
                black_box(&q),
                black_box(&omega),
                black_box(&tau),
                black_box(s.dt),
            )
        });
    });
}

/// `closed_loop::run` over 1000 steps of the Table 1 GSMC (from t = 0).
fn run1000<T: RealField + Copy>(g: &mut Group, name: &str, record_every: usize) {
    let mut s = Table1::<T>::new("gsmc");
    let options = s.options(1000, record_every);
    g.bench_function(name, |b| {
        b.iter(|| {
            run(
                &s.body,
                &mut s.law,
                &s.reference,
                black_box(&s.q0),
                black_box(&s.omega0),
                &options,
                &mut Discard,
            )
        });
    });
}

/// One closed-loop step written out: measure (ideal) → GSMC → RK4 + renormalize → advance
/// q_d. The state runs along the Table 1 trajectory and starts over every 100 s.
fn direct_step<T: RealField + Copy>(g: &mut Group, name: &str) {
    let mut s = Table1::<T>::new("gsmc");
    let (mut q, mut omega, mut k) = (s.q0, s.omega0, 0usize);
    s.reference.reset();
    g.bench_function(name, |b| {
        b.iter(|| {
            let desired = s.reference.desired();
            let cmd = s.law.command(black_box(&q), black_box(&omega), &desired);
            (q, omega) = s.body.step(&q, &omega, &cmd.tau, s.dt);
            k += 1;
            if k == STEPS_100S {
                (q, omega, k) = (s.q0, s.omega0, 0);
                s.reference.reset();
            } else {
                s.reference.advance(c::<T>(k as f64) * s.dt);
            }
            black_box(&q);
        });
    });
}

/// The whole 100 s Table 1 run of `law`, recording only t = 0 and t = 100 s.
fn table1_100s<T: RealField + Copy>(g: &mut Group, name: &str, law: &str) {
    let mut s = Table1::<T>::new(law);
    let options = s.options(STEPS_100S, STEPS_100S);
    g.bench_function(name, |b| {
        b.iter(|| {
            run(
                &s.body,
                &mut s.law,
                &s.reference,
                black_box(&s.q0),
                black_box(&s.omega0),
                &options,
                &mut Discard,
            )
        });
    });
}

/// A group of one benchmark in both precisions.
fn pair(
    c: &mut Criterion,
    name: &str,
    setup: impl Fn(&mut Group),
    f64_bench: fn(&mut Group, &str),
    f32_bench: fn(&mut Group, &str),
) {
    let mut g = c.benchmark_group(name);
    setup(&mut g);
    f64_bench(&mut g, "f64");
    f32_bench(&mut g, "f32");
    g.finish();
}

fn short(g: &mut Group) {
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
}

fn kernels(c: &mut Criterion) {
    for law in AnyController::<f64>::NAMES {
        let mut g = c.benchmark_group(format!("command/{law}"));
        short(&mut g);
        command::<f64>(&mut g, "f64", law);
        command::<f32>(&mut g, "f32", law);
        g.finish();
    }
    pair(c, "plant_rhs", short, plant_rhs::<f64>, plant_rhs::<f32>);
    pair(
        c,
        "rigid_body_step",
        short,
        rigid_body_step::<f64>,
        rigid_body_step::<f32>,
    );
}

fn closed_loop(c: &mut Criterion) {
    for (label, every) in [("run1000_record_ends", 1000), ("run1000_record_every", 1)] {
        let mut g = c.benchmark_group(format!("closed_loop_step/{label}"));
        short(&mut g);
        g.throughput(Throughput::Elements(1000));
        run1000::<f64>(&mut g, "f64", every);
        run1000::<f32>(&mut g, "f32", every);
        g.finish();
    }
    pair(
        c,
        "closed_loop_step/direct",
        short,
        direct_step::<f64>,
        direct_step::<f32>,
    );
    for law in AnyController::<f64>::NAMES {
        let mut g = c.benchmark_group(format!("table1_100s/{law}"));
        g.sample_size(20)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(2));
        table1_100s::<f64>(&mut g, "f64", law);
        table1_100s::<f32>(&mut g, "f32", law);
        g.finish();
    }
}

criterion_group!(benches, kernels, closed_loop);
criterion_main!(benches);
