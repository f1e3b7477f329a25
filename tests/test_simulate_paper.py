"""The paper's runs (§5, Table 1) through geosmc.simulate: thm1 in the ideal case, the
uncertain-inertia and noisy scenarios, for the paper's two controllers.

A 100 s run at dt = 1 ms takes ~30 ms, so the paper's runs are used as they are (the
``paper_runs`` fixture of conftest.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from geosmc.metrics import PAPER_CONTROLLERS as CONTROLLERS


def test_thm1_ideal_gsmc_converges(paper_runs):
    r = paper_runs["gsmc", "ideal"]
    assert r.q_err[-1] < 1e-3
    # Still converging, not merely small: the loop on H contracts at ≈ λ = 0.1/s.
    assert r.q_err[-1] < 0.5 * r.q_err[np.searchsorted(r.t, 80.0)]
    assert r.q_err[0] == pytest.approx(np.sqrt(2.0), abs=1e-15)  # q0 = [0, ū]: 90° away


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("scenario", ["uncertain_plus", "uncertain_minus"])
def test_uncertain_inertia_both_converge(paper_runs, controller, scenario):
    """thm1 assumes M̂ = M; with M̂ = 1.3 M or 0.7 M the mismatched feed-forward (eq:Tff with
    M̂) leaves a residual ball (~8e-4 at 100 s, see tests/rust/closed_loop.rs): three orders below
    the start (√2) and no longer growing."""
    r = paper_runs[controller, scenario]
    assert r.q_err[-1] < 1.5e-3
    assert r.q_err[-1] < 1.2 * r.q_err[np.searchsorted(r.t, 80.0)]


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_noisy_true_error_stays_in_the_papers_band(paper_runs, controller):
    """§5: under the paper's noise ‖q_e − 1̄‖ of the true state stays within [0, 0.1] in the
    steady state (t ≥ 60 s)."""
    r = paper_runs[controller, "noisy"]
    steady = r.t >= 60.0
    assert r.q_err[steady].max() < 0.1
    # The noise reaches the controller: the measured error differs from the true one.
    assert np.abs(r.q_err_measured - r.q_err).max() > 1e-3
    assert np.abs(r.s_measured - r.s).max() > 1e-3


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_ideal_both_converge_and_noise_free_measurements_are_the_state(paper_runs, controller):
    for scenario in ("ideal", "uncertain_plus", "uncertain_minus"):
        r = paper_runs[controller, scenario]
        np.testing.assert_array_equal(r.q_err_measured, r.q_err)
        np.testing.assert_array_equal(r.s_measured, r.s)
    assert paper_runs[controller, "ideal"].q_err[-1] < 1e-3
