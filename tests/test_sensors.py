"""Flight sensors and the MEKF from Python (geosmc.Sensors, simulate(..., sensors=,
estimator=)): the configuration and its bad input, the record (truth, measurement and
estimate apart), the controller seeing the estimate, and the batch paths equal to simulate.
The filter's truth checks (Farrenkopf, NEES/NIS, the delayed update, Joseph, convergence, f32)
are tests/rust/mekf.rs."""

from __future__ import annotations

import doctest
import math

import numpy as np
import pytest

import geosmc
from geosmc import Gyro, Mekf, Sensors, StarTracker, simulate
from geosmc.sensors import ARCSEC

ST = StarTracker
nonzero = "boresight: must be a nonzero"


def flight(latency: int = 0, outages=(), bias=(1e-3, -2e-3, 5e-4)) -> Sensors:
    return Sensors(
        StarTracker(5 * ARCSEC, 40 * ARCSEC, period=0.1, latency=latency, outages=outages),
        Gyro(4.4e-5, 1e-7, bias=bias),
    )


def test_the_module_doctests_run():
    assert doctest.testmod(geosmc.sensors).failed == 0


def test_the_record_keeps_truth_measurement_and_estimate_apart():
    r = simulate("gsmc", sensors=flight(), estimator="mekf", t_final=30.0, record_every=10)
    n = len(r.t)
    for name, width in [
        ("q_hat", 4),
        ("omega_hat", 3),
        ("omega_gyro", 3),
        ("bias_hat", 3),
        ("bias", 3),
        ("estimation_error", 3),
        ("sigma_attitude", 3),
        ("sigma_bias", 3),
    ]:
        assert getattr(r, name).shape == (n, width), name
    assert r.nees.shape == (n,) and r.nis.shape == (n,)
    # The estimate's error is the truth against the estimate: log(q̂⁻¹ ⊗ q).
    err = geosmc.lie.qlog(geosmc.lie.qmul(geosmc.lie.qinv(r.q_hat[-1]), r.q[-1]))
    np.testing.assert_allclose(r.estimation_error[-1], err, rtol=0, atol=1e-15)
    # What the controller saw is the estimate: q_err_measured is the estimate's error.
    q_e_hat = geosmc.lie.qmul(geosmc.lie.qinv(r.q_d[-1]), r.q_hat[-1])
    assert abs(np.linalg.norm(q_e_hat - [1, 0, 0, 0]) - r.q_err_measured[-1]) < 1e-15
    # ω̂ = ω_m − b̂, and the gyro's reading is the truth plus the bias plus noise.
    np.testing.assert_allclose(r.omega_hat, r.omega_gyro - r.bias_hat, rtol=0, atol=1e-17)
    assert np.abs(r.omega_gyro - r.omega - r.bias).max() < 5 * 4.4e-5 / math.sqrt(1e-3)
    # The bias is learned, and the estimate sits within a few of its own σ.
    assert np.all(np.abs(r.bias_hat[-1] - r.bias[-1]) < 4 * r.sigma_bias[-1])
    assert np.all(np.abs(r.estimation_error[-100:]) < 4 * r.sigma_attitude[-100:])
    # Star-tracker updates every 100 samples: the NIS is there at those samples only.
    updated = ~np.isnan(r.nis)
    assert updated.sum() == len(r.t[::10]) and np.all(r.nis[updated] >= 0)
    # The truth metrics are the truth's, not the estimate's.
    assert r.q_err[-1] != r.q_err_measured[-1]


def test_without_sensors_the_estimate_columns_are_none():
    r = simulate("gsmc", t_final=1.0, record_every=100)
    assert all(getattr(r, n) is None for n in ("q_hat", "nees", "nis", "bias"))
    assert "q_hat" in geosmc.SimulationResult.optional()


def test_a_python_controller_sees_the_estimate():
    seen = []

    class Look:
        def torque(self, q, omega, q_d, omega_d, omega_d_dot):
            seen.append((np.array(q), np.array(omega)))
            return np.zeros(3)

    r = simulate(Look(), sensors=flight(latency=3), t_final=1.0)
    np.testing.assert_array_equal(np.array([s[0] for s in seen]), r.q_hat)
    np.testing.assert_array_equal(np.array([s[1] for s in seen]), r.omega_hat)


def test_the_seed_draws_the_sensors():
    a = simulate("gsmc", sensors=flight(), t_final=2.0, record_every=50, seed=1)
    b = simulate("gsmc", sensors=flight(), t_final=2.0, record_every=50, seed=1)
    c = simulate("gsmc", sensors=flight(), t_final=2.0, record_every=50, seed=2)
    assert a == b and not np.array_equal(a.q_hat, c.q_hat)


def test_an_outage_leaves_the_filter_on_the_gyro():
    r = simulate("gsmc", sensors=flight(outages=[(2.0, 8.0)]), t_final=10.0, record_every=10)
    inside = (r.t >= 2.0) & (r.t < 8.0)
    assert np.all(np.isnan(r.nis[inside]))
    # σ grows through the outage and falls back at its end.
    s = r.sigma_attitude[:, 0]
    i0, i1 = np.searchsorted(r.t, [2.0, 7.99])
    assert s[i1] > 3 * s[i0 - 1] and s[-1] < s[i1]


@pytest.mark.parametrize(
    ("make", "error", "match"),
    [
        (lambda: ST(-1.0, 1e-4), ValueError, "cross_boresight: must be non-negative"),
        (lambda: ST(1e-5, math.nan), ValueError, "about_boresight: must be finite"),
        (lambda: ST(1e-5, 1e-4, boresight=(0, 0, 0)), ValueError, nonzero),
        (lambda: ST(1e-5, 1e-4, period=0.0), ValueError, "period: must be positive"),
        (lambda: ST(1e-5, 1e-4, latency=-1), ValueError, "latency: must be a non-negative"),
        (lambda: ST(1e-5, 1e-4, latency=True), TypeError, "latency: must be an int"),
        (lambda: ST(1e-5, 1e-4, latency=1.5), TypeError, "latency: must be an int"),
        (
            lambda: ST(1e-5, 1e-4, outages=[(3.0, 2.0)]),
            ValueError,
            "outage: must end after it starts",
        ),
        (lambda: ST(1e-5, 1e-4, outages=[(0, 1)] * 5), ValueError, "outage: must hold at most 4"),
        (lambda: ST(True, 1e-4), TypeError, "cross_boresight: must be a real number"),
        (lambda: Gyro(-1e-5), ValueError, "angle_random_walk: must be non-negative"),
        (lambda: Gyro(1e-5, -1.0), ValueError, "rate_random_walk: must be non-negative"),
        (lambda: Gyro(1e-5, bias=(0, math.inf, 0)), ValueError, "bias: must be finite"),
        (lambda: Gyro(1e-5, bias=(0, 0)), ValueError, "bias: must have shape"),
        (lambda: Mekf(-1.0), ValueError, "attitude_sigma: must be non-negative"),
        (lambda: Mekf(1e-3, math.nan), ValueError, "bias_sigma: must be finite"),
        (lambda: Mekf(initial_error=(0, 0, math.nan)), ValueError, "initial_error: must be finite"),
        (lambda: Sensors(Gyro(1e-5), Gyro(1e-5)), TypeError, "star_tracker: must be a geosmc"),
    ],
)
def test_bad_sensors_are_refused_by_name(make, error, match):
    with pytest.raises(error, match=match):
        make()


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (
            {"sensors": Sensors(StarTracker(1e-5, 1e-4, period=0.0015), Gyro(1e-5))},
            ValueError,
            "period: must be a whole number of steps of dt",
        ),
        (
            {"sensors": Sensors(StarTracker(1e-5, 1e-4, period=0.01, latency=11), Gyro(1e-5))},
            ValueError,
            r"latency: must not exceed the sensor's period \(10 samples\)",
        ),
        ({"estimator": "mekf"}, ValueError, "estimator: applies only with sensors"),
        ({"sensors": "star tracker"}, TypeError, "sensors: must be None or a geosmc.Sensors"),
        ({"estimator": "ukf", "sensors": flight()}, ValueError, "estimator: must be 'mekf'"),
        ({"scenario": "noisy", "sensors": flight()}, ValueError, "sensors: replace the paper's"),
    ],
)
def test_what_depends_on_the_run_is_refused_by_simulate(kwargs, error, match):
    with pytest.raises(error, match=match):
        simulate("gsmc", t_final=1.0, **kwargs)


def test_the_estimator_object_sets_the_start():
    fixed = Mekf(math.radians(1), math.radians(0.1), initial_error=(0.01, 0.0, 0.0))
    # An outage over the first measurement (at t = 0): the first sample is the start.
    sensors = flight(outages=[(0.0, 0.01)])
    r = simulate("gsmc", sensors=sensors, estimator=fixed, t_final=0.05, record_every=1)
    np.testing.assert_allclose(r.estimation_error[0], [0.01, 0.0, 0.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(r.sigma_attitude[0], math.radians(1), rtol=1e-12)


@pytest.mark.parametrize("isa", ["baseline", "auto"])
def test_simulate_batch_flies_each_run_as_simulate_does(isa):
    q0 = np.array([[0.0, 0.6, 0.8, 0.0], [0.5, 0.5, 0.5, 0.5], [1.0, 0.0, 0.0, 0.0]])
    b = geosmc.simulate_batch(
        "gsmc",
        q0=q0,
        sensors=flight(latency=2),
        t_final=3.0,
        record_every=50,
        seed=[4, 5, 6],
        isa=isa,
    )
    for i in range(3):
        one = simulate(
            "gsmc",
            q0=q0[i],
            sensors=flight(latency=2),
            t_final=3.0,
            record_every=50,
            seed=[4, 5, 6][i],
        )
        assert b[i] == one, i


def test_monte_carlo_flies_the_sensors_and_measures_the_truth():
    mc = geosmc.monte_carlo(16, sensors=flight(), t_final=5.0, seed=3)
    single = geosmc.monte_carlo(16, sensors=flight(), t_final=5.0, seed=3, lanes=1)
    for k, v in mc.to_dict().items():
        np.testing.assert_array_equal(v, single.to_dict()[k], err_msg=k)
    # Every run flies its own draws: no two runs see the same sensors.
    assert len(set(mc["q_err_final"].tolist())) == 16
    # f32: the same draws and estimates, the loop rounded: the same final errors to f32's
    # reach on a run that has not converged.
    f32 = geosmc.monte_carlo(16, sensors=flight(), t_final=5.0, seed=3, precision="f32")
    assert np.nanmax(np.abs(f32["q_err_final"] - mc["q_err_final"])) < 1e-4


def test_sensors_fly_on_wheels():
    w = geosmc.ReactionWheels.pyramid(0.6155, 0.01, max_torque=0.1, max_speed=600.0)
    r = simulate("gsmc", actuator=w, sensors=flight(), t_final=5.0, record_every=100)
    assert r.wheel_speed.shape == (51, 4) and r.q_hat.shape == (51, 4)
