//! The controller interface: a measurement `(q, ω)` and a reference `(q_d, ω_d, ω̇_d)` in,
//! a body torque out. Controllers hold their own model `M̂` of the inertia, which may differ
//! from the plant's; a call never allocates.

use nalgebra::{RealField, Vector3, Vector4};

use crate::tracking::TrackingError;

/// The desired motion at one instant: `q_d`, `ω_d` and `ω̇_d` (§4.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired<T: RealField + Copy> {
    /// Desired attitude `q_d ∈ S³`.
    pub q_d: Vector4<T>,
    /// Desired body rate `ω_d` (rad/s).
    pub omega_d: Vector3<T>,
    /// Its derivative `ω̇_d` (rad/s²).
    pub omega_d_dot: Vector3<T>,
}

/// What a controller computes in one call.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<T: RealField + Copy> {
    /// The body torque `τ` to apply (N m).
    pub tau: Vector3<T>,
    /// The controller's sliding variable (eq:s1 for the GSMC, eq:s0 for the baseline).
    pub s: Vector4<T>,
    /// The tracking error (eq:qErr, eq:qErrp) of the measurement, if the controller formed
    /// it (the GSMC does, the baseline does not); the closed loop reuses it when the
    /// measurement is the true state instead of forming it again.
    pub error: Option<TrackingError<T>>,
}

/// A tracking controller.
pub trait Controller<T: RealField + Copy> {
    /// The torque for the measurement `(q, ω)` and the reference; may update internal state
    /// (the hysteresis variable of the GSMC), so it is called once per control sample.
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, desired: &Desired<T>) -> Command<T>;

    /// The sliding variable at `(q, ω)` with the current internal state, without changing it
    /// (used to evaluate the true state beside the measured one).
    fn sliding_variable(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Vector4<T>;

    /// The sign `h ∈ {+1, −1}` the controller currently applies to `q_e` (Remark 1); `+1` for
    /// controllers without one.
    fn sign(&self) -> T {
        T::one()
    }

    /// Returns the controller to its initial internal state.
    fn reset(&mut self) {}
}
