"""geosmc.benchmark: its metrics agree with the core's Monte Carlo recorder, its verdicts
rank and tie as documented, a run is deterministic for a seed, it writes what it promises,
and bad arguments get a ValueError naming them."""

from __future__ import annotations

import dataclasses
import importlib
import json
import math

import numpy as np
import pytest
from strategies import EPS, PAPER_M

import geosmc
from geosmc import TABLE1
from geosmc.__main__ import main
from geosmc.metrics import angle_deg, header

# The module (``geosmc.benchmark`` is the function, as ``geosmc.monte_carlo`` is).
bm = importlib.import_module("geosmc.benchmark")

#: A pair that differs in every scenario: the paper's law and the one that unwinds least.
PAIR = ["gsmc", "hybrid_quaternion"]


@pytest.fixture(scope="module")
def small():
    """Two controllers, four random starts, no files (a few seconds)."""
    return bm.benchmark(None, controllers=PAIR, runs=4, seed=3, plots=False, progress=False)


@pytest.mark.parametrize("name", list(bm.CONTROLLERS))
def test_single_run_metrics_match_the_core_recorder(name):
    """run_metrics (numpy, from the record) and the Monte Carlo recorder (Rust, per step) are
    two implementations of one definition: on the same run they agree to round-off."""
    controller = bm.CONTROLLERS[name](PAPER_M)
    r = geosmc.simulate(controller, t_final=60.0)
    m = bm.run_metrics(r)
    mc = geosmc.monte_carlo(
        1,
        controller=controller,
        q0=TABLE1["q0"],
        inertia_spread=0.0,
        t_final=60.0,
        progress=False,
    )
    # Same loop, same samples: the times are samples of one grid; the sums run in the same
    # order (trapezoid per step), so a few EPS of the total.
    assert m["t_last_angle_above_2deg"] == mc["t_last_angle_above_2deg"][0]
    assert m["switches"] == mc["switches"][0]
    assert m["peak_tau"] == pytest.approx(mc["peak_tau"][0], rel=4 * EPS)
    assert m["energy_final"] == pytest.approx(mc["energy_final"][0], rel=4 * EPS)
    assert m["travel"] == pytest.approx(mc["travel"][0], rel=len(r.t) * EPS)
    # The angle, 2 atan2(‖q⃗_e‖, |q0,e|) on both sides: a few EPS relative.
    assert m["angle_final_deg"] == pytest.approx(mc["angle_final_deg"][0], rel=8 * EPS)


def test_the_angle_is_sign_free():
    """2 acos|q0,e| is 0 at q_e = ±1̄, 180° at q0,e = 0, the rotation angle of q_e or of
    −q_e, whichever is smaller, and exact for tiny angles (where acos loses half the digits)."""
    r = geosmc.simulate("gsmc", t_final=0.0)
    cases = [([1.0, 0, 0, 0], 0.0), ([-1.0, 0, 0, 0], 0.0), ([0, 1.0, 0, 0], 180.0)]
    for deg in (1e-7, 0.5, 30.0, 179.0):
        half = np.radians(deg) / 2
        for sign in (1.0, -1.0):
            cases.append((sign * np.array([np.cos(half), 0, np.sin(half), 0]), deg))
    for q_e, want in cases:
        got = angle_deg(dataclasses.replace(r, q_e=np.array([q_e])))[0]
        assert got == pytest.approx(want, rel=8 * EPS, abs=1e-12), (q_e, want)


def test_the_table_has_every_cell_and_metric(small):
    tables = small["tables"]
    assert list(tables) == [sc.name for sc in bm.SCENARIOS] + [bm.RANDOM_STARTS]
    for sc, cells in tables.items():
        assert list(cells) == PAIR, sc
        keys = {tuple(m) for m in cells.values()}
        assert len(keys) == 1, sc  # every controller reports the same metrics
        for c, m in cells.items():
            assert all(math.isfinite(v) for v in m.values()), (sc, c)
    assert small["meta"]["runs"] == 4 and small["meta"]["seed"] == 3
    assert small["meta"]["simulation_seconds"] > 0


@pytest.mark.slow
def test_a_run_is_deterministic_for_a_seed(small):
    again = bm.benchmark(None, controllers=PAIR, runs=4, seed=3, plots=False, progress=False)
    assert again["tables"] == small["tables"]
    other = bm.benchmark(None, controllers=PAIR, runs=4, seed=4, plots=False, progress=False)
    # The seed moves the noise and the random starts, nothing else.
    assert other["tables"]["table1"] == small["tables"]["table1"]
    assert other["tables"]["noise"] != small["tables"]["noise"]
    assert other["tables"][bm.RANDOM_STARTS] != small["tables"][bm.RANDOM_STARTS]


def test_the_scenarios_probe_what_they_say(small):
    """The benchmark's cells show the laws' documented differences."""
    t = small["tables"]
    # The GSMC drives q_e to +1̄ and so unwinds from q0,e = −0.9; the hybrid law does not:
    # it turns about 52° (0.9 rad) relative to the reference, the GSMC more than 300°.
    assert t["unwinding"]["hybrid_quaternion"]["travel"] < 1.1
    assert t["unwinding"]["gsmc"]["travel"] > 5.0
    # Only a law with a sign h switches, and only under noise from the 180° start.
    assert t["noise"]["gsmc"]["switches"] == 0
    assert t["noise"]["hybrid_quaternion"]["switches"] > 0
    assert t["table1"]["hybrid_quaternion"]["switches"] == 0
    # The torque limit holds: |τ_i| ≤ 0.05 N m, so ‖τ‖ ≤ 0.05 √3.
    for m in t["torque_limit"].values():
        assert m["peak_tau"] <= 0.05 * math.sqrt(3) * (1 + 4 * EPS)


def test_only_integral_action_rejects_the_disturbance():
    names = ["gsmc", "mrp_feedback", "mrp_feedback_ki"]
    run = importlib.import_module("geosmc.benchmark.run")
    cells = {c: run._cell(c, bm.SCENARIOS[4], 0)[0] for c in names}
    assert bm.SCENARIOS[4].name == "disturbance"
    # A constant disturbance leaves a proportional law a steady offset of degrees; the MRP
    # law with Ki = 0.01 removes it (measured 0.034° in the last 50 s of 300 s).
    assert cells["gsmc"]["angle_offset"] > 2.0
    assert cells["mrp_feedback"]["angle_offset"] > 2.0
    assert cells["mrp_feedback_ki"]["angle_offset"] < 0.1


def test_verdicts_rank_tie_and_place_the_gsmc():
    table = {
        "gsmc": {"peak_tau": 2.0, "switches": 0.0, "travel": 1.0},
        "a": {"peak_tau": 1.0, "switches": 0.0, "travel": 1.0},
        "b": {"peak_tau": 1.004, "switches": 3.0, "travel": 1.0},
        "c": {"peak_tau": 1.5, "switches": 0.2, "travel": 1.00001},
    }
    lines = bm.verdicts(table, ["peak_tau", "switches", "travel", "absent"])
    # 1.004 is within 0.5 % of 1.0: a tie; the runner-up is 50 % worse, the GSMC 100 %.
    assert lines[0] == ("lowest peak_tau: **a, b** 1 N m (next c 1.5, +50 %); GSMC 2, +100 %")
    # Counts differing by less than one switch tie; a zero best gives the difference.
    assert lines[1] == "lowest switches: **gsmc, a, c** 0 (next b 3, +3)"
    # All within the resolution of an angle travelled: one line saying so.
    assert lines[2] == "travel: all tie at 1 rad"
    assert len(lines) == 3  # a metric nobody reports gives no line


def test_markdown_has_a_table_and_verdicts_per_scenario(small):
    text = bm.markdown(small)
    for sc in small["tables"]:
        assert f"## {sc}: " in text
    # Headers come from geosmc.metrics.LABELS, with the run statistic for the random starts.
    assert header("t_last_angle_above_2deg_p99") == "last error angle >2° p99 (s)"
    assert "| " + header("travel") + " |" in text
    # Every table row has as many cells as its header.
    for block in text.split("\n\n"):
        rows = [r for r in block.splitlines() if r.startswith("| ")]
        if rows:
            widths = {r.replace("\\|", "").count("|") for r in rows}
            assert len(widths) == 1, block


@pytest.mark.slow
def test_files_figures_and_animation(tmp_path):
    from PIL import Image

    s = bm.benchmark(tmp_path, controllers=PAIR, runs=2, quick=True, progress=False)
    assert json.loads((tmp_path / "benchmark.json").read_text())["tables"] == s["tables"]
    assert (tmp_path / "benchmark.md").read_text() == bm.markdown(s)
    want = {f"bench_{sc.name}.png" for sc in bm.SCENARIOS}
    want |= {f"bench_metric_{k}.png" for k in s["tables"]["table1"]["gsmc"]}
    want |= {"bench_random_starts.png", "bench_unwinding.gif"}
    want |= {f"bench_wheels_{sc.name}.png" for sc in bm.SCENARIOS if "actuator" in sc.kwargs}
    assert {p.rsplit("/", 1)[-1] for p in s["figures"]} == want
    for name in want:
        assert (tmp_path / name).stat().st_size > 1000, name
    with Image.open(tmp_path / "bench_unwinding.gif") as gif:
        assert gif.n_frames == 30


def test_cli_writes_the_tables_and_prints_the_verdicts(tmp_path, capsys):
    out = tmp_path / "b"
    argv = ["benchmark", "--out", str(out), "--runs", "2", "--controllers", "gsmc,quaternion_pd"]
    assert main([*argv, "--no-plots", "--seed", "1"]) == 0
    printed = capsys.readouterr().out
    scenarios = len(bm.SCENARIOS) + 1  # and the random starts
    assert "unwinding:" in printed and f"2 controllers × {scenarios} scenarios" in printed
    summary = json.loads((out / "benchmark.json").read_text())
    assert summary["meta"]["controllers"] == ["gsmc", "quaternion_pd"]
    assert summary["meta"]["seed"] == 1 and summary["meta"]["runs"] == 2
    assert not list(out.glob("*.png"))


@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"controllers": ["gsmc", "nope"]}, ValueError, "controllers: must be distinct names"),
        ({"controllers": ["gsmc", "gsmc"]}, ValueError, "controllers: must be distinct names"),
        ({"controllers": []}, ValueError, "controllers: must be distinct names"),
        ({"controllers": "gsmc"}, ValueError, "controllers: must be a sequence of names"),
        ({"runs": 0}, ValueError, "runs: must be an integer >= 1"),
        ({"runs": 2.5}, TypeError, "runs: must be an integer"),
        ({"runs": True}, TypeError, "runs: must be an integer"),
        ({"seed": -1}, ValueError, "seed: must be an integer"),
    ],
)
def test_bad_arguments_name_themselves(kwargs, error, message):
    with pytest.raises(error, match=message):
        bm.benchmark(None, plots=False, progress=False, **kwargs)


def test_cli_rejects_an_unknown_controller(capsys):
    with pytest.raises(SystemExit) as e:
        main(["benchmark", "--controllers", "gsmc,nope", "--no-plots"])
    assert e.value.code == 2
    assert "controllers: must be distinct names" in capsys.readouterr().err


@pytest.mark.slow
def test_the_documented_tables_are_what_this_code_computes():
    """The benchmark page's single-run tables (seed 0; docs/benchmark.md, whose cells the
    README's headline and the controller pages show) are the output of this code, not a copy
    that can drift: every cell is recomputed here (the random starts' table needs the full 200
    runs and is not)."""
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "docs" / "benchmark.md").read_text()
    block = readme.split("<!-- benchmark overview: begin -->\n", 1)[1]
    block = block.split("<!-- benchmark overview: end -->", 1)[0]
    s = bm.benchmark(None, runs=1, seed=0, plots=False, progress=False)
    assert block.strip() == bm.overview(s).split("\nRandom starts", 1)[0].strip()
