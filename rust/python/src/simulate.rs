//! Binding of the closed loop (`geosmc.simulate`): converts the arguments, runs the core's
//! loop (with the GIL released for a compiled controller, with it held for a Python one),
//! and returns the record as numpy arrays.

use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::args::{BYTES_PER_SAMPLE, MAX_RECORD_BYTES, noise_pair, options, profile};
use super::controllers::{Callback, compiled_law};
use super::convert::{
    Count, Real, Text, bad, inertia, quat, real_opt, value_error, value_error_as, vec3,
};
use super::monte_carlo::{MAX_THREADS, interruptible, isa_arg};
use super::record::{self, Arrays, BatchColumns, Rows, Stages};
use super::wheels;
use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::Options;
use geosmc::closed_loop::{
    self, Failure, Recorder, RunResult, Sample, SimulationError as CoreError,
};
use geosmc::reference::{Profile, Reference};
use geosmc::s3::unit;
use geosmc::{AnyController, Controller, Desired, Diagnostics};
use geosmc_batch::parallel;
use geosmc_batch::{Batch, Start};
use nalgebra::{Vector3, Vector4};
use numpy::ndarray::{ArrayView1, ArrayView2};
use numpy::{PyReadonlyArray1, PyReadonlyArray2};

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
        Failure::Overflow => format!(
            "the torque is finite but its square or the energy overflows float64 (found at \
             the end of the run, step {}, t = {} s): the controller's gains or its model are \
             too large",
            e.step, e.t
        ),
        Failure::Stopped => format!(
            "the run was stopped at step {} (t = {} s) by an interrupt",
            e.step, e.t
        ),
        Failure::State => format!(
            "the state became non-finite at step {} (t = {} s); try a smaller dt or a torque \
             limit",
            e.step, e.t
        ),
    };
    SimulationError::new_err((what, e.step, e.t))
}

/// What a compiled law reports besides its torque (which diagnostics are present does not
/// depend on the state, so a look at one state tells).
fn reports(law: &AnyController<f64>, q: &Vector4<f64>, omega: &Vector3<f64>) -> Diagnostics<f64> {
    let d = Desired::new(*q, Vector3::zeros(), Vector3::zeros(), 0.0);
    law.diagnostics(q, omega, &d)
}

/// Steps between two checks for a signal (Ctrl-C) in a run: about 2 ms of a compiled run.
pub const SIGNAL_EVERY: usize = 8192;

/// A recorder that also stops the run when Python has a pending signal (checked every
/// [`SIGNAL_EVERY`] steps, taking the GIL for that moment), keeping the signal's error.
struct Interruptible<'a, R> {
    cols: &'a mut R,
    interrupt: Option<PyErr>,
}

impl<R: Recorder<f64>> Recorder<f64> for Interruptible<'_, R> {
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
    plant=Text::of("euler"), actuator=None, sensors=None
), text_signature = "(controller, *, inertia, q0, omega0, q_d0, omega_d, \
    omega_d_amplitude=None, omega_d_frequency=0.0, noise=None, seed=0, tau_max=None, \
    disturbance=None, t_final=100.0, dt=0.001, record_every=1, plant='euler', actuator=None, \
    sensors=None)")]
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
    actuator: Option<&Bound<'py, PyAny>>,
    sensors: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let plant = plant.get("plant")?;
    let m = self::inertia(inertia, "inertia")?;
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
        Some(record_every.get("record_every")?),
        noise_pair(noise)?,
        seed.get("seed")?,
        real_opt(tau_max, "tau_max")?,
        disturbance,
        sensors,
    )?;
    let body = wheels::vehicle(&plant, m, actuator, &options)?;
    let law = compiled_law(controller)?;
    let stages = Stages::of(&body, &options, law.map(|l| reports(&l, &q0, &omega0)));
    let arrays = Arrays::new(py, options.recorded_samples(), stages)?;
    let mut guard = arrays.guard()?;
    let mut cols = arrays.columns(&mut guard)?;
    let mut rec = Interruptible {
        cols: &mut cols,
        interrupt: None,
    };
    // One copy of the loop per controller kind, for every vehicle (`AnyVehicle`).
    let outcome = match law {
        Some(mut law) => py.detach(|| {
            closed_loop::run(
                &body, &mut law, &reference, &q0, &omega0, &options, &mut rec,
            )
        }),
        None => {
            let mut callback = Callback::new(controller)?;
            let outcome = closed_loop::run(
                &body,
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
    let present = cols.present();
    drop(guard);
    arrays.into_dict(py, &present)
}

/// A run's record that stops the run once `halt()` says so (checked every 1024 steps).
struct Halting<'a, 'r, 'h> {
    cols: &'a mut Rows<'r>,
    halt: &'h (dyn Fn() -> bool + Sync),
}

impl Recorder<f64> for Halting<'_, '_, '_> {
    fn record(&mut self, sample: &Sample<f64>) {
        self.cols.record(sample);
    }

    fn stop(&mut self, step: usize) -> bool {
        step % 1024 == 0 && (self.halt)()
    }
}

/// The error of run `run` of a batch: [`simulation_error`] naming the run.
fn batch_error(run: usize, e: &CoreError<f64>) -> PyErr {
    let err = simulation_error(e);
    Python::attach(|py| {
        let message = err
            .value(py)
            .getattr("args")
            .and_then(|a| a.get_item(0))
            .map(|m| m.to_string())
            .unwrap_or_default();
        SimulationError::new_err((format!("run {run}: {message}"), e.step, e.t))
    })
}

/// The runs of a batch that advance together: their recorders (a view of each run's rows)
/// and their starts exist only for one block, so the batch's memory is its record, its
/// inputs and one block.
const BLOCK: usize = 4096;

/// Run `i`'s start of a batch: its rows of `q0`, `omega0`, `q_d0` and `seeds`, checked
/// (finite, nonzero quaternions, normalized as `simulate` does; errors name `q0[i]`, …).
fn start_of(
    i: usize,
    rows: &[ArrayView2<'_, f64>; 3],
    seeds: &ArrayView1<'_, u64>,
    profile: Profile<f64>,
    options: &Options<f64>,
) -> PyResult<Start<f64>> {
    let [q0, omega0, q_d0] = rows;
    let row = |a: &ArrayView2<'_, f64>, name: &str| -> PyResult<Vec<f64>> {
        let v: Vec<f64> = a.row(i).to_vec();
        if v.iter().all(|x| x.is_finite()) {
            Ok(v)
        } else {
            Err(bad(
                &format!("{name}[{i}]"),
                "must be finite (no NaN or infinity)",
            ))
        }
    };
    let unit_row = |a: &ArrayView2<'_, f64>, name: &str| -> PyResult<Vector4<f64>> {
        let x = Vector4::from_column_slice(&row(a, name)?);
        unit(&x, "q").map_err(value_error_as(&format!("{name}[{i}]")))
    };
    let reference = Reference::new(unit_row(q_d0, "q_d0")?, profile).map_err(value_error)?;
    Ok(Start {
        q0: unit_row(q0, "q0")?,
        omega0: Vector3::from_column_slice(&row(omega0, "omega0")?),
        reference,
        noise: options.with_seed(seeds[i]).noise_source(0),
    })
}

/// The closed loops of `len(q0)` runs that differ only in their start (`q0[i]`, `omega0[i]`,
/// `q_d0[i]`: float64 arrays of `N` rows) and noise seed (`seeds[i]`, uint64); see
/// `geosmc.simulate_batch`. Returns the dict of `simulate` with a leading run axis on every
/// array.
#[pyfunction]
#[pyo3(signature = (
    controller, *, inertia, q0, omega0, q_d0, seeds, omega_d, omega_d_amplitude=None,
    omega_d_frequency=Real::of(0.0), noise=None, tau_max=None, disturbance=None,
    t_final=Real::of(100.0), dt=Real::of(1e-3), record_every=Count::of(1),
    plant=Text::of("euler"), actuator=None, sensors=None, threads=None, isa=None
), text_signature = "(controller, *, inertia, q0, omega0, q_d0, seeds, omega_d, \
    omega_d_amplitude=None, omega_d_frequency=0.0, noise=None, tau_max=None, \
    disturbance=None, t_final=100.0, dt=0.001, record_every=1, plant='euler', actuator=None, \
    sensors=None, threads=None, isa=None)")]
#[allow(clippy::too_many_arguments)]
fn simulate_batch<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    inertia: &Bound<'py, PyAny>,
    q0: PyReadonlyArray2<'py, f64>,
    omega0: PyReadonlyArray2<'py, f64>,
    q_d0: PyReadonlyArray2<'py, f64>,
    seeds: PyReadonlyArray1<'py, u64>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_amplitude: Option<&Bound<'py, PyAny>>,
    omega_d_frequency: Real,
    noise: Option<(Real, Real)>,
    tau_max: Option<Real>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: Real,
    dt: Real,
    record_every: Count,
    plant: Text,
    actuator: Option<&Bound<'py, PyAny>>,
    sensors: Option<&Bound<'py, PyAny>>,
    threads: Option<Count>,
    isa: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (q0, omega0, q_d0, seeds) = (
        q0.as_array(),
        omega0.as_array(),
        q_d0.as_array(),
        seeds.as_array(),
    );
    let runs = q0.nrows();
    if runs == 0 {
        return Err(bad("q0", "must hold at least one run"));
    }
    for (name, a, width) in [("q0", &q0, 4), ("omega0", &omega0, 3), ("q_d0", &q_d0, 4)] {
        if a.dim() != (runs, width) {
            return Err(bad(
                name,
                format!(
                    "must have shape ({runs}, {width}) (one row per run), got {:?}",
                    a.dim()
                ),
            ));
        }
    }
    if seeds.len() != runs {
        return Err(bad(
            "seeds",
            format!("must hold one entry per run ({runs}), got {}", seeds.len()),
        ));
    }
    let plant = plant.get("plant")?;
    let m = self::inertia(inertia, "inertia")?;
    let profile = profile(
        omega_d,
        omega_d_amplitude,
        omega_d_frequency.get("omega_d_frequency")?,
    )?;
    let options = options(
        t_final.get("t_final")?,
        dt.get("dt")?,
        Some(record_every.get("record_every")?),
        noise_pair(noise)?,
        0,
        real_opt(tau_max, "tau_max")?,
        disturbance,
        sensors,
    )?;
    let body = wheels::vehicle(&plant, m, actuator, &options)?;
    let samples = options.recorded_samples();
    // What is allocated: the record, at its final size, and the block's starts.
    let bytes = samples
        .saturating_mul(BYTES_PER_SAMPLE)
        .saturating_mul(runs)
        .saturating_add(BLOCK * core::mem::size_of::<Start<f64>>());
    if bytes > MAX_RECORD_BYTES {
        return Err(bad(
            "record_every",
            format!(
                "recording {runs} runs of {samples} samples needs {:.1} GiB (limit 2 GiB); \
                 raise record_every or split the batch",
                bytes as f64 / f64::from(1u32 << 30)
            ),
        ));
    }
    let threads = threads.map(|n| n.get("threads")).transpose()?;
    if threads.is_some_and(|n| !(1..=MAX_THREADS).contains(&n)) {
        return Err(bad(
            "threads",
            format!("must be None (all cores) or an integer in [1, {MAX_THREADS}]"),
        ));
    }
    let threads = threads.and_then(|n| usize::try_from(n).ok());
    let isa = isa_arg(isa)?;
    let law = compiled_law(controller)?;
    let mut callback = match law {
        Some(_) => None,
        None => Some(Callback::new(controller)?),
    };
    let rows = [q0, omega0, q_d0];
    // Every start is checked before any run, so that a bad row is reported at once (and not
    // after the blocks before it have run, or hidden by a failing run).
    for i in 0..runs {
        start_of(i, &rows, &seeds, profile, &options)?;
    }
    // Only the columns of the batch's stages get memory.
    let probe = law
        .as_ref()
        .map(|l| reports(l, &Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros()));
    let mut record =
        BatchColumns::with_capacity(runs, samples, Stages::of(&body, &options, probe))?;
    for first in (0..runs).step_by(BLOCK) {
        let starts = (first..(first + BLOCK).min(runs))
            .map(|i| start_of(i, &rows, &seeds, profile, &options))
            .collect::<PyResult<Vec<_>>>()?;
        let mut views = record.rows(first, starts.len());
        let results: Vec<RunResult<f64>> = match law {
            // The batch engine: a compiled law on the rigid body (or on its wheels), on worker
            // threads.
            Some(law) if plant == "euler" => interruptible(py, false, |halt| {
                let mut recorders: Vec<_> = views
                    .iter_mut()
                    .map(|cols| Halting { cols, halt })
                    .collect();
                let batch = Batch {
                    body: m,
                    wheels: match &body {
                        AnyVehicle::Wheels(d) => Some(d),
                        _ => None,
                    },
                    controller: &law,
                    options: &options,
                };
                parallel::simulate_batch(isa, &batch, &starts, &mut recorders, threads)
                    .map_err(value_error)
            })??,
            // One run after the other: a Python controller (with the GIL), or the Lagrangian
            // plant.
            law => {
                let mut results = Vec::with_capacity(starts.len());
                for (k, (start, cols)) in starts.iter().zip(views.iter_mut()).enumerate() {
                    let options = options.with_seed(seeds[first + k]);
                    let mut rec = Interruptible {
                        cols,
                        interrupt: None,
                    };
                    let result = match (law, callback.as_mut()) {
                        (Some(mut law), _) => py.detach(|| {
                            closed_loop::run(
                                &body,
                                &mut law,
                                &start.reference,
                                &start.q0,
                                &start.omega0,
                                &options,
                                &mut rec,
                            )
                        }),
                        (None, Some(callback)) => {
                            let result = closed_loop::run(
                                &body,
                                callback,
                                &start.reference,
                                &start.q0,
                                &start.omega0,
                                &options,
                                &mut rec,
                            );
                            if let Some(e) = callback.take_error() {
                                return Err(e);
                            }
                            result
                        }
                        (None, None) => return Err(PyRuntimeError::new_err("no controller")),
                    };
                    if let Some(e) = rec.interrupt {
                        return Err(e);
                    }
                    results.push(result);
                }
                results
            }
        };
        if let Some((k, Err(e))) = results.iter().enumerate().find(|(_, r)| r.is_err()) {
            return Err(batch_error(first + k, e));
        }
        let reported = Rows::reported(&views);
        drop(views);
        record.seen(reported);
    }
    record.into_dict(py)
}

/// Registers `simulate`, `simulate_batch`, `SimulationError` and the record's column names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(simulate_batch, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add("RECORD_COLUMNS", record::NAMES.to_vec())?;
    m.add("RECORD_WIDTHS", record::WIDTHS.to_vec())?;
    Ok(())
}
