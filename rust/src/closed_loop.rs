//! The sampled-data closed loop (`docs/decisions.md`, "Sampled-data loop"). Each step of length `dt`:
//! measure (with noise if enabled), compute `τ` once, saturate it if a limit is set, hold it
//! over the step (zero-order hold) with the disturbance added, advance the plant with RK4,
//! renormalize `q`. The energy integral is then exact: `E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½`.
//!
//! A run is a pure function of its arguments: [`run`] resets the controller, starts the
//! reference from `t = 0` and draws its noise from a fresh generator, so two runs with the
//! same arguments are identical. Nothing here allocates: samples go to a [`Recorder`] the
//! caller owns and has sized.

use nalgebra::{RealField, SimdBool, SimdRealField, Vector3, Vector4, convert};

use crate::controllers::{Controller, Desired, Diagnostics};
use crate::error::{ParamError, Rule, finite, finite_all, positive};
use crate::estimation::{EstimateSample, Flight, MekfSettings};
use crate::fixed::{dot, norm};
use crate::lanes::{self, clamp, extract, replace};
use crate::noise::{Noise, NoiseLevel};
use crate::precision::{Cast, kept, round};
use crate::reference::Reference;
use crate::s3::{conj, identity, qmul};
use crate::sensors::Sensors;
use crate::tracking::TrackingError;
use crate::vehicle::{Vehicle, WheelSample};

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
    flight: Option<Flight>,
    noise_seed: u64,
    noise_stream: u64,
    disturbance: Vector3<T>,
    tau_max: Option<T>,
}

impl<T: RealField + Copy> Cast for Options<T> {
    type In<U: RealField + Copy> = Options<U>;

    /// `dt`, the disturbance and the limit rounded; the step count, the recording and the
    /// noise (its level or the flight sensors, and its seed) kept.
    fn cast<U: RealField + Copy>(&self) -> Options<U> {
        Options {
            dt: round(self.dt),
            steps: self.steps,
            record_every: self.record_every,
            noise: self.noise,
            flight: self.flight,
            noise_seed: self.noise_seed,
            noise_stream: self.noise_stream,
            disturbance: self.disturbance.map(round),
            tau_max: self.tau_max.map(round),
        }
    }

    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        kept::<T, U>("dt", &[self.dt])?;
        kept::<T, U>("disturbance", self.disturbance.as_slice())?;
        self.tau_max
            .map_or(Ok(()), |v| kept::<T, U>("tau_max", &[v]))
    }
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
            flight: None,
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
    ///
    /// It replaces flight sensors set by [`with_sensors`](Self::with_sensors).
    #[must_use]
    pub fn with_noise(mut self, level: NoiseLevel, seed: u64) -> Self {
        self.noise = Some(level);
        self.flight = None;
        self.noise_seed = seed;
        self
    }

    /// Flight sensors in place of the paper's noise: the controller sees the estimate of a
    /// MEKF ([`estimation`](crate::estimation)) that fuses `sensors` and starts as
    /// `settings` says, drawn from stream 0 of `seed`. It replaces the paper's noise.
    ///
    /// # Errors
    /// `period`: a whole number of steps `dt`; `latency`: at most the period in samples.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// use geosmc::Options;
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.1)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let o = Options::new(1e-3, 10)?.with_sensors(sensors, MekfSettings::new(1e-3, 1e-4)?, 3)?;
    /// assert_eq!((o.noise(), o.flight().map(|f| f.period_steps())), (None, Some(100)));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_sensors(
        mut self,
        sensors: Sensors,
        settings: MekfSettings,
        seed: u64,
    ) -> Result<Self, ParamError> {
        self.flight = Some(Flight::new(sensors, settings, self.dt)?);
        self.noise = None;
        self.noise_seed = seed;
        Ok(self)
    }

    /// The flight sensors and the MEKF's start, if any.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::Options::<f64>::new(1e-3, 10)?.flight().is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn flight(&self) -> Option<&Flight> {
        self.flight.as_ref()
    }

    /// The same options drawing their noise (or flight sensors) from `seed`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{NoiseLevel, Options};
    /// let o = Options::new(1e-3, 10)?.with_noise(NoiseLevel::PAPER, 3);
    /// assert_eq!(o.with_seed(4), o.with_noise(NoiseLevel::PAPER, 4));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_seed(mut self, seed: u64) -> Self {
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

    /// The noise generator (the paper's, or the flight stage) of stream `stream` of these
    /// options' seed, if they have one
    /// (what a run with [`with_noise_stream`](Self::with_noise_stream)`(stream)` draws from).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{NoiseLevel, Options};
    /// let o = Options::<f64>::new(1e-3, 10)?;
    /// assert!(o.noise_source(0).is_none());
    /// assert!(o.with_noise(NoiseLevel::PAPER, 3).noise_source(7).is_some());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn noise_source(&self, stream: u64) -> Option<Noise> {
        match (self.noise, self.flight) {
            (Some(level), _) => Some(Noise::new(level, self.noise_seed, stream)),
            (None, Some(flight)) => Some(Noise::flight(flight, self.noise_seed, stream)),
            (None, None) => None,
        }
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
pub struct Sample<T: SimdRealField + Copy> {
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
    /// The body torque applied over `[t_k, t_k + dt)`, without the disturbance: the command
    /// after the limit, or with wheels the torque `−Σ uᵢ ĝᵢ` their motors deliver.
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
    /// The wheel speeds and motor torques, when the body carries wheels.
    pub wheels: Option<WheelSample<T>>,
    /// The flight stage's estimate beside the truth, with flight sensors.
    pub estimate: Option<EstimateSample<T>>,
}

impl<W: SimdRealField + Copy> Sample<W>
where
    W::Element: RealField + Copy,
{
    /// Lane `lane` of the samples of `L` runs.
    #[must_use]
    pub(crate) fn lane(&self, lane: usize) -> Sample<W::Element> {
        Sample {
            step: self.step,
            t: self.t.extract(lane),
            q: extract(&self.q, lane),
            omega: extract(&self.omega, lane),
            q_d: extract(&self.q_d, lane),
            omega_d: extract(&self.omega_d, lane),
            tau: extract(&self.tau, lane),
            diagnostics: self.diagnostics.lane(lane),
            diagnostics_measured: self.diagnostics_measured.lane(lane),
            q_e: extract(&self.q_e, lane),
            omega_e: extract(&self.omega_e, lane),
            q_err: self.q_err.extract(lane),
            q_err_measured: self.q_err_measured.extract(lane),
            energy: self.energy.extract(lane),
            wheels: self.wheels.map(|w| w.lane(lane)),
            estimate: self.estimate.map(|e| estimate_lane(&e, lane)),
        }
    }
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

    /// Whether the samples should carry the flight stage's [`EstimateSample`] (its NEES is a
    /// 6×6 solve per sample): yes by default; a recorder that reads only the truth (the
    /// Monte Carlo metrics) says no, and its samples have `estimate: None`.
    fn estimates(&self) -> bool {
        true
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
    /// The torque is finite but its square `τᵀτ` or the energy `∫τᵀτ dt` of the run
    /// overflows the precision (a model or gains too large for it): the run's `‖τ‖` and `E`
    /// could not be reported. Found at the end of the run (`E²` only grows), so its step is
    /// the last one.
    Overflow,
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
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn attitude_error<T: SimdRealField + Copy>(q: &Vector4<T>, q_d: &Vector4<T>) -> T {
    norm(&(qmul(&conj(q_d), q) - identity::<T>()))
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
/// non-finite, or, at the last step, [`Failure::Overflow`] (a finite torque whose square or
/// energy overflowed).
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
    vehicle: &P,
    controller: &mut C,
    reference: &Reference<T>,
    q0: &Vector4<T>,
    omega0: &Vector3<T>,
    options: &Options<T>,
    recorder: &mut R,
) -> Result<(Vector4<T>, Vector3<T>), SimulationError<T>>
where
    T: RealField + Copy,
    P: Vehicle<T> + ?Sized,
    C: Controller<T> + ?Sized,
    R: Recorder<T> + ?Sized,
{
    let mut references = [*reference];
    let mut noise = options.noise_source(options.noise_stream);
    let noise = noise.as_mut().map_or(&mut [][..], core::slice::from_mut);
    let mut result = [Ok((*q0, *omega0))];
    let lanes = Lanes {
        references: &mut references,
        noise,
        recorders: One(recorder),
        results: &mut result,
    };
    // One lane of one reference, one recorder and one result cannot be refused.
    let _ = run_lanes(vehicle, controller, q0, omega0, options, lanes);
    let [result] = result;
    result
}

/// Where [`run_lanes`] sends the samples of its lanes: scalar [`Recorder`]s, one per lane
/// (`[R]`, each gets its lane's [`Sample`]), or a recorder that works at the batch's width
/// (the Monte Carlo metrics).
///
/// # Examples
/// ```
/// use geosmc::closed_loop::LaneRecorders;
/// use geosmc::monte_carlo::MetricsRecorder;
/// use simba::simd::AutoF64x2;
/// let mut recorders = [MetricsRecorder::<f64>::default(), MetricsRecorder::default()];
/// let mut lanes: &mut [MetricsRecorder<f64>] = &mut recorders;
/// assert!(!LaneRecorders::<AutoF64x2>::stop(&mut lanes, 1, 0));
/// ```
pub trait LaneRecorders<W: SimdRealField + Copy>
where
    W::Element: RealField + Copy,
{
    /// Takes a recorded sample of the lanes; bit `i` of `active` is set while lane `i` runs
    /// (the others' entries are to be ignored).
    fn record(&mut self, sample: &Sample<W>, active: u32);
    /// Whether lane `lane` stops before step `step` (see [`Recorder::stop`]).
    fn stop(&mut self, lane: usize, step: usize) -> bool;

    /// Whether the samples should carry the flight stage's estimate
    /// ([`Recorder::estimates`]); yes by default.
    fn estimates(&self) -> bool {
        true
    }
}

impl<W: SimdRealField + Copy, R: Recorder<W::Element>> LaneRecorders<W> for [R]
where
    W::Element: RealField + Copy,
{
    fn record(&mut self, sample: &Sample<W>, active: u32) {
        for (lane, r) in self.iter_mut().enumerate() {
            if active >> lane & 1 == 1 {
                r.record(&sample.lane(lane));
            }
        }
    }

    fn stop(&mut self, lane: usize, step: usize) -> bool {
        self.get_mut(lane).is_some_and(|r| r.stop(step))
    }

    fn estimates(&self) -> bool {
        self.iter().any(Recorder::estimates)
    }
}

// Inlined, so that the recorder is compiled for the batch engine's instruction set (out of
// line it was the baseline's, called through memory: benches/README.md, "The ideal loop by
// stage").
impl<W: SimdRealField + Copy, X: LaneRecorders<W> + ?Sized> LaneRecorders<W> for &mut X
where
    W::Element: RealField + Copy,
{
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn record(&mut self, sample: &Sample<W>, active: u32) {
        (**self).record(sample, active);
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn stop(&mut self, lane: usize, step: usize) -> bool {
        (**self).stop(lane, step)
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn estimates(&self) -> bool {
        (**self).estimates()
    }
}

/// One recorder as the only lane (the scalar [`run`]).
struct One<'a, R: ?Sized>(&'a mut R);

impl<T: RealField + Copy, R: Recorder<T> + ?Sized> LaneRecorders<T> for One<'_, R> {
    fn record(&mut self, sample: &Sample<T>, _active: u32) {
        self.0.record(sample);
    }

    fn stop(&mut self, _lane: usize, step: usize) -> bool {
        self.0.stop(step)
    }

    fn estimates(&self) -> bool {
        self.0.estimates()
    }
}

/// The outcome of one run: its final `(q, ω)`, or where and why it stopped.
///
/// # Examples
/// ```
/// use geosmc::closed_loop::RunResult;
/// use nalgebra::{Vector3, Vector4};
/// let r: RunResult<f64> = Ok((Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros()));
/// assert!(r.is_ok());
/// ```
pub type RunResult<T> = Result<(Vector4<T>, Vector3<T>), SimulationError<T>>;

/// What [`run_lanes`] keeps per lane, owned by the caller (nothing is allocated): lane `i`'s
/// reference (a working copy; it is reset first), its noise generator (none at all without
/// noise), its recorder, and where its outcome goes. [`run_lanes`] shows it in use.
///
/// # Examples
/// ```
/// use geosmc::closed_loop::Lanes;
/// use geosmc::monte_carlo::MetricsRecorder;
/// use geosmc::{Profile, Reference};
/// use nalgebra::{Vector3, Vector4};
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let mut recorders = [MetricsRecorder::<f64>::default(), MetricsRecorder::default()];
/// let mut results = [Ok((Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros())); 2];
/// let lanes = Lanes { references: &mut [r, r], noise: &mut [], recorders: &mut recorders[..], results: &mut results };
/// assert_eq!(lanes.references.len(), 2);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub struct Lanes<'a, T: RealField + Copy, R> {
    /// The references, one per lane.
    pub references: &'a mut [Reference<T>],
    /// The noise generators, one per lane, or empty when the options have no noise.
    pub noise: &'a mut [Noise],
    /// The recorders.
    pub recorders: R,
    /// The final `(q, ω)` of each lane, or where and why it stopped.
    pub results: &'a mut [RunResult<T>],
}

/// The sampled-data loop of `L` runs at once, one per SIMD lane of `W` (the batch engine;
/// [`run`] is its width 1). Lane `i` is exactly the run [`run`] would make with the lane's
/// plant, controller, reference, initial state and noise: the same arithmetic in the same
/// order, so the same bits (without FMA contraction). A lane whose torque or state stops
/// being finite, or whose recorder stops it, gets its [`SimulationError`] and is recorded no
/// more; the other lanes go on (its NaNs stay in its lane).
///
/// # Errors
/// Refuses (with nothing run) lanes of the wrong size: one reference, recorder and result per
/// lane, and one noise generator per lane exactly when `options` has noise (at most 32 lanes).
///
/// # Examples
/// ```
/// use geosmc::closed_loop::{run, run_lanes, Lanes};
/// use geosmc::{AnyController, Controller, ControlLaw, Gsmc, Inertia, Options, Profile, Reference, RigidBody};
/// use geosmc::monte_carlo::MetricsRecorder;
/// use nalgebra::{Matrix3, SimdValue, Vector3, Vector4};
/// use simba::simd::AutoF64x2;
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let g = Gsmc::<f64>::table1(m);
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let options = Options::from_duration(1.0, 1e-2)?;
/// let (a, b) = (Vector4::new(0.8, 0.6, 0.0, 0.0), Vector4::new(0.6, 0.0, 0.8, 0.0));
/// // Both runs in two lanes ...
/// let q0 = Vector4::from_fn(|i, _| AutoF64x2::new(a[i], b[i]));
/// let mut results = [Ok((a, Vector3::zeros())); 2];
/// let mut recorders = [MetricsRecorder::default(), MetricsRecorder::default()];
/// let lanes = Lanes { references: &mut [r, r], noise: &mut [], recorders: &mut recorders[..], results: &mut results };
/// let body = RigidBody::new(Inertia::<AutoF64x2>::from_lanes(&[m, m]).unwrap());
/// let mut c = Gsmc::<f64>::lanes::<AutoF64x2>(&[g, g]).unwrap();
/// run_lanes(&body, &mut c, &q0, &Vector3::zeros(), &options, lanes)?;
/// // ... are the runs one by one, to the bit.
/// let mut one = MetricsRecorder::default();
/// let end = run(&RigidBody::new(m), &mut AnyController::from(g), &r, &b, &Vector3::zeros(), &options, &mut one);
/// assert_eq!((results[1], recorders[1].metrics()), (end, one.metrics()));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn run_lanes<W, P, C, R>(
    vehicle: &P,
    controller: &mut C,
    q0: &Vector4<W>,
    omega0: &Vector3<W>,
    options: &Options<W::Element>,
    lanes: Lanes<'_, W::Element, R>,
) -> Result<(), ParamError>
where
    W: SimdRealField + Copy,
    W::Element: RealField + Copy,
    P: Vehicle<W> + ?Sized,
    C: Controller<W> + ?Sized,
    R: LaneRecorders<W>,
{
    let Lanes {
        references,
        noise,
        mut recorders,
        results,
    } = lanes;
    let n = W::LANES;
    let noise_lanes = if options.noise.is_some() || options.flight.is_some() {
        n
    } else {
        0
    };
    // The lanes' states are bits of a `u32`.
    if n > 32 || references.len() != n || results.len() != n || noise.len() != noise_lanes {
        return Err(ParamError::new("lanes", Rule::NotOnePerLane { lanes: n }));
    }
    controller.reset();
    for r in references.iter_mut() {
        r.reset();
    }
    // A study's lanes share one reference (one profile from one start): it is then advanced
    // once per step and broadcast, which is the same arithmetic as advancing each copy, so
    // every lane's reference is bit for bit what it was (`tests/rust/batch_loop.rs`). Per
    // lane, it was 93 of the 619 instructions of an AVX2 f64 × 4 lane-step (benches/README.md,
    // "The ideal loop by stage").
    let shared = references.iter().all(|r| *r == references[0]);
    let dt = options.dt;
    let every = options.record_every;
    let noisy = noise_lanes > 0;
    let disturbance = options.disturbance.map(W::splat);
    let limit = options.tau_max.map(W::splat);
    let (mut q, mut omega) = (*q0, *omega0);
    let mut extra = vehicle.start();
    let mut energy_sq = W::zero();
    // Bit `i` set: lane `i` still runs.
    let mut active: u32 = u32::MAX >> (32 - n.min(32));
    let stopped = |failure, step: usize| SimulationError {
        step,
        t: convert::<f64, W::Element>(step as f64) * dt,
        failure,
    };
    for k in 0..=options.steps {
        let t: W::Element = convert::<f64, W::Element>(k as f64) * dt;
        for (lane, result) in results.iter_mut().enumerate() {
            if active >> lane & 1 == 1 && recorders.stop(lane, k) {
                *result = Err(stopped(Failure::Stopped, k));
                active &= !(1 << lane);
            }
        }
        if active == 0 {
            share(shared, references);
            return Ok(());
        }
        let desired = if shared {
            splat_desired::<W>(&references[0], t)
        } else {
            pack_desired::<W>(references, t)
        };
        let (q_m, omega_m) = if noisy {
            let (mut q_m, mut omega_m) = (q, omega);
            for (lane, source) in noise.iter_mut().enumerate() {
                let (a, b) = source.measure(&extract(&q, lane), &extract(&omega, lane));
                replace(&mut q_m, lane, &a);
                replace(&mut omega_m, lane, &b);
            }
            (q_m, omega_m)
        } else {
            (q, omega)
        };
        // The wheels' momentum as the controller measures it: its body rate and the wheels'
        // speeds (tachometers, without noise).
        let cmd = match vehicle.momentum(&omega_m, &extra) {
            Some(h) => controller.command_with_momentum(&q_m, &omega_m, &h, &desired),
            None => controller.command(&q_m, &omega_m, &desired),
        };
        let mut tau = cmd.tau;
        if let Some(limit) = limit {
            tau = tau.map(|v| clamp(v, -limit, limit));
        }
        let (tau, drive) = vehicle.actuate(&tau, &omega, &extra, k);
        let finite_tau = lanes::finite(&tau).bitmask() as u32;
        let failed = active & !finite_tau;
        for lane in (0..n).filter(|l| failed >> l & 1 == 1) {
            results[lane] = Err(stopped(Failure::Torque, k));
        }
        active &= finite_tau;
        if k % every == 0 || k == options.steps {
            let truth = match cmd.error {
                Some(e) if !noisy => e,
                _ => TrackingError::new(&q, &omega, &desired.q_d, &desired.omega_d),
            };
            let measured = match cmd.diagnostics {
                Some(d) => d,
                None => controller.diagnostics(&q_m, &omega_m, &desired),
            };
            let diagnostics = if noisy {
                controller.diagnostics(&q, &omega, &desired)
            } else {
                measured
            };
            let q_err = norm(&(truth.q_e - identity::<W>()));
            let sample = Sample {
                step: k,
                t: W::splat(t),
                q,
                omega,
                q_d: desired.q_d,
                omega_d: desired.omega_d,
                tau,
                diagnostics,
                diagnostics_measured: measured,
                q_e: truth.q_e,
                omega_e: truth.omega_e,
                q_err,
                q_err_measured: if noisy {
                    attitude_error(&q_m, &desired.q_d)
                } else {
                    q_err
                },
                energy: energy_sq.simd_sqrt(),
                wheels: vehicle.wheels(&extra, &drive),
                estimate: if recorders.estimates() {
                    pack_estimate::<W>(noise)
                } else {
                    None
                },
            };
            recorders.record(&sample, active);
        }
        if k == options.steps {
            break;
        }
        (q, omega, extra) = vehicle.advance(
            &q,
            &omega,
            &extra,
            &tau,
            &drive,
            &disturbance,
            W::splat(dt),
            k,
        );
        let finite_state =
            (lanes::finite(&q) & lanes::finite(&omega)).bitmask() as u32 & vehicle.finite(&extra);
        let failed = active & !finite_state;
        for lane in (0..n).filter(|l| failed >> l & 1 == 1) {
            results[lane] = Err(stopped(Failure::State, k + 1));
        }
        active &= finite_state;
        energy_sq += dot(&tau, &tau) * W::splat(dt);
        let t1 = convert::<f64, W::Element>((k + 1) as f64) * dt;
        let advanced = if shared { 1 } else { n };
        for r in references.iter_mut().take(advanced) {
            r.advance(t1);
        }
    }
    share(shared, references);
    // E² only grows: once infinite it stays so, and one check at the end finds a finite
    // torque whose square τᵀτ or energy ∫τᵀτ dt overflowed at any step (a check per step, or
    // one in the loop at its last step, cost the batched loop 5–40 %: examples/mc_probe.rs).
    // The last sample's torque is recorded but not integrated; `MetricsRecorder` checks its
    // square (the peak ‖τ‖).
    for lane in (0..n).filter(|l| active >> l & 1 == 1) {
        results[lane] = if lanes::finite_scalar(energy_sq.extract(lane)) {
            Ok((extract(&q, lane), extract(&omega, lane)))
        } else {
            Err(stopped(Failure::Overflow, options.steps))
        };
    }
    Ok(())
}

/// The flight stage's samples of the lanes side by side, or `None` without flight sensors.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn pack_estimate<W>(noise: &[Noise]) -> Option<EstimateSample<W>>
where
    W: SimdRealField + Copy,
    W::Element: RealField + Copy,
{
    let first = noise.first()?.estimate::<W::Element>()?;
    let v3 = |v: &Vector3<W::Element>| v.map(W::splat);
    let mut e = EstimateSample {
        q_hat: first.q_hat.map(W::splat),
        omega_hat: v3(&first.omega_hat),
        omega_gyro: v3(&first.omega_gyro),
        bias_hat: v3(&first.bias_hat),
        bias: v3(&first.bias),
        attitude_error: v3(&first.attitude_error),
        sigma_attitude: v3(&first.sigma_attitude),
        sigma_bias: v3(&first.sigma_bias),
        nees: W::splat(first.nees),
        nis: W::splat(first.nis),
    };
    for (lane, source) in noise.iter().enumerate().skip(1) {
        let Some(x) = source.estimate::<W::Element>() else {
            continue;
        };
        replace(&mut e.q_hat, lane, &x.q_hat);
        replace(&mut e.omega_hat, lane, &x.omega_hat);
        replace(&mut e.omega_gyro, lane, &x.omega_gyro);
        replace(&mut e.bias_hat, lane, &x.bias_hat);
        replace(&mut e.bias, lane, &x.bias);
        replace(&mut e.attitude_error, lane, &x.attitude_error);
        replace(&mut e.sigma_attitude, lane, &x.sigma_attitude);
        replace(&mut e.sigma_bias, lane, &x.sigma_bias);
        e.nees.replace(lane, x.nees);
        e.nis.replace(lane, x.nis);
    }
    Some(e)
}

/// Lane `lane` of a batched flight-stage sample.
fn estimate_lane<W>(e: &EstimateSample<W>, lane: usize) -> EstimateSample<W::Element>
where
    W: SimdRealField + Copy,
    W::Element: RealField + Copy,
{
    EstimateSample {
        q_hat: extract(&e.q_hat, lane),
        omega_hat: extract(&e.omega_hat, lane),
        omega_gyro: extract(&e.omega_gyro, lane),
        bias_hat: extract(&e.bias_hat, lane),
        bias: extract(&e.bias, lane),
        attitude_error: extract(&e.attitude_error, lane),
        sigma_attitude: extract(&e.sigma_attitude, lane),
        sigma_bias: extract(&e.sigma_bias, lane),
        nees: e.nees.extract(lane),
        nis: e.nis.extract(lane),
    }
}

/// Leaves every lane's reference where the first is, when they are one shared reference.
fn share<T: RealField + Copy>(shared: bool, references: &mut [Reference<T>]) {
    if let Some((first, rest)) = references.split_first_mut().filter(|_| shared) {
        rest.fill(*first);
    }
}

/// One reference's desired motion in every lane, at time `t` (as [`pack_desired`]).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn splat_desired<W>(reference: &Reference<W::Element>, t: W::Element) -> Desired<W>
where
    W: SimdRealField + Copy,
    W::Element: RealField + Copy,
{
    let x = reference.desired();
    Desired::new(
        x.q_d.map(W::splat),
        x.omega_d.map(W::splat),
        x.omega_d_dot.map(W::splat),
        W::splat(t),
    )
}

/// The lanes' desired motions at time `t`, side by side.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn pack_desired<W>(references: &[Reference<W::Element>], t: W::Element) -> Desired<W>
where
    W: SimdRealField + Copy,
    W::Element: RealField + Copy,
{
    let z = W::zero();
    let mut d = Desired::new(
        Vector4::new(z, z, z, z),
        Vector3::new(z, z, z),
        Vector3::new(z, z, z),
        W::splat(t),
    );
    for (lane, r) in references.iter().enumerate() {
        let x = r.desired();
        replace(&mut d.q_d, lane, &x.q_d);
        replace(&mut d.omega_d, lane, &x.omega_d);
        replace(&mut d.omega_d_dot, lane, &x.omega_d_dot);
    }
    d
}
