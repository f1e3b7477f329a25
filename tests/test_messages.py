"""Errors and messages name the right thing, in one line, with a did-you-mean for a typo; the CLI's
usage errors and help."""

from __future__ import annotations

import copy
import inspect
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from strategies import PAPER_M

import geosmc
from geosmc.__main__ import main
from geosmc.controllers import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


def test_messages_name_the_right_thing():
    # A misspelt keyword says which function refused it and what it is close to.
    with pytest.raises(TypeError, match=r"^monte_carlo\(\).*'progres' \(did you mean 'progress'"):
        geosmc.monte_carlo(2, progres=False)
    with pytest.raises(TypeError, match=r"monte_carlo\(\) integrates Euler's equations only"):
        geosmc.monte_carlo(2, plant="lagrange", progress=False)
    # A tiny inertia is a valid one (it used to be "not positive definite").
    np.testing.assert_allclose(geosmc.RigidBody(1e-200 * np.eye(3)).inertia, 1e-200 * np.eye(3))
    # Gains that overflow float64 are named as such, not as "try a smaller dt".
    for kwargs in ({"lam": 1e308}, {"controller": "euclidean_smc", "lam": 1e308 * np.eye(4)}):
        kwargs = {"controller": "gsmc", **kwargs}
        with pytest.raises(geosmc.SimulationError, match="torque is not finite.*gains") as e:
            geosmc.simulate(t_final=0.01, **kwargs)
        assert "smaller dt" not in str(e.value)


def test_the_python_controller_cost_is_quoted_in_one_place():
    assert "µs" not in (geosmc.controllers.__doc__ or "")


def test_the_did_you_mean_doctest():
    import doctest

    from geosmc import _keywords

    assert doctest.testmod(_keywords).failed == 0


@pytest.mark.parametrize("name", list(REGISTRY))
def test_a_constructor_typo_gets_a_did_you_mean(name):
    cls = REGISTRY[name]
    keyword = list(inspect.signature(cls).parameters)[1]  # the first gain
    typo = keyword + "x"
    with pytest.raises(TypeError, match=rf"got an unexpected keyword argument '{typo}' \(did you"):
        cls(PAPER_M, **{typo: 1.0})
    assert cls(inertia=PAPER_M) == cls(PAPER_M)  # the model by name is still a keyword


def test_a_float32_dt_is_read_exactly_and_the_error_says_so():
    with pytest.raises(ValueError, match=r"is a float32 value, read exactly: pass the float64"):
        geosmc.simulate("gsmc", dt=np.float32(1e-3), t_final=1.0)
    # An off-grid float64 step that happens to be a float32 value (2**-10) gets no such hint.
    with pytest.raises(ValueError) as e:
        geosmc.simulate("gsmc", dt=2.0**-10, t_final=1.0001)
    assert "float32" not in str(e.value)
    # A float32 step that is exactly its decimal (0.5) is on the grid as given.
    assert len(geosmc.simulate("gsmc", dt=np.float32(0.5), t_final=1.0).t) == 3


def test_benchmark_checks_its_output_folder_first(tmp_path, monkeypatch):
    bench = sys.modules["geosmc.benchmark.run"]

    def no_simulation(*args, **kwargs):
        raise AssertionError("simulated before the output folder was checked")

    monkeypatch.setattr(bench, "_cells", no_simulation)
    (tmp_path / "file").write_text("")
    with pytest.raises(OSError):
        bench.benchmark(tmp_path / "file" / "out", quick=True, progress=False)


def test_the_controllers_option_takes_spaces_after_commas(monkeypatch, tmp_path):
    seen = {}

    def fake(out, **kwargs):
        seen.update(kwargs)
        raise ValueError("stop here")

    monkeypatch.setattr(sys.modules["geosmc.benchmark"], "benchmark", fake)
    with pytest.raises(SystemExit):
        main(["benchmark", "--controllers", "gsmc, quaternion_pd", "--out", str(tmp_path)])
    assert seen["controllers"] == ["gsmc", "quaternion_pd"]


def test_a_usage_error_is_one_line(capsys):
    with pytest.raises(SystemExit) as e:
        main(["benchmark", "--runs", "0"])
    err = capsys.readouterr().err
    assert e.value.code == 2 and err.count("\n") == 1 and "--runs" in err


def test_an_extreme_value_is_short_in_a_message():
    with pytest.raises(ValueError) as e:
        geosmc.GSMC(PAPER_M, m0=1e308)
    assert str(e.value).endswith("got 1e308") and len(str(e.value)) < 120


@pytest.mark.parametrize(
    "cls", [geosmc.SimulationResult, geosmc.SimulationBatch, geosmc.MonteCarloResult]
)
def test_load_of_a_file_that_is_not_npz_says_so(cls, tmp_path):
    (tmp_path / "notes.txt").write_text("not an archive")
    np.save(tmp_path / "one.npy", np.zeros(3))
    for path in (tmp_path / "notes.txt", tmp_path / "one.npy"):
        with pytest.raises(ValueError, match="not an .npz archive") as e:
            cls.load(path)
        assert "allow_pickle" not in str(e.value)


def test_an_executor_without_submit_is_named():
    with pytest.raises(TypeError, match="^executor: must be None, a concurrent.futures"):
        geosmc.monte_carlo(2, t_final=0.01, progress=False, executor=object())


def test_a_batch_compares_saves_loads_and_converts_by_value(tmp_path):
    q0 = np.array([[1.0, 0, 0, 0], [0.6, 0.8, 0, 0]])
    a = geosmc.simulate_batch("gsmc", q0=q0, t_final=0.01, record_every=1)
    b = geosmc.simulate_batch("gsmc", q0=q0, t_final=0.01, record_every=1)
    assert a is not b and a == b
    assert geosmc.SimulationBatch.load(a.save(tmp_path / "batch")) == a
    assert a != geosmc.simulate_batch("gsmc", q0=q0[::-1], t_final=0.01, record_every=1)
    frame = a.to_pandas()
    assert len(frame) == 2 * 11 and list(frame.columns[:3]) == ["run", "t", "q_0"]
    assert len(a[1].to_pandas()) == 11 and "omega_e_2" in a[1].to_pandas()


def test_a_batch_item_is_a_copy():
    batch = geosmc.simulate_batch("gsmc", q0=np.eye(4)[:2], t_final=0.01, record_every=1)
    run = batch[0]
    run.q[:] = 0.0
    assert batch.q[0].any()


def test_a_study_item_is_a_run():
    res = geosmc.monte_carlo(3, t_final=0.1, progress=False)
    run = res[-1]
    assert run["index"] == 2 and run["peak_tau"] == res["peak_tau"][2]
    np.testing.assert_array_equal(run["q0"], res["q0"][2])
    assert isinstance(run["converged"], bool)
    with pytest.raises(IndexError):
        res[3]
    with pytest.raises(TypeError):
        res[True]
    with pytest.raises(KeyError, match="not a metric or parameter"):
        res["nope"]


@pytest.mark.skipif(sys.platform == "win32", reason="resource is POSIX")
def test_a_gain_of_another_law_names_its_law():
    with pytest.raises(TypeError, match="got the keyword 'Ki', a gain of 'mrp_feedback', not of"):
        geosmc.simulate("gsmc", Ki=0.01, t_final=0.01)


def test_every_result_pickles_and_copies():
    results = [
        geosmc.simulate("gsmc", t_final=0.01),
        geosmc.simulate_batch("gsmc", q0=np.eye(4)[:2], t_final=0.01),
        geosmc.monte_carlo(2, t_final=0.01, progress=False),
    ]
    for r in results:
        assert pickle.loads(pickle.dumps(r)) == r and copy.deepcopy(r) == r


def test_a_halt_left_by_a_study_does_not_stop_a_batch():
    from geosmc import _core

    _core.halt_studies()
    try:
        b = geosmc.simulate_batch("gsmc", q0=np.eye(4)[:2], t_final=0.01)
        assert len(b) == 2
        # A study's chunk under the halt is not returned as if whole.
        with pytest.raises(KeyboardInterrupt, match="halted by halt_studies"):
            _core.monte_carlo(
                geosmc.GSMC(PAPER_M), start=0, stop=64, inertia=PAPER_M, omega_d=np.zeros(3)
            )
    finally:
        _core.resume_studies()


def test_a_bad_start_of_a_batch_is_found_before_any_run():
    calls = []

    class Counting(geosmc.Controller):
        def torque(self, q, omega, q_d, omega_d, omega_d_dot=None):
            calls.append(1)
            return np.zeros(3)

    q0 = np.tile([1.0, 0, 0, 0], (5000, 1))
    q0[4500] = np.nan
    with pytest.raises(ValueError, match=r"^q0\[4500\]: must be finite"):
        geosmc.simulate_batch(Counting(), q0=q0, t_final=0.01)
    assert not calls


def _cli(*argv: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "geosmc", *argv],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


@pytest.mark.parametrize(
    "argv",
    [
        ["reproduce", "--dt", "0"],
        ["reproduce", "--seed", "-1"],
        ["reproduce", "--t-final", "nan"],
        ["benchmark", "--runs", "0"],
        ["demo", "--dt", "-1"],
        ["reproduce", "--t-final", "0.0015", "--no-plots"],
    ],
)
def test_bad_options_are_one_line_usage_errors(argv, tmp_path):
    proc = _cli(*argv, "--out", str(tmp_path)) if argv[0] != "demo" else _cli(*argv)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith(("geosmc", "usage"))


def test_an_unwritable_out_is_a_usage_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    proc = _cli("reproduce", "--t-final", "1", "--no-plots", "--out", str(blocker / "x"))
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_a_short_run_says_why_the_claims_are_not_judged(tmp_path):
    assert main(["reproduce", "--t-final", "10", "--no-plots", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "summary.md").read_text()
    assert "| ideal | gsmc |" in text and "Not judged" in text and "60 s" in text


def test_every_option_has_help_and_the_version_is_printed(capsys):
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.strip() == f"geosmc {geosmc.__version__}"
    from geosmc.__main__ import _parser

    parser = _parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, p in sub.choices.items():
        assert p.description, name
        assert "exit codes" in (p.epilog or ""), name
        for action in p._actions:
            assert action.help, (name, action.dest)
