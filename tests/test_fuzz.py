"""Fuzzing the Python API (issue 5): random shapes, dtypes, NaN, inf, huge and tiny values.

Every call must end in a clean ``ValueError`` / ``TypeError`` or return finite float64
results; never ``PanicException`` (a ``BaseException``), a crash or a hang.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import geosmc
from geosmc import dynamics, lie

M = geosmc.PAPER_INERTIA

SPECIAL = [0.0, -0.0, 1.0, -1.0, np.nan, np.inf, -np.inf, 1e308, -1e308, 1e-308, 5e-324, 1e154]

scalars = st.one_of(
    st.sampled_from(SPECIAL),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(2**70), 2**70),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
    st.complex_numbers(max_magnitude=1e3),
)


@st.composite
def arrays(draw):
    """Array-likes of any small shape and of many dtypes, with special values mixed in."""
    shape = draw(st.lists(st.integers(0, 5), min_size=0, max_size=3))
    n = int(np.prod(shape)) if shape else 1
    values = draw(
        st.lists(st.one_of(st.sampled_from(SPECIAL), st.floats(-1e6, 1e6)), min_size=n, max_size=n)
    )
    a = np.array(values, dtype=np.float64).reshape(shape)
    kind = draw(st.sampled_from(["f8", "f4", "i8", "c16", "bool", "object", "str", "list"]))
    if kind == "list":
        return a.tolist()
    with np.errstate(all="ignore"):
        if kind in ("i8", "bool"):
            return np.nan_to_num(a, nan=0, posinf=0, neginf=0).clip(-1e9, 1e9).astype(kind)
        if kind == "str":
            return a.astype(str)
        return a.astype(kind)


anything = st.one_of(arrays(), scalars)


def good_args():
    q = np.array([0.5, 0.5, 0.5, 0.5])
    w = np.array([0.1, -0.2, 0.3])
    p = np.array([-0.5, 0.5, -0.5, 0.5])  # tangent to q
    return {
        "qmul": (lie.qmul, [q, q]),
        "qinv": (lie.qinv, [q]),
        "J": (lie.J, [q]),
        "Q": (lie.Q, [q]),
        "rotation": (lie.rotation, [q]),
        "qexp": (lie.qexp, [w]),
        "qlog": (lie.qlog, [q]),
        "tangent_mul": (lie.tangent_mul, [(q, p), (q, p), 0.1]),
        "sliding_variable": (lie.sliding_variable, [(q, p), 0.1]),
        "to_scalar_last": (lie.to_scalar_last, [q]),
        "inertia_matrix": (dynamics.inertia_matrix, [q, M, 6.0]),
        "coriolis_matrix": (dynamics.coriolis_matrix, [q, p, M, 6.0]),
        "euler_rhs": (dynamics.euler_rhs, [q, w, w, M]),
        "lagrange_qddot": (dynamics.lagrange_qddot, [q, p, w, M, 6.0]),
        "tracking_error": (dynamics.tracking_error, [q, w, q, w, M]),
        "RigidBody.step": (lambda *a: geosmc.RigidBody(M).step(*a), [q, w, w, 1e-3]),
        "GSMC.torque": (lambda *a: geosmc.GSMC(M).torque(*a), [q, w, q, w, w]),
        "EuclideanSMC.torque": (lambda *a: geosmc.EuclideanSMC(M).torque(*a), [q, w, q, w, w]),
        "GSMC": (lambda *a: geosmc.GSMC(*a), [M]),
        "RigidBody": (lambda *a: geosmc.RigidBody(*a), [M]),
    }


CALLS = good_args()


def _finite(result) -> bool:
    if isinstance(result, tuple):
        return all(_finite(r) for r in result)
    if isinstance(result, np.ndarray):
        return result.dtype == np.float64 and bool(np.isfinite(result).all())
    if isinstance(result, dynamics.TrackingError):
        return all(_finite(getattr(result, k)) for k in ("q_e", "omega_e", "p_e", "w_r", "tau_c"))
    return True  # objects (controllers, bodies)


def _check(fn, args) -> None:
    try:
        result = fn(*args)
    except (ValueError, TypeError):
        return
    except BaseException as exc:  # PanicException and anything else unclean
        raise AssertionError(f"unclean {type(exc).__name__}: {exc}") from exc
    assert _finite(result), result


@settings(max_examples=300)
@given(name=st.sampled_from(sorted(CALLS)), slot=st.integers(0, 4), value=anything)
def test_one_bad_argument_gives_a_clean_error_or_a_finite_result(name, slot, value):
    fn, args = CALLS[name]
    args = list(args)
    args[slot % len(args)] = value
    _check(fn, args)


@settings(max_examples=100)
@given(name=st.sampled_from(sorted(CALLS)), values=st.lists(anything, min_size=5, max_size=5))
def test_all_arguments_random(name, values):
    fn, args = CALLS[name]
    _check(fn, values[: len(args)])


@settings(max_examples=60)
@given(
    key=st.sampled_from(
        ["lam", "m0", "k_r", "q0", "omega0", "omega_d", "noise", "tau_max", "disturbance", "dt"]
    ),
    value=anything,
)
def test_simulate_with_one_random_override(key, value):
    kw = {"t_final": 0.05, key: value}
    try:
        r = geosmc.simulate("gsmc", "ideal", **kw)
    except (ValueError, TypeError, geosmc.SimulationError):
        return
    except BaseException as exc:
        raise AssertionError(f"unclean {type(exc).__name__}: {exc}") from exc
    assert np.isfinite(r.q).all() and np.isfinite(r.tau).all()
