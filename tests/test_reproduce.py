"""geosmc.reproduce and the ``geosmc reproduce`` command: the §5 runs end to end (files,
summary, figures), and the claims of §5 judged from the metrics, not written in.

One full run with figures (~4 s, mostly matplotlib) is shared by the module.
"""

from __future__ import annotations

import copy
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from geosmc import metrics as mx
from geosmc import reproduce as rep
from geosmc import simulate
from geosmc.metrics import PAPER_CONTROLLERS as CONTROLLERS
from geosmc.simulation import SCENARIOS, SimulationResult

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
FIGURES = ("fig1_ideal.png", "fig2_sliding.png", "fig3_uncertain.png", "fig4_noisy.png")
# ideal ×6 (three time claims, each by a level and by the 2 % band), torque/energy per
# scenario, ±30 %, noisy ×4
N_CLAIMS = 6 + len(SCENARIOS) + 2 + 4

pytest.importorskip("matplotlib")


@pytest.fixture(scope="module")
def full_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    summary = rep.reproduce(out, verbose=False)
    return out, summary


# ----------------------------------------------------------------------------- end to end


def test_reproduce_writes_the_summaries_and_the_four_figures(full_run):
    out, _ = full_run
    for name in ("summary.json", "summary.md", *FIGURES):
        path = out / name
        assert path.is_file(), name
        assert path.stat().st_size > 0, name
    for name in FIGURES:
        with open(out / name, "rb") as f:
            assert f.read(8) == PNG_MAGIC, name


def test_summary_json_has_every_metric_and_the_claims(full_run):
    out, summary = full_run
    on_disk = json.loads((out / "summary.json").read_text())
    assert on_disk == json.loads(json.dumps(summary))  # what reproduce returned
    assert on_disk["meta"]["t_final"] == 100.0 and on_disk["meta"]["dt"] == 1e-3
    assert on_disk["meta"]["seed"] == 0
    m = on_disk["metrics"]
    assert set(m) == set(SCENARIOS)
    for sc in SCENARIOS:
        assert set(m[sc]) == set(CONTROLLERS), sc
        for c in CONTROLLERS:
            x = m[sc][c]
            for key in (
                "q_err_at_50s",
                "q_err_final",
                "t_last_q_err_above_0.05",
                "t_last_q_err_above_0.01",
                "t_last_s_above_0.01",
                "peak_s",
                "peak_tau",
                "energy_final",
                "steady_q_err_p99",
                "steady_s_measured_max",
            ):
                assert isinstance(x[key], float) and np.isfinite(x[key]), (sc, c, key)
    claims = on_disk["claims"]
    assert len(claims) == N_CLAIMS
    assert len({cl["text"] for cl in claims}) == N_CLAIMS
    for cl in claims:
        assert set(cl) == {"text", "criterion", "held", "evidence"}
        assert isinstance(cl["held"], bool)
        assert cl["text"] and cl["criterion"] and cl["evidence"]


def test_summary_metrics_are_the_runs_metrics(full_run):
    """The numbers in summary.json are metrics() of simulate() with the same settings."""
    _, summary = full_run
    for sc in ("ideal", "noisy"):
        for c in CONTROLLERS:
            assert summary["metrics"][sc][c] == mx.run_metrics(simulate(c, sc)), (sc, c)


def test_summary_md_mentions_every_claim_and_its_verdict(full_run):
    out, summary = full_run
    md = (out / "summary.md").read_text()
    for cl in summary["claims"]:
        assert cl["text"] in md
        row = next(line for line in md.splitlines() if line.startswith(f"| {cl['text']} |"))
        assert ("**not held**" in row) == (not cl["held"])
    held = sum(cl["held"] for cl in summary["claims"])
    assert f"{held} of {N_CLAIMS} claims held" in md
    for sc in SCENARIOS:
        for c in CONTROLLERS:
            assert f"| {sc} | {c} |" in md
    assert "reconstruction" in md  # the baseline is labelled as such (docs/decisions.md)


def _check_cli_output(stdout: str, out: Path) -> None:
    for name in ("summary.json", "summary.md"):
        assert f"wrote {out / name}" in stdout, stdout
        assert (out / name).is_file()
    for name in FIGURES:
        assert name not in stdout
        assert not (out / name).exists()
    assert "simulated 8 runs" in stdout
    summary = json.loads((out / "summary.json").read_text())
    for cl in summary["claims"]:
        assert cl["text"] in stdout


def test_console_script_reproduce_no_plots(tmp_path):
    exe = shutil.which("geosmc")
    if exe is None:
        exe_dir = Path(sys.executable).parent
        candidate = exe_dir / "geosmc"
        if not candidate.exists():
            pytest.skip("the geosmc console script is not installed")
        exe = str(candidate)
    out = tmp_path / "cli"
    proc = subprocess.run(
        [exe, "reproduce", "--out", str(out), "--no-plots"],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    _check_cli_output(proc.stdout, out)


def test_python_dash_m_geosmc_reproduce(tmp_path):
    out = tmp_path / "module"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "geosmc",
            "reproduce",
            "--out",
            str(out),
            "--no-plots",
            "--seed",
            "3",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    _check_cli_output(proc.stdout, out)
    assert json.loads((out / "summary.json").read_text())["meta"]["seed"] == 3


def test_cli_requires_a_command():
    proc = subprocess.run(
        [sys.executable, "-m", "geosmc"], capture_output=True, text=True, timeout=60, check=False
    )
    assert proc.returncode != 0
    assert "reproduce" in proc.stderr


# ----------------------------------------------------------------------------- metrics


def test_last_time_above_and_value_at():
    t = np.arange(6, dtype=float)
    x = np.array([5.0, 3.0, 0.5, 2.0, 0.1, 0.0])
    assert mx.last_time_above(t, x, 1.0) == 3.0
    assert mx.last_time_above(t, x, 0.05) == 4.0
    assert mx.last_time_above(t, x, 10.0) == 0.0  # never
    assert mx.value_at(t, x, 2.2) == 0.5
    assert mx.value_at(t, x, 5.4) == 0.0  # within half a sample of the end
    # Beyond the record there is no value (a 10 s run has no "value at 50 s").
    assert np.isnan(mx.value_at(t, x, 100.0))


def _result(t: np.ndarray, q_err: np.ndarray, s_norm: np.ndarray, tau_norm: np.ndarray):
    n = len(t)
    zeros4 = np.zeros((n, 4))
    s = zeros4.copy()
    s[:, 0] = s_norm
    tau = np.zeros((n, 3))
    tau[:, 2] = tau_norm
    return SimulationResult(
        controller="gsmc",
        scenario="ideal",
        t=t,
        q=zeros4,
        omega=np.zeros((n, 3)),
        q_d=zeros4,
        omega_d=np.zeros((n, 3)),
        tau=tau,
        s=s,
        s_measured=2.0 * s,
        h=None,
        q_e=zeros4,
        omega_e=np.zeros((n, 3)),
        q_err=q_err,
        q_err_measured=q_err + 1.0,
        energy=np.linspace(0.0, 7.0, n),
    )


def test_metrics_of_a_constructed_record():
    t = np.linspace(0.0, 100.0, 1001)
    q_err = np.exp(-t / 10.0)  # crosses 0.05 at 10 ln 20 = 29.96 s, 0.01 at 46.05 s
    s_norm = np.where(t < 12.0, 1.0, 0.0)
    tau_norm = np.ones_like(t)
    tau_norm[300] = 4.0
    m = mx.run_metrics(_result(t, q_err, s_norm, tau_norm))
    assert m["q_err_at_50s"] == pytest.approx(np.exp(-5.0))
    assert m["q_err_final"] == q_err[-1]
    assert m["t_last_q_err_above_0.05"] == pytest.approx(29.9, abs=1e-12)
    assert m["t_last_q_err_above_0.01"] == pytest.approx(46.0, abs=1e-12)
    assert m["t_last_s_above_0.01"] == pytest.approx(11.9, abs=1e-12)
    assert m["peak_s"] == 1.0 and m["peak_tau"] == 4.0 and m["energy_final"] == 7.0
    steady = t >= mx.STEADY_FROM
    assert m["steady_q_err_max"] == q_err[steady].max()
    assert m["steady_q_err_median"] == pytest.approx(np.median(q_err[steady]))
    assert m["steady_q_err_measured_max"] == pytest.approx(q_err[steady].max() + 1.0)
    assert m["steady_s_max"] == 0.0 and m["steady_s_measured_max"] == 0.0
    # Without a steady window (t < 60 s) no steady keys are produced.
    short = mx.run_metrics(_result(t[:500], q_err[:500], s_norm[:500], tau_norm[:500]))
    assert not any(k.startswith("steady_") for k in short)


# ----------------------------------------------------------------------------- judge


def _holding_metrics() -> dict:
    """Numbers for which every claim of §5 holds (GSMC better, all converged, noise inside
    the bands)."""
    keys = mx.run_metrics(simulate("gsmc", "noisy", t_final=61.0, record_every=100)).keys()
    g = dict.fromkeys(keys, 0.0)
    g.update(
        {
            "t_last_q_err_above_0.05": 30.0,
            "t_last_q_err_above_0.01": 40.0,
            "t_settle_2pct_q_err": 35.0,
            "t_last_s_above_0.01": 10.0,
            "t_settle_2pct_s": 12.0,
            "peak_s": 1.0,
            "peak_tau": 1.0,
            "energy_final": 1.0,
            "q_err_final": 1e-3,
            "steady_q_err_p99": 0.05,
            "steady_q_err_measured_p99": 0.05,
            "steady_s_p99": 0.02,
            "steady_s_measured_p99": 0.02,
        }
    )
    b = dict(g)
    b.update(
        {
            "t_last_q_err_above_0.05": 45.0,
            "t_last_q_err_above_0.01": 50.0,
            "t_settle_2pct_q_err": 45.0,
            "t_last_s_above_0.01": 40.0,
            "t_settle_2pct_s": 39.0,
            "peak_s": 2.0,
            "peak_tau": 2.0,
            "energy_final": 2.0,
        }
    )
    return {sc: {"gsmc": dict(g), "euclidean_smc": dict(b)} for sc in SCENARIOS}


def test_judge_all_hold_for_holding_numbers():
    claims = mx.judge(_holding_metrics())
    assert len(claims) == N_CLAIMS
    assert all(cl.held for cl in claims), [cl.text for cl in claims if not cl.held]


# (scenario, controller, key, new value, a phrase of the one claim that must flip)
FLIPS = [
    ("ideal", "gsmc", "t_last_q_err_above_0.05", 60.0, "both controllers converge by about 50"),
    ("ideal", "euclidean_smc", "t_last_q_err_above_0.05", 56.0, "converge by about 50"),
    ("ideal", "gsmc", "t_last_s_above_0.01", 17.0, "GSMC settles ‖s‖ by about 15"),
    ("ideal", "euclidean_smc", "t_last_s_above_0.01", 30.0, "baseline settles ‖s0‖"),
    ("ideal", "euclidean_smc", "t_last_s_above_0.01", 44.5, "baseline settles ‖s0‖"),
    ("ideal", "gsmc", "t_settle_2pct_q_err", 56.0, "about 50 s [2 % band]"),
    ("ideal", "gsmc", "t_settle_2pct_s", 16.6, "‖s‖ by about 15 s [2 % band]"),
    ("ideal", "euclidean_smc", "t_settle_2pct_s", 35.0, "later than the GSMC [2 % band]"),
    ("ideal", "gsmc", "peak_tau", 3.0, "Ideal case: the GSMC needs a lower peak torque"),
    ("ideal", "gsmc", "energy_final", 2.5, "Ideal case: the GSMC needs a lower peak torque"),
    ("uncertain_plus", "euclidean_smc", "energy_final", 0.5, "M̂ = 1.3 M: the GSMC needs"),
    ("uncertain_minus", "gsmc", "peak_tau", 2.0, "M̂ = 0.7 M: the GSMC needs"),
    ("noisy", "euclidean_smc", "peak_tau", 0.9, "Noisy case: the GSMC needs"),
    ("uncertain_plus", "gsmc", "q_err_final", 0.02, "M̂ = 1.3 M: both controllers converge"),
    ("uncertain_minus", "euclidean_smc", "q_err_final", 0.011, "M̂ = 0.7 M: both controllers"),
    ("noisy", "gsmc", "steady_q_err_p99", 0.11, "0.1] in steady state (evaluated from the true"),
    (
        "noisy",
        "euclidean_smc",
        "steady_q_err_measured_p99",
        0.2,
        "0.1] in steady state (evaluated from the meas",
    ),
    (
        "noisy",
        "euclidean_smc",
        "steady_s_p99",
        0.06,
        "0.05] in steady state (evaluated from the true",
    ),
    (
        "noisy",
        "gsmc",
        "steady_s_measured_p99",
        0.051,
        "0.05] in steady state (evaluated from the meas",
    ),
]


@pytest.mark.parametrize(("scenario", "controller", "key", "value", "phrase"), FLIPS)
def test_judge_flips_exactly_the_claim_whose_numbers_change(
    scenario, controller, key, value, phrase
):
    base = _holding_metrics()
    m = copy.deepcopy(base)
    m[scenario][controller][key] = value
    before = {cl.text: cl.held for cl in mx.judge(base)}
    after = {cl.text: cl.held for cl in mx.judge(m)}
    changed = [text for text in before if before[text] != after[text]]
    assert len(changed) == 1 and phrase in changed[0], changed
    assert after[changed[0]] is False


@pytest.mark.parametrize(
    ("key", "value"), [("t_last_q_err_above_0.05", 55.0), ("t_last_s_above_0.01", 16.5)]
)
def test_judge_about_allows_ten_percent(key, value):
    m = _holding_metrics()
    m["ideal"]["gsmc"][key] = value
    assert all(cl.held for cl in mx.judge(m))


def test_judge_evidence_reports_the_numbers():
    m = _holding_metrics()
    m["ideal"]["gsmc"]["peak_tau"] = 0.123456
    claim = next(cl for cl in mx.judge(m) if cl.text.startswith("Ideal case: the GSMC needs"))
    assert "0.123" in claim.evidence


@pytest.mark.parametrize("factor", [0.5, 2.0])
def test_reproduce_judges_the_computed_metrics(tmp_path, monkeypatch, factor):
    """reproduce() feeds what metrics() returns to judge(): scaling the GSMC's final energy
    relative to the baseline's decides the four energy claims in summary.json."""
    real = mx.run_metrics

    def scaled(r):
        m = real(r)
        m["energy_final"] = float(factor if r.controller == "gsmc" else 1.0)
        return m

    monkeypatch.setattr(mx, "run_metrics", scaled)
    summary = rep.reproduce(tmp_path, plots=False, verbose=False)
    energy_claims = [cl for cl in summary["claims"] if "less energy" in cl["text"]]
    assert len(energy_claims) == len(SCENARIOS)
    for cl in energy_claims:
        if factor > 1.0:
            assert cl["held"] is False
    for sc in SCENARIOS:
        assert summary["metrics"][sc]["gsmc"]["energy_final"] == factor
    on_disk = json.loads((tmp_path / "summary.json").read_text())
    assert [cl["held"] for cl in on_disk["claims"]] == [cl["held"] for cl in summary["claims"]]
    if factor < 1.0:
        # Then the energy part holds, and the claim's verdict is the peak-torque comparison.
        for cl, sc in zip(energy_claims, SCENARIOS, strict=True):
            peaks = summary["metrics"][sc]
            assert cl["held"] == (peaks["gsmc"]["peak_tau"] < peaks["euclidean_smc"]["peak_tau"])


def test_reproduce_verbose_prints_what_it_wrote(tmp_path, capsys):
    rep.reproduce(tmp_path, plots=False, verbose=True)
    printed = capsys.readouterr().out
    assert f"wrote {tmp_path / 'summary.json'}" in printed
    assert f"wrote {tmp_path / 'summary.md'}" in printed
    assert printed.count("[held]") + printed.count("[NOT HELD]") == N_CLAIMS
