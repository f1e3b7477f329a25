//! Binding of the flight sensors and the MEKF (`geosmc.StarTracker`, `geosmc.Gyro`,
//! `geosmc.Sensors`, `geosmc.Mekf`): reads the specs those classes pass and builds the core's
//! configurations; every rule is the core's.

use geosmc::estimation::MekfSettings;
use geosmc::sensors::{Gyro, Sensors, StarTracker};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use super::convert::{Count, Real, bad, value_error, vec3};

/// The `i`-th item of the tuple `spec`, whose kind `what` names in errors.
fn item<'py>(spec: &Bound<'py, PyTuple>, i: usize, what: &str) -> PyResult<Bound<'py, PyAny>> {
    spec.get_item(i)
        .map_err(|_| bad(what, "is not a spec of geosmc (build it with its class)"))
}

/// `obj` as a tuple of `n` items.
fn tuple<'py>(obj: &Bound<'py, PyAny>, n: usize, what: &str) -> PyResult<Bound<'py, PyTuple>> {
    let t = obj
        .cast::<PyTuple>()
        .map_err(|_| bad(what, "is not a spec of geosmc (build it with its class)"))?;
    if t.len() != n {
        return Err(bad(
            what,
            "is not a spec of geosmc (build it with its class)",
        ));
    }
    Ok(t.clone())
}

fn real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    obj.extract::<Real>()?.get(name)
}

/// A `geosmc.StarTracker`'s spec `(cross_boresight, about_boresight, boresight, period,
/// latency, outages)`.
fn star_tracker(spec: &Bound<'_, PyAny>) -> PyResult<StarTracker> {
    let s = tuple(spec, 6, "star_tracker")?;
    let boresight = vec3(&item(&s, 2, "star_tracker")?, "boresight")?;
    let mut st = StarTracker::new(
        real(&item(&s, 0, "star_tracker")?, "cross_boresight")?,
        real(&item(&s, 1, "star_tracker")?, "about_boresight")?,
        boresight.into(),
        real(&item(&s, 3, "star_tracker")?, "period")?,
    )
    .map_err(value_error)?;
    let latency = item(&s, 4, "star_tracker")?
        .extract::<Count>()?
        .get("latency")?;
    st = st.with_latency(usize::try_from(latency).unwrap_or(usize::MAX));
    for w in item(&s, 5, "star_tracker")?.try_iter()? {
        let (a, b): (Real, Real) = w?
            .extract()
            .map_err(|_| bad("outages", "must hold (start, end) pairs of times in s"))?;
        st = st
            .with_outage(a.get("outages")?, b.get("outages")?)
            .map_err(value_error)?;
    }
    Ok(st)
}

/// A `geosmc.Gyro`'s spec `(angle_random_walk, rate_random_walk, bias)`.
fn gyro(spec: &Bound<'_, PyAny>) -> PyResult<Gyro> {
    let s = tuple(spec, 3, "gyro")?;
    Gyro::new(
        real(&item(&s, 0, "gyro")?, "angle_random_walk")?,
        real(&item(&s, 1, "gyro")?, "rate_random_walk")?,
        vec3(&item(&s, 2, "gyro")?, "bias")?.into(),
    )
    .map_err(value_error)
}

/// A `geosmc.Mekf`'s spec `(attitude_sigma, bias_sigma, initial_error or None)`.
fn mekf(spec: &Bound<'_, PyAny>) -> PyResult<MekfSettings> {
    let s = tuple(spec, 3, "estimator")?;
    let settings = MekfSettings::new(
        real(&item(&s, 0, "estimator")?, "attitude_sigma")?,
        real(&item(&s, 1, "estimator")?, "bias_sigma")?,
    )
    .map_err(value_error)?;
    let error = item(&s, 2, "estimator")?;
    if error.is_none() {
        return Ok(settings);
    }
    settings
        .with_initial_error(vec3(&error, "initial_error")?.into())
        .map_err(value_error)
}

/// The flight stage's configuration from the spec `((star_tracker, gyro), mekf)` that
/// `geosmc.simulation` passes as `sensors`.
pub fn flight(spec: &Bound<'_, PyAny>) -> PyResult<(Sensors, MekfSettings)> {
    let s = tuple(spec, 2, "sensors")?;
    let pair = tuple(&item(&s, 0, "sensors")?, 2, "sensors")?;
    let sensors = Sensors {
        star_tracker: star_tracker(&item(&pair, 0, "sensors")?)?,
        gyro: gyro(&item(&pair, 1, "sensors")?)?,
    };
    Ok((sensors, mekf(&item(&s, 1, "sensors")?)?))
}

/// Checks a spec of `kind` (`"star_tracker"`, `"gyro"` or `"mekf"`) with the core's rules
/// (the classes call it when they are built; the period's fit to the grid, and the latency's
/// to the period, are checked by the run).
#[pyfunction]
pub fn check_sensor(kind: &str, spec: &Bound<'_, PyAny>) -> PyResult<()> {
    match kind {
        "star_tracker" => star_tracker(spec).map(drop),
        "gyro" => gyro(spec).map(drop),
        "mekf" => mekf(spec).map(drop),
        _ => Err(bad("kind", "must be 'star_tracker', 'gyro' or 'mekf'")),
    }
}
