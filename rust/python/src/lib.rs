//! The PyO3 bindings (`geosmc._core`), behind the `python` feature. This layer only converts
//! arguments, turns the core's [`ParamError`](geosmc::ParamError)s into `ValueError`s and
//! releases the GIL for long work; every number is computed, and every rule checked, by the
//! core.
//!
//! | file | what it binds |
//! |---|---|
//! | `convert` | Python objects ↔ the core's fixed-size types; errors |
//! | `args` | the arguments `simulate` and `monte_carlo` share |
//! | `record` | the record columns of `simulate` |
//! | `controllers` | `Controller` and one class per law of the registry |
//! | `simulate`, `monte_carlo` | the two runners |
//! | `lie`, `dynamics` | S³, TS³, the Lagrangian model, the plant, the tracking error |
//! | `wheels` | the reaction wheels of `simulate`'s `actuator` |

mod args;
mod controllers;
mod convert;
mod dynamics;
mod lie;
mod monte_carlo;
mod record;
mod sensors;
mod simulate;
mod wheels;

use pyo3::prelude::*;

/// The compiled core of geosmc. Use the public modules `geosmc.lie` and `geosmc.dynamics`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    lie::register(m)?;
    dynamics::register(m)?;
    controllers::register(m)?;
    simulate::register(m)?;
    monte_carlo::register(m)?;
    m.add_function(wrap_pyfunction!(args::model_inertia, m)?)?;
    m.add_function(wrap_pyfunction!(args::steps, m)?)?;
    m.add_function(wrap_pyfunction!(wheels::check_wheels, m)?)?;
    m.add_function(wrap_pyfunction!(sensors::check_sensor, m)?)?;
    m.add_function(wrap_pyfunction!(wheels::pyramid_axes, m)?)?;
    Ok(())
}
