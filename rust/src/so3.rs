//! The rotation group SO(3) beside S³: the hat and vee maps of its Lie algebra so(3), the
//! rotation of a unit quaternion and back, and the attitude error of Lee's geometric
//! controller (Lee, "Geometric tracking control of the attitude dynamics of a rigid body on
//! SO(3)", ACC 2011).
//!
//! `R(q)` maps body to inertial coordinates (`docs/conventions.md`). `q` and `−q` give the same `R`: S³ covers
//! SO(3) twice, which is why a law on SO(3) does not unwind but has an undesired equilibrium
//! at every 180° error instead.

use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4, convert};

use crate::error::{ParamError, Rule, finite_all};
use crate::fixed::{mat_mat, scale, sub, transpose};

pub use crate::s3::{hat, rotation};

/// The vee map `so(3) → ℝ³`, the inverse of [`hat`]: `(u^)^∨ = u`. For a matrix that is not
/// skew it returns the vector of its skew part, `((A − Aᵀ)/2)^∨`.
///
/// # Examples
/// ```
/// use geosmc::so3::{hat, vee};
/// let u = nalgebra::Vector3::new(1.0, -2.0, 0.5);
/// assert_eq!(vee(&hat(&u)), u);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn vee<T: SimdRealField + Copy>(a: &Matrix3<T>) -> Vector3<T> {
    let half: T = convert(0.5);
    Vector3::new(
        (a[(2, 1)] - a[(1, 2)]) * half,
        (a[(0, 2)] - a[(2, 0)]) * half,
        (a[(1, 0)] - a[(0, 1)]) * half,
    )
}

/// The unit quaternion of a rotation matrix, with `q0 ≥ 0` (Shepperd's method: it divides by
/// the largest of `1 + tr R` and `1 + 2 R_ii − tr R`, so it is accurate at every angle,
/// 180° included). `rotation(from_rotation(R)) = R`.
///
/// # Examples
/// ```
/// use geosmc::so3::{from_rotation, rotation};
/// use nalgebra::Vector4;
/// let q = Vector4::new(0.5_f64, -0.5, 0.5, 0.5);
/// assert!((from_rotation(&rotation(&q)) - q).norm() < 1e-15);
/// let half_turn = Vector4::new(0.0_f64, 0.0, 1.0, 0.0);
/// assert!((from_rotation(&rotation(&half_turn)) - half_turn).norm() < 1e-15);
/// ```
#[must_use]
pub fn from_rotation<T: RealField + Copy>(r: &Matrix3<T>) -> Vector4<T> {
    let one = T::one();
    let quarter: T = convert(0.25);
    let trace = r.trace();
    let q = if trace >= r[(0, 0)] && trace >= r[(1, 1)] && trace >= r[(2, 2)] {
        let w = (one + trace).sqrt() * convert::<f64, T>(0.5);
        let k = quarter / w;
        Vector4::new(
            w,
            (r[(2, 1)] - r[(1, 2)]) * k,
            (r[(0, 2)] - r[(2, 0)]) * k,
            (r[(1, 0)] - r[(0, 1)]) * k,
        )
    } else if r[(0, 0)] >= r[(1, 1)] && r[(0, 0)] >= r[(2, 2)] {
        let x = (one + r[(0, 0)] * convert::<f64, T>(2.0) - trace).sqrt() * convert::<f64, T>(0.5);
        let k = quarter / x;
        Vector4::new(
            (r[(2, 1)] - r[(1, 2)]) * k,
            x,
            (r[(0, 1)] + r[(1, 0)]) * k,
            (r[(0, 2)] + r[(2, 0)]) * k,
        )
    } else if r[(1, 1)] >= r[(2, 2)] {
        let y = (one + r[(1, 1)] * convert::<f64, T>(2.0) - trace).sqrt() * convert::<f64, T>(0.5);
        let k = quarter / y;
        Vector4::new(
            (r[(0, 2)] - r[(2, 0)]) * k,
            (r[(0, 1)] + r[(1, 0)]) * k,
            y,
            (r[(1, 2)] + r[(2, 1)]) * k,
        )
    } else {
        let z = (one + r[(2, 2)] * convert::<f64, T>(2.0) - trace).sqrt() * convert::<f64, T>(0.5);
        let k = quarter / z;
        Vector4::new(
            (r[(1, 0)] - r[(0, 1)]) * k,
            (r[(0, 2)] + r[(2, 0)]) * k,
            (r[(1, 2)] + r[(2, 1)]) * k,
            z,
        )
    };
    if q[0] < T::zero() { -q } else { q }
}

/// Lee's attitude error on SO(3): `e_R = ½ (R_dᵀ R − Rᵀ R_d)^∨`. With `R_e = R_dᵀ R = R(q_e)`
/// it is `½ (R_e − R_eᵀ)^∨ = 2 q0,e q⃗_e`: `sin θ` times the axis, zero at the desired
/// attitude and at every 180° error (the undesired equilibria of a law on SO(3)).
///
/// # Examples
/// ```
/// use geosmc::so3::{attitude_error, rotation};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let r = rotation(&Vector4::new(0.8_f64, 0.6, 0.0, 0.0)); // 73.7° about x
/// let e = attitude_error(&r, &Matrix3::identity());
/// assert!((e - Vector3::new(2.0 * 0.8 * 0.6, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn attitude_error<T: SimdRealField + Copy>(r: &Matrix3<T>, r_d: &Matrix3<T>) -> Vector3<T> {
    let half: T = convert(0.5);
    // vee(R_dᵀR − RᵀR_d) / 2, with `fixed`'s element-wise operators (its module doc).
    scale(
        &vee(&sub(
            &mat_mat(&transpose(r_d), r),
            &mat_mat(&transpose(r), r_d),
        )),
        half,
    )
}

/// [`attitude_error`] against `R_d = I`: `e_R = ½ (R − Rᵀ)^∨`, without its two products by
/// the identity (they were 38 % of Lee's law's AVX-512 lane-step in `perf`: benches/README.md,
/// "The ideal loop by stage"). The numbers are the same, but for the sign of a zero and for a
/// non-finite `R`.
///
/// # Examples
/// ```
/// use geosmc::so3::{attitude_error, attitude_error_to_identity, rotation};
/// use nalgebra::{Matrix3, Vector4};
/// let r = rotation(&Vector4::new(0.5_f64, 0.5, -0.5, 0.5).normalize());
/// assert_eq!(attitude_error_to_identity(&r), attitude_error(&r, &Matrix3::identity()));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn attitude_error_to_identity<T: SimdRealField + Copy>(r: &Matrix3<T>) -> Vector3<T> {
    scale(&vee(&sub(r, &transpose(r))), convert(0.5))
}

/// `r` if it is a rotation matrix: finite, `‖RᵀR − I‖_max ≤ 1e-9` and `|det R − 1| ≤ 1e-9`.
///
/// # Errors
/// [`Rule::NotFinite`] or [`Rule::NotARotation`], naming `param`.
///
/// # Examples
/// ```
/// use geosmc::so3::{checked_rotation, rotation};
/// use nalgebra::{Matrix3, Vector4};
/// let r = rotation(&Vector4::new(0.5_f64, 0.5, -0.5, 0.5));
/// assert_eq!(checked_rotation(&r, "r"), Ok(r));
/// assert!(checked_rotation(&Matrix3::<f64>::from_diagonal_element(2.0), "r").is_err());
/// ```
pub fn checked_rotation<T: RealField + Copy>(
    r: &Matrix3<T>,
    param: &'static str,
) -> Result<Matrix3<T>, ParamError> {
    let r = finite_all(r, param)?;
    let tol: T = convert(1e-9);
    let off = (r.transpose() * r - Matrix3::identity())
        .iter()
        .fold(T::zero(), |m, x| m.max(x.abs()));
    if off > tol || (r.determinant() - T::one()).abs() > tol {
        return Err(ParamError::new(param, Rule::NotARotation));
    }
    Ok(r)
}
