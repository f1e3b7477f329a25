"""The benchmark's catalogue: the laws and their configured variants, the scenarios (what each
flies, its length, its metrics), the wheels and the flight sensors they fly on."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from geosmc.actuators import ReactionWheels
from geosmc.controllers import REGISTRY, Controller
from geosmc.sensors import ARCSEC, Gyro, Mekf, Sensors, StarTracker

#: Configured variants, each listed after its law: the GSMC with the hysteretic sign of
#: Remark 1, and the MRP law with integral action, Ki = 0.01 (0.05 and 0.1 did not settle
#: within 600 s in this loop).
VARIANTS: dict[str, dict[str, Callable[[np.ndarray], Controller]]] = {
    "gsmc": {"gsmc_hysteresis": lambda m: REGISTRY["gsmc"](m, sign_mode="hysteresis")},
    "mrp_feedback": {"mrp_feedback_ki": lambda m: REGISTRY["mrp_feedback"](m, Ki=0.01)},
}

#: The controllers of the benchmark: every law of the registry with its default gains (a new
#: law joins by being registered), each followed by its configured variants.
CONTROLLERS: dict[str, Callable[[np.ndarray], Controller]] = {
    key: build
    for name, law in REGISTRY.items()
    for key, build in {name: law, **VARIANTS.get(name, {})}.items()
}

#: Labels of the configured variants (the laws' own labels otherwise).
VARIANT_LABELS = {
    "gsmc_hysteresis": "GSMC, hysteresis sign (Remark 1)",
    "mrp_feedback_ki": "MRP feedback + integral (Ki = 0.01)",
}

_AXIS = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)
_NEAR_180 = np.concatenate([[np.cos(np.radians(179.0) / 2)], np.sin(np.radians(179.0) / 2) * _AXIS])
_UNWIND_AXIS = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
_UNWIND = np.concatenate([[-0.9], np.sqrt(1.0 - 0.81) * _UNWIND_AXIS])


#: The reaction-wheel scenarios' wheels: a four-wheel pyramid at the cant that loads the three
#: body axes equally, each wheel J_s = 1.2e-3 kg m², 0.05 N m and 6000 rpm (0.75 N m s): a
#: 0.75 N m s wheel class for a body of Table 1's inertia. Sized so that the four hold Table
#: 1's spin, 0.1 rad/s about z (0.93 N m s, 1.73 N m s of z capacity), with a margin that a
#: disturbance uses up, and so that three are short of it after a failure (1.30 N m s of z
#: capacity, but unevenly shared).
WHEELS = ReactionWheels.pyramid(
    math.asin(1 / math.sqrt(3)), 1.2e-3, max_torque=0.05, max_speed=6000 * math.pi / 30
)


_DEG_PER_HOUR = math.radians(1.0) / 3600.0

#: The flight scenarios' sensors, typical published figures for a small satellite:
#:
#: - a star tracker 5″ (1σ) across its boresight (+z) and 40″ about it, at 5 Hz, each
#:   measurement arriving 20 ms after its exposure: CubeSat trackers (ArcSec Sagitta and
#:   Twinkle, CubeSpace CubeStar) are specified at a few arcseconds across the boresight,
#:   five to ten times that about it, at 1–10 Hz (the comparison table of the University of
#:   Toronto's FINCH mission, utat-ss.notion.site, "Star Tracker Selection");
#: - a MEMS gyro of Sensonor STIM300 grade: angle random walk 0.15 °/√h, a bias instability of
#:   0.5 °/h modelled as a rate random walk of 1e-7 rad/s^{3/2} (the bias walks by 0.5 °/h in
#:   about 10 minutes), and a turn-on bias of (10, −10, 5) °/h.
FLIGHT_SENSORS = Sensors(
    StarTracker(5 * ARCSEC, 40 * ARCSEC, period=0.2, latency=20),
    Gyro(
        math.radians(0.15) / 60.0,
        1e-7,
        bias=[10 * _DEG_PER_HOUR, -10 * _DEG_PER_HOUR, 5 * _DEG_PER_HOUR],
    ),
)

#: The MEKF of the flight scenarios: started 0.1° and 20 °/h (1σ) off, its initial attitude
#: error drawn from that σ (seeded); ``gyro_bias`` starts it at 0.1 °/s.
FLIGHT_MEKF = Mekf(math.radians(0.1), 20 * _DEG_PER_HOUR)


@dataclass(frozen=True)
class Scenario:
    """One single-run scenario: the :func:`geosmc.simulate` arguments and what it probes."""

    name: str
    what: str
    kwargs: dict[str, Any] = field(default_factory=dict)
    t_final: float = 100.0


#: The single-run scenarios (the random starts are the Monte Carlo).
SCENARIOS: tuple[Scenario, ...] = (
    Scenario("table1", "the paper's Table 1 run (a 180° start about ū, ω_d = 0.1 rad/s)"),
    Scenario("model_plus_30", "M̂ = 1.3 M", {"scenario": "uncertain_plus"}),
    Scenario("model_minus_30", "M̂ = 0.7 M", {"scenario": "uncertain_minus"}),
    Scenario(
        "noise", "the paper's measurement noise (seeded), 200 s", {"scenario": "noisy"}, 200.0
    ),
    Scenario(
        "disturbance",
        "a constant disturbance [0.02, −0.01, 0.01] N m, 300 s",
        {"disturbance": [0.02, -0.01, 0.01]},
        t_final=300.0,
    ),
    Scenario("torque_limit", "|τ_i| ≤ 0.05 N m", {"tau_max": 0.05}),
    Scenario("unwinding", "q0,e = −0.9: a 51.7° error with the 'wrong' sign", {"q0": _UNWIND}),
    Scenario(
        "near_180",
        "179° from rest, ω_d = 0 (where SO(3) and quaternion laws differ most)",
        {"q0": _NEAR_180, "omega_d": np.zeros(3)},
    ),
    Scenario(
        "time_varying",
        "ω_d(t) = [0, 0, 0.1] + [0.05, −0.05, 0] sin(0.2 t)",
        {"omega_d_amplitude": [0.05, -0.05, 0.0], "omega_d_frequency": 0.2},
    ),
    Scenario("rw_table1", "Table 1 on reaction wheels (WHEELS)", {"actuator": WHEELS}),
    Scenario(
        "rw_saturation",
        "on WHEELS, a constant disturbance −0.004 N m about z that fills the wheels, 300 s",
        {"actuator": WHEELS, "disturbance": [0.0, 0.0, -0.004]},
        t_final=300.0,
    ),
    Scenario(
        "rw_failure",
        "on WHEELS, wheel 0 unpowered from t = 10 s, mid-slew",
        {"actuator": WHEELS.fail(0, 10.0)},
    ),
    Scenario(
        "flight_sensors",
        "on FLIGHT_SENSORS through a MEKF (star tracker 5″/40″ at 5 Hz, STIM300-grade gyro), 200 s",
        {"sensors": FLIGHT_SENSORS, "estimator": FLIGHT_MEKF},
        200.0,
    ),
    Scenario(
        "gyro_bias",
        "as flight_sensors with a 0.1 °/s bias on every gyro axis, the MEKF started at 0.1 °/s, "
        "200 s",
        {
            "sensors": Sensors(
                FLIGHT_SENSORS.star_tracker,
                Gyro(
                    FLIGHT_SENSORS.gyro.angle_random_walk,
                    FLIGHT_SENSORS.gyro.rate_random_walk,
                    bias=[math.radians(0.1)] * 3,
                ),
            ),
            "estimator": Mekf(math.radians(0.1), math.radians(0.1)),
        },
        200.0,
    ),
    Scenario(
        "star_tracker_outage",
        "as flight_sensors, the star tracker blind for the last 60 s (140–200 s): the last 50 s "
        "on the gyro alone",
        {
            "sensors": Sensors(
                StarTracker(
                    5 * ARCSEC, 40 * ARCSEC, period=0.2, latency=20, outages=[(140.0, 200.01)]
                ),
                FLIGHT_SENSORS.gyro,
            ),
            "estimator": FLIGHT_MEKF,
        },
        t_final=200.0,
    ),
)

#: The Monte Carlo scenario of random starts.
RANDOM_STARTS = "random_starts"

#: The single runs' metrics use every step; the figures keep every this many samples (10 ms).
FIGURE_EVERY = 10

#: The settling band of the sign-free attitude error (degrees; the core's Monte Carlo metric
#: ``t_last_angle_above_2deg`` uses the same band).
SETTLE_DEG = 2.0

#: The final window of the steady-state statistics (s).
STEADY_WINDOW = 50.0
