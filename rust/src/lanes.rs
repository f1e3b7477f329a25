//! SIMD lanes: `L` independent runs side by side, one per lane of a simba SIMD type (the batch
//! engine), and the scalar `f64` or `f32` as the batch of width 1.
//!
//! The equations are written once over [`SimdRealField`]. A branch on the state becomes a
//! lane mask (`SimdBool`) and a select; the scalar types have `bool` masks, so at width 1 a
//! select is the same `if` as before and the scalar results keep their bits. What cannot be
//! computed lane-wise (validation, a careful fallback) is done per lane with the scalar code,
//! via [`extract`] and [`replace`].

use nalgebra::{SMatrix, SVector, Scalar, SimdRealField, SimdValue};

/// The widest batch the engine runs (`f32 × 8`); fixed-size per-lane storage uses it.
///
/// # Examples
/// ```
/// use nalgebra::SimdValue;
/// assert_eq!(geosmc::lanes::MAX_LANES, simba::simd::AutoF32x8::LANES);
/// ```
pub const MAX_LANES: usize = 8;

/// Lane `lane` of a vector of lanes.
///
/// # Examples
/// ```
/// use geosmc::lanes::extract;
/// use nalgebra::{SimdValue, Vector3};
/// use simba::simd::AutoF64x2;
/// let v = Vector3::new(AutoF64x2::new(1.0, 2.0), AutoF64x2::splat(0.0), AutoF64x2::new(3.0, 4.0));
/// assert_eq!(extract(&v, 1), Vector3::new(2.0, 0.0, 4.0));
/// ```
#[must_use]
pub fn extract<T: SimdRealField + Copy, const N: usize>(
    v: &SVector<T, N>,
    lane: usize,
) -> SVector<T::Element, N>
where
    T::Element: Scalar + Copy,
{
    let mut out = [v[0].extract(lane); N];
    for (o, x) in out.iter_mut().zip(v.iter()) {
        *o = x.extract(lane);
    }
    SVector::from(out)
}

/// Writes the scalar vector `x` into lane `lane` of `v`.
///
/// # Examples
/// ```
/// use geosmc::lanes::{extract, replace};
/// use nalgebra::{SimdValue, Vector3};
/// use simba::simd::AutoF64x2;
/// let mut v = Vector3::repeat(AutoF64x2::splat(0.0));
/// replace(&mut v, 1, &Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!((extract(&v, 0), extract(&v, 1)), (Vector3::zeros(), Vector3::new(1.0, 2.0, 3.0)));
/// ```
pub fn replace<T: SimdRealField + Copy, const N: usize>(
    v: &mut SVector<T, N>,
    lane: usize,
    x: &SVector<T::Element, N>,
) where
    T::Element: Scalar + Copy,
{
    for i in 0..N {
        v[i].replace(lane, x[i]);
    }
}

/// Lane-wise `if mask { a } else { b }` for vectors.
///
/// # Examples
/// ```
/// use geosmc::lanes::select;
/// use nalgebra::Vector3;
/// assert_eq!(select(false, &Vector3::x(), &Vector3::y()), Vector3::<f64>::y());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn select<T: SimdRealField + Copy, const N: usize>(
    mask: T::SimdBool,
    a: &SVector<T, N>,
    b: &SVector<T, N>,
) -> SVector<T, N> {
    let mut out = *b;
    for i in 0..N {
        out[i] = a[i].select(mask, b[i]);
    }
    out
}

/// The lanes where every entry of `v` is zero (`+0` or `−0`).
///
/// # Examples
/// ```
/// use geosmc::lanes::all_zero;
/// use nalgebra::Vector3;
/// assert!(all_zero(&Vector3::new(0.0_f64, -0.0, 0.0)));
/// assert!(!all_zero(&Vector3::new(0.0_f64, 1e-300, 0.0)));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn all_zero<T: SimdRealField + Copy, const N: usize>(v: &SVector<T, N>) -> T::SimdBool {
    let mut mask = v[0].simd_eq(T::zero());
    for i in 1..N {
        mask = mask & v[i].simd_eq(T::zero());
    }
    mask
}

/// The lanes `f(0), f(1), …, f(L − 1)` of a scalar (packing per-lane values).
///
/// # Examples
/// ```
/// use geosmc::lanes::gather;
/// use nalgebra::SimdValue;
/// use simba::simd::AutoF64x4;
/// let x: AutoF64x4 = gather(|i| i as f64 * 0.5);
/// assert_eq!(x.extract(3), 1.5);
/// ```
#[must_use]
pub fn gather<T: SimdValue>(f: impl Fn(usize) -> T::Element) -> T {
    let mut out = T::splat(f(0));
    for lane in 1..T::LANES {
        out.replace(lane, f(lane));
    }
    out
}

/// The lanes `f(0), …, f(L − 1)` of a matrix or vector.
///
/// # Examples
/// ```
/// use geosmc::lanes::{extract, gather_matrix};
/// use nalgebra::Vector3;
/// use simba::simd::AutoF64x2;
/// let v: Vector3<AutoF64x2> = gather_matrix(|i| Vector3::repeat(i as f64));
/// assert_eq!(extract(&v, 1), Vector3::repeat(1.0));
/// ```
#[must_use]
pub fn gather_matrix<T: SimdRealField + Copy, const R: usize, const C: usize>(
    f: impl Fn(usize) -> SMatrix<T::Element, R, C>,
) -> SMatrix<T, R, C>
where
    T::Element: Scalar + Copy,
{
    let mut out = f(0).map(T::splat);
    for lane in 1..T::LANES {
        let m = f(lane);
        for k in 0..R * C {
            out[k].replace(lane, m[k]);
        }
    }
    out
}

/// Lane-wise `if x < lo { lo } else if x > hi { hi } else { x }`: the scalar `clamp` of
/// nalgebra's `RealField`, which keeps a NaN (simba's `simd_clamp` turns a NaN into `lo`, and a
/// saturated NaN torque would then go unnoticed).
///
/// # Examples
/// ```
/// use geosmc::lanes::clamp;
/// assert_eq!(clamp(3.0, -1.0, 1.0), 1.0);
/// assert!(clamp(f64::NAN, -1.0, 1.0).is_nan());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn clamp<T: SimdRealField + Copy>(x: T, lo: T, hi: T) -> T {
    lo.select(x.simd_lt(lo), hi.select(x.simd_gt(hi), x))
}

/// The lanes where every entry of `v` is finite (`x − x = 0` exactly when `x` is finite).
///
/// # Examples
/// ```
/// use geosmc::lanes::finite;
/// use nalgebra::Vector3;
/// assert!(finite(&Vector3::new(1.0_f64, -2.0, 1e308)));
/// assert!(!finite(&Vector3::new(1.0_f64, f64::INFINITY, 0.0)));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn finite<T: SimdRealField + Copy, const N: usize>(v: &SVector<T, N>) -> T::SimdBool {
    let mut mask = finite_scalar(v[0]);
    for i in 1..N {
        mask = mask & finite_scalar(v[i]);
    }
    mask
}

/// Per lane: whether `x` is finite (`x − x = 0`, false for NaN and ±∞).
///
/// # Examples
/// ```
/// use geosmc::lanes::finite_scalar;
/// assert!(finite_scalar(1e308_f64) && !finite_scalar(f64::INFINITY) && !finite_scalar(f32::NAN));
/// ```
#[must_use]
#[allow(clippy::eq_op)] // x − x is the test, not a mistake
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn finite_scalar<T: SimdRealField + Copy>(x: T) -> T::SimdBool {
    (x - x).simd_eq(T::zero())
}

/// `f(lanes[i])` for every lane, for a packer that takes a slice (`Inertia::from_lanes`, …):
/// fixed-size storage, no allocation. `None` unless there is exactly one entry per lane of
/// `T` (at most [`MAX_LANES`]), so the packers that call it never index past the end.
/// A value of `W::LANES` runs side by side, packed from one value per lane: what a law's
/// derived `from_lanes` asks of each of its fields that is neither a scalar nor shared.
///
/// # Examples
/// ```
/// use geosmc::lanes::Packed;
/// use nalgebra::{Matrix3, SimdValue};
/// use simba::simd::AutoF64x2;
/// let m = Matrix3::<AutoF64x2>::from_lanes(&[Matrix3::identity(), Matrix3::identity() * 2.0]).unwrap();
/// assert_eq!(m[(1, 1)].extract(1), 2.0);
/// assert!(Matrix3::<AutoF64x2>::from_lanes(&[Matrix3::identity()]).is_none()); // one per lane
/// ```
pub trait Packed: Sized {
    /// The value of one lane.
    type Lane;
    /// Lane `i` holding `lanes[i]`; `None` unless there is one per lane and the lanes agree
    /// on what is shared.
    fn from_lanes(lanes: &[Self::Lane]) -> Option<Self>;
}

impl<W: SimdRealField + Copy, const R: usize, const C: usize> Packed for SMatrix<W, R, C>
where
    W::Element: Scalar + Copy,
{
    type Lane = SMatrix<W::Element, R, C>;

    fn from_lanes(lanes: &[Self::Lane]) -> Option<Self> {
        (lanes.len() == W::LANES).then(|| gather_matrix(|i| lanes[i]))
    }
}

pub(crate) fn field<T: SimdValue, L, X: Copy>(
    lanes: &[L],
    f: impl Fn(&L) -> X,
) -> Option<PerLane<X>> {
    let first = lanes
        .first()
        .filter(|_| lanes.len() == T::LANES && T::LANES <= MAX_LANES)?;
    let items = core::array::from_fn(|i| f(lanes.get(i).unwrap_or(first)));
    Some(PerLane {
        items,
        len: lanes.len(),
    })
}

/// What [`field`] returns: one value per lane, as a slice.
pub(crate) struct PerLane<X> {
    items: [X; MAX_LANES],
    len: usize,
}

impl<X> core::ops::Deref for PerLane<X> {
    type Target = [X];

    fn deref(&self) -> &[X] {
        self.items.get(..self.len).unwrap_or(&[])
    }
}
