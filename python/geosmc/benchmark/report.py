"""The benchmark's report: the overview tables and the markdown of ``summary.md``."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from geosmc.benchmark.catalogue import RANDOM_STARTS
from geosmc.benchmark.verdicts import _fmt
from geosmc.metrics import header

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
