//! The loop's flight measurement stage: at each sample `k` the gyro is read, the MEKF
//! propagates over the last step with it, a star-tracker measurement that arrives now is
//! applied, one taken now is captured (or applied at once without latency), and the
//! controller is handed `(q̂, ω̂ = ω_m − b̂)`.
//!
//! The stage runs in `f64` whatever the loop's precision, like the paper's noise: an `f32`
//! study and an `f64` one see the same measurements and estimates, so the loop's precision
//! study stays a study of the controller and the plant. The `f32` MEKF itself is what the C
//! API and the firmware run ([`Mekf`] is generic), checked against `f64` in the tests.

use nalgebra::{Matrix3, RealField, Vector3, Vector4, convert};
use rand_chacha::ChaCha8Rng;

use super::{Mekf, MekfSettings};
use crate::error::{ParamError, Rule};
use crate::s3::{conj, exp, log, qmul};
use crate::sensors::Sensors;
use crate::sensors::gyro::GyroTruth;
use crate::sensors::normal3;

/// The flight sensors, the MEKF's start and the loop's step: a configuration checked
/// against the time grid ([`Options::with_sensors`](crate::Options::with_sensors)).
///
/// # Examples
/// ```
/// use geosmc::estimation::{Flight, MekfSettings};
/// use geosmc::sensors::{Gyro, Sensors, StarTracker};
/// let sensors = Sensors {
///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.1)?.with_latency(100),
///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
/// };
/// let settings = MekfSettings::new(1e-3, 1e-4)?;
/// assert_eq!(Flight::new(sensors, settings, 1e-3)?.period_steps(), 100);
/// let e = Flight::new(sensors, settings, 3e-3).unwrap_err();
/// assert_eq!(e.param, "period"); // 0.1 s is not a whole number of 3 ms steps
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flight {
    sensors: Sensors,
    settings: MekfSettings,
    dt: f64,
    period: usize,
}

impl Flight {
    /// The stage for a loop of step `dt` (s) in precision `T`.
    ///
    /// # Errors
    /// `period`: a whole number of steps `dt` (to 1e-9 relative, or 8 roundings of `T`
    /// where that is coarser: an `f32` step of 1 ms is 1.00000005 ms); `latency`: at most
    /// the period in samples (one measurement in flight at a time).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::{Flight, MekfSettings};
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.05)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let f = Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?;
    /// assert_eq!(Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3f32)?.period_steps(), 50);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new<T: RealField + Copy>(
        sensors: Sensors,
        settings: MekfSettings,
        dt: T,
    ) -> Result<Self, ParamError> {
        let eps: f64 = T::default_epsilon().to_subset().unwrap_or(f64::EPSILON);
        let dt: f64 = dt.to_subset().unwrap_or(f64::NAN);
        let period = sensors.star_tracker.period();
        let ratio = period / dt;
        let n = libm::round(ratio);
        if !(1.0..1e15).contains(&n) || libm::fabs(ratio - n) > (8.0 * eps).max(1e-9) * n {
            return Err(ParamError::new("period", Rule::NotAMultipleOfDt { dt }).got(period));
        }
        let period = n as usize;
        if sensors.star_tracker.latency() > period {
            return Err(
                ParamError::new("latency", Rule::LongerThanPeriod { period })
                    .got(sensors.star_tracker.latency() as f64),
            );
        }
        Ok(Self {
            sensors,
            settings,
            dt,
            period,
        })
    }

    /// The sensors.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::{Flight, MekfSettings};
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.05)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let f = Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?;
    /// assert_eq!(f.sensors(), &sensors);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn sensors(&self) -> &Sensors {
        &self.sensors
    }

    /// How the MEKF starts.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::{Flight, MekfSettings};
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.05)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let f = Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?;
    /// assert_eq!(f.settings().attitude_sigma(), 1e-3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn settings(&self) -> &MekfSettings {
        &self.settings
    }

    /// The star tracker's period in loop samples.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::{Flight, MekfSettings};
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.05)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let f = Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?;
    /// assert_eq!(f.period_steps(), 50);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn period_steps(&self) -> usize {
        self.period
    }
}

/// What the stage did at a recorded sample, for the record: the estimate beside the truth
/// and the filter's own view of its error.
///
/// # Examples
/// ```
/// use geosmc::estimation::{Flight, MekfSettings};
/// use geosmc::sensors::{Gyro, Sensors, StarTracker};
/// use geosmc::noise::Noise;
/// use nalgebra::{Vector3, Vector4};
/// let sensors = Sensors {
///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.05)?,
///     gyro: Gyro::new(1e-5, 1e-8, [1e-3, 0.0, 0.0])?,
/// };
/// let mut stage = Noise::flight(Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?, 0, 0);
/// stage.measure(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros());
/// let e = stage.estimate::<f64>().unwrap();
/// assert_eq!(e.bias, Vector3::new(1e-3, 0.0, 0.0)); // the truth ...
/// assert_eq!(e.bias_hat, Vector3::zeros()); // ... and the estimate, before it is learned
/// assert!(e.nis >= 0.0); // a star-tracker update at t = 0
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimateSample<T> {
    /// The attitude estimate `q̂` (what the controller sees).
    pub q_hat: Vector4<T>,
    /// The rate estimate `ω̂ = ω_m − b̂` (what the controller sees, rad/s).
    pub omega_hat: Vector3<T>,
    /// The gyro's measurement `ω_m` (rad/s).
    pub omega_gyro: Vector3<T>,
    /// The bias estimate `b̂` (rad/s).
    pub bias_hat: Vector3<T>,
    /// The gyro's true bias `b` (rad/s).
    pub bias: Vector3<T>,
    /// The true attitude error of the estimate, `log(q̂⁻¹ ⊗ q)` on the short way (rad).
    pub attitude_error: Vector3<T>,
    /// `√diag P` of the attitude (rad).
    pub sigma_attitude: Vector3<T>,
    /// `√diag P` of the bias (rad/s).
    pub sigma_bias: Vector3<T>,
    /// The normalized estimation error squared `eᵀ P⁻¹ e`, `e = (δϑ, b − b̂)` (χ² with 6
    /// degrees of freedom for a consistent filter; NaN if `P` is not positive definite).
    pub nees: T,
    /// The normalized innovation squared of a star-tracker update applied at this sample,
    /// NaN if none was.
    pub nis: T,
}

impl<T: RealField + Copy> EstimateSample<T> {
    /// The same values in precision `U`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::EstimateSample;
    /// use nalgebra::{Vector3, Vector4};
    /// let v = Vector3::new(0.1, 0.2, 0.3);
    /// let e = EstimateSample { q_hat: Vector4::new(1.0, 0.0, 0.0, 0.0), omega_hat: v, omega_gyro: v, bias_hat: v, bias: v,
    ///     attitude_error: v, sigma_attitude: v, sigma_bias: v, nees: 6.0, nis: f64::NAN };
    /// assert_eq!(e.cast::<f32>().omega_hat, Vector3::new(0.1f32, 0.2, 0.3));
    /// ```
    #[must_use]
    pub fn cast<U: RealField + Copy>(&self) -> EstimateSample<U> {
        let v3 = |v: &Vector3<T>| v.map(|x| convert::<f64, U>(x.to_subset().unwrap_or(f64::NAN)));
        let s = |x: T| convert::<f64, U>(x.to_subset().unwrap_or(f64::NAN));
        EstimateSample {
            q_hat: self.q_hat.map(s),
            omega_hat: v3(&self.omega_hat),
            omega_gyro: v3(&self.omega_gyro),
            bias_hat: v3(&self.bias_hat),
            bias: v3(&self.bias),
            attitude_error: v3(&self.attitude_error),
            sigma_attitude: v3(&self.sigma_attitude),
            sigma_bias: v3(&self.sigma_bias),
            nees: s(self.nees),
            nis: s(self.nis),
        }
    }
}

/// One run's flight stage: the gyro's true bias, the MEKF, the star tracker's measurement
/// in flight, and the sample count (the sensors' clock).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FlightState {
    flight: Flight,
    gyro: GyroTruth,
    mekf: Mekf<f64>,
    r: Matrix3<f64>,
    k: usize,
    in_flight: Option<(Vector4<f64>, usize)>,
    q: Vector4<f64>,
    omega_gyro: Vector3<f64>,
    nis: f64,
}

impl FlightState {
    pub(crate) fn new(flight: Flight) -> Self {
        let gyro = flight.sensors.gyro;
        Self {
            flight,
            gyro: GyroTruth::start(&gyro),
            mekf: Mekf::new(
                Vector4::new(1.0, 0.0, 0.0, 0.0),
                Vector3::zeros(),
                0.0,
                0.0,
                0.0,
                0.0,
            ),
            r: flight.sensors.star_tracker.covariance(),
            k: 0,
            in_flight: None,
            q: Vector4::new(1.0, 0.0, 0.0, 0.0),
            omega_gyro: Vector3::zeros(),
            nis: f64::NAN,
        }
    }

    /// The estimate handed to the controller at this sample, from the true `(q, ω)`.
    pub(crate) fn measure(
        &mut self,
        rng: &mut ChaCha8Rng,
        q: &Vector4<f64>,
        omega: &Vector3<f64>,
    ) -> (Vector4<f64>, Vector3<f64>) {
        let Flight {
            sensors,
            settings,
            dt,
            period,
        } = self.flight;
        let k = self.k;
        self.q = *q;
        self.nis = f64::NAN;
        if k == 0 {
            let error = settings.initial_error().map_or_else(
                || Vector3::from(normal3(rng)) * settings.attitude_sigma(),
                Vector3::from,
            );
            let gyro = &sensors.gyro;
            self.gyro = GyroTruth::start(gyro);
            self.mekf = Mekf::new(
                qmul(q, &exp(&-error)),
                Vector3::zeros(),
                settings.attitude_sigma(),
                settings.bias_sigma(),
                gyro.angle_random_walk(),
                gyro.rate_random_walk(),
            );
            self.in_flight = None;
            self.omega_gyro = self.gyro.first(gyro, omega, dt, rng);
        } else {
            self.omega_gyro = self.gyro.next(&sensors.gyro, omega, dt, rng);
            self.mekf.propagate(&self.omega_gyro, dt);
        }
        let star = &sensors.star_tracker;
        if let Some((q_m, due)) = self.in_flight {
            if due == k {
                self.apply(&q_m);
                self.in_flight = None;
            }
        }
        if k % period == 0 && !star.in_outage(k as f64 * dt) {
            let q_m = star.measure(q, rng);
            if star.latency() == 0 {
                self.apply(&q_m);
            } else {
                self.mekf.capture();
                self.in_flight = Some((q_m, k + star.latency()));
            }
        }
        self.k = k + 1;
        (self.mekf.attitude(), self.mekf.rate(&self.omega_gyro))
    }

    fn apply(&mut self, q_m: &Vector4<f64>) {
        if let Some(inn) = self.mekf.update(q_m, &self.r) {
            self.nis = inn.nis;
        }
    }

    /// The record's view of the last sample.
    pub(crate) fn sample(&self) -> EstimateSample<f64> {
        let q_hat = self.mekf.attitude();
        let mut d = qmul(&conj(&q_hat), &self.q);
        if d[0] < 0.0 {
            d = -d;
        }
        let attitude_error = log(&d);
        let bias_error = self.gyro.bias - self.mekf.bias();
        let e = nalgebra::Vector6::new(
            attitude_error[0],
            attitude_error[1],
            attitude_error[2],
            bias_error[0],
            bias_error[1],
            bias_error[2],
        );
        let nees = nalgebra::linalg::Cholesky::new(self.mekf.covariance())
            .map_or(f64::NAN, |c| e.dot(&c.solve(&e)));
        EstimateSample {
            q_hat,
            omega_hat: self.mekf.rate(&self.omega_gyro),
            omega_gyro: self.omega_gyro,
            bias_hat: self.mekf.bias(),
            bias: self.gyro.bias,
            attitude_error,
            sigma_attitude: self.mekf.sigma_attitude(),
            sigma_bias: self.mekf.sigma_bias(),
            nees,
            nis: self.nis,
        }
    }
}
