//! The sampled-data closed loop (NOTES, "Sampled-data loop"). Each step of length `dt`:
//! measure (with noise if enabled), compute `τ` once, saturate it if a limit is set, hold it
//! over the step (zero-order hold) with the disturbance added, advance the plant with RK4,
//! renormalize `q`. The energy integral is then exact: `E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½`.
//!
//! A run is a pure function of its arguments: [`run`] resets the controller, starts the
//! reference from `t = 0` and draws its noise from a fresh generator, so two runs with the
//! same arguments are identical. Nothing here allocates: samples go to a [`Recorder`] the
//! caller owns and has sized.

use nalgebra::{RealField, Vector3, Vector4, convert};

use crate::controllers::{Controller, Diagnostics};
use crate::error::{ParamError, Rule, finite, finite_all, positive};
use crate::noise::{Noise, NoiseLevel};
use crate::plant::Plant;
use crate::reference::Reference;
use crate::s3::{conj, identity, qmul};
use crate::tracking::TrackingError;

/// What the loop does besides the plant and the controller: the time grid, the record rate,
/// the measurement noise, a disturbance and an actuator limit. Built by [`Options::new`] and
/// the `with_*` methods, each of which checks its argument.
///
/// # Examples
/// ```
/// use geosmc::{NoiseLevel, Options};
/// let options = Options::new(1e-3, 100_000)?
///     .with_record_every(10)?
///     .with_noise(NoiseLevel::PAPER, 7)
///     .with_tau_max(0.5)?;
/// assert_eq!((options.steps(), options.record_every()), (100_000, 10));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options<T: RealField + Copy> {
    dt: T,
    steps: usize,
    record_every: usize,
    noise: Option<NoiseLevel>,
    noise_seed: u64,
    noise_stream: u64,
    disturbance: Vector3<T>,
    tau_max: Option<T>,
}

impl<T: RealField + Copy> Options<T> {
    /// `steps` steps of length `dt` (the run covers `[0, steps · dt]`), every sample
    /// recorded, no noise, no disturbance, no limit.
    ///
    /// # Errors
    /// `dt` must be finite and positive.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Options;
    /// assert!(Options::new(1e-3, 10).is_ok());
    /// assert_eq!(Options::new(0.0, 10).unwrap_err().param, "dt");
    /// ```
    pub fn new(dt: T, steps: usize) -> Result<Self, ParamError> {
        Ok(Self {
            dt: positive(dt, "dt")?,
            steps,
            record_every: 1,
            noise: None,
            noise_seed: 0,
            noise_stream: 0,
            disturbance: Vector3::zeros(),
            tau_max: None,
        })
    }

    /// The run `[0, t_final]` in `N = t_final / dt` steps of `dt`. `t_final` must be a whole
    /// number of steps: `t_final / dt` within 1e-9 (relative) of an integer, which allows the
    /// rounding of decimal values (100 / 0.001 = 100000.00000000001) and nothing else; a run
    /// never silently ends at another time than asked.
    ///
    /// # Errors
    /// `dt` finite and positive; `t_final` finite, non-negative, a whole number of steps
    /// ([`Rule::NotAMultipleOfDt`]), with at most 10¹⁵ steps.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Options, error::Rule};
    /// assert_eq!(Options::from_duration(100.0, 1e-3)?.steps(), 100_000);
    /// assert_eq!(Options::from_duration(-1.0, 1e-3).unwrap_err().param, "t_final");
    /// let e = Options::from_duration(0.0015, 1e-3).unwrap_err();
    /// assert_eq!((e.param, e.rule), ("t_final", Rule::NotAMultipleOfDt { dt: 1e-3 }));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn from_duration(t_final: T, dt: T) -> Result<Self, ParamError> {
        let dt = positive(dt, "dt")?;
        let t_final = finite(t_final, "t_final")?;
        let as_f64 = |x: T| x.to_subset().unwrap_or(f64::NAN);
        if t_final < T::zero() {
            return Err(ParamError::new("t_final", Rule::Negative).got(as_f64(t_final)));
        }
        let ratio = as_f64(t_final / dt);
        let n = libm::round(ratio);
        // A NaN quotient cannot happen for finite inputs; refuse it anyway.
        if n.is_nan() || n > 1e15 {
            return Err(ParamError::new("t_final", Rule::TooManySteps).got(as_f64(t_final)));
        }
        if libm::fabs(ratio - n) > 1e-9 * n.max(1.0) {
            let rule = Rule::NotAMultipleOfDt { dt: as_f64(dt) };
            return Err(ParamError::new("t_final", rule).got(as_f64(t_final)));
        }
        Self::new(dt, n as usize)
    }

    /// Records every `k`-th sample, `0, k, 2k, …`, and always the last, `N` (any `k ≥ 1`; a
    /// `k` beyond `N` records `t = 0` and `t_final`).
    ///
    /// # Errors
    /// `record_every` must be at least 1.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Options;
    /// assert!(Options::new(1e-3, 10)?.with_record_every(0).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_record_every(mut self, k: usize) -> Result<Self, ParamError> {
        if k == 0 {
            return Err(ParamError::new("record_every", Rule::Zero));
        }
        self.record_every = k;
        Ok(self)
    }

    /// The paper's measurement noise with amplitudes `level`, drawn from stream 0 of `seed`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{NoiseLevel, Options};
    /// let o = Options::new(1e-3, 10)?.with_noise(NoiseLevel::PAPER, 3);
    /// assert_eq!(o.noise(), Some(NoiseLevel::PAPER));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_noise(mut self, level: NoiseLevel, seed: u64) -> Self {
        self.noise = Some(level);
        self.noise_seed = seed;
        self
    }

    /// The same options drawing the noise from stream `stream` of the seed (Monte Carlo run
    /// `i` uses stream `i`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{NoiseLevel, Options};
    /// let o = Options::new(1e-3, 10)?.with_noise(NoiseLevel::PAPER, 3).with_noise_stream(5);
    /// assert_ne!(o, Options::new(1e-3, 10)?.with_noise(NoiseLevel::PAPER, 3));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_noise_stream(mut self, stream: u64) -> Self {
        self.noise_stream = stream;
        self
    }

    /// A constant disturbance torque added to the applied torque (N m), unknown to the
    /// controller.
    ///
    /// # Errors
    /// `disturbance` must be finite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Options;
    /// use nalgebra::Vector3;
    /// assert!(Options::new(1e-3, 10)?.with_disturbance(Vector3::new(0.0, 0.0, 0.01)).is_ok());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_disturbance(mut self, d: Vector3<T>) -> Result<Self, ParamError> {
        self.disturbance = finite_all(&d, "disturbance")?;
        Ok(self)
    }

    /// The actuator limit `|τ_i| ≤ τ_max` (N m).
    ///
    /// # Errors
    /// `tau_max` must be finite and positive.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Options;
    /// assert_eq!(Options::new(1e-3, 10)?.with_tau_max(-1.0).unwrap_err().param, "tau_max");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_tau_max(mut self, limit: T) -> Result<Self, ParamError> {
        self.tau_max = Some(positive(limit, "tau_max")?);
        Ok(self)
    }

    /// The sample time `dt` (s).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Options::new(1e-3, 10)?.dt(), 1e-3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn dt(&self) -> T {
        self.dt
    }

    /// The number of steps `N`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Options::new(1e-3, 10)?.steps(), 10);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The record rate `k`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Options::new(1e-3, 10)?.record_every(), 1);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn record_every(&self) -> usize {
        self.record_every
    }

    /// The noise amplitudes, if any.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Options::<f64>::new(1e-3, 10)?.noise(), None);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn noise(&self) -> Option<NoiseLevel> {
        self.noise
    }

    /// The disturbance torque (N m).
    ///
    /// # Examples
    /// ```
    /// use nalgebra::Vector3;
    /// assert_eq!(geosmc::Options::<f64>::new(1e-3, 10)?.disturbance(), Vector3::zeros());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn disturbance(&self) -> Vector3<T> {
        self.disturbance
    }

    /// The actuator limit, if any.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Options::new(1e-3, 10)?.with_tau_max(0.2)?.tau_max(), Some(0.2));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn tau_max(&self) -> Option<T> {
        self.tau_max
    }

    /// The number of samples [`run`] records: `⌊N / k⌋ + 1`, plus the last one when `k`
    /// does not divide `N`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Options;
    /// assert_eq!(Options::new(1e-3, 1000)?.with_record_every(7)?.recorded_samples(), 144);
    /// assert_eq!(Options::new(1e-3, 1000)?.with_record_every(10)?.recorded_samples(), 101);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn recorded_samples(&self) -> usize {
        self.steps / self.record_every + 1 + usize::from(self.steps % self.record_every != 0)
    }
}

/// One recorded sample of the loop at `t_k = k dt`.
///
/// # Examples
/// ```
/// use geosmc::{closed_loop::run, AnyController, Inertia, Options, Profile, Recorder, Reference, RigidBody, Sample};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// struct Last(Option<Sample<f64>>);
/// impl Recorder<f64> for Last { fn record(&mut self, s: &Sample<f64>) { self.0 = Some(*s); } }
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let mut c = AnyController::table1("gsmc", m).unwrap();
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let mut last = Last(None);
/// run(&RigidBody::new(m), &mut c, &r, &Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(),
///     &Options::new(1e-2, 10)?, &mut last).unwrap();
/// let s = last.0.unwrap();
/// assert_eq!(s.step, 10);
/// assert!(s.diagnostics.s.is_some() && s.diagnostics.h == Some(1.0));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<T: RealField + Copy> {
    /// The step index `k`.
    pub step: usize,
    /// `t_k` (s).
    pub t: T,
    /// The true attitude `q(t_k)`.
    pub q: Vector4<T>,
    /// The true body rate `ω(t_k)` (rad/s).
    pub omega: Vector3<T>,
    /// The desired attitude `q_d(t_k)`.
    pub q_d: Vector4<T>,
    /// The desired rate `ω_d(t_k)` (rad/s).
    pub omega_d: Vector3<T>,
    /// The torque applied over `[t_k, t_k + dt)` (after the limit; without the disturbance).
    pub tau: Vector3<T>,
    /// The controller's diagnostics at the true state (after this sample's update).
    pub diagnostics: Diagnostics<T>,
    /// The diagnostics the controller formed from the measurement.
    pub diagnostics_measured: Diagnostics<T>,
    /// The true tracking error `q_e = q_d⁻¹ ⊗ q` (eq:qErr).
    pub q_e: Vector4<T>,
    /// The true rate error `ω_e = ω − Rᵀ(q_e) ω_d`.
    pub omega_e: Vector3<T>,
    /// `‖q_e − 1̄‖` of the true state.
    pub q_err: T,
    /// `‖q_e − 1̄‖` of the measured state.
    pub q_err_measured: T,
    /// `E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½`.
    pub energy: T,
}

/// Receives the recorded samples.
///
/// # Examples
/// ```
/// use geosmc::{Recorder, Sample};
/// /// Counts the samples.
/// struct Count(usize);
/// impl Recorder<f64> for Count { fn record(&mut self, _s: &Sample<f64>) { self.0 += 1; } }
/// ```
pub trait Recorder<T: RealField + Copy> {
    /// Called for each recorded sample, in order.
    fn record(&mut self, sample: &Sample<T>);

    /// Asked before every step `k`: `true` stops the run there with
    /// [`Failure::Stopped`] (a caller's interrupt). The default never stops, at no cost.
    fn stop(&mut self, _step: usize) -> bool {
        false
    }
}

/// Why a run ended early.
///
/// # Examples
/// ```
/// assert_ne!(geosmc::closed_loop::Failure::Torque, geosmc::closed_loop::Failure::State);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The controller's torque was not finite (its gains or model overflow the precision).
    Torque,
    /// The state (q, ω) became non-finite after a step (dt too large for the dynamics).
    State,
    /// The recorder asked to stop ([`Recorder::stop`]).
    Stopped,
}

/// A run ended before `t_final`: its torque or its state became non-finite, or it was
/// stopped.
///
/// # Examples
/// ```
/// use geosmc::closed_loop::Failure;
/// let e = geosmc::SimulationError { step: 3, t: 0.003, failure: Failure::State };
/// assert_eq!(e.step, 3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationError<T> {
    /// The step at which it was detected.
    pub step: usize,
    /// Its time (s).
    pub t: T,
    /// What happened.
    pub failure: Failure,
}

/// `‖q_e − 1̄‖` of `(q, q_d)`, `q_e = q_d⁻¹ ⊗ q`.
fn attitude_error<T: RealField + Copy>(q: &Vector4<T>, q_d: &Vector4<T>) -> T {
    (qmul(&conj(q_d), q) - identity::<T>()).norm()
}

fn finite_vec<T: RealField + Copy, const N: usize>(v: &nalgebra::SVector<T, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Runs the loop from `(q0, ω0)` at `t = 0` for `options.steps()` steps and returns the
/// final `(q, ω)`. The controller is reset first; the reference starts at its `t = 0`; the
/// noise, if any, comes from a fresh generator of `(seed, stream)`. Two calls with the same
/// arguments give the same run.
///
/// `q0` is used as given (the bindings normalize it with [`unit`](crate::s3::unit)).
///
/// # Errors
/// [`SimulationError`] with the step and time at which the torque or the state became
/// non-finite.
///
/// # Examples
/// ```
/// use geosmc::{closed_loop::run, AnyController, Inertia, Options, Profile, Recorder, Reference, RigidBody, Sample};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// struct Errors(Vec<f64>);
/// impl Recorder<f64> for Errors { fn record(&mut self, s: &Sample<f64>) { self.0.push(s.q_err); } }
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let mut c = AnyController::table1("gsmc", m).unwrap();
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let q0 = Vector4::new(0.8, 0.6, 0.0, 0.0);
/// let options = Options::from_duration(60.0, 1e-2)?.with_record_every(100)?;
/// let mut rec = Errors(Vec::new());
/// run(&RigidBody::new(m), &mut c, &r, &q0, &Vector3::zeros(), &options, &mut rec).unwrap();
/// assert!(rec.0.last().unwrap() < &(rec.0[0] * 1e-2)); // thm1: it converges
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[allow(clippy::too_many_arguments)]
pub fn run<T, P, C, R>(
    plant: &P,
    controller: &mut C,
    reference: &Reference<T>,
    q0: &Vector4<T>,
    omega0: &Vector3<T>,
    options: &Options<T>,
    recorder: &mut R,
) -> Result<(Vector4<T>, Vector3<T>), SimulationError<T>>
where
    T: RealField + Copy,
    P: Plant<T> + ?Sized,
    C: Controller<T> + ?Sized,
    R: Recorder<T> + ?Sized,
{
    controller.reset();
    let mut reference = *reference;
    reference.reset();
    let mut noise = options
        .noise
        .map(|level| Noise::new(level, options.noise_seed, options.noise_stream));
    let dt = options.dt;
    let every = options.record_every;
    let (mut q, mut omega) = (*q0, *omega0);
    let mut energy_sq = T::zero();
    for k in 0..=options.steps {
        let t: T = convert::<f64, T>(k as f64) * dt;
        if recorder.stop(k) {
            return Err(SimulationError {
                step: k,
                t,
                failure: Failure::Stopped,
            });
        }
        let desired = reference.desired();
        let (q_m, omega_m) = match noise.as_mut() {
            Some(noise) => noise.measure(&q, &omega),
            None => (q, omega),
        };
        let cmd = controller.command(&q_m, &omega_m, &desired);
        let mut tau = cmd.tau;
        if let Some(limit) = options.tau_max {
            tau = tau.map(|v| v.clamp(-limit, limit));
        }
        if !finite_vec(&tau) {
            return Err(SimulationError {
                step: k,
                t,
                failure: Failure::Torque,
            });
        }
        if k % every == 0 || k == options.steps {
            let noisy = noise.is_some();
            let truth = match cmd.error {
                Some(e) if !noisy => e,
                _ => TrackingError::new(&q, &omega, &desired.q_d, &desired.omega_d),
            };
            let measured = match cmd.diagnostics {
                Some(d) => d,
                None => controller.diagnostics(&q_m, &omega_m, &desired),
            };
            let q_err = (truth.q_e - identity::<T>()).norm();
            recorder.record(&Sample {
                step: k,
                t,
                q,
                omega,
                q_d: desired.q_d,
                omega_d: desired.omega_d,
                tau,
                diagnostics: if noisy {
                    controller.diagnostics(&q, &omega, &desired)
                } else {
                    measured
                },
                diagnostics_measured: measured,
                q_e: truth.q_e,
                omega_e: truth.omega_e,
                q_err,
                q_err_measured: if noisy {
                    attitude_error(&q_m, &desired.q_d)
                } else {
                    q_err
                },
                energy: energy_sq.sqrt(),
            });
        }
        if k == options.steps {
            break;
        }
        (q, omega) = plant.advance(&q, &omega, &(tau + options.disturbance), dt);
        if !finite_vec(&q) || !finite_vec(&omega) {
            return Err(SimulationError {
                step: k + 1,
                t: convert::<f64, T>((k + 1) as f64) * dt,
                failure: Failure::State,
            });
        }
        energy_sq += tau.norm_squared() * dt;
        reference.advance(convert::<f64, T>((k + 1) as f64) * dt);
    }
    Ok((q, omega))
}
