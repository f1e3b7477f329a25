//! A star tracker: the body's attitude with a small rotation error, taken at its own rate
//! and delivered a fixed number of loop samples later, with outage windows (the Sun or the
//! Earth in the field of view).
//!
//! The measurement is `q_m = q ⊗ δq(δθ)`, `δq(δθ) = exp(δθ)` (body frame), with `δθ`
//! Gaussian: `σ_c` across the boresight `b̂` and `σ_b` about it (a star tracker measures the
//! roll about its boresight several times worse). Its covariance in the body frame is
//! `R = σ_c² I + (σ_b² − σ_c²) b̂ b̂ᵀ`; the draw `δθ = σ_c n + (σ_b − σ_c)(b̂·n) b̂`,
//! `n ~ N(0, I₃)`, has exactly that covariance (Markley & Crassidis 2014, ch. 6, the
//! attitude measurement model of the MEKF).

use nalgebra::{Matrix3, RealField, Vector3, Vector4, convert};
use rand_chacha::ChaCha8Rng;

use crate::error::{ParamError, Rule, positive, sigma};
use crate::s3::{exp, normalize, qmul};

use super::normal3;

/// The most outage windows a star tracker holds (fixed storage, no allocation).
///
/// # Examples
/// ```
/// use geosmc::sensors::star_tracker::{StarTracker, MAX_OUTAGES};
/// let mut st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 1.0], 0.1)?;
/// for i in 0..MAX_OUTAGES {
///     st = st.with_outage(i as f64, i as f64 + 0.5)?;
/// }
/// assert!(st.with_outage(10.0, 11.0).is_err());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub const MAX_OUTAGES: usize = 4;

/// A star tracker's error covariance in the body frame, in precision `T`:
/// `R = σ_c² I + (σ_b² − σ_c²) b̂ b̂ᵀ` for 1σ errors `cross_boresight` (σ_c) and
/// `about_boresight` (σ_b) and the boresight `boresight` (normalized here). What the C API
/// gives a flight loop, computed in its own precision.
///
/// # Errors
/// `cross_boresight`, `about_boresight`: finite, non-negative, with a finite square;
/// `boresight`: finite and nonzero.
///
/// # Examples
/// ```
/// use geosmc::sensors::star_tracker::covariance;
/// use nalgebra::Vector3;
/// let r = covariance(1.0f32, 3.0, &Vector3::new(0.0, 0.0, 2.0))?;
/// assert_eq!((r[(0, 0)], r[(2, 2)], r[(0, 2)]), (1.0, 9.0, 0.0));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub fn covariance<T: RealField + Copy>(
    cross_boresight: T,
    about_boresight: T,
    boresight: &Vector3<T>,
) -> Result<Matrix3<T>, ParamError> {
    let c = sigma(cross_boresight, "cross_boresight")?;
    let a = sigma(about_boresight, "about_boresight")?;
    if boresight.iter().any(|v| !v.is_finite()) {
        return Err(ParamError::new("boresight", Rule::NotFinite));
    }
    let n = boresight.norm();
    if !(n > T::zero() && n.is_finite()) {
        return Err(ParamError::new("boresight", Rule::ZeroVector));
    }
    let b = boresight / n;
    Ok(Matrix3::identity() * (c * c) + b * b.transpose() * (a * a - c * c))
}

/// A star tracker's noise, boresight, rate, latency and outages.
///
/// # Examples
/// ```
/// use geosmc::sensors::StarTracker;
/// // 5″ across the boresight, 40″ about it, 10 Hz, along +z; 2 loop samples late.
/// let arcsec = core::f64::consts::PI / 648_000.0;
/// let st = StarTracker::new(5.0 * arcsec, 40.0 * arcsec, [0.0, 0.0, 1.0], 0.1)?
///     .with_latency(2)
///     .with_outage(30.0, 90.0)?;
/// assert!(st.in_outage(60.0) && !st.in_outage(90.0));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarTracker {
    cross_boresight: f64,
    about_boresight: f64,
    boresight: [f64; 3],
    period: f64,
    latency: usize,
    outages: [(f64, f64); MAX_OUTAGES],
    outage_count: usize,
}

impl StarTracker {
    /// A star tracker with 1σ errors `cross_boresight` and `about_boresight` (rad), its
    /// boresight along `boresight` in the body (any nonzero vector; it is normalized), one
    /// measurement every `period` seconds, no latency and no outage.
    ///
    /// # Errors
    /// `cross_boresight`, `about_boresight`: finite and non-negative, with a finite square; `boresight`: finite and
    /// nonzero; `period`: finite and positive. The period must also be a whole number of the
    /// loop's steps, which the loop's options check.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// assert_eq!(StarTracker::new(-1.0, 0.0, [0.0, 0.0, 1.0], 0.1).unwrap_err().param, "cross_boresight");
    /// assert_eq!(StarTracker::new(0.0, 0.0, [0.0; 3], 0.1).unwrap_err().param, "boresight");
    /// ```
    pub fn new(
        cross_boresight: f64,
        about_boresight: f64,
        boresight: [f64; 3],
        period: f64,
    ) -> Result<Self, ParamError> {
        let cross_boresight = sigma(cross_boresight, "cross_boresight")?;
        let about_boresight = sigma(about_boresight, "about_boresight")?;
        if boresight.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new("boresight", Rule::NotFinite));
        }
        let n = libm::sqrt(boresight.iter().map(|v| v * v).sum::<f64>());
        if !(n > 0.0 && n.is_finite()) {
            return Err(ParamError::new("boresight", Rule::ZeroVector));
        }
        Ok(Self {
            cross_boresight,
            about_boresight,
            boresight: boresight.map(|v| v / n),
            period: positive(period, "period")?,
            latency: 0,
            outages: [(0.0, 0.0); MAX_OUTAGES],
            outage_count: 0,
        })
    }

    /// The same tracker delivering each measurement `samples` loop samples after it was
    /// taken (its exposure and processing). It may not exceed the period, which the loop's
    /// options check.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.latency(), 3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_latency(mut self, samples: usize) -> Self {
        self.latency = samples;
        self
    }

    /// The same tracker blind over `[start, end)` (s): measurements due then are not taken.
    ///
    /// # Errors
    /// `outage`: finite, `end > start`, at most [`MAX_OUTAGES`] windows.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 1e-4, [0.0, 0.0, 1.0], 0.1)?;
    /// assert_eq!(st.with_outage(5.0, 5.0).unwrap_err().param, "outage");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_outage(mut self, start: f64, end: f64) -> Result<Self, ParamError> {
        if !(start.is_finite() && end.is_finite()) {
            return Err(ParamError::new("outage", Rule::NotFinite));
        }
        if end <= start {
            return Err(ParamError::new("outage", Rule::EmptyWindow));
        }
        if self.outage_count == MAX_OUTAGES {
            return Err(ParamError::new(
                "outage",
                Rule::TooMany {
                    max: MAX_OUTAGES as u32,
                },
            ));
        }
        self.outages[self.outage_count] = (start, end);
        self.outage_count += 1;
        Ok(self)
    }

    /// The 1σ error across the boresight (rad).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.cross_boresight(), 1e-5);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn cross_boresight(&self) -> f64 {
        self.cross_boresight
    }

    /// The 1σ error about the boresight (rad).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.about_boresight(), 8e-5);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn about_boresight(&self) -> f64 {
        self.about_boresight
    }

    /// The unit boresight in the body frame.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.boresight(), [0.0, 0.0, 1.0]);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn boresight(&self) -> [f64; 3] {
        self.boresight
    }

    /// The time between measurements (s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.period(), 0.1);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The delay from a measurement's time to its arrival, in loop samples.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.latency(), 3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn latency(&self) -> usize {
        self.latency
    }

    /// The outage windows `[start, end)` (s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert_eq!(st.outages(), &[(1.0, 2.0)]);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn outages(&self) -> &[(f64, f64)] {
        &self.outages[..self.outage_count]
    }

    /// Whether a measurement due at `t` (s) falls in an outage.
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let st = StarTracker::new(1e-5, 8e-5, [0.0, 0.0, 2.0], 0.1)?.with_latency(3).with_outage(1.0, 2.0)?;
    /// assert!(st.in_outage(1.0) && st.in_outage(1.5) && !st.in_outage(2.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn in_outage(&self, t: f64) -> bool {
        self.outages().iter().any(|&(a, b)| a <= t && t < b)
    }

    /// The measurement error's covariance in the body frame,
    /// `R = σ_c² I + (σ_b² − σ_c²) b̂ b̂ᵀ` ([`covariance`], in `f64`, rounded to `T`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::sensors::StarTracker;
    /// let r = StarTracker::new(1.0, 3.0, [0.0, 0.0, 2.0], 0.1)?.covariance::<f64>();
    /// assert_eq!((r[(0, 0)], r[(1, 1)], r[(2, 2)], r[(0, 2)]), (1.0, 1.0, 9.0, 0.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn covariance<T: RealField + Copy>(&self) -> Matrix3<T> {
        let b = Vector3::from(self.boresight);
        // The values were checked when the tracker was built: the covariance exists.
        covariance(self.cross_boresight, self.about_boresight, &b)
            .unwrap_or_else(|_| Matrix3::zeros())
            .map(convert::<f64, T>)
    }

    /// One measurement of the true attitude `q`: `q ⊗ exp(δθ)`, `δθ ~ N(0, R)`.
    pub(crate) fn measure(&self, q: &Vector4<f64>, rng: &mut ChaCha8Rng) -> Vector4<f64> {
        let n = Vector3::from(normal3(rng));
        let b = Vector3::from(self.boresight);
        let error = n * self.cross_boresight
            + b * ((self.about_boresight - self.cross_boresight) * b.dot(&n));
        let q_m = qmul(q, &exp(&error));
        // A product of unit quaternions is a unit quaternion to rounding; renormalize.
        normalize(&q_m).unwrap_or(*q)
    }
}
