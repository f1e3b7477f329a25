"""``geosmc reproduce``: the paper's §5 simulations, figures and an honest summary.

Runs the four scenarios of Table 1 (ideal, M̂ = 1.3 M, M̂ = 0.7 M, noisy) for both
controllers, writes Fig. 1–4 in the paper's arrangement, and ``summary.json`` /
``summary.md`` with the metrics and each textual claim of §5 marked as held or not held by
these numbers. Nothing is tuned toward the claims: the parameters are Table 1's.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from geosmc.simulation import CONTROLLER_LABELS, CONTROLLERS, SCENARIOS, SimulationResult, simulate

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


def value_at(t: np.ndarray, x: np.ndarray, when: float) -> float:
    """``x`` at the recorded time nearest to ``when``."""
    return float(x[int(np.argmin(np.abs(t - when)))])


def metrics(r: SimulationResult) -> dict[str, float]:
    """The per-run numbers of the summary."""
    n = r.norms()
    out = {
        "q_err_at_50s": value_at(r.t, r.q_err, 50.0),
        "q_err_final": float(r.q_err[-1]),
        "t_last_q_err_above_0.05": last_time_above(r.t, r.q_err, 0.05),
        "t_last_q_err_above_0.01": last_time_above(r.t, r.q_err, 0.01),
        "t_last_s_above_0.01": last_time_above(r.t, n["s"], 0.01),
        # The usual settling time: the last exit from a band of 2 % of the peak (or start).
        "t_settle_2pct_q_err": last_time_above(r.t, r.q_err, SETTLE * float(r.q_err[0])),
        "t_settle_2pct_s": last_time_above(r.t, n["s"], SETTLE * float(n["s"].max())),
        "peak_s": float(n["s"].max()),
        "peak_tau": float(n["tau"].max()),
        "energy_final": float(r.energy[-1]),
    }
    steady = r.t >= STEADY_FROM
    if steady.any():
        for name, x in (
            ("q_err", r.q_err),
            ("q_err_measured", r.q_err_measured),
            ("s", n["s"]),
            ("s_measured", n["s_measured"]),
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
    """Each claim of §5 (as listed in NOTES) against the metrics ``m[scenario][controller]``."""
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
        worst = max(m[sc][c]["q_err_final"] for c in CONTROLLERS)
        claims.append(
            Claim(
                f"{label}: both controllers converge, as in the ideal case.",
                "final ‖q_e − 1̄‖ < 1e-2 for both",
                worst < 1e-2,
                ", ".join(f"{c} {_fmt(m[sc][c]['q_err_final'])}" for c in CONTROLLERS),
            )
        )
    for quantity, band, what in (("q_err", 0.1, "‖q_e − 1̄‖"), ("s", 0.05, "‖s‖")):
        for source, suffix in (("true state", ""), ("measurements", "_measured")):
            key = f"steady_{quantity}{suffix}_p99"
            vals = {c: m["noisy"][c][key] for c in CONTROLLERS}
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


def _plot(results: dict[str, dict[str, SimulationResult]], out: Path) -> list[Path]:
    try:
        import matplotlib
    except ImportError:
        raise SystemExit(
            "geosmc reproduce: the figures need matplotlib: pip install 'geosmc[plot]' "
            "(or run with --no-plots for the summaries only)"
        ) from None

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"gsmc": "tab:red", "euclidean_smc": "tab:blue"}
    written = []

    def four_panels(cases: list[tuple[str, str]], title: str, name: str) -> None:
        fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
        panels = [
            ("(a) ‖q_e − 1̄‖", "‖q_e − 1̄‖ (–)", lambda r: r.q_err, "log"),
            (
                "(b) ‖s‖ (GSMC: eq:s1) and ‖s0‖ (baseline: eq:s0)",
                "‖s‖ (1/s)",
                lambda r: r.norms()["s"],
                "log",
            ),
            ("(c) ‖τ‖", "‖τ‖ (N m)", lambda r: r.norms()["tau"], "linear"),
            ("(d) E(t) = (∫ τᵀτ dt)^½", "E (N m s^½)", lambda r: r.energy, "linear"),
        ]
        for ax, (ptitle, ylabel, f, scale) in zip(axes.flat, panels, strict=True):
            for scenario, style in cases:
                for c in CONTROLLERS:
                    r = results[scenario][c]
                    suffix = "" if len(cases) == 1 else f", {scenario.replace('_', ' ')}"
                    ax.plot(
                        r.t,
                        f(r),
                        color=colors[c],
                        ls=style,
                        lw=0.9,
                        label=CONTROLLER_LABELS[c] + suffix,
                    )
            ax.set_title(ptitle, fontsize=10)
            ax.set_ylabel(ylabel)
            ax.set_yscale(scale)
            ax.grid(True, alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("t (s)")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(title)
        fig.tight_layout()
        path = out / name
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

    four_panels([("ideal", "-")], "Fig. 1 — ideal case (Table 1)", "fig1_ideal.png")

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=False)
    for ax, c in zip(axes, CONTROLLERS, strict=True):
        r = results["ideal"][c]
        for i in range(4):
            ax.plot(r.t, r.s[:, i], lw=0.9, label=f"component {i}")
        ax.set_title(CONTROLLER_LABELS[c], fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("s (GSMC)" if c == "gsmc" else "s0 (baseline)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Fig. 2 — ideal case: the sliding variables")
    fig.tight_layout()
    path = out / "fig2_sliding.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)

    four_panels(
        [("uncertain_plus", "-"), ("uncertain_minus", "--")],
        "Fig. 3 — uncertain inertia: M̂ = 1.3 M (solid), M̂ = 0.7 M (dashed)",
        "fig3_uncertain.png",
    )
    four_panels([("noisy", "-")], "Fig. 4 — noisy measurements (true state)", "fig4_noisy.png")
    return written


def _markdown(m: dict, claims: list[Claim], meta: dict[str, Any]) -> str:
    lines = [
        "# geosmc reproduce — §5 of Espindola & Tang",
        "",
        f"Table 1 parameters, dt = {meta['dt']} s, {meta['t_final']} s, noise seed "
        f"{meta['seed']}. The baseline is a reconstruction (NOTES). Times are the last "
        "recorded time above the level.",
        "",
        "| scenario | controller | ‖q_e−1̄‖ @50 s | final | last >0.05 (s) | last >0.01 (s) "
        "| 2 % settle (s) | ‖s‖ last >0.01 (s) | ‖s‖ 2 % settle (s) | peak ‖τ‖ (N m) | final E |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for sc in SCENARIOS:
        for c in CONTROLLERS:
            x = m[sc][c]
            lines.append(
                f"| {sc} | {c} | {x['q_err_at_50s']:.3e} | {x['q_err_final']:.3e} | "
                f"{x['t_last_q_err_above_0.05']:.2f} | {x['t_last_q_err_above_0.01']:.2f} | "
                f"{x['t_settle_2pct_q_err']:.2f} | {x['t_last_s_above_0.01']:.2f} | "
                f"{x['t_settle_2pct_s']:.2f} | {x['peak_tau']:.3f} | "
                f"{x['energy_final']:.3f} |"
            )
    lines += [
        "",
        f"## Noisy case, steady state (t ≥ {STEADY_FROM:g} s)",
        "",
        "| controller | quantity | from | median | p99 | max | paper's band |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in CONTROLLERS:
        x = m["noisy"][c]
        for q, band in (("q_err", "[0, 0.1]"), ("s", "[0, 0.05]")):
            for suffix, src in (("", "true state"), ("_measured", "measurement")):
                k = f"steady_{q}{suffix}"
                lines.append(
                    f"| {c} | {'‖q_e−1̄‖' if q == 'q_err' else '‖s‖'} | {src} | "
                    f"{x[k + '_median']:.4f} | {x[k + '_p99']:.4f} | {x[k + '_max']:.4f} "
                    f"| {band} |"
                )
    lines += [
        "",
        "## The claims of §5",
        "",
        "| claim | criterion | held? | evidence |",
        "|---|---|---|---|",
    ]
    for cl in claims:
        lines.append(
            f"| {cl.text} | {cl.criterion} | {'held' if cl.held else '**not held**'} "
            f"| {cl.evidence} |"
        )
    held = sum(cl.held for cl in claims)
    lines += ["", f"{held} of {len(claims)} claims held by these numbers.", ""]
    return "\n".join(lines)


def reproduce(
    out: str | Path = "results",
    *,
    t_final: float = 100.0,
    dt: float = 1e-3,
    seed: int = 0,
    plots: bool = True,
    verbose: bool = True,
) -> dict[str, Any]:
    """Runs every scenario for both controllers and writes figures and summaries to ``out``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    results = {
        sc: {c: simulate(c, sc, t_final=t_final, dt=dt, seed=seed) for c in CONTROLLERS}
        for sc in SCENARIOS
    }
    sim_seconds = time.perf_counter() - start
    m = {sc: {c: metrics(results[sc][c]) for c in CONTROLLERS} for sc in SCENARIOS}
    claims = judge(m) if t_final >= STEADY_FROM else []
    meta = {"t_final": t_final, "dt": dt, "seed": seed, "simulation_seconds": sim_seconds}
    summary = {
        "meta": meta,
        "metrics": m,
        "claims": [cl.__dict__ for cl in claims],
    }
    written = []
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    written.append(out / "summary.json")
    (out / "summary.md").write_text(_markdown(m, claims, meta) if claims else "")
    written.append(out / "summary.md")
    if plots:
        written += _plot(results, out)
    if verbose:
        print(
            f"simulated {len(SCENARIOS) * len(CONTROLLERS)} runs of {t_final:g} s at dt = "
            f"{dt:g} s in {sim_seconds:.2f} s"
        )
        for cl in claims:
            print(f"  [{'held' if cl.held else 'NOT HELD'}] {cl.text}")
        for p in written:
            print(f"wrote {p}")
    return summary
