//! The classical fixed-step Runge–Kutta method of order 4, over a small system trait.
//!
//! Generic over SIMD lanes (`SimdRealField`): the batch engine steps `L` runs at once with
//! the same code. The step and the rigid body's right-hand side are inlined on x86-64 and
//! aarch64, so that a function compiled for AVX2 or AVX-512 and chosen at run time compiles the
//! whole step with those instructions (benches/batch.rs); not on Cortex-M, where inlining the
//! four stages spilled registers and cost 650 more Thumb-2 instructions per closed-loop step
//! (1,803 → 2,457, measured with scripts/embedded.sh).

use crate::fixed::{add, scale};
use nalgebra::{SVector, SimdRealField, convert};

/// An ODE `ẋ = f(t, x)` on `ℝᴺ`, with an optional projection back onto its manifold.
///
/// # Examples
/// ```
/// use geosmc::{Rk4, System};
/// use nalgebra::SVector;
/// /// ẋ = −x.
/// struct Decay;
/// impl System<f64, 1> for Decay {
///     fn rhs(&self, _t: f64, x: &SVector<f64, 1>) -> SVector<f64, 1> { -x }
/// }
/// let x = Rk4::default().step(&Decay, 0.0, &SVector::<f64, 1>::new(1.0), 0.1);
/// assert!((x[0] - (-0.1f64).exp()).abs() < 1e-6);
/// ```
pub trait System<T: SimdRealField + Copy, const N: usize> {
    /// The right-hand side `f(t, x)`.
    fn rhs(&self, t: T, x: &SVector<T, N>) -> SVector<T, N>;

    /// Projects `x` back onto the state manifold (for a rigid body: renormalizes `q`).
    /// The default does nothing.
    fn renormalize(&self, _x: &mut SVector<T, N>) {}
}

/// One RK4 step of length `dt` from `(t, x)`; no allocation.
///
/// # Examples
/// ```
/// use geosmc::{rk4::rk4_step, System};
/// use nalgebra::SVector;
/// /// ẋ = 1: RK4 is exact.
/// struct Drift;
/// impl System<f64, 1> for Drift {
///     fn rhs(&self, _t: f64, _x: &SVector<f64, 1>) -> SVector<f64, 1> { SVector::repeat(1.0) }
/// }
/// assert_eq!(rk4_step(&Drift, 0.0, &SVector::<f64, 1>::zeros(), 0.5)[0], 0.5);
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn rk4_step<T, S, const N: usize>(sys: &S, t: T, x: &SVector<T, N>, dt: T) -> SVector<T, N>
where
    T: SimdRealField + Copy,
    S: System<T, N> + ?Sized,
{
    let half: T = convert(0.5);
    let sixth: T = dt / convert(6.0);
    let two: T = convert(2.0);
    // `fixed`'s element-wise operators (nalgebra's order; its module doc says why).
    let k1 = sys.rhs(t, x);
    let k2 = sys.rhs(t + dt * half, &add(x, &scale(&k1, dt * half)));
    let k3 = sys.rhs(t + dt * half, &add(x, &scale(&k2, dt * half)));
    let k4 = sys.rhs(t + dt, &add(x, &scale(&k3, dt)));
    // x + (k1 + (k2 + k3) 2 + k4) dt/6
    let sum = add(&add(&k1, &scale(&add(&k2, &k3), two)), &k4);
    add(x, &scale(&sum, sixth))
}

/// The RK4 integrator, optionally renormalizing the state after each step.
///
/// # Examples
/// ```
/// use geosmc::Rk4;
/// assert!(Rk4::default().renormalize);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rk4 {
    /// Call [`System::renormalize`] after each step.
    pub renormalize: bool,
}

impl Default for Rk4 {
    fn default() -> Self {
        Self { renormalize: true }
    }
}

impl Rk4 {
    /// One step of length `dt` from `(t, x)`, then the projection if enabled.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{plant::{pack, EulerPlant}, Inertia, Rk4};
    /// use nalgebra::{Matrix3, SVector, Vector3, Vector4};
    /// let plant = EulerPlant { inertia: Inertia::new(Matrix3::identity())?, tau: Vector3::zeros() };
    /// let x: SVector<f64, 7> = pack(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::new(1.0, 0.0, 0.0));
    /// let y = Rk4::default().step(&plant, 0.0, &x, 0.1);
    /// assert!((y.fixed_rows::<4>(0).norm() - 1.0).abs() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn step<T, S, const N: usize>(
        &self,
        sys: &S,
        t: T,
        x: &SVector<T, N>,
        dt: T,
    ) -> SVector<T, N>
    where
        T: SimdRealField + Copy,
        S: System<T, N> + ?Sized,
    {
        let mut y = rk4_step(sys, t, x, dt);
        if self.renormalize {
            sys.renormalize(&mut y);
        }
        y
    }
}
