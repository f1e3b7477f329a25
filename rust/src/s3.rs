//! The unit-quaternion group S³ (§2 and App. A of the paper).
//!
//! Quaternions are Hamilton, scalar first: `x = [x0, x⃗]`. The group law is
//! `q ⊗ p = Q(q) p = W(p) q`, the identity is `1̄ = [1, 0, 0, 0]` and the inverse of a unit
//! quaternion is its conjugate. Every function here is total: it returns a value for any
//! finite or non-finite input and never panics.

use nalgebra::{Matrix3, Matrix4, Matrix4x3, RealField, SimdRealField, Vector3, Vector4, convert};

use crate::error::{ParamError, Rule, finite_all};

/// The identity `1̄ = [1, 0, 0, 0]` of S³.
/// # Examples
/// ```
/// use geosmc::s3::identity;
/// assert_eq!(identity::<f64>(), nalgebra::Vector4::new(1.0, 0.0, 0.0, 0.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn identity<T: SimdRealField + Copy>() -> Vector4<T> {
    Vector4::new(T::one(), T::zero(), T::zero(), T::zero())
}

/// The vector part `x⃗ = [x1, x2, x3]` of a quaternion.
/// # Examples
/// ```
/// use geosmc::s3::vec_part;
/// let x = nalgebra::Vector4::new(1.0, 2.0, 3.0, 4.0);
/// assert_eq!(vec_part(&x), nalgebra::Vector3::new(2.0, 3.0, 4.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn vec_part<T: SimdRealField + Copy>(x: &Vector4<T>) -> Vector3<T> {
    Vector3::new(x[1], x[2], x[3])
}

/// The pure quaternion `[0, w]` of a 3-vector.
/// # Examples
/// ```
/// use geosmc::s3::pure;
/// let w = nalgebra::Vector3::new(1.0, 2.0, 3.0);
/// assert_eq!(pure(&w), nalgebra::Vector4::new(0.0, 1.0, 2.0, 3.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn pure<T: SimdRealField + Copy>(w: &Vector3<T>) -> Vector4<T> {
    Vector4::new(T::zero(), w[0], w[1], w[2])
}

/// The cross-product matrix `u^` with `u^ v = u × v` (the paper's `·^` map, §1.1).
/// # Examples
/// ```
/// use geosmc::s3::hat;
/// use nalgebra::Vector3;
/// let (u, v) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(-1.0, 0.5, 2.0));
/// assert_eq!(hat(&u) * v, u.cross(&v));
/// ```
#[must_use]
pub fn hat<T: RealField + Copy>(u: &Vector3<T>) -> Matrix3<T> {
    let z = T::zero();
    Matrix3::new(z, -u[2], u[1], u[2], z, -u[0], -u[1], u[0], z)
}

/// eq:J — `J(x) = [-x⃗ᵀ; x0 I3 + x⃗^]` (4×3), so that `J(q) ω = q ⊗ [0, ω]`.
/// # Examples
/// ```
/// use geosmc::s3::{jmap, pure, qmul};
/// use nalgebra::{Vector3, Vector4};
/// let (q, w) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, 0.2, 0.3));
/// assert!((jmap(&q) * w - qmul(&q, &pure(&w))).norm() < 1e-15);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn jmap<T: SimdRealField + Copy>(x: &Vector4<T>) -> Matrix4x3<T> {
    let (x0, x1, x2, x3) = (x[0], x[1], x[2], x[3]);
    Matrix4x3::new(-x1, -x2, -x3, x0, -x3, x2, x3, x0, -x1, -x2, x1, x0)
}

/// eq:L — `L(x) = [-x⃗ᵀ; x0 I3 - x⃗^]` (4×3), so that `L(q) ω = [0, ω] ⊗ q`.
/// # Examples
/// ```
/// use geosmc::s3::{lmap, pure, qmul};
/// use nalgebra::{Vector3, Vector4};
/// let (q, w) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, 0.2, 0.3));
/// assert!((lmap(&q) * w - qmul(&pure(&w), &q)).norm() < 1e-15);
/// ```
#[must_use]
pub fn lmap<T: RealField + Copy>(x: &Vector4<T>) -> Matrix4x3<T> {
    let (x0, x1, x2, x3) = (x[0], x[1], x[2], x[3]);
    Matrix4x3::new(-x1, -x2, -x3, x0, x3, -x2, -x3, x0, x1, x2, -x1, x0)
}

/// eq:Q — `Q(x) = [x  J(x)]` (4×4), the matrix of left multiplication: `Q(x) y = x ⊗ y`.
/// # Examples
/// ```
/// use geosmc::s3::{qmat, qmul};
/// use nalgebra::Vector4;
/// let (a, b) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector4::new(0.0, 1.0, 0.0, 0.0));
/// assert_eq!(qmat(&a) * b, qmul(&a, &b));
/// ```
#[must_use]
pub fn qmat<T: RealField + Copy>(x: &Vector4<T>) -> Matrix4<T> {
    let (x0, x1, x2, x3) = (x[0], x[1], x[2], x[3]);
    Matrix4::new(
        x0, -x1, -x2, -x3, //
        x1, x0, -x3, x2, //
        x2, x3, x0, -x1, //
        x3, -x2, x1, x0,
    )
}

/// eq:Q — `W(x) = [x  L(x)]` (4×4), the matrix of right multiplication: `W(x) y = y ⊗ x`.
/// # Examples
/// ```
/// use geosmc::s3::{qmul, wmat};
/// use nalgebra::Vector4;
/// let (a, b) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector4::new(0.0, 1.0, 0.0, 0.0));
/// assert_eq!(wmat(&b) * a, qmul(&a, &b));
/// ```
#[must_use]
pub fn wmat<T: RealField + Copy>(x: &Vector4<T>) -> Matrix4<T> {
    let (x0, x1, x2, x3) = (x[0], x[1], x[2], x[3]);
    Matrix4::new(
        x0, -x1, -x2, -x3, //
        x1, x0, x3, -x2, //
        x2, -x3, x0, x1, //
        x3, x2, -x1, x0,
    )
}

/// The Hamilton product `a ⊗ b = Q(a) b` (eq:Q, Lemma PtyQ property 7: `= W(b) a`).
/// # Examples
/// ```
/// use geosmc::s3::qmul;
/// use nalgebra::Vector4;
/// // i ⊗ j = k
/// let (i, j) = (Vector4::new(0.0, 1.0, 0.0, 0.0), Vector4::new(0.0, 0.0, 1.0, 0.0));
/// assert_eq!(qmul(&i, &j), Vector4::new(0.0, 0.0, 0.0, 1.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn qmul<T: SimdRealField + Copy>(a: &Vector4<T>, b: &Vector4<T>) -> Vector4<T> {
    let (a0, a1, a2, a3) = (a[0], a[1], a[2], a[3]);
    let (b0, b1, b2, b3) = (b[0], b[1], b[2], b[3]);
    Vector4::new(
        a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
        a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
        a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
        a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0,
    )
}

/// The conjugate `x* = [x0, -x⃗]`: the inverse `q⁻¹` of a unit quaternion (lem3).
/// # Examples
/// ```
/// use geosmc::s3::{conj, identity, qmul};
/// let q = nalgebra::Vector4::new(0.5, 0.5, -0.5, 0.5);
/// assert_eq!(qmul(&q, &conj(&q)), identity());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn conj<T: SimdRealField + Copy>(x: &Vector4<T>) -> Vector4<T> {
    Vector4::new(x[0], -x[1], -x[2], -x[3])
}

/// The rotation matrix of a unit quaternion by Rodrigues' formula (§2):
/// `R(q) = I3 + 2 q0 q⃗^ + 2 (q⃗^)²`, mapping body to inertial coordinates; expanded entrywise
/// (`(q⃗^)² = q⃗ q⃗ᵀ − ‖q⃗‖² I3`), which is the same formula in 20 multiplications.
/// # Examples
/// ```
/// use geosmc::s3::{exp, rotation};
/// use nalgebra::Vector3;
/// // A quarter turn about z maps x to y.
/// let r = rotation(&exp(&Vector3::new(0.0, 0.0, core::f64::consts::FRAC_PI_2)));
/// assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn rotation<T: SimdRealField + Copy>(q: &Vector4<T>) -> Matrix3<T> {
    let two: T = convert(2.0);
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    let one = T::one();
    Matrix3::new(
        one - two * (yy + zz),
        two * (xy - wz),
        two * (xz + wy),
        two * (xy + wz),
        one - two * (xx + zz),
        two * (yz - wx),
        two * (xz - wy),
        two * (yz + wx),
        one - two * (xx + yy),
    )
}

/// The Euclidean norm of `v`, computed without overflow or underflow: the entries are
/// scaled by the largest magnitude first (plain `‖v‖` squares them, so entries below ~1e-154
/// lose digits as subnormals and entries above ~1e154 overflow).
/// # Examples
/// ```
/// use geosmc::s3::norm3;
/// // Squaring 3e200 would overflow; the scaled norm does not.
/// let n = norm3(&nalgebra::Vector3::new(3e200_f64, 4e200, 0.0));
/// assert!((n / 5e200 - 1.0).abs() < 1e-15);
/// ```
#[must_use]
pub fn norm3<T: RealField + Copy>(v: &Vector3<T>) -> T {
    let big = v.iter().fold(T::zero(), |m, x| m.max(x.abs()));
    if big == T::zero() || !big.is_finite() {
        return big;
    }
    (v / big).norm() * big
}

/// The unit quaternion of a finite, nonzero `x`, computed without overflow or underflow
/// (the entries are scaled by the largest magnitude first). `None` for a zero or
/// non-finite `x`.
/// # Examples
/// ```
/// use geosmc::s3::normalize;
/// use nalgebra::Vector4;
/// assert_eq!(normalize(&Vector4::new(2.0, 0.0, 0.0, 0.0)), Some(Vector4::new(1.0, 0.0, 0.0, 0.0)));
/// assert_eq!(normalize(&Vector4::<f64>::zeros()), None);
/// ```
#[must_use]
pub fn normalize<T: RealField + Copy>(x: &Vector4<T>) -> Option<Vector4<T>> {
    let mut big = T::zero();
    for v in x.iter() {
        if !v.is_finite() {
            return None;
        }
        big = big.max(v.abs());
    }
    if big <= T::zero() {
        return None;
    }
    let y = x / big;
    let n = y.norm();
    Some(y / n)
}

/// A unit quaternion from a finite, nonzero `x`: used as given when it is unit to round-off
/// (`|‖x‖² − 1| ≤ 8ε`), else normalized with [`normalize`]. Keeping a unit `x` bit for bit
/// means that a quaternion which left the core (the closed loop, RK4) comes back unchanged.
///
/// # Errors
/// [`Rule::NotFinite`] for a non-finite entry, [`Rule::ZeroQuaternion`] for `x = 0`, both
/// naming `param`.
///
/// # Examples
/// ```
/// use geosmc::s3::unit;
/// use nalgebra::Vector4;
/// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
/// assert_eq!(unit(&q, "q"), Ok(q));
/// assert_eq!(unit(&(q * 2.0), "q"), Ok(q));
/// assert!(unit(&Vector4::<f64>::zeros(), "q").is_err());
/// ```
pub fn unit<T: RealField + Copy>(
    x: &Vector4<T>,
    param: &'static str,
) -> Result<Vector4<T>, ParamError> {
    let x = finite_all(x, param)?;
    let n2 = x.norm_squared();
    if (n2 - T::one()).abs() <= T::default_epsilon() * convert(8.0) {
        return Ok(x);
    }
    normalize(&x).ok_or(ParamError::new(param, Rule::ZeroQuaternion))
}

/// The exponential map from a body rotation vector `θ` (rad) to S³:
/// `exp(θ) = [cos(‖θ‖/2), sin(‖θ‖/2) θ/‖θ‖]`, the unit quaternion of a rotation by the
/// angle `‖θ‖` about `θ/‖θ‖`, so that `R(exp θ) = exp(θ^)`.
///
/// Convention: this is the map `θ ↦ exp([0, θ/2])` of the quaternion algebra. nalgebra's
/// `UnitQuaternion::exp`/`ln` use the half-angle vector instead, which is why it is not used.
/// # Examples
/// ```
/// use geosmc::s3::exp;
/// use nalgebra::Vector3;
/// let q = exp(&Vector3::new(core::f64::consts::PI, 0.0, 0.0)); // half a turn about x
/// assert!((q - nalgebra::Vector4::new(0.0, 1.0, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[must_use]
pub fn exp<T: RealField + Copy>(theta: &Vector3<T>) -> Vector4<T> {
    let half: T = convert(0.5);
    let angle = norm3(theta);
    let h = angle * half;
    // sin(h)/angle, by its Taylor series where the quotient loses accuracy.
    let k = if angle < convert(1e-4) {
        let a2 = angle * angle;
        half * (T::one() - a2 / convert(24.0))
    } else {
        h.sin() / angle
    };
    Vector4::new(h.cos(), theta[0] * k, theta[1] * k, theta[2] * k)
}

/// The logarithm, inverse of [`exp`]: `log(q) = 2 atan2(‖q⃗‖, q0) q⃗/‖q⃗‖`.
///
/// `exp(log q) = q` for every unit `q`, and `log(exp θ) = θ` for `‖θ‖ < 2π`; in particular
/// on the hemisphere `q0 ≥ 0` it returns the rotation vector of angle `≤ π`. For `q0 < 0`
/// the angle is in `(π, 2π]`: the long way round, which is what the paper's controller
/// travels when it unwinds. Use `log(±q)` with the sign of `q0` for the short way.
/// At `q = -1̄` the axis is undefined and `[2π, 0, 0]` is returned.
/// # Examples
/// ```
/// use geosmc::s3::{exp, log};
/// use nalgebra::Vector3;
/// let theta = Vector3::new(0.3, -0.2, 0.5);
/// assert!((log(&exp(&theta)) - theta).norm() < 1e-15);
/// ```
#[must_use]
pub fn log<T: RealField + Copy>(q: &Vector4<T>) -> Vector3<T> {
    let two: T = convert(2.0);
    let v = vec_part(q);
    let n = norm3(&v);
    let q0 = q[0];
    if n < convert(1e-8) {
        if q0 > T::zero() {
            // 2 atan2(n, q0)/n = (2/q0)(1 - n²/(3 q0²) + …)
            let k = two / q0 * (T::one() - n * n / (convert::<f64, T>(3.0) * q0 * q0));
            return v * k;
        }
        if n == T::zero() {
            return Vector3::new(two * T::pi(), T::zero(), T::zero());
        }
    }
    // The axis first: v/n has entries ≤ 1 even for a subnormal n, where 2π/n would overflow.
    (v / n) * (two * n.atan2(q0))
}
