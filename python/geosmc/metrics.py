"""The metrics of a closed-loop run and the claims of §5 judged against them.

One naming scheme for every metric, shared by :func:`geosmc.monte_carlo`, ``geosmc
reproduce`` and its summaries: ``<statistic>_<quantity>`` for values (``peak_tau``,
``q_err_final``, ``energy_final``) and ``t_last_<quantity>_above_<level>`` /
``t_settle_2pct_<quantity>`` for times. :data:`LABELS` gives each name its label and unit,
the one place the tables take their headers from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from geosmc.simulation import SimulationResult

#: The two controllers the paper compares in §5: the GSMC and its Euclidean baseline.
PAPER_CONTROLLERS = ("gsmc", "euclidean_smc")

#: Every metric's label and unit (the names are those of :func:`run_metrics` and of
#: :data:`geosmc.monte_carlo.METRICS`).
LABELS: dict[str, tuple[str, str]] = {
    "q_err_at_50s": ("‖q_e−1̄‖ @50 s", ""),
    "q_err_final": ("final ‖q_e−1̄‖", ""),
    "attitude_err_final": ("final min ‖q_e∓1̄‖", ""),
    "angle_final_deg": ("final error angle", "°"),
    "t_last_angle_above_2deg": ("last error angle >2°", "s"),
    "steady_angle_p99": ("error angle p99, last 50 s", "°"),
    "angle_offset": ("mean error angle, last 50 s", "°"),
    "unsettled_share": ("share ending >2°", ""),
    "t_last_q_err_above_0.05": ("last ‖q_e−1̄‖ >0.05", "s"),
    "t_last_q_err_above_0.01": ("last ‖q_e−1̄‖ >0.01", "s"),
    "t_settle_2pct_q_err": ("‖q_e−1̄‖ 2 % settle", "s"),
    "t_last_s_above_0.01": ("last ‖s‖ >0.01", "s"),
    "t_settle_2pct_s": ("‖s‖ 2 % settle", "s"),
    "peak_s": ("peak ‖s‖", "1/s"),
    "peak_tau": ("peak ‖τ‖", "N m"),
    "energy_final": ("final E", "N m s^½"),
    "travel": ("∫‖ω_e‖dt", "rad"),
    "switches": ("switches of h", ""),
    "tau_variation": ("Σ‖Δτ‖", "N m"),
    "pointing_p99_arcsec": ("pointing error p99, last 50 s", "″"),
    "estimation_p99_arcsec": ("estimation error p99, last 50 s", "″"),
    "wheel_speed_peak": ("peak wheel |Ω|", "rad/s"),
    "time_at_torque_limit": ("time a wheel is at its torque limit", "s"),
    "time_at_speed_limit": ("time a wheel is at its speed limit", "s"),
    "wheel_energy": ("∫Σ|uᵢΩᵢ|dt", "J"),
}


#: The statistics over runs a name may append to a metric (``travel_p99``).
RUN_STATISTICS = ("_p50", "_p99", "_max")


def _split(name: str) -> tuple[str, str]:
    for stat in RUN_STATISTICS:
        if name.endswith(stat) and name.removesuffix(stat) in LABELS:
            return name.removesuffix(stat), stat[1:]
    return name, ""


def unit(name: str) -> str:
    """The unit of the metric ``name`` (or of a statistic over runs of it, ``<metric>_p99``)."""
    return LABELS[_split(name)[0]][1]


def header(name: str) -> str:
    """A table header for the metric ``name`` (or ``<metric>_p50/_p99/_max``): its label, the
    statistic and the unit."""
    base, stat = _split(name)
    text = f"{LABELS[base][0]} {stat}".rstrip()
    return f"{text} ({unit(name)})" if unit(name) else text


#: Steady-state window for the noisy case (s): statistics are taken over t ≥ this.
STEADY_FROM = 60.0

#: The settling band, relative to a signal's start (‖q_e − 1̄‖) or peak (‖s‖).
SETTLE = 0.02

#: "about" in the paper's claims: a stated time counts as met within +10 %.
ABOUT = 1.10


def last_time_above(t: np.ndarray, x: np.ndarray, level: float) -> float:
    """The last recorded time at which ``x > level`` (0.0 if never)."""
    idx = np.flatnonzero(x > level)
    return float(t[idx[-1]]) if idx.size else 0.0


def angle_deg(r: SimulationResult) -> np.ndarray:
    """The sign-free attitude error angle ``2 acos|q0,e|`` of every recorded sample (degrees):
    the laws that accept ``q_e = −1̄`` are not penalised, unlike ``‖q_e − 1̄‖``."""
    # 2 atan2(‖q⃗_e‖, |q0,e|): the same angle, without arccos's loss of precision near 0.
    return np.degrees(2.0 * np.arctan2(np.linalg.norm(r.q_e[:, 1:], axis=1), np.abs(r.q_e[:, 0])))


def json_safe(x: Any) -> Any:
    """``x`` with NaN and ±inf as None (JSON has neither), through dicts, lists and tuples."""
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [json_safe(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def value_at(t: np.ndarray, x: np.ndarray, when: float) -> float:
    """``x`` at the recorded time nearest to ``when``; NaN if the record ends before it (by
    more than half a sample)."""
    step = float(t[1] - t[0]) if len(t) > 1 else 0.0
    if when > t[-1] + 0.5 * step:
        return float("nan")
    return float(x[int(np.argmin(np.abs(t - when)))])


def run_metrics(r: SimulationResult) -> dict[str, float]:
    """The per-run numbers of the summary, under the names of :data:`LABELS` (NaN for the
    sliding-variable metrics of a controller without one)."""
    n = r.norms()
    nan = float("nan")
    s = n.get("s", np.full_like(r.t, nan))
    s_measured = n.get("s_measured", np.full_like(r.t, nan))
    has_s = "s" in n
    out = {
        "q_err_at_50s": value_at(r.t, r.q_err, 50.0),
        "q_err_final": float(r.q_err[-1]),
        "t_last_q_err_above_0.05": last_time_above(r.t, r.q_err, 0.05),
        "t_last_q_err_above_0.01": last_time_above(r.t, r.q_err, 0.01),
        "t_last_s_above_0.01": last_time_above(r.t, s, 0.01) if has_s else nan,
        # The usual settling time: the last exit from a band of 2 % of the peak (or start).
        "t_settle_2pct_q_err": last_time_above(r.t, r.q_err, SETTLE * float(r.q_err[0])),
        "t_settle_2pct_s": last_time_above(r.t, s, SETTLE * float(s.max())) if has_s else nan,
        "peak_s": float(s.max()) if has_s else nan,
        "peak_tau": float(n["tau"].max()),
        "energy_final": float(r.energy[-1]),
    }
    steady = r.t >= STEADY_FROM
    if steady.any():
        for name, x in (
            ("q_err", r.q_err),
            ("q_err_measured", r.q_err_measured),
            ("s", s),
            ("s_measured", s_measured),
        ):
            out[f"steady_{name}_median"] = float(np.median(x[steady]))
            out[f"steady_{name}_p99"] = float(np.percentile(x[steady], 99))
            out[f"steady_{name}_max"] = float(x[steady].max())
    return out


@dataclass
class Claim:
    """One textual claim of §5 and whether these numbers bear it out."""

    text: str
    criterion: str
    held: bool
    evidence: str


def _fmt(x: float) -> str:
    return f"{x:.3g}"


def judge(m: dict[str, dict[str, dict[str, float]]]) -> list[Claim]:
    """Each textual claim of §5 against the metrics ``m[scenario][controller]``."""
    g, b = m["ideal"]["gsmc"], m["ideal"]["euclidean_smc"]
    claims = []
    # The paper does not say how it read its times off the figures, so each time claim is
    # judged twice: by an absolute level (the 0.05 / 0.01) and by the usual 2 %
    # settling band. Both verdicts are reported; neither is preferred.
    t_g, t_b = g["t_last_q_err_above_0.05"], b["t_last_q_err_above_0.05"]
    claims.append(
        Claim(
            "Ideal case: both controllers converge by about 50 s [level 0.05].",
            f"‖q_e − 1̄‖ stays below 0.05 from t ≤ {50 * ABOUT:g} s on, for both",
            max(t_g, t_b) <= 50 * ABOUT,
            f"last time above 0.05: GSMC {_fmt(t_g)} s, baseline {_fmt(t_b)} s; above 0.01: "
            f"GSMC {_fmt(g['t_last_q_err_above_0.01'])} s, "
            f"baseline {_fmt(b['t_last_q_err_above_0.01'])} s",
        )
    )
    t_g, t_b = g["t_settle_2pct_q_err"], b["t_settle_2pct_q_err"]
    claims.append(
        Claim(
            "Ideal case: both controllers converge by about 50 s [2 % band].",
            f"‖q_e − 1̄‖ settles into 2 % of its start by t ≤ {50 * ABOUT:g} s, for both",
            max(t_g, t_b) <= 50 * ABOUT,
            f"2 % settling time: GSMC {_fmt(t_g)} s, baseline {_fmt(t_b)} s",
        )
    )
    for key, level, tag in (
        ("t_last_s_above_0.01", "below 0.01", "level 0.01"),
        ("t_settle_2pct_s", "in 2 % of its peak", "2 % band"),
    ):
        s_g, s_b = g[key], b[key]
        claims.append(
            Claim(
                f"Ideal case: the GSMC settles ‖s‖ by about 15 s [{tag}].",
                f"‖s‖ stays {level} from t ≤ {15 * ABOUT:g} s on",
                s_g <= 15 * ABOUT,
                f"GSMC ‖s‖ settles at {_fmt(s_g)} s",
            )
        )
        claims.append(
            Claim(
                "Ideal case: the baseline settles ‖s0‖ by about 40 s, after a larger transient, "
                f"i.e. later than the GSMC [{tag}].",
                f"‖s0‖ stays {level} from 40 s ± 10 % on, later than the GSMC, and peak ‖s0‖ > "
                "peak ‖s‖",
                abs(s_b - 40.0) <= 4.0 and s_b > s_g and b["peak_s"] > g["peak_s"],
                f"baseline ‖s0‖ settles at {_fmt(s_b)} s (GSMC {_fmt(s_g)} s); peak ‖s0‖ "
                f"{_fmt(b['peak_s'])} vs peak ‖s‖ {_fmt(g['peak_s'])}",
            )
        )
    for sc, label in (
        ("ideal", "Ideal case"),
        ("uncertain_plus", "M̂ = 1.3 M"),
        ("uncertain_minus", "M̂ = 0.7 M"),
        ("noisy", "Noisy case"),
    ):
        gg, bb = m[sc]["gsmc"], m[sc]["euclidean_smc"]
        claims.append(
            Claim(
                f"{label}: the GSMC needs a lower peak torque and less energy than the baseline.",
                "peak ‖τ‖ and final E(t) of the GSMC below the baseline's",
                gg["peak_tau"] < bb["peak_tau"] and gg["energy_final"] < bb["energy_final"],
                f"peak ‖τ‖ {_fmt(gg['peak_tau'])} vs {_fmt(bb['peak_tau'])} N m; "
                f"E {_fmt(gg['energy_final'])} vs {_fmt(bb['energy_final'])}",
            )
        )
    for sc, label in (("uncertain_plus", "M̂ = 1.3 M"), ("uncertain_minus", "M̂ = 0.7 M")):
        worst = max(m[sc][c]["q_err_final"] for c in PAPER_CONTROLLERS)
        claims.append(
            Claim(
                f"{label}: both controllers converge, as in the ideal case.",
                "final ‖q_e − 1̄‖ < 1e-2 for both",
                worst < 1e-2,
                ", ".join(f"{c} {_fmt(m[sc][c]['q_err_final'])}" for c in PAPER_CONTROLLERS),
            )
        )
    for quantity, band, what in (("q_err", 0.1, "‖q_e − 1̄‖"), ("s", 0.05, "‖s‖")):
        for source, suffix in (("true state", ""), ("measurements", "_measured")):
            key = f"steady_{quantity}{suffix}_p99"
            vals = {c: m["noisy"][c][key] for c in PAPER_CONTROLLERS}
            claims.append(
                Claim(
                    f"Noisy case: {what} stays within [0, {band}] in steady state "
                    f"(evaluated from the {source}).",
                    f"99th percentile over t ≥ {STEADY_FROM:g} s ≤ {band}, both controllers",
                    all(v <= band for v in vals.values()),
                    ", ".join(
                        f"{c}: median {_fmt(m['noisy'][c][f'steady_{quantity}{suffix}_median'])}"
                        f", p99 {_fmt(v)}, max "
                        f"{_fmt(m['noisy'][c][f'steady_{quantity}{suffix}_max'])}"
                        for c, v in vals.items()
                    ),
                )
            )
    return claims
