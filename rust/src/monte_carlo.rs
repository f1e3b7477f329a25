//! Batch studies of the closed loop: per-run parameters drawn from `(seed, run index)` and
//! per-run metrics gathered without storing the trajectory.
//!
//! Everything here is `no_std` and allocation-free; the parallel map over runs lives in
//! [`crate::parallel`] (feature `parallel`). A run's parameters and noise depend only on the
//! seed and its index, so results are identical whatever the thread count or chunking.

use nalgebra::{convert, Matrix3, Matrix4, RealField, Vector3, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use crate::closed_loop::{run, Options, Recorder, Sample, SimulationError};
use crate::error::ParamError;
use crate::euclidean_smc::EuclideanSmc;
use crate::gsmc::{Gsmc, SignMode};
use crate::inertia::Inertia;
use crate::lagrange::Lagrangian;
use crate::noise::{Noise, NoiseLevel};
use crate::plant::RigidBody;
use crate::reference::{Profile, Reference};
use crate::s3::{identity, normalize};

/// How a run's start (or reference start) quaternion is chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Draw<T: RealField + Copy> {
    /// The same quaternion for every run.
    Fixed(Vector4<T>),
    /// Uniform on S³ (a normalized standard normal 4-vector).
    Uniform,
}

/// The distribution of the per-run parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread<T: RealField + Copy> {
    /// The controller's nominal inertia model `M̂`.
    pub inertia_model: Inertia<T>,
    /// Relative spread `σ ≥ 0`: `M̂_ij ← M̂_ij (1 + σ u_ij)`, `u_ij = u_ji ~ U(−1, 1)`, redrawn
    /// (up to 64 times, then `M̂` unperturbed) until positive definite.
    pub inertia_spread: T,
    /// The initial attitude.
    pub q0: Draw<T>,
    /// `ω(0)` uniform in the ball of this radius (rad/s); 0 for `ω(0) = 0`.
    pub omega0_max: T,
    /// The offset added to every `ω(0)` (rad/s).
    pub omega0: Vector3<T>,
    /// The reference's initial attitude.
    pub q_d0: Draw<T>,
}

/// The parameters of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec<T: RealField + Copy> {
    /// `q(0)`.
    pub q0: Vector4<T>,
    /// `ω(0)` (rad/s).
    pub omega0: Vector3<T>,
    /// `q_d(0)`.
    pub q_d0: Vector4<T>,
    /// The controller's inertia model `M̂` for this run.
    pub inertia_model: Inertia<T>,
}

/// A stream of draws for run `index` of `seed` (independent of the noise's stream).
fn rng(seed: u64, index: u64) -> ChaCha8Rng {
    // A fixed odd constant separates the parameter key from the noise key `seed`.
    let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x9E37_79B9_7F4A_7C15);
    r.set_stream(index);
    r
}

fn normal(r: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(r)
}

fn uniform(r: &mut ChaCha8Rng) -> f64 {
    StandardUniform.sample(r)
}

fn draw_quaternion<T: RealField + Copy>(d: &Draw<T>, r: &mut ChaCha8Rng) -> Vector4<T> {
    match d {
        Draw::Fixed(q) => *q,
        Draw::Uniform => loop {
            let x = Vector4::new(normal(r), normal(r), normal(r), normal(r));
            // Vectors shorter than 1e-3 are redrawn (probability ~1e-13), so no direction
            // is favoured by round-off.
            if x.norm() > 1e-3 {
                if let Some(u) = normalize(&x) {
                    break u.map(convert::<f64, T>);
                }
            }
        },
    }
}

impl<T: RealField + Copy> Spread<T> {
    /// The parameters of run `index` of `seed`.
    #[must_use]
    pub fn draw(&self, seed: u64, index: u64) -> RunSpec<T> {
        let mut r = rng(seed, index);
        let q0 = draw_quaternion(&self.q0, &mut r);
        let q_d0 = draw_quaternion(&self.q_d0, &mut r);
        // ω(0): a uniform direction times radius · u^(1/3) is uniform in the ball.
        let dir = Vector3::new(normal(&mut r), normal(&mut r), normal(&mut r));
        let n = dir.norm();
        let radius: f64 = libm::cbrt(uniform(&mut r));
        let ball = if n > 0.0 {
            dir * (radius / n)
        } else {
            Vector3::zeros()
        };
        let omega0 = self.omega0 + ball.map(convert::<f64, T>) * self.omega0_max;
        let mut inertia_model = self.inertia_model;
        if self.inertia_spread > T::zero() {
            let m = self.inertia_model.matrix();
            for _ in 0..64 {
                let mut p = Matrix3::zeros();
                for i in 0..3 {
                    for j in i..3 {
                        let u: T = convert(2.0 * uniform(&mut r) - 1.0);
                        let v = m[(i, j)] * (T::one() + self.inertia_spread * u);
                        p[(i, j)] = v;
                        p[(j, i)] = v;
                    }
                }
                if let Ok(candidate) = Inertia::new(p) {
                    inertia_model = candidate;
                    break;
                }
            }
        }
        RunSpec {
            q0,
            omega0,
            q_d0,
            inertia_model,
        }
    }
}

/// What one run is summarized by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics<T: RealField + Copy> {
    /// `‖q_e − 1̄‖` at the end.
    pub q_err_final: T,
    /// `min(‖q_e − 1̄‖, ‖q_e + 1̄‖)` at the end: the attitude error whatever the sign.
    pub attitude_err_final: T,
    /// The last time `‖q_e − 1̄‖ > 0.05` (0 if never), s.
    pub t_q_err_above_005: T,
    /// The last time `‖q_e − 1̄‖ > 0.01` (0 if never), s.
    pub t_q_err_above_001: T,
    /// The last time `‖s‖ > 0.01` (true state; 0 if never), s.
    pub t_s_above_001: T,
    /// The largest `‖τ‖` (N m).
    pub peak_tau: T,
    /// `E(t_final)`.
    pub energy: T,
    /// The angle travelled relative to the reference, `∫‖ω_e‖ dt` (rad).
    pub travel: T,
    /// The number of changes of the controller's sign `h`.
    pub switches: u64,
    /// The total variation of the torque, `Σ ‖τ_k − τ_{k−1}‖` (N m).
    pub tau_variation: T,
}

/// A [`Recorder`] that keeps only the running [`Metrics`] (record every step for exact
/// times; with `record_every = k` the times and integrals are sampled every k steps).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricsRecorder<T: RealField + Copy> {
    m: Metrics<T>,
    last: Option<(T, Vector3<T>, T, T)>,
    /// The largest ‖τ‖², the last q_e: their square root and norm are taken once, at the end.
    peak_tau_sq: T,
    last_q_e: Vector4<T>,
}

impl<T: RealField + Copy> Default for MetricsRecorder<T> {
    fn default() -> Self {
        Self {
            m: Metrics {
                q_err_final: T::zero(),
                attitude_err_final: T::zero(),
                t_q_err_above_005: T::zero(),
                t_q_err_above_001: T::zero(),
                t_s_above_001: T::zero(),
                peak_tau: T::zero(),
                energy: T::zero(),
                travel: T::zero(),
                switches: 0,
                tau_variation: T::zero(),
            },
            last: None,
            peak_tau_sq: T::zero(),
            last_q_e: identity(),
        }
    }
}

impl<T: RealField + Copy> MetricsRecorder<T> {
    /// The metrics of the samples seen so far.
    #[must_use]
    pub fn metrics(&self) -> Metrics<T> {
        let mut m = self.m;
        m.peak_tau = self.peak_tau_sq.sqrt();
        m.attitude_err_final = m.q_err_final.min((self.last_q_e + identity::<T>()).norm());
        m
    }
}

impl<T: RealField + Copy> Recorder<T> for MetricsRecorder<T> {
    fn record(&mut self, x: &Sample<T>) {
        let m = &mut self.m;
        let (c005, c001): (T, T) = (convert(0.05), convert(0.01));
        if x.q_err > c005 {
            m.t_q_err_above_005 = x.t;
        }
        if x.q_err > c001 {
            m.t_q_err_above_001 = x.t;
        }
        // Squared norms against squared levels: no square root per sample.
        if x.s.norm_squared() > c001 * c001 {
            m.t_s_above_001 = x.t;
        }
        self.peak_tau_sq = self.peak_tau_sq.max(x.tau.norm_squared());
        m.energy = x.energy;
        m.q_err_final = x.q_err;
        self.last_q_e = x.q_e;
        let rate = x.omega_e.norm();
        if let Some((t, tau, h, w)) = self.last {
            // Trapezoidal ∫‖ω_e‖ dt over the recorded samples.
            m.travel += (rate + w) * (x.t - t) * convert::<f64, T>(0.5);
            m.tau_variation += (x.tau - tau).norm();
            if x.h != h {
                m.switches += 1;
            }
        }
        self.last = Some((x.t, x.tau, x.h, rate));
    }
}

/// Which controller a study runs, with its gains (the inertia model comes per run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControllerSpec<T: RealField + Copy> {
    /// The GSMC (eq:CtrlS1).
    Gsmc {
        /// Virtual inertia `m0`, clipped per run into `[λmin(M̂), λmax(M̂)]`.
        m0: T,
        /// `λ > 0`.
        lambda: T,
        /// `K_r`, symmetric positive definite.
        k_r: Matrix4<T>,
        /// The sign rule.
        sign_mode: SignMode<T>,
    },
    /// The Euclidean baseline (eq:s0, a reconstruction).
    Baseline {
        /// Virtual inertia `m0`, clipped per run into `[λmin(M̂), λmax(M̂)]`.
        m0: T,
        /// `Λ`, symmetric positive definite.
        lambda: Matrix4<T>,
        /// `K_s`, symmetric positive definite.
        k_s: Matrix4<T>,
    },
}

/// Why a run produced no metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunError<T> {
    /// The state became non-finite.
    NonFinite(SimulationError<T>),
    /// A per-run parameter broke a rule (cannot happen for validated studies).
    Param(ParamError),
}

/// A batch study: one plant, one controller, the distribution of the per-run parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Study<T: RealField + Copy> {
    /// The plant's inertia `M`.
    pub plant: Inertia<T>,
    /// The controller and its gains.
    pub controller: ControllerSpec<T>,
    /// The per-run parameter distribution.
    pub spread: Spread<T>,
    /// The desired rate profile.
    pub profile: Profile<T>,
    /// The measurement noise, if any (stream = run index).
    pub noise: Option<NoiseLevel>,
    /// The seed of parameters and noise.
    pub seed: u64,
    /// The sample time (s).
    pub dt: T,
    /// The number of steps per run.
    pub steps: usize,
    /// The actuator limit, if any.
    pub tau_max: Option<T>,
    /// A constant disturbance torque (N m).
    pub disturbance: Vector3<T>,
}

/// The result of one run: its parameters, the `m0` used, and its metrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome<T: RealField + Copy> {
    /// The run index.
    pub index: u64,
    /// Its parameters.
    pub spec: RunSpec<T>,
    /// The `m0` used (clipped into `[λmin(M̂), λmax(M̂)]`).
    pub m0: T,
    /// Its metrics, or why there are none.
    pub metrics: Result<Metrics<T>, RunError<T>>,
}

impl<T: RealField + Copy> Study<T> {
    /// Runs number `index`: draws its parameters, runs the closed loop, summarizes it.
    /// No allocation.
    #[must_use]
    pub fn run(&self, index: u64) -> Outcome<T> {
        let spec = self.spread.draw(self.seed, index);
        let (lo, hi) = (
            spec.inertia_model.lambda_min(),
            spec.inertia_model.lambda_max(),
        );
        let m0 = match self.controller {
            ControllerSpec::Gsmc { m0, .. } | ControllerSpec::Baseline { m0, .. } => {
                m0.clamp(lo, hi)
            }
        };
        let metrics = self.metrics(index, &spec, m0);
        Outcome {
            index,
            spec,
            m0,
            metrics,
        }
    }

    /// The closed loop of one run; its noise stream is the run index.
    fn metrics(&self, index: u64, spec: &RunSpec<T>, m0: T) -> Result<Metrics<T>, RunError<T>> {
        let model = Lagrangian::new(spec.inertia_model, m0).map_err(RunError::Param)?;
        let mut reference = Reference::new(spec.q_d0, self.profile);
        let mut options = Options {
            dt: self.dt,
            steps: self.steps,
            record_every: 1,
            noise: self.noise.map(|l| Noise::new(l, self.seed, index)),
            disturbance: self.disturbance,
            tau_max: self.tau_max,
        };
        let body = RigidBody::new(self.plant);
        let mut rec = MetricsRecorder::default();
        let result = match self.controller {
            ControllerSpec::Gsmc {
                lambda,
                k_r,
                sign_mode,
                ..
            } => {
                let mut c = Gsmc::new(model, lambda, k_r, sign_mode).map_err(RunError::Param)?;
                run(
                    &body,
                    &mut c,
                    &mut reference,
                    &spec.q0,
                    &spec.omega0,
                    &mut options,
                    &mut rec,
                )
            }
            ControllerSpec::Baseline { lambda, k_s, .. } => {
                let mut c = EuclideanSmc::new(model, lambda, k_s).map_err(RunError::Param)?;
                run(
                    &body,
                    &mut c,
                    &mut reference,
                    &spec.q0,
                    &spec.omega0,
                    &mut options,
                    &mut rec,
                )
            }
        };
        result.map_err(RunError::NonFinite)?;
        Ok(rec.metrics())
    }
}
