//! Binding of the closed loop (`geosmc.simulate`): converts the arguments, runs the core's
//! loop (with the GIL released for a compiled controller, with it held for a Python one),
//! and returns the record as numpy arrays.

use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::args::{noise_pair, options, plant, profile};
use super::controllers::{Callback, compiled_law};
use super::convert::{Count, Real, Text, inertia, quat, real_opt, value_error, vec3};
use super::record::{self, Columns};
use crate::closed_loop::{self, Failure, Recorder, Sample, SimulationError as CoreError};
use crate::reference::Reference;

create_exception!(
    geosmc,
    SimulationError,
    PyRuntimeError,
    "The state of a closed-loop run became non-finite; args are (message, step, t)."
);

/// The Python error of a run that ended early: what became non-finite, where, and what to
/// change.
pub fn simulation_error(e: &CoreError<f64>) -> PyErr {
    let what = match e.failure {
        Failure::Torque => format!(
            "the controller's torque is not finite at step {} (t = {} s): its gains or its \
             model overflow float64",
            e.step, e.t
        ),
        Failure::State | Failure::Stopped => format!(
            "the state became non-finite at step {} (t = {} s); try a smaller dt or a torque \
             limit",
            e.step, e.t
        ),
    };
    SimulationError::new_err((what, e.step, e.t))
}

/// Steps between two checks for a signal (Ctrl-C) in a run: about 2 ms of a compiled run.
pub const SIGNAL_EVERY: usize = 8192;

/// A recorder that also stops the run when Python has a pending signal (checked every
/// [`SIGNAL_EVERY`] steps, taking the GIL for that moment), keeping the signal's error.
struct Interruptible<'a> {
    cols: &'a mut Columns,
    interrupt: Option<PyErr>,
}

impl Recorder<f64> for Interruptible<'_> {
    fn record(&mut self, sample: &Sample<f64>) {
        self.cols.record(sample);
    }

    fn stop(&mut self, step: usize) -> bool {
        if step % SIGNAL_EVERY != 0 || step == 0 {
            return false;
        }
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                self.interrupt = Some(e);
                true
            }
        }
    }
}

/// The closed loop of `controller` (a compiled `geosmc.Controller`, or any object with a
/// `torque(q, omega, q_d, omega_d, omega_d_dot)` method) on the body `inertia`; see
/// `geosmc.simulate` for every argument. Returns a dict of numpy arrays (or None for a
/// column the controller does not report).
#[pyfunction]
#[pyo3(signature = (
    controller, *, inertia, q0, omega0, q_d0, omega_d, omega_d_amplitude=None,
    omega_d_frequency=Real::of(0.0), noise=None, seed=Count::of(0), tau_max=None,
    disturbance=None, t_final=Real::of(100.0), dt=Real::of(1e-3), record_every=Count::of(1),
    plant=Text::of("euler")
), text_signature = "(controller, *, inertia, q0, omega0, q_d0, omega_d, \
    omega_d_amplitude=None, omega_d_frequency=0.0, noise=None, seed=0, tau_max=None, \
    disturbance=None, t_final=100.0, dt=0.001, record_every=1, plant='euler')")]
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
    omega_d_frequency: Real,
    noise: Option<(Real, Real)>,
    seed: Count,
    tau_max: Option<Real>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: Real,
    dt: Real,
    record_every: Count,
    plant: Text,
) -> PyResult<Bound<'py, PyDict>> {
    let plant = plant.get("plant")?;
    let m = self::inertia(inertia, "inertia")?;
    let body = self::plant(&plant, m)?;
    let q0 = quat(q0, "q0")?;
    let omega0 = vec3(omega0, "omega0")?;
    let reference = Reference::new(
        quat(q_d0, "q_d0")?,
        profile(
            omega_d,
            omega_d_amplitude,
            omega_d_frequency.get("omega_d_frequency")?,
        )?,
    )
    .map_err(value_error)?;
    let options = options(
        t_final.get("t_final")?,
        dt.get("dt")?,
        record_every.get("record_every")?,
        noise_pair(noise)?,
        seed.get("seed")?,
        real_opt(tau_max, "tau_max")?,
        disturbance,
    )?;
    let mut cols = Columns::with_capacity(options.recorded_samples());
    let mut rec = Interruptible {
        cols: &mut cols,
        interrupt: None,
    };
    let outcome = match compiled_law(controller)? {
        Some(mut law) => py.detach(|| {
            closed_loop::run(
                body.as_ref(),
                &mut law,
                &reference,
                &q0,
                &omega0,
                &options,
                &mut rec,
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
                &mut rec,
            );
            if let Some(e) = callback.take_error() {
                return Err(e);
            }
            outcome
        }
    };
    if let Some(e) = rec.interrupt {
        return Err(e);
    }
    outcome.map_err(|e| simulation_error(&e))?;
    cols.into_dict(py)
}

/// Registers `simulate`, `SimulationError` and the record's column names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("RECORD_COLUMNS", record::NAMES.to_vec())?;
    m.add("RECORD_WIDTHS", record::WIDTHS.to_vec())?;
    Ok(())
}
