//! Attitude controllers: the interface the closed loop calls ([`Controller`]), what every law
//! of the registry offers besides ([`ControlLaw`]), and the registry ([`AnyController`]).
//!
//! A controller holds its own model `M̂` of the inertia, which may differ from the plant's.
//! A measurement `(q, ω)` and the reference `(q_d, ω_d, ω̇_d)` go in, a body torque comes
//! out; a call never allocates and never panics.
//!
//! # Adding a controller
//! 1. Its file `rust/src/controllers/<name>.rs`: a struct with `#[derive(Law)]`
//!    ([`geosmc_derive::Law`]) whose fields say what they are, once: `#[law(model)]` for
//!    `M̂`, `#[law(param, rule = …)]` for each constructor parameter (its doc comment is the
//!    parameter's documentation in every API), `#[law(state)]` for internal state; and on
//!    the struct its name, class, label and summary. The derive writes the law at another
//!    SIMD width (the batch engine's lanes), in another precision (`Cast`, the `f32` Monte
//!    Carlo), an accessor per field, and [`ControlLaw`] (its `PARAMS`, `from_params`,
//!    `visit_params`, `visit_state`, `set_state`, `inertia`, `with_inertia`). The file
//!    keeps the math: [`Controller`] (the equations, cited, written over `SimdRealField`
//!    with branches as lane masks, see [`lanes`](crate::lanes)), an inherent `table1` (the
//!    default gains) and the rules. The Python class and the C constructors are generated
//!    from its parameters (`python scripts/generate_laws.py`, then
//!    `scripts/embedded.sh --header`; tests fail while either is stale).
//! 2. One line `<name>::<Type>,` in the `registry!` below. That line declares the module
//!    and adds the law to [`AnyController`], which the closed loop, Monte Carlo, the Python
//!    bindings and the benches all dispatch through, and to [`AnyLanes`], the registry at a
//!    SIMD width, through which the batch engine's one loop per (width, instruction set,
//!    precision) runs it.
//! 3. Its tests. The contract suites (`tests/rust/contract.rs`, `tests/test_contract.py`) already
//!    run over every name of the registry.

use core::fmt::Debug;

use nalgebra::{Matrix3, Matrix4, RealField, SimdRealField, Vector3, Vector4};

use crate::error::ParamError;
use crate::inertia::Inertia;
use crate::precision::Cast;
use crate::tracking::TrackingError;
use params::{Args, LawInfo, Param};

#[macro_use]
mod registry;
pub mod feedback;
pub mod feedforward;
pub mod matched;
#[macro_use]
pub mod params;
pub mod sign;

registry! {
    /// The geometric sliding-mode controller (eq:CtrlS1).
    gsmc::Gsmc,
    /// The Euclidean sliding-mode baseline (eq:s0), a reconstruction.
    euclidean_smc::EuclideanSmc,
    /// Quaternion PD with feed-forward (Wen & Kreutz-Delgado 1991).
    quaternion_pd::QuaternionPd,
    /// Hysteretic hybrid quaternion feedback (Mayhew, Sanfelice & Teel 2011).
    hybrid_quaternion::HybridQuaternion,
    /// Geometric tracking on SO(3) (Lee 2011).
    geometric_so3::GeometricSo3,
    /// MRP feedback with optional integral action (Schaub & Junkins; Basilisk).
    mrp_feedback::MrpFeedback,
}

/// The desired motion at one instant: `q_d`, `ω_d` and `ω̇_d` (§4.1), and the instant `t`.
///
/// # Examples
/// ```
/// use geosmc::Desired;
/// use nalgebra::{Vector3, Vector4};
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::z(), Vector3::zeros(), 0.0);
/// assert_eq!(d.omega_d[2], 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Desired<T: SimdRealField + Copy> {
    /// Desired attitude `q_d ∈ S³`.
    pub q_d: Vector4<T>,
    /// Desired body rate `ω_d` (rad/s).
    pub omega_d: Vector3<T>,
    /// Its derivative `ω̇_d` (rad/s²).
    pub omega_d_dot: Vector3<T>,
    /// The time of the sample (s). Only a law with integral action uses it: its integral
    /// advances by the time since the previous command.
    pub t: T,
}

impl<T: SimdRealField + Copy> Desired<T> {
    /// The desired motion `(q_d, ω_d, ω̇_d)` at time `t`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Desired;
    /// use nalgebra::{Vector3, Vector4};
    /// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 2.5);
    /// assert_eq!(d.t, 2.5);
    /// ```
    #[must_use]
    pub fn new(q_d: Vector4<T>, omega_d: Vector3<T>, omega_d_dot: Vector3<T>, t: T) -> Self {
        Self {
            q_d,
            omega_d,
            omega_d_dot,
            t,
        }
    }
}

/// What a controller reports about a sample besides the torque. Each entry is present only
/// for the laws that have it: a PD law has no sliding variable, a law without switching has
/// no sign.
///
/// # Examples
/// ```
/// use geosmc::Diagnostics;
/// let d = Diagnostics::<f64>::default();
/// assert_eq!((d.s, d.h), (None, None));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnostics<T: SimdRealField + Copy> {
    /// The sliding variable in ℝ⁴ (eq:s1 for the GSMC, eq:s0 for the baseline).
    pub s: Option<Vector4<T>>,
    /// The sign `h ∈ {+1, −1}` the law applies to `q_e` after this sample.
    pub h: Option<T>,
}

impl<T: SimdRealField + Copy> Diagnostics<T> {
    /// Lane `lane` of diagnostics of `L` runs.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Diagnostics;
    /// use simba::simd::AutoF64x2;
    /// let d = Diagnostics { s: None, h: Some(AutoF64x2::new(1.0, -1.0)) };
    /// assert_eq!(d.lane(1).h, Some(-1.0));
    /// ```
    #[must_use]
    pub fn lane(&self, lane: usize) -> Diagnostics<T::Element>
    where
        T::Element: SimdRealField + Copy,
    {
        Diagnostics {
            s: self.s.map(|s| crate::lanes::extract(&s, lane)),
            h: self.h.map(|h| h.extract(lane)),
        }
    }
}

impl<T: SimdRealField + Copy> Default for Diagnostics<T> {
    fn default() -> Self {
        Self { s: None, h: None }
    }
}

/// What a controller computes in one call.
///
/// # Examples
/// ```
/// use geosmc::{AnyController, Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut c = AnyController::table1("gsmc", Inertia::new(Matrix3::identity() * 6.0)?).unwrap();
/// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
/// let d = Desired::new(q, Vector3::zeros(), Vector3::zeros(), 0.0);
/// let cmd = c.command(&q, &Vector3::zeros(), &d);
/// assert_eq!(cmd.tau, Vector3::zeros()); // at rest on the reference
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<T: SimdRealField + Copy> {
    /// The body torque `τ` to apply (N m).
    pub tau: Vector3<T>,
    /// The diagnostics of the measurement, if the law formed them on the way (then the
    /// closed loop does not ask [`Controller::diagnostics`] again).
    pub diagnostics: Option<Diagnostics<T>>,
    /// The tracking error (eq:qErr, eq:qErrp) of the measurement, if the law formed it; the
    /// closed loop reuses it when the measurement is the true state.
    pub error: Option<TrackingError<T>>,
}

/// A tracking controller, as the closed loop sees it.
///
/// # Examples
/// ```
/// use geosmc::{Command, Controller, Desired, Diagnostics};
/// use nalgebra::{Vector3, Vector4};
/// /// A rate damper: τ = −k ω.
/// struct Damper(f64);
/// impl Controller<f64> for Damper {
///     fn command(&mut self, _q: &Vector4<f64>, w: &Vector3<f64>, _d: &Desired<f64>) -> Command<f64> {
///         Command { tau: -w * self.0, diagnostics: None, error: None }
///     }
///     fn diagnostics(&self, _q: &Vector4<f64>, _w: &Vector3<f64>, _d: &Desired<f64>) -> Diagnostics<f64> {
///         Diagnostics::default()
///     }
///     fn reset(&mut self) {}
/// }
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// assert_eq!(Damper(2.0).command(&d.q_d, &Vector3::x(), &d).tau, Vector3::new(-2.0, 0.0, 0.0));
/// ```
pub trait Controller<T: SimdRealField + Copy> {
    /// The torque for the measurement `(q, ω)` and the reference. It may update the internal
    /// state (a sign `h`), so it is called once per control sample.
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, desired: &Desired<T>) -> Command<T>;

    /// The torque when the body carries reaction wheels whose measured momentum is
    /// `momentum = Σ h_s,i ĝᵢ`, `h_s,i = J_s,i (ĝᵢᵀ ω + Ωᵢ)` (body frame, N m s).
    ///
    /// **The wheels' term.** With wheels, Euler's equation of the hub becomes
    /// `[I_RW] ω̇ = ([I_RW] ω + Σ h_s,i ĝᵢ) × ω + τ` (Schaub & Junkins §4.5;
    /// [`WheeledBody::rates`](crate::actuators::wheels::WheeledBody::rates)): the
    /// wheels add the known torque `(Σ h_s,i ĝᵢ) × ω` to the rigid body's, and `[I_RW]` takes
    /// the place of `M`. Adding `ω × Σ h_s,i ĝᵢ` to any law's torque cancels that term
    /// exactly, so the closed loop's error dynamics are the law's own. For the laws with
    /// the shared feed-forward this turns its gyroscopic term into Basilisk's
    /// `ω × (M̂ω + [G_s] h_s)` ([`feedforward`]). For the GSMC and the baseline the torque
    /// enters the error model on S³ only through `τ = 2Jᵀ(q_e) τ̄_c` (eq:ER-model), so the
    /// cancelled term leaves eq:ER-model, and with it thm1's argument, as the paper writes
    /// them, with `M̂` standing for `[I_RW]`.
    ///
    /// The default adds `ω × momentum` to [`Controller::command`]'s torque; a law whose
    /// gyroscopic term is not `ω × M̂ω` (MRP feedback) writes its own.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{AnyController, Controller, Desired, Inertia};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut c = AnyController::table1("gsmc", Inertia::new(Matrix3::identity() * 6.0)?).unwrap();
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let d = Desired::new(q, Vector3::zeros(), Vector3::zeros(), 0.0);
    /// let (w, h) = (Vector3::new(0.0, 0.0, 0.1), Vector3::new(0.5, 0.0, 0.0));
    /// let plain = c.command(&q, &w, &d).tau;
    /// let wheeled = c.command_with_momentum(&q, &w, &h, &d).tau;
    /// assert!((wheeled - plain - w.cross(&h)).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command_with_momentum(
        &mut self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        momentum: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Command<T> {
        let mut cmd = self.command(q, omega, desired);
        cmd.tau += crate::fixed::cross(omega, momentum);
        cmd
    }

    /// The diagnostics at `(q, ω)` with the current internal state, without changing it
    /// (the closed loop evaluates the true state beside the measured one).
    fn diagnostics(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        desired: &Desired<T>,
    ) -> Diagnostics<T>;

    /// Returns the controller to its initial internal state.
    fn reset(&mut self);
}

/// Work to do with a law of the registry as its concrete type ([`AnyController::visit`]).
///
/// # Examples
/// ```
/// use geosmc::{AnyController, ControlLaw, Inertia, LawVisitor};
/// /// The label of a law.
/// struct Label;
/// impl LawVisitor<f64> for Label {
///     type Output = &'static str;
///     fn visit<L: ControlLaw<f64>>(self, _law: &mut L) -> &'static str { L::LABEL }
/// }
/// let mut c = AnyController::table1("gsmc", Inertia::new(nalgebra::Matrix3::identity())?).unwrap();
/// assert!(c.visit(Label).starts_with("GSMC"));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait LawVisitor<T: RealField + Copy> {
    /// What the work returns.
    type Output;
    /// Does the work with `law`.
    fn visit<L: ControlLaw<T>>(self, law: &mut L) -> Self::Output;
}

/// A named value a law reports: a gain, or a variable of its internal state.
///
/// # Examples
/// ```
/// use geosmc::{AnyController, Inertia, Value};
/// let c = AnyController::table1("gsmc", Inertia::new(nalgebra::Matrix3::identity() * 6.0)?).unwrap();
/// let mut lam = None;
/// c.visit_params(&mut |name, value| if name == "lam" { lam = Some(value) });
/// assert_eq!(lam, Some(Value::Scalar(0.1)));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value<T: RealField + Copy> {
    /// A scalar.
    Scalar(T),
    /// A 3-vector.
    Vector3(Vector3<T>),
    /// A 3×3 matrix.
    Matrix3(Matrix3<T>),
    /// A 4×4 matrix.
    Matrix4(Matrix4<T>),
    /// One of a fixed set of names (a mode).
    Text(&'static str),
}

/// What every law of the registry offers besides the closed loop's [`Controller`]: its name,
/// its standard gains, its model `M̂`, a rebuild with another model, and its parameters and
/// state as named values (what Python's `params`, `repr` and pickling are built from).
///
/// # Examples
/// ```
/// use geosmc::{ControlLaw, Gsmc, Inertia};
/// use nalgebra::Matrix3;
/// let m_hat = Inertia::new(Matrix3::identity() * 6.0)?;
/// let c = Gsmc::<f64>::table1(m_hat);
/// assert_eq!(Gsmc::<f64>::NAME, "gsmc");
/// let bigger = c.with_inertia(m_hat.scaled(1.3)?);
/// assert!((bigger.inertia().lambda_max() - 7.8).abs() < 1e-12);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait ControlLaw<T: RealField + Copy>:
    Controller<T> + Clone + PartialEq + Debug + Cast
{
    /// The name in the registry and in the API (`"gsmc"`).
    const NAME: &'static str;
    /// A label for plots and tables (`"GSMC (eq:CtrlS1)"`).
    const LABEL: &'static str;
    /// The class name in Python (`"GSMC"`).
    const CLASS: &'static str;
    /// What the law is and computes, with its source: the first paragraph of its generated
    /// Python class and C constructors.
    const SUMMARY: &'static str;
    /// Its constructor parameters after the model, in constructor order: what the
    /// generated Python class and C constructors take ([`params`]).
    const PARAMS: &'static [Param];

    /// The law with model `inertia` and the parameters `args` (each of [`ControlLaw::PARAMS`]
    /// at most once; an absent one takes its default). Every API builds a law with this.
    ///
    /// # Errors
    /// A parameter that breaks its rule, or of the wrong kind.
    fn from_params(inertia: Inertia<T>, args: &Args<'_, T>) -> Result<Self, ParamError>;

    /// The law with model `inertia` and the gains its name stands for (the paper's Table 1).
    fn table1(inertia: Inertia<T>) -> Self;

    /// The controller's model `M̂`.
    fn inertia(&self) -> &Inertia<T>;

    /// The same law with another model `M̂` (the uncertain scenarios and Monte Carlo's
    /// per-run models); the gains and the internal state are kept.
    #[must_use]
    fn with_inertia(&self, inertia: Inertia<T>) -> Self;

    /// The same law at width `W` (the batch engine's SIMD lanes, `W::Element = T`).
    type Lanes<W: SimdRealField<Element = T> + Copy>: Controller<W>;

    /// `W::LANES` controllers of this law side by side: lane `i` computes exactly what
    /// `lanes[i]` computes alone. `None` unless there is one controller per lane and they
    /// share what is not per-lane state (the sign mode).
    fn lanes<W: SimdRealField<Element = T> + Copy>(lanes: &[Self]) -> Option<Self::Lanes<W>>;

    /// Calls `visit` with each parameter except the model, by its API name, in the order of
    /// the API's constructor.
    fn visit_params(&self, visit: &mut dyn FnMut(&'static str, Value<T>));

    /// Calls `visit` with each internal state variable (none by default).
    fn visit_state(&self, _visit: &mut dyn FnMut(&'static str, Value<T>)) {}

    /// Restores one internal state variable, as [`ControlLaw::visit_state`] reported it.
    ///
    /// # Errors
    /// The name must be one of the law's state variables and the value valid for it.
    fn set_state(&mut self, _name: &str, _value: Value<T>) -> Result<(), ParamError> {
        Err(ParamError::new("state", crate::error::Rule::Unknown))
    }
}
