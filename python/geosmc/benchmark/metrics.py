"""The benchmark's metrics of a run and of a Monte Carlo study (the module documentation of
:mod:`geosmc.benchmark` says what each measures)."""

from __future__ import annotations

import numpy as np

from geosmc.actuators import ReactionWheels
from geosmc.benchmark.catalogue import SETTLE_DEG, STEADY_WINDOW
from geosmc.metrics import angle_deg, last_time_above
from geosmc.monte_carlo import MonteCarloResult
from geosmc.simulation import (
    SimulationResult,
)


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
