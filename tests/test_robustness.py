"""Robustness (issue 5): almost-global convergence (reduced), unwinding, chattering under
noise with hysteresis, actuator limits and disturbances, long runs. The full-size studies
are in scripts/robustness.py; the README quotes their output."""

from __future__ import annotations

import resource
import sys
from pathlib import Path

import numpy as np
import pytest

import geosmc
from geosmc import lie

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
import robustness  # noqa: E402


def test_almost_global_convergence_reduced():
    # 48 starts with q(0), q_d(0) uniform on S³ and ω(0) in the 1 rad/s ball, M̂ = M.
    res = geosmc.monte_carlo(
        48,
        inertia_spread=0.0,
        q_d0="random",
        omega0_max=1.0,
        seed=11,
        progress=False,
        t_final=robustness.HORIZON,
    )
    q0e = robustness.initial_q0e(res)
    # thm1: everything converges except, possibly, starts near q_e = −1̄ (slow there, since
    # V̇ = −λ(1 + q0,e)V on H): any run that misses must have started with q0,e < −0.5.
    missed = ~res.converged
    assert (q0e[missed] < -0.5).all(), q0e[missed]
    assert res.converged.mean() >= 0.95


@pytest.mark.parametrize(
    ("mode", "low", "high"),
    [
        # The long way round: 360° − 51.7° = 308.3°, plus the transient's overshoot.
        ("none", 308.3, 330.0),
        # The short way: 51.7°, plus overshoot (measured 59.7°).
        ("memoryless", 51.6, 65.0),
        ("hysteresis", 51.6, 65.0),
    ],
)
def test_unwinding_angle_travelled(mode, low, high):
    res = geosmc.monte_carlo(
        1, q0=robustness.unwinding_start(), inertia_spread=0.0, sign_mode=mode, progress=False
    )
    travel = np.degrees(res["travel"][0])
    assert low <= travel <= high, travel
    assert res["attitude_err_final"][0] < 1e-3


def test_hysteresis_bounds_switching_under_noise():
    kw = {
        "scenario": "noisy",
        "q0": geosmc.TABLE1["q0"],
        "inertia_spread": 0.0,
        "progress": False,
    }
    memoryless = geosmc.monte_carlo(4, sign_mode="memoryless", **kw)["switches"]
    previous = memoryless
    for delta in (0.05, 0.1, 0.2, 0.4):
        sw = geosmc.monte_carlo(4, sign_mode="hysteresis", hysteresis=delta, **kw)["switches"]
        # Each wider band switches less (per seed) and far less than the memoryless law.
        assert (sw <= previous).all(), (delta, sw, previous)
        assert sw.max() < 0.5 * memoryless.min()
        previous = sw
    # With δ = 0.4 the noise (|Δq0,e| ≲ 0.2) never crosses the band: no switch at all.
    assert previous.max() == 0


@pytest.mark.parametrize("controller", ["gsmc", "euclidean_smc"])
def test_actuator_limit_holds_and_the_loop_still_converges(controller):
    r = geosmc.simulate(controller, "ideal", tau_max=0.05, t_final=200.0, record_every=50)
    assert np.abs(r.tau).max() <= 0.05
    assert r.q_err[-1] < 1e-6


@pytest.mark.parametrize("controller", ["gsmc", "euclidean_smc"])
def test_constant_disturbance_gives_a_bounded_steady_error(controller):
    d = [0.02, -0.01, 0.01]
    r = geosmc.simulate(controller, "ideal", disturbance=d, t_final=200.0, record_every=50)
    late = r.t >= 150.0
    # No integral action: a constant offset remains (measured 0.036–0.041), steady and bounded.
    assert r.q_err[late].max() < 0.1
    assert np.ptp(r.q_err[late]) < 1e-3
    assert np.linalg.norm(r.omega, axis=1).max() < 0.2


@pytest.mark.slow
def test_long_run_keeps_unit_norm_and_flat_memory():
    # 10⁷ steps (10⁴ s at 1 ms) with every 10⁴-th sample recorded: 1001 rows.
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    r = geosmc.simulate("gsmc", "noisy", t_final=1e4, dt=1e-3, record_every=10_000)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    assert r.t.shape == (1001,)
    # The renormalization after every step keeps ‖q‖ within a few ulps of 1.
    assert np.abs(np.linalg.norm(r.q, axis=1) - 1.0).max() < 1e-12
    # Memory: the record is 1001 × 30 float64 (240 kB); allow 16 MB of interpreter noise.
    assert (after - before) * 1024 < 16e6
    assert np.isfinite(r.q_err).all() and r.q_err[500:].max() < 0.1


def test_unknown_names_are_refused():
    with pytest.raises(ValueError, match="^sign_mode"):
        geosmc.simulate("gsmc", "ideal", sign_mode="sometimes", t_final=1.0)
    with pytest.raises(ValueError, match="^controller"):
        geosmc.simulate("lqr", "ideal", t_final=1.0)
    with pytest.raises(ValueError, match="^scenario"):
        geosmc.simulate("gsmc", "stormy", t_final=1.0)
    with pytest.raises(ValueError, match="^plant"):
        geosmc.simulate("gsmc", "ideal", plant="hamiltonian", t_final=1.0)


def test_q0e_helper_matches_tracking_error():
    res = geosmc.monte_carlo(3, q_d0="random", progress=False, t_final=0.0)
    for q, qd, q0e in zip(res["q0"], res["q_d0"], robustness.initial_q0e(res), strict=True):
        e = geosmc.dynamics.tracking_error(q, [0, 0, 0], qd, [0, 0, 0], geosmc.PAPER_INERTIA)
        assert q0e == pytest.approx(e.q_e[0], abs=1e-15)
        assert lie.qmul(qd, e.q_e) == pytest.approx(q, abs=1e-15)
