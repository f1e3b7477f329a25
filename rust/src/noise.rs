//! What the controller sees of the state. The paper's measurement noise of §5 (the model of
//! its Table 1 runs), or flight sensors through a MEKF ([`estimation`](crate::estimation)),
//! drawn from the same per-run generator.
//!
//! The paper's noise: per control sample `n1, n2 ~ U(0, a)`, `ν ~ N(0, I4)`,
//! `u ~ N(0, I3)`, `q_m = (q + n1 ν)/‖q + n1 ν‖`, `ω_m = ω + n2 u` (the paper: `a = 0.1`).
//!
//! The generator is ChaCha8 seeded from `(seed, stream)`, so a run's noise depends only on
//! its seed and stream (run index), never on threads or chunking. Samples are drawn in `f64`
//! and converted, so an `f32` loop sees the same noise as an `f64` one.

use nalgebra::{RealField, Vector3, Vector4, convert};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

use crate::error::{ParamError, non_negative};
use crate::estimation::stage::FlightState;
use crate::estimation::{EstimateSample, Flight};
use crate::s3::normalize;

/// The amplitudes of the noise: `n1 ~ U(0, quaternion)`, `n2 ~ U(0, rate)`.
///
/// # Examples
/// ```
/// use geosmc::NoiseLevel;
/// assert_eq!(NoiseLevel::PAPER, NoiseLevel::new(0.1, 0.1)?);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseLevel {
    quaternion: f64,
    rate: f64,
}

impl NoiseLevel {
    /// The paper's noise, `n1, n2 ~ U(0, 0.1)`.
    ///
    /// # Examples
    /// ```
    /// let paper = geosmc::NoiseLevel::PAPER;
    /// assert_eq!((paper.quaternion(), paper.rate()), (0.1, 0.1));
    /// ```
    pub const PAPER: Self = Self {
        quaternion: 0.1,
        rate: 0.1,
    };

    /// The amplitudes `(n1_max, n2_max)`.
    ///
    /// # Errors
    /// `noise`: both amplitudes must be finite and non-negative.
    ///
    /// # Examples
    /// ```
    /// use geosmc::NoiseLevel;
    /// assert!(NoiseLevel::new(0.0, 0.05).is_ok());
    /// assert_eq!(NoiseLevel::new(-0.1, 0.1).unwrap_err().param, "noise");
    /// ```
    pub fn new(quaternion: f64, rate: f64) -> Result<Self, ParamError> {
        Ok(Self {
            quaternion: non_negative(quaternion, "noise")?,
            rate: non_negative(rate, "noise")?,
        })
    }

    /// The upper bound of the quaternion noise amplitude `n1`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::NoiseLevel::PAPER.quaternion(), 0.1);
    /// ```
    #[must_use]
    pub fn quaternion(&self) -> f64 {
        self.quaternion
    }

    /// The upper bound of the rate noise amplitude `n2` (rad/s).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::NoiseLevel::PAPER.rate(), 0.1);
    /// ```
    #[must_use]
    pub fn rate(&self) -> f64 {
        self.rate
    }
}

/// A seeded measurement source for one run: the paper's noise or the flight stage.
///
/// # Examples
/// ```
/// use geosmc::{Noise, NoiseLevel};
/// use nalgebra::{Vector3, Vector4};
/// let (q, w) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros());
/// let a = Noise::new(NoiseLevel::PAPER, 7, 0).measure(&q, &w);
/// let b = Noise::new(NoiseLevel::PAPER, 7, 0).measure(&q, &w);
/// assert_eq!(a, b); // reproducible per (seed, stream)
/// ```
#[derive(Clone, Debug)]
pub struct Noise {
    kind: Kind,
    rng: ChaCha8Rng,
}

/// Which measurement model a [`Noise`] draws. The flight stage holds a MEKF (1 kB); the
/// core has no heap to box it in, and a run owns one such value.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
enum Kind {
    Paper(NoiseLevel),
    Flight(FlightState),
}

impl Noise {
    /// The noise of run `stream` of the seed `seed`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Noise, NoiseLevel};
    /// use nalgebra::{Vector3, Vector4};
    /// let (q, w) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros());
    /// let a = Noise::new(NoiseLevel::PAPER, 7, 0).measure(&q, &w);
    /// let b = Noise::new(NoiseLevel::PAPER, 7, 1).measure(&q, &w);
    /// assert_ne!(a, b); // streams are independent
    /// ```
    #[must_use]
    pub fn new(level: NoiseLevel, seed: u64, stream: u64) -> Self {
        Self {
            kind: Kind::Paper(level),
            rng: generator(seed, stream),
        }
    }

    /// The flight stage of run `stream` of the seed `seed`: its sensors' noise, the gyro's
    /// bias walk and the MEKF's initial error are all drawn from this generator. Each call of
    /// [`measure`](Self::measure) is the next sample of the loop, the first at `t = 0`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::{Flight, MekfSettings};
    /// use geosmc::sensors::{Gyro, Sensors, StarTracker};
    /// use geosmc::Noise;
    /// use nalgebra::{Vector3, Vector4};
    /// let sensors = Sensors {
    ///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.1)?,
    ///     gyro: Gyro::new(1e-5, 1e-8, [0.0; 3])?,
    /// };
    /// let flight = Flight::new(sensors, MekfSettings::new(1e-3, 1e-4)?, 1e-3)?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let (q_hat, _) = Noise::flight(flight, 1, 0).measure(&q, &Vector3::zeros());
    /// assert!((q_hat - q).norm() < 1e-3); // within the filter's start σ, after an update
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn flight(flight: Flight, seed: u64, stream: u64) -> Self {
        Self {
            kind: Kind::Flight(FlightState::new(flight)),
            rng: generator(seed, stream),
        }
    }

    /// The flight stage's view of the last sample (none for the paper's noise), in `T`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Noise, NoiseLevel};
    /// assert!(Noise::new(NoiseLevel::PAPER, 0, 0).estimate::<f64>().is_none());
    /// ```
    #[must_use]
    pub fn estimate<T: RealField + Copy>(&self) -> Option<EstimateSample<T>> {
        match &self.kind {
            Kind::Paper(_) => None,
            Kind::Flight(f) => Some(f.sample().cast()),
        }
    }

    fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    fn uniform(&mut self, upper: f64) -> f64 {
        let u: f64 = StandardUniform.sample(&mut self.rng);
        u * upper
    }

    /// One noisy measurement `(q_m, ω_m)` of the true `(q, ω)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Noise, NoiseLevel};
    /// use nalgebra::{Vector3, Vector4};
    /// let mut noise = Noise::new(NoiseLevel::PAPER, 0, 0);
    /// let (q_m, _) = noise.measure(&Vector4::new(1.0_f64, 0.0, 0.0, 0.0), &Vector3::zeros());
    /// assert!((q_m.norm() - 1.0).abs() < 1e-15);
    /// ```
    pub fn measure<T: RealField + Copy>(
        &mut self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
    ) -> (Vector4<T>, Vector3<T>) {
        let level = match &mut self.kind {
            Kind::Paper(level) => *level,
            Kind::Flight(f) => {
                let to = |x: T| x.to_subset().unwrap_or(f64::NAN);
                let (q_hat, omega_hat) = f.measure(&mut self.rng, &q.map(to), &omega.map(to));
                return (q_hat.map(convert), omega_hat.map(convert));
            }
        };
        let n1 = self.uniform(level.quaternion);
        let n2 = self.uniform(level.rate);
        let nu = Vector4::new(self.normal(), self.normal(), self.normal(), self.normal());
        let u = Vector3::new(self.normal(), self.normal(), self.normal());
        let qn = q + nu.map(|v| convert::<f64, T>(v * n1));
        // q + n1 ν is zero with probability 0; keep q then rather than divide by zero.
        let q_m = normalize(&qn).unwrap_or(*q);
        let w_m = omega + u.map(|v| convert::<f64, T>(v * n2));
        (q_m, w_m)
    }
}

/// ChaCha8 seeded from `seed`, on stream `stream`.
fn generator(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}
