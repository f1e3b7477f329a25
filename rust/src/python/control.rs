//! Bindings of the controllers (`geosmc.GSMC`, `geosmc.EuclideanSMC`): conversion and
//! validation only.

use nalgebra::Matrix4;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use super::convert::{bad, gain4, inertia, lagrangian, out_mat, out_vec, param, quat, vec3};
use crate::controller::{Controller, Desired};
use crate::euclidean_smc::EuclideanSmc as CoreBaseline;
use crate::gsmc::{Gsmc as CoreGsmc, SignMode};
use crate::inertia::Inertia;

type Arr1<'py> = Bound<'py, PyArray1<f64>>;

/// A 4×4 gain argument, `default · I4` when omitted.
pub fn gain_or(obj: Option<&Bound<'_, PyAny>>, name: &str, default: f64) -> PyResult<Matrix4<f64>> {
    match obj {
        Some(k) => gain4(k, name),
        None => Ok(Matrix4::identity() * default),
    }
}

/// The sign rule named `sign_mode` with the hysteresis width `hysteresis`.
pub fn sign_mode(name: &str, hysteresis: f64) -> PyResult<SignMode<f64>> {
    match name {
        "none" => Ok(SignMode::None),
        "memoryless" => Ok(SignMode::Memoryless),
        "hysteresis" => {
            if !(hysteresis > 0.0 && hysteresis < 1.0) {
                return Err(bad(
                    "hysteresis",
                    format!("must lie in (0, 1), got {hysteresis}"),
                ));
            }
            Ok(SignMode::Hysteresis { delta: hysteresis })
        }
        other => Err(bad(
            "sign_mode",
            format!("must be one of 'none', 'memoryless', 'hysteresis', got {other:?}"),
        )),
    }
}

/// The GSMC from Python arguments.
pub fn make_gsmc(
    model_inertia: Inertia<f64>,
    m0: f64,
    lam: f64,
    k_r: Option<&Bound<'_, PyAny>>,
    mode: &str,
    hysteresis: f64,
) -> PyResult<CoreGsmc<f64>> {
    let model = lagrangian(model_inertia, m0)?;
    let k_r = gain_or(k_r, "k_r", 3.0)?;
    let mode = sign_mode(mode, hysteresis)?;
    if !(lam.is_finite() && lam > 0.0) {
        return Err(bad(
            "lam",
            format!("must be positive and finite, got {lam}"),
        ));
    }
    CoreGsmc::new(model, lam, k_r, mode).map_err(param("k_r"))
}

/// The baseline from Python arguments.
pub fn make_baseline(
    model_inertia: Inertia<f64>,
    m0: f64,
    lambda_: Option<&Bound<'_, PyAny>>,
    k_s: Option<&Bound<'_, PyAny>>,
) -> PyResult<CoreBaseline<f64>> {
    let model = lagrangian(model_inertia, m0)?;
    let lambda_ = gain_or(lambda_, "lambda_", 0.1)?;
    let k_s = gain_or(k_s, "k_s", 3.0)?;
    CoreBaseline::new(model, lambda_, k_s).map_err(param("k_s"))
}

fn desired(
    q_d: &Bound<'_, PyAny>,
    omega_d: &Bound<'_, PyAny>,
    omega_d_dot: Option<&Bound<'_, PyAny>>,
) -> PyResult<Desired<f64>> {
    Ok(Desired {
        q_d: quat(q_d, "q_d")?,
        omega_d: vec3(omega_d, "omega_d")?,
        omega_d_dot: omega_d_dot
            .map(|w| vec3(w, "omega_d_dot"))
            .transpose()?
            .unwrap_or_default(),
    })
}

/// `.torque(...)` of either controller: validate, one command, convert.
fn torque_of<'py, C: Controller<f64>>(
    c: &mut C,
    q: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    q_d: &Bound<'py, PyAny>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_dot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Arr1<'py>> {
    let (qv, w) = (quat(q, "q")?, vec3(omega, "omega")?);
    let d = desired(q_d, omega_d, omega_d_dot)?;
    out_vec(q.py(), &c.command(&qv, &w, &d).tau)
}

/// `.sliding_variable(...)` of either controller: validate, evaluate, convert.
fn sliding_of<'py, C: Controller<f64>>(
    c: &C,
    q: &Bound<'py, PyAny>,
    omega: &Bound<'py, PyAny>,
    q_d: &Bound<'py, PyAny>,
    omega_d: &Bound<'py, PyAny>,
) -> PyResult<Arr1<'py>> {
    let (qv, w) = (quat(q, "q")?, vec3(omega, "omega")?);
    let d = desired(q_d, omega_d, None)?;
    out_vec(q.py(), &c.sliding_variable(&qv, &w, &d))
}

/// The geometric sliding-mode controller, eq:s1 and eq:CtrlS1, with eq:Tff for the applied
/// torque. `inertia` is the controller's model M̂ (3×3 SPD); m0 in [λmin(M̂), λmax(M̂)];
/// lam > 0; k_r a 4×4 SPD gain (default 3·I4); sign_mode "none" (the paper's law, target
/// +1̄), "memoryless" (Remark 1 corrected: h = sign(q0,e)) or "hysteresis" (h flips only when
/// h·q0,e < −hysteresis).
#[pyclass(name = "GSMC", module = "geosmc._core")]
pub struct Gsmc {
    inner: CoreGsmc<f64>,
}

#[pymethods]
impl Gsmc {
    #[new]
    #[pyo3(signature = (inertia, *, m0=6.0, lam=0.1, k_r=None, sign_mode="none", hysteresis=0.1))]
    fn new(
        inertia: &Bound<'_, PyAny>,
        m0: f64,
        lam: f64,
        k_r: Option<&Bound<'_, PyAny>>,
        sign_mode: &str,
        hysteresis: f64,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: make_gsmc(
                self::inertia(inertia, "inertia")?,
                m0,
                lam,
                k_r,
                sign_mode,
                hysteresis,
            )?,
        })
    }

    /// eq:CtrlS1: the body torque τ (3,) for the measurement (q, omega) and the reference
    /// (q_d, omega_d, omega_d_dot = 0). Updates the sign h first (sign modes). Quaternions are
    /// normalized.
    #[pyo3(signature = (q, omega, q_d, omega_d, omega_d_dot=None))]
    fn torque<'py>(
        &mut self,
        q: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        q_d: &Bound<'py, PyAny>,
        omega_d: &Bound<'py, PyAny>,
        omega_d_dot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr1<'py>> {
        torque_of(&mut self.inner, q, omega, q_d, omega_d, omega_d_dot)
    }

    /// eq:s1: the sliding variable s (4,) at (q, omega) with the current sign h.
    #[pyo3(signature = (q, omega, q_d, omega_d))]
    fn sliding_variable<'py>(
        &self,
        q: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        q_d: &Bound<'py, PyAny>,
        omega_d: &Bound<'py, PyAny>,
    ) -> PyResult<Arr1<'py>> {
        sliding_of(&self.inner, q, omega, q_d, omega_d)
    }

    /// The current sign h ∈ {+1, −1} (always +1 for sign_mode="none").
    #[getter]
    fn h(&self) -> f64 {
        self.inner.h()
    }

    /// The controller's inertia model M̂.
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        out_mat(py, self.inner.model.inertia.matrix())
    }

    /// Resets h to +1.
    fn reset(&mut self) {
        self.inner.reset();
    }
}

/// The Euclidean sliding-mode baseline, a RECONSTRUCTION of "controller (37)" of Espindola &
/// Tang's four-DOF paper (not available): s0 = q̇ − q̇_d + Λ(q − q_d) (eq:s0),
/// τ̄ = D q̈_r + C q̇_r − K_s s0, τ = 2 Jᵀ(q) τ̄. `inertia` is the controller's model M̂;
/// lambda_ (default 0.1·I4) and k_s (default 3·I4) are 4×4 SPD gains.
#[pyclass(name = "EuclideanSMC", module = "geosmc._core")]
pub struct EuclideanSmc {
    inner: CoreBaseline<f64>,
}

#[pymethods]
impl EuclideanSmc {
    #[new]
    #[pyo3(signature = (inertia, *, m0=6.0, lambda_=None, k_s=None))]
    fn new(
        inertia: &Bound<'_, PyAny>,
        m0: f64,
        lambda_: Option<&Bound<'_, PyAny>>,
        k_s: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        Ok(Self {
            inner: make_baseline(self::inertia(inertia, "inertia")?, m0, lambda_, k_s)?,
        })
    }

    /// The body torque τ (3,) of the baseline for the measurement (q, omega) and the
    /// reference (q_d, omega_d, omega_d_dot = 0). Quaternions are normalized.
    #[pyo3(signature = (q, omega, q_d, omega_d, omega_d_dot=None))]
    fn torque<'py>(
        &mut self,
        q: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        q_d: &Bound<'py, PyAny>,
        omega_d: &Bound<'py, PyAny>,
        omega_d_dot: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Arr1<'py>> {
        torque_of(&mut self.inner, q, omega, q_d, omega_d, omega_d_dot)
    }

    /// eq:s0: s0 = q̇ − q̇_d + Λ(q − q_d) (4,) at (q, omega).
    #[pyo3(signature = (q, omega, q_d, omega_d))]
    fn sliding_variable<'py>(
        &self,
        q: &Bound<'py, PyAny>,
        omega: &Bound<'py, PyAny>,
        q_d: &Bound<'py, PyAny>,
        omega_d: &Bound<'py, PyAny>,
    ) -> PyResult<Arr1<'py>> {
        sliding_of(&self.inner, q, omega, q_d, omega_d)
    }

    /// The controller's inertia model M̂.
    #[getter]
    fn inertia<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        out_mat(py, self.inner.model.inertia.matrix())
    }

    /// Does nothing (the baseline has no internal state); for symmetry with GSMC.
    fn reset(&mut self) {}
}

/// Registers the controller classes.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Gsmc>()?;
    m.add_class::<EuclideanSmc>()?;
    Ok(())
}
