//! Binding of the reaction wheels (`geosmc.ReactionWheels`): reads the wheel set and its
//! failures, and builds the core's actuator stage for `simulate`, `simulate_batch` and
//! `monte_carlo`. Every rule is the core's.

use geosmc::Inertia;
use geosmc::actuators::drive::{Fault, WheelDrive};
use geosmc::actuators::friction::Friction;
use geosmc::actuators::wheels::{MAX_WHEELS, Wheel, WheeledBody, Wheels};
use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::Options;
use geosmc::error::Rule;
use nalgebra::Vector3;
use numpy::PyArray2;
use numpy::ndarray::Array2;
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use super::args;
use super::convert::{Real, bad, read_into, value_error, value_error_as};

/// `obj` as `n` per-wheel values (a float64 array of shape `(n,)`).
fn per_wheel(obj: &Bound<'_, PyAny>, name: &str, n: usize) -> PyResult<Vec<f64>> {
    let mut out = vec![0.0; n];
    read_into(obj, name, &[n], &mut out)?;
    Ok(out)
}

/// The wheels of `axes` (`(N, 3)`), the per-wheel `spin_inertia`, `max_torque` and
/// `max_speed` (`(N,)` each) and `friction` (`None`, or the pair of per-wheel Coulomb and
/// viscous coefficients), checked by the core.
fn wheels(
    axes: &Bound<'_, PyAny>,
    spin_inertia: &Bound<'_, PyAny>,
    max_torque: &Bound<'_, PyAny>,
    max_speed: &Bound<'_, PyAny>,
    friction: &Bound<'_, PyAny>,
) -> PyResult<Wheels<f64>> {
    let n = axes
        .len()
        .map_err(|_| bad("axes", "must be an (N, 3) array of spin axes"))?;
    if n == 0 || n > MAX_WHEELS {
        return Err(bad(
            "axes",
            format!("must hold 1 to {MAX_WHEELS} wheels, got {n}"),
        ));
    }
    let mut g = vec![0.0; 3 * n];
    read_into(axes, "axes", &[n, 3], &mut g)?;
    let (js, u, s) = (
        per_wheel(spin_inertia, "spin_inertia", n)?,
        per_wheel(max_torque, "max_torque", n)?,
        per_wheel(max_speed, "max_speed", n)?,
    );
    let list: Vec<Wheel<f64>> = (0..n)
        .map(|i| Wheel {
            axis: Vector3::new(g[3 * i], g[3 * i + 1], g[3 * i + 2]),
            spin_inertia: js[i],
            max_torque: u[i],
            max_speed: s[i],
        })
        .collect();
    let set = Wheels::new(&list).map_err(value_error)?;
    if friction.is_none() {
        return Ok(set);
    }
    let (coulomb, viscous): (Bound<'_, PyAny>, Bound<'_, PyAny>) = friction
        .extract()
        .map_err(|_| bad("friction", "must be None or a pair (coulomb, viscous)"))?;
    let (c, v) = (
        per_wheel(&coulomb, "friction", n)?,
        per_wheel(&viscous, "friction", n)?,
    );
    let each: Vec<Friction<f64>> = c
        .iter()
        .zip(&v)
        .map(|(&c, &v)| Friction::new(c, v))
        .collect::<Result<_, _>>()
        .map_err(value_error)?;
    set.with_friction(&each).map_err(value_error)
}

/// The unit spin axes of a wheel set, `(N, 3)`, after the core's checks of every argument
/// (`geosmc.ReactionWheels` calls it when it is built; what depends on the body, the spin
/// inertias against its inertia, is checked by `simulate`).
#[pyfunction]
pub fn check_wheels<'py>(
    axes: &Bound<'py, PyAny>,
    spin_inertia: &Bound<'py, PyAny>,
    max_torque: &Bound<'py, PyAny>,
    max_speed: &Bound<'py, PyAny>,
    speed0: &Bound<'py, PyAny>,
    friction: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let w = wheels(axes, spin_inertia, max_torque, max_speed, friction)?;
    let n = w.len();
    per_wheel(speed0, "speed0", n)?;
    let rows = Array2::from_shape_fn((n, 3), |(i, j)| w.wheel(i).map_or(0.0, |x| x.axis[j]));
    Ok(PyArray2::from_owned_array(axes.py(), rows))
}

/// The spin axes of the four-wheel pyramid at elevation `cant` (rad), `(4, 3)`
/// ([`Wheels::pyramid`]).
#[pyfunction]
pub fn pyramid_axes(py: Python<'_>, cant: Real) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let w = Wheels::pyramid(cant.get("cant")?, 1.0, 1.0, 1.0).map_err(value_error)?;
    let rows = Array2::from_shape_fn((4, 3), |(i, j)| w.wheel(i).map_or(0.0, |x| x.axis[j]));
    Ok(PyArray2::from_owned_array(py, rows))
}

/// The actuator stage of `simulate` for the body `m`: `spec` is the tuple
/// `(axes, spin_inertia, max_torque, max_speed, speed0, failures, friction)` a
/// `geosmc.ReactionWheels` passes, `failures` a sequence of `(wheel, t)` pairs, each `t` on
/// the run's grid.
pub fn drive(
    m: Inertia<f64>,
    spec: &Bound<'_, PyAny>,
    options: &Options<f64>,
) -> PyResult<WheelDrive<f64>> {
    let spec = spec
        .cast::<PyTuple>()
        .map_err(|_| bad("actuator", "must be a geosmc.ReactionWheels"))?;
    if spec.len() != 7 {
        return Err(bad("actuator", "must be a geosmc.ReactionWheels"));
    }
    let item = |i| spec.get_item(i);
    let w = wheels(&item(0)?, &item(1)?, &item(2)?, &item(3)?, &item(6)?)?;
    let speeds = per_wheel(&spec.get_item(4)?, "speed0", w.len())?;
    let body = WheeledBody::new(m, w).map_err(value_error)?;
    let mut drive = WheelDrive::new(body, &speeds).map_err(value_error)?;
    for item in spec.get_item(5)?.try_iter()? {
        let (wheel, t, mode): (usize, f64, String) = item?
            .extract()
            .map_err(|_| bad("failures", "must hold (wheel, t, mode) triples"))?;
        let fault = Fault::from_name(&mode).ok_or_else(|| {
            bad(
                "failures",
                format!("{}, got {mode:?}", Rule::NotOneOf(Fault::NAMES)),
            )
        })?;
        let grid = Options::from_duration(t, options.dt()).map_err(value_error_as("failures"))?;
        drive = drive
            .with_failure(wheel, grid.steps(), fault)
            .map_err(value_error)?;
    }
    if let Some(k) = drive.underactuated_from() {
        let py = spec.py();
        let text = format!(
            "actuator: from t = {} s the working wheels do not span 3-D; only the part of each \
             command that they span is delivered",
            k as f64 * options.dt()
        );
        let category = py.get_type::<pyo3::exceptions::PyRuntimeWarning>();
        PyErr::warn(py, &category, &std::ffi::CString::new(text)?, 2)?;
    }
    Ok(drive)
}

/// The vehicle of a run: the body `m` of `plant` (`"euler"` or `"lagrange"`), or, with an
/// `actuator`, the Euler body on its reaction wheels ([`drive`]).
pub fn vehicle(
    plant: &str,
    m: Inertia<f64>,
    actuator: Option<&Bound<'_, PyAny>>,
    options: &Options<f64>,
) -> PyResult<AnyVehicle<f64>> {
    let body = args::plant(plant, m)?;
    match actuator {
        None => Ok(body),
        Some(spec) if plant == "euler" => Ok(AnyVehicle::Wheels(drive(m, spec, options)?)),
        Some(_) => Err(bad(
            "plant",
            "must be 'euler' with reaction wheels (actuator)",
        )),
    }
}
