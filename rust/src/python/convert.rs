//! Conversion and validation between Python objects and the core's fixed-size types.
//!
//! Every argument goes through here: it is converted to a float64 array (any real numeric
//! array-like is accepted; complex, boolean, object and string data are refused), its shape
//! is checked, every entry must be finite, and the rule of the argument (unit quaternion,
//! valid inertia, positive scalar, …) is checked. Every failure is a `ValueError` that
//! starts with the argument's name.

use nalgebra::{Matrix4, SMatrix, Vector3, Vector4};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;

use crate::error::ParamError;
use crate::inertia::{check_gain4, Inertia};
use crate::lagrange::Lagrangian;
use crate::s3::normalize;
use crate::ts3::tangent_part;

/// A `ValueError` whose message starts with the argument's name.
pub fn bad(name: &str, rule: impl core::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{name}: {rule}"))
}

/// Maps a core [`ParamError`] to a `ValueError` naming `name`.
pub fn param(name: &str) -> impl Fn(ParamError) -> PyErr + '_ {
    move |e| bad(name, e)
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
fn read_into(obj: &Bound<'_, PyAny>, name: &str, shape: &[usize], out: &mut [f64]) -> PyResult<()> {
    let py = obj.py();
    let converted;
    let arr = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) => a,
        Err(_) => {
            let any = asarray(py)?.call1((obj,)).map_err(|_| {
                bad(
                    name,
                    format!(
                        "must be a real numeric array of shape {}",
                        shape_text(shape)
                    ),
                )
            })?;
            let kind: char = any
                .getattr("dtype")
                .and_then(|d| d.getattr("kind"))
                .and_then(|k| k.extract())
                .unwrap_or('O');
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

/// A unit quaternion: finite, nonzero, and normalized if it is off unit norm.
pub fn quat(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vector4<f64>> {
    let x = vec4(obj, name)?;
    normalize(&x).ok_or_else(|| bad(name, ParamError::ZeroQuaternion))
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

/// A finite scalar.
pub fn finite(x: f64, name: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(bad(name, ParamError::NotFinite))
    }
}

/// A finite scalar `> 0`.
pub fn positive(x: f64, name: &str) -> PyResult<f64> {
    if finite(x, name)? > 0.0 {
        Ok(x)
    } else {
        Err(bad(name, format!("must be positive, got {x}")))
    }
}

/// A validated inertia tensor (3×3, finite, symmetric, positive definite).
pub fn inertia(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Inertia<f64>> {
    let m = matrix::<3, 3>(obj, name)?;
    Inertia::new(m).map_err(param(name))
}

/// The Lagrangian model of `inertia` with the virtual inertia `m0 ∈ [λmin, λmax]`.
pub fn lagrangian(inertia: Inertia<f64>, m0: f64) -> PyResult<Lagrangian<f64>> {
    Lagrangian::new(inertia, m0).map_err(|e| match e {
        ParamError::M0OutOfRange => bad(
            "m0",
            format!(
                "must lie in [lambda_min(M), lambda_max(M)] = [{:.6}, {:.6}] (lem2), got {m0}",
                inertia.lambda_min(),
                inertia.lambda_max()
            ),
        ),
        other => bad("m0", other),
    })
}

/// A symmetric positive-definite 4×4 gain.
pub fn gain4(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Matrix4<f64>> {
    let k = matrix::<4, 4>(obj, name)?;
    check_gain4(&k).map_err(param(name))
}

/// A group element `g = (q, p)` of TS³ from any pair (tuple, list, or a 2×4 array).
pub fn element(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vector4<f64>, Vector4<f64>)> {
    let rule = || bad(name, "must be a pair (q, p) of 4-vectors");
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .and_then(|it| it.collect())
        .map_err(|_| rule())?;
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
