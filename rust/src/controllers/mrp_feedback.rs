//! MRP feedback with optional integral action (Schaub & Junkins, *Analytical Mechanics of Space
//! Systems*, AIAA, 4th ed. 2018, ch. 8, Example 8.14; the law of Basilisk's `mrpFeedback`
//! module, its `controlLawType` 0 by default):
//!
//! `σ = h q⃗_e / (1 + h q0,e)`, `h = sign(q0,e)` (the shadow set: `‖σ‖ ≤ 1`),
//! `z = K ∫σ dt + M̂ ω_e` (the integral limited entrywise to `integral_limit`),
//! `τ = −Kσ − P(ω_e + K_i z) + (v + K_i z) × (M̂ω) − M̂(ω × v − R_eᵀ ω̇_d)`.
//!
//! Written with the shared feed-forward ([`feed_forward`]) this is
//! `τ = −Kσ − P(ω_e + K_i z) + FF − (ω_e − K_i z) × (M̂ω)`: Schaub's gyroscopic term uses the
//! reference rate `v` where FF uses ω. The difference `−ω_e × M̂ω` does no work on `ω_e`
//! (`ω_eᵀ(ω_e × M̂ω) = 0`), so Schaub's Lyapunov function
//! `V = ½ ω_eᵀ M ω_e + 2K ln(1 + σᵀσ)` still has `V̇ = −ω_eᵀ P ω_e` without integral action.
//! The integral term is the only one among the laws here that rejects a constant disturbance.
//!
//! Basilisk's other options, with their meaning there:
//! - `gyroscopic = "body"` is its `controlLawType` 1: the gyroscopic term `ω × M̂ω` (the
//!   shared feed-forward's own) in place of `(v + K_i z) × M̂ω`;
//! - `known_torque` is its `knownTorquePntB_B`, a known external torque `L` the law cancels
//!   (`τ` gains `−L`);
//! - `Ki = 0` is no integral action (Basilisk: `Ki ≤ 0`), and `integral_limit = 0` holds the
//!   integral at zero (`z = M̂ ω_e` remains, with `K_i`); no limit is `None` (C: `INFINITY`);
//! - on wheels, `M̂ω` becomes `M̂ω + [G_s] h_s` in the gyroscopic term
//!   ([`Controller::command_with_momentum`]).
//!
//! The integral advances by `Δt = t − t_prev` between commands (the sample times of
//! [`Desired::t`]); the first command after a reset only records `t` (Basilisk's `dt = 0` on
//! its first update).

use geosmc_derive::Law;
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::params::Choice;
use super::sign::{self, SignMode};
use super::{Command, Controller, Desired, Diagnostics, matched};
use crate::error::{ParamError, Rule, finite_all, non_negative, positive};
use crate::fixed::{cross, mat_vec};
use crate::inertia::{Inertia, check_gain};
use crate::lanes::clamp;
use crate::s3::vec_part;
use crate::tracking::TrackingError;

/// Which rate multiplies the angular momentum in the law's gyroscopic term (Basilisk's
/// `controlLawType`).
///
/// # Examples
/// ```
/// use geosmc::controllers::mrp_feedback::Gyroscopic;
/// assert_eq!(Gyroscopic::from_name("body"), Some(Gyroscopic::Body));
/// assert_eq!(Gyroscopic::Reference.name(), "reference");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gyroscopic {
    /// `(v + K_i z) × M̂ω`, Schaub's law (Basilisk's `controlLawType` 0, the default).
    Reference,
    /// `ω × M̂ω` (Basilisk's `controlLawType` 1).
    Body,
}

impl Gyroscopic {
    /// The names, in the order of Basilisk's `controlLawType` (the C API's index).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::mrp_feedback::Gyroscopic;
    /// assert_eq!(Gyroscopic::NAMES[1], Gyroscopic::Body.name()); // controlLawType 1
    /// ```
    pub const NAMES: &'static [&'static str] = &["reference", "body"];

    /// The option named `name`.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::controllers::mrp_feedback::Gyroscopic::from_name("omega").is_none());
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "reference" => Some(Self::Reference),
            "body" => Some(Self::Body),
            _ => None,
        }
    }

    /// Its name.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::controllers::mrp_feedback::Gyroscopic::Body.name(), "body");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Reference => "reference",
            Self::Body => "body",
        }
    }
}

impl Choice for Gyroscopic {
    const NAMES: &'static [&'static str] = Self::NAMES;

    fn name(self) -> &'static str {
        Gyroscopic::name(self)
    }

    fn from_name(name: &str) -> Option<Self> {
        Gyroscopic::from_name(name)
    }
}

choice_field!(Gyroscopic);

/// The MRP feedback law with its model `M̂`, `K > 0`, `P` (3×3 SPD), an optional integral gain
/// `K_i > 0` with an optional limit, the gyroscopic option, a known external torque, the
/// shadow-set sign and the integral state.
///
/// # Examples
/// ```
/// use geosmc::{controllers::MrpFeedback, ControlLaw, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = MrpFeedback::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// // 90° about x: σ = [0.414…, 0, 0], τ = −K σ at rest.
/// let q = Vector4::new(0.5f64.sqrt(), 0.5f64.sqrt(), 0.0, 0.0);
/// let tau = c.command(&q, &Vector3::zeros(), &d).tau;
/// assert!((tau[0] + 1.2 * (2f64.sqrt() - 1.0)).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "mrp_feedback",
    class = "MRPFeedback",
    label = "MRP feedback (Schaub & Junkins; Basilisk mrpFeedback)",
    summary = "MRP feedback (Schaub & Junkins, Analytical Mechanics of \
        Space Systems, AIAA, 4th ed. 2018, ch. 8; the law of Basilisk's mrpFeedback, without \
        reaction wheels): σ = q⃗_e/(1 + q0,e) after the shadow switch, \
        τ = −Kσ − P(ω_e + Ki z) + (v + Ki z) × (M̂ω) − M̂(ω × v − R_eᵀ ω̇_d), with \
        z = K∫σ dt + M̂ ω_e when integral action is on. The integral advances by the time \
        between calls (the torque call's t; simulate passes the sample time).",
    check = Self::with_integral_checked
)]
pub struct MrpFeedback<T: SimdRealField + Copy> {
    /// The controller's model `M̂`.
    #[law(model)]
    inertia: Inertia<T>,
    /// K > 0; default matched to Table 1's GSMC, 4λK = 1.2
    #[law(param = "K", rule = positive)]
    k: T,
    /// P, symmetric positive definite (a scalar k is k·I3); default matched to Table 1's
    /// GSMC, K I3 + λ M̂
    #[law(param = "P", rule = check_gain)]
    p: Matrix3<T>,
    /// Ki > 0 turns integral action on; 0 or absent, none (Basilisk's Ki <= 0)
    #[law(param = "Ki")]
    ki: Option<T>,
    /// the limit of K∫σ dt per axis, >= 0, with Ki only; 0 holds the integral at zero
    /// (Basilisk's integralLimit = 0); absent or infinity, no limit
    #[law(param, kind = Limit)]
    integral_limit: Option<T>,
    /// the rate of the gyroscopic term: 'reference', (v + Ki z) × (M̂ω + [G_s]h_s),
    /// Basilisk's controlLawType 0; 'body', ω × (M̂ω + [G_s]h_s), its controlLawType 1
    #[law(param, default = "'reference'")]
    gyroscopic: Gyroscopic,
    /// a known external torque L the law cancels (N m, body frame; Basilisk's
    /// knownTorquePntB_B); default 0
    #[law(param, rule = finite_vector)]
    known_torque: Vector3<T>,
    /// The MRP set in use, `h = ±1` (`−1`: the shadow set).
    #[law(state, rule = Self::check_h)]
    h: T,
    /// `K ∫σ dt`, limited entrywise.
    #[law(state, rule = Self::check_integral)]
    integral: Vector3<T>,
    /// The time of the previous command, if any since the last reset (NaN in the state: none).
    #[law(state)]
    t_prev: Option<T>,
}

/// `v` if every entry is finite.
fn finite_vector<T: RealField + Copy>(v: Vector3<T>, name: &'static str) -> Result<Vector3<T>, ParamError> {
    finite_all(&v, name)
}

impl<T: RealField + Copy> MrpFeedback<T> {
    /// The law with model `M̂`, `K` and `P`, without integral action.
    ///
    /// # Errors
    /// `K` not finite or not positive; `P` not finite, symmetric or positive definite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::MrpFeedback, Inertia};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(MrpFeedback::new(m, -1.0, Matrix3::identity()).unwrap_err().param, "K");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, k: T, p: Matrix3<T>) -> Result<Self, ParamError> {
        Ok(Self {
            inertia,
            k: positive(k, "K")?,
            p: check_gain(p, "P")?,
            ..Self::table1(inertia)
        })
    }

    /// The same law with integral action of gain `K_i` (`Ki`), its integral `K ∫σ dt` limited
    /// entrywise to `±limit` (`integral_limit`; `None` or `+∞`: no limit; `0` holds it at
    /// zero, as Basilisk's `integralLimit = 0`), starting from zero. `K_i = 0` is no integral
    /// action (Basilisk's `Ki ≤ 0`), and then no limit may be given.
    ///
    /// # Errors
    /// `Ki` finite and non-negative; `integral_limit` non-negative (not NaN), and only with
    /// `Ki > 0`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::MrpFeedback, ControlLaw, Inertia};
    /// let c = MrpFeedback::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert_eq!(c.with_integral(0.01, Some(0.5))?.integral_limit(), Some(0.5));
    /// assert_eq!(c.with_integral(0.01, Some(f64::INFINITY))?.integral_limit(), None);
    /// assert_eq!(c.with_integral(0.01, Some(0.0))?.integral_limit(), Some(0.0)); // held at 0
    /// assert_eq!(c.with_integral(0.0, None)?.ki(), None); // no integral action
    /// assert_eq!(c.with_integral(-0.01, None).unwrap_err().param, "Ki");
    /// assert_eq!(c.with_integral(0.0, Some(0.5)).unwrap_err().param, "integral_limit");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_integral(mut self, ki: T, limit: Option<T>) -> Result<Self, ParamError> {
        self.ki = Some(ki);
        self.integral_limit = limit;
        self.with_integral_checked()
    }

    /// Integral action as the parameters `Ki` and `integral_limit` ask for it (the checks of
    /// [`MrpFeedback::with_integral`]; `integral_limit` without `Ki` is `Ki = 0`).
    fn with_integral_checked(mut self) -> Result<Self, ParamError> {
        let (ki, limit) = (self.ki, self.integral_limit);
        let ki = non_negative(ki.or(limit.map(|_| T::zero())).unwrap_or(T::zero()), "Ki")?;
        let limit = match limit {
            Some(l) if l > T::zero() && !l.is_finite() => None,
            Some(l) => Some(non_negative(l, "integral_limit")?),
            None => None,
        };
        self.ki = (ki > T::zero()).then_some(ki);
        if self.ki.is_none() && limit.is_some() {
            let rule = Rule::OnlyWith("integral action (Ki > 0)");
            return Err(ParamError::new("integral_limit", rule));
        }
        self.integral_limit = limit;
        self.integral = Vector3::zeros();
        self.t_prev = None;
        Ok(self)
    }

    /// The same law with the gyroscopic option `gyroscopic` (Basilisk's `controlLawType`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::{mrp_feedback::Gyroscopic, MrpFeedback};
    /// use geosmc::{ControlLaw, Inertia};
    /// let c = MrpFeedback::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert_eq!(c.with_gyroscopic(Gyroscopic::Body).gyroscopic(), Gyroscopic::Body);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_gyroscopic(mut self, gyroscopic: Gyroscopic) -> Self {
        self.gyroscopic = gyroscopic;
        self
    }

    /// The same law cancelling the known external torque `torque` (N m, body frame;
    /// Basilisk's `knownTorquePntB_B`).
    ///
    /// # Errors
    /// `known_torque` must be finite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::MrpFeedback;
    /// use geosmc::{ControlLaw, Inertia};
    /// use nalgebra::Vector3;
    /// let c = MrpFeedback::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert_eq!(*c.with_known_torque(Vector3::x())?.known_torque(), Vector3::x());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_known_torque(mut self, torque: Vector3<T>) -> Result<Self, ParamError> {
        self.known_torque = finite_all(&torque, "known_torque")?;
        Ok(self)
    }

    /// Matched to Table 1's GSMC ([`matched`]): `K = 4λK = 1.2`, `P = K I3 + λ M̂`, no
    /// integral action.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{controllers::MrpFeedback, Inertia};
    /// let c = MrpFeedback::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert!((c.k() - 1.2).abs() < 1e-15 && c.ki().is_none()); // 4 λ K
    /// assert_eq!(*c.integral(), nalgebra::Vector3::zeros());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            inertia,
            k: matched::attitude_gain(4.0),
            p: matched::rate_gain(&inertia),
            ki: None,
            integral_limit: None,
            gyroscopic: Gyroscopic::Reference,
            known_torque: Vector3::zeros(),
            h: T::one(),
            integral: Vector3::zeros(),
            t_prev: None,
        }
    }

    /// `h` as a restored state: `±1`.
    fn check_h(&self, h: T, name: &'static str) -> Result<T, ParamError> {
        sign::check_h(SignMode::Memoryless, h, name)
    }

    /// The integral as a restored state: finite.
    fn check_integral(&self, v: Vector3<T>, name: &'static str) -> Result<Vector3<T>, ParamError> {
        finite_vector(v, name)
    }
}

/// The law at any width: at `L` lanes, lane `i` is the controller of run `i`.
impl<T: SimdRealField + Copy> MrpFeedback<T> {
    /// σ of an error for the sign `h` (the shadow set for `h = −1`): `‖σ‖ ≤ 1` when
    /// `h q0,e ≥ 0`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::MrpFeedback;
    /// use geosmc::TrackingError;
    /// use nalgebra::{Vector3, Vector4};
    /// let one = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let e = TrackingError::new(&Vector4::new(0.0, 1.0, 0.0, 0.0), &Vector3::zeros(), &one, &Vector3::zeros());
    /// assert_eq!(MrpFeedback::sigma(&e, 1.0), Vector3::new(1.0, 0.0, 0.0)); // 180°: ‖σ‖ = 1
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn sigma(e: &TrackingError<T>, h: T) -> Vector3<T> {
        vec_part(&e.q_e) * h / (T::one() + h * e.q_e[0])
    }
}

impl<T: SimdRealField + Copy> Controller<T> for MrpFeedback<T> {
    /// Picks the MRP set from the measured `q0,e`, advances the integral, then
    /// `τ = −Kσ − P(ω_e + K_i z) + FF − (ω_e − K_i z) × (M̂ω)`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        self.torque(q, omega, None, d)
    }

    /// With wheels, Basilisk's gyroscopic term `(v + K_i z) × (M̂ω + [G_s] h_s)`: the law's
    /// torque plus `(v + K_i z) × momentum` (not `ω × momentum`, the other laws' term).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command_with_momentum(
        &mut self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        momentum: &Vector3<T>,
        d: &Desired<T>,
    ) -> Command<T> {
        self.torque(q, omega, Some(momentum), d)
    }

    /// The MRP set in use (`h = −1`: the shadow set); the law has no sliding variable.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics {
            s: None,
            h: Some(self.h),
        }
    }

    /// Back to the primary set, a zero integral and no previous sample.
    fn reset(&mut self) {
        self.h = T::one();
        self.integral = Vector3::zeros();
        self.t_prev = None;
    }
}

impl<T: SimdRealField + Copy> MrpFeedback<T> {
    /// The law's torque, with the wheels' momentum if the body carries wheels.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn torque(
        &mut self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        momentum: Option<&Vector3<T>>,
        d: &Desired<T>,
    ) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let h = sign::next(SignMode::Memoryless, T::one(), self.h, e.q_e[0]);
        self.h = h;
        let sigma = Self::sigma(&e, h);
        let m = self.inertia.matrix();
        let m_omega = mat_vec(m, omega);
        // z = K ∫σ dt + M̂ ω_e, with K_i applied (zero without integral action).
        let ki_z = match self.ki {
            Some(ki) => {
                let dt = self
                    .t_prev
                    .map_or(T::zero(), |t0| (d.t - t0).simd_max(T::zero()));
                self.integral += sigma * (self.k * dt);
                if let Some(limit) = self.integral_limit {
                    self.integral = self.integral.map(|x| clamp(x, -limit, limit));
                }
                (self.integral + mat_vec(m, &e.omega_e)) * ki
            }
            None => Vector3::new(T::zero(), T::zero(), T::zero()),
        };
        self.t_prev = Some(d.t);
        let mut tau = -sigma * self.k - mat_vec(&self.p, &(e.omega_e + ki_z))
            + feed_forward(&self.inertia, omega, &e, &d.omega_d_dot);
        // The gyroscopic term's rate: FF has ω × M̂ω; Schaub's law uses v + K_i z.
        let rate = match self.gyroscopic {
            Gyroscopic::Reference => {
                tau -= cross(&(e.omega_e - ki_z), &m_omega);
                e.v + ki_z
            }
            Gyroscopic::Body => *omega,
        };
        if let Some(wheels) = momentum {
            tau += cross(&rate, wheels);
        }
        tau -= self.known_torque;
        Command {
            tau,
            diagnostics: Some(Diagnostics { s: None, h: Some(h) }),
            error: Some(e),
        }
    }
}
