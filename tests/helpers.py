"""Helpers shared by the Python test modules (imported as ``from helpers import ...``;
``tests/conftest.py`` puts this directory on ``sys.path``): the catalogue of bad values per
kind of argument, the check that an error names its argument, and small references used by
several modules. Test modules import from here, never from each other.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from strategies import PAPER_M

import geosmc
from geosmc import lie

LMIN, _, LMAX = np.linalg.eigvalsh(PAPER_M)
M0 = 6.0  # Table 1, inside [λmin, λmax] = [3.60, 9.35] of eq:M

# ----------------------------------------------------------------------------- bad values
# Each bad value: (id, value, expect) with expect "value" (ValueError only) or "type" (a wrong
# Python type for a float parameter: a TypeError naming the argument is accepted).


def _array_dtype_bads(n_shape: tuple[int, ...]) -> list[tuple[str, Any, str]]:
    ones = np.ones(n_shape)
    return [
        ("str", "abcd", "value"),
        ("str-list", np.full(n_shape, "1").tolist(), "value"),
        ("complex", ones.astype(complex), "value"),
        ("complex-list", (ones * 1j).tolist(), "value"),
        ("object", ones.astype(object), "value"),
        ("None", None, "value"),
        ("bool", ones.astype(bool), "value"),
    ]


def _with(a: np.ndarray, index, value) -> np.ndarray:
    b = np.array(a, dtype=np.float64)
    b[index] = value
    return b


def _nonfinite(a: np.ndarray) -> list[tuple[str, Any, str]]:
    first = (0,) * a.ndim
    last = tuple(s - 1 for s in a.shape)
    return [
        ("nan-first", _with(a, first, np.nan), "value"),
        ("nan-last", _with(a, last, np.nan), "value"),
        ("inf", _with(a, last, np.inf), "value"),
        ("-inf", _with(a, first, -np.inf), "value"),
        ("nan-list", _with(a, last, np.nan).tolist(), "value"),
    ]


def bad_vec(value: np.ndarray, *, zero_bad: bool, batch: bool = False):
    n = value.shape[0]
    bads = _nonfinite(value)
    shapes = {
        3: [(4,), (2,), (3, 1), (3, 3)],
        4: [(3,), (5,), (4, 1), (3, 3), (2, 2)],
    }[n]
    if not batch:
        shapes = shapes + [(1, n)]
    for shape in shapes:
        bads.append((f"shape{shape}", np.ones(shape), "value"))
    bads += [
        ("scalar", 1.0, "value"),
        ("np-scalar", np.float64(1.0), "value"),
        ("empty", [], "value"),
        ("ragged", [1.0, [2.0, 3.0]] + [0.0] * (n - 2), "value"),
    ]
    bads += _array_dtype_bads((n,))
    if zero_bad:
        bads.append(("zero", np.zeros(n), "value"))
    return bads


def bad_inertia():
    m = PAPER_M
    asym = m.copy()
    asym[0, 1] += 1e-3
    return [
        *_nonfinite(m),
        ("shape(2,2)", np.eye(2), "value"),
        ("shape(4,4)", np.eye(4), "value"),
        ("shape(3,)", np.ones(3), "value"),
        ("shape(4,)", np.ones(4), "value"),
        ("shape(3,4)", np.ones((3, 4)), "value"),
        ("shape(9,)", m.ravel(), "value"),
        ("scalar", 5.0, "value"),
        ("ragged", [[1.0, 0.0, 0.0], [0.0, 1.0], [0.0, 0.0, 1.0]], "value"),
        *_array_dtype_bads((3, 3)),
        ("non-symmetric", asym, "value"),
        ("upper-triangular", np.triu(m), "value"),
        ("indefinite", np.diag([1.0, -1.0, 2.0]), "value"),
        ("negative-definite", -m, "value"),
        ("singular", np.diag([1.0, 0.0, 2.0]), "value"),
        ("rank-one", np.outer([1.0, 2.0, 3.0], [1.0, 2.0, 3.0]), "value"),
        ("zero", np.zeros((3, 3)), "value"),
        ("ill-conditioned", np.diag([1.0, 1.0, 1e-300]), "value"),
    ]


def bad_pos():
    return [
        ("zero", 0.0, "value"),
        ("minus-zero", -0.0, "value"),
        ("negative", -1.0, "value"),
        ("tiny-negative", -1e-300, "value"),
        ("nan", float("nan"), "value"),
        ("inf", float("inf"), "value"),
        ("-inf", float("-inf"), "value"),
        ("str", "x", "type"),
        ("None", None, "type"),
        ("complex", 1j, "type"),
        ("list", [1.0], "type"),
    ]


def bad_m0():
    return [
        ("below-lambda-min", LMIN * (1 - 1e-9), "value"),
        ("far-below", 1.0, "value"),
        ("zero", 0.0, "value"),
        ("negative", -M0, "value"),
        ("above-lambda-max", LMAX * (1 + 1e-9), "value"),
        ("far-above", 100.0, "value"),
        ("nan", float("nan"), "value"),
        ("inf", float("inf"), "value"),
        ("-inf", float("-inf"), "value"),
        ("str", "x", "type"),
        ("None", None, "type"),
        ("complex", 6j, "type"),
    ]


def bad_gain(n: int):
    """Bad n×n gains (a positive scalar k is a valid gain, meaning k·I)."""
    k = 3.0 * np.eye(n)
    asym = k.copy()
    asym[0, 1] += 1e-3
    spd = 3.0 * np.eye(n) + 0.3 * (np.eye(n, k=1) + np.eye(n, k=-1))
    return [
        *_nonfinite(k),
        (f"shape({n - 1},{n - 1})", np.eye(n - 1), "value"),
        (f"shape({n + 1},{n + 1})", np.eye(n + 1), "value"),
        (f"shape({n},)", np.ones(n), "value"),
        (f"shape({n * n},)", k.ravel(), "value"),
        (f"shape(1,{n},{n})", k[None], "value"),
        ("zero-scalar", 0.0, "value"),
        ("negative-scalar", -3.0, "value"),
        ("nan-scalar", float("nan"), "value"),
        ("inf-scalar", float("inf"), "value"),
        ("bool-scalar", True, "value"),
        ("str-scalar", "3", "value"),
        ("empty", [], "value"),
        *_array_dtype_bads((n, n)),
        ("non-symmetric", asym, "value"),
        ("upper-triangular", np.triu(spd), "value"),
        ("indefinite", np.diag([1.0, -1.0] + [1.0] * (n - 2)), "value"),
        ("negative-definite", -k, "value"),
        ("singular", np.diag([1.0, 0.0] + [1.0] * (n - 2)), "value"),
        ("zero", np.zeros((n, n)), "value"),
    ]


def bad_gain4():
    """Bad 4×4 gains (K_r, K_s, Λ)."""
    return bad_gain(4)


def bad_gain3():
    """Bad 3×3 gains (k_d, k_Omega, P)."""
    return bad_gain(3)


def bad_sign_mode():
    return [
        (name, v, "value")
        for name, v in [
            ("empty", ""),
            ("None-str", "None"),
            ("upper", "NONE"),
            ("capitalised", "Hysteresis"),
            ("trailing-space", "memoryless "),
            ("unknown", "switching"),
        ]
    ] + [("int", 1, "type"), ("None", None, "type"), ("bytes", b"none", "type")]


def bad_hysteresis():
    return [
        ("zero", 0.0, "value"),
        ("minus-zero", -0.0, "value"),
        ("one", 1.0, "value"),
        ("above-one", 1.5, "value"),
        ("negative", -0.1, "value"),
        ("nan", float("nan"), "value"),
        ("inf", float("inf"), "value"),
        ("str", "x", "type"),
        ("None", None, "type"),
    ]


# ----------------------------------------------------------------------------- errors


def _mentions(exc: BaseException, name: str) -> bool:
    msg = str(exc)
    notes = "\n".join(getattr(exc, "__notes__", []))
    return msg.startswith(f"{name}:") or f"'{name}'" in msg or f"'{name}'" in notes


def expect_error(call: Callable[[], Any], name: str, allow_type_error: bool = False) -> None:
    """Runs call and checks it raises ValueError (or TypeError if allowed) naming name."""
    try:
        result = call()
    except (KeyboardInterrupt, SystemExit):
        raise
    except BaseException as exc:  # noqa: BLE001 — PanicException derives from BaseException
        allowed = (ValueError, TypeError) if allow_type_error else (ValueError,)
        assert isinstance(exc, allowed), (
            f"expected ValueError naming {name!r}, got {type(exc).__module__}."
            f"{type(exc).__qualname__}: {exc}"
        )
        assert _mentions(exc, name), (
            f"{type(exc).__name__} does not name {name!r}: {exc!s} "
            f"(notes: {getattr(exc, '__notes__', None)})"
        )
    else:
        pytest.fail(f"no error for a bad {name!r}; returned {result!r}")


# ----------------------------------------------------------------------------- references


def q_e_of(q: np.ndarray, q_d: np.ndarray) -> np.ndarray:
    """eq:qErr, q_e = q_d⁻¹ ⊗ q, for one pair or row by row."""
    q, q_d = np.asarray(q), np.asarray(q_d)
    if q.ndim == 1:
        return lie.qmul(lie.qinv(q_d), q)
    return np.array([lie.qmul(lie.qinv(b), a) for a, b in zip(q, q_d, strict=True)])


def with_q0e(q_d: np.ndarray, q0e: float, axis: np.ndarray) -> np.ndarray:
    """A q whose error against q_d has scalar part q0e (to round-off)."""
    return lie.qmul(q_d, np.concatenate([[q0e], np.sqrt(1.0 - q0e**2) * axis]))


AXIS = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
#: A non-diagonal symmetric positive-definite 4×4 gain (diagonally dominant rows).
K_R_FULL = np.array(
    [[3.0, 0.5, 0.0, 0.2], [0.5, 2.5, 0.3, 0.0], [0.0, 0.3, 3.5, 0.4], [0.2, 0.0, 0.4, 2.8]]
)
#: A sinusoidal reference: ω_d(t) = omega_d + omega_d_amplitude ⊙ sin(omega_d_frequency t).
SINE = {
    "omega_d": np.array([0.1, -0.2, 0.3]),
    "omega_d_amplitude": np.array([0.5, 0.3, -0.4]),
    "omega_d_frequency": 0.7,
    "q_d0": lie.qexp([0.2, 0.1, -0.3]),
}
#: q0,e = −0.9: a 52° error written with the "wrong" sign (q_d(0) = 1̄).
Q0_NEGATIVE = np.concatenate([[-0.9], np.sqrt(1.0 - 0.81) * AXIS])

#: Every compiled law with Table 1's gains, and the GSMC's other sign modes: the cases the
#: contract tests run over (a new law of the registry is in this list without an edit).
LAW_CASES: dict[str, Callable[[np.ndarray], geosmc.Controller]] = {
    **{name: cls for name, cls in geosmc.REGISTRY.items()},
    "gsmc/memoryless": lambda m: geosmc.GSMC(m, sign_mode="memoryless"),
    "gsmc/hysteresis": lambda m: geosmc.GSMC(m, sign_mode="hysteresis"),
    "mrp_feedback/integral": lambda m: geosmc.MRPFeedback(m, Ki=0.01, integral_limit=1.0),
}


class SlowArray:
    """An array-like whose ``__array__`` runs Python code (as pandas and xarray objects do),
    so the GIL can switch threads in the middle of an argument's conversion."""

    def __init__(self, values):
        self.values = np.asarray(values, dtype=float)

    def __array__(self, dtype=None, copy=None):
        total = 0.0
        for _ in range(50):
            total += 1.0
        return self.values if dtype is None else self.values.astype(dtype)


def errors_in_threads(work: Callable[[], None], threads: int = 8) -> list[BaseException]:
    """Runs ``work`` on ``threads`` threads at once; returns what any of them raised."""
    errors: list[BaseException] = []

    def guarded() -> None:
        try:
            work()
        except BaseException as exc:  # noqa: BLE001 — any error fails the caller's test
            errors.append(exc)

    pool = [threading.Thread(target=guarded) for _ in range(threads)]
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    return errors


def same_state(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Two controller states are equal: the same names, each value bit for bit (a NaN, e.g.
    "no previous sample", equals a NaN)."""
    return a.keys() == b.keys() and all(
        np.array_equal(np.asarray(a[k]), np.asarray(b[k]), equal_nan=True) for k in a
    )


def python_loop(
    controller: Any,
    m: np.ndarray,
    n: int,
    dt: float,
    q0: np.ndarray,
    omega0: np.ndarray,
    reference: Callable[[int], tuple[np.ndarray, np.ndarray, np.ndarray | None]],
    *,
    tau_max: float | None = None,
    disturbance: Any = None,
) -> dict[str, Any]:
    """The sampled-data loop of docs/decisions.md written in Python around ``RigidBody.step``
    and the controller's ``torque``: measure, compute τ once, saturate, hold it (plus the
    disturbance) over the step, advance the plant. ``reference(k)`` gives (q_d, ω_d, ω̇_d)
    at t = k dt. The energy sums ‖τ‖² in the core's order (τ0² + τ1² + τ2², Python floats),
    so that a bitwise comparison is meaningful."""
    body = geosmc.RigidBody(m)
    # A compiled law takes the sample time (its integral, if any, advances with it); the
    # callback protocol of a Python controller is the five arguments only.
    compiled = type(controller).torque is geosmc.Controller.torque
    d = np.zeros(3) if disturbance is None else np.asarray(disturbance, dtype=float)
    q, omega = np.asarray(q0, dtype=float), np.asarray(omega0, dtype=float)
    out: dict[str, list] = {k: [] for k in ("t", "q", "omega", "q_d", "tau", "s")}
    energy_sq = [0.0]
    controller.reset()
    for k in range(n + 1):
        q_d, omega_d, omega_d_dot = reference(k)
        if compiled:
            tau = controller.torque(q, omega, q_d, omega_d, omega_d_dot, t=k * dt)
        else:
            tau = controller.torque(q, omega, q_d, omega_d, omega_d_dot)
        if tau_max is not None:
            tau = np.clip(tau, -tau_max, tau_max)
        for name, v in (("t", k * dt), ("q", q), ("omega", omega), ("q_d", q_d), ("tau", tau)):
            out[name].append(v)
        out["s"].append(controller.diagnostics(q, omega, q_d, omega_d).get("s"))
        if k < n:
            q, omega = body.step(q, omega, tau + d, dt)
            t0, t1, t2 = (float(x) for x in tau)
            energy_sq.append(energy_sq[-1] + (t0 * t0 + t1 * t1 + t2 * t2) * dt)
    res: dict[str, Any] = {k: np.array(v) for k, v in out.items() if k != "s"}
    res["s"] = None if out["s"][0] is None else np.array(out["s"])
    res["energy"] = np.sqrt(np.array(energy_sq))
    return res


def available_isas() -> list[str]:
    """The batch engine's instruction sets this CPU runs (``isa=``): the baseline, and AVX2
    and AVX-512 where the CPU has them (asking for one it lacks is a ValueError)."""
    out = ["baseline"]
    for isa in ("avx2", "avx512"):
        try:
            geosmc.simulate_batch(q0=np.eye(4)[:1], t_final=0.01, isa=isa)
            out.append(isa)
        except ValueError:
            pass
    return out
