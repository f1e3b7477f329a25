//! The geometric sliding-mode controller (GSMC) of §4.2, eq:s1 and eq:CtrlS1.
//!
//! On the error model eq:ER-model (with the controller's inertia model `M̂`):
//! `s = q̇_e + λ(q0,e q_e − 1̄)`,
//! `τ̄_c = −λ(D(q_e)(q0,e q̇_e + q̇0,e q_e) + C(q_e, q̇_e; w_r)(q0,e q_e − 1̄)) − K_r s`,
//! `τ_c = 2 Jᵀ(q_e) τ̄_c`, and the applied torque from eq:Tff:
//! `τ = τ_c − (M̂ v) × v + M̂ Rᵀ(q_e) ω̇_d`, `v = Rᵀ(q_e) ω_d`.

use nalgebra::{Matrix4, RealField, Vector3, Vector4};

use crate::controller::{Command, Controller, Desired};
use crate::error::ParamError;
use crate::lagrange::{tau_from_bar, Lagrangian};
use crate::s3::identity;
use crate::tracking::TrackingError;

/// Which of the two antipodal quaternions `±1̄` (the same attitude) the GSMC drives `q_e` to.
///
/// The paper's law (`None`) always targets `+1̄`, so from `q0,e < 0` it turns the long way
/// round (unwinding). Remark 1 (corrected, see NOTES) applies the law to `h q_e`, `h = ±1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SignMode<T: RealField + Copy> {
    /// The paper's law eq:CtrlS1: `h = +1` always.
    None,
    /// Remark 1, corrected: `h = sign(q0,e)` at every sample (`+1` at `q0,e = 0`).
    Memoryless,
    /// Hysteretic switching (Mayhew et al. 2011): `h` flips only when `h q0,e < −δ`.
    Hysteresis {
        /// The hysteresis half-width `δ ∈ (0, 1)`.
        delta: T,
    },
}

/// The GSMC with its model `M̂`, `m0`, `λ`, `K_r` and the sign state `h`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gsmc<T: RealField + Copy> {
    /// The controller's Lagrangian model (`M̂` and `m0`).
    pub model: Lagrangian<T>,
    /// `λ > 0` of eq:s1.
    pub lambda: T,
    /// `K_r = K_rᵀ > 0` of eq:CtrlS1.
    pub k_r: Matrix4<T>,
    /// The sign rule.
    pub sign_mode: SignMode<T>,
    /// The current sign `h ∈ {+1, −1}`.
    h: T,
}

/// The error with `q_e` (and so `q̇_e`) multiplied by `h` (Remark 1, corrected): the paper's
/// law applied to `h q_e`. `ω_e` and `Rᵀ(q_e)` do not change sign.
fn signed<T: RealField + Copy>(mut e: TrackingError<T>, h: T) -> TrackingError<T> {
    e.q_e *= h;
    e.qdot_e *= h;
    e
}

impl<T: RealField + Copy> Gsmc<T> {
    /// A GSMC; `λ` must be positive, `K_r` symmetric positive definite, and for hysteresis
    /// `0 < δ < 1`. `K_r` is symmetrized.
    pub fn new(
        model: Lagrangian<T>,
        lambda: T,
        k_r: Matrix4<T>,
        sign_mode: SignMode<T>,
    ) -> Result<Self, ParamError> {
        if !lambda.is_finite() {
            return Err(ParamError::NotFinite);
        }
        if lambda <= T::zero() {
            return Err(ParamError::NotPositive);
        }
        let k_r = crate::inertia::check_gain4(&k_r)?;
        if let SignMode::Hysteresis { delta } = sign_mode {
            if !delta.is_finite() {
                return Err(ParamError::NotFinite);
            }
            if delta <= T::zero() || delta >= T::one() {
                return Err(ParamError::NotInUnitInterval);
            }
        }
        Ok(Self {
            model,
            lambda,
            k_r,
            sign_mode,
            h: T::one(),
        })
    }

    /// The current sign `h`.
    #[must_use]
    pub fn h(&self) -> T {
        self.h
    }

    /// The sign rule applied to the measured `q0,e`: returns the new `h`.
    fn next_h(&self, q0e: T) -> T {
        match self.sign_mode {
            SignMode::None => T::one(),
            SignMode::Memoryless => {
                if q0e < T::zero() {
                    -T::one()
                } else {
                    T::one()
                }
            }
            SignMode::Hysteresis { delta } => {
                if self.h * q0e < -delta {
                    -self.h
                } else {
                    self.h
                }
            }
        }
    }

    /// eq:s1 — `s = q̇_e + λ(q0,e q_e − 1̄)` of an error (already multiplied by `h`).
    #[must_use]
    pub fn s_of(&self, e: &TrackingError<T>) -> Vector4<T> {
        e.qdot_e + (e.q_e * e.q_e[0] - identity::<T>()) * self.lambda
    }

    /// eq:CtrlS1 and eq:Tff — the applied torque for an error (already multiplied by `h`),
    /// returned with `s`.
    #[must_use]
    pub fn law(&self, e: &TrackingError<T>, omega_d_dot: &Vector3<T>) -> Command<T> {
        let lam = self.lambda;
        let (q_e, qd_e) = (e.q_e, e.qdot_e);
        let s = self.s_of(e);
        let w_r = e.w_r(&self.model.inertia);
        // D(q_e)(q0,e q̇_e + q̇0,e q_e) + C(q_e, q̇_e; w_r)(q0,e q_e − 1̄), matrix-free.
        let sliding_rate = qd_e * q_e[0] + q_e * qd_e[0];
        let offset = q_e * q_e[0] - identity::<T>();
        let model_terms = self
            .model
            .d_mul_plus_c_mul(&q_e, &sliding_rate, &qd_e, &w_r, &offset);
        let tau_bar_c = -model_terms * lam - self.k_r * s;
        let tau_c = tau_from_bar(&q_e, &tau_bar_c);
        Command {
            tau: e.applied_torque(&self.model.inertia, &tau_c, omega_d_dot),
            s,
            error: None,
        }
    }
}

impl<T: RealField + Copy> Controller<T> for Gsmc<T> {
    /// eq:CtrlS1 — updates `h` from the measured `q0,e`, then applies the law to `h q_e`.
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, desired: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &desired.q_d, &desired.omega_d);
        self.h = self.next_h(e.q_e[0]);
        let mut cmd = self.law(&signed(e, self.h), &desired.omega_d_dot);
        cmd.error = Some(e);
        cmd
    }

    /// eq:s1 with the current `h`.
    fn sliding_variable(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Vector4<T> {
        let e = TrackingError::new(q, omega, &desired.q_d, &desired.omega_d);
        self.s_of(&signed(e, self.h))
    }

    fn sign(&self) -> T {
        self.h
    }

    fn reset(&mut self) {
        self.h = T::one();
    }
}
