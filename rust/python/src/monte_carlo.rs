//! Binding of the Monte Carlo study (`geosmc.monte_carlo`): converts the arguments, runs a
//! range of run indices on rayon with the GIL released, converts the outcomes to arrays.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::{AtomicBool, Ordering};

use super::args::{noise_pair, options, profile};
use super::controllers::compiled_law;
use super::convert::{Count, Real, bad, inertia, quat, real_opt, soft, value_error, vec3};
use super::wheels;
use geosmc::monte_carlo::{Draw, Metrics, Outcome, Spread, Study};
use geosmc::precision::Cast;
use geosmc_batch::parallel::run_batch;
use geosmc_batch::{Engine, Isa, Lanes};

fn draw(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Draw<f64>> {
    match obj {
        None => Ok(Draw::Uniform),
        Some(o) => Ok(Draw::Fixed(quat(o, name)?)),
    }
}

/// Set by `halt_studies()` (the Python side's Ctrl-C on an executor): every study in this
/// process stops, including chunks running on worker threads, where no signal arrives.
static HALT: AtomicBool = AtomicBool::new(false);

/// Stops every study running in this process (their runs end as stopped); the Python side
/// calls it when a study it waits for is interrupted.
#[pyfunction]
fn halt_studies() {
    HALT.store(true, Ordering::SeqCst);
}

/// Lets studies run again after [`halt_studies`] (the Python side calls it as a study starts).
#[pyfunction]
fn resume_studies() {
    HALT.store(false, Ordering::SeqCst);
}

/// Runs `work` on a worker thread with the GIL released while this thread checks for
/// signals every 10 ms; on one (Ctrl-C), `work`'s `halt()` turns true, the work winds down
/// (within 1024 steps of each run in flight) and the signal's error is returned.
pub fn interruptible<R: Send>(
    py: Python<'_>,
    study: bool,
    work: impl FnOnce(&(dyn Fn() -> bool + Sync)) -> R + Send,
) -> PyResult<R> {
    let stop = AtomicBool::new(false);
    // Only a study obeys `halt_studies()`: `simulate_batch` is not one, and a halt left set by
    // an interrupted study must not stop it.
    let halt = || stop.load(Ordering::Relaxed) || (study && HALT.load(Ordering::Relaxed));
    let mut interrupt = None;
    let result = py.detach(|| {
        std::thread::scope(|scope| {
            let (done, finished) = std::sync::mpsc::channel();
            let worker = scope.spawn(move || {
                let out = work(&halt);
                // The receiver lives until the join below; a panic drops `done` instead,
                // which ends the wait as well.
                let _ = done.send(());
                out
            });
            // Wakes at once when the work ends, else every 10 ms to look for a signal.
            while finished
                .recv_timeout(std::time::Duration::from_millis(10))
                .is_err_and(|e| e == std::sync::mpsc::RecvTimeoutError::Timeout)
            {
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        interrupt = Some(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
            }
            worker.join()
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    result.map_err(|_| PyRuntimeError::new_err("a Monte Carlo worker thread panicked"))
}

/// The most threads one study may ask for: more only adds start-up cost (results do not
/// depend on the thread count).
pub const MAX_THREADS: u64 = 256;

fn is_auto(o: Option<&Bound<'_, PyAny>>) -> bool {
    o.is_none_or(|o| o.extract::<String>().is_ok_and(|s| s == "auto"))
}

/// The instruction set of the `isa` argument (`None` or `"auto"`: [`Isa::best`]).
pub fn isa_arg(isa: Option<&Bound<'_, PyAny>>) -> PyResult<Isa> {
    Ok(if is_auto(isa) {
        Isa::best()
    } else {
        let name: String = isa
            .map(|o| o.extract())
            .transpose()
            .ok()
            .flatten()
            .unwrap_or_default();
        let isa = Isa::from_name(&name).ok_or_else(|| {
            let names: Vec<String> = Isa::NAMES.iter().map(|n| format!("'{n}'")).collect();
            let names = names.join(", ");
            bad("isa", format!("must be 'auto' or one of {names}"))
        })?;
        if !isa.available() {
            return Err(bad("isa", format!("'{name}' is not available on this CPU")));
        }
        isa
    })
}

/// The batch engine of `T` for the `lanes` and `isa` arguments (`None` or `"auto"`: the
/// default); `precision` names `T` in the error.
fn engine<T: Lanes>(
    lanes: Option<&Bound<'_, PyAny>>,
    isa: Option<&Bound<'_, PyAny>>,
    precision: &str,
) -> PyResult<Engine> {
    let isa = isa_arg(isa)?;
    if is_auto(lanes) {
        return Ok(Engine::auto_on::<T>(isa));
    }
    let width = match lanes.filter(|o| !o.is_instance_of::<pyo3::types::PyBool>()) {
        // Ctrl-C while `__index__` runs stays a KeyboardInterrupt.
        Some(o) => soft(o.py(), o.extract::<usize>())?,
        None => None,
    };
    width
        .and_then(|w| Engine::new::<T>(w, isa).ok())
        .ok_or_else(|| {
            let widths = T::lane_names(isa)[1..].join(", ");
            bad(
                "lanes",
                format!(
                    "must be 'auto' or one of {widths} (precision '{precision}', isa '{}')",
                    isa.name()
                ),
            )
        })
}

/// Whether the `precision` argument asks for `f32` (`None`: `"f64"`).
fn single(precision: Option<&Bound<'_, PyAny>>) -> PyResult<bool> {
    let Some(p) = precision else {
        return Ok(false);
    };
    match p.extract::<String>().as_deref() {
        Ok("f64") => Ok(false),
        Ok("f32") => Ok(true),
        _ => Err(bad("precision", "must be 'f64' or 'f32'")),
    }
}

type Metric = (&'static str, fn(&Metrics<f64>) -> f64);

/// The metric columns, written once: (name, value of a run's metrics). NaN for a run whose
/// state became non-finite, and for `t_last_s_above_0.01` of a law without a sliding
/// variable.
const METRICS: &[Metric] = &[
    ("q_err_final", |x| x.q_err_final),
    ("attitude_err_final", |x| x.attitude_err_final),
    ("angle_final_deg", |x| x.angle_final_deg),
    ("t_last_angle_above_2deg", |x| x.t_last_angle_above_2deg),
    ("t_last_q_err_above_0.05", |x| x.t_last_q_err_above_005),
    ("t_last_q_err_above_0.01", |x| x.t_last_q_err_above_001),
    ("t_last_s_above_0.01", |x| {
        x.t_last_s_above_001.unwrap_or(f64::NAN)
    }),
    ("peak_tau", |x| x.peak_tau),
    ("energy_final", |x| x.energy_final),
    ("travel", |x| x.travel),
    ("switches", |x| x.switches as f64),
    ("tau_variation", |x| x.tau_variation),
];

fn outcomes_dict<'py>(py: Python<'py>, outcomes: &[Outcome<f64>]) -> PyResult<Bound<'py, PyDict>> {
    let k = outcomes.len();
    let out = PyDict::new(py);
    for (name, f) in METRICS {
        let col = Array1::from_iter(
            outcomes
                .iter()
                .map(|o| o.metrics.as_ref().map_or(f64::NAN, f)),
        );
        out.set_item(*name, PyArray1::from_owned_array(py, col))?;
    }
    let failed_step = Array1::from_iter(outcomes.iter().map(|o| match o.metrics {
        Err(e) => e.step as i64,
        Ok(_) => -1,
    }));
    out.set_item("failed_step", PyArray1::from_owned_array(py, failed_step))?;
    out.set_item(
        "index",
        PyArray1::from_owned_array(py, Array1::from_iter(outcomes.iter().map(|o| o.index))),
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

/// Runs `start..stop` of a Monte Carlo study of the closed loop of `controller` (a compiled
/// `geosmc.Controller`; its model is the nominal M̂); see `geosmc.monte_carlo`. `q0=None` /
/// `q_d0=None` draw them uniformly on S³. Returns a dict of arrays, one row per run.
/// Releases the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (
    controller, *, start, stop, threads=None, inertia, inertia_spread=Real::of(0.0), q0=None,
    omega0=None, omega0_max=Real::of(0.0), q_d0=None, omega_d, omega_d_amplitude=None,
    omega_d_frequency=Real::of(0.0), noise=None, seed=Count::of(0), tau_max=None,
    disturbance=None, t_final=Real::of(100.0), dt=Real::of(1e-3), actuator=None, sensors=None,
    lanes=None, isa=None, precision=None
), text_signature = "(controller, *, start, stop, threads=None, inertia, \
    inertia_spread=0.0, q0=None, omega0=None, omega0_max=0.0, q_d0=None, omega_d, \
    omega_d_amplitude=None, omega_d_frequency=0.0, noise=None, seed=0, tau_max=None, \
    disturbance=None, t_final=100.0, dt=0.001, actuator=None, sensors=None, lanes='auto', \
    isa='auto', precision='f64')")]
#[allow(clippy::too_many_arguments)]
fn monte_carlo<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    start: Count,
    stop: Count,
    threads: Option<Count>,
    inertia: &Bound<'py, PyAny>,
    inertia_spread: Real,
    q0: Option<&Bound<'py, PyAny>>,
    omega0: Option<&Bound<'py, PyAny>>,
    omega0_max: Real,
    q_d0: Option<&Bound<'py, PyAny>>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_amplitude: Option<&Bound<'py, PyAny>>,
    omega_d_frequency: Real,
    noise: Option<(Real, Real)>,
    seed: Count,
    tau_max: Option<Real>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: Real,
    dt: Real,
    actuator: Option<&Bound<'py, PyAny>>,
    sensors: Option<&Bound<'py, PyAny>>,
    lanes: Option<&Bound<'py, PyAny>>,
    isa: Option<&Bound<'py, PyAny>>,
    precision: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let single = single(precision)?;
    let engine = if single {
        engine::<f32>(lanes, isa, "f32")?
    } else {
        engine::<f64>(lanes, isa, "f64")?
    };
    let (start, stop) = (start.get("start")?, stop.get("stop")?);
    let threads = threads.map(|n| n.get("threads")).transpose()?;
    let seed = seed.get("seed")?;
    if stop < start {
        return Err(bad(
            "stop",
            format!("must be >= start = {start}, got {stop}"),
        ));
    }
    if threads.is_some_and(|n| !(1..=MAX_THREADS).contains(&n)) {
        return Err(bad(
            "threads",
            format!("must be None (all cores) or an integer in [1, {MAX_THREADS}]"),
        ));
    }
    let threads = threads.and_then(|n| usize::try_from(n).ok());
    let inertia_spread = inertia_spread.get("inertia_spread")?;
    let omega0_max = omega0_max.get("omega0_max")?;
    let law = compiled_law(controller)?.ok_or_else(|| {
        PyTypeError::new_err(
            "controller: monte_carlo runs compiled controllers only (a name or a law of the \
             registry, without torque/diagnostics/reset overridden in Python); run a Python \
             controller with simulate()",
        )
    })?;
    let spread = Spread::new(draw(q0, "q0")?, draw(q_d0, "q_d0")?)
        .and_then(|s| s.with_inertia_spread(inertia_spread))
        .map_err(value_error)?;
    let offset = omega0
        .map(|w| vec3(w, "omega0"))
        .transpose()?
        .unwrap_or_default();
    let spread = spread
        .with_omega0(offset, omega0_max)
        .map_err(value_error)?;
    let m = self::inertia(inertia, "inertia")?;
    let profile = profile(
        omega_d,
        omega_d_amplitude,
        omega_d_frequency.get("omega_d_frequency")?,
    )?;
    let options = options(
        t_final.get("t_final")?,
        dt.get("dt")?,
        None,
        noise_pair(noise)?,
        seed,
        real_opt(tau_max, "tau_max")?,
        disturbance,
        sensors,
    )?;
    let mut study = Study::new(m, law, spread, profile, options, seed);
    if let Some(spec) = actuator {
        study = study
            .with_wheels(wheels::drive(m, spec, &options)?)
            .map_err(value_error)?;
    }
    // f32: the same study with every number rounded (`Cast`), reported back in f64 (exact);
    // a value that rounds to 0 or ∞ is refused first, by name.
    if single {
        study.check::<f32>().map_err(value_error)?;
    }
    let outcomes = interruptible(py, true, |halt| {
        if single {
            let study = study.cast::<f32>();
            run_batch(&study, start, stop, threads, engine, halt)
                .map(|o| o.iter().map(Cast::cast).collect())
        } else {
            run_batch(&study, start, stop, threads, engine, halt)
        }
    })?
    .map_err(|e| PyRuntimeError::new_err(format!("could not start the thread pool: {e}")))?;
    // Halted by `halt_studies()` (another study's Ctrl-C), not by a signal of its own: the runs
    // not begun were skipped, so the chunk is incomplete and is not returned as if whole.
    if outcomes.len() as u64 != stop - start {
        return Err(PyKeyboardInterrupt::new_err(
            "the study was halted by halt_studies() (a Ctrl-C of a study in this process)",
        ));
    }
    outcomes_dict(py, &outcomes)
}

/// Registers `monte_carlo` and the metric names.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(halt_studies, m)?)?;
    m.add_function(wrap_pyfunction!(resume_studies, m)?)?;
    let names: Vec<&str> = METRICS.iter().map(|(n, _)| *n).collect();
    m.add("MONTE_CARLO_METRICS", names)?;
    Ok(())
}
