"""The batch engine from Python: ``monte_carlo(..., lanes=, isa=, precision=)``.

Every run's metrics are the same bits at any lane width and on any instruction set (the Rust
side, ``tests/rust/batch_loop.rs``, checks every controller and sign mode lane by lane); the
arguments are checked like every other.
"""

import numpy as np
import pytest
from helpers import available_isas

import geosmc
from geosmc.simulation import CONTROLLERS

STUDY = dict(t_final=2.0, inertia_spread=0.3, omega0_max=0.2, progress=False, seed=5)

# The widths built (rust/batch/src/lib.rs, `lane_table!`): one per precision and instruction set,
# the one `lanes="auto"` picks (f32 on AVX-512 is its AVX2 copy).
WIDTHS = {
    ("f64", "baseline"): 2,
    ("f64", "avx2"): 4,
    ("f64", "avx512"): 8,
    ("f32", "baseline"): 4,
    ("f32", "avx2"): 8,
    ("f32", "avx512"): 8,
}


def configs(precision):
    """Every (lanes, isa) that runs on this CPU in `precision`, the scalar path aside."""
    out = []
    for isa in available_isas():
        out += [("auto", isa), (WIDTHS[precision, isa], isa)]
    return out


def metrics(res):
    return {k: v for k, v in res.data.items() if v.dtype.kind == "f"}


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_every_width_gives_the_scalar_metrics_bit_for_bit(controller):
    # 13 runs: whole batches and a padded last one at every width.
    scalar = geosmc.monte_carlo(13, controller=controller, lanes=1, **STUDY)
    for lanes, isa in configs("f64") + [("auto", "auto")]:
        batched = geosmc.monte_carlo(13, controller=controller, lanes=lanes, isa=isa, **STUDY)
        for key, values in metrics(scalar).items():
            np.testing.assert_array_equal(batched.data[key], values, err_msg=f"{key} {lanes} {isa}")


def test_noisy_saturated_runs_are_the_same_in_lanes():
    kw = dict(STUDY, noise=(0.05, 0.05), tau_max=0.3)
    scalar = geosmc.monte_carlo(10, lanes=1, **kw)
    batched = geosmc.monte_carlo(10, lanes=2, isa="baseline", **kw)
    for key, values in metrics(scalar).items():
        np.testing.assert_array_equal(batched.data[key], values, err_msg=key)


@pytest.mark.parametrize("lanes", [0, 3, 16, -1, 2.5, "eight", True])
def test_a_bad_lane_count_is_a_value_error(lanes):
    with pytest.raises(ValueError, match="lanes"):
        geosmc.monte_carlo(2, lanes=lanes, **STUDY)


@pytest.mark.parametrize("lanes", [4, 8])
def test_a_width_that_is_not_built_is_a_value_error_naming_the_built_ones(lanes):
    with pytest.raises(ValueError, match=r"lanes.*'auto' or one of 1, 2 \(precision 'f64'"):
        geosmc.monte_carlo(2, lanes=lanes, isa="baseline", **STUDY)


def test_a_bad_instruction_set_is_a_value_error():
    with pytest.raises(ValueError, match="isa"):
        geosmc.monte_carlo(2, isa="sse9", **STUDY)


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_f32_lanes_give_the_scalar_f32_metrics_bit_for_bit(controller):
    single = dict(STUDY, controller=controller, precision="f32")
    scalar = geosmc.monte_carlo(13, lanes=1, **single)
    for lanes, isa in configs("f32"):
        batched = geosmc.monte_carlo(13, lanes=lanes, isa=isa, **single)
        for key, values in metrics(scalar).items():
            np.testing.assert_array_equal(batched.data[key], values, err_msg=f"{key} {lanes} {isa}")


def test_f32_is_the_same_study_in_single_precision():
    # The same runs: the same random numbers, rounded to f32 and reported exactly in
    # float64. The start quaternions are drawn whole and rounded; ω(0) and the models are
    # computed from the rounded numbers in f32, so they agree to f32's rounding (a few ulp).
    kw = dict(STUDY, t_final=20.0)
    double = geosmc.monte_carlo(16, **kw)
    single = geosmc.monte_carlo(16, precision="f32", **kw)
    for key in ("q0", "q_d0"):
        np.testing.assert_array_equal(
            single.data[key], double.data[key].astype(np.float32), err_msg=key
        )
    for key in ("omega0", "inertia_model"):
        np.testing.assert_allclose(
            single.data[key], double.data[key], rtol=4 * 2.0**-24, atol=0, err_msg=key
        )
    assert single.data["q_err_final"].dtype == np.float64
    # f32 rounds each step at ~6e-8 relative; over 20 000 steps of a converging loop the
    # runs end within 1e-4 of each other in ‖q_e − 1̄‖ (tests/rust/f32.rs: 1.8e-5 at 100 s on
    # the Table 1 run). Not bitwise: that is the point of the precision.
    diff = np.abs(single.data["q_err_final"] - double.data["q_err_final"])
    assert diff.max() < 1e-4, diff.max()
    assert diff.max() > 0


@pytest.mark.parametrize("lanes", [2, 3, 8, 16, 32])
def test_a_lane_count_f32_lacks_on_the_baseline_is_a_value_error(lanes):
    with pytest.raises(ValueError, match=r"lanes.*'auto' or one of 1, 4 \(precision 'f32'"):
        geosmc.monte_carlo(2, lanes=lanes, precision="f32", isa="baseline", **STUDY)


@pytest.mark.parametrize("precision", ["f16", "float32", 32, None])
def test_a_bad_precision_is_a_value_error(precision):
    with pytest.raises(ValueError, match="precision"):
        geosmc.monte_carlo(2, precision=precision, **STUDY)
