//! Bindings of the Lagrangian model, the plant and the tracking error
//! (`geosmc.dynamics`, `geosmc.RigidBody`): conversion and validation only.

use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use super::convert::{Real, inertia, out_mat, out_vec, quat, value_error, vec3, vec4};
use geosmc::error::positive;
use geosmc::lagrange::Lagrangian;
use geosmc::lagrange::tau_bar;
use geosmc::plant::{euler_dynamics, kinematics};
use geosmc::tracking::TrackingError as CoreError;
use geosmc::ts3::Ts3;
use geosmc::{lagrange, plant, tracking};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;
type Arr2<'py> = Bound<'py, PyArray2<f64>>;

/// eq:Dq: D(q) = J(q) M Jᵀ(q) + m0 q qᵀ (4×4). q is normalized; inertia must be symmetric
/// positive definite and m0 in [λmin(M), λmax(M)] (lem2).
#[pyfunction]
fn inertia_matrix<'py>(
    q: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    m0: Real,
) -> PyResult<Arr2<'py>> {
    let q = quat(q, "q")?;
    let model =
        Lagrangian::new(self::inertia(inertia, "inertia")?, m0.get("m0")?).map_err(value_error)?;
    out_mat(inertia.py(), &model.d(&q))
}

/// eq:Cqqp: C(q, q̇; h) = −J(q) h^ Jᵀ(q) − D(q) Q(q̇) Qᵀ(q) (4×4). h defaults to M ω with
/// ω = 2 Jᵀ(q) q̇ (the plant); pass h = w_r for the error model (eq:Cveps). q is normalized.
#[pyfunction]
#[pyo3(signature = (q, qdot, inertia, m0, h=None))]
fn coriolis_matrix<'py>(
    q: &Bound<'py, PyAny>,
    qdot: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    m0: Real,
    h: Option<&Bound<'py, PyAny>>,
) -> PyResult<Arr2<'py>> {
    let q = quat(q, "q")?;
    let qd = vec4(qdot, "qdot")?;
    let model =
        Lagrangian::new(self::inertia(inertia, "inertia")?, m0.get("m0")?).map_err(value_error)?;
    let c = match h {
        Some(h) => model.c(&q, &qd, &vec3(h, "h")?),
        None => model.c_plant(&q, &qd),
    };
    out_mat(inertia.py(), &c)
}

/// eq:KinQ, eq:DynB: the right-hand side (q̇, ω̇) of Euler's equations,
/// q̇ = ½ J(q) ω, M ω̇ = (M ω)^ ω + τ. q is normalized.
#[pyfunction]
fn euler_rhs<'py>(
    q: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
) -> PyResult<(Arr1<'py>, Arr1<'py>)> {
    let py = q.py();
    let q = quat(q, "q")?;
    let w = vec3(omega, "omega")?;
    let tau = vec3(tau, "tau")?;
    let m = self::inertia(inertia, "inertia")?;
    Ok((
        out_vec(py, &kinematics(&q, &w))?,
        out_vec(py, &euler_dynamics(&m, &w, &tau))?,
    ))
}

/// eq:EL-model solved for q̈ = D(q)⁻¹ (τ̄ − C(q, q̇) q̇), τ̄ = ½ J(q) τ (eq:bTau), with the
/// plant's h = M ω. q is normalized; q̇ is used as given.
#[pyfunction]
fn lagrange_qddot<'py>(
    q: &Bound<'py, PyAny>,
    qdot: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    m0: Real,
) -> PyResult<Arr1<'py>> {
    let q = quat(q, "q")?;
    let qd = vec4(qdot, "qdot")?;
    let tau = vec3(tau, "tau")?;
    let model =
        Lagrangian::new(self::inertia(inertia, "inertia")?, m0.get("m0")?).map_err(value_error)?;
    out_vec(inertia.py(), &model.plant_qddot(&q, &qd, &tau))
}

/// eq:bTau: τ̄ = ½ J(q) τ. q is normalized.
#[pyfunction]
fn generalized_torque<'py>(q: &Bound<'py, PyAny>, tau: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let u = quat(q, "q")?;
    out_vec(q.py(), &tau_bar(&u, &vec3(tau, "tau")?))
}

/// eq:bTau inverted: τ = 2 Jᵀ(q) τ̄. q is normalized.
#[pyfunction]
fn body_torque<'py>(q: &Bound<'py, PyAny>, tau_bar: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let u = quat(q, "q")?;
    out_vec(
        q.py(),
        &lagrange::tau_from_bar(&u, &vec4(tau_bar, "tau_bar")?),
    )
}

/// The intrinsic tracking error of eq:gErr … eq:Tff at one instant. Made by
/// `dynamics.tracking_error`; `TrackingError(q_e, omega_e, qdot_e, p_e, w_r, tau_c)` rebuilds
/// one from its fields (what pickle and copy use). Immutable, so safe to share between
/// threads.
#[pyclass(frozen, module = "geosmc._core")]
pub struct TrackingError {
    q_e: nalgebra::Vector4<f64>,
    omega_e: Vector3<f64>,
    qdot_e: nalgebra::Vector4<f64>,
    p_e: nalgebra::Vector4<f64>,
    w_r: Vector3<f64>,
    tau_c: Vector3<f64>,
}

#[pymethods]
impl TrackingError {
    #[new]
    fn new(
        q_e: &Bound<'_, PyAny>,
        omega_e: &Bound<'_, PyAny>,
        qdot_e: &Bound<'_, PyAny>,
        p_e: &Bound<'_, PyAny>,
        w_r: &Bound<'_, PyAny>,
        tau_c: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        Ok(Self {
            q_e: vec4(q_e, "q_e")?,
            omega_e: vec3(omega_e, "omega_e")?,
            qdot_e: vec4(qdot_e, "qdot_e")?,
            p_e: vec4(p_e, "p_e")?,
            w_r: vec3(w_r, "w_r")?,
            tau_c: vec3(tau_c, "tau_c")?,
        })
    }
    /// eq:qErr: q_e = Qᵀ(q_d) q = q_d⁻¹ ⊗ q.
    #[getter]
    fn q_e<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.q_e)
    }
    /// ω_e = ω − Rᵀ(q_e) ω_d.
    #[getter]
    fn omega_e<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.omega_e)
    }
    /// eq:qErrp: q̇_e = ½ J(q_e) ω_e.
    #[getter]
    fn qdot_e<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.qdot_e)
    }
    /// eq:gErr: p_e, the tangent part of g_e = g_d⁻¹ · g on TS³ (parameter lam).
    #[getter]
    fn p_e<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.p_e)
    }
    /// eq:w: w_r = M ω_e − (tr(M) I3 − 2M) Rᵀ(q_e) ω_d.
    #[getter]
    fn w_r<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.w_r)
    }
    /// eq:Tff: τ_c = (M v)^ v − M Rᵀ(q_e) ω̇_d + τ, v = Rᵀ(q_e) ω_d.
    #[getter]
    fn tau_c<'py>(&self, py: Python<'py>) -> PyResult<Arr1<'py>> {
        out_vec(py, &self.tau_c)
    }
    /// The constructor's arguments (pickle, copy).
    #[allow(clippy::type_complexity)]
    fn __getnewargs__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Arr1<'py>,
        Arr1<'py>,
        Arr1<'py>,
        Arr1<'py>,
        Arr1<'py>,
        Arr1<'py>,
    )> {
        Ok((
            self.q_e(py)?,
            self.omega_e(py)?,
            self.qdot_e(py)?,
            self.p_e(py)?,
            self.w_r(py)?,
            self.tau_c(py)?,
        ))
    }
    fn __repr__(&self) -> String {
        format!(
            "TrackingError(q_e={:?}, omega_e={:?})",
            self.q_e.as_slice(),
            self.omega_e.as_slice()
        )
    }
}

/// eq:gErr … eq:Tff: the tracking error of (q, omega) against (q_d, omega_d). lam (> 0)
/// is the TS³ parameter of p_e; tau and omega_d_dot (default 0) enter τ_c. Quaternions
/// are normalized.
#[pyfunction]
#[pyo3(
    signature = (
        q, omega, q_d, omega_d, inertia, *, lam=Real::of(0.1), tau=None, omega_d_dot=None
    ),
    text_signature = "(q, omega, q_d, omega_d, inertia, *, lam=0.1, tau=None, omega_d_dot=None)"
)]
#[allow(clippy::too_many_arguments)]
fn tracking_error<'py>(
    q: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    q_d: &Bound<'py, PyAny>,
    omega_d: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    lam: Real,
    tau: Option<&Bound<'py, PyAny>>,
    omega_d_dot: Option<&Bound<'py, PyAny>>,
) -> PyResult<TrackingError> {
    let q = quat(q, "q")?;
    let w = vec3(omega, "omega")?;
    let q_d = quat(q_d, "q_d")?;
    let w_d = vec3(omega_d, "omega_d")?;
    let m = self::inertia(inertia, "inertia")?;
    let group = Ts3::new(lam.get("lam")?).map_err(value_error)?;
    let tau = tau.map(|t| vec3(t, "tau")).transpose()?.unwrap_or_default();
    let wd_dot = omega_d_dot
        .map(|t| vec3(t, "omega_d_dot"))
        .transpose()?
        .unwrap_or_default();
    let err = CoreError::new(&q, &w, &q_d, &w_d);
    let out = TrackingError {
        q_e: err.q_e,
        omega_e: err.omega_e,
        qdot_e: err.qdot_e,
        p_e: tracking::motion_group_error(&group, &q, &w, &q_d, &w_d).p,
        w_r: err.w_r(&m),
        tau_c: err.tau_c(&m, &tau, &wd_dot),
    };
    // Refuse an overflowed result now rather than on first access of a field.
    let py = inertia.py();
    out.q_e(py)?;
    out.omega_e(py)?;
    out.p_e(py)?;
    out.w_r(py)?;
    out.tau_c(py)?;
    Ok(out)
}

/// A rigid body with inertia M (3×3, symmetric positive definite, a rigid body's), integrated
/// with RK4. Immutable, so safe to share between threads; picklable.
#[pyclass(frozen, module = "geosmc._core")]
pub struct RigidBody {
    body: plant::RigidBody<f64>,
}

#[pymethods]
impl RigidBody {
    #[new]
    fn new(inertia: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            body: plant::RigidBody::new(self::inertia(inertia, "inertia")?),
        })
    }

    /// The inertia M (3×3).
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Arr2<'py>> {
        out_mat(py, self.body.inertia.matrix())
    }

    /// eq:KinQ, eq:DynB: one RK4 step of length dt > 0 with the torque tau held over the
    /// step, then q renormalized. Returns (q, omega). q is normalized on input.
    fn step<'py>(
        &self,
        q: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        dt: Real,
    ) -> PyResult<(Arr1<'py>, Arr1<'py>)> {
        let py = q.py();
        let q = quat(q, "q")?;
        let w = vec3(omega, "omega")?;
        let tau = vec3(tau, "tau")?;
        let dt = positive(dt.get("dt")?, "dt").map_err(value_error)?;
        let (q1, w1) = self.body.step(&q, &w, &tau, dt);
        Ok((out_vec(py, &q1)?, out_vec(py, &w1)?))
    }

    /// The constructor's argument (pickle, copy).
    fn __getnewargs__<'py>(&self, py: Python<'py>) -> PyResult<(Arr2<'py>,)> {
        Ok((self.inertia(py)?,))
    }

    fn __repr__(&self) -> String {
        format!(
            "RigidBody(inertia={:?})",
            self.body.inertia.matrix().transpose().as_slice()
        )
    }
}

/// Registers the functions and classes of `geosmc.dynamics`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(inertia_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(coriolis_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(euler_rhs, m)?)?;
    m.add_function(wrap_pyfunction!(lagrange_qddot, m)?)?;
    m.add_function(wrap_pyfunction!(generalized_torque, m)?)?;
    m.add_function(wrap_pyfunction!(body_torque, m)?)?;
    m.add_function(wrap_pyfunction!(tracking_error, m)?)?;
    m.add_class::<TrackingError>()?;
    m.add_class::<RigidBody>()?;
    Ok(())
}
