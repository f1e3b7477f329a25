"""``geosmc benchmark`` itself: every controller on every scenario, the metrics of each cell, the
verdicts, and the summary the report is written from."""

from __future__ import annotations

import json
import os
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from geosmc import _core
from geosmc.benchmark.catalogue import (
    CONTROLLERS,
    FIGURE_EVERY,
    RANDOM_STARTS,
    SCENARIOS,
    VARIANT_LABELS,
    Scenario,
)
from geosmc.benchmark.metrics import monte_carlo_metrics, run_metrics, settling_times
from geosmc.benchmark.report import markdown
from geosmc.benchmark.verdicts import VERDICT_METRICS, estimator_verdict, verdicts
from geosmc.controllers import label as law_label
from geosmc.metrics import json_safe
from geosmc.monte_carlo import monte_carlo
from geosmc.simulation import (
    PAPER_INERTIA,
    SimulationResult,
    check_count,
    check_flag,
    check_seed,
    simulate,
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
