//! The PyO3 bindings (`geosmc._core`), behind the `python` feature. This layer only converts
//! arguments, validates them into `ValueError`s and releases the GIL for long work; every
//! number is computed by the core.

mod batch;
mod control;
mod convert;
mod dynamics;
mod lie;
mod simulate;

use pyo3::prelude::*;

/// The compiled core of geosmc. Use the public modules `geosmc.lie` and `geosmc.dynamics`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    lie::register(m)?;
    dynamics::register(m)?;
    control::register(m)?;
    simulate::register(m)?;
    batch::register(m)?;
    Ok(())
}
