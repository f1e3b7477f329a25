"""The figures of ``geosmc reproduce`` (the paper's Fig. 1–4 arrangement), for any number of
controllers: each gets its own colour, and the sliding-variable panels show only the
controllers that have one."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from geosmc.controllers import label
from geosmc.simulation import SimulationResult

#: One colour per controller, in order (the paper's pair first: GSMC red, baseline blue).
COLORS = ("tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown")


def figures(results: dict[str, dict[str, SimulationResult]], out: Path) -> list[Path]:
    """Writes Fig. 1–4 of the runs ``results[scenario][controller]`` into ``out``; returns
    the paths. Needs matplotlib (a ``SystemExit`` says how to install it)."""
    try:
        import matplotlib
    except ImportError:
        raise SystemExit(
            "geosmc reproduce: the figures need matplotlib: pip install 'geosmc[plot]' "
            "(or run with --no-plots for the summaries only)"
        ) from None

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    controllers = list(next(iter(results.values())))
    colors = {c: COLORS[i % len(COLORS)] for i, c in enumerate(controllers)}
    written = []

    def save(fig, name: str) -> None:
        fig.tight_layout()
        path = out / name
        fig.savefig(path, dpi=120)
        plt.close(fig)
        written.append(path)

    def four_panels(cases: list[tuple[str, str]], title: str, name: str) -> None:
        fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
        panels = [
            ("(a) ‖q_e − 1̄‖", "‖q_e − 1̄‖ (–)", lambda r: r.q_err, "log"),
            ("(b) ‖s‖ of each sliding variable", "‖s‖ (1/s)", lambda r: r.norms().get("s"), "log"),
            ("(c) ‖τ‖", "‖τ‖ (N m)", lambda r: r.norms()["tau"], "linear"),
            ("(d) E(t) = (∫ τᵀτ dt)^½", "E (N m s^½)", lambda r: r.energy, "linear"),
        ]
        for ax, (ptitle, ylabel, f, scale) in zip(axes.flat, panels, strict=True):
            for scenario, style in cases:
                for c in controllers:
                    r = results[scenario][c]
                    y = f(r)
                    if y is None:
                        continue  # a controller without a sliding variable
                    suffix = "" if len(cases) == 1 else f", {scenario.replace('_', ' ')}"
                    ax.plot(r.t, y, color=colors[c], ls=style, lw=0.9, label=label(c) + suffix)
            ax.set_title(ptitle, fontsize=10)
            ax.set_ylabel(ylabel)
            ax.set_yscale(scale)
            ax.grid(True, alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("t (s)")
        axes[0, 0].legend(fontsize=8)
        fig.suptitle(title)
        save(fig, name)

    four_panels([("ideal", "-")], "Fig. 1 — ideal case (Table 1)", "fig1_ideal.png")

    sliding = [c for c in controllers if results["ideal"][c].s is not None]
    fig, axes = plt.subplots(1, max(1, len(sliding)), figsize=(5.5 * max(1, len(sliding)), 4))
    for ax, c in zip(np.atleast_1d(axes), sliding, strict=False):
        r = results["ideal"][c]
        for i in range(4):
            ax.plot(r.t, r.s[:, i], lw=0.9, label=f"component {i}")
        ax.set_title(label(c), fontsize=10)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"s of {c}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Fig. 2 — ideal case: the sliding variables")
    save(fig, "fig2_sliding.png")

    four_panels(
        [("uncertain_plus", "-"), ("uncertain_minus", "--")],
        "Fig. 3 — uncertain inertia: M̂ = 1.3 M (solid), M̂ = 0.7 M (dashed)",
        "fig3_uncertain.png",
    )
    four_panels([("noisy", "-")], "Fig. 4 — noisy measurements (true state)", "fig4_noisy.png")
    return written
