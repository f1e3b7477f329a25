"""The record of geosmc.simulate: its columns, shapes and time grid, its consistency with
the definitions of q_err, E(t) and s, record_every, seeds, and save/load/to_dict.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from helpers import q_e_of
from strategies import EPS, IDENTITY_Q, PAPER_M, assert_close

import geosmc
from geosmc import REGISTRY, TABLE1, lie, simulate
from geosmc.metrics import PAPER_CONTROLLERS as CONTROLLERS
from geosmc.simulation import SimulationResult


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_result_shapes_dtypes_and_time_grid(controller):
    r = simulate(controller, "ideal", t_final=1.0)
    n = 1001
    shapes = {
        "t": (n,),
        "q": (n, 4),
        "omega": (n, 3),
        "q_d": (n, 4),
        "omega_d": (n, 3),
        "tau": (n, 3),
        "s": (n, 4),
        "s_measured": (n, 4),
        "h": (n,) if controller == "gsmc" else None,
        "q_e": (n, 4),
        "omega_e": (n, 3),
        "q_err": (n,),
        "q_err_measured": (n,),
        "energy": (n,),
        "wheel_speed": None,  # on reaction wheels only (tests/test_wheels.py)
        "wheel_torque": None,
        # with flight sensors only (tests/test_sensors.py)
        **dict.fromkeys(
            ["q_hat", "omega_hat", "omega_gyro", "bias_hat", "bias", "estimation_error"]
            + ["sigma_attitude", "sigma_bias", "nees", "nis"]
        ),
    }
    assert set(shapes) == set(SimulationResult.columns())
    for name, shape in shapes.items():
        a = getattr(r, name)
        if shape is None:  # the baseline has no sign h
            assert a is None, name
            continue
        assert isinstance(a, np.ndarray), name
        assert a.shape == shape, name
        assert a.dtype == np.float64, name
        assert np.all(np.isfinite(a)), name
    assert r.controller == controller and r.scenario == "ideal"
    # t_k = k dt exactly (the loop computes k · dt, it does not accumulate).
    np.testing.assert_array_equal(r.t, np.arange(n) * 1e-3)
    # Initial conditions of Table 1.
    np.testing.assert_array_equal(r.q[0], TABLE1["q0"])
    np.testing.assert_array_equal(r.omega[0], np.zeros(3))
    np.testing.assert_array_equal(r.q_d[0], IDENTITY_Q)
    np.testing.assert_array_equal(r.omega_d, np.tile(TABLE1["omega_d"], (n, 1)))
    assert r.energy[0] == 0.0
    # The quaternions stay on S³ (renormalized every step).
    assert np.abs(np.linalg.norm(r.q, axis=1) - 1.0).max() < 4 * EPS
    assert np.abs(np.linalg.norm(r.q_d, axis=1) - 1.0).max() < 4 * EPS


def test_t_final_must_be_a_whole_number_of_steps():
    """A run ends at t_final exactly: t_final/dt must be within 1e-9 (relative) of an integer
    (decimal rounding, 100/0.001 = 100000.00000000001, passes); anything else is refused
    rather than rounded (it used to end 0.0015 at 0.002, and t_final=1 at dt=3 at 0)."""
    for t_final, dt in ((0.0015, 1e-3), (0.0104, 1e-3), (1.0, 3.0), (0.0096, 1e-3)):
        with pytest.raises(ValueError, match=r"^t_final: must be a whole number of steps"):
            simulate("gsmc", t_final=t_final, dt=dt)
    assert simulate("gsmc", t_final=0.1 + 1e-13).t[-1] == pytest.approx(0.1, abs=1e-15)
    assert len(simulate("gsmc", t_final=0.3, dt=0.1).t) == 4  # 0.3/0.1 = 2.9999999999999996
    r = simulate("gsmc", t_final=0.0)
    assert len(r.t) == 1 and r.energy[0] == 0.0


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_record_is_self_consistent(paper_runs, controller):
    """The recorded q_err, energy and s are what their definitions give from the recorded
    q, q_d, τ, ω."""
    r = paper_runs[controller, "ideal"]
    # q_err = ‖q_d⁻¹ ⊗ q − 1̄‖: one quaternion product and a norm, a few EPS.
    sub = slice(None, None, 97)
    q_e = q_e_of(r.q[sub], r.q_d[sub])
    assert_close(r.q_err[sub], np.linalg.norm(q_e - IDENTITY_Q, axis=1), 8 * EPS, "q_err")
    # The recorded q_e is that product, and q_err its distance to 1̄ (the same numbers).
    assert_close(r.q_e[sub], q_e, 8 * EPS, "q_e")
    assert_close(r.q_err, np.linalg.norm(r.q_e - IDENTITY_Q, axis=1), 2 * EPS, "q_err of q_e")
    # ω_e = ω − Rᵀ(q_e) ω_d: a rotation of a 0.1 rad/s vector, a few EPS of it.
    for k in range(0, len(r.t), 997):
        w_e = r.omega[k] - lie.rotation(r.q_e[k]).T @ r.omega_d[k]
        assert_close(r.omega_e[k], w_e, 8 * EPS, f"omega_e at t = {r.t[k]}")
    # E_k = (Σ_{j<k} ‖τ_j‖² dt)^½; a running sum of N terms carries a relative error of at
    # most N EPS (both sides sum in the same order; measured ~2 EPS).
    e_sq = np.concatenate([[0.0], np.cumsum(np.sum(r.tau[:-1] ** 2, axis=1) * 1e-3)])
    assert_close(r.energy**2, e_sq, len(r.t) * EPS * e_sq[-1], "energy")
    assert np.all(np.diff(r.energy) >= 0.0)
    # s is the controller's sliding variable at the recorded state (eq:s1 / eq:s0): a few
    # flops of unit-size terms.
    c = REGISTRY[controller](PAPER_M)
    for k in range(0, len(r.t), 4999):
        s = c.diagnostics(r.q[k], r.omega[k], r.q_d[k], r.omega_d[k])["s"]
        assert_close(r.s[k], s, 16 * EPS, f"s at t = {r.t[k]}")
    norms = r.norms()
    assert_close(norms["tau"], np.linalg.norm(r.tau, axis=1), 0.0)
    assert_close(norms["s"], np.linalg.norm(r.s, axis=1), 0.0)
    assert_close(norms["s_measured"], np.linalg.norm(r.s_measured, axis=1), 0.0)


@pytest.mark.parametrize("every", [1, 2, 7, 1000, 1001, 5000])
def test_record_every_takes_every_kth_row(every):
    full = simulate("gsmc", "noisy", t_final=1.0, seed=5)
    r = simulate("gsmc", "noisy", t_final=1.0, seed=5, record_every=every)
    n_steps = 1000
    # Every k-th sample, and always the last one (t_final), whatever k.
    rows = sorted({*range(0, n_steps + 1, every), n_steps})
    assert len(r.t) == n_steps // every + 1 + (n_steps % every != 0)
    assert r.t[-1] == 1.0
    for name in SimulationResult.columns():
        if getattr(full, name) is None:  # the wheel columns of a run without wheels
            assert getattr(r, name) is None, name
            continue
        np.testing.assert_array_equal(getattr(r, name), getattr(full, name)[rows], name)


def test_record_every_accepts_numpy_integers():
    r = simulate("gsmc", t_final=0.01, record_every=np.int64(5))
    assert len(r.t) == 3


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_save_load_round_trip(tmp_path, controller):
    r = simulate(controller, "noisy", t_final=0.5, seed=3)
    path = r.save(tmp_path / "run.npz")
    assert path == tmp_path / "run.npz" and path.is_file()
    back = SimulationResult.load(path)
    assert back.controller == controller and back.scenario == "noisy"
    for name in SimulationResult.columns():
        a, b = getattr(r, name), getattr(back, name)
        if a is None:
            assert b is None, name
            continue
        assert b.dtype == a.dtype and b.shape == a.shape
        np.testing.assert_array_equal(b, a, name)
    # Without the suffix numpy appends it; save returns the path actually written.
    path2 = r.save(str(tmp_path / "bare"))
    assert path2 == tmp_path / "bare.npz" and path2.is_file()
    np.testing.assert_array_equal(SimulationResult.load(path2).tau, r.tau)


def test_to_dict():
    r = simulate("gsmc", t_final=0.1)
    d = r.to_dict()
    assert set(d) == {"controller", "scenario", *SimulationResult.columns()}
    assert d["controller"] == "gsmc" and d["scenario"] == "ideal"
    for name in SimulationResult.columns():
        assert d[name] is getattr(r, name)


def test_the_record_has_the_cores_columns():
    """The columns are written once in the core (rust/python/src/record.rs); the result
    declares the same names in the same order."""
    assert SimulationResult.columns() == tuple(geosmc._core.RECORD_COLUMNS)


def test_noise_seeds_reproduce_and_differ():
    for controller in CONTROLLERS:
        a = simulate(controller, "noisy", t_final=5.0, seed=11)
        b = simulate(controller, "noisy", t_final=5.0, seed=11)
        c = simulate(controller, "noisy", t_final=5.0, seed=12)
        for name in SimulationResult.columns():
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), name)
        assert not np.array_equal(a.tau[0], c.tau[0])  # the first measurement is noisy
        assert np.abs(a.q - c.q).max() > 1e-6
        # The seed only matters with noise.
        np.testing.assert_array_equal(
            simulate(controller, t_final=5.0, seed=11).q, simulate(controller, t_final=5.0).q
        )


def test_default_seed_is_zero():
    np.testing.assert_array_equal(
        simulate("gsmc", "noisy", t_final=2.0).tau,
        simulate("gsmc", "noisy", t_final=2.0, seed=0).tau,
    )


@pytest.mark.parametrize("controller", ["gsmc", "quaternion_pd", "mrp_feedback"])
def test_a_record_costs_its_size_in_memory(controller):
    """A 100 s run recording every sample: the process's peak memory grows by what the record
    returns, within 10 %. Only the columns of the run's stages get memory (the wheels' and
    the estimator's without them, the sliding variable and the sign for a law that reports
    them); before, all 72 floats of a sample were allocated for the 37 (GSMC) or 28 (PD) a
    run returns. The measure is the process's peak RSS, in a fresh interpreter, after a
    short run has loaded everything."""
    code = (
        "import resource, numpy as np, geosmc\n"
        f"geosmc.simulate({controller!r}, t_final=1.0)\n"
        "base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        f"r = geosmc.simulate({controller!r}, t_final=100.0)\n"
        "arrays = [getattr(r, k, None) for k in dir(r)]\n"
        "rec = sum(a.nbytes for a in arrays if isinstance(a, np.ndarray))\n"
        "print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) * 1024 / rec)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert float(out.stdout) < 1.10


def test_a_batch_record_costs_about_its_size_in_memory():
    """2·10⁵ runs of 2 samples (a 113 MB record): the peak memory grew 5.1× the record
    before (measured at 3·10⁵ runs: one buffer per column and run, then stacked); each run
    now writes its rows in place. The measure is the process's peak RSS, in a fresh
    interpreter."""
    code = (
        "import resource, numpy as np, geosmc\n"
        "q0 = np.tile([1.0, 0, 0, 0], (200000, 1))\n"
        "base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "b = geosmc.simulate_batch('gsmc', q0=q0, t_final=0.001)\n"
        "rec = sum(a.nbytes for a in b.to_dict().values() if isinstance(a, np.ndarray))\n"
        "print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) * 1024 / rec)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert float(out.stdout) < 1.5
