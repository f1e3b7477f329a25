//! The one error type of the core: a named parameter that breaks a rule of the paper.
//!
//! The core never panics. Every constructor that takes a model parameter, a gain or a
//! run option checks it once and returns `Result<_, ParamError>`. The error names the
//! parameter with the spelling of the public API (`"lam"`, `"k_r"`, `"dt"`, …), so the Python
//! layer turns it into `ValueError("<param>: <rule>")` without checking anything again.
//!
//! The small checkers at the end ([`finite`], [`positive`], …) are the only place where a
//! scalar rule is written; the constructors and the bindings call them.

use core::fmt;

use nalgebra::RealField;

/// The rule a parameter broke.
///
/// # Examples
/// ```
/// use geosmc::error::Rule;
/// assert_eq!(Rule::NotInOpenUnitInterval.to_string(), "must lie in (0, 1)");
/// assert_eq!(Rule::NotOneOf(&["a", "b"]).to_string(), "must be one of 'a', 'b'");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// A value is NaN or infinite.
    NotFinite,
    /// A quaternion is zero, so it has no direction on S³.
    ZeroQuaternion,
    /// A matrix that must be symmetric is not (beyond round-off).
    NotSymmetric,
    /// A matrix that must be positive definite is not.
    NotPositiveDefinite,
    /// `m0` is outside `[λmin(M), λmax(M)]` (lem2); the bounds of the model at hand.
    M0OutOfRange {
        /// `λmin(M)`.
        lo: f64,
        /// `λmax(M)`.
        hi: f64,
    },
    /// A scalar that must be positive (λ, dt, a torque limit, …) is not.
    NotPositive,
    /// A scalar that must be non-negative (a noise amplitude, a radius, …) is negative.
    Negative,
    /// A scalar that must lie in the open interval (0, 1) (the hysteresis width δ) does not.
    NotInOpenUnitInterval,
    /// A scalar that must lie in [0, 1) (a relative spread) does not.
    NotInUnitInterval,
    /// A sign that must be +1 or −1 is not.
    NotASign,
    /// A count that must be at least 1 (`record_every`) is 0.
    Zero,
    /// A run would take more steps than can be counted (`t_final / dt` beyond 10¹⁵).
    TooManySteps,
    /// A name that is not one of the controller's parameters or state variables.
    Unknown,
    /// A value of the wrong kind (a matrix where a scalar is expected, …).
    WrongKind,
    /// A name that must be one of a fixed set of choices is not.
    NotOneOf(&'static [&'static str]),
    /// A parameter given without the one it refines (`integral_limit` without `Ki`).
    OnlyWith(&'static str),
    /// A matrix that must be a rotation (orthogonal, det +1) is not.
    NotARotation,
    /// An inertia whose principal moments no rigid body has: the largest exceeds the sum of
    /// the other two (beyond `√ε` relative).
    NotARigidBody {
        /// The principal moments, ascending.
        moments: [f64; 3],
    },
    /// A positive-definite matrix so small that its inverse overflows.
    InverseOverflows,
    /// Per-lane arguments of a batch that do not hold one entry per lane.
    NotOnePerLane {
        /// The batch's number of lanes.
        lanes: usize,
    },
    /// A duration that is not a whole number of steps `dt` (beyond 1e-9 relative).
    NotAMultipleOfDt {
        /// The step.
        dt: f64,
    },
    /// A value that loses its meaning in a lower precision (the `f32` study): a nonzero
    /// value whose every entry rounds to 0, or a finite one (or what the core derives from
    /// it, such as an inertia's inverse) that rounds to ∞.
    Rounds {
        /// `"0"` or `"∞"`.
        to: &'static str,
        /// The precision's numpy name, `"float32"`.
        precision: &'static str,
    },
    /// A vector that must give a direction (a wheel's spin axis) is zero.
    ZeroVector,
    /// More entries than fixed storage holds (a body carries at most `max` wheels).
    TooMany {
        /// The most there may be.
        max: u32,
    },
    /// Wheels whose spin inertia the body's inertia cannot hold: `M − Σ J_s ĝ ĝᵀ` is not
    /// positive definite (a wheel's spin inertia is part of `M`).
    ExceedsBody,
    /// An index that must name one of the wheels does not.
    NoSuchWheel {
        /// The number of wheels.
        count: u32,
    },
    /// A sensor latency (in samples) longer than the sensor's period (in samples): a second
    /// measurement would be taken before the first arrives.
    LongerThanPeriod {
        /// The period, in samples of the loop.
        period: usize,
    },
    /// A time window whose end is not after its start.
    EmptyWindow,
    /// A standard deviation so large that its square, the variance, overflows.
    SquareOverflows,
}

/// A number in a message, short at any magnitude: as `Display` writes it (to `digits`
/// decimals when not `usize::MAX`) between 1e-5 and 1e16, else in exponent form
/// (`1e308`, not its 309 digits), so that a message stays one readable line.
struct Short(f64, usize);

impl fmt::Display for Short {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Self(v, digits) = *self;
        let plain = v == 0.0 || !v.is_finite() || (1e-5..1e16).contains(&v.abs());
        match (plain, digits == usize::MAX) {
            (true, true) => write!(f, "{v}"),
            (true, false) => write!(f, "{v:.digits$}"),
            (false, true) => write!(f, "{v:e}"),
            (false, false) => write!(f, "{v:.digits$e}"),
        }
    }
}

impl fmt::Display for Rule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => f.write_str("must be finite (no NaN or infinity)"),
            Self::ZeroQuaternion => f.write_str("must be a nonzero quaternion"),
            Self::NotSymmetric => f.write_str("must be symmetric"),
            Self::NotPositiveDefinite => f.write_str("must be positive definite"),
            Self::M0OutOfRange { lo, hi } => write!(
                f,
                "must lie in [lambda_min(M), lambda_max(M)] = [{}, {}] (lem2)",
                Short(*lo, 6),
                Short(*hi, 6)
            ),
            Self::NotPositive => f.write_str("must be positive"),
            Self::Negative => f.write_str("must be non-negative"),
            Self::NotInOpenUnitInterval => f.write_str("must lie in (0, 1)"),
            Self::NotInUnitInterval => f.write_str("must lie in [0, 1)"),
            Self::NotASign => f.write_str("must be +1 or -1"),
            Self::Zero => f.write_str("must be >= 1"),
            Self::TooManySteps => f.write_str("gives too many steps (t_final / dt above 1e15)"),
            Self::Unknown => f.write_str("is not known to this controller"),
            Self::WrongKind => f.write_str("has the wrong kind (scalar, vector or matrix)"),
            Self::NotARotation => {
                f.write_str("must be a rotation matrix (orthogonal, det +1, to 1e-9)")
            }
            Self::NotARigidBody { moments: [a, b, c] } => write!(
                f,
                "must be a rigid body's inertia: its principal moments {a:.6e}, {b:.6e}, \
                 {c:.6e} break the triangle inequality (the largest must not exceed the sum \
                 of the other two)"
            ),
            Self::InverseOverflows => f.write_str("is too small: its inverse overflows float64"),
            Self::NotOnePerLane { lanes } => {
                write!(f, "must hold one entry per lane ({lanes} lanes)")
            }
            Self::NotAMultipleOfDt { dt } => write!(
                f,
                "must be a whole number of steps of dt = {} (to 1e-9 relative): round it, \
                 or choose dt that divides it",
                Short(*dt, usize::MAX)
            ),
            Self::OnlyWith(other) => write!(f, "applies only with {other}"),
            Self::Rounds { to, precision } => write!(f, "rounds to {to} in {precision}"),
            Self::ZeroVector => f.write_str("must be a nonzero vector"),
            Self::TooMany { max } => write!(f, "must hold at most {max} entries"),
            Self::ExceedsBody => f.write_str(
                "is more than the body's inertia holds (M - sum J_s g g^T must be positive definite)",
            ),
            Self::NoSuchWheel { count } => {
                write!(f, "must name a wheel: an index from 0 to {}", count.saturating_sub(1))
            }
            Self::LongerThanPeriod { period } => {
                write!(f, "must not exceed the sensor's period ({period} samples)")
            }
            Self::EmptyWindow => f.write_str("must end after it starts"),
            Self::SquareOverflows => f.write_str("is so large that its square overflows"),
            Self::NotOneOf(choices) => {
                f.write_str("must be one of ")?;
                for (i, c) in choices.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    write!(f, "'{c}'")?;
                }
                Ok(())
            }
        }
    }
}

/// A parameter that breaks a rule: its public name, the rule, and the offending scalar
/// when there is one.
///
/// `Display` gives `"<param>: <rule>"`, with `", got <value>"` for a scalar (in exponent
/// form beyond 1e16 or below 1e-5, so that an extreme value stays short).
///
/// # Examples
/// ```
/// use geosmc::error::{positive, ParamError, Rule};
/// let e = positive(-0.5_f64, "lam").unwrap_err();
/// assert_eq!(e, ParamError::new("lam", Rule::NotPositive).got(-0.5));
/// assert_eq!(e.to_string(), "lam: must be positive, got -0.5");
/// let far = ParamError::new("m0", Rule::M0OutOfRange { lo: 3.6e300, hi: 9.4e300 }).got(1e308);
/// assert_eq!(far.to_string(), "m0: must lie in [lambda_min(M), lambda_max(M)] = [3.600000e300, 9.400000e300] (lem2), got 1e308");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name in the public API (`"lam"`, `"k_r"`, `"inertia"`, …).
    pub param: &'static str,
    /// The rule it broke.
    pub rule: Rule,
    /// The scalar value that broke it, if the parameter is a scalar.
    pub value: Option<f64>,
}

impl ParamError {
    /// The error of `param` breaking `rule`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::error::{ParamError, Rule};
    /// let e = ParamError::new("k_r", Rule::NotSymmetric);
    /// assert_eq!(e.to_string(), "k_r: must be symmetric");
    /// ```
    #[must_use]
    pub const fn new(param: &'static str, rule: Rule) -> Self {
        Self {
            param,
            rule,
            value: None,
        }
    }

    /// The same error with the offending scalar attached.
    ///
    /// # Examples
    /// ```
    /// use geosmc::error::{ParamError, Rule};
    /// let e = ParamError::new("dt", Rule::NotPositive).got(0.0);
    /// assert_eq!(e.value, Some(0.0));
    /// ```
    #[must_use]
    pub const fn got(mut self, value: f64) -> Self {
        self.value = Some(value);
        self
    }

    /// The same error for another parameter: one core check can serve two arguments of the
    /// API (the plant's `inertia` and the controller's `inertia_model` are both an
    /// [`Inertia`](crate::Inertia)). This only renames; it checks nothing.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// let e = Inertia::new(nalgebra::Matrix3::<f64>::zeros()).unwrap_err();
    /// assert_eq!(e.param, "inertia");
    /// assert_eq!(e.named("inertia_model").param, "inertia_model");
    /// ```
    #[must_use]
    pub const fn named(mut self, param: &'static str) -> Self {
        self.param = param;
        self
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.param, self.rule)?;
        if let Some(v) = self.value {
            write!(f, ", got {}", Short(v, usize::MAX))?;
        }
        Ok(())
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ParamError {}

/// `x` as `f64` for an error message (`NaN` if it has no `f64` value).
fn as_f64<T: RealField + Copy>(x: T) -> f64 {
    x.to_subset().unwrap_or(f64::NAN)
}

/// `x` if it is finite.
///
/// # Errors
/// [`Rule::NotFinite`] for NaN or ±∞.
///
/// # Examples
/// ```
/// use geosmc::error::finite;
/// assert_eq!(finite(2.0_f64, "x"), Ok(2.0));
/// assert!(finite(f64::NAN, "x").is_err());
/// ```
pub fn finite<T: RealField + Copy>(x: T, param: &'static str) -> Result<T, ParamError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ParamError::new(param, Rule::NotFinite).got(as_f64(x)))
    }
}

/// `x` if it is finite and `> 0`.
///
/// # Errors
/// [`Rule::NotFinite`] or [`Rule::NotPositive`].
///
/// # Examples
/// ```
/// use geosmc::error::positive;
/// assert_eq!(positive(1e-3_f64, "dt"), Ok(1e-3));
/// assert!(positive(0.0_f64, "dt").is_err());
/// ```
pub fn positive<T: RealField + Copy>(x: T, param: &'static str) -> Result<T, ParamError> {
    if finite(x, param)? > T::zero() {
        Ok(x)
    } else {
        Err(ParamError::new(param, Rule::NotPositive).got(as_f64(x)))
    }
}

/// `x` if it is finite and `≥ 0`.
///
/// # Errors
/// [`Rule::NotFinite`] or [`Rule::Negative`].
///
/// # Examples
/// ```
/// use geosmc::error::non_negative;
/// assert_eq!(non_negative(0.0_f64, "omega0_max"), Ok(0.0));
/// assert!(non_negative(-1.0_f64, "omega0_max").is_err());
/// ```
pub fn non_negative<T: RealField + Copy>(x: T, param: &'static str) -> Result<T, ParamError> {
    if finite(x, param)? >= T::zero() {
        Ok(x)
    } else {
        Err(ParamError::new(param, Rule::Negative).got(as_f64(x)))
    }
}

/// `x` if it lies in the open interval (0, 1).
///
/// # Errors
/// [`Rule::NotFinite`] or [`Rule::NotInOpenUnitInterval`].
///
/// # Examples
/// ```
/// use geosmc::error::in_open_unit_interval;
/// assert!(in_open_unit_interval(0.1_f64, "hysteresis").is_ok());
/// assert!(in_open_unit_interval(1.0_f64, "hysteresis").is_err());
/// ```
pub fn in_open_unit_interval<T: RealField + Copy>(
    x: T,
    param: &'static str,
) -> Result<T, ParamError> {
    if finite(x, param)? > T::zero() && x < T::one() {
        Ok(x)
    } else {
        Err(ParamError::new(param, Rule::NotInOpenUnitInterval).got(as_f64(x)))
    }
}

/// `x` if it lies in [0, 1).
///
/// # Errors
/// [`Rule::NotFinite`] or [`Rule::NotInUnitInterval`].
///
/// # Examples
/// ```
/// use geosmc::error::in_unit_interval;
/// assert!(in_unit_interval(0.0_f64, "inertia_spread").is_ok());
/// assert!(in_unit_interval(1.5_f64, "inertia_spread").is_err());
/// ```
pub fn in_unit_interval<T: RealField + Copy>(x: T, param: &'static str) -> Result<T, ParamError> {
    if finite(x, param)? >= T::zero() && x < T::one() {
        Ok(x)
    } else {
        Err(ParamError::new(param, Rule::NotInUnitInterval).got(as_f64(x)))
    }
}

/// `v` if every entry is finite.
///
/// # Errors
/// [`Rule::NotFinite`].
///
/// # Examples
/// ```
/// use geosmc::error::finite_all;
/// use nalgebra::Vector3;
/// assert!(finite_all(&Vector3::new(0.0, 0.0, 0.1), "omega_d").is_ok());
/// assert!(finite_all(&Vector3::new(0.0, f64::INFINITY, 0.0), "omega_d").is_err());
/// ```
pub fn finite_all<T: RealField + Copy, const R: usize, const C: usize>(
    v: &nalgebra::SMatrix<T, R, C>,
    param: &'static str,
) -> Result<nalgebra::SMatrix<T, R, C>, ParamError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(*v)
    } else {
        Err(ParamError::new(param, Rule::NotFinite))
    }
}

/// `σ` if it is a standard deviation the filter can hold: finite, non-negative, and its
/// square (the variance in `P`) finite in `T`.
///
/// # Errors
/// [`Rule::NotFinite`], [`Rule::Negative`] or [`Rule::SquareOverflows`].
///
/// # Examples
/// ```
/// use geosmc::error::sigma;
/// assert_eq!(sigma(1e-3_f64, "attitude_sigma"), Ok(1e-3));
/// assert_eq!(sigma(1e200_f64, "bias_sigma").unwrap_err().to_string(), "bias_sigma: is so large that its square overflows, got 1e200");
/// assert!(sigma(1e20_f32, "bias_sigma").is_err());
/// ```
pub fn sigma<T: RealField + Copy>(x: T, name: &'static str) -> Result<T, ParamError> {
    let x = non_negative(x, name)?;
    if (x * x).is_finite() {
        Ok(x)
    } else {
        Err(ParamError::new(name, Rule::SquareOverflows).got(x.to_subset().unwrap_or(f64::NAN)))
    }
}
