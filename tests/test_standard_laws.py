"""The field's standard laws through geosmc.simulate, each showing what distinguishes it (the
Lyapunov and small-angle claims are checked in the core, tests/rust/standard_laws.rs):

- the quaternion PD unwinds from q0,e < 0, the hybrid, SO(3) and MRP laws do not;
- Lee's SO(3) law stays at a 180° error at rest (its undesired equilibrium);
- the hybrid law's hysteresis bounds switching under the paper's noise, where the MRP law's
  memoryless shadow switch chatters;
- MRP integral action rejects a constant disturbance, and its integral runs on the sample
  time that simulate passes.
"""

from __future__ import annotations

import numpy as np
import pytest
from helpers import Q0_NEGATIVE, python_loop
from strategies import PAPER_M

import geosmc
from geosmc import TABLE1, GeometricSO3, HybridQuaternion, MRPFeedback, QuaternionPD, simulate


def sign_free_angle(r) -> np.ndarray:
    """2 acos|q0,e| of every sample (rad)."""
    q0e = np.abs(np.sum(r.q_d * r.q * [1, 1, 1, 1], axis=1))  # q_d·q = q0,e
    return 2 * np.arccos(np.clip(q0e, 0.0, 1.0))


@pytest.mark.parametrize(
    ("name", "low", "high"),
    [
        ("quaternion_pd", 300.0, 340.0),  # the long way: 360° − 51.7° plus overshoot
        ("hybrid_quaternion", 51.6, 70.0),  # the short way: 51.7° plus overshoot
        ("geometric_so3", 51.6, 70.0),
        ("mrp_feedback", 51.6, 70.0),
    ],
)
def test_only_the_quaternion_pd_unwinds(name, low, high):
    res = geosmc.monte_carlo(
        1, controller=name, q0=Q0_NEGATIVE, inertia_spread=0.0, progress=False, t_final=100.0
    )
    travel = np.degrees(res["travel"][0])
    assert low <= travel <= high, travel
    assert res["attitude_err_final"][0] < 1e-3


def test_geometric_so3_stays_at_a_half_turn_at_rest_and_the_quaternion_laws_leave():
    half_turn = {"q0": TABLE1["q0"], "omega_d": np.zeros(3), "t_final": 30.0}  # [0, ū]: 180°
    r = simulate(GeometricSO3(PAPER_M), **half_turn)
    np.testing.assert_allclose(r.q, np.tile(TABLE1["q0"], (len(r.t), 1)), atol=1e-12)
    for law in (QuaternionPD(PAPER_M), HybridQuaternion(PAPER_M), MRPFeedback(PAPER_M)):
        angle = sign_free_angle(simulate(law, **half_turn))
        assert angle[-1] < 0.5 * angle[0], type(law).__name__


def test_hysteresis_bounds_switching_where_the_mrp_shadow_switch_chatters():
    """From Table 1's start (q0,e = 0, on the switching surface) under the paper's noise, 4
    seeds: hysteresis δ = 0.1 switches 56–96 times in 100 s, the memoryless shadow switch
    616–654 (measured); 5× is the claim tested, the GSMC's paper law never switches."""
    kw = {"scenario": "noisy", "q0": TABLE1["q0"], "inertia_spread": 0.0, "progress": False}
    hybrid = geosmc.monte_carlo(4, controller="hybrid_quaternion", **kw)["switches"]
    mrp = geosmc.monte_carlo(4, controller="mrp_feedback", **kw)["switches"]
    assert mrp.min() > 5 * max(hybrid.max(), 1), (mrp, hybrid)


def test_mrp_integral_action_rejects_a_constant_disturbance_in_simulate():
    d = [0.02, -0.01, 0.01]
    plain = sign_free_angle(simulate(MRPFeedback(PAPER_M), disturbance=d, t_final=400.0))
    integral = sign_free_angle(
        simulate(MRPFeedback(PAPER_M, Ki=0.01), disturbance=d, t_final=400.0)
    )
    assert plain[-1] > 1e-2 and integral[-1] < 1e-3 * plain[-1], (plain[-1], integral[-1])


def test_the_mrp_integral_runs_on_the_sample_time():
    """A Python loop that passes t = k dt reproduces simulate bit for bit; one that passes no
    time (every call at t = 0) never advances the integral and differs."""
    n, dt = 3000, 1e-3
    law = MRPFeedback(PAPER_M, Ki=0.01)
    r = simulate(law, t_final=n * dt, dt=dt, disturbance=[0.02, 0.0, 0.0])
    py = python_loop(
        MRPFeedback(PAPER_M, Ki=0.01),
        PAPER_M,
        n,
        dt,
        TABLE1["q0"],
        TABLE1["omega0"],
        lambda k: (r.q_d[k], r.omega_d[k], None),
        disturbance=[0.02, 0.0, 0.0],
    )
    np.testing.assert_array_equal(r.tau, py["tau"])
    c = MRPFeedback(PAPER_M, Ki=0.01)
    args = (TABLE1["q0"], np.zeros(3), TABLE1["q_d0"], np.zeros(3))
    for _ in range(5):
        c.torque(*args)  # t = 0 every time: no time passes
    np.testing.assert_array_equal(c.state["integral"], np.zeros(3))
    c.torque(*args, t=1.0)
    assert np.abs(c.state["integral"]).max() > 0
