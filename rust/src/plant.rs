//! The rigid-body plant in its two forms: Euler's equations with state `(q, ω)`
//! (eq:KinQ, eq:DynB) and the Lagrangian model with state `(q, q̇)` (eq:EL-model).
//! The torque `τ` is an input held constant over a step (zero-order hold).

use nalgebra::{RealField, SVector, SimdBool, SimdRealField, Vector3, Vector4, convert};

use crate::fixed::{cross, mat_vec, rows};
use crate::inertia::Inertia;
use crate::lagrange::{Lagrangian, body_rate};
use crate::rk4::{Rk4, System};
use crate::s3::normalize;
use crate::ts3::tangent_part;

/// eq:KinQ — `q̇ = ½ J(q) ω = ½ [−q⃗·ω, q0 ω + q⃗ × ω]` (eq:J written out: 12 products).
///
/// # Examples
/// ```
/// use geosmc::plant::kinematics;
/// use nalgebra::{Vector3, Vector4};
/// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
/// assert_eq!(kinematics(&q, &Vector3::new(0.2, 0.0, 0.0)), Vector4::new(0.0, 0.1, 0.0, 0.0));
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn kinematics<T: SimdRealField + Copy>(q: &Vector4<T>, omega: &Vector3<T>) -> Vector4<T> {
    let half: T = convert(0.5);
    let (q0, x, y, z) = (q[0], q[1], q[2], q[3]);
    let (a, b, c) = (omega[0] * half, omega[1] * half, omega[2] * half);
    Vector4::new(
        -(x * a + y * b + z * c),
        q0 * a + y * c - z * b,
        q0 * b + z * a - x * c,
        q0 * c + x * b - y * a,
    )
}

/// eq:DynB — `ω̇ = M⁻¹ ((M ω)^ ω + τ)`.
///
/// # Examples
/// ```
/// use geosmc::{plant::euler_dynamics, Inertia};
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 4.0)))?;
/// // Spinning about a principal axis with no torque: no angular acceleration.
/// assert_eq!(euler_dynamics(&m, &Vector3::new(0.0, 0.0, 1.0), &Vector3::zeros()), Vector3::zeros());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn euler_dynamics<T: SimdRealField + Copy>(
    inertia: &Inertia<T>,
    omega: &Vector3<T>,
    tau: &Vector3<T>,
) -> Vector3<T> {
    let h = mat_vec(inertia.matrix(), omega);
    mat_vec(inertia.inverse(), &(cross(&h, omega) + tau))
}

/// Packs `(a, b)` into one state vector.
///
/// # Examples
/// ```
/// use geosmc::plant::pack;
/// use nalgebra::{SVector, Vector3, Vector4};
/// let x: SVector<f64, 7> = pack(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::new(0.1, 0.2, 0.3));
/// assert_eq!(x[4], 0.1);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn pack<T: SimdRealField + Copy, const A: usize, const B: usize, const N: usize>(
    a: &SVector<T, A>,
    b: &SVector<T, B>,
) -> SVector<T, N> {
    // From an array, not `zeros()` (see `fixed`); entries past `N` are dropped.
    let mut x = [T::zero(); N];
    for (slot, v) in x.iter_mut().zip(a.iter().chain(b.iter())) {
        *slot = *v;
    }
    SVector::from(x)
}

/// Projects the attitude onto S³; a zero or non-finite `q` is left as it is so that the
/// failure stays visible to the caller (the closed loop reports it).
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub(crate) fn renormalize_q<T: SimdRealField + Copy, const N: usize>(x: &mut SVector<T, N>)
where
    T::Element: RealField + Copy,
{
    let q: Vector4<T> = rows(x, 0);
    // Fast path: after a step ‖q‖ ≈ 1, so the plain norm cannot overflow or underflow.
    let n = q.norm();
    let (lo, hi): (T, T) = (convert(0.5), convert(2.0));
    let fast = n.simd_gt(lo) & n.simd_lt(hi);
    let mut u = q / n;
    let (fast, all) = (fast.bitmask(), u64::MAX >> 64usize.saturating_sub(T::LANES));
    if fast != all {
        // A lane far from unit norm, or not finite: that lane by the careful scalar path
        // (unchanged when it cannot be normalized). Lanes are independent runs.
        for lane in 0..T::LANES {
            if fast >> lane & 1 == 0 {
                let ql = q.map(|c| c.extract(lane));
                let ul = normalize(&ql).unwrap_or(ql);
                for i in 0..4 {
                    u[i].replace(lane, ul[i]);
                }
            }
        }
    }
    for (slot, v) in x.iter_mut().zip(u.iter()) {
        *slot = *v;
    }
}

/// Euler's equations (eq:KinQ, eq:DynB) with the state `x = [q, ω] ∈ ℝ⁷` and a held torque.
///
/// # Examples
/// ```
/// use geosmc::{plant::{pack, EulerPlant}, Inertia, System};
/// use nalgebra::{Matrix3, SVector, Vector3, Vector4};
/// let plant = EulerPlant { inertia: Inertia::new(Matrix3::identity())?, tau: Vector3::zeros() };
/// let x: SVector<f64, 7> = pack(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros());
/// assert_eq!(plant.rhs(0.0, &x), SVector::<f64, 7>::zeros());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerPlant<T: SimdRealField + Copy> {
    /// The body's inertia `M`.
    pub inertia: Inertia<T>,
    /// The body torque `τ`, held over the step.
    pub tau: Vector3<T>,
}

impl<T: SimdRealField + Copy> System<T, 7> for EulerPlant<T>
where
    T::Element: RealField + Copy,
{
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn rhs(&self, _t: T, x: &SVector<T, 7>) -> SVector<T, 7> {
        let q: Vector4<T> = rows(x, 0);
        let w: Vector3<T> = rows(x, 4);
        pack(
            &kinematics(&q, &w),
            &euler_dynamics(&self.inertia, &w, &self.tau),
        )
    }

    /// Renormalizes `q`; ω is a free vector in ℝ³.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn renormalize(&self, x: &mut SVector<T, 7>) {
        renormalize_q(x);
    }
}

/// The Lagrangian plant (eq:EL-model) with the state `x = [q, q̇] ∈ ℝ⁸` and a held body
/// torque `τ`, applied as `τ̄ = ½ J(q) τ` (eq:bTau).
///
/// # Examples
/// ```
/// use geosmc::{plant::{pack, LagrangePlant}, Inertia, Lagrangian, System};
/// use nalgebra::{Matrix3, SVector, Vector3, Vector4};
/// let model = Lagrangian::new(Inertia::new(Matrix3::identity())?, 1.0)?;
/// let plant = LagrangePlant { model, tau: Vector3::new(0.2, 0.0, 0.0) };
/// let x: SVector<f64, 8> = pack(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector4::zeros());
/// assert!((plant.rhs(0.0, &x)[5] - 0.1).abs() < 1e-15); // q̈ = [0, τ/2]
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LagrangePlant<T: RealField + Copy> {
    /// The model `D`, `C` of the body.
    pub model: Lagrangian<T>,
    /// The body torque `τ`, held over the step.
    pub tau: Vector3<T>,
}

impl<T: RealField + Copy> System<T, 8> for LagrangePlant<T> {
    fn rhs(&self, _t: T, x: &SVector<T, 8>) -> SVector<T, 8> {
        let q: Vector4<T> = x.fixed_rows::<4>(0).into_owned();
        let qd: Vector4<T> = x.fixed_rows::<4>(4).into_owned();
        pack(&qd, &self.model.plant_qddot(&q, &qd, &self.tau))
    }

    /// Renormalizes `q` and removes the normal part of `q̇` (`q̇ ← q̇ − (qᵀq̇) q`), so the
    /// state is back on TS³.
    fn renormalize(&self, x: &mut SVector<T, 8>) {
        renormalize_q(x);
        let q: Vector4<T> = x.fixed_rows::<4>(0).into_owned();
        let qd: Vector4<T> = x.fixed_rows::<4>(4).into_owned();
        let qd = tangent_part(&q, &qd);
        x.fixed_rows_mut::<4>(4).copy_from(&qd);
    }
}

/// A rigid body with inertia `M`, stepped with RK4 under a held torque.
///
/// # Examples
/// ```
/// use geosmc::{Inertia, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let body = RigidBody::new(Inertia::new(Matrix3::<f64>::identity())?);
/// let (q, w) = body.step(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros(), &Vector3::new(0.1, 0.0, 0.0), 1e-3);
/// assert!((w[0] - 1e-4).abs() < 1e-18 && (q.norm() - 1.0).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidBody<T: SimdRealField + Copy> {
    /// The body's inertia `M`.
    pub inertia: Inertia<T>,
    /// The integrator (renormalizes `q` after each step by default).
    pub rk4: Rk4,
}

impl<T: SimdRealField + Copy> RigidBody<T>
where
    T::Element: RealField + Copy,
{
    /// A body with inertia `M`, renormalizing `q` after each step.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, RigidBody};
    /// let body = RigidBody::new(Inertia::new(nalgebra::Matrix3::<f64>::identity())?);
    /// assert!(body.rk4.renormalize);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn new(inertia: Inertia<T>) -> Self {
        Self {
            inertia,
            rk4: Rk4::default(),
        }
    }

    /// eq:KinQ, eq:DynB — one RK4 step of length `dt` of Euler's equations with `τ` held
    /// over the step, then `q` renormalized: `(q, ω) ↦ (q⁺, ω⁺)`.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, RigidBody};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let body = RigidBody::new(Inertia::new(Matrix3::<f64>::identity())?);
    /// let q0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let (q, w) = body.step(&q0, &Vector3::zeros(), &Vector3::zeros(), 1e-3);
    /// assert_eq!((q, w), (q0, Vector3::zeros()));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn step(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        tau: &Vector3<T>,
        dt: T,
    ) -> (Vector4<T>, Vector3<T>) {
        let plant = EulerPlant {
            inertia: self.inertia,
            tau: *tau,
        };
        let x = self.rk4.step(&plant, T::zero(), &pack(q, omega), dt);
        (rows(&x, 0), rows(&x, 4))
    }
}

/// A plant the closed loop can advance by one sample with a held torque.
///
/// # Examples
/// ```
/// use geosmc::{Inertia, Plant, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let plant: &dyn Plant<f64> = &RigidBody::new(Inertia::new(Matrix3::identity())?);
/// let (_, w) = plant.advance(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros(), &Vector3::x(), 1e-3);
/// assert!((w[0] - 1e-3).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait Plant<T: SimdRealField + Copy> {
    /// One step of length `dt` from `(q, ω)` under the held body torque `τ`.
    fn advance(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        tau: &Vector3<T>,
        dt: T,
    ) -> (Vector4<T>, Vector3<T>);
}

impl<T: SimdRealField + Copy> Plant<T> for RigidBody<T>
where
    T::Element: RealField + Copy,
{
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn advance(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        tau: &Vector3<T>,
        dt: T,
    ) -> (Vector4<T>, Vector3<T>) {
        self.step(q, omega, tau, dt)
    }
}

/// The same rigid body integrated in its Lagrangian form (eq:EL-model) with state `(q, q̇)`.
///
/// # Examples
/// ```
/// use geosmc::{Inertia, LagrangeBody, Lagrangian, Plant, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
/// let (q, w, tau) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, 0.2, 0.3), Vector3::x());
/// let a = RigidBody::new(m).advance(&q, &w, &tau, 1e-3);
/// let b = LagrangeBody::new(Lagrangian::new(m, 2.0)?).advance(&q, &w, &tau, 1e-3);
/// assert!((a.1 - b.1).norm() < 1e-12); // the same ODE in two coordinates
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LagrangeBody<T: RealField + Copy> {
    /// The body's model `D`, `C` (its true inertia and a valid `m0`).
    pub model: Lagrangian<T>,
    /// The integrator (renormalizes `q` and projects `q̇` after each step by default).
    pub rk4: Rk4,
}

impl<T: RealField + Copy> LagrangeBody<T> {
    /// The body of `model`, renormalizing after each step.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, LagrangeBody, Lagrangian};
    /// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// assert!(LagrangeBody::new(Lagrangian::new(m, 1.0)?).rk4.renormalize);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn new(model: Lagrangian<T>) -> Self {
        Self {
            model,
            rk4: Rk4::default(),
        }
    }
}

impl<T: RealField + Copy> Plant<T> for LagrangeBody<T> {
    /// eq:EL-model — one RK4 step of `D q̈ + C q̇ = ½ J(q) τ` from `q̇ = ½ J(q) ω`, returning
    /// `ω = 2 Jᵀ(q) q̇` (eq:KinQ).
    fn advance(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        tau: &Vector3<T>,
        dt: T,
    ) -> (Vector4<T>, Vector3<T>) {
        let plant = LagrangePlant {
            model: self.model,
            tau: *tau,
        };
        let x = self
            .rk4
            .step(&plant, T::zero(), &pack(q, &kinematics(q, omega)), dt);
        let q1: Vector4<T> = x.fixed_rows::<4>(0).into_owned();
        let qd1: Vector4<T> = x.fixed_rows::<4>(4).into_owned();
        (q1, body_rate(&q1, &qd1))
    }
}
