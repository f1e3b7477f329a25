//! The arguments `simulate` and `monte_carlo` share, converted and handed to the core's
//! checked constructors: the model inertia, the reference profile, the noise, the loop
//! options and the plant.

use numpy::PyArray2;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::convert::{Real, bad, inertia, out_mat, real_opt, value_error, vec3};
use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::Options;
use geosmc::error::{ParamError, Rule};
use geosmc::inertia::Inertia;
use geosmc::lagrange::Lagrangian;
use geosmc::noise::NoiseLevel;
use geosmc::plant::{LagrangeBody, RigidBody};
use geosmc::reference::Profile;

/// The most bytes the record of one call (`simulate`, `simulate_batch`) may take: 2 GiB.
pub const MAX_RECORD_BYTES: usize = 2 << 30;
/// The bytes of one recorded sample.
pub const BYTES_PER_SAMPLE: usize = super::record::FLOATS_PER_SAMPLE * 8;

/// The plants `simulate` can integrate.
pub const PLANTS: &[&str] = &["euler", "lagrange"];

/// The desired-rate profile: constant `omega_d`, or a sinusoid about it.
pub fn profile(
    omega_d: &Bound<'_, PyAny>,
    amplitude: Option<&Bound<'_, PyAny>>,
    frequency: f64,
) -> PyResult<Profile<f64>> {
    let offset = vec3(omega_d, "omega_d")?;
    let amplitude = amplitude
        .map(|a| vec3(a, "omega_d_amplitude"))
        .transpose()?
        .unwrap_or_default();
    Profile::sinusoid(offset, amplitude, frequency).map_err(value_error)
}

/// A `noise` argument's pair `(n1_max, n2_max)` as numbers (each checked as a [`Real`]).
pub fn noise_pair(noise: Option<(Real, Real)>) -> PyResult<Option<(f64, f64)>> {
    noise
        .map(|(a, b)| Ok((a.get("noise")?, b.get("noise")?)))
        .transpose()
}

/// The noise amplitudes `(n1_max, n2_max)` of a `noise` argument, or `None`.
pub fn noise_level(noise: Option<(f64, f64)>) -> PyResult<Option<NoiseLevel>> {
    noise
        .map(|(a, b)| NoiseLevel::new(a, b).map_err(value_error))
        .transpose()
}

/// The loop options of a run of `t_final` seconds at `dt`, recording every `record_every`
/// samples (refused if the record would exceed 2 GiB; `None` for a run that keeps no record,
/// Monte Carlo's, which has no such limit), with the noise of `seed` (stream 0), or the flight
/// sensors of the spec `sensors` in its place, the limit `tau_max` and a constant
/// `disturbance`.
#[allow(clippy::too_many_arguments)]
pub fn options(
    t_final: f64,
    dt: f64,
    record_every: Option<u64>,
    noise: Option<(f64, f64)>,
    seed: u64,
    tau_max: Option<f64>,
    disturbance: Option<&Bound<'_, PyAny>>,
    sensors: Option<&Bound<'_, PyAny>>,
) -> PyResult<Options<f64>> {
    let every = usize::try_from(record_every.unwrap_or(1)).unwrap_or(usize::MAX);
    let mut options = Options::from_duration(t_final, dt)
        .map_err(|e| grid_error(e, t_final, dt))?
        .with_record_every(every)
        .map_err(value_error)?;
    let samples = options.recorded_samples();
    if record_every.is_some() && samples.saturating_mul(BYTES_PER_SAMPLE) > MAX_RECORD_BYTES {
        return Err(bad(
            "record_every",
            format!(
                "recording {samples} samples needs {:.1} GiB (limit 2 GiB); raise record_every",
                samples as f64 * BYTES_PER_SAMPLE as f64 / f64::from(1u32 << 30)
            ),
        ));
    }
    if let Some(level) = noise_level(noise)? {
        options = options.with_noise(level, seed);
    }
    if let Some(spec) = sensors {
        if noise.is_some() {
            return Err(bad(
                "sensors",
                "replace the paper's noise: give noise=None (or a scenario without it) with sensors",
            ));
        }
        let (sensors, settings) = super::sensors::flight(spec)?;
        options = options
            .with_sensors(sensors, settings, seed)
            .map_err(value_error)?;
    }
    if let Some(limit) = tau_max {
        options = options.with_tau_max(limit).map_err(value_error)?;
    }
    if let Some(d) = disturbance {
        options = options
            .with_disturbance(vec3(d, "disturbance")?)
            .map_err(value_error)?;
    }
    Ok(options)
}

/// The plant named `plant` with the body's inertia `m`. The Lagrangian form uses Table 1's
/// `m0 = 6` clamped into `[λmin(M), λmax(M)]`: its q̈ on S³ does not depend on m0 (`docs/conventions.md`,
/// checked), so any value in the range is the same plant.
pub fn plant(name: &str, m: Inertia<f64>) -> PyResult<AnyVehicle<f64>> {
    match name {
        "euler" => Ok(AnyVehicle::Rigid(RigidBody::new(m))),
        "lagrange" => Ok(AnyVehicle::Lagrange(LagrangeBody::new(
            Lagrangian::clamped(m, 6.0),
        ))),
        other => Err(bad(
            "plant",
            format!("{}, got {other:?}", Rule::NotOneOf(PLANTS)),
        )),
    }
}

/// The controller's model `M̂` of a run: `inertia_model` if given, else `inertia_scale · M`
/// (default 1), validated by the core under the name of the argument that set it.
#[pyfunction]
#[pyo3(signature = (inertia, inertia_model=None, inertia_scale=None))]
pub fn model_inertia<'py>(
    inertia: &Bound<'py, PyAny>,
    inertia_model: Option<&Bound<'py, PyAny>>,
    inertia_scale: Option<Real>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let inertia_scale = real_opt(inertia_scale, "inertia_scale")?;
    let py = inertia.py();
    let m = self::inertia(inertia, "inertia")?;
    let m_hat = match inertia_model {
        Some(model) => self::inertia(model, "inertia_model")?,
        None => m
            .scaled(inertia_scale.unwrap_or(1.0))
            .map_err(value_error)?,
    };
    out_mat(py, m_hat.matrix())
}

/// The number of steps of a run of `t_final` seconds at `dt`, by the closed loop's grid rule
/// (`Options::from_duration`: `dt > 0`, `t_final ≥ 0` a whole number of steps to 1e-9
/// relative, at most 10¹⁵ steps); a `ValueError` naming the argument otherwise. The demo's
/// loop, written in Python, takes its time grid from here.
#[pyfunction]
pub fn steps(t_final: Real, dt: Real) -> PyResult<u64> {
    let dt = dt.get("dt")?;
    let t_final = t_final.get("t_final")?;
    let options = Options::from_duration(t_final, dt).map_err(|e| grid_error(e, t_final, dt))?;
    Ok(options.steps() as u64)
}

/// The time grid's error, with the rule for a float32 `dt` where it applies: a
/// `numpy.float32` is read at its exact value (`np.float32(1e-3)` is 0.0010000000474974513,
/// not 0.001), so a duration on the grid of the decimal is off the grid of the float32; the
/// message says so and what to pass instead. (Reading a float32 as the decimal it prints as
/// would be a second rule for one number type; every other argument takes its exact value.)
/// The hint is given only when `dt` is a float32 value and `t_final` is on the grid of the
/// decimal it prints as, so an off-grid float64 step is not told it is a float32.
fn grid_error(e: ParamError, t_final: f64, dt: f64) -> PyErr {
    let mut text = e.to_string();
    if matches!(e.rule, Rule::NotAMultipleOfDt { .. }) {
        #[allow(clippy::cast_possible_truncation)] // the test is whether dt is a float32
        let single = dt as f32;
        let decimal: f64 = single.to_string().parse().unwrap_or(dt);
        let meant = Options::<f64>::from_duration(t_final, decimal).is_ok();
        if f64::from(single) == dt && decimal != dt && meant {
            text.push_str(&format!(
                " (dt = {dt:?} is a float32 value, read exactly: pass the float64 {decimal:?} \
                 if that is the step you mean)"
            ));
        }
    }
    PyValueError::new_err(text)
}
