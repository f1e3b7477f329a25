"""The batch engine from Python: ``monte_carlo(..., lanes=, isa=)``.

Every run's metrics are the same bits at any lane width and on any instruction set (the Rust
side, ``tests/batch_loop.rs``, checks every controller and sign mode lane by lane); the
arguments are checked like every other.
"""

import numpy as np
import pytest

import geosmc
from geosmc.simulation import CONTROLLERS

STUDY = dict(t_final=2.0, inertia_spread=0.3, omega0_max=0.2, progress=False, seed=5)


def metrics(res):
    return {k: v for k, v in res.data.items() if v.dtype.kind == "f"}


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_width_gives_the_scalar_metrics_bit_for_bit(controller):
    # 13 runs: whole batches and a padded last one at every width.
    scalar = geosmc.monte_carlo(13, controller=controller, lanes=1, **STUDY)
    for lanes in ("auto", 2, 4, 8):
        for isa in ("baseline", "auto"):
            batched = geosmc.monte_carlo(13, controller=controller, lanes=lanes, isa=isa, **STUDY)
            for key, values in metrics(scalar).items():
                np.testing.assert_array_equal(
                    batched.data[key], values, err_msg=f"{key} {lanes} {isa}"
                )


def test_noisy_saturated_runs_are_the_same_in_lanes():
    kw = dict(STUDY, noise=(0.05, 0.05), tau_max=0.3)
    scalar = geosmc.monte_carlo(10, lanes=1, **kw)
    batched = geosmc.monte_carlo(10, lanes=4, **kw)
    for key, values in metrics(scalar).items():
        np.testing.assert_array_equal(batched.data[key], values, err_msg=key)


@pytest.mark.parametrize("lanes", [0, 3, 16, -1, 2.5, "eight", True])
def test_a_bad_lane_count_is_a_value_error(lanes):
    with pytest.raises(ValueError, match="lanes"):
        geosmc.monte_carlo(2, lanes=lanes, **STUDY)


def test_a_bad_instruction_set_is_a_value_error():
    with pytest.raises(ValueError, match="isa"):
        geosmc.monte_carlo(2, isa="sse9", **STUDY)
