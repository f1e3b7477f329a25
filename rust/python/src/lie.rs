//! Bindings of S³ and TS³ (`geosmc.lie`): conversion and validation only.

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use super::convert::{Real, bad, element, matrix, out_mat, out_vec, quat, value_error, vec3, vec4};
use geosmc::ts3::{Ts3, Ts3Element};
use geosmc::{s3, so3};

type Arr1<'py> = Bound<'py, PyArray1<f64>>;
type Arr2<'py> = Bound<'py, PyArray2<f64>>;
type Pair<'py> = (Arr1<'py>, Arr1<'py>);

/// Hamilton product a ⊗ b = Q(a) b of two unit quaternions (eq:Q), scalar first.
/// Inputs off unit norm are normalized; a zero quaternion is a ValueError.
#[pyfunction]
fn qmul<'py>(a: &Bound<'py, PyAny>, b: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let py = a.py();
    let (a, b) = (quat(a, "a")?, quat(b, "b")?);
    out_vec(py, &s3::qmul(&a, &b))
}

/// Inverse q⁻¹ = q* = [q0, -q⃗] of a unit quaternion (lem3). Normalizes q first.
#[pyfunction]
fn qinv<'py>(q: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let u = quat(q, "q")?;
    out_vec(q.py(), &s3::conj(&u))
}

/// eq:J: J(x) = [-x⃗ᵀ; x0 I3 + x⃗^] (4×3) for any x in R⁴ (not normalized).
#[pyfunction(name = "J")]
fn jmap<'py>(x: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    out_mat(x.py(), &s3::jmap(&vec4(x, "x")?))
}

/// eq:L: L(x) = [-x⃗ᵀ; x0 I3 - x⃗^] (4×3) for any x in R⁴ (not normalized).
#[pyfunction(name = "L")]
fn lmap<'py>(x: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    out_mat(x.py(), &s3::lmap(&vec4(x, "x")?))
}

/// eq:Q: Q(x) = [x J(x)] (4×4), left multiplication Q(x) y = x ⊗ y; any x in R⁴.
#[pyfunction(name = "Q")]
fn qmat<'py>(x: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    out_mat(x.py(), &s3::qmat(&vec4(x, "x")?))
}

/// eq:Q: W(x) = [x L(x)] (4×4), right multiplication W(x) y = y ⊗ x; any x in R⁴.
#[pyfunction(name = "W")]
fn wmat<'py>(x: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    out_mat(x.py(), &s3::wmat(&vec4(x, "x")?))
}

/// Rotation matrix R(q) = I3 + 2 q0 q⃗^ + 2 (q⃗^)² (Rodrigues, §2), body to inertial.
/// Normalizes q first.
#[pyfunction]
fn rotation<'py>(q: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    let u = quat(q, "q")?;
    out_mat(q.py(), &s3::rotation(&u))
}

/// Exponential of a body rotation vector theta (rad): the unit quaternion of the rotation
/// by the angle ‖theta‖ about theta/‖theta‖, [cos(‖θ‖/2), sin(‖θ‖/2) θ/‖θ‖].
#[pyfunction]
fn qexp<'py>(theta: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let th = vec3(theta, "theta")?;
    if !s3::norm3(&th).is_finite() {
        return Err(bad(
            "theta",
            "must have a finite norm (an angle below ~1.8e308 rad)",
        ));
    }
    out_vec(theta.py(), &s3::exp(&th))
}

/// Logarithm, the inverse of qexp: 2 atan2(‖q⃗‖, q0) q⃗/‖q⃗‖. exp(log q) = q for every q;
/// the angle is ≤ π for q0 ≥ 0 and in (π, 2π] for q0 < 0 (the long way round).
/// Normalizes q first.
#[pyfunction]
fn qlog<'py>(q: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let u = quat(q, "q")?;
    out_vec(q.py(), &s3::log(&u))
}

/// The cross-product matrix u^ (3×3) with u^ v = u × v (§1.1; the hat map of so(3)).
#[pyfunction]
fn hat<'py>(u: &Bound<'py, PyAny>) -> PyResult<Arr2<'py>> {
    out_mat(u.py(), &s3::hat(&vec3(u, "u")?))
}

/// The vee map of so(3), the inverse of hat: the vector of the skew part of a 3×3 matrix,
/// ((A − Aᵀ)/2)^∨.
#[pyfunction]
fn vee<'py>(a: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    out_vec(a.py(), &so3::vee(&matrix::<3, 3>(a, "a")?))
}

/// A rotation matrix argument: 3×3, checked by the core (orthogonal, det +1, to 1e-9).
fn rotation_matrix(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<nalgebra::Matrix3<f64>> {
    so3::checked_rotation(&matrix::<3, 3>(obj, name)?, name).map_err(value_error)
}

/// The unit quaternion (q0 ≥ 0) of a rotation matrix of SO(3), by Shepperd's method (accurate
/// at every angle); rotation(from_rotation(R)) = R. R must be orthogonal with det +1 to within
/// 1e-9.
#[pyfunction]
fn from_rotation<'py>(r: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    out_vec(r.py(), &so3::from_rotation(&rotation_matrix(r, "r")?))
}

/// Lee's attitude error on SO(3), e_R = ½(R_dᵀR − RᵀR_d)^∨ (ACC 2011), of the attitudes R and
/// R_d (3×3 rotation matrices).
#[pyfunction]
fn attitude_error<'py>(r: &Bound<'py, PyAny>, r_d: &Bound<'py, PyAny>) -> PyResult<Arr1<'py>> {
    let (m, m_d) = (rotation_matrix(r, "r")?, rotation_matrix(r_d, "r_d")?);
    out_vec(r.py(), &so3::attitude_error(&m, &m_d))
}

fn pair<'py>(py: Python<'py>, g: &Ts3Element<f64>) -> PyResult<Pair<'py>> {
    Ok((out_vec(py, &g.q)?, out_vec(py, &g.p)?))
}

/// eq:GPct: the product g1·g2 on TS³ with parameter lam > 0. Each g is a pair (q, p)
/// with p tangent to q (q·p = 0 up to round-off, then projected); q is normalized.
#[pyfunction]
fn tangent_mul<'py>(
    g1: &Bound<'py, PyAny>,
    g2: &Bound<'py, PyAny>,
    lam: Real,
) -> PyResult<Pair<'py>> {
    let (q1, p1) = element(g1, "g1")?;
    let (q2, p2) = element(g2, "g2")?;
    let group = Ts3::new(lam.get("lam")?).map_err(value_error)?;
    let g = group.mul(&Ts3Element::new(q1, p1), &Ts3Element::new(q2, p2));
    pair(g1.py(), &g)
}

/// lem3: the inverse g⁻¹ = (q*, p*) on TS³ (independent of lambda).
#[pyfunction]
fn tangent_inv<'py>(g: &Bound<'py, PyAny>) -> PyResult<Pair<'py>> {
    let (q, p) = element(g, "g")?;
    // λ does not enter the inverse (lem3); any positive value gives the same result.
    let inv = Ts3::new(1.0)
        .map_err(value_error)?
        .inv(&Ts3Element::new(q, p));
    pair(g.py(), &inv)
}

/// eq:s: the sliding variable s(g) = p + lam (q0 q − 1̄) of g = (q, p); H = {s = 0}.
#[pyfunction]
fn sliding_variable<'py>(g: &Bound<'py, PyAny>, lam: Real) -> PyResult<Arr1<'py>> {
    let (q, p) = element(g, "g")?;
    let s = Ts3::new(lam.get("lam")?)
        .map_err(value_error)?
        .sliding_variable(&Ts3Element::new(q, p));
    out_vec(g.py(), &s)
}

/// Registers the functions of `geosmc.lie`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(qmul, m)?)?;
    m.add_function(wrap_pyfunction!(qinv, m)?)?;
    m.add_function(wrap_pyfunction!(jmap, m)?)?;
    m.add_function(wrap_pyfunction!(lmap, m)?)?;
    m.add_function(wrap_pyfunction!(qmat, m)?)?;
    m.add_function(wrap_pyfunction!(wmat, m)?)?;
    m.add_function(wrap_pyfunction!(rotation, m)?)?;
    m.add_function(wrap_pyfunction!(qexp, m)?)?;
    m.add_function(wrap_pyfunction!(qlog, m)?)?;
    m.add_function(wrap_pyfunction!(tangent_mul, m)?)?;
    m.add_function(wrap_pyfunction!(tangent_inv, m)?)?;
    m.add_function(wrap_pyfunction!(sliding_variable, m)?)?;
    m.add_function(wrap_pyfunction!(hat, m)?)?;
    m.add_function(wrap_pyfunction!(vee, m)?)?;
    m.add_function(wrap_pyfunction!(from_rotation, m)?)?;
    m.add_function(wrap_pyfunction!(attitude_error, m)?)?;
    Ok(())
}
