//! Binding of the Monte Carlo study (`geosmc.monte_carlo`): validates the parameters, runs a
//! range of run indices on rayon with the GIL released, converts the outcomes to arrays.

use nalgebra::Vector3;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::control::{gain_or, sign_mode};
use super::convert::{bad, inertia, lagrangian, positive, quat, vec3};

use super::simulate::{model_inertia, noise_level, profile, steps, torque_limit};
use crate::monte_carlo::{ControllerSpec, Draw, RunError, Spread, Study};
use crate::parallel::run_batch;

fn draw(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Draw<f64>> {
    match obj {
        None => Ok(Draw::Uniform),
        Some(o) => Ok(Draw::Fixed(quat(o, name)?)),
    }
}

/// Runs `start..stop` of a Monte Carlo study of the closed loop; see `geosmc.monte_carlo`.
/// `q0=None` / `q_d0=None` draw them uniformly on S³. Returns a dict of arrays, one row per
/// run. Releases the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (
    controller, *, start, stop, threads=None, inertia, inertia_model=None, inertia_scale=1.0,
    inertia_spread=0.0, m0=6.0, lam=0.1, k_r=None, lambda_=None, k_s=None, sign_mode="none",
    hysteresis=0.1, q0=None, omega0=None, omega0_max=0.0, q_d0=None, omega_d,
    omega_d_amplitude=None, omega_d_frequency=0.0, noise=None, seed=0, tau_max=None,
    disturbance=None, t_final=100.0, dt=1e-3
))]
#[allow(clippy::too_many_arguments)]
fn monte_carlo<'py>(
    py: Python<'py>,
    controller: &str,
    start: u64,
    stop: u64,
    threads: Option<usize>,
    inertia: &Bound<'py, PyAny>,
    inertia_model: Option<&Bound<'py, PyAny>>,
    inertia_scale: f64,
    inertia_spread: f64,
    m0: f64,
    lam: f64,
    k_r: Option<&Bound<'py, PyAny>>,
    lambda_: Option<&Bound<'py, PyAny>>,
    k_s: Option<&Bound<'py, PyAny>>,
    sign_mode: &str,
    hysteresis: f64,
    q0: Option<&Bound<'py, PyAny>>,
    omega0: Option<&Bound<'py, PyAny>>,
    omega0_max: f64,
    q_d0: Option<&Bound<'py, PyAny>>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_amplitude: Option<&Bound<'py, PyAny>>,
    omega_d_frequency: f64,
    noise: Option<(f64, f64)>,
    seed: u64,
    tau_max: Option<f64>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    if stop < start {
        return Err(bad(
            "stop",
            format!("must be >= start = {start}, got {stop}"),
        ));
    }
    if threads == Some(0) {
        return Err(bad("threads", "must be >= 1 (or None for all cores)"));
    }
    let m = self::inertia(inertia, "inertia")?;
    let m_hat = model_inertia(&m, inertia_model, inertia_scale)?;
    if !(inertia_spread.is_finite() && (0.0..1.0).contains(&inertia_spread)) {
        return Err(bad(
            "inertia_spread",
            format!("must lie in [0, 1), got {inertia_spread}"),
        ));
    }
    // m0 must fit the nominal M̂ (lem2); each run's perturbed M̂ then clips it into its range.
    lagrangian(m_hat, m0)?;
    let spec = match controller {
        "gsmc" => ControllerSpec::Gsmc {
            m0,
            lambda: positive(lam, "lam")?,
            k_r: gain_or(k_r, "k_r", 3.0)?,
            sign_mode: self::sign_mode(sign_mode, hysteresis)?,
        },
        "euclidean_smc" => ControllerSpec::Baseline {
            m0,
            lambda: gain_or(lambda_, "lambda_", 0.1)?,
            k_s: gain_or(k_s, "k_s", 3.0)?,
        },
        other => {
            return Err(bad(
                "controller",
                format!("must be 'gsmc' or 'euclidean_smc', got {other:?}"),
            ))
        }
    };
    if !(omega0_max.is_finite() && omega0_max >= 0.0) {
        return Err(bad(
            "omega0_max",
            format!("must be >= 0 and finite, got {omega0_max}"),
        ));
    }
    let profile = profile(omega_d, omega_d_amplitude, omega_d_frequency)?;
    let tau_max = torque_limit(tau_max)?;
    let (n, _) = steps(t_final, dt, 1)?;
    let study = Study {
        plant: m,
        controller: spec,
        spread: Spread {
            inertia_model: m_hat,
            inertia_spread,
            q0: draw(q0, "q0")?,
            omega0_max,
            omega0: omega0
                .map(|w| vec3(w, "omega0"))
                .transpose()?
                .unwrap_or_default(),
            q_d0: draw(q_d0, "q_d0")?,
        },
        profile,
        noise: noise_level(noise)?,
        seed,
        dt,
        steps: n,
        tau_max,
        disturbance: disturbance
            .map(|d| vec3(d, "disturbance"))
            .transpose()?
            .unwrap_or_else(Vector3::zeros),
    };
    let outcomes = py
        .detach(|| run_batch(&study, start, stop, threads))
        .map_err(|e| PyRuntimeError::new_err(format!("could not start the thread pool: {e}")))?;
    let k = outcomes.len();
    let nan = f64::NAN;
    let metric = |f: &dyn Fn(&crate::monte_carlo::Metrics<f64>) -> f64| {
        Array1::from_iter(outcomes.iter().map(|o| o.metrics.as_ref().map_or(nan, f)))
    };
    let out = PyDict::new(py);
    out.set_item(
        "q_err_final",
        PyArray1::from_owned_array(py, metric(&|x| x.q_err_final)),
    )?;
    out.set_item(
        "attitude_err_final",
        PyArray1::from_owned_array(py, metric(&|x| x.attitude_err_final)),
    )?;
    out.set_item(
        "t_q_err_above_0.05",
        PyArray1::from_owned_array(py, metric(&|x| x.t_q_err_above_005)),
    )?;
    out.set_item(
        "t_q_err_above_0.01",
        PyArray1::from_owned_array(py, metric(&|x| x.t_q_err_above_001)),
    )?;
    out.set_item(
        "t_s_above_0.01",
        PyArray1::from_owned_array(py, metric(&|x| x.t_s_above_001)),
    )?;
    out.set_item(
        "peak_tau",
        PyArray1::from_owned_array(py, metric(&|x| x.peak_tau)),
    )?;
    out.set_item(
        "energy",
        PyArray1::from_owned_array(py, metric(&|x| x.energy)),
    )?;
    out.set_item(
        "travel",
        PyArray1::from_owned_array(py, metric(&|x| x.travel)),
    )?;
    out.set_item(
        "switches",
        PyArray1::from_owned_array(py, metric(&|x| x.switches as f64)),
    )?;
    out.set_item(
        "tau_variation",
        PyArray1::from_owned_array(py, metric(&|x| x.tau_variation)),
    )?;
    let failed_step = Array1::from_iter(outcomes.iter().map(|o| match o.metrics {
        Err(RunError::NonFinite(e)) => e.step as i64,
        Err(RunError::Param(_)) => 0,
        Ok(_) => -1,
    }));
    out.set_item("failed_step", PyArray1::from_owned_array(py, failed_step))?;
    out.set_item(
        "index",
        PyArray1::from_owned_array(py, Array1::from_iter(outcomes.iter().map(|o| o.index))),
    )?;
    out.set_item(
        "m0",
        PyArray1::from_owned_array(py, Array1::from_iter(outcomes.iter().map(|o| o.m0))),
    )?;
    let q0s = Array2::from_shape_fn((k, 4), |(i, j)| outcomes[i].spec.q0[j]);
    out.set_item("q0", PyArray2::from_owned_array(py, q0s))?;
    let w0s = Array2::from_shape_fn((k, 3), |(i, j)| outcomes[i].spec.omega0[j]);
    out.set_item("omega0", PyArray2::from_owned_array(py, w0s))?;
    let qd0s = Array2::from_shape_fn((k, 4), |(i, j)| outcomes[i].spec.q_d0[j]);
    out.set_item("q_d0", PyArray2::from_owned_array(py, qd0s))?;
    let models = Array3::from_shape_fn((k, 3, 3), |(i, r, c)| {
        outcomes[i].spec.inertia_model.matrix()[(r, c)]
    });
    out.set_item("inertia_model", PyArray3::from_owned_array(py, models))?;
    Ok(out)
}

/// Registers `monte_carlo`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(monte_carlo, m)?)?;
    Ok(())
}
