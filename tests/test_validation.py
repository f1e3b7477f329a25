"""Input validation of every public function of geosmc.lie and geosmc.dynamics, and of
geosmc.RigidBody (constructor and step).

Each bad input is tried one at a time, from a valid baseline call. It must raise
``ValueError`` whose message names the argument (the package's messages start with
``"<name>: "``), never pyo3's ``PanicException`` (a ``BaseException``, so it is caught
here explicitly). A scalar argument of the wrong Python type (``dt="x"``) may raise pyo3's
``TypeError`` instead, as long as it names the argument (pyo3 attaches
``while processing '<name>'`` as a note).

Then the accepted forms: a quaternion off unit norm is normalized, and int, list,
non-contiguous and float32 inputs give the same result as the float64 array.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pytest
from helpers import (
    M0,
    _array_dtype_bads,
    _nonfinite,
    bad_inertia,
    bad_m0,
    bad_pos,
    bad_vec,
    expect_error,
)
from hypothesis import given
from strategies import EPS, PAPER_M, spd_inertias

import geosmc
from geosmc import dynamics as dy
from geosmc import lie

# ----------------------------------------------------------------------------- the baselines
# Baseline values are exact in float32, so float32 inputs give the same float64 values, and
# the tangent vector stays exactly tangent (0.5·0.5 − 0.5·0.5 = 0).

QUAT = np.array([0.5, -0.5, 0.5, 0.5])
QUAT_D = np.array([0.5, 0.5, 0.5, -0.5])
TANGENT = np.array([0.5, 0.5, 0.0, 0.0])  # QUAT · TANGENT = 0 exactly
VEC4 = np.array([0.5, 0.25, -1.0, 2.0])
VEC3 = np.array([0.25, -0.5, 1.0])
VEC3_B = np.array([-0.75, 0.125, 0.5])
ELEMENT = (QUAT, TANGENT)
LAM = 0.5
DT = 1e-3


@dataclass(frozen=True)
class Arg:
    """An argument: its rule (kind), its valid baseline value, and whether it is passed by
    keyword only / may be None."""

    kind: str
    value: Any
    optional: bool = False


@dataclass(frozen=True)
class Api:
    name: str
    func: Callable[..., Any]
    args: dict[str, Arg] = field(default_factory=dict)

    def call(self, **override):
        kwargs = {k: a.value for k, a in self.args.items()}
        kwargs.update(override)
        return self.func(**kwargs)


def _step(**kw):
    return geosmc.RigidBody(PAPER_M).step(**kw)


APIS = [
    Api("qmul", lie.qmul, {"a": Arg("quat", QUAT), "b": Arg("quat", QUAT_D)}),
    Api("qinv", lie.qinv, {"q": Arg("quat", QUAT)}),
    Api("J", lie.J, {"x": Arg("vec4", VEC4)}),
    Api("L", lie.L, {"x": Arg("vec4", VEC4)}),
    Api("Q", lie.Q, {"x": Arg("vec4", VEC4)}),
    Api("W", lie.W, {"x": Arg("vec4", VEC4)}),
    Api("rotation", lie.rotation, {"q": Arg("quat", QUAT)}),
    Api("qexp", lie.qexp, {"theta": Arg("vec3", VEC3)}),
    Api("qlog", lie.qlog, {"q": Arg("quat", QUAT)}),
    Api("to_scalar_last", lie.to_scalar_last, {"q": Arg("quat_batch", QUAT)}),
    Api("hat", lie.hat, {"u": Arg("vec3", VEC3)}),
    Api("vee", lie.vee, {"a": Arg("mat3", PAPER_M)}),
    Api("from_rotation", lie.from_rotation, {"r": Arg("rotation", np.eye(3))}),
    Api(
        "attitude_error",
        lie.attitude_error,
        {"r": Arg("rotation", np.eye(3)), "r_d": Arg("rotation", np.eye(3))},
    ),
    Api("from_scalar_last", lie.from_scalar_last, {"q": Arg("quat_batch", QUAT)}),
    Api(
        "tangent_mul",
        lie.tangent_mul,
        {"g1": Arg("element", ELEMENT), "g2": Arg("element", ELEMENT), "lam": Arg("pos", LAM)},
    ),
    Api("tangent_inv", lie.tangent_inv, {"g": Arg("element", ELEMENT)}),
    Api(
        "sliding_variable",
        lie.sliding_variable,
        {"g": Arg("element", ELEMENT), "lam": Arg("pos", LAM)},
    ),
    Api(
        "inertia_matrix",
        dy.inertia_matrix,
        {"q": Arg("quat", QUAT), "inertia": Arg("inertia", PAPER_M), "m0": Arg("m0", M0)},
    ),
    Api(
        "coriolis_matrix",
        dy.coriolis_matrix,
        {
            "q": Arg("quat", QUAT),
            "qdot": Arg("vec4", TANGENT),
            "inertia": Arg("inertia", PAPER_M),
            "m0": Arg("m0", M0),
            "h": Arg("vec3", VEC3, optional=True),
        },
    ),
    Api(
        "euler_rhs",
        dy.euler_rhs,
        {
            "q": Arg("quat", QUAT),
            "omega": Arg("vec3", VEC3),
            "tau": Arg("vec3", VEC3_B),
            "inertia": Arg("inertia", PAPER_M),
        },
    ),
    Api(
        "lagrange_qddot",
        dy.lagrange_qddot,
        {
            "q": Arg("quat", QUAT),
            "qdot": Arg("vec4", TANGENT),
            "tau": Arg("vec3", VEC3_B),
            "inertia": Arg("inertia", PAPER_M),
            "m0": Arg("m0", M0),
        },
    ),
    Api(
        "generalized_torque",
        dy.generalized_torque,
        {"q": Arg("quat", QUAT), "tau": Arg("vec3", VEC3)},
    ),
    Api("body_torque", dy.body_torque, {"q": Arg("quat", QUAT), "tau_bar": Arg("vec4", VEC4)}),
    Api(
        "tracking_error",
        dy.tracking_error,
        {
            "q": Arg("quat", QUAT),
            "omega": Arg("vec3", VEC3),
            "q_d": Arg("quat", QUAT_D),
            "omega_d": Arg("vec3", VEC3_B),
            "inertia": Arg("inertia", PAPER_M),
            "lam": Arg("pos", LAM),
            "tau": Arg("vec3", VEC3_B, optional=True),
            "omega_d_dot": Arg("vec3", VEC3, optional=True),
        },
    ),
    Api("RigidBody", geosmc.RigidBody, {"inertia": Arg("inertia", PAPER_M)}),
    Api(
        "RigidBody.step",
        _step,
        {
            "q": Arg("quat", QUAT),
            "omega": Arg("vec3", VEC3),
            "tau": Arg("vec3", VEC3_B),
            "dt": Arg("pos", DT),
        },
    ),
]


def test_every_public_name_has_an_api_entry():
    """The table above covers every public function of lie and dynamics, and RigidBody."""
    covered = {a.name for a in APIS}
    public = set(lie.__all__) | (set(dy.__all__) - {"TrackingError"})
    assert public <= covered | {"RigidBody"}
    assert "RigidBody.step" in covered


# ----------------------------------------------------------------------------- bad inputs
# The catalogue of bad values per kind is in helpers.py.


def bad_mat3():
    """Bad 3×3 matrices of any values: not finite, wrong shape, wrong dtype."""
    return [
        *_nonfinite(PAPER_M),
        ("shape(2,2)", np.eye(2), "value"),
        ("shape(4,4)", np.eye(4), "value"),
        ("shape(9,)", PAPER_M.ravel(), "value"),
        ("scalar", 5.0, "value"),
        *_array_dtype_bads((3, 3)),
    ]


def bad_element(arg: str):
    """Bad g: a bad q (named g[0]), a bad p (named g[1]), or not a pair (named g)."""
    out = []
    for bid, v, expect in bad_vec(QUAT, zero_bad=True):
        out.append((f"q-{bid}", (v, TANGENT), expect, f"{arg}[0]"))
    for bid, v, expect in bad_vec(TANGENT, zero_bad=False):
        out.append((f"p-{bid}", (QUAT, v), expect, f"{arg}[1]"))
    out += [
        ("p-not-tangent", (QUAT, QUAT), "value", f"{arg}[1]"),
        ("p-slightly-normal", (QUAT, TANGENT + 1e-6 * QUAT), "value", f"{arg}[1]"),
        (
            "p-not-tangent-at-identity",
            ([1.0, 0.0, 0.0, 0.0], [1e-3, 1.0, 0.0, 0.0]),
            "value",
            f"{arg}[1]",
        ),
        ("single", (QUAT,), "value", arg),
        ("triple", (QUAT, TANGENT, TANGENT), "value", arg),
        ("empty", (), "value", arg),
        ("flat-8", np.concatenate([QUAT, TANGENT]), "value", arg),
        ("scalar", 5.0, "value", arg),
        ("None", None, "value", arg),
        ("array-3x4", np.stack([QUAT, TANGENT, TANGENT]), "value", arg),
    ]
    return out


def _bad_cases():
    cases = []
    for api in APIS:
        for arg, spec in api.args.items():
            if spec.kind == "element":
                bads = bad_element(arg)
            else:
                if spec.kind == "quat":
                    raw = bad_vec(spec.value, zero_bad=True)
                elif spec.kind == "quat_batch":
                    raw = bad_vec(spec.value, zero_bad=False, batch=True)
                elif spec.kind in ("vec3", "vec4"):
                    raw = bad_vec(spec.value, zero_bad=False)
                elif spec.kind == "mat3":
                    raw = bad_mat3()
                elif spec.kind == "rotation":
                    raw = bad_mat3() + [
                        ("scaled", 2.0 * np.eye(3), "value"),
                        ("reflection", np.diag([1.0, 1.0, -1.0]), "value"),
                        ("ones", np.ones((3, 3)), "value"),
                    ]
                elif spec.kind == "inertia":
                    raw = bad_inertia()
                elif spec.kind == "pos":
                    raw = bad_pos()
                elif spec.kind == "m0":
                    raw = bad_m0()
                else:  # pragma: no cover
                    raise AssertionError(spec.kind)
                bads = [(bid, v, expect, arg) for bid, v, expect in raw]
            for bid, value, expect, name in bads:
                if spec.optional and value is None:
                    continue  # None means "use the default" for an optional argument
                cases.append(
                    pytest.param(api, arg, value, expect, name, id=f"{api.name}-{arg}-{bid}")
                )
    return cases


def _same_result(a, b) -> bool:
    """Two results are equal value by value (NaN equal to NaN: absent columns)."""
    if isinstance(a, dict):
        return (
            isinstance(b, dict)
            and a.keys() == b.keys()
            and all(_same_result(a[k], b[k]) for k in a)
        )
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same_result(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, (np.ndarray, float, np.floating)):
        return np.array_equal(np.asarray(a), np.asarray(b), equal_nan=True)
    if type(a).__eq__ is object.__eq__:  # an object without ==: its public values
        names = [n for n in dir(a) if not n.startswith("_") and not callable(getattr(a, n))]
        return type(a) is type(b) and all(_same_result(getattr(a, n), getattr(b, n)) for n in names)
    return a == b


@pytest.mark.parametrize("api", APIS, ids=[a.name for a in APIS])
def test_baseline_is_valid(api):
    """The valid call every bad-input case starts from returns, and returns the same value
    again: the cases below refuse one argument of a call that works."""
    first = api.call()
    assert _same_result(api.call(), first)


@pytest.mark.filterwarnings("error")  # a silent ComplexWarning cast would hide a bad input
@pytest.mark.parametrize(("api", "arg", "value", "expect", "name"), _bad_cases())
def test_bad_input_raises_value_error_naming_the_argument(api, arg, value, expect, name):
    expect_error(lambda: api.call(**{arg: value}), name, allow_type_error=expect == "type")


@pytest.mark.parametrize("arg", ["h"])
def test_optional_none_is_the_default_coriolis(arg):
    base = {"q": QUAT, "qdot": TANGENT, "inertia": PAPER_M, "m0": M0}
    np.testing.assert_array_equal(
        dy.coriolis_matrix(**base, **{arg: None}), dy.coriolis_matrix(**base)
    )


def test_optional_none_is_the_default_tracking_error():
    a = dy.tracking_error(QUAT, VEC3, QUAT_D, VEC3_B, PAPER_M, tau=None, omega_d_dot=None)
    b = dy.tracking_error(
        QUAT, VEC3, QUAT_D, VEC3_B, PAPER_M, tau=np.zeros(3), omega_d_dot=np.zeros(3)
    )
    np.testing.assert_array_equal(a.tau_c, b.tau_c)


# ----------------------------------------------------------------------------- m0 at the ends


M0_FUNCS = [
    ("inertia_matrix", lambda m, m0: dy.inertia_matrix(QUAT, m, m0)),
    ("coriolis_matrix", lambda m, m0: dy.coriolis_matrix(QUAT, TANGENT, m, m0)),
    ("lagrange_qddot", lambda m, m0: dy.lagrange_qddot(QUAT, TANGENT, VEC3, m, m0)),
]


@pytest.mark.parametrize("func", [f for _, f in M0_FUNCS], ids=[n for n, _ in M0_FUNCS])
@pytest.mark.parametrize(
    "m",
    [PAPER_M, np.diag([1.0, 2.0, 3.0]), 2.5 * np.eye(3)],
    ids=["eq:M", "diag", "sphere"],
)
def test_m0_exactly_at_the_eigenvalue_bounds_is_accepted(func, m):
    lo, _, hi = np.linalg.eigvalsh(m)
    for m0 in (lo, hi):
        assert np.all(np.isfinite(func(m, float(m0))))


@given(spd_inertias())
def test_m0_at_the_bounds_of_random_inertias_is_accepted(mm):
    m, _ = mm
    lo, _, hi = np.linalg.eigvalsh(m)
    # eigvalsh and the package's closed form agree to a few EPS · λmax; the package allows
    # 1000 EPS of slack, so the exact ends are accepted and 1e-6 beyond them is not.
    for m0 in (lo, hi):
        dy.inertia_matrix(QUAT, m, float(m0))
    expect_error(lambda: dy.inertia_matrix(QUAT, m, float(lo) * (1 - 1e-6)), "m0")
    expect_error(lambda: dy.inertia_matrix(QUAT, m, float(hi) * (1 + 1e-6)), "m0")


# Rigid bodies' inertias (λ3 ≤ λ1 + λ2) with two eigenvalues nearly coinciding.
NEAR_DEGENERATE = {
    "close-low-pair": [[5.0, 1e-8, 0.0], [1e-8, 5.0, 0.0], [0.0, 0.0, 9.0]],
    "close-high-pair": [[10.0, 1e-7, 0.0], [1e-7, 10.0, 0.0], [0.0, 0.0, 1.0]],
    "tiny-off-diagonal": [[0.9, 0.0, 0.0], [0.0, 0.5, 1e-9], [0.0, 1e-9, 0.5]],
}


@pytest.mark.parametrize("m", list(NEAR_DEGENERATE.values()), ids=list(NEAR_DEGENERATE))
def test_m0_bounds_of_inertias_with_close_eigenvalues(m):
    """lem2's range [λmin, λmax] is exact also when two eigenvalues of M nearly coincide:
    the ends are accepted, and 1e-9 (relative) beyond them is refused. eigvalsh is backward
    stable (error ≲ 3 EPS · λmax ≈ 7e-15 here), and the package allows 1000 EPS ≈ 2.2e-13 of
    slack, so 1e-9 is far outside both."""
    m = np.array(m)
    lo, _, hi = np.linalg.eigvalsh(m)
    dy.inertia_matrix(QUAT, m, float(lo))
    dy.inertia_matrix(QUAT, m, float(hi))
    expect_error(lambda: dy.inertia_matrix(QUAT, m, float(lo) * (1 - 1e-9)), "m0")
    expect_error(lambda: dy.inertia_matrix(QUAT, m, float(hi) * (1 + 1e-9)), "m0")


def test_inertia_symmetric_to_round_off_is_accepted():
    # An asymmetry of 1e-12 · max|M| is round-off (the package allows √EPS · max|M|).
    m = PAPER_M.copy()
    m[0, 1] += 1e-12 * np.abs(PAPER_M).max()
    assert np.sqrt(EPS) > 1e-12
    body = geosmc.RigidBody(m)
    assert np.array_equal(body.inertia, body.inertia.T)


def test_nearly_tangent_p_is_accepted_and_projected():
    # |q·p| = 1e-12 is round-off (the package allows 1e-9 max(1, ‖p‖)) and is projected away.
    p = TANGENT + 1e-12 * QUAT
    _, pi = lie.tangent_inv((QUAT, p))
    assert abs(QUAT @ np.concatenate([[pi[0]], -pi[1:]])) < 1e-15


# ----------------------------------------------------------------------------- accepted forms


def test_off_unit_quaternion_is_normalized():
    np.testing.assert_array_equal(lie.qmul([2, 0, 0, 0], [0, 3, 0, 0]), [0.0, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(lie.qinv([0, 0, 5, 0]), [0.0, 0.0, -1.0, 0.0])
    np.testing.assert_array_equal(lie.rotation([3, 0, 0, 0]), np.eye(3))
    np.testing.assert_array_equal(
        dy.inertia_matrix([7, 0, 0, 0], PAPER_M, M0), dy.inertia_matrix([1, 0, 0, 0], PAPER_M, M0)
    )
    # Huge and tiny norms do not overflow or underflow.
    np.testing.assert_array_equal(lie.qinv([1e300, 0, 0, 1e300]), lie.qinv([1, 0, 0, 1]))
    np.testing.assert_array_equal(lie.qinv([1e-300, 0, 0, 1e-300]), lie.qinv([1, 0, 0, 1]))
    # The group element's q is normalized too.
    q, _ = lie.tangent_inv(([2.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0]))
    np.testing.assert_array_equal(q, [1.0, 0.0, 0.0, 0.0])


def test_int_and_list_inputs():
    np.testing.assert_array_equal(lie.qmul([0, 1, 0, 0], [0, 0, 1, 0]), [0.0, 0.0, 0.0, 1.0])
    np.testing.assert_array_equal(
        lie.qmul(np.array([0, 1, 0, 0], dtype=np.int32), np.array([0, 0, 1, 0], dtype=np.uint8)),
        [0.0, 0.0, 0.0, 1.0],
    )
    np.testing.assert_array_equal(lie.J([1, 2, 3, 4]), lie.J(np.array([1.0, 2.0, 3.0, 4.0])))
    np.testing.assert_array_equal(lie.qexp([0, 0, 0]), [1.0, 0.0, 0.0, 0.0])
    m_int = [[4, 1, 0], [1, 8, 0], [0, 0, 9]]
    m_flt = np.array(m_int, dtype=np.float64)
    np.testing.assert_array_equal(
        dy.inertia_matrix([1, 0, 0, 0], m_int, 6),
        dy.inertia_matrix(np.array([1.0, 0, 0, 0]), m_flt, 6.0),
    )
    body = geosmc.RigidBody(m_int)
    np.testing.assert_array_equal(body.inertia, m_flt)
    a = body.step([1, 0, 0, 0], [0, 0, 1], [1, 0, 0], 1)
    b = body.step(np.array([1.0, 0, 0, 0]), np.array([0.0, 0, 1]), np.array([1.0, 0, 0]), 1.0)
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)
    g = lie.tangent_mul(([1, 0, 0, 0], [0, 1, 0, 0]), [[0, 1, 0, 0], [0, 0, 0, 0]], 1)
    h = lie.tangent_mul(
        (np.array([1.0, 0, 0, 0]), np.array([0.0, 1, 0, 0])),
        (np.array([0.0, 1, 0, 0]), np.zeros(4)),
        1.0,
    )
    for x, y in zip(g, h, strict=True):
        np.testing.assert_array_equal(x, y)
    e1 = dy.tracking_error([1, 0, 0, 0], [0, 0, 1], [0, 1, 0, 0], [1, 0, 0], m_int, lam=1)
    e2 = dy.tracking_error(
        np.array([1.0, 0, 0, 0]),
        np.array([0.0, 0, 1]),
        np.array([0.0, 1, 0, 0]),
        np.array([1.0, 0, 0]),
        m_flt,
        lam=1.0,
    )
    np.testing.assert_array_equal(e1.p_e, e2.p_e)
    np.testing.assert_array_equal(e1.tau_c, e2.tau_c)


def _non_contiguous(a: np.ndarray) -> np.ndarray:
    """The same values as a strided view (every other element of a bigger array)."""
    a = np.asarray(a, dtype=np.float64)
    big = np.full(tuple(2 * s for s in a.shape), 999.0)
    big[tuple(slice(None, None, 2) for _ in a.shape)] = a
    view = big[tuple(slice(None, None, 2) for _ in a.shape)]
    assert not view.flags.c_contiguous
    return view


def _reversed_view(a: np.ndarray) -> np.ndarray:
    """The same values as a view with negative strides."""
    a = np.asarray(a, dtype=np.float64)
    flipped = np.ascontiguousarray(a[(slice(None, None, -1),) * a.ndim])
    return flipped[(slice(None, None, -1),) * a.ndim]


FORMS: dict[str, Callable[[np.ndarray], Any]] = {
    "list": lambda a: np.asarray(a).tolist(),
    "strided": _non_contiguous,
    "reversed": _reversed_view,
    "fortran": lambda a: np.asfortranarray(np.asarray(a, dtype=np.float64)),
    "float32": lambda a: np.asarray(a, dtype=np.float32),
    "readonly": lambda a: _readonly(a),
}


def _readonly(a):
    b = np.array(a, dtype=np.float64)
    b.flags.writeable = False
    return b


def _results(r) -> list[np.ndarray]:
    if isinstance(r, np.ndarray):
        return [r]
    if isinstance(r, tuple):
        return list(r)
    if isinstance(r, dy.TrackingError):
        return [r.q_e, r.omega_e, r.qdot_e, r.p_e, r.w_r, r.tau_c]
    if isinstance(r, geosmc.RigidBody):
        return [r.inertia]
    raise AssertionError(type(r))


def _form_cases():
    cases = []
    for api in APIS:
        for arg, spec in api.args.items():
            if spec.kind in ("pos", "m0"):
                continue
            for form in FORMS:
                cases.append(pytest.param(api, arg, form, id=f"{api.name}-{arg}-{form}"))
    return cases


@pytest.mark.parametrize(("api", "arg", "form"), _form_cases())
def test_accepted_array_forms_give_the_same_result(api, arg, form):
    spec = api.args[arg]
    convert = FORMS[form]
    if spec.kind == "element":
        q, p = spec.value
        value = (convert(q), convert(p))
        q64, p64 = np.asarray(value[0], np.float64), np.asarray(value[1], np.float64)
        reference = (q64, p64)
    else:
        value = convert(spec.value)
        reference = np.asarray(value, dtype=np.float64)
    got = _results(api.call(**{arg: value}))
    want = _results(api.call(**{arg: reference}))
    assert len(got) == len(want)
    for g, w in zip(got, want, strict=True):
        assert g.dtype == np.float64
        np.testing.assert_array_equal(g, w)


@pytest.mark.parametrize("form", ["list-of-lists", "2x4-array", "tuple-of-lists"])
def test_element_container_forms(form):
    q, p = ELEMENT
    g = {
        "list-of-lists": [q.tolist(), p.tolist()],
        "2x4-array": np.stack([q, p]),
        "tuple-of-lists": (q.tolist(), p.tolist()),
    }[form]
    for got, want in zip(
        lie.tangent_mul(g, g, LAM), lie.tangent_mul(ELEMENT, ELEMENT, LAM), strict=True
    ):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(lie.sliding_variable(g, LAM), lie.sliding_variable(ELEMENT, LAM))


def test_inputs_are_not_modified():
    q, m = QUAT.copy(), PAPER_M.copy()
    dy.inertia_matrix(q * 3.0, m, M0)
    geosmc.RigidBody(m).step(q, VEC3, VEC3_B, DT)
    np.testing.assert_array_equal(q, QUAT)
    np.testing.assert_array_equal(m, PAPER_M)
