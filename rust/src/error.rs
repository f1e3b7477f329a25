//! The one error type of the core: a parameter that breaks a rule of the paper.
//!
//! The core never panics; constructors that take model parameters return
//! `Result<_, ParamError>`, and the Python layer turns each variant into a `ValueError`
//! that names the argument.

use core::fmt;

/// Why a parameter was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamError {
    /// A value is NaN or infinite.
    NotFinite,
    /// A quaternion is zero, so it has no direction on S³.
    ZeroQuaternion,
    /// A matrix that must be symmetric is not (beyond round-off).
    NotSymmetric,
    /// A matrix that must be positive definite is not.
    NotPositiveDefinite,
    /// `m0` is outside `[λmin(M), λmax(M)]` (lem2).
    M0OutOfRange,
    /// A scalar that must be positive (λ, dt, δ, …) is not.
    NotPositive,
    /// A scalar that must lie in the open interval (0, 1) (the hysteresis width δ) does not.
    NotInUnitInterval,
    /// A scalar that must be non-negative (noise amplitude, torque limit, …) is negative.
    Negative,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::NotFinite => "must be finite (no NaN or infinity)",
            Self::ZeroQuaternion => "must be a nonzero quaternion",
            Self::NotSymmetric => "must be symmetric",
            Self::NotPositiveDefinite => "must be positive definite",
            Self::M0OutOfRange => "must lie in [lambda_min(M), lambda_max(M)] (lem2)",
            Self::NotPositive => "must be positive",
            Self::NotInUnitInterval => "must lie in (0, 1)",
            Self::Negative => "must be non-negative",
        })
    }
}
