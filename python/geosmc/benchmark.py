"""``geosmc benchmark``: every controller on every scenario, one set of metrics, one fair
tuning rule.

The laws' default gains are matched to Table 1's GSMC (the same small-angle error dynamics;
``rust/src/controllers/matched.rs``); the Euclidean baseline keeps the paper's own Table 1
gains. The comparison then measures what the laws do differently: large angles, unwinding,
robustness to the model, noise, limits and disturbances. Nothing is tuned per scenario.

Every cell (controller × scenario) reports the same metrics (names of
:data:`geosmc.metrics.LABELS`), computed from the true state at every step:

- ``t_last_angle_above_2deg``: the settling time, the last time the sign-free attitude error
  angle ``2 acos|q0,e|`` exceeds 2° (the laws that accept ``q_e = −1̄`` are not penalised);
- ``angle_final_deg``; ``peak_tau`` (peak ‖τ‖, N m); ``energy_final`` (E(t_final));
- ``travel``: ``∫‖ω_e‖ dt`` (rad), the angle turned relative to the reference (unwinding
  shows as a larger travel);
- ``switches``: changes of the sign h from one step to the next (its value at t = 0 is the
  law's initialization, not a switch; 0 for a law without one);
- ``steady_angle_p99`` and ``angle_offset``: the 99th percentile and the mean of the angle
  over the run's last 50 s (the noise's steady state, the disturbance's offset; the noise run
  lasts 200 s so that every law has settled before that window).

The reaction-wheel scenarios (``rw_*``) fly every law on :data:`WHEELS`, a four-wheel
pyramid, and add the wheels' metrics: ``wheel_speed_peak`` (rad/s), ``time_at_torque_limit``
and ``time_at_speed_limit`` (s during which at least one wheel is at its limit) and
``wheel_energy`` (``∫Σ|uᵢΩᵢ| dt``, J, the mechanical work of the motors in either direction).

The flight scenarios (``flight_sensors``, ``gyro_bias``, ``star_tracker_outage``) fly Table 1
on the estimate of a MEKF that fuses :data:`FLIGHT_SENSORS` (a small satellite's star tracker
and a MEMS gyro with a bias) in place of the paper's noise, and add ``pointing_p99_arcsec``
(the true error angle's 99th percentile over the last 50 s, in arcseconds),
``estimation_p99_arcsec`` (the MEKF's error angle, the same way) and ``tau_variation``
(``Σ‖τ_k − τ_{k−1}‖`` over every step, N m: how much the law's torque chatters on the
estimate). The noise verdict's question, whether the GSMC's advantage under the paper's noise
survives a real estimator, is answered by a verdict line of ``flight_sensors``.

The random starts are a Monte Carlo (q(0), q_d(0) uniform on S³, ω(0) uniform in the
1 rad/s ball, no model error or noise, 200 s): the settling time's p50/p99 (a run that ends
above 2° counts as 200 s), the final angle's p99 and maximum, the share of runs ending above
2°, and the medians of the others.

Verdict lines compare lower-is-better metrics; differences below :data:`RESOLUTION` (or
0.5 %) are ties.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from geosmc import _core
from geosmc.actuators import ReactionWheels
from geosmc.controllers import REGISTRY, Controller
from geosmc.controllers import label as law_label
from geosmc.metrics import angle_deg, header, json_safe, last_time_above, unit
from geosmc.monte_carlo import MonteCarloResult, monte_carlo
from geosmc.sensors import ARCSEC, Gyro, Mekf, Sensors, StarTracker
from geosmc.simulation import (
    PAPER_INERTIA,
    SimulationResult,
    check_count,
    check_flag,
    check_seed,
    simulate,
)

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


def wheel_metrics(r: SimulationResult, wheels: ReactionWheels) -> dict[str, float]:
    """The wheels' metrics of a run on ``wheels`` (see the module documentation): each
    sample's motor torque is held over its step, so the times and the work are sums over the
    steps of the record."""
    dt = np.diff(r.t)
    u, speed = r.wheel_torque[:-1], r.wheel_speed[:-1]
    at_torque = np.any(np.abs(u) >= wheels.max_torque, axis=1)
    at_speed = np.any(np.abs(speed) >= wheels.max_speed, axis=1)
    return {
        "wheel_speed_peak": float(np.abs(r.wheel_speed).max()),
        "time_at_torque_limit": float(np.sum(dt[at_torque])),
        "time_at_speed_limit": float(np.sum(dt[at_speed])),
        "wheel_energy": float(np.sum(np.abs(u * speed).sum(axis=1) * dt)),
    }


def run_metrics(r: SimulationResult, wheels: ReactionWheels | None = None) -> dict[str, float]:
    """The metrics of one run (see the module documentation), under the names of
    :data:`geosmc.metrics.LABELS`; with ``wheels``, the wheels' metrics too."""
    angle = angle_deg(r)
    rate = np.linalg.norm(r.omega_e, axis=1)
    out = {
        "t_last_angle_above_2deg": last_time_above(r.t, angle, SETTLE_DEG),
        "angle_final_deg": float(angle[-1]),
        "peak_tau": float(np.linalg.norm(r.tau, axis=1).max()),
        "energy_final": float(r.energy[-1]),
        "travel": float(np.sum(0.5 * (rate[1:] + rate[:-1]) * np.diff(r.t))),
        "switches": float(0 if r.h is None else np.count_nonzero(np.diff(r.h))),
    }
    steady = angle[r.t >= r.t[-1] - STEADY_WINDOW]
    out["steady_angle_p99"] = float(np.percentile(steady, 99))
    out["angle_offset"] = float(steady.mean())
    if wheels is not None:
        out |= wheel_metrics(r, wheels)
    if r.estimation_error is not None:
        window = r.t >= r.t[-1] - STEADY_WINDOW
        arcsec = 3600.0
        out["pointing_p99_arcsec"] = float(np.percentile(angle[window], 99) * arcsec)
        estimation = np.degrees(np.linalg.norm(r.estimation_error[window], axis=1))
        out["estimation_p99_arcsec"] = float(np.percentile(estimation, 99) * arcsec)
        out["tau_variation"] = float(np.linalg.norm(np.diff(r.tau, axis=0), axis=1).sum())
    return out


def settling_times(res: MonteCarloResult, horizon: float) -> np.ndarray:
    """Each run's last time above 2°, or the horizon for a run that ends above it."""
    final = res["angle_final_deg"]
    return np.where(final < SETTLE_DEG, res["t_last_angle_above_2deg"], horizon)


def monte_carlo_metrics(res: MonteCarloResult, horizon: float) -> dict[str, float]:
    """The random starts summarized: settling p50/p99 (a run that never settles counts as the
    horizon), the final angle's p99 and maximum, the share of runs that end within 2° and
    that settle, and the medians (and the travel's p99) of the others."""
    final = res["angle_final_deg"]
    settle = settling_times(res, horizon)
    return {
        "t_last_angle_above_2deg_p50": float(np.median(settle)),
        "t_last_angle_above_2deg_p99": float(np.percentile(settle, 99)),
        "angle_final_deg_p99": float(np.percentile(final, 99)),
        "angle_final_deg_max": float(final.max()),
        "unsettled_share": float(np.mean(final >= SETTLE_DEG)),
        "peak_tau_p50": float(np.median(res["peak_tau"])),
        "energy_final_p50": float(np.median(res["energy_final"])),
        "travel_p50": float(np.median(res["travel"])),
        "travel_p99": float(np.percentile(res["travel"], 99)),
        "switches_p50": float(np.median(res["switches"])),
    }


#: Which metrics the verdict lines of each scenario compare (all: lower is better).
VERDICT_METRICS: dict[str, tuple[str, ...]] = {
    "default": ("t_last_angle_above_2deg", "peak_tau", "energy_final", "travel"),
    "noise": ("steady_angle_p99", "peak_tau", "energy_final", "switches"),
    "disturbance": ("angle_offset", "peak_tau", "energy_final"),
    "unwinding": ("travel", "t_last_angle_above_2deg", "energy_final"),
    "near_180": ("t_last_angle_above_2deg", "angle_final_deg", "peak_tau", "energy_final"),
    "rw_table1": (
        "t_last_angle_above_2deg",
        "wheel_speed_peak",
        "time_at_torque_limit",
        "wheel_energy",
    ),
    "rw_saturation": ("angle_offset", "time_at_speed_limit", "wheel_energy"),
    "rw_failure": (
        "angle_final_deg",
        "t_last_angle_above_2deg",
        "time_at_speed_limit",
        "wheel_energy",
    ),
    **dict.fromkeys(
        ("flight_sensors", "gyro_bias", "star_tracker_outage"),
        ("pointing_p99_arcsec", "estimation_p99_arcsec", "tau_variation", "energy_final"),
    ),
    RANDOM_STARTS: (
        "t_last_angle_above_2deg_p99",
        "unsettled_share",
        "energy_final_p50",
        "travel_p99",
    ),
}


def _fmt(x: float) -> str:
    """Three significant digits (the tables' and verdicts' format)."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    return f"{x:.3g}" if abs(x) < 1e4 else f"{x:.3e}"


#: Differences below these (in the metric's unit) are ties: the record's 10 ms grid, the
#: angle resolution that matters for pointing (0.01°), a switch; and 0.5 % of the value.
RESOLUTION = {
    "s": 0.01,
    "°": 0.01,
    "rad": 2e-4,
    "N m": 1e-4,
    "N m s^½": 1e-4,
    "": 0.5,
    "rad/s": 0.01,
    "J": 1e-4,
    "″": 0.1,
}
RELATIVE_TIE = 0.005


def _tied(a: float, b: float, key: str) -> bool:
    return abs(a - b) <= max(RESOLUTION.get(unit(key), 0.0), RELATIVE_TIE * abs(a))


def _pct(value: float, ref: float, key: str) -> str:
    """How much worse ``value`` is than ``ref``: in per cent, or in the unit when ref is 0."""
    if ref != 0:
        return f"{100 * (value - ref) / abs(ref):+.0f} %"
    return f"+{_fmt(value - ref)} {unit(key)}".rstrip()


def verdicts(table: dict[str, dict[str, float]], metrics: Sequence[str]) -> list[str]:
    """For each metric (lower is better): the best controllers (ties within
    :data:`RESOLUTION` or 0.5 %), the runner-up and by how much, and where the GSMC stands."""
    out = []
    for key in metrics:
        values = {c: m[key] for c, m in table.items() if key in m and math.isfinite(m[key])}
        if not values:
            continue
        u = f" {unit(key)}".rstrip()
        ranked = sorted(values, key=values.get)
        low = values[ranked[0]]
        best = [c for c in ranked if _tied(low, values[c], key)]
        if len(best) == len(ranked):
            out.append(f"{key}: all tie at {_fmt(low)}{u}")
            continue
        line = f"lowest {key}: **{', '.join(best)}** {_fmt(low)}{u}"
        nxt = ranked[len(best)]
        line += f" (next {nxt} {_fmt(values[nxt])}, {_pct(values[nxt], low, key)})"
        if "gsmc" in values and "gsmc" not in best:
            line += f"; GSMC {_fmt(values['gsmc'])}, {_pct(values['gsmc'], low, key)}"
        out.append(line)
    return out


#: The ratio (the best standard law's pointing p99 over the GSMC's) from which the noise
#: advantage is said to survive a MEKF: 10 % lower, a difference a pointing budget would
#: count (below it, and above the ties, it "all but vanishes").
SURVIVES = 1.1

#: The matched standard laws, against which the GSMC's noise advantage is measured.
STANDARD_LAWS = ("quaternion_pd", "hybrid_quaternion", "geometric_so3", "mrp_feedback")


def estimator_verdict(table: dict[str, dict[str, dict[str, float]]]) -> str | None:
    """Whether the GSMC's advantage under the paper's noise survives a MEKF: its error p99
    against the matched standard laws' under the paper's noise (``noise``) and its pointing
    p99 on the flight sensors (``flight_sensors``), as ratios to the best of them."""
    noise, flight = table.get("noise", {}), table.get("flight_sensors", {})
    laws = [c for c in STANDARD_LAWS if c in noise and c in flight]
    if "gsmc" not in noise or "gsmc" not in flight or not laws:
        return None
    n = {c: noise[c]["steady_angle_p99"] for c in ["gsmc", *laws]}
    f = {c: flight[c]["pointing_p99_arcsec"] for c in ["gsmc", *laws]}
    e = [flight[c]["estimation_p99_arcsec"] for c in ["gsmc", *laws]]
    best_n, best_f = min(n[c] for c in laws), min(f[c] for c in laws)
    ratio_n, ratio_f = best_n / n["gsmc"], best_f / f["gsmc"]
    if _tied(f["gsmc"], best_f, "pointing_p99_arcsec") or ratio_f <= 1:
        answer = "it does not survive"
    elif ratio_f < SURVIVES:
        answer = f"it all but vanishes ({100 * (ratio_f - 1):.1f} % lower)"
    else:
        answer = f"it survives, {ratio_n:.2f}× becoming {ratio_f:.2f}×"
    return (
        f"the GSMC's noise advantage with a MEKF: under the paper's noise its error p99 is "
        f"{_fmt(n['gsmc'])}° against the matched standard laws' {_fmt(best_n)}–"
        f"{_fmt(max(n[c] for c in laws))}° ({ratio_n:.2f}× lower); on the flight sensors "
        f"through the MEKF its pointing p99 is {_fmt(f['gsmc'])}″ against their "
        f"{_fmt(best_f)}–{_fmt(max(f[c] for c in laws))}″: **{answer}**. The sensors set every "
        f"law's pointing alike: the estimate's own error p99 is {_fmt(min(e))}–{_fmt(max(e))}″ "
        "whatever the law, and the gyro's white noise reaches every law's torque through its "
        "rate term"
    )


def _thinned(r: SimulationResult, every: int) -> SimulationResult:
    """Every ``every``-th sample of a record (what the figures need)."""
    arrays = {n: getattr(r, n) for n in SimulationResult.columns()}
    return replace(r, **{n: a[::every] for n, a in arrays.items() if a is not None})


def _cell(c: str, sc: Scenario, seed: int) -> tuple[dict[str, float], SimulationResult]:
    """One controller on one scenario: its metrics (every step) and its thinned record."""
    r = simulate(CONTROLLERS[c](PAPER_INERTIA), t_final=sc.t_final, seed=seed, **sc.kwargs)
    return run_metrics(r, sc.kwargs.get("actuator")), _thinned(r, FIGURE_EVERY)


def _cells(
    controllers: Sequence[str], scenarios: Sequence[Scenario], seed: int, bar: Any
) -> tuple[dict[str, dict[str, dict[str, float]]], dict[str, dict[str, SimulationResult]]]:
    """Every single-run cell, in order (a thread pool measured no faster: about half of a
    cell's 0.09 s is its numpy metrics, under the GIL)."""
    table: dict[str, dict[str, dict[str, float]]] = {sc.name: {} for sc in scenarios}
    runs: dict[str, dict[str, SimulationResult]] = {sc.name: {} for sc in scenarios}
    for sc in scenarios:
        for c in controllers:
            table[sc.name][c], runs[sc.name][c] = _cell(c, sc, seed)
            if bar is not None:
                bar.update(1)
    return table, runs


def benchmark(
    out: str | Path | None = "benchmark",
    *,
    runs: int | None = None,
    controllers: Sequence[str] | None = None,
    quick: bool = False,
    seed: int = 0,
    plots: bool = True,
    progress: bool = True,
) -> dict[str, Any]:
    """Runs every controller on every scenario and returns the tables (and writes
    ``benchmark.md``, ``benchmark.json`` and the figures into ``out`` unless it is None).

    Args:
        out: the output folder, or None to write nothing.
        runs: random starts of the Monte Carlo scenario (default 200, or 32 with ``quick``).
        controllers: names of :data:`CONTROLLERS` (default: all).
        quick: 32 random starts (unless ``runs`` says otherwise) and a 30-frame animation
            (the CI run: about 30 s on 2 cores).
        seed: the seed of the noise and of the random starts (the whole run is deterministic).
        plots: write the figures and the animation (needs matplotlib).
        progress: show a progress bar.
    """
    quick, plots = check_flag(quick, "quick"), check_flag(plots, "plots")
    progress = check_flag(progress, "progress")
    if isinstance(controllers, str):
        raise ValueError(
            f"controllers: must be a sequence of names, got the string {controllers!r}"
        )
    names = list(CONTROLLERS) if controllers is None else list(controllers)
    unknown = [c for c in names if c not in CONTROLLERS]
    if unknown or not names or len(set(names)) != len(names):
        raise ValueError(
            f"controllers: must be distinct names of {list(CONTROLLERS)}, got {unknown or names!r}"
        )
    seed = check_seed(seed)
    runs = check_count((32 if quick else 200) if runs is None else runs, "runs", low=1)
    if out is not None:
        # Checked before the minute of simulation, not after: an output folder that cannot
        # be made or written is an OSError now (a usage error of `geosmc benchmark`).
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        if not os.access(out, os.W_OK):
            raise PermissionError(f"out: cannot write into {out}")
    horizon = 200.0
    start = time.perf_counter()
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(names) * (len(SCENARIOS) + 1), unit="cell", desc="benchmark")
    try:
        table, records = _cells(names, SCENARIOS, seed, bar)
        table[RANDOM_STARTS], starts = {}, {}
        for c in names:
            res = monte_carlo(
                runs,
                controller=CONTROLLERS[c](PAPER_INERTIA),
                inertia_spread=0.0,
                q_d0="random",
                omega0_max=1.0,
                seed=seed,
                t_final=horizon,
                progress=False,
            )
            table[RANDOM_STARTS][c] = monte_carlo_metrics(res, horizon)
            starts[c] = settling_times(res, horizon)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    seconds = time.perf_counter() - start
    summary: dict[str, Any] = {
        "meta": {
            "controllers": names,
            "labels": {c: VARIANT_LABELS.get(c, law_label(c)) for c in names},
            "runs": runs,
            "horizon_random_starts_s": horizon,
            "seed": seed,
            "quick": quick,
            "simulation_seconds": seconds,
            "cores": os.cpu_count(),
            "version": _core.__version__,
            "scenarios": {sc.name: sc.what for sc in SCENARIOS}
            | {
                RANDOM_STARTS: f"{runs} starts: q(0), q_d(0) uniform on S³, ω(0) in the 1 rad/s "
                f"ball, {horizon:g} s"
            },
        },
        "tables": table,
        "verdicts": {
            sc: verdicts(cells, VERDICT_METRICS.get(sc, VERDICT_METRICS["default"]))
            for sc, cells in table.items()
        },
    }
    line = estimator_verdict(table)
    if line is not None:
        summary["verdicts"]["flight_sensors"].append(line)
    if out is not None:
        (out / "benchmark.json").write_text(json.dumps(json_safe(summary), indent=2))
        (out / "benchmark.md").write_text(markdown(summary))
        if plots:
            from geosmc.plots import benchmark_figures

            summary["figures"] = [
                str(p) for p in benchmark_figures(summary, records, starts, out, quick=quick)
            ]
    summary["meta"]["total_seconds"] = time.perf_counter() - start
    return summary


#: The overview's second table: (scenario, metric) pairs, each where the laws differ.
HIGHLIGHTS: tuple[tuple[str, str], ...] = (
    ("table1", "peak_tau"),
    ("table1", "energy_final"),
    ("unwinding", "travel"),
    ("noise", "steady_angle_p99"),
    ("noise", "switches"),
    ("disturbance", "angle_offset"),
    ("near_180", "angle_final_deg"),
    ("torque_limit", "travel"),
    ("rw_table1", "wheel_energy"),
    ("rw_failure", "angle_final_deg"),
    ("flight_sensors", "pointing_p99_arcsec"),
    ("star_tracker_outage", "pointing_p99_arcsec"),
)


def _table(head: Sequence[str], rows: dict[str, Sequence[str]]) -> list[str]:
    return [
        "| controller | " + " | ".join(h.replace("|", "\\|") for h in head) + " |",
        "|---|" + "---|" * len(head),
        *(f"| {c} | " + " | ".join(cells) + " |" for c, cells in rows.items()),
    ]


def overview(summary: dict[str, Any]) -> str:
    """Three tables (the README's): the settling time in every single-run scenario, the
    metrics where the laws differ most, and the random starts."""
    tables, names = summary["tables"], summary["meta"]["controllers"]
    single = [sc for sc in tables if sc != RANDOM_STARTS]
    settle = {c: [_fmt(tables[sc][c]["t_last_angle_above_2deg"]) for sc in single] for c in names}
    highlights = {c: [_fmt(tables[sc][c][k]) for sc, k in HIGHLIGHTS] for c in names}
    lines = [
        "Settling time (s): the last time the error angle 2 acos|q0,e| exceeds 2° (the run's "
        "length if it ends above):",
        "",
        *_table(single, settle),
        "",
        "Where the laws differ:",
        "",
        *_table([f"{sc}: {header(k)}" for sc, k in HIGHLIGHTS], highlights),
    ]
    if RANDOM_STARTS in tables:
        keys = list(tables[RANDOM_STARTS][names[0]])
        starts = {c: [_fmt(tables[RANDOM_STARTS][c][k]) for k in keys] for c in names}
        lines += [
            "",
            f"Random starts ({summary['meta']['scenarios'][RANDOM_STARTS]}):",
            "",
            *_table([header(k) for k in keys], starts),
        ]
    return "\n".join(lines) + "\n"


def markdown(summary: dict[str, Any]) -> str:
    """``benchmark.md``: one table per scenario and its verdict lines."""
    meta = summary["meta"]
    lines = [
        "# geosmc benchmark",
        "",
        f"{len(meta['controllers'])} controllers, {len(summary['tables'])} scenarios; gains "
        "matched to Table 1's GSMC (the Euclidean baseline keeps the paper's own); seed "
        f"{meta['seed']}; {meta['runs']} random starts; simulated in "
        f"{meta['simulation_seconds']:.1f} s on {meta['cores']} cores (geosmc {meta['version']}).",
        "",
        "| controller | what it is |",
        "|---|---|",
    ]
    lines += [f"| {c} | {meta['labels'][c]} |" for c in meta["controllers"]]
    lines += ["", "## Overview", "", overview(summary).rstrip()]
    for sc, cells in summary["tables"].items():
        keys = list(next(iter(cells.values())))
        rows = {c: [_fmt(m[k]) for k in keys] for c, m in cells.items()}
        lines += [
            "",
            f"## {sc}: {meta['scenarios'][sc]}",
            "",
            *_table([header(k) for k in keys], rows),
        ]
        lines.append("")
        lines += [f"- {v}" for v in summary["verdicts"][sc]]
    lines.append("")
    return "\n".join(lines)
