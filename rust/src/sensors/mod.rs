//! The flight sensors: a star tracker ([`star_tracker`]) and a rate gyro ([`gyro`]), as a
//! spacecraft's attitude estimator sees the body. The paper's own measurement noise, the
//! model of its Table 1 runs, stays in [`noise`](crate::noise).
//!
//! Each sensor is a validated configuration (`f64`, like every model parameter) and a
//! measurement drawn from a generator the caller owns, so a run's measurements depend only on
//! its seed and stream. Draws are made in `f64`; an `f32` loop sees the same measurements,
//! rounded.

pub mod gyro;
pub mod star_tracker;

use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

pub use gyro::Gyro;
pub use star_tracker::StarTracker;

/// A star tracker and a gyro: the sensors a MEKF fuses.
///
/// # Examples
/// ```
/// use geosmc::sensors::{Gyro, Sensors, StarTracker};
/// let sensors = Sensors {
///     star_tracker: StarTracker::new(2e-5, 1e-4, [0.0, 0.0, 1.0], 0.1)?,
///     gyro: Gyro::new(1e-5, 1e-8, [1e-4, 0.0, 0.0])?,
/// };
/// assert_eq!(sensors.star_tracker.period(), 0.1);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sensors {
    /// The attitude sensor.
    pub star_tracker: StarTracker,
    /// The rate sensor.
    pub gyro: Gyro,
}

/// Three independent standard normal draws.
pub(crate) fn normal3(rng: &mut ChaCha8Rng) -> [f64; 3] {
    let mut draw = || -> f64 { StandardNormal.sample(rng) };
    [draw(), draw(), draw()]
}
