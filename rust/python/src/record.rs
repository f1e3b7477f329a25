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

            /// The columns as a dict of numpy arrays (or `None`).
            pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
                let out = PyDict::new(py);
                $( out.set_item(stringify!($name), self.$name.into_py(py)?)?; )+
                Ok(out)
            }
        }

        /// The record of a batch, allocated once at its final size: one buffer per column for
        /// every run, `(runs, rows)` or `(runs, rows, width)`, NaN until written. Each run
        /// writes its own rows in place through a [`Rows`] view, so the peak memory is the
        /// record itself (no per-run buffers to stack), and the arrays go to numpy unmoved.
        pub struct BatchColumns {
            $( $name: Vec<f64>, )+
            runs: usize,
            rows: usize,
            present: u32,
        }

        /// One run's rows of a [`BatchColumns`]: a view per column, and the next row.
        pub struct Rows<'a> {
            $( $name: &'a mut [f64], )+
            row: usize,
            present: u32,
        }

        impl BatchColumns {
            /// The record of `runs` runs of `rows` samples each (a `MemoryError` if it does
            /// not fit). The columns named in `absent` are given no memory: no run of the
            /// batch can report them (the wheels' without wheels, the estimate's without
            /// sensors), so they are `None`, as a column no run reported is.
            pub fn with_capacity(runs: usize, rows: usize, absent: &[&str]) -> PyResult<Self> {
                let no_room = || {
                    PyMemoryError::new_err(format!(
                        "a record of {runs} runs of {rows} samples does not fit in memory; \
                         raise record_every or split the batch"
                    ))
                };
                let buffer = |name: &str, width: usize| -> PyResult<Vec<f64>> {
                    if absent.contains(&name) {
                        return Ok(Vec::new());
                    }
                    let len = runs
                        .checked_mul(rows)
                        .and_then(|n| n.checked_mul(usize::max(width, 1)))
                        .ok_or_else(no_room)?;
                    let mut v = Vec::new();
                    v.try_reserve_exact(len).map_err(|_| no_room())?;
                    v.resize(len, f64::NAN);
                    Ok(v)
                };
                Ok(Self { $( $name: buffer(stringify!($name), $width)?, )+ runs, rows, present: 0 })
            }

            /// The views of runs `first..first + count` (fewer past the last run).
            pub fn rows(&mut self, first: usize, count: usize) -> Vec<Rows<'_>> {
                let (rows, end) = (self.rows, (first + count).min(self.runs));
                $(
                    // An absent column (no memory) gives every run an empty view.
                    let per_run = if self.$name.is_empty() { 0 } else { rows * usize::max($width, 1) };
                    let mut $name = self.$name[first * per_run..end * per_run]
                        .chunks_exact_mut(per_run.max(1));
                )+
                (first..end)
                    .map(|_| Rows { $( $name: $name.next().unwrap_or_default(), )+ row: 0, present: 0 })
                    .collect()
            }

            /// Notes the columns some run reported ([`Rows::reported`]; an optional column
            /// is `None` when no run of the batch had it).
            pub fn seen(&mut self, reported: u32) {
                self.present |= reported;
            }

            /// The columns as a dict of numpy arrays with a leading run axis (or `None`).
            pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
                let out = PyDict::new(py);
                let (runs, rows, present) = (self.runs, self.rows, self.present);
                let mut bit = 0;
                let shape_error =
                    |e: numpy::ndarray::ShapeError| PyRuntimeError::new_err(e.to_string());
                $(
                    let value: Py<PyAny> = if present >> bit & 1 == 0 && runs * rows > 0 {
                        py.None()
                    } else if $width == 0 {
                        PyArray2::from_owned_array(py, Array2::from_shape_vec((runs, rows), self.$name).map_err(shape_error)?).into_any().unbind()
                    } else {
                        PyArray3::from_owned_array(py, Array3::from_shape_vec((runs, rows, $width), self.$name).map_err(shape_error)?).into_any().unbind()
                    };
                    out.set_item(stringify!($name), value)?;
                    bit += 1;
                )+
                let _ = bit;
                Ok(out)
            }
        }

        impl Rows<'_> {
            /// The columns (bit `i`: the `i`-th) that any of `views` recorded.
            pub fn reported(views: &[Self]) -> u32 {
                views.iter().fold(0, |a, r| a | r.present)
            }
        }

        impl Recorder<f64> for Rows<'_> {
            fn record(&mut self, sample: &Sample<f64>) {
                let row = self.row;
                let mut bit = 0;
                $(
                    let $x = sample;
                    let width = usize::max($width, 1);
                    if let (Some(v), Some(cells)) = ($value, self.$name.get_mut(row * width..(row + 1) * width)) {
                        cells.copy_from_slice(&v[..]);
                        self.present |= 1 << bit;
                    }
                    bit += 1;
                )+
                let _ = bit;
                self.row += 1;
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

/// The columns only a vehicle on wheels reports.
pub const WHEEL_COLUMNS: &[&str] = &["wheel_speed", "wheel_torque"];

/// The columns only a run with sensors (the flight stage's estimate) reports.
pub const ESTIMATE_COLUMNS: &[&str] = &[
    "q_hat",
    "omega_hat",
    "omega_gyro",
    "bias_hat",
    "bias",
    "estimation_error",
    "sigma_attitude",
    "sigma_bias",
    "nees",
    "nis",
];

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
    wheel_speed[4] = |x| x.wheels.map(|w| w.speed),
    wheel_torque[4] = |x| x.wheels.map(|w| w.torque),
    q_hat[4] = |x| x.estimate.map(|e| <[f64; 4]>::from(e.q_hat)),
    omega_hat[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.omega_hat)),
    omega_gyro[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.omega_gyro)),
    bias_hat[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.bias_hat)),
    bias[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.bias)),
    estimation_error[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.attitude_error)),
    sigma_attitude[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.sigma_attitude)),
    sigma_bias[3] = |x| x.estimate.map(|e| <[f64; 3]>::from(e.sigma_bias)),
    nees[0] = |x| x.estimate.map(|e| [e.nees]),
    nis[0] = |x| x.estimate.map(|e| [e.nis]),
}
