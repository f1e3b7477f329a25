//! The record of `geosmc.simulate`: one column per quantity of a [`Sample`], written once in
//! the `columns!` table below (name, width, value). A column is a 1-D array (width 0) or an
//! `(n, width)` array; an optional column (the sliding variable, the sign) is `None` when the
//! controller never reported it, and NaN in the rows where it was absent.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use geosmc::closed_loop::{Recorder, Sample};

/// One column: its values row by row (NaN where absent) and whether any row had a value.
struct Column {
    width: usize,
    values: Vec<f64>,
    present: bool,
}

impl Column {
    /// An empty column for `rows` rows, or `None` if that much memory cannot be had.
    fn new(width: usize, rows: usize) -> Option<Self> {
        let mut values = Vec::new();
        values
            .try_reserve_exact(rows.checked_mul(width.max(1))?)
            .ok()?;
        Some(Self {
            width,
            values,
            present: false,
        })
    }

    fn push(&mut self, value: Option<&[f64]>) {
        match value {
            Some(v) => {
                self.values.extend_from_slice(v);
                self.present = true;
            }
            None => self
                .values
                .extend(core::iter::repeat_n(f64::NAN, self.width.max(1))),
        }
    }

    fn into_py(self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        if !self.present && !self.values.is_empty() {
            return Ok(py.None());
        }
        if self.width == 0 {
            return Ok(
                PyArray1::from_owned_array(py, Array1::from_vec(self.values))
                    .into_any()
                    .unbind(),
            );
        }
        let rows = self.values.len() / self.width;
        let arr = Array2::from_shape_vec((rows, self.width), self.values)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(PyArray2::from_owned_array(py, arr).into_any().unbind())
    }

    /// The same column of `runs.len()` runs with equally many rows, stacked along a new first
    /// axis (`(runs, rows)` or `(runs, rows, width)`); `None` if no run had a value.
    fn stack(runs: Vec<Column>, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let n = runs.len();
        let width = runs.first().map_or(0, |c| c.width);
        if !runs.iter().any(|c| c.present) && runs.iter().any(|c| !c.values.is_empty()) {
            return Ok(py.None());
        }
        let total = runs.iter().map(|c| c.values.len()).sum();
        let mut values = Vec::new();
        values
            .try_reserve_exact(total)
            .map_err(|_| PyMemoryError::new_err("the batch's record does not fit in memory"))?;
        for c in runs {
            values.extend_from_slice(&c.values);
        }
        let rows = values.len() / (n.max(1) * width.max(1));
        let shape_error = |e: numpy::ndarray::ShapeError| PyRuntimeError::new_err(e.to_string());
        if width == 0 {
            let arr = Array2::from_shape_vec((n, rows), values).map_err(shape_error)?;
            return Ok(PyArray2::from_owned_array(py, arr).into_any().unbind());
        }
        let arr = Array3::from_shape_vec((n, rows, width), values).map_err(shape_error)?;
        Ok(PyArray3::from_owned_array(py, arr).into_any().unbind())
    }
}

macro_rules! columns {
    ($( $name:ident [$width:literal] = |$x:ident| $value:expr ),+ $(,)?) => {
        /// The column buffers, sized before the run so that recording never reallocates.
        pub struct Columns {
            $( $name: Column, )+
        }

        /// The names of the record's columns, in order.
        pub const NAMES: &[&str] = &[$( stringify!($name) ),+];

        /// Each column's width: 0 for a 1-D array, else the `(n, width)` array's.
        pub const WIDTHS: &[usize] = &[$( $width ),+];

        /// The float64 values one recorded sample holds.
        pub const FLOATS_PER_SAMPLE: usize = {
            let (mut n, mut i) = (0, 0);
            while i < WIDTHS.len() {
                n += if WIDTHS[i] == 0 { 1 } else { WIDTHS[i] };
                i += 1;
            }
            n
        };

        impl Columns {
            /// Buffers for `rows` samples (a `MemoryError` if they do not fit).
            pub fn with_capacity(rows: usize) -> PyResult<Self> {
                let no_room = || {
                    PyMemoryError::new_err(format!(
                        "a record of {rows} samples does not fit in memory; raise record_every"
                    ))
                };
                Ok(Self { $( $name: Column::new($width, rows).ok_or_else(no_room)?, )+ })
            }

            /// The records of runs with equally many samples, as one dict whose arrays have
            /// a leading run axis (the memory of each column is freed as it is stacked).
            pub fn stack(mut runs: Vec<Self>, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
                let out = PyDict::new(py);
                $(
                    let parts: Vec<Column> = runs
                        .iter_mut()
                        .map(|r| core::mem::replace(&mut r.$name, Column { width: $width, values: Vec::new(), present: false }))
                        .collect();
                    out.set_item(stringify!($name), Column::stack(parts, py)?)?;
                )+
                Ok(out)
            }

            /// The columns as a dict of numpy arrays (or `None`).
            pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
                let out = PyDict::new(py);
                $( out.set_item(stringify!($name), self.$name.into_py(py)?)?; )+
                Ok(out)
            }
        }

        impl Recorder<f64> for Columns {
            fn record(&mut self, sample: &Sample<f64>) {
                $(
                    let $x = sample;
                    let value = $value;
                    self.$name.push(value.as_ref().map(|v| &v[..]));
                )+
            }
        }
    };
}

columns! {
    t[0] = |x| Some([x.t]),
    q[4] = |x| Some(<[f64; 4]>::from(x.q)),
    omega[3] = |x| Some(<[f64; 3]>::from(x.omega)),
    q_d[4] = |x| Some(<[f64; 4]>::from(x.q_d)),
    omega_d[3] = |x| Some(<[f64; 3]>::from(x.omega_d)),
    tau[3] = |x| Some(<[f64; 3]>::from(x.tau)),
    s[4] = |x| x.diagnostics.s.map(<[f64; 4]>::from),
    s_measured[4] = |x| x.diagnostics_measured.s.map(<[f64; 4]>::from),
    h[0] = |x| x.diagnostics.h.map(|h| [h]),
    q_e[4] = |x| Some(<[f64; 4]>::from(x.q_e)),
    omega_e[3] = |x| Some(<[f64; 3]>::from(x.omega_e)),
    q_err[0] = |x| Some([x.q_err]),
    q_err_measured[0] = |x| Some([x.q_err_measured]),
    energy[0] = |x| Some([x.energy]),
}
