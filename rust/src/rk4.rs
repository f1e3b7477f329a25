//! The classical fixed-step Runge–Kutta method of order 4, over a small system trait.

use nalgebra::{convert, RealField, SVector};

/// An ODE `ẋ = f(t, x)` on `ℝᴺ`, with an optional projection back onto its manifold.
pub trait System<T: RealField + Copy, const N: usize> {
    /// The right-hand side `f(t, x)`.
    fn rhs(&self, t: T, x: &SVector<T, N>) -> SVector<T, N>;

    /// Projects `x` back onto the state manifold (for a rigid body: renormalizes `q`).
    /// The default does nothing.
    fn renormalize(&self, _x: &mut SVector<T, N>) {}
}

/// One RK4 step of length `dt` from `(t, x)`; no allocation.
#[must_use]
pub fn rk4_step<T, S, const N: usize>(sys: &S, t: T, x: &SVector<T, N>, dt: T) -> SVector<T, N>
where
    T: RealField + Copy,
    S: System<T, N> + ?Sized,
{
    let half: T = convert(0.5);
    let sixth: T = dt / convert(6.0);
    let k1 = sys.rhs(t, x);
    let k2 = sys.rhs(t + dt * half, &(x + k1 * (dt * half)));
    let k3 = sys.rhs(t + dt * half, &(x + k2 * (dt * half)));
    let k4 = sys.rhs(t + dt, &(x + k3 * dt));
    x + (k1 + (k2 + k3) * convert::<f64, T>(2.0) + k4) * sixth
}

/// The RK4 integrator, optionally renormalizing the state after each step.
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
    #[must_use]
    pub fn step<T, S, const N: usize>(
        &self,
        sys: &S,
        t: T,
        x: &SVector<T, N>,
        dt: T,
    ) -> SVector<T, N>
    where
        T: RealField + Copy,
        S: System<T, N> + ?Sized,
    {
        let mut y = rk4_step(sys, t, x, dt);
        if self.renormalize {
            sys.renormalize(&mut y);
        }
        y
    }
}
