//! Batch studies of the closed loop: per-run parameters drawn from `(seed, run index)` and
//! per-run metrics gathered without storing the trajectory.
//!
//! Everything here is `no_std` and allocation-free; the parallel map over runs lives in
//! the batch engine (`geosmc_batch::parallel`). A run's parameters and noise depend only on the seed and
//! its index, so results are identical whatever the thread count or chunking. A study runs
//! any law of the registry: each run rebuilds the nominal controller with that run's model
//! `M̂` ([`AnyController::with_inertia`]).

use nalgebra::{Matrix3, RealField, Vector3, Vector4, convert};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use crate::actuators::drive::WheelDrive;
use crate::any_vehicle::AnyVehicle;
use crate::closed_loop::{Failure, Options, Recorder, Sample, SimulationError, run};
use crate::controllers::AnyController;
use crate::error::{ParamError, Rule, finite_all, in_unit_interval, non_negative};
use crate::inertia::Inertia;
use crate::plant::RigidBody;
use crate::precision::{Cast, kept, round};
use crate::reference::{Profile, Reference};
use crate::s3::{identity, normalize, unit};

mod lanes;

/// How a run's start (or reference start) quaternion is chosen.
///
/// # Examples
/// ```
/// use geosmc::monte_carlo::Draw;
/// let d: Draw<f64> = Draw::Uniform;
/// assert_eq!(d, Draw::Uniform);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Draw<T: RealField + Copy> {
    /// The same quaternion for every run (normalized by [`Spread::new`]).
    Fixed(Vector4<T>),
    /// Uniform on S³ (a normalized standard normal 4-vector).
    Uniform,
}

/// The distribution of the per-run parameters.
///
/// # Examples
/// ```
/// use geosmc::monte_carlo::{Draw, Spread};
/// use nalgebra::Vector3;
/// let spread = Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?
///     .with_inertia_spread(0.3)?
///     .with_omega0(Vector3::zeros(), 1.0)?;
/// assert_eq!(spread.inertia_spread(), 0.3);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread<T: RealField + Copy> {
    inertia_spread: T,
    q0: Draw<T>,
    omega0_max: T,
    omega0: Vector3<T>,
    q_d0: Draw<T>,
}

/// The parameters of one run.
///
/// # Examples
/// ```
/// use geosmc::{monte_carlo::{Draw, Spread}, Inertia};
/// let m = Inertia::new(nalgebra::Matrix3::identity())?;
/// let spec = Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?.draw(&m, 0, 0);
/// assert!((spec.q0.norm() - 1.0).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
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

fn checked_draw<T: RealField + Copy>(
    d: Draw<T>,
    param: &'static str,
) -> Result<Draw<T>, ParamError> {
    Ok(match d {
        Draw::Fixed(q) => Draw::Fixed(unit(&q, param)?),
        Draw::Uniform => Draw::Uniform,
    })
}

impl<T: RealField + Copy> Cast for Draw<T> {
    type In<U: RealField + Copy> = Draw<U>;

    fn cast<U: RealField + Copy>(&self) -> Draw<U> {
        match self {
            Self::Fixed(q) => Draw::Fixed(q.map(round)),
            Self::Uniform => Draw::Uniform,
        }
    }
}

impl<T: RealField + Copy> Cast for Spread<T> {
    type In<U: RealField + Copy> = Spread<U>;

    fn cast<U: RealField + Copy>(&self) -> Spread<U> {
        Spread {
            inertia_spread: round(self.inertia_spread),
            q0: self.q0.cast(),
            omega0_max: round(self.omega0_max),
            omega0: self.omega0.map(round),
            q_d0: self.q_d0.cast(),
        }
    }

    /// The spread and the offset of ω(0); the fixed quaternions are unit vectors, which no
    /// rounding makes 0 or ∞.
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        kept::<T, U>("inertia_spread", &[self.inertia_spread])?;
        kept::<T, U>("omega0_max", &[self.omega0_max])?;
        kept::<T, U>("omega0", self.omega0.as_slice())
    }
}

impl<T: RealField + Copy> Spread<T> {
    /// Starts `q(0)` and `q_d(0)` as drawn, with `ω(0) = 0` and the nominal model `M̂`.
    ///
    /// # Errors
    /// A fixed `q0` or `q_d0` must be a finite, nonzero quaternion.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread};
    /// use nalgebra::Vector4;
    /// assert!(Spread::<f64>::new(Draw::Fixed(Vector4::zeros()), Draw::Uniform).is_err());
    /// ```
    pub fn new(q0: Draw<T>, q_d0: Draw<T>) -> Result<Self, ParamError> {
        Ok(Self {
            inertia_spread: T::zero(),
            q0: checked_draw(q0, "q0")?,
            omega0_max: T::zero(),
            omega0: Vector3::zeros(),
            q_d0: checked_draw(q_d0, "q_d0")?,
        })
    }

    /// A relative spread `σ ∈ [0, 1)` of the model: `M̂_ij ← M̂_ij (1 + σ u_ij)`,
    /// `u_ij = u_ji ~ U(−1, 1)`, redrawn (up to 64 times, then `M̂` unperturbed) until
    /// positive definite.
    ///
    /// # Errors
    /// `inertia_spread` must lie in [0, 1).
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread};
    /// assert!(Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?.with_inertia_spread(1.0).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_inertia_spread(mut self, sigma: T) -> Result<Self, ParamError> {
        self.inertia_spread = in_unit_interval(sigma, "inertia_spread")?;
        Ok(self)
    }

    /// `ω(0) = offset + radius · u` with `u` uniform in the unit ball (rad/s).
    ///
    /// # Errors
    /// `omega0` must be finite, `omega0_max` finite and non-negative.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread};
    /// use nalgebra::Vector3;
    /// let s = Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?;
    /// assert_eq!(s.with_omega0(Vector3::zeros(), -1.0).unwrap_err().param, "omega0_max");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_omega0(mut self, offset: Vector3<T>, radius: T) -> Result<Self, ParamError> {
        self.omega0 = finite_all(&offset, "omega0")?;
        self.omega0_max = non_negative(radius, "omega0_max")?;
        Ok(self)
    }

    /// The relative spread `σ` of the model.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread};
    /// assert_eq!(Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?.inertia_spread(), 0.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn inertia_spread(&self) -> T {
        self.inertia_spread
    }

    /// The parameters of run `index` of `seed`, with the model drawn about `nominal`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{monte_carlo::{Draw, Spread}, Inertia};
    /// let m = Inertia::new(nalgebra::Matrix3::identity())?;
    /// let s = Spread::<f64>::new(Draw::Uniform, Draw::Uniform)?.with_inertia_spread(0.3)?;
    /// assert_eq!(s.draw(&m, 1, 4), s.draw(&m, 1, 4));
    /// assert_ne!(s.draw(&m, 1, 4), s.draw(&m, 1, 5));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn draw(&self, nominal: &Inertia<T>, seed: u64, index: u64) -> RunSpec<T> {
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
        let mut inertia_model = *nominal;
        if self.inertia_spread > T::zero() {
            let m = nominal.matrix();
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

/// A [`MetricsRecorder`] that stops its run once `halt()` says so (asked every 1024 steps).
struct Halting<'a, T: RealField + Copy> {
    inner: MetricsRecorder<T>,
    halt: &'a (dyn Fn() -> bool + Sync),
}

impl<T: RealField + Copy> Recorder<T> for Halting<'_, T> {
    fn record(&mut self, sample: &Sample<T>) {
        self.inner.record(sample);
    }

    fn stop(&mut self, step: usize) -> bool {
        step % 1024 == 0 && (self.halt)()
    }

    fn estimates(&self) -> bool {
        self.inner.estimates()
    }
}

/// What one run is summarized by (the names of `geosmc.monte_carlo`'s metrics).
///
/// # Examples
/// ```
/// use geosmc::monte_carlo::MetricsRecorder;
/// let m = MetricsRecorder::<f64>::default().metrics();
/// assert_eq!((m.switches, m.t_last_s_above_001), (0, None));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics<T: RealField + Copy> {
    /// `q_err_final`: `‖q_e − 1̄‖` at the end.
    pub q_err_final: T,
    /// `attitude_err_final`: `min(‖q_e − 1̄‖, ‖q_e + 1̄‖)` at the end, whatever the sign.
    pub attitude_err_final: T,
    /// `angle_final_deg`: the attitude error angle `2 acos|q0,e|` at the end, whatever the
    /// sign (degrees).
    pub angle_final_deg: T,
    /// `t_last_angle_above_2deg`: the last time that angle exceeds 2° (0 if never), s.
    pub t_last_angle_above_2deg: T,
    /// `t_last_q_err_above_0.05`: the last time `‖q_e − 1̄‖ > 0.05` (0 if never), s.
    pub t_last_q_err_above_005: T,
    /// `t_last_q_err_above_0.01`: the last time `‖q_e − 1̄‖ > 0.01` (0 if never), s.
    pub t_last_q_err_above_001: T,
    /// `t_last_s_above_0.01`: the last time `‖s‖ > 0.01` (true state; 0 if never), s;
    /// `None` for a law without a sliding variable.
    pub t_last_s_above_001: Option<T>,
    /// `peak_tau`: the largest `‖τ‖` (N m).
    pub peak_tau: T,
    /// `energy_final`: `E(t_final)`.
    pub energy_final: T,
    /// `travel`: the angle travelled relative to the reference, `∫‖ω_e‖ dt` (rad).
    pub travel: T,
    /// `switches`: the number of changes of the controller's sign `h` (0 without one).
    pub switches: u64,
    /// `tau_variation`: the total variation of the torque, `Σ ‖τ_k − τ_{k−1}‖` (N m).
    pub tau_variation: T,
}

/// `cos 1°`: the sign-free attitude error `2 acos|q0,e|` exceeds 2° exactly when
/// `|q0,e| < cos 1°`.
const COS_1_DEG: f64 = 0.999_847_695_156_391_3;

/// The previous sample, for the differences and integrals.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Previous<T: RealField + Copy> {
    t: T,
    tau: Vector3<T>,
    h: Option<T>,
    rate: T,
}

/// A [`Recorder`] that keeps only the running [`Metrics`] (record every step for exact
/// times; with `record_every = k` the times and integrals are sampled every k steps).
///
/// # Examples
/// ```
/// use geosmc::{closed_loop::run, monte_carlo::MetricsRecorder, AnyController, Inertia, Options, Profile, Reference, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let mut rec = MetricsRecorder::default();
/// run(&RigidBody::new(m), &mut AnyController::table1("gsmc", m).unwrap(), &r,
///     &Vector4::new(0.8, 0.6, 0.0, 0.0), &Vector3::zeros(), &Options::from_duration(5.0, 1e-2)?, &mut rec).unwrap();
/// assert!(rec.metrics().peak_tau > 0.0);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricsRecorder<T: RealField + Copy> {
    m: Metrics<T>,
    last: Option<Previous<T>>,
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
                angle_final_deg: T::zero(),
                t_last_angle_above_2deg: T::zero(),
                t_last_q_err_above_005: T::zero(),
                t_last_q_err_above_001: T::zero(),
                t_last_s_above_001: None,
                peak_tau: T::zero(),
                energy_final: T::zero(),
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
    /// The metrics of a run that ended with `end` ([`run`]'s result) on the grid of
    /// `options`: [`Failure::Overflow`] at its last step if a metric the loop's check of the
    /// energy does not cover overflowed: the peak `‖τ‖` (the last sample's torque is
    /// recorded, not integrated), the total variation `Σ‖Δτ‖` (a torque that flips sign
    /// doubles) or the travel `∫‖ω_e‖dt`.
    ///
    /// # Errors
    /// `end`'s error, or the overflow.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::MetricsRecorder;
    /// use geosmc::Options;
    /// let options = Options::new(1e-2, 10)?;
    /// assert!(MetricsRecorder::<f64>::default().finished(Ok(()), &options).is_ok());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn finished<E>(
        &self,
        end: Result<E, SimulationError<T>>,
        options: &Options<T>,
    ) -> Result<Metrics<T>, SimulationError<T>> {
        end?;
        let m = self.metrics();
        if m.peak_tau.is_finite() && m.tau_variation.is_finite() && m.travel.is_finite() {
            return Ok(m);
        }
        let step = options.steps();
        Err(SimulationError {
            step,
            t: convert::<f64, T>(step as f64) * options.dt(),
            failure: Failure::Overflow,
        })
    }

    /// The metrics of the samples seen so far.
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::MetricsRecorder;
    /// assert_eq!(MetricsRecorder::<f64>::default().metrics().peak_tau, 0.0);
    /// ```
    #[must_use]
    pub fn metrics(&self) -> Metrics<T> {
        let mut m = self.m;
        m.peak_tau = self.peak_tau_sq.sqrt();
        m.attitude_err_final = m.q_err_final.min((self.last_q_e + identity::<T>()).norm());
        // 2 atan2(‖q⃗_e‖, |q0,e|) = 2 acos|q0,e|, without acos's loss of precision near 0.
        let (q0e, v) = (
            self.last_q_e[0].abs(),
            self.last_q_e.fixed_rows::<3>(1).norm(),
        );
        m.angle_final_deg = v.atan2(q0e) * convert::<f64, T>(360.0 / core::f64::consts::PI);
        m
    }
}

impl<T: RealField + Copy> Recorder<T> for MetricsRecorder<T> {
    /// The metrics are the truth's: no estimate is formed for them.
    fn estimates(&self) -> bool {
        false
    }

    fn record(&mut self, x: &Sample<T>) {
        let m = &mut self.m;
        let (c005, c001): (T, T) = (convert(0.05), convert(0.01));
        if x.q_err > c005 {
            m.t_last_q_err_above_005 = x.t;
        }
        if x.q_err > c001 {
            m.t_last_q_err_above_001 = x.t;
        }
        // 2 acos|q0,e| > 2° ⇔ |q0,e| < cos 1°: no arccosine per sample.
        if x.q_e[0].abs() < convert::<f64, T>(COS_1_DEG) {
            m.t_last_angle_above_2deg = x.t;
        }
        if let Some(s) = x.diagnostics.s {
            let last = m.t_last_s_above_001.unwrap_or(T::zero());
            // Squared norms against squared levels: no square root per sample.
            m.t_last_s_above_001 = Some(if s.norm_squared() > c001 * c001 {
                x.t
            } else {
                last
            });
        }
        self.peak_tau_sq = self.peak_tau_sq.max(x.tau.norm_squared());
        m.energy_final = x.energy;
        m.q_err_final = x.q_err;
        self.last_q_e = x.q_e;
        let rate = x.omega_e.norm();
        let h = x.diagnostics.h;
        if let Some(prev) = self.last {
            // Trapezoidal ∫‖ω_e‖ dt over the recorded samples.
            m.travel += (rate + prev.rate) * (x.t - prev.t) * convert::<f64, T>(0.5);
            m.tau_variation += (x.tau - prev.tau).norm();
            if h != prev.h {
                m.switches += 1;
            }
        }
        self.last = Some(Previous {
            t: x.t,
            tau: x.tau,
            h,
            rate,
        });
    }
}

/// A batch study: one plant, one nominal controller, the distribution of the per-run
/// parameters, the reference's rate profile and the loop's options (noise stream `i` for
/// run `i`).
///
/// # Examples
/// ```
/// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let study = Study::new(
///     m,
///     AnyController::table1("gsmc", m).unwrap(),
///     Spread::new(Draw::Uniform, Draw::Uniform)?,
///     Profile::constant(Vector3::zeros())?,
///     Options::from_duration(1.0, 1e-2)?,
///     0,
/// );
/// assert_eq!(study.run(3), study.run(3));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Study<T: RealField + Copy> {
    plant: Inertia<T>,
    /// The body's reaction wheels (the plant is then their body), or ideal torque.
    wheels: Option<WheelDrive<T>>,
    controller: AnyController<T>,
    spread: Spread<T>,
    profile: Profile<T>,
    options: Options<T>,
    seed: u64,
}

/// The result of one run: its parameters and its metrics.
///
/// # Examples
/// ```
/// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let c = AnyController::table1("gsmc", m).unwrap();
/// let spread = Spread::new(Draw::Uniform, Draw::Uniform)?;
/// let study = Study::new(m, c, spread, Profile::constant(Vector3::zeros())?, Options::new(1e-2, 10)?, 0);
/// let outcome = study.run(0);
/// assert_eq!(outcome.index, 0);
/// assert!(outcome.metrics.is_ok());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome<T: RealField + Copy> {
    /// The run index.
    pub index: u64,
    /// Its parameters.
    pub spec: RunSpec<T>,
    /// Its metrics, or where the state became non-finite.
    pub metrics: Result<Metrics<T>, SimulationError<T>>,
}

impl<T: RealField + Copy> Cast for Metrics<T> {
    type In<U: RealField + Copy> = Metrics<U>;

    fn cast<U: RealField + Copy>(&self) -> Metrics<U> {
        Metrics {
            q_err_final: round(self.q_err_final),
            attitude_err_final: round(self.attitude_err_final),
            angle_final_deg: round(self.angle_final_deg),
            t_last_angle_above_2deg: round(self.t_last_angle_above_2deg),
            t_last_q_err_above_005: round(self.t_last_q_err_above_005),
            t_last_q_err_above_001: round(self.t_last_q_err_above_001),
            t_last_s_above_001: self.t_last_s_above_001.map(round),
            peak_tau: round(self.peak_tau),
            energy_final: round(self.energy_final),
            travel: round(self.travel),
            switches: self.switches,
            tau_variation: round(self.tau_variation),
        }
    }
}

impl<T: RealField + Copy> Cast for Outcome<T> {
    type In<U: RealField + Copy> = Outcome<U>;

    /// The run's parameters and metrics in `U` (the binding reports `f32` studies in `f64`,
    /// which holds them exactly).
    fn cast<U: RealField + Copy>(&self) -> Outcome<U> {
        let spec = &self.spec;
        Outcome {
            index: self.index,
            spec: RunSpec {
                q0: spec.q0.map(round),
                omega0: spec.omega0.map(round),
                q_d0: spec.q_d0.map(round),
                inertia_model: spec.inertia_model.cast(),
            },
            metrics: match &self.metrics {
                Ok(m) => Ok(m.cast()),
                Err(e) => Err(SimulationError {
                    step: e.step,
                    t: round(e.t),
                    failure: e.failure,
                }),
            },
        }
    }
}

impl<T: RealField + Copy> Cast for Study<T> {
    type In<U: RealField + Copy> = Study<U>;

    /// The same study in precision `U`: the body, the controller, the spread, the reference
    /// and the options rounded, the seed kept. Run `i` draws the same random numbers (in
    /// `f64`) and rounds them to `U`, so it is the same run in the other precision.
    fn cast<U: RealField + Copy>(&self) -> Study<U> {
        Study {
            plant: self.plant.cast(),
            wheels: self.wheels.map(|d| d.cast()),
            controller: self.controller.cast(),
            spread: self.spread.cast(),
            profile: self.profile.cast(),
            options: self.options.cast(),
            seed: self.seed,
        }
    }

    /// The study is refused, naming the parameter, if the body, the controller (its gains
    /// and its model), the spread, the reference or the options lose a value in `U`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{monte_carlo::{Draw, Spread, Study}, precision::Cast, AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let spread = Spread::new(Draw::Uniform, Draw::Uniform)?;
    /// let study = |c| Study::new(m, c, spread, Profile::constant(Vector3::zeros()).unwrap(), Options::new(1e-2, 10).unwrap(), 0);
    /// let c = AnyController::table1("gsmc", m).unwrap();
    /// assert!(study(c).check::<f32>().is_ok());
    /// let tiny = [("lam", Some(geosmc::Value::Scalar(1e-46)))];
    /// let c = AnyController::from_params("gsmc", m, &geosmc::controllers::params::Args::new(&tiny)).unwrap()?;
    /// assert_eq!(study(c).check::<f32>().unwrap_err().to_string(), "lam: rounds to 0 in float32");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        self.plant.check_cast::<U>("inertia")?;
        if let Some(d) = &self.wheels {
            d.check::<U>()?;
        }
        self.controller.check::<U>()?;
        self.spread.check::<U>()?;
        self.profile.check::<U>()?;
        self.options.check::<U>()
    }
}

impl<T: RealField + Copy> Study<T> {
    /// The study of `controller` (its model `M̂` is the nominal one) on the body `plant`.
    /// `seed` keys the per-run parameters; the noise, if `options` has one, uses its own
    /// seed and stream `i` for run `i`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let c = AnyController::table1("euclidean_smc", m).unwrap();
    /// let spread = Spread::new(Draw::Uniform, Draw::Uniform)?;
    /// let s = Study::new(m, c, spread, Profile::constant(Vector3::zeros())?, Options::new(1e-2, 10)?, 9);
    /// assert_eq!(s.controller().name(), "euclidean_smc");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn new(
        plant: Inertia<T>,
        controller: AnyController<T>,
        spread: Spread<T>,
        profile: Profile<T>,
        options: Options<T>,
        seed: u64,
    ) -> Self {
        Self {
            plant,
            wheels: None,
            controller,
            spread,
            profile,
            options,
            seed,
        }
    }

    /// The same study on reaction wheels: every run flies `drive` (its wheels, their initial
    /// speeds and failures), whose body must be the study's plant.
    ///
    /// # Errors
    /// `actuator` ([`Rule::OnlyWith`]) if the drive's body has another inertia.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::WheelDrive, wheels::{WheeledBody, Wheels}};
    /// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let drive = WheelDrive::new(WheeledBody::new(m, Wheels::pyramid(0.6, 0.01, 0.05, 600.0)?)?, &[0.0; 4])?;
    /// let s = Study::new(m, AnyController::table1("gsmc", m).unwrap(), Spread::new(Draw::Uniform, Draw::Uniform)?,
    ///                    Profile::constant(Vector3::zeros())?, Options::new(1e-2, 10)?, 0);
    /// assert_ne!(s.with_wheels(drive)?.run(1), s.run(1)); // the wheels' limits and momentum act
    /// let other = Inertia::new(Matrix3::identity() * 7.0)?;
    /// let elsewhere = WheelDrive::new(WheeledBody::new(other, Wheels::none())?, &[])?;
    /// assert_eq!(s.with_wheels(elsewhere).unwrap_err().param, "actuator");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_wheels(mut self, drive: WheelDrive<T>) -> Result<Self, ParamError> {
        if drive.body().inertia() != &self.plant {
            let rule = Rule::OnlyWith("a body of the study's inertia");
            return Err(ParamError::new("actuator", rule));
        }
        self.wheels = Some(drive);
        Ok(self)
    }

    /// The vehicle of every run: the rigid body, or the body on its wheels.
    fn vehicle(&self) -> AnyVehicle<T> {
        match self.wheels {
            Some(d) => AnyVehicle::Wheels(d),
            None => AnyVehicle::Rigid(RigidBody::new(self.plant)),
        }
    }

    /// The nominal controller.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let c = AnyController::table1("gsmc", m).unwrap();
    /// let s = Study::new(m, c, Spread::new(Draw::Uniform, Draw::Uniform)?,
    ///                    Profile::constant(Vector3::zeros())?, Options::new(1e-2, 10)?, 0);
    /// assert_eq!(*s.controller(), c);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn controller(&self) -> &AnyController<T> {
        &self.controller
    }

    /// Runs number `index`: draws its parameters, rebuilds the controller with the run's
    /// `M̂`, runs the closed loop, summarizes it. No allocation.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{monte_carlo::{Draw, Spread, Study}, AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let spread = Spread::new(Draw::Uniform, Draw::Uniform)?.with_inertia_spread(0.3)?;
    /// let s = Study::new(m, AnyController::table1("gsmc", m).unwrap(), spread,
    ///                    Profile::constant(Vector3::zeros())?, Options::new(1e-2, 10)?, 0);
    /// assert_ne!(s.run(0).spec.inertia_model, m); // a perturbed model per run
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn run(&self, index: u64) -> Outcome<T> {
        self.run_until(index, &|| false)
    }

    /// [`Study::run`], stopped early ([`Failure::Stopped`]) once `halt()` says so; it is
    /// asked every 1024 steps (a caller's interrupt).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{closed_loop::Failure, monte_carlo::{Draw, Spread, Study}};
    /// use geosmc::{AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let s = Study::new(m, AnyController::table1("gsmc", m).unwrap(),
    ///     Spread::new(Draw::Uniform, Draw::Uniform)?, Profile::constant(Vector3::zeros())?,
    ///     Options::new(1e-2, 10)?, 0);
    /// assert_eq!(s.run_until(0, &|| true).metrics.unwrap_err().failure, Failure::Stopped);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn run_until(&self, index: u64, halt: &(dyn Fn() -> bool + Sync)) -> Outcome<T> {
        let spec = self
            .spread
            .draw(self.controller.inertia(), self.seed, index);
        let mut controller = self.controller.with_inertia(spec.inertia_model);
        let metrics = Reference::new(spec.q_d0, self.profile)
            .map_err(|_| SimulationError {
                step: 0,
                t: T::zero(),
                failure: Failure::State,
            })
            .and_then(|reference| {
                let options = self.options.with_noise_stream(index);
                let mut rec = Halting {
                    inner: MetricsRecorder::default(),
                    halt,
                };
                let end = run(
                    &self.vehicle(),
                    &mut controller,
                    &reference,
                    &spec.q0,
                    &spec.omega0,
                    &options,
                    &mut rec,
                );
                rec.inner.finished(end, &options)
            });
        Outcome {
            index,
            spec,
            metrics,
        }
    }

    /// A placeholder for run `index` before it has run: its parameters, and a run that
    /// stopped before its first step (the batch engine's padding).
    ///
    /// # Examples
    /// ```
    /// use geosmc::monte_carlo::{Draw, Spread, Study};
    /// use geosmc::{AnyController, Inertia, Options, Profile};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::identity() * 6.0)?;
    /// let study = Study::new(m, AnyController::table1("gsmc", m).unwrap(),
    ///     Spread::new(Draw::Uniform, Draw::Uniform)?, Profile::constant(Vector3::zeros())?,
    ///     Options::new(1e-2, 10)?, 0);
    /// let (later, now) = (study.pending(3), study.run(3));
    /// assert_eq!((later.spec, later.metrics.unwrap_err().step), (now.spec, 0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn pending(&self, index: u64) -> Outcome<T> {
        Outcome {
            index,
            spec: self
                .spread
                .draw(self.controller.inertia(), self.seed, index),
            metrics: Err(SimulationError {
                step: 0,
                t: T::zero(),
                failure: Failure::Stopped,
            }),
        }
    }
}
