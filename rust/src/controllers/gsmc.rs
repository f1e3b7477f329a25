//! The geometric sliding-mode controller (GSMC) of §4.2, eq:s1 and eq:CtrlS1.
//!
//! On the error model eq:ER-model (with the controller's inertia model `M̂`):
//! `s = q̇_e + λ(q0,e q_e − 1̄)`,
//! `τ̄_c = −λ(D(q_e)(q0,e q̇_e + q̇0,e q_e) + C(q_e, q̇_e; w_r)(q0,e q_e − 1̄)) − K_r s`,
//! `τ_c = 2 Jᵀ(q_e) τ̄_c`, and the applied torque from eq:Tff:
//! `τ = τ_c − (M̂ v) × v + M̂ Rᵀ(q_e) ω̇_d`, `v = Rᵀ(q_e) ω_d`.
//!
//! With a [`SignMode`] other than `None` the law is applied to `h q_e` (Remark 1, corrected
//! in `docs/decisions.md`; see [`sign`]).

use geosmc_derive::Law;
use nalgebra::{Matrix4, RealField, SimdRealField, Vector3, Vector4, convert};

use super::sign::{self, SignMode};
use super::{Command, Controller, Desired, Diagnostics};
use crate::error::{ParamError, in_open_unit_interval, positive};
use crate::fixed::{add, mat_vec, neg, scale, sub};
use crate::inertia::{Inertia, check_gain};
use crate::lagrange::{Lagrangian, tau_from_bar};
use crate::s3::identity;
use crate::tracking::TrackingError;

/// The GSMC with its model (`M̂`, `m0`), `λ`, `K_r` and the sign state `h`.
///
/// # Examples
/// ```
/// use geosmc::{Controller, Desired, Gsmc, Inertia, Lagrangian};
/// use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
/// let model = Lagrangian::new(Inertia::new(Matrix3::identity() * 6.0)?, 6.0)?;
/// let mut gsmc = Gsmc::new(model, 0.1, Matrix4::identity() * 3.0)?;
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let q = Vector4::new(0.0, 1.0, 0.0, 0.0); // half a turn about x
/// let cmd = gsmc.command(&q, &Vector3::zeros(), &d);
/// assert!(cmd.tau[0] < 0.0); // it turns back about x
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "gsmc",
    class = "GSMC",
    label = "GSMC (eq:CtrlS1)",
    summary = "The geometric sliding-mode controller (GSMC), eq:s1 and \
        eq:CtrlS1, with eq:Tff for the applied torque."
)]
pub struct Gsmc<T: SimdRealField + Copy> {
    /// the model's m0, in [λmin(M̂), λmax(M̂)] (lem2); default Table 1's 6, clamped into the
    /// range
    #[law(model, param = "m0")]
    model: Lagrangian<T>,
    /// λ > 0 (Table 1's 0.1)
    #[law(param = "lam", default = "0.1", rule = positive)]
    lambda: T,
    /// K_r, symmetric positive definite (a scalar k is k·I4); default Table 1's 3·I4
    #[law(param, rule = check_gain)]
    k_r: Matrix4<T>,
    /// 'none' (the paper's law, target +1̄), 'memoryless' (Remark 1 corrected: h = sign(q0,e))
    /// or 'hysteresis' (h flips only when h·q0,e < −hysteresis)
    #[law(param, default = "'none'")]
    sign_mode: SignMode,
    /// the hysteresis width δ, in (0, 1)
    #[law(param, default = "0.1", rule = in_open_unit_interval)]
    hysteresis: T,
    /// The current sign `h`, `±1` (always `+1` in the paper's mode).
    #[law(state, rule = Self::check_h)]
    h: T,
}

/// The error with `q_e` (and so `q̇_e`) multiplied by `h` (Remark 1, corrected): the paper's
/// law applied to `h q_e`. `ω_e` and `Rᵀ(q_e)` do not change sign.
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
fn signed<T: SimdRealField + Copy>(mut e: TrackingError<T>, h: T) -> TrackingError<T> {
    e.q_e = scale(&e.q_e, h);
    e.qdot_e = scale(&e.qdot_e, h);
    e
}

impl<T: RealField + Copy> Gsmc<T> {
    /// The paper's GSMC (sign mode `None`): `λ` (`lam`) positive, `K_r` (`k_r`) symmetric
    /// positive definite (symmetrized).
    ///
    /// # Errors
    /// `lam` not finite or not positive; `k_r` not finite, symmetric or positive definite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Gsmc, Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Matrix4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::identity() * 6.0)?, 6.0)?;
    /// assert!(Gsmc::new(model, 0.1, Matrix4::identity() * 3.0).is_ok());
    /// assert_eq!(Gsmc::new(model, 0.0, Matrix4::identity()).unwrap_err().param, "lam");
    /// assert_eq!(Gsmc::new(model, 0.1, -Matrix4::identity()).unwrap_err().param, "k_r");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(model: Lagrangian<T>, lambda: T, k_r: Matrix4<T>) -> Result<Self, ParamError> {
        Ok(Self {
            model,
            lambda: positive(lambda, "lam")?,
            k_r: check_gain(k_r, "k_r")?,
            ..Self::table1(*model.inertia())
        })
    }

    /// The same controller with another sign rule and hysteresis width δ (`hysteresis`),
    /// starting at `h = +1`.
    ///
    /// # Errors
    /// `hysteresis` must lie in (0, 1), whatever the mode.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Gsmc, Inertia, Lagrangian, SignMode};
    /// use nalgebra::{Matrix3, Matrix4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::identity() * 6.0)?, 6.0)?;
    /// let g = Gsmc::new(model, 0.1, Matrix4::identity() * 3.0)?.with_sign_mode(SignMode::Hysteresis, 0.2)?;
    /// assert_eq!(g.sign_mode(), SignMode::Hysteresis);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_sign_mode(mut self, mode: SignMode, delta: T) -> Result<Self, ParamError> {
        self.hysteresis = in_open_unit_interval(delta, "hysteresis")?;
        self.sign_mode = mode;
        self.h = T::one();
        Ok(self)
    }

    /// Table 1: `m0 = 6` (clamped into `[λmin(M̂), λmax(M̂)]`), `λ = 0.1`, `K_r = 3 I4`, the
    /// paper's sign (`None`) with δ = 0.1.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Gsmc, Inertia, SignMode};
    /// use nalgebra::Matrix4;
    /// let g = Gsmc::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity() * 6.0)?);
    /// assert_eq!((g.model().m0(), g.lambda(), *g.k_r()), (6.0, 0.1, Matrix4::identity() * 3.0));
    /// assert_eq!((g.sign_mode(), g.hysteresis(), g.h()), (SignMode::None, 0.1, 1.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            model: Lagrangian::clamped(inertia, convert(6.0)),
            lambda: convert(0.1),
            k_r: Matrix4::identity() * convert::<f64, T>(3.0),
            sign_mode: SignMode::None,
            hysteresis: convert(0.1),
            h: T::one(),
        }
    }

    /// `h` as a restored state: `+1`, or `−1` in a mode that switches.
    fn check_h(&self, h: T, name: &'static str) -> Result<T, ParamError> {
        sign::check_h(self.sign_mode, h, name)
    }
}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i` (its own `M̂`,
/// `m0`, gains and `h`; one sign mode for all).
impl<T: SimdRealField + Copy> Gsmc<T> {
    /// eq:s1 — `s = q̇_e + λ(q0,e q_e − 1̄)` of an error (already multiplied by `h`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{ControlLaw, Gsmc, Inertia, TrackingError};
    /// use nalgebra::{Vector3, Vector4};
    /// let g = Gsmc::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let e = TrackingError::new(&q, &Vector3::zeros(), &q, &Vector3::zeros());
    /// assert_eq!(g.s_of(&e), Vector4::zeros()); // the identity lies on H
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn s_of(&self, e: &TrackingError<T>) -> Vector4<T> {
        // q̇_e + (q0,e q_e − 1̄) λ
        add(&e.qdot_e, &scale(&sub(&scale(&e.q_e, e.q_e[0]), &identity()), self.lambda))
    }

    /// eq:CtrlS1 and eq:Tff — the applied torque for an error (already multiplied by `h`),
    /// returned with `s`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{ControlLaw, Gsmc, Inertia, TrackingError};
    /// use nalgebra::{Vector3, Vector4};
    /// let g = Gsmc::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let e = TrackingError::new(&q, &Vector3::zeros(), &q, &Vector3::zeros());
    /// let (tau, s) = g.law(&e, &Vector3::zeros());
    /// assert_eq!((tau, s), (Vector3::zeros(), Vector4::zeros()));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn law(&self, e: &TrackingError<T>, omega_d_dot: &Vector3<T>) -> (Vector3<T>, Vector4<T>) {
        let lam = self.lambda;
        let (q_e, qd_e) = (e.q_e, e.qdot_e);
        let s = self.s_of(e);
        let w_r = e.w_r(self.model.inertia());
        // D(q_e)(q0,e q̇_e + q̇0,e q_e) + C(q_e, q̇_e; w_r)(q0,e q_e − 1̄), matrix-free.
        // q̇_e q0,e + q_e q̇0,e and q_e q0,e − 1̄ (`fixed`'s operators: module doc).
        let sliding_rate = add(&scale(&qd_e, q_e[0]), &scale(&q_e, qd_e[0]));
        let offset = sub(&scale(&q_e, q_e[0]), &identity());
        let model_terms = self
            .model
            .d_mul_plus_c_mul(&q_e, &sliding_rate, &qd_e, &w_r, &offset);
        // τ̄_c = −(model terms) λ − K_r s
        let tau_bar_c = sub(&scale(&neg(&model_terms), lam), &mat_vec(&self.k_r, &s));
        let tau_c = tau_from_bar(&q_e, &tau_bar_c);
        (
            e.applied_torque(self.model.inertia(), &tau_c, omega_d_dot),
            s,
        )
    }
}

impl<T: SimdRealField + Copy> Controller<T> for Gsmc<T> {
    /// eq:CtrlS1 — updates `h` from the measured `q0,e`, then applies the law to `h q_e`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, desired: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &desired.q_d, &desired.omega_d);
        let h = sign::next(self.sign_mode, self.hysteresis, self.h, e.q_e[0]);
        self.h = h;
        let (tau, s) = self.law(&signed(e, h), &desired.omega_d_dot);
        Command {
            tau,
            diagnostics: Some(Diagnostics {
                s: Some(s),
                h: Some(h),
            }),
            error: Some(e),
        }
    }

    /// eq:s1 with the current `h`.
    fn diagnostics(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Diagnostics<T> {
        let e = TrackingError::new(q, omega, &desired.q_d, &desired.omega_d);
        let h = self.h;
        Diagnostics {
            s: Some(self.s_of(&signed(e, h))),
            h: Some(h),
        }
    }

    fn reset(&mut self) {
        self.h = T::one();
    }
}
