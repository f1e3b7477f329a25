//! The sign `h ∈ {+1, −1}` a law applies to the attitude error `q_e`, and the rules that
//! choose it.
//!
//! `q_e` and `−q_e` are the same attitude. A law that always drives `q_e` to `+1̄` turns the
//! long way round from `q0,e < 0` (unwinding). Remark 1 of the paper (as corrected in `docs/decisions.md`)
//! applies the law to `h q_e` instead; hysteretic switching (Mayhew, Sanfelice & Teel,
//! "Quaternion-based hybrid control for robust global attitude tracking", IEEE TAC 56(11),
//! 2011) flips `h` only past a margin δ, so that measurement noise near `q0,e = 0` cannot make
//! it chatter. Every law that switches holds `h` as a state field and
//! applies this one rule ([`next`]).

use nalgebra::{RealField, SimdRealField};

use super::params::Choice;
use crate::error::{ParamError, Rule};

/// Which of the two antipodal quaternions `±1̄` (the same attitude) a law drives `q_e` to.
///
/// # Examples
/// ```
/// use geosmc::SignMode;
/// assert_eq!(SignMode::from_name("hysteresis"), Ok(SignMode::Hysteresis));
/// assert_eq!(SignMode::Memoryless.name(), "memoryless");
/// assert!(SignMode::from_name("auto").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignMode {
    /// `h = +1` always: the law as printed (the GSMC's eq:CtrlS1).
    None,
    /// Remark 1, corrected: `h = sign(q0,e)` at every sample (`+1` at `q0,e = 0`).
    Memoryless,
    /// Hysteretic switching: `h` starts at `+1` and flips only when `h q0,e < −δ`.
    Hysteresis,
}

impl SignMode {
    /// The names of the modes, in the API's spelling.
    ///
    /// # Examples
    /// ```
    /// use geosmc::SignMode;
    /// for name in SignMode::NAMES {
    ///     assert_eq!(SignMode::from_name(name).unwrap().name(), *name);
    /// }
    /// ```
    pub const NAMES: &'static [&'static str] = &["none", "memoryless", "hysteresis"];

    /// The mode's name in the API.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::SignMode::None.name(), "none");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Memoryless => "memoryless",
            Self::Hysteresis => "hysteresis",
        }
    }

    /// The mode of a name.
    ///
    /// # Errors
    /// `sign_mode` must be one of [`SignMode::NAMES`] (exactly; no case folding).
    ///
    /// # Examples
    /// ```
    /// use geosmc::SignMode;
    /// assert_eq!(SignMode::from_name("none"), Ok(SignMode::None));
    /// assert_eq!(SignMode::from_name("None").unwrap_err().param, "sign_mode");
    /// ```
    pub fn from_name(name: &str) -> Result<Self, ParamError> {
        match name {
            "none" => Ok(Self::None),
            "memoryless" => Ok(Self::Memoryless),
            "hysteresis" => Ok(Self::Hysteresis),
            _ => Err(ParamError::new("sign_mode", Rule::NotOneOf(Self::NAMES))),
        }
    }
}

impl Choice for SignMode {
    const NAMES: &'static [&'static str] = Self::NAMES;

    fn name(self) -> &'static str {
        SignMode::name(self)
    }

    fn from_name(name: &str) -> Option<Self> {
        SignMode::from_name(name).ok()
    }
}

choice_field!(SignMode);

/// The sign the rule `mode` gives for the measured `q0,e` from the current `h`: `+1` for
/// [`SignMode::None`], `sign(q0,e)` (`+1` at 0) for [`SignMode::Memoryless`], and for
/// [`SignMode::Hysteresis`] `−h` if `h q0,e < −δ`, else `h`.
///
/// # Examples
/// ```
/// use geosmc::{controllers::sign::next, SignMode};
/// assert_eq!((next(SignMode::Memoryless, 0.1, 1.0, -0.01), next(SignMode::Memoryless, 0.1, 1.0, 0.0)), (-1.0, 1.0));
/// assert_eq!(next(SignMode::Hysteresis, 0.1, 1.0, -0.05), 1.0); // inside the margin: keep +1
/// assert_eq!(next(SignMode::Hysteresis, 0.1, 1.0, -0.2), -1.0); // past it: flip
/// assert_eq!(next(SignMode::Hysteresis, 0.1, -1.0, 0.05), -1.0); // h q0,e = −0.05 > −δ: keep −1
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn next<T: SimdRealField + Copy>(mode: SignMode, delta: T, h: T, q0e: T) -> T {
    match mode {
        SignMode::None => T::one(),
        SignMode::Memoryless => (-T::one()).select(q0e.simd_lt(T::zero()), T::one()),
        SignMode::Hysteresis => {
            let flip = (h * q0e).simd_lt(-delta);
            (-h).select(flip, h)
        }
    }
}

/// `h` if it is a sign the rule `mode` can give: `+1`, or `−1` in a mode that switches.
///
/// # Errors
/// [`Rule::NotASign`], naming `name`.
///
/// # Examples
/// ```
/// use geosmc::{controllers::sign::check_h, SignMode};
/// assert_eq!(check_h(SignMode::Hysteresis, -1.0, "h"), Ok(-1.0));
/// assert!(check_h(SignMode::None, -1.0, "h").is_err()); // the paper's law never flips
/// assert!(check_h(SignMode::Memoryless, 0.5, "h").is_err());
/// ```
pub fn check_h<T: RealField + Copy>(
    mode: SignMode,
    h: T,
    name: &'static str,
) -> Result<T, ParamError> {
    if h == T::one() || (h == -T::one() && mode != SignMode::None) {
        Ok(h)
    } else {
        Err(ParamError::new(name, Rule::NotASign).got(h.to_subset().unwrap_or(f64::NAN)))
    }
}
