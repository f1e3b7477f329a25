//! Binding of the closed loop (`geosmc.simulate`): converts the arguments, runs the core's
//! loop (with the GIL released for a compiled controller, with it held for a Python one),
//! and returns the record as numpy arrays.

use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::args::{options, plant, profile};
use super::controllers::{Callback, compiled_law};
use super::convert::{inertia, quat, value_error, vec3};
use super::record::{self, Columns};
use crate::closed_loop::{self, SimulationError as CoreError};
use crate::reference::Reference;

create_exception!(
    geosmc,
    SimulationError,
    PyRuntimeError,
    "The state of a closed-loop run became non-finite; args are (message, step, t)."
);

fn simulation_error(e: &CoreError<f64>) -> PyErr {
    SimulationError::new_err((
        format!(
            "the state became non-finite at step {} (t = {} s); try a smaller dt or a torque limit",
            e.step, e.t
        ),
        e.step,
        e.t,
    ))
}

/// The closed loop of `controller` (a compiled `geosmc.Controller`, or any object with a
/// `torque(q, omega, q_d, omega_d, omega_d_dot)` method) on the body `inertia`; see
/// `geosmc.simulate` for every argument. Returns a dict of numpy arrays (or None for a
/// column the controller does not report).
#[pyfunction]
#[pyo3(signature = (
    controller, *, inertia, q0, omega0, q_d0, omega_d, omega_d_amplitude=None,
    omega_d_frequency=0.0, noise=None, seed=0, tau_max=None, disturbance=None, t_final=100.0,
    dt=1e-3, record_every=1, plant="euler"
))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    q0: &Bound<'py, PyAny>,
    omega0: &Bound<'py, PyAny>,
    q_d0: &Bound<'py, PyAny>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_amplitude: Option<&Bound<'py, PyAny>>,
    omega_d_frequency: f64,
    noise: Option<(f64, f64)>,
    seed: u64,
    tau_max: Option<f64>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: f64,
    dt: f64,
    record_every: i64,
    plant: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let m = self::inertia(inertia, "inertia")?;
    let body = self::plant(plant, m)?;
    let q0 = quat(q0, "q0")?;
    let omega0 = vec3(omega0, "omega0")?;
    let reference = Reference::new(
        quat(q_d0, "q_d0")?,
        profile(omega_d, omega_d_amplitude, omega_d_frequency)?,
    )
    .map_err(value_error)?;
    let options = options(t_final, dt, record_every, noise, seed, tau_max, disturbance)?;
    let mut cols = Columns::with_capacity(options.recorded_samples());
    let outcome = match compiled_law(controller)? {
        Some(mut law) => py.detach(|| {
            closed_loop::run(
                body.as_ref(),
                &mut law,
                &reference,
                &q0,
                &omega0,
                &options,
                &mut cols,
            )
        }),
        None => {
            let mut callback = Callback::new(controller)?;
            let outcome = closed_loop::run(
                body.as_ref(),
                &mut callback,
                &reference,
                &q0,
                &omega0,
                &options,
                &mut cols,
            );
            if let Some(e) = callback.take_error() {
                return Err(e);
            }
            outcome
        }
    };
    outcome.map_err(|e| simulation_error(&e))?;
    cols.into_dict(py)
}

/// Registers `simulate`, `SimulationError` and the record's column names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("RECORD_COLUMNS", record::NAMES.to_vec())?;
    Ok(())
}
