//! Binding of the closed loop (`geosmc.simulate`): validates every parameter, sizes the
//! record buffers, releases the GIL for the run, and converts the record to numpy arrays.

use nalgebra::{Vector3, Vector4};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use super::control::{make_baseline, make_gsmc};
use super::convert::{bad, finite, inertia, lagrangian, positive, quat, vec3};
use crate::closed_loop::{self, recorded_samples, Options, Recorder, Sample};
use crate::controller::Controller;
use crate::inertia::Inertia;
use crate::noise::{Noise, NoiseLevel};
use crate::plant::{LagrangeBody, Plant, RigidBody};
use crate::reference::{Profile, Reference};

create_exception!(
    geosmc,
    SimulationError,
    PyRuntimeError,
    "The state of a closed-loop run became non-finite; args are (message, step, t)."
);

/// The most samples one run may record (each is 30 float64 values, 240 bytes): 2 GiB.
const MAX_RECORD_BYTES: usize = 2 << 30;
const BYTES_PER_SAMPLE: usize = 30 * 8;

/// Column buffers, sized before the run so that recording never reallocates.
struct Columns {
    t: Vec<f64>,
    q: Vec<[f64; 4]>,
    omega: Vec<[f64; 3]>,
    q_d: Vec<[f64; 4]>,
    omega_d: Vec<[f64; 3]>,
    tau: Vec<[f64; 3]>,
    s: Vec<[f64; 4]>,
    s_measured: Vec<[f64; 4]>,
    q_err: Vec<f64>,
    q_err_measured: Vec<f64>,
    energy: Vec<f64>,
}

impl Columns {
    fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            q: Vec::with_capacity(n),
            omega: Vec::with_capacity(n),
            q_d: Vec::with_capacity(n),
            omega_d: Vec::with_capacity(n),
            tau: Vec::with_capacity(n),
            s: Vec::with_capacity(n),
            s_measured: Vec::with_capacity(n),
            q_err: Vec::with_capacity(n),
            q_err_measured: Vec::with_capacity(n),
            energy: Vec::with_capacity(n),
        }
    }
}

fn a4(v: &Vector4<f64>) -> [f64; 4] {
    [v[0], v[1], v[2], v[3]]
}

fn a3(v: &Vector3<f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

impl Recorder<f64> for Columns {
    fn record(&mut self, x: &Sample<f64>) {
        self.t.push(x.t);
        self.q.push(a4(&x.q));
        self.omega.push(a3(&x.omega));
        self.q_d.push(a4(&x.q_d));
        self.omega_d.push(a3(&x.omega_d));
        self.tau.push(a3(&x.tau));
        self.s.push(a4(&x.s));
        self.s_measured.push(a4(&x.s_measured));
        self.q_err.push(x.q_err);
        self.q_err_measured.push(x.q_err_measured);
        self.energy.push(x.energy);
    }
}

fn col<'py, const N: usize>(
    py: Python<'py>,
    v: Vec<[f64; N]>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let n = v.len();
    let arr = Array2::from_shape_vec((n, N), v.into_flattened())
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(PyArray2::from_owned_array(py, arr))
}

/// Either controller, chosen at run time.
enum AnyController {
    Gsmc(crate::gsmc::Gsmc<f64>),
    Baseline(crate::euclidean_smc::EuclideanSmc<f64>),
}

impl AnyController {
    fn as_dyn(&mut self) -> &mut dyn Controller<f64> {
        match self {
            Self::Gsmc(c) => c,
            Self::Baseline(c) => c,
        }
    }
}

/// The step count `N = round(t_final / dt)` and the record size, validated.
pub fn steps(t_final: f64, dt: f64, record_every: i64) -> PyResult<(usize, usize)> {
    let dt = positive(dt, "dt")?;
    if finite(t_final, "t_final")? < 0.0 {
        return Err(bad("t_final", format!("must be >= 0, got {t_final}")));
    }
    if record_every < 1 {
        return Err(bad(
            "record_every",
            format!("must be >= 1, got {record_every}"),
        ));
    }
    let n = (t_final / dt).round();
    if n > 1e15 {
        return Err(bad(
            "t_final",
            format!("t_final/dt = {n:.3e} steps is too many"),
        ));
    }
    let n = n as usize;
    let every = usize::try_from(record_every).unwrap_or(usize::MAX);
    let rec = recorded_samples(n, every);
    if rec.saturating_mul(BYTES_PER_SAMPLE) > MAX_RECORD_BYTES {
        return Err(bad(
            "record_every",
            format!(
                "recording {rec} samples needs {:.1} GiB (limit 2 GiB); raise record_every",
                (rec * BYTES_PER_SAMPLE) as f64 / f64::from(1u32 << 30)
            ),
        ));
    }
    Ok((n, every))
}

/// The noise amplitudes `(n1_max, n2_max)` of a `noise` argument, or `None`.
pub fn noise_level(noise: Option<(f64, f64)>) -> PyResult<Option<NoiseLevel>> {
    noise
        .map(|(a, b)| {
            NoiseLevel::new(a, b)
                .map_err(|e| bad("noise", format!("amplitudes {e}, got ({a}, {b})")))
        })
        .transpose()
}

/// The actuator limit `tau_max`: None, or positive and finite.
pub fn torque_limit(tau_max: Option<f64>) -> PyResult<Option<f64>> {
    match tau_max {
        Some(t) if !(t.is_finite() && t > 0.0) => Err(bad(
            "tau_max",
            format!("must be positive and finite, got {t}"),
        )),
        other => Ok(other),
    }
}

/// The model inertia `M̂`: explicit, or `inertia_scale · M`.
pub fn model_inertia(
    plant: &Inertia<f64>,
    explicit: Option<&Bound<'_, PyAny>>,
    scale: f64,
) -> PyResult<Inertia<f64>> {
    match explicit {
        Some(m) => inertia(m, "inertia_model"),
        None => {
            let k = positive(scale, "inertia_scale")?;
            plant.scaled(k).map_err(|e| bad("inertia_scale", e))
        }
    }
}

/// The desired-rate profile: constant `omega_d`, or a sinusoid about it.
pub fn profile(
    omega_d: &Bound<'_, PyAny>,
    amplitude: Option<&Bound<'_, PyAny>>,
    frequency: f64,
) -> PyResult<Profile<f64>> {
    let offset = vec3(omega_d, "omega_d")?;
    let frequency = finite(frequency, "omega_d_frequency")?;
    Ok(
        match amplitude
            .map(|a| vec3(a, "omega_d_amplitude"))
            .transpose()?
        {
            Some(amplitude) if amplitude != Vector3::zeros() => Profile::Sinusoid {
                offset,
                amplitude,
                frequency,
            },
            _ => Profile::Constant(offset),
        },
    )
}

/// The closed loop of Table 1 and its variations; see `geosmc.simulate` for the meaning of
/// every argument. Returns a dict of numpy arrays. Releases the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (
    controller, *, inertia, inertia_model=None, inertia_scale=1.0, m0=6.0, lam=0.1, k_r=None,
    lambda_=None, k_s=None, q0, omega0, q_d0, omega_d, omega_d_amplitude=None,
    omega_d_frequency=0.0, noise=None, seed=0, sign_mode="none", hysteresis=0.1,
    tau_max=None, disturbance=None, t_final=100.0, dt=1e-3, record_every=1, plant="euler"
))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    controller: &str,
    inertia: &Bound<'py, PyAny>,
    inertia_model: Option<&Bound<'py, PyAny>>,
    inertia_scale: f64,
    m0: f64,
    lam: f64,
    k_r: Option<&Bound<'py, PyAny>>,
    lambda_: Option<&Bound<'py, PyAny>>,
    k_s: Option<&Bound<'py, PyAny>>,
    q0: &Bound<'py, PyAny>,
    omega0: &Bound<'py, PyAny>,
    q_d0: &Bound<'py, PyAny>,
    omega_d: &Bound<'py, PyAny>,
    omega_d_amplitude: Option<&Bound<'py, PyAny>>,
    omega_d_frequency: f64,
    noise: Option<(f64, f64)>,
    seed: u64,
    sign_mode: &str,
    hysteresis: f64,
    tau_max: Option<f64>,
    disturbance: Option<&Bound<'py, PyAny>>,
    t_final: f64,
    dt: f64,
    record_every: i64,
    plant: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let m = self::inertia(inertia, "inertia")?;
    let m_hat = model_inertia(&m, inertia_model, inertia_scale)?;
    let mut ctrl = match controller {
        "gsmc" => AnyController::Gsmc(make_gsmc(m_hat, m0, lam, k_r, sign_mode, hysteresis)?),
        "euclidean_smc" => AnyController::Baseline(make_baseline(m_hat, m0, lambda_, k_s)?),
        other => {
            return Err(bad(
                "controller",
                format!("must be 'gsmc' or 'euclidean_smc', got {other:?}"),
            ))
        }
    };
    let body: Box<dyn Plant<f64> + Send + Sync> = match plant {
        "euler" => Box::new(RigidBody::new(m)),
        // The Lagrangian form of the *plant* uses the true M and the controller's m0
        // clipped into [λmin(M), λmax(M)]: q̈ does not depend on m0 (NOTES, checked).
        "lagrange" => Box::new(LagrangeBody::new(lagrangian(
            m,
            m0.clamp(m.lambda_min(), m.lambda_max()),
        )?)),
        other => {
            return Err(bad(
                "plant",
                format!("must be 'euler' or 'lagrange', got {other:?}"),
            ))
        }
    };
    let q0 = quat(q0, "q0")?;
    let omega0 = vec3(omega0, "omega0")?;
    let mut reference = Reference::new(
        quat(q_d0, "q_d0")?,
        profile(omega_d, omega_d_amplitude, omega_d_frequency)?,
    );
    let level = noise_level(noise)?;
    let tau_max = torque_limit(tau_max)?;
    let disturbance = disturbance
        .map(|d| vec3(d, "disturbance"))
        .transpose()?
        .unwrap_or_default();
    let (n, every) = steps(t_final, dt, record_every)?;
    let mut options = Options {
        dt,
        steps: n,
        record_every: every,
        noise: level.map(|l| Noise::new(l, seed, 0)),
        disturbance,
        tau_max,
    };
    let mut cols = Columns::with_capacity(recorded_samples(n, every));
    let outcome = py.detach(|| {
        closed_loop::run(
            body.as_ref(),
            ctrl.as_dyn(),
            &mut reference,
            &q0,
            &omega0,
            &mut options,
            &mut cols,
        )
    });
    if let Err(e) = outcome {
        return Err(SimulationError::new_err((
            format!(
                "the state became non-finite at step {} (t = {} s); try a smaller dt or a torque limit",
                e.step, e.t
            ),
            e.step,
            e.t,
        )));
    }
    let out = PyDict::new(py);
    out.set_item("t", PyArray1::from_vec(py, cols.t))?;
    out.set_item("q", col(py, cols.q)?)?;
    out.set_item("omega", col(py, cols.omega)?)?;
    out.set_item("q_d", col(py, cols.q_d)?)?;
    out.set_item("omega_d", col(py, cols.omega_d)?)?;
    out.set_item("tau", col(py, cols.tau)?)?;
    out.set_item("s", col(py, cols.s)?)?;
    out.set_item("s_measured", col(py, cols.s_measured)?)?;
    out.set_item("q_err", PyArray1::from_vec(py, cols.q_err))?;
    out.set_item(
        "q_err_measured",
        PyArray1::from_vec(py, cols.q_err_measured),
    )?;
    out.set_item("energy", PyArray1::from_vec(py, cols.energy))?;
    Ok(out)
}

/// Registers `simulate` and `SimulationError`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    Ok(())
}
