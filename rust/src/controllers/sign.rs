//! The sign `h ∈ {+1, −1}` a law applies to the attitude error `q_e`, and the rules that
//! choose it.
//!
//! `q_e` and `−q_e` are the same attitude. A law that always drives `q_e` to `+1̄` turns the
//! long way round from `q0,e < 0` (unwinding). Remark 1 of the paper (as corrected in NOTES)
//! applies the law to `h q_e` instead; hysteretic switching (Mayhew, Sanfelice & Teel,
//! "Quaternion-based hybrid control for robust global attitude tracking", IEEE TAC 56(11),
//! 2011) flips `h` only past a margin δ, so that measurement noise near `q0,e = 0` cannot make
//! it chatter. Every law that switches uses this one rule and state.

use nalgebra::{RealField, SimdRealField, convert};

use super::Value;

use crate::error::{ParamError, Rule, in_open_unit_interval};
use crate::lanes::gather;
use crate::precision::{Cast, round};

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

/// The sign state of a law: the rule, its hysteresis width `δ ∈ (0, 1)` (validated in every
/// mode, used by [`SignMode::Hysteresis`]), and the current `h`.
///
/// # Examples
/// ```
/// use geosmc::controllers::sign::Sign;
/// use geosmc::SignMode;
/// let mut sign = Sign::new(SignMode::Hysteresis, 0.1)?;
/// assert_eq!(sign.update(-0.05), 1.0); // inside the margin: keep +1
/// assert_eq!(sign.update(-0.2), -1.0); // past it: flip
/// assert_eq!(sign.update(0.05), -1.0); // h q0,e = −0.05 > −δ: keep −1
/// sign.reset();
/// assert_eq!(sign.h(), 1.0);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sign<T: SimdRealField + Copy> {
    mode: SignMode,
    delta: T,
    h: T,
}

impl<T: RealField + Copy> Sign<T> {
    /// The rule `mode` with the hysteresis width `delta`, starting at `h = +1`.
    ///
    /// # Errors
    /// `hysteresis` (δ) must lie in (0, 1), whatever the mode.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// assert!(Sign::new(SignMode::None, 0.1).is_ok());
    /// assert_eq!(Sign::new(SignMode::None, 1.0).unwrap_err().param, "hysteresis");
    /// ```
    pub fn new(mode: SignMode, delta: T) -> Result<Self, ParamError> {
        Ok(Self {
            mode,
            delta: in_open_unit_interval(delta, "hysteresis")?,
            h: T::one(),
        })
    }
}

/// The rule at any width: at `L` lanes, lane `i` is the sign state of run `i` (one mode for
/// all lanes, δ and `h` per lane), and the branches are lane masks.
impl<T: SimdRealField + Copy> Sign<T> {
    /// `h = +1` forever with δ = 0.1: the law as printed.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// assert_eq!(Sign::<f64>::paper().mode(), SignMode::None);
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        Self {
            mode: SignMode::None,
            delta: convert(0.1),
            h: T::one(),
        }
    }

    /// The same δ and `h` with another rule.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// let s = Sign::<f64>::paper().with_mode(SignMode::Hysteresis);
    /// assert_eq!((s.mode(), s.delta()), (SignMode::Hysteresis, 0.1));
    /// ```
    #[must_use]
    pub fn with_mode(self, mode: SignMode) -> Self {
        Self { mode, ..self }
    }

    /// The rule.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// assert_eq!(Sign::new(SignMode::Memoryless, 0.1)?.mode(), SignMode::Memoryless);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn mode(&self) -> SignMode {
        self.mode
    }

    /// The hysteresis width δ.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// assert_eq!(Sign::new(SignMode::Hysteresis, 0.3)?.delta(), 0.3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn delta(&self) -> T {
        self.delta
    }

    /// The current sign `h`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::sign::Sign;
    /// assert_eq!(Sign::<f64>::paper().h(), 1.0);
    /// ```
    #[must_use]
    pub fn h(&self) -> T {
        self.h
    }

    /// The sign the rule gives for the measured `q0,e`, from the current `h` (no update).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// let sign = Sign::new(SignMode::Memoryless, 0.1)?;
    /// assert_eq!((sign.next(-0.01), sign.next(0.0)), (-1.0, 1.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn next(&self, q0e: T) -> T {
        match self.mode {
            SignMode::None => T::one(),
            SignMode::Memoryless => (-T::one()).select(q0e.simd_lt(T::zero()), T::one()),
            SignMode::Hysteresis => {
                let flip = (self.h * q0e).simd_lt(-self.delta);
                (-self.h).select(flip, self.h)
            }
        }
    }

    /// Applies the rule to the measured `q0,e` and returns the new `h`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// let mut sign = Sign::new(SignMode::Memoryless, 0.1)?;
    /// assert_eq!(sign.update(-0.5), -1.0);
    /// assert_eq!(sign.h(), -1.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn update(&mut self, q0e: T) -> T {
        self.h = self.next(q0e);
        self.h
    }

    /// Back to `h = +1`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// let mut sign = Sign::new(SignMode::Memoryless, 0.1)?;
    /// sign.update(-0.5);
    /// sign.reset();
    /// assert_eq!(sign.h(), 1.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn reset(&mut self) {
        self.h = T::one();
    }

    /// `L` sign states side by side, lane `i` holding `lanes[i]`. `None` unless there is one
    /// state per lane and all share one mode.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// use nalgebra::SimdValue;
    /// use simba::simd::AutoF64x2;
    /// let (a, b) = (Sign::new(SignMode::Hysteresis, 0.1)?, Sign::new(SignMode::Hysteresis, 0.3)?);
    /// assert_eq!(Sign::<AutoF64x2>::from_lanes(&[a, b]).unwrap().delta().extract(1), 0.3);
    /// assert!(Sign::<AutoF64x2>::from_lanes(&[a, Sign::paper()]).is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[Sign<T::Element>]) -> Option<Self>
    where
        T::Element: RealField + Copy,
    {
        let mode = lanes.first()?.mode;
        if lanes.len() != T::LANES || lanes.iter().any(|s| s.mode != mode) {
            return None;
        }
        Some(Self {
            mode,
            delta: gather(|i| lanes[i].delta),
            h: gather(|i| lanes[i].h),
        })
    }
}

impl<T: RealField + Copy> Sign<T> {
    /// Restores a saved `h` (e.g. after unpickling).
    ///
    /// # Errors
    /// `h` must be exactly `+1` or `−1`; under [`SignMode::None`] only `+1`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode};
    /// let mut sign = Sign::new(SignMode::Hysteresis, 0.1)?;
    /// sign.set_h(-1.0)?;
    /// assert_eq!(sign.h(), -1.0);
    /// assert!(sign.set_h(0.5).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn set_h(&mut self, h: T) -> Result<(), ParamError> {
        let allowed = h == T::one() || (h == -T::one() && self.mode != SignMode::None);
        if !allowed {
            let value = h.to_subset().unwrap_or(f64::NAN);
            return Err(ParamError::new("h", Rule::NotASign).got(value));
        }
        self.h = h;
        Ok(())
    }

    /// The state of a law that switches: `h` (for [`ControlLaw::visit_state`](super::ControlLaw::visit_state)).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, Value};
    /// let mut state = Vec::new();
    /// Sign::<f64>::paper().visit_state(&mut |n, v| state.push((n, v)));
    /// assert_eq!(state, [("h", Value::Scalar(1.0))]);
    /// ```
    pub fn visit_state(&self, visit: &mut dyn FnMut(&'static str, Value<T>)) {
        visit("h", Value::Scalar(self.h));
    }

    /// Restores `h` (for [`ControlLaw::set_state`](super::ControlLaw::set_state)).
    ///
    /// # Errors
    /// An unknown name, a value that is not a scalar, or an `h` [`Sign::set_h`] refuses.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::sign::Sign, SignMode, Value};
    /// let mut s = Sign::new(SignMode::Memoryless, 0.1)?;
    /// s.set_state("h", Value::Scalar(-1.0))?;
    /// assert_eq!(s.h(), -1.0);
    /// assert!(s.set_state("x", Value::Scalar(1.0)).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn set_state(&mut self, name: &str, value: Value<T>) -> Result<(), ParamError> {
        match (name, value) {
            ("h", Value::Scalar(h)) => self.set_h(h),
            ("h", _) => Err(ParamError::new("h", Rule::WrongKind)),
            _ => Err(ParamError::new("state", Rule::Unknown)),
        }
    }
}

impl<T: RealField + Copy> Cast for Sign<T> {
    type In<U: RealField + Copy> = Sign<U>;

    fn cast<U: RealField + Copy>(&self) -> Sign<U> {
        Sign {
            mode: self.mode,
            delta: round(self.delta),
            h: round(self.h),
        }
    }
}
