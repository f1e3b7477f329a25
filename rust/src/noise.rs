//! The measurement noise of §5: per control sample `n1, n2 ~ U(0, a)`, `ν ~ N(0, I4)`,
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

/// A seeded noise source for one run.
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
    level: NoiseLevel,
    rng: ChaCha8Rng,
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
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(stream);
        Self { level, rng }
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
        let n1 = self.uniform(self.level.quaternion);
        let n2 = self.uniform(self.level.rate);
        let nu = Vector4::new(self.normal(), self.normal(), self.normal(), self.normal());
        let u = Vector3::new(self.normal(), self.normal(), self.normal());
        let qn = q + nu.map(|v| convert::<f64, T>(v * n1));
        // q + n1 ν is zero with probability 0; keep q then rather than divide by zero.
        let q_m = normalize(&qn).unwrap_or(*q);
        let w_m = omega + u.map(|v| convert::<f64, T>(v * n2));
        (q_m, w_m)
    }
}
