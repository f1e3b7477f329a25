"""The rules every number of the API follows: reals and counts take numpy scalars and refuse bools
and strings, values that round to 0 or ∞ in float32 are refused, flags are bools, an amplitude
needs a frequency, and an inertia must be a rigid body's."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import expect_error
from strategies import PAPER_M

import geosmc
from geosmc import dynamics, lie
from geosmc.monte_carlo import MonteCarloResult
from geosmc.simulation import SimulationResult

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])

M = PAPER_M
#: Every real scalar parameter of the public entry points: (call with the value x, a valid x).
REALS = {
    # A binary fraction, so that float32 holds it exactly and t_final stays on its grid.
    "simulate-dt": (lambda x: geosmc.simulate("gsmc", t_final=2**-5, dt=x), 2**-10),
    "simulate-t_final": (lambda x: geosmc.simulate("gsmc", t_final=x), 1.0),
    "simulate-omega_d_frequency": (
        lambda x: geosmc.simulate(
            "gsmc", t_final=0.01, omega_d_amplitude=[0.01, 0, 0], omega_d_frequency=x
        ),
        1.0,
    ),
    "simulate-tau_max": (lambda x: geosmc.simulate("gsmc", t_final=0.01, tau_max=x), 1.0),
    "simulate-inertia_scale": (
        lambda x: geosmc.simulate("gsmc", t_final=0.01, inertia_scale=x),
        1.0,
    ),
    "simulate-lam": (lambda x: geosmc.simulate("gsmc", t_final=0.01, lam=x), 1.0),
    "monte_carlo-tol": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, tol=x, progress=False),
        1.0,
    ),
    "monte_carlo-inertia_spread": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, inertia_spread=x, progress=False),
        0.25,
    ),
    "monte_carlo-omega0_max": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, omega0_max=x, progress=False),
        1.0,
    ),
    "GSMC-m0": (lambda x: geosmc.GSMC(M, m0=x), 6.0),
    "GSMC-lam": (lambda x: geosmc.GSMC(M, lam=x), 1.0),
    "GSMC-hysteresis": (lambda x: geosmc.GSMC(M, sign_mode="hysteresis", hysteresis=x), 0.25),
    "EuclideanSMC-m0": (lambda x: geosmc.EuclideanSMC(M, m0=x), 6.0),
    "QuaternionPD-k_p": (lambda x: geosmc.QuaternionPD(M, k_p=x), 1.0),
    "HybridQuaternion-delta": (lambda x: geosmc.HybridQuaternion(M, delta=x), 0.25),
    "GeometricSO3-k_R": (lambda x: geosmc.GeometricSO3(M, k_R=x), 1.0),
    "MRPFeedback-K": (lambda x: geosmc.MRPFeedback(M, K=x), 1.0),
    "MRPFeedback-Ki": (lambda x: geosmc.MRPFeedback(M, Ki=x), 1.0),
    "MRPFeedback-integral_limit": (
        lambda x: geosmc.MRPFeedback(M, Ki=0.1, integral_limit=x),
        1.0,
    ),
    "torque-t": (
        lambda x: geosmc.GSMC(M).torque(QUAT, [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], t=x),
        1.0,
    ),
    "RigidBody.step-dt": (
        lambda x: geosmc.RigidBody(M).step(QUAT, [0, 0, 0], [0, 0, 0], x),
        1.0,
    ),
    "tangent_mul-lam": (
        lambda x: lie.tangent_mul((QUAT, np.zeros(4)), (QUAT, np.zeros(4)), x),
        1.0,
    ),
    "sliding_variable-lam": (lambda x: lie.sliding_variable((QUAT, np.zeros(4)), x), 1.0),
    "tracking_error-lam": (
        lambda x: dynamics.tracking_error(QUAT, [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], M, lam=x),
        1.0,
    ),
    "inertia_matrix-m0": (lambda x: dynamics.inertia_matrix(QUAT, M, x), 6.0),
    "coriolis_matrix-m0": (lambda x: dynamics.coriolis_matrix(QUAT, np.zeros(4), M, x), 6.0),
    "lagrange_qddot-m0": (
        lambda x: dynamics.lagrange_qddot(QUAT, np.zeros(4), [0, 0, 0], M, x),
        6.0,
    ),
}

#: Every integer parameter: (id, call with the value n ≥ 1).
COUNTS = {
    "simulate-seed": lambda n: geosmc.simulate("gsmc", "noisy", t_final=0.01, seed=n),
    "simulate-record_every": lambda n: geosmc.simulate("gsmc", t_final=0.01, record_every=n),
    "monte_carlo-runs": lambda n: geosmc.monte_carlo(n, t_final=0.01, progress=False),
    "monte_carlo-seed": lambda n: geosmc.monte_carlo(1, t_final=0.01, seed=n, progress=False),
    "monte_carlo-threads": lambda n: geosmc.monte_carlo(1, t_final=0.01, threads=n, progress=False),
    "monte_carlo-chunk_size": lambda n: geosmc.monte_carlo(
        2, t_final=0.01, chunk_size=n, progress=False
    ),
    "benchmark-runs": lambda n: geosmc.benchmark(
        None, controllers=["gsmc"], runs=n, plots=False, progress=False
    )["tables"]["random_starts"],
}


def _param(key: str) -> str:
    return key.rsplit("-", 1)[1]


def _same(a, b) -> bool:
    if isinstance(a, tuple | list):
        return all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    if isinstance(a, SimulationResult | MonteCarloResult | geosmc.Controller):
        return a == b
    if isinstance(a, dict):
        return a.keys() == b.keys()
    return True


@pytest.mark.parametrize("key", list(REALS))
def test_reals_take_numpy_scalars_and_refuse_bools_and_strings(key):
    """One rule everywhere: numpy integer and float scalars work like Python numbers; a bool
    and a string are refused with an error naming the argument (also on Python 3.10, where
    pyo3's note naming it does not exist)."""
    (call, good), name = REALS[key], _param(key)
    plain = call(good)
    assert _same(call(np.float64(good)), plain)
    call(np.float32(good))  # accepted (as float32's value, the nearest to good)
    if float(good).is_integer():
        assert _same(call(np.int64(good)), call(int(good)))
    for bad in (True, np.True_, str(good), [good]):
        with pytest.raises(TypeError, match=rf"^{name}: must be a real number"):
            call(bad)


@pytest.mark.parametrize("key", list(COUNTS))
def test_integers_take_numpy_integers_and_refuse_bools_floats_and_strings(key):
    call, name = COUNTS[key], _param(key)
    assert _same(call(np.int64(1)), call(1))
    for bad in (True, 1.0, "1", np.float64(1.0)):
        with pytest.raises(TypeError, match=rf"^{name}: must be an integer"):
            call(bad)


def test_a_string_is_never_parsed():
    for noise in ("0.1", ("0.1", "0.1")):
        expect_error(lambda n=noise: geosmc.simulate("gsmc", t_final=0.01, noise=n), "noise")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"inertia": 1e39 * np.eye(3)}, "inertia: rounds to ∞ in float32"),
        ({"inertia": 1e-40 * np.eye(3)}, "inertia: rounds to ∞ in float32"),  # its inverse
        ({"dt": 1e-46, "t_final": 1e-45}, "dt: rounds to 0 in float32"),
        ({"lam": 1e-46}, "lam: rounds to 0 in float32"),
        ({"hysteresis": 1e-46, "sign_mode": "hysteresis"}, "hysteresis: rounds to 0 in float32"),
        ({"tau_max": 1e-46}, "tau_max: rounds to 0 in float32"),
        ({"controller": "mrp_feedback", "Ki": 1e-46}, "Ki: rounds to 0 in float32"),
        ({"omega0_max": 1e-46}, "omega0_max: rounds to 0 in float32"),
        ({"disturbance": [1e39, 0.0, 0.0]}, "disturbance: rounds to ∞ in float32"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_a_value_that_rounds_away_in_float32_is_refused(kwargs, message):
    kwargs = {"t_final": 1.0, **kwargs}
    geosmc.monte_carlo(1, progress=False, errors="ignore", **kwargs)  # valid in float64 ...
    with pytest.raises(ValueError, match=f"^{message}$"):  # ... and refused in float32
        geosmc.monte_carlo(1, precision="f32", progress=False, **kwargs)


def test_a_small_entry_of_a_vector_may_round_to_zero():
    res = geosmc.monte_carlo(
        2, precision="f32", t_final=0.1, disturbance=[1e-3, 1e-46, 0.0], progress=False
    )
    assert res.failed == 0


@pytest.mark.parametrize(
    "call",
    [
        lambda: geosmc.monte_carlo(2, t_final=0.01, progress="no"),
        lambda: geosmc.benchmark(None, quick="no", plots=False, progress=False),
        lambda: geosmc.benchmark(None, quick=True, plots="no", progress=False),
        lambda: geosmc.benchmark(None, quick=True, plots=False, progress=None),
    ],
    ids=["monte_carlo-progress", "benchmark-quick", "benchmark-plots", "benchmark-progress"],
)
def test_a_flag_is_a_bool(call):
    with pytest.raises(TypeError, match="must be True or False"):
        call()


def test_a_flag_takes_a_numpy_bool():
    res = geosmc.monte_carlo(2, t_final=0.01, progress=np.False_)
    assert len(res["q_err_final"]) == 2


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: geosmc.monte_carlo(2, t_final=0.01, progress=False, lanes=None), "lanes"),
        (lambda: geosmc.monte_carlo(2, t_final=0.01, progress=False, isa=None), "isa"),
        (lambda: geosmc.simulate_batch(q0=np.eye(4)[:2], t_final=0.01, isa=None), "isa"),
    ],
)
def test_none_is_not_auto(call, name):
    with pytest.raises(TypeError, match=f"^{name}: must be 'auto'"):
        call()


def test_an_amplitude_without_a_frequency_is_refused():
    with pytest.raises(ValueError, match="omega_d_amplitude: applies only with a nonzero"):
        geosmc.simulate("gsmc", t_final=0.01, omega_d_amplitude=[0.05, 0.0, 0.0])
    with pytest.raises(ValueError, match="omega_d_amplitude"):
        geosmc.monte_carlo(2, t_final=0.01, progress=False, omega_d_amplitude=[0.05, 0, 0])


def test_an_inertia_no_rigid_body_has_is_refused():
    for m in (np.diag([1.0, 1.0, 3.0]), np.diag([10.0, 1.0, 1.0])):
        with pytest.raises(
            ValueError,
            match=r"^inertia: must be a rigid body's inertia.*"
            r"triangle inequality",
        ):
            geosmc.RigidBody(m)
        expect_error(lambda m=m: geosmc.GSMC(m), "inertia")
        expect_error(lambda m=m: geosmc.simulate("gsmc", inertia=m, t_final=0.01), "inertia")
    geosmc.RigidBody(np.diag([1.0, 2.0, 3.0]))  # a flat plate: equality is physical


def test_threads_are_capped():
    expect_error(lambda: geosmc.monte_carlo(4, threads=3000, progress=False), "threads")
    res = geosmc.monte_carlo(4, threads=256, t_final=0.01, progress=False)
    assert len(res) == 4
