//! Conversion and validation between Python objects and the core's fixed-size types.
//!
//! Every argument goes through here: it is converted to a float64 array (any real numeric
//! array-like is accepted; complex, boolean, object and string data are refused) and its
//! shape is checked, and every entry must be finite (the one rule of this layer, for the
//! plain maps of `lie` and `dynamics` that have no rule of their own). The rule of the argument (finite, unit quaternion, valid inertia, SPD
//! gain, …) is the core's: a core [`ParamError`] becomes a `ValueError` whose message starts
//! with the argument's name ([`value_error`]). Nothing is checked twice.

use nalgebra::{SMatrix, Vector3, Vector4};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBool, PyFloat, PyInt};

use geosmc::error::ParamError;
use geosmc::inertia::Inertia;
use geosmc::s3::unit;
use geosmc::ts3::tangent_part;

/// What was wrong with a scalar argument, kept until its name is known.
#[derive(Clone, Debug)]
enum ScalarError {
    /// Not a number of the accepted kinds (a `TypeError`).
    Type(String),
    /// A number out of the representable range (a `ValueError`).
    Value(String),
}

impl ScalarError {
    fn named(self, name: &str) -> PyErr {
        match self {
            Self::Type(why) => PyTypeError::new_err(format!("{name}: {why}")),
            Self::Value(why) => PyValueError::new_err(format!("{name}: {why}")),
        }
    }
}

/// Ctrl-C stays Ctrl-C: `e` itself when it is not an `Exception` (a `KeyboardInterrupt`
/// raised while an argument was being converted, a `SystemExit`), else the error `or` makes
/// (the rule the argument broke, naming it). Every conversion that turns a Python error into
/// a rule goes through here or [`soft`].
pub fn or_interrupt(py: Python<'_>, e: PyErr, or: impl FnOnce() -> PyErr) -> PyErr {
    if e.is_instance_of::<PyException>(py) {
        or()
    } else {
        e
    }
}

/// `r` as `Some`, or `None` for an `Exception` (the value is not of the kind asked); an
/// error that is not an `Exception` (Ctrl-C) is passed on ([`or_interrupt`]).
pub fn soft<T>(py: Python<'_>, r: PyResult<T>) -> PyResult<Option<T>> {
    match r {
        Ok(v) => Ok(Some(v)),
        Err(e) if e.is_instance_of::<PyException>(py) => Ok(None),
        Err(e) => Err(e),
    }
}

/// The numpy dtype kind of a numpy scalar or 0-d array (`None` for anything else).
fn numpy_scalar_kind(obj: &Bound<'_, PyAny>) -> PyResult<Option<char>> {
    let py = obj.py();
    let ndim = obj.getattr("ndim").and_then(|n| n.extract::<usize>());
    if soft(py, ndim)? != Some(0) {
        return Ok(None);
    }
    let kind = obj.getattr("dtype").and_then(|d| d.getattr("kind"));
    soft(py, kind.and_then(|k| k.extract::<char>()))
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string())
}

/// The one rule for numeric scalars: a Python int or float, or a numpy integer or floating
/// scalar; never a bool (Python's or numpy's), a string or anything else.
fn classify_real(obj: &Bound<'_, PyAny>) -> PyResult<Result<f64, ScalarError>> {
    let kind = numpy_scalar_kind(obj)?;
    if obj.is_instance_of::<PyBool>() || kind == Some('b') {
        return Ok(Err(ScalarError::Type(
            "must be a real number, not a bool".into(),
        )));
    }
    let numeric = obj.is_instance_of::<PyFloat>()
        || obj.is_instance_of::<PyInt>()
        || matches!(kind, Some('i' | 'u' | 'f'));
    if !numeric {
        return Ok(Err(ScalarError::Type(format!(
            "must be a real number (an int, a float or a numpy integer or floating scalar), got {}",
            type_name(obj)
        ))));
    }
    let range = || ScalarError::Value("must be a real number within float64's range".into());
    Ok(soft(obj.py(), obj.extract::<f64>())?.ok_or_else(range))
}

/// As [`classify_real`] for a non-negative integer: a Python int or a numpy integer scalar.
fn classify_count(obj: &Bound<'_, PyAny>) -> PyResult<Result<u64, ScalarError>> {
    let kind = numpy_scalar_kind(obj)?;
    if obj.is_instance_of::<PyBool>() || kind == Some('b') {
        return Ok(Err(ScalarError::Type(
            "must be an integer, not a bool".into(),
        )));
    }
    if !(obj.is_instance_of::<PyInt>() || matches!(kind, Some('i' | 'u'))) {
        return Ok(Err(ScalarError::Type(format!(
            "must be an integer (an int or a numpy integer scalar), got {}",
            type_name(obj)
        ))));
    }
    let range = || {
        ScalarError::Value(format!(
            "must be a non-negative integer below 2**64, got {}",
            obj.str().map_or_else(|_| "?".to_owned(), |s| s.to_string())
        ))
    };
    Ok(soft(obj.py(), obj.extract::<u64>())?.ok_or_else(range))
}

/// An argument whose conversion error waits until its name is known: extraction fails only
/// for Ctrl-C (a `KeyboardInterrupt` is passed on as itself), and `get(name)` returns the
/// value or the error naming `name` (pyo3's own note naming the argument exists only on
/// Python ≥ 3.11).
macro_rules! deferred {
    ($(#[$doc:meta])* $name:ident($ty:ty) = $classify:expr) => {
        $(#[$doc])*
        #[derive(Clone, Debug)]
        pub struct $name(Result<$ty, ScalarError>);

        impl $name {
            /// The value, or a `TypeError` / `ValueError` naming `name`.
            pub fn get(self, name: &str) -> PyResult<$ty> {
                self.0.map_err(|e| e.named(name))
            }
        }

        impl<'a, 'py> FromPyObject<'a, 'py> for $name {
            type Error = PyErr;

            fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
                Ok(Self($classify(&obj)?))
            }
        }
    };
}

deferred! {
    /// A real scalar argument (the rule of [`classify_real`]).
    Real(f64) = classify_real
}

deferred! {
    /// A non-negative integer argument (the rule of [`classify_count`]).
    Count(u64) = classify_count
}

deferred! {
    /// A string argument (a choice such as `sign_mode` or `plant`).
    Text(String) = |obj: &Bound<'_, PyAny>| -> PyResult<Result<String, ScalarError>> {
        let kind = || ScalarError::Type(format!("must be a string, got {}", type_name(obj)));
        Ok(soft(obj.py(), obj.extract::<String>())?.ok_or_else(kind))
    }
}

impl Real {
    /// A default value.
    pub const fn of(x: f64) -> Self {
        Self(Ok(x))
    }
}

impl Count {
    /// A default value.
    pub const fn of(n: u64) -> Self {
        Self(Ok(n))
    }
}

impl Text {
    /// A default value.
    pub fn of(s: &str) -> Self {
        Self(Ok(s.to_owned()))
    }
}

/// An optional [`Real`] (`None` stays `None`).
pub fn real_opt(x: Option<Real>, name: &str) -> PyResult<Option<f64>> {
    x.map(|r| r.get(name)).transpose()
}

/// A `ValueError` whose message starts with the argument's name.
pub fn bad(name: &str, rule: impl core::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {rule}"))
}

/// The core's [`ParamError`] as a `ValueError("<param>: <rule>[, got <value>]")`.
#[allow(clippy::needless_pass_by_value)]
pub fn value_error(e: ParamError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The core's [`ParamError`] for an argument whose name is only known at run time (the
/// items of a TS³ pair, `g1[0]`): the same message under `name`.
pub fn value_error_as(name: &str) -> impl Fn(ParamError) -> PyErr + '_ {
    move |e| {
        // The core's text ("<param>: <rule>, got <value>") under the run-time name.
        let text = e.to_string();
        let rest = text.strip_prefix(e.param).unwrap_or(&text);
        PyValueError::new_err(format!("{name}{rest}"))
    }
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The `numpy.asarray` function, imported once.
fn asarray(py: Python<'_>) -> PyResult<&Bound<'_, PyAny>> {
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    ASARRAY.import(py, "numpy", "asarray")
}

/// Reads `obj` as a float64 array of exactly `shape` into `out` (row-major order).
pub fn read_into(
    obj: &Bound<'_, PyAny>,
    name: &str,
    shape: &[usize],
    out: &mut [f64],
) -> PyResult<()> {
    let py = obj.py();
    let converted;
    let arr = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) => a,
        Err(_) => {
            let any = asarray(py)?.call1((obj,)).map_err(|e| {
                or_interrupt(py, e, || {
                    bad(
                        name,
                        format!(
                            "must be a real numeric array of shape {}",
                            shape_text(shape)
                        ),
                    )
                })
            })?;
            let kind = any.getattr("dtype").and_then(|d| d.getattr("kind"));
            let kind = soft(py, kind.and_then(|k| k.extract::<char>()))?.unwrap_or('O');
            if !matches!(kind, 'i' | 'u' | 'f') {
                return Err(bad(
                    name,
                    format!(
                        "must be a real numeric array of shape {}",
                        shape_text(shape)
                    ),
                ));
            }
            converted = any
                .call_method1("astype", ("float64",))?
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(|_| bad(name, "could not be converted to float64"))?;
            &converted
        }
    };
    if arr.shape() != shape {
        return Err(bad(
            name,
            format!(
                "must have shape {}, got {}",
                shape_text(shape),
                shape_text(arr.shape())
            ),
        ));
    }
    let ro = arr
        .try_readonly()
        .map_err(|_| bad(name, "array is being written elsewhere"))?;
    for (o, v) in out.iter_mut().zip(ro.as_array().iter()) {
        if !v.is_finite() {
            return Err(bad(name, "must be finite (no NaN or infinity)"));
        }
        *o = *v;
    }
    Ok(())
}

/// A finite `R×C` matrix (a vector when `C = 1`, read from a 1-D array).
pub fn matrix<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &str,
) -> PyResult<SMatrix<f64, R, C>> {
    let mut buf = [[0.0; C]; R];
    let flat = buf.as_flattened_mut();
    if C == 1 {
        read_into(obj, name, &[R], flat)?;
    } else {
        read_into(obj, name, &[R, C], flat)?;
    }
    Ok(SMatrix::from_fn(|i, j| buf[i][j]))
}

/// A finite 3-vector.
pub fn vec3(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector3<f64>> {
    matrix::<3, 1>(obj, name)
}

/// A finite 4-vector (not normalized).
pub fn vec4(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector4<f64>> {
    matrix::<4, 1>(obj, name)
}

/// A unit quaternion: finite, nonzero, used as given when unit to round-off and normalized
/// otherwise ([`unit`]), so a quaternion the core returned comes back bit for bit.
pub fn quat(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector4<f64>> {
    let x = vec4(obj, name)?;
    unit(&x, "q").map_err(value_error_as(name))
}

/// A tangent vector `p ∈ T_qS³` at the unit `q`: `|qᵀp|` may differ from 0 only by
/// round-off (`1e-9 · max(1, ‖p‖)`); the remainder is projected away.
pub fn tangent(obj: &Bound<'_, PyAny>, name: &str, q: &Vector4<f64>) -> PyResult<Vector4<f64>> {
    let p = vec4(obj, name)?;
    let normal = q.dot(&p);
    if normal.abs() > 1e-9 * p.norm().max(1.0) {
        return Err(bad(
            name,
            format!("must be tangent to q (q·p = 0), got q·p = {normal:.3e}"),
        ));
    }
    Ok(tangent_part(q, &p))
}

/// A validated inertia tensor (3×3, finite, symmetric, positive definite), named `name` in
/// errors (the plant's `inertia` or a controller's `inertia_model`).
pub fn inertia(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Inertia<f64>> {
    let m = matrix::<3, 3>(obj, name)?;
    Inertia::new(m).map_err(value_error_as(name))
}

/// A real number given as a Python `int`/`float`, a numpy number or a 0-d array (never a
/// `bool`, a string or a complex number); `None` for anything else. Ctrl-C is passed on.
pub fn scalar(obj: &Bound<'_, PyAny>) -> PyResult<Option<f64>> {
    let py = obj.py();
    let Some(arr) = soft(py, asarray(py).and_then(|f| f.call1((obj,))))? else {
        return Ok(None);
    };
    if !matches!(numpy_scalar_kind(&arr)?, Some('i' | 'u' | 'f')) {
        return Ok(None);
    }
    soft(
        py,
        arr.call_method0("item").and_then(|x| x.extract::<f64>()),
    )
}

/// A group element `g = (q, p)` of TS³ from any pair (tuple, list, or a 2×4 array).
pub fn element(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vector4<f64>, Vector4<f64>)> {
    let rule = || bad(name, "must be a pair (q, p) of 4-vectors");
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .and_then(|it| it.collect())
        .map_err(|e| or_interrupt(obj.py(), e, rule))?;
    let [q, p] = items.as_slice() else {
        return Err(rule());
    };
    let q = quat(q, &format!("{name}[0]"))?;
    let p = tangent(p, &format!("{name}[1]"), &q)?;
    Ok((q, p))
}

/// Refuses a non-finite result: finite inputs so large that float64 overflows.
fn finite_result<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> PyResult<()> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(PyValueError::new_err(
            "result: not finite (float64 overflow); the inputs are too large in magnitude",
        ))
    }
}

/// A 1-D float64 array of a vector; a ValueError if any entry is not finite.
pub fn out_vec<'py, const N: usize>(
    py: Python<'py>,
    v: &SMatrix<f64, N, 1>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    finite_result(v)?;
    Ok(PyArray1::from_slice(py, v.as_slice()))
}

/// A 2-D float64 array of a matrix (row-major, as numpy prints it); a ValueError if any
/// entry is not finite.
pub fn out_mat<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    finite_result(m)?;
    Ok(PyArray2::from_owned_array(
        py,
        Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)]),
    ))
}
