//! A rate gyro with Farrenkopf's noise model: `ω_m = ω + b + η_v`, `ḃ = η_u`, with white
//! `η_v` (angle random walk, `σ_v` in rad/s^½) and `η_u` (rate random walk, `σ_u` in
//! rad/s^{3/2}); Farrenkopf, J. Guidance and Control 1(4), 1978.
//!
//! Sampled every `Δt`, the discrete form used to simulate it (Markley & Crassidis 2014,
//! ch. 6; Crassidis & Junkins, *Optimal Estimation of Dynamic Systems*, 2nd ed., ch. 7) is
//!
//! ```text
//! b_{k+1} = b_k + σ_u Δt^½ N_u
//! ω_m,{k+1} = ω_{k+1} + ½ (b_{k+1} + b_k) + (σ_v²/Δt + σ_u² Δt/12)^½ N_v
//! ```
//!
//! with `N_u, N_v ~ N(0, I₃)`: the measurement at `t_{k+1}` is the rate over
//! `[t_k, t_{k+1}]` of a rate-integrating gyro, whose integrated angle has the continuous
//! model's statistics. The MEKF's discrete process noise is the same model's.

use nalgebra::Vector3;
use rand_chacha::ChaCha8Rng;

use crate::error::{ParamError, Rule, sigma};

use super::normal3;

/// A gyro's noise densities and its initial bias.
///
/// # Examples
/// ```
/// use geosmc::sensors::Gyro;
/// // A MEMS gyro: 0.15 °/√h angle random walk, a 10 °/h bias on x.
/// let deg = core::f64::consts::PI / 180.0;
/// let g = Gyro::new(0.15 * deg / 60.0, 1e-7, [10.0 * deg / 3600.0, 0.0, 0.0])?;
/// assert!(g.angle_random_walk() > 4.3e-5 && g.angle_random_walk() < 4.4e-5);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gyro {
    sigma_v: f64,
    sigma_u: f64,
    bias: [f64; 3],
}

impl Gyro {
    /// A gyro with angle random walk `σ_v` (rad/s^½), rate random walk `σ_u`
    /// (rad/s^{3/2}) and initial bias `b₀` (rad/s, body frame).
    ///
    /// # Errors
    /// `angle_random_walk`, `rate_random_walk`: finite and non-negative, with a finite square; `bias`: finite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::Gyro;
    /// assert_eq!(Gyro::new(1e-5, -1.0, [0.0; 3]).unwrap_err().param, "rate_random_walk");
    /// ```
    pub fn new(
        angle_random_walk: f64,
        rate_random_walk: f64,
        bias: [f64; 3],
    ) -> Result<Self, ParamError> {
        let sigma_v = sigma(angle_random_walk, "angle_random_walk")?;
        let sigma_u = sigma(rate_random_walk, "rate_random_walk")?;
        if bias.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new("bias", Rule::NotFinite));
        }
        Ok(Self {
            sigma_v,
            sigma_u,
            bias,
        })
    }

    /// `σ_v` (rad/s^½).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::Gyro;
    /// let g = Gyro::new(1e-5, 1e-8, [1e-4, 0.0, 0.0])?;
    /// assert_eq!(g.angle_random_walk(), 1e-5);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn angle_random_walk(&self) -> f64 {
        self.sigma_v
    }

    /// `σ_u` (rad/s^{3/2}).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::Gyro;
    /// let g = Gyro::new(1e-5, 1e-8, [1e-4, 0.0, 0.0])?;
    /// assert_eq!(g.rate_random_walk(), 1e-8);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn rate_random_walk(&self) -> f64 {
        self.sigma_u
    }

    /// The bias at `t = 0` (rad/s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::Gyro;
    /// let g = Gyro::new(1e-5, 1e-8, [1e-4, 0.0, 0.0])?;
    /// assert_eq!(g.bias(), [1e-4, 0.0, 0.0]);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn bias(&self) -> [f64; 3] {
        self.bias
    }
}

/// A gyro's true state during a run: its bias now and one sample ago.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct GyroTruth {
    pub(crate) bias: Vector3<f64>,
    previous: Vector3<f64>,
}

impl GyroTruth {
    /// The bias `b₀` at the first sample.
    pub(crate) fn start(gyro: &Gyro) -> Self {
        let b = Vector3::from(gyro.bias);
        Self {
            bias: b,
            previous: b,
        }
    }

    /// The measurement of the true rate `ω` at the first sample: `ω + b₀ + σ N_v`.
    pub(crate) fn first(
        &self,
        gyro: &Gyro,
        omega: &Vector3<f64>,
        dt: f64,
        rng: &mut ChaCha8Rng,
    ) -> Vector3<f64> {
        omega + self.bias + Vector3::from(normal3(rng)) * white(gyro, dt)
    }

    /// The measurement one sample `dt` later, of the true rate `ω` then: the bias walks,
    /// then the rate is read (the discrete model above, `N_u` drawn before `N_v`).
    pub(crate) fn next(
        &mut self,
        gyro: &Gyro,
        omega: &Vector3<f64>,
        dt: f64,
        rng: &mut ChaCha8Rng,
    ) -> Vector3<f64> {
        self.previous = self.bias;
        self.bias += Vector3::from(normal3(rng)) * (gyro.sigma_u * libm::sqrt(dt));
        let mean = (self.bias + self.previous) * 0.5;
        omega + mean + Vector3::from(normal3(rng)) * white(gyro, dt)
    }
}

/// The per-sample white noise `(σ_v²/Δt + σ_u² Δt/12)^½`.
fn white(gyro: &Gyro, dt: f64) -> f64 {
    libm::sqrt(gyro.sigma_v * gyro.sigma_v / dt + gyro.sigma_u * gyro.sigma_u * dt / 12.0)
}
