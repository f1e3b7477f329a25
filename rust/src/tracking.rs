//! The intrinsic tracking error on TS³ and its Lagrangian model (eq:gErr … eq:Tff).
//!
//! With the desired motion `(q_d, ω_d)` and `q̇_d = ½ J(q_d) ω_d`:
//! `q_e = Qᵀ(q_d) q = q_d⁻¹ ⊗ q`, `ω_e = ω − Rᵀ(q_e) ω_d`, `q̇_e = ½ J(q_e) ω_e`, and the error
//! obeys `D(q_e) q̈_e + C(q_e, q̇_e; w_r) q̇_e = ½ J(q_e) τ_c` (eq:ER-model).

use nalgebra::{Matrix3, RealField, SimdBool, SimdRealField, Vector3, Vector4, convert};

use crate::fixed::{add, cross, mat_vec, scale, sub, transpose};
use crate::lanes::{all_zero, select};

use crate::inertia::Inertia;
use crate::plant::kinematics;
use crate::s3::{conj, qmul, rotation};
use crate::ts3::{Ts3, Ts3Element};

/// The tracking error of a state `(q, ω)` against a desired `(q_d, ω_d)`.
///
/// # Examples
/// ```
/// use geosmc::TrackingError;
/// use nalgebra::{Vector3, Vector4};
/// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
/// let w = Vector3::new(0.0, 0.0, 0.1);
/// // On the reference the error is the identity at rest.
/// let e = TrackingError::new(&q, &w, &q, &w);
/// assert!((e.q_e - Vector4::new(1.0, 0.0, 0.0, 0.0)).norm() < 1e-15 && e.omega_e.norm() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackingError<T: SimdRealField + Copy> {
    /// eq:qErr — `q_e = Qᵀ(q_d) q`.
    pub q_e: Vector4<T>,
    /// `ω_e = ω − Rᵀ(q_e) ω_d` (below eq:qErrp).
    pub omega_e: Vector3<T>,
    /// eq:qErrp — `q̇_e = ½ J(q_e) ω_e`.
    pub qdot_e: Vector4<T>,
    /// `v = Rᵀ(q_e) ω_d`, the desired rate seen in the body frame.
    pub v: Vector3<T>,
    /// `Rᵀ(q_e)`.
    pub rt: Matrix3<T>,
}

impl<T: SimdRealField + Copy> TrackingError<T> {
    /// eq:qErr, eq:qErrp — the error of `(q, ω)` against `(q_d, ω_d)`.
    /// # Examples
    /// ```
    /// use geosmc::TrackingError;
    /// use nalgebra::{Vector3, Vector4};
    /// let e = TrackingError::new(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(),
    ///                            &Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros());
    /// assert_eq!(e.q_e, Vector4::new(0.0, 1.0, 0.0, 0.0));
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn new(q: &Vector4<T>, omega: &Vector3<T>, q_d: &Vector4<T>, omega_d: &Vector3<T>) -> Self {
        // Qᵀ(q_d) q = Q(q_d*) q = q_d* ⊗ q (eq:Q).
        let q_e = qmul(&conj(q_d), q);
        let rt = transpose(&rotation(&q_e));
        let v = mat_vec(&rt, omega_d);
        let omega_e = sub(omega, &v); // ω − Rᵀ(q_e) ω_d
        Self {
            q_e,
            omega_e,
            qdot_e: kinematics(&q_e, &omega_e),
            v,
            rt,
        }
    }

    /// eq:w — `w_r = M ω_e − (tr(M) I3 − 2M) Rᵀ(q_e) ω_d`, the `h` of the error model's
    /// `C(q_e, q̇_e)` (eq:Cveps).
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, TrackingError};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Inertia::new(Matrix3::<f64>::identity() * 2.0)?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// // With ω_d = 0, w_r = M ω_e.
    /// let e = TrackingError::new(&q, &Vector3::new(0.1, 0.0, 0.0), &q, &Vector3::zeros());
    /// assert_eq!(e.w_r(&m), Vector3::new(0.2, 0.0, 0.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn w_r(&self, inertia: &Inertia<T>) -> Vector3<T> {
        let m = inertia.matrix();
        // = M (ω_e + 2v) − tr(M) v: one product by M instead of forming tr(M) I3 − 2M.
        // tr(M) summed as nalgebra's `trace` does.
        let trace = (m[(0, 0)] + m[(1, 1)]) + m[(2, 2)];
        let two = convert::<f64, T>(2.0);
        sub(
            &mat_vec(m, &add(&self.omega_e, &scale(&self.v, two))),
            &scale(&self.v, trace),
        )
    }

    /// eq:Tff — `τ_c = (M v)^ v − M Rᵀ(q_e) ω̇_d + τ`, the torque that drives the error model.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, TrackingError};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let e = TrackingError::new(&q, &Vector3::zeros(), &q, &Vector3::zeros());
    /// let tau = Vector3::new(0.1, 0.2, 0.3);
    /// assert_eq!(e.tau_c(&m, &tau, &Vector3::zeros()), tau); // at rest τ_c = τ
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn tau_c(
        &self,
        inertia: &Inertia<T>,
        tau: &Vector3<T>,
        omega_d_dot: &Vector3<T>,
    ) -> Vector3<T> {
        let m = inertia.matrix();
        cross(&mat_vec(m, &self.v), &self.v) - mat_vec(m, &mat_vec(&self.rt, omega_d_dot)) + tau
    }

    /// eq:Tff solved for the applied torque: `τ = τ_c − (M v)^ v + M Rᵀ(q_e) ω̇_d`.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, TrackingError};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
    /// let (q, w_d) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, -0.2, 0.3));
    /// let e = TrackingError::new(&q, &Vector3::new(0.3, 0.1, 0.0), &q, &w_d);
    /// let (tau, w_d_dot) = (Vector3::new(0.1, 0.2, 0.3), Vector3::new(0.0, 0.1, 0.0));
    /// let back = e.applied_torque(&m, &e.tau_c(&m, &tau, &w_d_dot), &w_d_dot);
    /// assert!((back - tau).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn applied_torque(
        &self,
        inertia: &Inertia<T>,
        tau_c: &Vector3<T>,
        omega_d_dot: &Vector3<T>,
    ) -> Vector3<T> {
        let m = inertia.matrix();
        let gyro = sub(tau_c, &cross(&mat_vec(m, &self.v), &self.v)); // τ_c − (M v)^ v
        // M Rᵀ(q_e) ω̇_d is exactly zero for a constant ω_d; skip its two products then (in
        // the lanes where ω̇_d = 0, so that a lane's bits do not depend on its neighbours).
        let constant = all_zero(omega_d_dot);
        if constant.all() {
            gyro
        } else {
            select(
                constant,
                &gyro,
                &add(&gyro, &mat_vec(m, &mat_vec(&self.rt, omega_d_dot))),
            )
        }
    }
}

/// eq:gErr for rigid-body motions: `g = (q, ½ J(q) ω)`, `g_d = (q_d, ½ J(q_d) ω_d)` (eq:KinQ),
/// then [`group_error`].
///
/// # Examples
/// ```
/// use geosmc::{tracking::motion_group_error, TrackingError, Ts3};
/// use nalgebra::{Vector3, Vector4};
/// let (q, w) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, 0.0, 0.2));
/// let (q_d, w_d) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.1));
/// let g_e = motion_group_error(&Ts3::new(0.1)?, &q, &w, &q_d, &w_d);
/// assert!((g_e.q - TrackingError::new(&q, &w, &q_d, &w_d).q_e).norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[must_use]
pub fn motion_group_error<T: RealField + Copy>(
    ts3: &Ts3<T>,
    q: &Vector4<T>,
    omega: &Vector3<T>,
    q_d: &Vector4<T>,
    omega_d: &Vector3<T>,
) -> Ts3Element<T> {
    let g = Ts3Element::new(*q, kinematics(q, omega));
    let g_d = Ts3Element::new(*q_d, kinematics(q_d, omega_d));
    group_error(ts3, &g, &g_d)
}

/// eq:gErr — the intrinsic error `g_e = g_d⁻¹ · g = (q_e, p_e)` on TS³ of `g = (q, q̇)` and
/// `g_d = (q_d, q̇_d)`, with the group law eq:GPct of parameter `λ`. Its first component is
/// `q_e`; `p_e` differs from `q̇_e` by the λ-terms of eq:gErr.
///
/// # Examples
/// ```
/// use geosmc::{tracking::group_error, Ts3};
/// let group = Ts3::new(0.1)?;
/// let g = group.on_subgroup(&nalgebra::Vector4::new(0.5, 0.5, -0.5, 0.5));
/// let e = group_error(&group, &g, &g);
/// assert!((e.q - group.identity().q).norm() < 1e-15 && e.p.norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[must_use]
pub fn group_error<T: RealField + Copy>(
    ts3: &Ts3<T>,
    g: &Ts3Element<T>,
    g_d: &Ts3Element<T>,
) -> Ts3Element<T> {
    ts3.mul(&ts3.inv(g_d), g)
}
