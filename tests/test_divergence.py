"""A run that diverges or overflows is a failure that is counted, warned about or raised, never a
silent inf; and a limit on records applies to records only."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from helpers import expect_error

import geosmc

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


def test_diverged_runs_warn_count_and_can_raise():
    with pytest.warns(RuntimeWarning, match=r"6 of 6 runs became non-finite; the first is run 0"):
        res = geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False)
    assert res.failed == 6
    with pytest.raises(geosmc.SimulationError, match="6 of 6 runs"):
        geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False, errors="raise")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False, errors="ignore")
        assert quiet.failed == 6
        fine = geosmc.monte_carlo(3, t_final=1.0, progress=False)  # no warning when all finite
        assert fine.failed == 0
    expect_error(lambda: geosmc.monte_carlo(2, errors="loud", progress=False), "errors")


def test_a_long_monte_carlo_run_is_not_refused_for_a_record_it_does_not_keep():
    # 8·10⁶ steps: a record of them would need 2.2 GiB, but monte_carlo keeps none.
    res = geosmc.monte_carlo(2, t_final=8000.0, dt=1e-3, progress=False)
    assert res.failed == 0 and np.isfinite(res["q_err_final"]).all()
    # simulate keeps one, and still refuses it, saying how much it needs.
    with pytest.raises(ValueError, match="record_every: recording .* GiB"):
        geosmc.simulate("gsmc", t_final=8000.0)


Q1 = np.array([1.0, 0.0, 0.0, 0.0])
HUGE = 1e160 * np.eye(3)  # finite torques whose square overflows float64


def test_an_overflowing_energy_is_a_simulation_error_not_an_inf():
    for call in (
        lambda: geosmc.simulate("gsmc", inertia=HUGE, t_final=1.0),
        lambda: geosmc.simulate_batch("gsmc", q0=np.tile(Q1, (2, 1)), inertia=HUGE, t_final=1.0),
    ):
        with pytest.raises(geosmc.SimulationError, match="its square or the energy overflows"):
            call()


@pytest.mark.parametrize("lanes", ["auto", 1])
@pytest.mark.parametrize("t_final", [1.0, 0.0], ids=["energy", "last-sample"])
@pytest.mark.parametrize(
    ("precision", "inertia"), [("f64", HUGE), ("f32", 1e30 * np.eye(3))], ids=["f64", "f32"]
)
def test_an_overflowing_metric_is_a_failed_run(precision, inertia, t_final, lanes):
    """On the batched lanes and the scalar path alike; at t_final = 0 only the last (and
    only) sample's torque overflows, which MetricsRecorder::finished finds."""
    with pytest.warns(RuntimeWarning, match="2 of 2 runs became non-finite"):
        res = geosmc.monte_carlo(
            2, precision=precision, inertia=inertia, t_final=t_final, lanes=lanes, progress=False
        )
    # found at the end of the run (E² only grows), so failed_step is the last step
    assert res.failed == 2 and (res.data["failed_step"] == round(t_final / 1e-3)).all()
    for metric in ("peak_tau", "energy_final", "tau_variation"):
        assert np.isnan(res[metric]).all(), metric  # a failed run's metrics, never inf


@pytest.mark.parametrize("lanes", ["auto", 1])
def test_the_largest_finite_torques_still_run(lanes):
    """The check costs no run that was fine: 1e150·I has ‖τ‖² ≈ 1e300, inside float64."""
    r = geosmc.simulate("gsmc", inertia=1e150 * np.eye(3), t_final=0.01)
    assert np.isfinite(r.energy).all()
    res = geosmc.monte_carlo(4, inertia=1e150 * np.eye(3), t_final=0.1, lanes=lanes, progress=False)
    assert res.failed == 0 and np.isfinite(res["peak_tau"]).all()
