"""t_final on the grid of dt, the last sample always recorded, and the demo on the grid of
reproduce."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from helpers import expect_error

import geosmc
from geosmc.__main__ import main

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])

# (the refusal of t_final off the grid and the always-recorded last sample are in
# test_simulate_record.py; monte_carlo follows the same rule)


def test_monte_carlo_refuses_a_t_final_off_the_grid():
    expect_error(lambda: geosmc.monte_carlo(2, t_final=0.0015, progress=False), "t_final")
    expect_error(lambda: geosmc.monte_carlo(2, t_final=1.0, dt=3.0, progress=False), "t_final")


def test_the_last_sample_is_recorded_whatever_record_every():
    r = geosmc.simulate("gsmc", t_final=1.5, record_every=1000)
    np.testing.assert_array_equal(r.t, [0.0, 1.0, 1.5])


@pytest.mark.parametrize(
    ("dt", "rule"),
    [("1e-300", "too many steps"), ("20", "whole number of steps"), ("0.3", "whole number")],
)
def test_demo_follows_the_time_grid_of_reproduce(dt, rule, capsys):
    with pytest.raises(SystemExit) as info:
        main(["demo", "--dt", dt])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "geosmc demo: error: t_final:" in err and rule in err, err


def test_demo_runs_on_its_grid(capsys):
    assert main(["demo", "--t-final", "1", "--dt", "0.01"]) == 0
    assert "100 RK4 steps of 0.01 s (1 s)" in capsys.readouterr().out
