//! The core's values in another floating-point precision: the batch engine's `f32` Monte
//! Carlo is the `f64` study with every real number rounded to the nearest `f32`.
//!
//! Rounding is monotone, so the orderings the constructors check survive it: a model's
//! `λmin ≤ m0 ≤ λmax` and `λmin ≤ λmax` hold after rounding if they held before. What is
//! derived from the values (an inverse, an eigenvalue) is rounded too, not recomputed, so a
//! cast value is the nearest representable version of the original, not a rebuild of it.

use nalgebra::RealField;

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
