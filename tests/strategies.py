"""Shared hypothesis strategies and small numpy references for the Python test suite.

Imported as ``from strategies import ...``; ``tests/conftest.py`` puts this directory on
``sys.path`` (``tests`` is not a package: it is shared with the Rust integration tests).

Every reference here is written from the paper's formulas in plain numpy, independently of
the package, so that the tests compare the package against the paper and not against itself.
"""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

# Machine epsilon of float64: the unit of every tolerance in this suite.
EPS = float(np.finfo(np.float64).eps)

# eq:M — the inertia tensor of the paper's simulations (kg m²).
PAPER_M = np.array(
    [
        [3.6046, -0.0706, 0.1491],
        [-0.0706, 8.6868, 0.0449],
        [0.1491, 0.0449, 9.3484],
    ]
)

IDENTITY_Q = np.array([1.0, 0.0, 0.0, 0.0])


# --------------------------------------------------------------------------- numpy references


def hat(u: np.ndarray) -> np.ndarray:
    """The cross-product matrix u^ with u^ v = u × v (§1.1 of the paper)."""
    return np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])


def j_ref(x: np.ndarray) -> np.ndarray:
    """eq:J, J(x) = [-x⃗ᵀ; x0 I3 + x⃗^], built from the formula."""
    return np.vstack([-x[1:], x[0] * np.eye(3) + hat(x[1:])])


def l_ref(x: np.ndarray) -> np.ndarray:
    """eq:L, L(x) = [-x⃗ᵀ; x0 I3 - x⃗^], built from the formula."""
    return np.vstack([-x[1:], x[0] * np.eye(3) - hat(x[1:])])


def rodrigues_axis_angle(theta: np.ndarray) -> np.ndarray:
    """exp(θ^) = I + sin|θ| K + (1 − cos|θ|) K², K = (θ/|θ|)^ (no SciPy)."""
    angle = float(np.linalg.norm(theta))
    if angle == 0.0:
        return np.eye(3)
    k = hat(theta / angle)
    return np.eye(3) + np.sin(angle) * k + (1.0 - np.cos(angle)) * (k @ k)


def rotation_ref(q: np.ndarray) -> np.ndarray:
    """R(q) = I3 + 2 q0 q⃗^ + 2 (q⃗^)² of §2 for a unit q."""
    v = hat(q[1:])
    return np.eye(3) + 2.0 * q[0] * v + 2.0 * (v @ v)


def project_tangent(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The tangent part v − (qᵀv) q of v at the unit q."""
    return v - q * float(q @ v)


def on_subgroup(q: np.ndarray, lam: float) -> np.ndarray:
    """eq:SubG: the p with s(q, p) = 0, p = −λ (q0 q − 1̄)."""
    return -lam * (q[0] * q - IDENTITY_Q)


def assert_close(actual, expected, atol: float, what: str = "") -> None:
    """Absolute comparison: every tolerance of this suite is an absolute round-off bound."""
    np.testing.assert_allclose(
        np.asarray(actual), np.asarray(expected), rtol=0.0, atol=atol, err_msg=what
    )


# --------------------------------------------------------------------------- strategies


def floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Finite floats in [lo, hi] (no NaN, no infinity)."""
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def vectors(n: int, scale: float = 1.0) -> st.SearchStrategy[np.ndarray]:
    """float64 vectors of length n with entries in [-scale, scale]."""
    return st.lists(floats(-scale, scale), min_size=n, max_size=n).map(
        lambda xs: np.array(xs, dtype=np.float64)
    )


def vectors3(scale: float = 5.0) -> st.SearchStrategy[np.ndarray]:
    """3-vectors with entries in [-scale, scale]."""
    return vectors(3, scale)


def vectors4(scale: float = 2.0) -> st.SearchStrategy[np.ndarray]:
    """4-vectors (any point of ℝ⁴, not normalized) with entries in [-scale, scale]."""
    return vectors(4, scale)


def unit_quaternions() -> st.SearchStrategy[np.ndarray]:
    """Unit quaternions: a point of [-1, 1]⁴ with norm in [0.1, 1] (bounded away from 0, so
    the division is well conditioned; inside the ball, so the direction is uniform), then
    normalized."""
    return (
        vectors(4, 1.0)
        .filter(lambda x: 0.1 <= np.linalg.norm(x) <= 1.0)
        .map(lambda x: x / np.linalg.norm(x))
    )


def unit_vectors3() -> st.SearchStrategy[np.ndarray]:
    """Unit 3-vectors (directions), by the same rejection as :func:`unit_quaternions`."""
    return (
        vectors(3, 1.0)
        .filter(lambda x: 0.1 <= np.linalg.norm(x) <= 1.0)
        .map(lambda x: x / np.linalg.norm(x))
    )


@st.composite
def tangent_vectors(draw, q: np.ndarray, scale: float = 2.0) -> np.ndarray:
    """A tangent vector at the unit q: the projection of a vector of [-scale, scale]⁴."""
    return project_tangent(q, draw(vectors4(scale)))


@st.composite
def quaternions_and_tangents(draw, scale: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """A pair (q, p) with q ∈ S³ and p ∈ T_qS³ (an element of TS³)."""
    q = draw(unit_quaternions())
    return q, draw(tangent_vectors(q, scale))


def lambdas() -> st.SearchStrategy[float]:
    """The TS³ parameter λ in [0.01, 10]."""
    return floats(0.01, 10.0)


@st.composite
def sliding_elements(draw, lam: float) -> tuple[np.ndarray, np.ndarray]:
    """An element (q, −λ(q0 q − 1̄)) of the sliding subgroup H (eq:SubG)."""
    q = draw(unit_quaternions())
    return q, on_subgroup(q, lam)


def rotation_from_quaternion(q: np.ndarray) -> np.ndarray:
    """An orthogonal matrix built in numpy (not by the package) from a unit quaternion."""
    return rotation_ref(q)


@st.composite
def spd_inertias(draw, lo: float = 0.5, hi: float = 20.0) -> tuple[np.ndarray, float]:
    """A random rigid body's inertia M = R diag(a, b, c) Rᵀ and m0 ∈ [λmin(M), λmax(M)]
    (lem2), endpoints included. The principal moments come from mass second moments
    x, y, z ∈ [lo/2, hi/2]: a = y + z, b = x + z, c = x + y, so a, b, c ∈ [lo, hi] (condition
    number ≤ hi/lo = 40) and they satisfy the triangle inequality, as every body's do."""
    r = rotation_from_quaternion(draw(unit_quaternions()))
    x, y, z = (draw(floats(lo / 2, hi / 2)) for _ in range(3))
    eig = np.array([y + z, x + z, x + y])
    m = r @ np.diag(eig) @ r.T
    m = 0.5 * (m + m.T)
    lmin, lmax = np.linalg.eigvalsh(m)[[0, 2]]
    t = draw(floats(0.0, 1.0))
    m0 = float(np.clip(lmin + t * (lmax - lmin), lmin, lmax))
    return m, m0


def paper_inertia() -> st.SearchStrategy[tuple[np.ndarray, float]]:
    """eq:M with m0 ∈ [λmin(M), λmax(M)]."""
    lmin, lmax = np.linalg.eigvalsh(PAPER_M)[[0, 2]]
    return floats(float(lmin), float(lmax)).map(lambda m0: (PAPER_M.copy(), m0))


def inertias() -> st.SearchStrategy[tuple[np.ndarray, float]]:
    """Random SPD inertias, and the paper's eq:M, each with a valid m0."""
    return st.one_of(spd_inertias(), paper_inertia())


@st.composite
def spd_gains4(draw, lo: float = 0.1, scale: float = 3.0) -> np.ndarray:
    """A random symmetric positive-definite 4×4 gain K = lo I4 + A Aᵀ with the entries of A in
    [-scale, scale], so λmin(K) ≥ lo and K is in general not diagonal (K_r, K_s, Λ)."""
    a = np.array([[draw(floats(-scale, scale)) for _ in range(4)] for _ in range(4)])
    k = lo * np.eye(4) + a @ a.T
    return 0.5 * (k + k.T)
