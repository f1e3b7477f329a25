//! The core's values in another floating-point precision: the batch engine's `f32` Monte
//! Carlo is the `f64` study with every real number rounded to the nearest `f32`.
//!
//! Rounding is monotone, so the orderings the constructors check survive it: a model's
//! `λmin ≤ m0 ≤ λmax` and `λmin ≤ λmax` hold after rounding if they held before. What is
//! derived from the values (an inverse, an eigenvalue) is rounded too, not recomputed, so a
//! cast value is the nearest representable version of the original, not a rebuild of it.

use nalgebra::{RealField, SMatrix};

use crate::error::{ParamError, Rule};

/// A value whose real numbers can be given in another precision `U`.
///
/// # Examples
/// ```
/// use geosmc::precision::Cast;
/// use geosmc::{AnyController, Inertia};
/// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity() * 6.0)?;
/// let c: AnyController<f32> = AnyController::table1("gsmc", m).unwrap().cast::<f32>();
/// assert_eq!(c.inertia().lambda_min(), 6.0f32);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait Cast {
    /// The same kind of value in precision `U`.
    type In<U: RealField + Copy>;

    /// Every real number rounded to the nearest `U` (through `f64`, which holds every `f32`
    /// exactly); counts, seeds and modes are kept.
    fn cast<U: RealField + Copy>(&self) -> Self::In<U>;

    /// Refuses, naming the parameter, a value that would lose its meaning in `U` ([`kept`]:
    /// a nonzero value rounded to 0, a finite one to ∞); call it before [`Cast::cast`]. The
    /// default has nothing to check.
    ///
    /// # Errors
    /// [`Rule::Rounds`], naming the first such parameter.
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        Ok(())
    }
}

/// A vector or matrix, each entry rounded.
impl<T: RealField + Copy, const R: usize, const C: usize> Cast for SMatrix<T, R, C> {
    type In<U: RealField + Copy> = SMatrix<U, R, C>;

    fn cast<U: RealField + Copy>(&self) -> SMatrix<U, R, C> {
        self.map(round)
    }
}

/// Refuses the parameter `name`, whose entries are `values`, if it loses its meaning when
/// rounded to `U`: a finite entry that rounds to ∞, or a nonzero value whose every entry
/// rounds to 0 (a gain, a step or a limit that would silently be 0). An entry of a nonzero
/// vector may round to 0 (it is 0 next to the others, in `U`).
///
/// # Errors
/// [`Rule::Rounds`] with the precision's numpy name (`"float32"`).
///
/// # Examples
/// ```
/// use geosmc::precision::kept;
/// assert!(kept::<f64, f32>("lam", &[1e-30]).is_ok());
/// assert_eq!(kept::<f64, f32>("lam", &[1e-46]).unwrap_err().to_string(), "lam: rounds to 0 in float32");
/// assert_eq!(kept::<f64, f32>("inertia", &[1e39, 0.0]).unwrap_err().to_string(), "inertia: rounds to ∞ in float32");
/// assert!(kept::<f64, f32>("omega0", &[1.0, 1e-46, 0.0]).is_ok());
/// ```
pub fn kept<T: RealField + Copy, U: RealField + Copy>(
    name: &'static str,
    values: &[T],
) -> Result<(), ParamError> {
    let precision = if core::mem::size_of::<U>() <= 4 {
        "float32"
    } else {
        "float64"
    };
    let rounds = |to| Err(ParamError::new(name, Rule::Rounds { to, precision }));
    let (mut nonzero, mut rounded_nonzero) = (false, false);
    for &x in values {
        let r: U = round(x);
        if x.is_finite() && !r.is_finite() {
            return rounds("∞");
        }
        nonzero |= x != T::zero();
        rounded_nonzero |= r != U::zero();
    }
    if nonzero && !rounded_nonzero {
        return rounds("0");
    }
    Ok(())
}

/// `x` rounded to the nearest `U` (through `f64`: exact from `f32`, round-to-nearest from
/// `f64` to `f32`).
///
/// # Examples
/// ```
/// use geosmc::precision::round;
/// assert_eq!(round::<f64, f32>(0.1), 0.1f32);
/// assert_eq!(round::<f32, f64>(0.1f32), f64::from(0.1f32));
/// ```
#[must_use]
pub fn round<T: RealField + Copy, U: RealField + Copy>(x: T) -> U {
    // `to_subset` is `Some` for every value of `f32` and `f64` (NaN included).
    U::from_subset(&x.to_subset().unwrap_or(f64::NAN))
}
