//! The record of `geosmc.simulate`: one column per quantity of a [`Sample`], written once in
//! the `columns!` table below (name, width, the stage that produces it, value). A column is a
//! 1-D array (width 0) or an `(n, width)` array. A run allocates and writes only the columns
//! of the stages it has ([`Stages`]): the others are `None`, and so is an optional column
//! (the sliding variable, the sign) that the controller never reported, NaN in the rows where
//! it was absent.

use numpy::ndarray::{Array2, Array3};
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadwriteArray1};
use pyo3::exceptions::{PyMemoryError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::types::PySlice;

use geosmc::any_vehicle::AnyVehicle;
use geosmc::closed_loop::{Options, Recorder, Sample};
use geosmc::controllers::Diagnostics;

/// A stage of the loop that writes columns of the record.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// The body, the reference, the torque and the tracking error: every run.
    Plant,
    /// The controller's sliding variable (the GSMC's `s`, the baseline's `s0`).
    Sliding,
    /// The controller's sign `h`.
    Sign,
    /// The reaction wheels.
    Wheels,
    /// The sensors and the estimator.
    Estimator,
}

/// The stages a run has, and so the columns it records.
#[derive(Clone, Copy, Debug)]
pub struct Stages {
    sliding: bool,
    sign: bool,
    wheels: bool,
    estimator: bool,
}

impl Stages {
    /// The stages of a run on `body` with `options`, of a controller whose diagnostics look
    /// like `diagnostics` (`None`: a Python controller, which may report a sliding variable
    /// and a sign in any sample).
    pub fn of(
        body: &AnyVehicle<f64>,
        options: &Options<f64>,
        diagnostics: Option<Diagnostics<f64>>,
    ) -> Self {
        Self {
            sliding: diagnostics.is_none_or(|d| d.s.is_some()),
            sign: diagnostics.is_none_or(|d| d.h.is_some()),
            wheels: matches!(body, AnyVehicle::Wheels(_)),
            estimator: options.flight().is_some(),
        }
    }

    /// Whether the run has `stage`.
    pub fn has(self, stage: Stage) -> bool {
        match stage {
            Stage::Plant => true,
            Stage::Sliding => self.sliding,
            Stage::Sign => self.sign,
            Stage::Wheels => self.wheels,
            Stage::Estimator => self.estimator,
        }
    }
}

/// One column of a run's record, written in place into the numpy array it is returned from:
/// its cells row by row (`width` values a row, 1 for a 1-D column), the next row, and whether
/// any row had a value. A column the run does not record has no cells.
///
/// The array is numpy's own (allocated before the run, zeroed lazily by the kernel), so a
/// large record gets numpy's huge-page advice and the first touch of its memory costs a
/// fault per 2 MiB instead of per 4 KiB: with 4 KiB pages the faults were most of what
/// recording every sample cost (benches/README.md, "What the record costs").
struct Column<'a> {
    cells: &'a mut [f64],
    row: usize,
    present: bool,
}

impl Column<'_> {
    /// Writes one row (`N` values: the width, 1 for a 1-D column), NaN if absent. The
    /// width is known at compile time, so the copy is a few moves, not a `memcpy` call.
    #[inline(always)]
    fn push<const N: usize>(&mut self, value: Option<[f64; N]>) {
        // A column without cells is one the run does not record; past the last row (which
        // the loop never reaches) nothing is written.
        let at = self.row * N;
        if let Some(cells) = self.cells.get_mut(at..at + N) {
            match value {
                Some(v) => {
                    cells.copy_from_slice(&v);
                    self.present = true;
                }
                None => cells.copy_from_slice(&[f64::NAN; N]),
            }
            self.row += 1;
        }
    }
}

/// A column of the record as the record returns it: the view `[start, start + rows·width)`
/// of the record's one array, shaped `(rows,)` or `(rows, width)`, or `None` if no row of the
/// column had a value (or the run does not record it).
fn finished<'py>(
    py: Python<'py>,
    buffer: &Bound<'py, PyArray1<f64>>,
    span: Option<(usize, usize)>,
    rows: usize,
    width: usize,
    present: bool,
) -> PyResult<Py<PyAny>> {
    match span {
        Some((start, len)) if present || rows == 0 => {
            let view =
                buffer.get_item(PySlice::new(py, start as isize, (start + len) as isize, 1))?;
            Ok(if width == 0 {
                view.unbind()
            } else {
                view.call_method1("reshape", ((rows, width),))?.unbind()
            })
        }
        _ => Ok(py.None()),
    }
}

macro_rules! columns {
    ($( $name:ident [$width:literal] @ $stage:ident = |$x:ident| $value:expr ),+ $(,)?) => {
        /// A run's record as numpy holds it: one array, allocated before the run at its final
        /// size, in which each recorded column is a contiguous span (returned as a view).
        pub struct Arrays<'py> {
            buffer: Bound<'py, PyArray1<f64>>,
            $( $name: Option<(usize, usize)>, )+
            rows: usize,
        }

        /// The record as the run writes it: one [`Column`] per array, in place.
        pub struct Columns<'a> {
            $( $name: Column<'a>, )+
        }

        /// Whether each column had a value in some row, after the run.
        pub struct Present {
            $( $name: bool, )+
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

        impl<'py> Arrays<'py> {
            /// The array for `rows` samples of the columns of `stages` (a `MemoryError` if it
            /// does not fit). One array, not one per column: a record of more than 4 MiB gets
            /// numpy's huge-page advice, so the kernel faults its memory in 2 MiB at a time.
            pub fn new(py: Python<'py>, rows: usize, stages: Stages) -> PyResult<Self> {
                let no_room = || {
                    PyMemoryError::new_err(format!(
                        "a record of {rows} samples does not fit in memory; raise record_every"
                    ))
                };
                let mut end = 0usize;
                let mut span = |kept: bool, width: usize| -> PyResult<Option<(usize, usize)>> {
                    if !kept {
                        return Ok(None);
                    }
                    let len = rows.checked_mul(usize::max(width, 1)).ok_or_else(no_room)?;
                    let start = end;
                    end = end.checked_add(len).ok_or_else(no_room)?;
                    Ok(Some((start, len)))
                };
                $( let $name = span(stages.has(Stage::$stage), $width)?; )+
                let buffer = PyArray1::zeros(py, end, false);
                Ok(Self { buffer, $( $name, )+ rows })
            }

            /// The columns to write, in place, while `guard` (numpy's borrow flag) lives.
            pub fn guard(&self) -> PyResult<PyReadwriteArray1<'py, f64>> {
                self.buffer.try_readwrite().map_err(|e| PyRuntimeError::new_err(e.to_string()))
            }

            /// The columns in the array that `guard` lends.
            pub fn columns<'g>(&self, guard: &'g mut PyReadwriteArray1<'py, f64>) -> PyResult<Columns<'g>> {
                let mut rest = guard.as_slice_mut().map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
                $(
                    let cells = match self.$name {
                        Some((_, len)) => {
                            let (cells, tail) = rest.split_at_mut(len);
                            rest = tail;
                            cells
                        }
                        None => &mut [],
                    };
                    let $name = Column { cells, row: 0, present: false };
                )+
                let _ = rest;
                Ok(Columns { $( $name, )+ })
            }

            /// The columns as a dict of numpy arrays (or `None`).
            pub fn into_dict(self, py: Python<'py>, present: &Present) -> PyResult<Bound<'py, PyDict>> {
                let out = PyDict::new(py);
                $( out.set_item(stringify!($name), finished(py, &self.buffer, self.$name, self.rows, $width, present.$name)?)?; )+
                Ok(out)
            }
        }

        impl Columns<'_> {
            /// Which columns had a value in some row.
            pub fn present(&self) -> Present {
                Present { $( $name: self.$name.present, )+ }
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
            /// not fit). The columns of stages the batch does not have are given no memory:
            /// no run of the batch can report them, so they are `None`, as a column no run
            /// reported is.
            pub fn with_capacity(runs: usize, rows: usize, stages: Stages) -> PyResult<Self> {
                let no_room = || {
                    PyMemoryError::new_err(format!(
                        "a record of {runs} runs of {rows} samples does not fit in memory; \
                         raise record_every or split the batch"
                    ))
                };
                let buffer = |stage: Stage, width: usize| -> PyResult<Vec<f64>> {
                    if !stages.has(stage) {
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
                Ok(Self { $( $name: buffer(Stage::$stage, $width)?, )+ runs, rows, present: 0 })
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

        impl Recorder<f64> for Columns<'_> {
            fn record(&mut self, sample: &Sample<f64>) {
                $(
                    let $x = sample;
                    self.$name.push($value);
                )+
            }
        }
    };
}

columns! {
    t[0] @ Plant = |x| Some([x.t]),
    q[4] @ Plant = |x| Some(<[f64; 4]>::from(x.q)),
    omega[3] @ Plant = |x| Some(<[f64; 3]>::from(x.omega)),
    q_d[4] @ Plant = |x| Some(<[f64; 4]>::from(x.q_d)),
    omega_d[3] @ Plant = |x| Some(<[f64; 3]>::from(x.omega_d)),
    tau[3] @ Plant = |x| Some(<[f64; 3]>::from(x.tau)),
    s[4] @ Sliding = |x| x.diagnostics.s.map(<[f64; 4]>::from),
    s_measured[4] @ Sliding = |x| x.diagnostics_measured.s.map(<[f64; 4]>::from),
    h[0] @ Sign = |x| x.diagnostics.h.map(|h| [h]),
    q_e[4] @ Plant = |x| Some(<[f64; 4]>::from(x.q_e)),
    omega_e[3] @ Plant = |x| Some(<[f64; 3]>::from(x.omega_e)),
    q_err[0] @ Plant = |x| Some([x.q_err]),
    q_err_measured[0] @ Plant = |x| Some([x.q_err_measured]),
    energy[0] @ Plant = |x| Some([x.energy]),
    wheel_speed[4] @ Wheels = |x| x.wheels.map(|w| w.speed),
    wheel_torque[4] @ Wheels = |x| x.wheels.map(|w| w.torque),
    q_hat[4] @ Estimator = |x| x.estimate.map(|e| <[f64; 4]>::from(e.q_hat)),
    omega_hat[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.omega_hat)),
    omega_gyro[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.omega_gyro)),
    bias_hat[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.bias_hat)),
    bias[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.bias)),
    estimation_error[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.attitude_error)),
    sigma_attitude[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.sigma_attitude)),
    sigma_bias[3] @ Estimator = |x| x.estimate.map(|e| <[f64; 3]>::from(e.sigma_bias)),
    nees[0] @ Estimator = |x| x.estimate.map(|e| [e.nees]),
    nis[0] @ Estimator = |x| x.estimate.map(|e| [e.nis]),
}
