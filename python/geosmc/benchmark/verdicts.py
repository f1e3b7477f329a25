"""The benchmark's verdict lines: which metrics each scenario compares, when two values tie, and
whether the GSMC's noise advantage survives a MEKF."""

from __future__ import annotations

import math
from collections.abc import Sequence

from geosmc.benchmark.catalogue import RANDOM_STARTS
from geosmc.metrics import unit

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
