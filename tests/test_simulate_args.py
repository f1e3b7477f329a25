"""The arguments of geosmc.simulate: controller objects and names (a name is its law with
Table 1's gains, bit for bit), the overrides of the plant and scenario, the strict rule (a
keyword that does not apply raises TypeError naming it and where it belongs; nothing is
silently ignored), and the validation of every parameter.
"""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np
import pytest
from helpers import K_R_FULL, expect_error
from strategies import EPS, PAPER_M, assert_close

import geosmc
from geosmc import GSMC, REGISTRY, SCENARIOS, EuclideanSMC, lie, simulate
from geosmc.metrics import PAPER_CONTROLLERS as CONTROLLERS
from geosmc.simulation import SimulationResult

# ----------------------------------------------------------------------------- objects and names


def assert_same_run(a: SimulationResult, b: SimulationResult) -> None:
    for name in SimulationResult.columns():
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


def test_a_controller_object_with_table1_gains_is_the_name_bit_for_bit():
    """The issue's example: GSMC(PAPER_INERTIA, m0=6, lam=0.1, k_r=3 I4) is "gsmc"."""
    c = GSMC(geosmc.PAPER_INERTIA, m0=6, lam=0.1, k_r=3 * np.eye(4))
    assert_same_run(simulate(c, "ideal"), simulate("gsmc", "ideal"))


@pytest.mark.parametrize("scenario", list(SCENARIOS))
@pytest.mark.parametrize("name", list(REGISTRY))
def test_every_name_is_its_class_with_default_gains(name, scenario):
    """Also in the scenarios that perturb the model, where the object is rebuilt with
    with_inertia(1.3 M) / (0.7 M) and the name is built with that model."""
    a = simulate(REGISTRY[name](PAPER_M), scenario, t_final=10.0)
    b = simulate(name, scenario, t_final=10.0)
    assert_same_run(a, b)
    assert a.controller == b.controller == name


def test_an_object_is_run_with_its_own_gains_and_model_and_is_not_modified():
    c = GSMC(0.9 * PAPER_M, lam=0.3, k_r=K_R_FULL, sign_mode="hysteresis")
    before = (c.params, c.state, c.inertia.copy())
    r = simulate(c, "ideal", t_final=20.0)
    by_name = simulate(
        "gsmc",
        t_final=20.0,
        lam=0.3,
        k_r=K_R_FULL,
        sign_mode="hysteresis",
        inertia_model=0.9 * PAPER_M,
    )
    assert_same_run(r, by_name)
    after = (c.params, c.state, c.inertia)
    assert str(before) == str(after)


def test_the_uncertain_scenarios_rebuild_an_object_with_with_inertia():
    c = EuclideanSMC(PAPER_M, lam=0.2)
    assert_same_run(
        simulate(c, "uncertain_plus", t_final=10.0),
        simulate(c.with_inertia(1.3 * PAPER_M), "ideal", t_final=10.0),
    )
    # inertia_scale with an object means the same.
    assert_same_run(
        simulate(c, inertia_scale=0.7, t_final=10.0),
        simulate(c, "uncertain_minus", t_final=10.0),
    )


# ----------------------------------------------------------------------------- strict arguments

#: (id, args, kwargs, the keyword the TypeError names, a phrase saying where it belongs)
STRICT = [
    (
        "gain-of-gsmc-to-baseline",
        ("euclidean_smc",),
        {"sign_mode": "hysteresis"},
        "sign_mode",
        "'gsmc'",
    ),
    ("gain-of-baseline-to-gsmc", ("gsmc",), {"k_s": K_R_FULL}, "k_s", "'euclidean_smc'"),
    ("hysteresis-to-baseline", ("euclidean_smc",), {"hysteresis": 0.2}, "hysteresis", "'gsmc'"),
    (
        "issue-example",
        ("euclidean_smc",),
        {"lam": float("nan"), "sign_mode": "bogus", "k_r": np.full((4, 4), np.nan)},
        "sign_mode",
        "'gsmc'",
    ),
    ("gain-beside-object", (GSMC(PAPER_M),), {"lam": 0.2}, "lam", "set gains on the controller"),
    ("gain-beside-object-2", (EuclideanSMC(PAPER_M),), {"k_r": 3.0}, "k_r", "set gains"),
    (
        "model-twice",
        ("gsmc",),
        {"inertia_scale": 1.2, "inertia_model": PAPER_M},
        "inertia_scale",
        "give one",
    ),
    (
        "model-twice-nan",
        ("gsmc",),
        {"inertia_scale": float("nan"), "inertia_model": PAPER_M},
        "inertia_model",
        "give one",
    ),
    (
        "model-and-scenario",
        ("gsmc", "uncertain_plus"),
        {"inertia_model": PAPER_M},
        "inertia_model",
        "scenario='ideal'",
    ),
    (
        "model-beside-object",
        (GSMC(PAPER_M),),
        {"inertia_model": PAPER_M},
        "inertia_model",
        "with_inertia",
    ),
    ("unknown", ("gsmc",), {"lambda_": 0.1}, "lambda_", "plant and scenario"),
    ("unknown-garbage", ("gsmc",), {"lambda_": "garbage"}, "lambda_", "gains of 'gsmc'"),
    ("unknown-beside-object", (GSMC(PAPER_M),), {"k_q": 1.0}, "k_q", "unexpected keyword"),
    ("pd-gain-to-gsmc", ("gsmc",), {"k_p": 1.0}, "k_p", "'quaternion_pd', 'hybrid_quaternion'"),
]


@pytest.mark.parametrize(
    ("args", "kwargs", "key", "where"), [pytest.param(*c[1:], id=c[0]) for c in STRICT]
)
def test_a_keyword_that_does_not_apply_is_a_type_error_saying_where_it_belongs(
    args, kwargs, key, where
):
    with pytest.raises(TypeError) as info:
        simulate(*args, t_final=0.01, **kwargs)
    message = str(info.value)
    assert key in message and where in message, message


def _every_gain(name):
    """Every keyword of the constructor's signature (not a hand-written list; the optional
    ones included), each with a valid value: the default law's, or 0.01 for one that is
    absent by default (MRP's ``Ki`` and ``integral_limit``)."""
    cls = REGISTRY[name]
    base = cls(PAPER_M).params
    sig = inspect.signature(cls).parameters.values()
    return {p.name: base.get(p.name, 0.01) for p in sig if p.kind is p.KEYWORD_ONLY}


@pytest.mark.parametrize("name", list(REGISTRY))
def test_every_gain_of_a_name_is_accepted_and_acts(name):
    """Each keyword a law's constructor takes is a valid override for its name in
    ``simulate``, ``simulate_batch`` and ``monte_carlo`` (and the run is that object's run).
    Issue 19, defect 1: ``simulate("mrp_feedback", Ki=0.01)`` was a TypeError."""
    gains = _every_gain(name)
    obj = REGISTRY[name](PAPER_M, **gains)
    assert_same_run(simulate(name, t_final=0.1, **gains), simulate(obj, t_final=0.1))
    q0 = np.array([[1.0, 0.0, 0.0, 0.0], [0.8, 0.6, 0.0, 0.0]])
    by_name = geosmc.simulate_batch(name, q0=q0, t_final=0.1, **gains)
    assert np.array_equal(by_name.q, geosmc.simulate_batch(obj, q0=q0, t_final=0.1).q)
    mc = geosmc.monte_carlo(2, controller=name, t_final=0.1, progress=False, **gains)
    ref = geosmc.monte_carlo(2, controller=obj, t_final=0.1, progress=False)
    assert np.array_equal(mc["q_err_final"], ref["q_err_final"])
    for key, value in gains.items():
        if key != "integral_limit":  # it applies only with Ki (a ValueError saying so)
            r = simulate(name, t_final=0.1, **{key: value})
            assert_same_run(r, simulate(REGISTRY[name](PAPER_M, **{key: value}), t_final=0.1))


# ----------------------------------------------------------------------------- overrides


def test_overrides_change_the_run():
    base = simulate("gsmc", t_final=20.0)
    for ov in (
        {"lam": 0.3},
        {"k_r": K_R_FULL},
        {"inertia_scale": 1.1},
        {"q0": lie.qexp([0.1, 0.2, 0.3])},
        {"omega0": [0.1, 0.0, 0.0]},
        {"omega_d": [0.0, 0.1, 0.0]},
        {"disturbance": [0.01, 0.0, 0.0]},
        {"tau_max": 0.1},
        {"inertia": PAPER_M * 1.05},
        {"inertia_model": PAPER_M * 0.95},
    ):
        r = simulate("gsmc", t_final=20.0, **ov)
        assert np.abs(r.q - base.q).max() > 1e-6, ov
    # Baseline gains.
    b = simulate("euclidean_smc", t_final=20.0)
    for ov in ({"lam": 0.2 * np.eye(4)}, {"lam": 0.2}, {"k_s": K_R_FULL}):
        assert np.abs(simulate("euclidean_smc", t_final=20.0, **ov).q - b.q).max() > 1e-6
    # m0 does not act (Jᵀ(q) q = 0 removes m0 q qᵀ from τ = 2 Jᵀ τ̄, see test_controllers):
    # it changes the run only by round-off, n EPS per unit size as in the loop tests.
    for controller, ref in (("gsmc", base), ("euclidean_smc", b)):
        r = simulate(controller, t_final=20.0, m0=4.0)
        assert_close(r.q, ref.q, 4 * len(r.t) * EPS, f"{controller}: m0")
    # A gain of the other law is refused, never ignored (test_strict_arguments).


def test_scenarios_are_overrides_of_table1():
    a = simulate("gsmc", "uncertain_plus", t_final=10.0)
    b = simulate("gsmc", "ideal", t_final=10.0, inertia_model=1.3 * PAPER_M)
    np.testing.assert_array_equal(a.q, b.q)
    c = simulate("gsmc", "noisy", t_final=10.0, noise=None)
    np.testing.assert_array_equal(c.q, simulate("gsmc", "ideal", t_final=10.0).q)
    d = simulate("gsmc", "ideal", t_final=10.0, noise=(0.1, 0.1))
    np.testing.assert_array_equal(d.q, simulate("gsmc", "noisy", t_final=10.0).q)
    e = simulate("gsmc", "ideal", t_final=10.0, noise=0.1)  # one number for both
    np.testing.assert_array_equal(e.q, d.q)
    # A noise of zero amplitude is a noise-free measurement, up to the renormalization of
    # q_m = (q + 0 ν)/‖q‖ (≤ 1 ulp per step, not amplified: n EPS as in the loop tests).
    z = simulate("gsmc", "ideal", t_final=10.0, noise=(0.0, 0.0))
    assert_close(z.q, simulate("gsmc", t_final=10.0).q, 4 * len(z.t) * EPS, "zero noise")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_torque_limit_is_respected(controller):
    tau_max = 0.15
    r = simulate(controller, "noisy", tau_max=tau_max, t_final=30.0)
    assert np.abs(r.tau).max() <= tau_max
    assert np.isclose(np.abs(r.tau).max(), tau_max)  # active: the unlimited peak is ~0.5 N m
    assert np.abs(simulate(controller, "noisy", t_final=30.0).tau).max() > 2 * tau_max


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_disturbance_is_applied_but_not_recorded_in_tau(controller):
    """A constant disturbance d acts on the plant, unknown to the controller. Neither law has
    integral action, so the loop settles at a residual error (~0.1 for this d) where the
    body turns steadily: M ω̇ = (M ω)×ω + τ + d ≈ 0 with the recorded τ, which excludes d."""
    d = np.array([0.05, -0.03, 0.02])
    r = simulate(controller, disturbance=d)
    ideal = simulate(controller)
    assert r.q_err[-1] > 100 * ideal.q_err[-1]
    assert r.q_err[-1] < 0.2
    at_70 = r.q_err[np.searchsorted(r.t, 70.0)]
    assert abs(r.q_err[-1] - at_70) < 0.02 * r.q_err[-1]  # settled
    # Settled means ‖M ω̇‖ ≲ 1e-5 (measured); without d in the plant the balance would be
    # off by ‖d‖ = 0.062, with d in the record too by 2‖d‖.
    w = r.omega[-1]
    assert np.linalg.norm(np.cross(PAPER_M @ w, w) + r.tau[-1] + d) < 1e-3


# ----------------------------------------------------------------------------- validation


SIM_BADS: list[tuple[str, dict[str, Any], str, bool]] = [
    # (id, kwargs, name the error must carry, TypeError allowed)
    ("controller-unknown", {"controller": "pid"}, "controller", False),
    ("controller-case", {"controller": "GSMC"}, "controller", False),
    ("scenario-unknown", {"scenario": "real"}, "scenario", False),
    ("override-unknown", {"k_q": 1.0}, "k_q", True),  # Python's rule for unknown keywords
    ("override-typo", {"lambda": 0.1}, "lambda", True),
    ("dt-zero", {"dt": 0.0}, "dt", False),
    ("dt-negative", {"dt": -1e-3}, "dt", False),
    ("dt-nan", {"dt": float("nan")}, "dt", False),
    ("dt-inf", {"dt": float("inf")}, "dt", False),
    ("dt-str", {"dt": "x"}, "dt", True),
    ("t_final-negative", {"t_final": -1.0}, "t_final", False),
    ("t_final-nan", {"t_final": float("nan")}, "t_final", False),
    ("t_final-inf", {"t_final": float("inf")}, "t_final", False),
    ("t_final-too-many-steps", {"t_final": 1e10, "dt": 1e-6}, "t_final", False),
    ("record_every-zero", {"record_every": 0}, "record_every", False),
    ("record_every-negative", {"record_every": -3}, "record_every", False),
    ("record_every-float", {"record_every": 1.5}, "record_every", True),
    ("record_every-str", {"record_every": "2"}, "record_every", True),
    ("record_every-bool", {"record_every": True}, "record_every", True),
    ("record_every-None", {"record_every": None}, "record_every", True),
    ("seed-negative", {"seed": -1}, "seed", False),
    ("seed-float", {"seed": 1.5}, "seed", True),
    ("seed-bool", {"seed": True}, "seed", True),
    ("seed-str", {"seed": "0"}, "seed", True),
    ("seed-beyond-u64", {"seed": 2**64}, "seed", False),
    ("noise-negative-n1", {"noise": (-0.1, 0.1)}, "noise", False),
    ("noise-negative-n2", {"noise": (0.1, -0.1)}, "noise", False),
    ("noise-negative-scalar", {"noise": -0.1}, "noise", False),
    ("noise-nan", {"noise": (float("nan"), 0.1)}, "noise", False),
    ("noise-inf", {"noise": float("inf")}, "noise", False),
    ("noise-triple", {"noise": (0.1, 0.1, 0.1)}, "noise", False),
    ("noise-str", {"noise": "x"}, "noise", False),
    ("noise-numeric-str", {"noise": "0.1"}, "noise", False),
    ("noise-bool", {"noise": True}, "noise", False),
    ("noise-pair-of-str", {"noise": ("0.1", "0.1")}, "noise", False),
    ("lam-zero", {"lam": 0.0}, "lam", False),
    ("lam-negative", {"lam": -0.1}, "lam", False),
    ("lam-nan", {"lam": float("nan")}, "lam", False),
    ("m0-below", {"m0": 1.0}, "m0", False),
    ("m0-above", {"m0": 100.0}, "m0", False),
    ("m0-nan", {"m0": float("nan")}, "m0", False),
    ("m0-outside-model-range", {"m0": 4.0, "inertia_scale": 0.3}, "m0", False),
    ("k_r-not-spd", {"k_r": np.diag([1.0, -1.0, 1.0, 1.0])}, "k_r", False),
    ("k_r-not-symmetric", {"k_r": 3 * np.eye(4) + np.triu(np.ones((4, 4)), 1)}, "k_r", False),
    ("k_r-shape", {"k_r": np.eye(3)}, "k_r", False),
    ("lam-not-spd", {"controller": "euclidean_smc", "lam": -np.eye(4)}, "lam", False),
    ("lam-shape", {"controller": "euclidean_smc", "lam": np.eye(5)}, "lam", False),
    ("k_s-not-spd", {"controller": "euclidean_smc", "k_s": np.zeros((4, 4))}, "k_s", False),
    ("k_s-nan", {"controller": "euclidean_smc", "k_s": np.full((4, 4), np.nan)}, "k_s", False),
    ("inertia-indefinite", {"inertia": np.diag([1.0, -1.0, 2.0])}, "inertia", False),
    ("inertia-shape", {"inertia": np.eye(4)}, "inertia", False),
    ("inertia_model-asym", {"inertia_model": np.triu(PAPER_M)}, "inertia_model", False),
    ("inertia_scale-zero", {"inertia_scale": 0.0}, "inertia_scale", False),
    ("inertia_scale-negative", {"inertia_scale": -1.3}, "inertia_scale", False),
    ("inertia_scale-nan", {"inertia_scale": float("nan")}, "inertia_scale", False),
    ("q0-zero", {"q0": np.zeros(4)}, "q0", False),
    ("q0-nan", {"q0": [np.nan, 0.0, 0.0, 1.0]}, "q0", False),
    ("q0-shape", {"q0": np.ones(3)}, "q0", False),
    ("omega0-shape", {"omega0": np.ones(4)}, "omega0", False),
    ("omega0-inf", {"omega0": [0.0, np.inf, 0.0]}, "omega0", False),
    ("q_d0-zero", {"q_d0": np.zeros(4)}, "q_d0", False),
    ("omega_d-nan", {"omega_d": [0.0, 0.0, np.nan]}, "omega_d", False),
    ("omega_d-shape", {"omega_d": [0.1]}, "omega_d", False),
    ("omega_d_amplitude-shape", {"omega_d_amplitude": [0.1, 0.2]}, "omega_d_amplitude", False),
    (
        "omega_d_frequency-nan",
        {"omega_d_amplitude": [0.1, 0.0, 0.0], "omega_d_frequency": float("nan")},
        "omega_d_frequency",
        False,
    ),
    ("sign_mode-unknown", {"sign_mode": "auto"}, "sign_mode", False),
    ("hysteresis-zero", {"sign_mode": "hysteresis", "hysteresis": 0.0}, "hysteresis", False),
    ("hysteresis-one", {"sign_mode": "hysteresis", "hysteresis": 1.0}, "hysteresis", False),
    ("hysteresis-nan", {"sign_mode": "hysteresis", "hysteresis": np.nan}, "hysteresis", False),
    ("tau_max-zero", {"tau_max": 0.0}, "tau_max", False),
    ("tau_max-negative", {"tau_max": -1.0}, "tau_max", False),
    ("tau_max-nan", {"tau_max": float("nan")}, "tau_max", False),
    ("disturbance-shape", {"disturbance": [0.1, 0.2]}, "disturbance", False),
    ("disturbance-nan", {"disturbance": [0.1, np.nan, 0.0]}, "disturbance", False),
    ("plant-unknown", {"plant": "newton"}, "plant", False),
]


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(
    ("kwargs", "name", "allow_type"),
    [pytest.param(kw, name, t, id=i) for i, kw, name, t in SIM_BADS],
)
def test_bad_simulate_parameter_raises_value_error_naming_it(kwargs, name, allow_type):
    kwargs = {"controller": "gsmc", "scenario": "noisy", "t_final": 0.5, **kwargs}
    expect_error(lambda: simulate(**kwargs), name, allow_type_error=allow_type)


def test_a_run_too_long_for_memory_is_refused_before_it_starts():
    """t_final = 1e6 s at dt = 1 µs is 1e12 samples (~240 TB of record): refused by name,
    at once, rather than allocating or running for days."""
    expect_error(lambda: simulate("gsmc", t_final=1e6, dt=1e-6), "record_every")


def test_huge_record_every_records_the_start_and_the_end():
    """Any integer k ≥ 1 is a valid record_every (only samples 0 and N are recorded when
    k > N); a value beyond the core's integer type must not surface as OverflowError."""
    try:
        r = simulate("gsmc", t_final=0.01, record_every=2**63)
    except ValueError as exc:
        assert str(exc).startswith("record_every:"), exc
    else:
        np.testing.assert_array_equal(r.t, [0.0, 0.01])
    r = simulate("gsmc", t_final=0.01, record_every=10**6)
    np.testing.assert_array_equal(r.t, [0.0, 0.01])
