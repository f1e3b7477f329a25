//! Attitude estimation: the MEKF ([`mekf`]), Farrenkopf's steady state that checks it
//! ([`farrenkopf`]), and the loop's flight measurement stage ([`stage`]): a star tracker and
//! a gyro ([`sensors`](crate::sensors)) fused by a MEKF, whose estimate `(q̂, ω̂)` is what
//! the controller sees.

pub mod farrenkopf;
pub mod mekf;
pub mod stage;

pub use mekf::{Innovation, Mekf};
pub use stage::{EstimateSample, Flight};

use crate::error::{ParamError, Rule, sigma};

/// How the MEKF starts: its initial 1σ attitude and bias errors, `P₀ = diag(σ_ϑ² I, σ_b² I)`,
/// and the initial estimate's error. By default that error is drawn from `N(0, σ_ϑ² I)` for
/// each run (a filter consistent with its `P₀`); [`with_initial_error`](Self::with_initial_error)
/// fixes it. The initial bias estimate is zero, so its error is the gyro's bias.
///
/// # Examples
/// ```
/// use geosmc::estimation::MekfSettings;
/// let deg = core::f64::consts::PI / 180.0;
/// let s = MekfSettings::new(1.0 * deg, 0.1 * deg)?.with_initial_error([1.0 * deg, 0.0, 0.0])?;
/// assert_eq!(s.initial_error(), Some([1.0 * deg, 0.0, 0.0]));
/// assert_eq!(MekfSettings::new(-1.0, 0.0).unwrap_err().param, "attitude_sigma");
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MekfSettings {
    attitude_sigma: f64,
    bias_sigma: f64,
    initial_error: Option<[f64; 3]>,
}

impl MekfSettings {
    /// `P₀` from the 1σ attitude error `attitude_sigma` (rad) and bias error `bias_sigma`
    /// (rad/s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// let s = MekfSettings::new(1e-2, 1e-3)?;
    /// assert_eq!(MekfSettings::new(1e-2, -1.0).unwrap_err().param, "bias_sigma");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    ///
    /// # Errors
    /// Both finite and non-negative, with a finite square ([`sigma`]).
    pub fn new(attitude_sigma: f64, bias_sigma: f64) -> Result<Self, ParamError> {
        Ok(Self {
            attitude_sigma: sigma(attitude_sigma, "attitude_sigma")?,
            bias_sigma: sigma(bias_sigma, "bias_sigma")?,
            initial_error: None,
        })
    }

    /// The initial estimate's attitude error `δϑ₀` (rad, body frame: `q₀ = q̂₀ ⊗ exp(δϑ₀)`),
    /// the same for every run.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// let s = MekfSettings::new(1e-2, 1e-3)?;
    /// assert!(s.with_initial_error([0.0, f64::NAN, 0.0]).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    ///
    /// # Errors
    /// `initial_error`: finite.
    pub fn with_initial_error(mut self, error: [f64; 3]) -> Result<Self, ParamError> {
        if error.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new("initial_error", Rule::NotFinite));
        }
        self.initial_error = Some(error);
        Ok(self)
    }

    /// `σ_ϑ` of `P₀` (rad).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// let s = MekfSettings::new(1e-2, 1e-3)?;
    /// assert_eq!(s.attitude_sigma(), 1e-2);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn attitude_sigma(&self) -> f64 {
        self.attitude_sigma
    }

    /// `σ_b` of `P₀` (rad/s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// let s = MekfSettings::new(1e-2, 1e-3)?;
    /// assert_eq!(s.bias_sigma(), 1e-3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn bias_sigma(&self) -> f64 {
        self.bias_sigma
    }

    /// The fixed initial error, if any.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::MekfSettings;
    /// let s = MekfSettings::new(1e-2, 1e-3)?;
    /// assert_eq!(s.initial_error(), None);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn initial_error(&self) -> Option<[f64; 3]> {
        self.initial_error
    }
}
