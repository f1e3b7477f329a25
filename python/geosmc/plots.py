"""The figures of ``geosmc reproduce`` (the paper's Fig. 1–4 arrangement, for any number of
controllers: each gets its own colour, and the sliding-variable panels show only the
controllers that have one) and of ``geosmc benchmark`` (overlays per scenario, one chart per
metric, the random starts' settling times and an animation of the unwinding start)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from geosmc.controllers import label
from geosmc.metrics import angle_deg, header
from geosmc.simulation import SimulationResult

#: One colour per controller, in order (the paper's pair first: GSMC red, baseline blue).
COLORS = (
    "tab:red",
    "tab:blue",
    "tab:green",
    "tab:orange",
    "tab:purple",
    "tab:brown",
    "tab:pink",
    "tab:gray",
    "tab:olive",
    "tab:cyan",
)


def _pyplot(command: str) -> Any:
    """matplotlib.pyplot on the Agg backend, or a ``SystemExit`` that says how to get it."""
    try:
        import matplotlib
    except ImportError:
        raise SystemExit(
            f"geosmc {command}: the figures need matplotlib: pip install 'geosmc[plot]' "
            "(or run with --no-plots for the tables only)"
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt: Any, fig: Any, path: Path, written: list[Path]) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)


#: The window of the moving RMS of ‖τ‖ in Fig. 4(c) (s).
RMS_WINDOW = 1.0


def moving_rms(t: np.ndarray, x: np.ndarray, window: float = RMS_WINDOW) -> np.ndarray:
    """The centred moving RMS of ``x`` over ``window`` seconds (shorter at the ends), on a
    uniform grid ``t``."""
    n = max(1, round(window / float(t[1] - t[0]))) if len(t) > 1 else 1
    kernel = np.ones(n)
    sums = np.convolve(x**2, kernel, mode="same")
    counts = np.convolve(np.ones_like(x), kernel, mode="same")
    return np.sqrt(sums / counts)


def panels(smooth_torque: bool = False) -> list[tuple[str, str, Any, str]]:
    """The four panels of Fig. 1, 3 and 4: (title, y label, the values of a run, y scale).
    Under noise ‖τ‖ jumps every sample and the controllers' traces cover each other, so
    Fig. 4(c) shows its moving RMS over :data:`RMS_WINDOW` instead."""
    tau = (
        (
            "(c) ‖τ‖, moving RMS over 1 s",
            "RMS ‖τ‖ (N m)",
            lambda r: moving_rms(r.t, r.norms()["tau"]),
        )
        if smooth_torque
        else ("(c) ‖τ‖", "‖τ‖ (N m)", lambda r: r.norms()["tau"])
    )
    return [
        ("(a) ‖q_e − 1̄‖", "‖q_e − 1̄‖ (–)", lambda r: r.q_err, "log"),
        ("(b) ‖s‖ of each sliding variable", "‖s‖ (1/s)", lambda r: r.norms().get("s"), "log"),
        (*tau, "linear"),
        ("(d) E(t) = (∫ τᵀτ dt)^½", "E (N m s^½)", lambda r: r.energy, "linear"),
    ]


def figures(results: dict[str, dict[str, SimulationResult]], out: Path) -> list[Path]:
    """Writes Fig. 1–4 of the runs ``results[scenario][controller]`` into ``out``; returns
    the paths. Needs matplotlib (a ``SystemExit`` says how to install it)."""
    plt = _pyplot("reproduce")

    controllers = list(next(iter(results.values())))
    colors = {c: COLORS[i % len(COLORS)] for i, c in enumerate(controllers)}
    written = []

    def save(fig, name: str) -> None:
        _save(plt, fig, out / name, written)

    def four_panels(
        cases: list[tuple[str, str]], title: str, name: str, smooth_torque: bool = False
    ) -> None:
        fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
        for ax, (ptitle, ylabel, f, scale) in zip(axes.flat, panels(smooth_torque), strict=True):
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
    four_panels(
        [("noisy", "-")],
        "Fig. 4 — noisy measurements (true state; (c) as a moving RMS over 1 s)",
        "fig4_noisy.png",
        smooth_torque=True,
    )
    return written


def benchmark_figures(
    summary: dict[str, Any],
    records: dict[str, dict[str, SimulationResult]],
    settling: dict[str, np.ndarray],
    out: Path,
    *,
    quick: bool = False,
) -> list[Path]:
    """Writes the figures of :func:`geosmc.benchmark.benchmark` into ``out``; returns the paths.

    - ``bench_<scenario>.png``: the attitude-error angle and ‖τ‖ of every controller;
    - ``bench_metric_<metric>.png``: one grouped bar chart per metric over the scenarios;
    - ``bench_wheels_<scenario>.png``: each controller's wheel speeds, on the wheel scenarios;
    - ``bench_random_starts.png``: the random starts' settling-time distributions and metrics;
    - ``bench_unwinding.gif``: each controller's body attitude from the unwinding start.
    """
    plt = _pyplot("benchmark")
    names = summary["meta"]["controllers"]
    labels = summary["meta"]["labels"]
    colors = {c: COLORS[i % len(COLORS)] for i, c in enumerate(names)}
    written: list[Path] = []

    for scenario, runs in records.items():
        fig, (ax_a, ax_t) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
        # Under measurement noise the raw torque of every law jumps each sample and the last
        # one drawn covers the others: its moving RMS is drawn instead, as in Fig. 4(c).
        noisy = any(not np.array_equal(r.q_err, r.q_err_measured) for r in runs.values())
        for c in names:
            r = runs[c]
            angle = np.maximum(angle_deg(r), 1e-4)
            ax_a.plot(r.t, angle, color=colors[c], lw=0.9, label=labels[c])
            tau = np.linalg.norm(r.tau, axis=1)
            ax_t.plot(r.t, moving_rms(r.t, tau) if noisy else tau, color=colors[c], lw=0.9)
        ax_a.axhline(2.0, color="k", lw=0.6, ls=":")
        ax_a.set_yscale("log")
        ax_a.set_ylabel("2 acos|q0,e| (°)")
        ax_t.set_ylabel(f"‖τ‖, moving RMS over {RMS_WINDOW:g} s (N m)" if noisy else "‖τ‖ (N m)")
        ax_t.set_xlabel("t (s)")
        for ax in (ax_a, ax_t):
            ax.grid(True, alpha=0.3)
        ax_a.legend(fontsize=7, ncol=2)
        ax_a.set_title(f"{scenario}: {summary['meta']['scenarios'][scenario]}", fontsize=10)
        _save(plt, fig, out / f"bench_{scenario}.png", written)

    for scenario, runs in records.items():
        if runs[names[0]].wheel_speed is not None:
            written.append(_wheel_speeds(plt, summary, scenario, runs, names, labels, out))

    tables = summary["tables"]
    single = list(records)
    for metric in tables[single[0]][names[0]]:
        fig, ax = plt.subplots(figsize=(12, 4.2))
        width = 0.8 / len(names)
        x = np.arange(len(single))
        values = np.array([[tables[s][c][metric] for s in single] for c in names])
        for i, c in enumerate(names):
            ax.bar(
                x + (i - (len(names) - 1) / 2) * width, values[i], width, color=colors[c], label=c
            )
        positive = values[values > 0]
        if positive.size and positive.max() > 100 * positive.min():
            ax.set_yscale("log")
        ax.set_xticks(x, single, rotation=20, fontsize=8)
        ax.set_ylabel(header(metric))
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend(fontsize=7, ncol=4)
        ax.set_title(f"{header(metric)} per scenario ({metric}; lower is better)", fontsize=10)
        _save(plt, fig, out / f"bench_metric_{metric}.png", written)

    written.append(_random_starts(plt, summary, settling, names, colors, out))
    written.append(
        _unwinding_gif(plt, records["unwinding"], names, labels, out, frames=30 if quick else 120)
    )
    return written


def _wheel_speeds(
    plt: Any,
    summary: dict[str, Any],
    scenario: str,
    runs: dict[str, SimulationResult],
    names: list[str],
    labels: dict[str, str],
    out: Path,
) -> Path:
    """``bench_wheels_<scenario>.png``: one panel per controller, its wheel speeds against
    time, with the speed limit (the wheels' ``max_speed``, dotted)."""
    from geosmc.benchmark.catalogue import SCENARIOS

    wheels = next(sc.kwargs["actuator"] for sc in SCENARIOS if sc.name == scenario)
    cols = 2
    rows = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(10, 2.2 * rows), sharex=True, sharey=True)
    for ax, c in zip(np.ravel(axes), names, strict=False):
        r = runs[c]
        for i in range(r.wheel_speed.shape[1]):
            ax.plot(
                r.t, r.wheel_speed[:, i], lw=0.8, color=COLORS[i % len(COLORS)], label=f"wheel {i}"
            )
        for sign in (-1, 1):
            ax.axhline(sign * wheels.max_speed.max(), color="k", lw=0.6, ls=":")
        ax.set_title(labels[c], fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in np.ravel(axes)[len(names) :]:
        ax.set_visible(False)
    np.ravel(axes)[0].legend(fontsize=6, ncol=4)
    for ax in np.ravel(axes)[-cols:]:
        ax.set_xlabel("t (s)")
    fig.supylabel("wheel speed Ω (rad/s)")
    fig.suptitle(f"{scenario}: {summary['meta']['scenarios'][scenario]}", fontsize=10)
    path = out / f"bench_wheels_{scenario}.png"
    written: list[Path] = []
    _save(plt, fig, path, written)
    return path


def _random_starts(
    plt: Any,
    summary: dict[str, Any],
    settling: dict[str, np.ndarray],
    names: Sequence[str],
    colors: dict[str, str],
    out: Path,
) -> Path:
    table = summary["tables"]["random_starts"]
    metrics = list(table[names[0]])
    fig = plt.figure(figsize=(14, 8))
    grid = fig.add_gridspec(3, 5)
    ax = fig.add_subplot(grid[0:2, 0:2])
    for c in names:
        t = np.sort(settling[c])
        ax.step(t, np.arange(1, t.size + 1) / t.size, where="post", color=colors[c], label=c)
    ax.set_xlabel("settling time: last 2acos|q0,e| > 2° (s)")
    ax.set_ylabel("share of runs settled")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(summary["meta"]["scenarios"]["random_starts"], fontsize=9)
    cells = [(r, k) for r in range(3) for k in range(5) if not (r < 2 and k < 2)]
    for metric, (row, col) in zip(metrics, cells, strict=False):
        a = fig.add_subplot(grid[row, col])
        values = [table[c][metric] for c in names]
        a.set_title(header(metric), fontsize=8)
        if len(set(values)) == 1:
            # A panel of equal bars (all 0: no run ends above 2°, no law switches its h)
            # says nothing as a chart: it says so in words.
            a.text(0.5, 0.5, f"every law: {values[0]:g}", ha="center", va="center", fontsize=8)
            a.set_xticks([])
            a.set_yticks([])
            continue
        a.bar(range(len(names)), values, color=[colors[c] for c in names])
        a.set_xticks(range(len(names)), names, rotation=70, fontsize=6)
        a.tick_params(axis="y", labelsize=7)
        a.grid(True, axis="y", alpha=0.3)
    written: list[Path] = []
    _save(plt, fig, out / "bench_random_starts.png", written)
    return written[0]


#: The body drawn in the animation: a box of half-sizes along the body axes.
_BOX = np.array([0.9, 0.6, 0.35])


def _box_edges() -> list[np.ndarray]:
    corners = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * _BOX
    return [
        np.stack([corners[i], corners[j]])
        for i in range(8)
        for j in range(i + 1, 8)
        if np.count_nonzero(corners[i] != corners[j]) == 1
    ]


def _unwinding_gif(
    plt: Any,
    runs: dict[str, SimulationResult],
    names: Sequence[str],
    labels: dict[str, str],
    out: Path,
    *,
    frames: int,
) -> Path:
    """Each controller's body (a box and its axes, in the inertial frame R(q)) beside the
    desired frame R(q_d) (dashed), from the unwinding start; one frame every
    ``t_final / frames`` seconds."""
    from PIL import Image

    from geosmc import lie

    cols = min(4, len(names))
    rows = -(-len(names) // cols)
    # The GIF's resolution is the figure's: each frame is drawn once, at this dpi.
    fig = plt.figure(figsize=(3.2 * cols, 3.4 * rows), dpi=70)
    t = runs[names[0]].t
    index = np.linspace(0, t.size - 1, frames).round().astype(int)
    edges = _box_edges()
    axis_colors = ("tab:red", "tab:green", "tab:blue")
    artists = []
    for i, c in enumerate(names):
        ax = fig.add_subplot(rows, cols, i + 1, projection="3d")
        ax.set(xlim=(-1, 1), ylim=(-1, 1), zlim=(-1, 1), xticks=[], yticks=[], zticks=[])
        ax.set_box_aspect((1, 1, 1))
        ax.set_title(labels[c], fontsize=7)
        box = [ax.plot([], [], [], color="0.3", lw=0.8)[0] for _ in edges]
        body = [ax.plot([], [], [], color=k, lw=2.0)[0] for k in axis_colors]
        desired = [ax.plot([], [], [], color=k, lw=1.0, ls="--")[0] for k in axis_colors]
        text = ax.text2D(0.02, 0.02, "", transform=ax.transAxes, fontsize=7)
        artists.append((runs[c], box, body, desired, text))
    stamp = fig.suptitle("")
    angles = {id(r): angle_deg(r) for r, *_ in artists}

    def draw(k: int) -> Image.Image:
        stamp.set_text(f"unwinding start (q0,e = −0.9): t = {t[k]:.1f} s")
        for r, box, body, desired, text in artists:
            rot, rot_d = lie.rotation(r.q[k]), lie.rotation(r.q_d[k])
            for line, edge in zip(box, edges, strict=True):
                p = edge @ rot.T
                line.set_data_3d(p[:, 0], p[:, 1], p[:, 2])
            for j in range(3):
                for line, m, scale in ((body[j], rot, 1.2), (desired[j], rot_d, 1.4)):
                    end = m[:, j] * scale
                    line.set_data_3d([0, end[0]], [0, end[1]], [0, end[2]])
            text.set_text(f"error {angles[id(r)][k]:5.1f}°")
        # One render per frame (matplotlib's FuncAnimation with PillowWriter renders twice).
        fig.canvas.draw()
        size = fig.canvas.get_width_height()
        return Image.frombuffer("RGBA", size, fig.canvas.buffer_rgba(), "raw", "RGBA", 0, 1)

    images = [draw(k).convert("RGB") for k in index]
    plt.close(fig)
    path = out / "bench_unwinding.gif"
    # 10 frames per second, looping, as matplotlib's PillowWriter writes them.
    images[0].save(path, save_all=True, append_images=images[1:], duration=100, loop=0)
    return path
