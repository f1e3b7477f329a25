"""What a hostile new user found (issue "Hardening and release"), one section per item: each
test failed before the change that it comes with."""

from __future__ import annotations

import copy
import math
import os
import pickle
import signal
import subprocess
import sys
import threading
import time
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from helpers import LAW_CASES, SlowArray, errors_in_threads, expect_error, same_state
from strategies import PAPER_M

import geosmc
from geosmc import dynamics, lie
from geosmc.__main__ import main
from geosmc.monte_carlo import MonteCarloResult
from geosmc.plots import moving_rms, panels
from geosmc.simulation import SimulationResult

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])

# ----------------------------------------------------------------------------- 1. Ctrl-C


class Zero:
    """A Python controller: τ = 0."""

    def torque(self, q, omega, q_d, omega_d, omega_d_dot=None):
        return np.zeros(3)


#: Long calls (tens of seconds or more) and what each is.
LONG_CALLS = {
    "simulate": lambda: geosmc.simulate("gsmc", t_final=1e5, record_every=10000),
    "simulate-python-controller": lambda: geosmc.simulate(Zero(), t_final=1e5, record_every=100000),
    "monte_carlo-one-chunk": lambda: geosmc.monte_carlo(2000, chunk_size=2000, progress=False),
    "monte_carlo-chunks": lambda: geosmc.monte_carlo(2000, chunk_size=100, progress=False),
}


def _interrupted_after(call, delay: float = 0.3) -> float:
    """Sends SIGINT to this process ``delay`` s into ``call``; returns the seconds from the
    signal to the KeyboardInterrupt."""
    sent: list[float] = []

    def fire():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    # A process started in the background by a shell without job control (`cmd &` in a
    # script) inherits SIGINT ignored, and Python then installs no handler: Ctrl-C would do
    # nothing there whatever geosmc does. The test needs Python's own handler.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(delay, fire)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            call()
        return time.perf_counter() - sent[0]
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to self is POSIX")
@pytest.mark.parametrize("name", list(LONG_CALLS))
def test_a_long_call_stops_within_half_a_second_of_ctrl_c(name):
    """It used to run to its end (45.7 s for this simulate, 78.5 s for this study)."""
    before = threading.active_count()
    assert _interrupted_after(LONG_CALLS[name]) < 0.5
    assert threading.active_count() == before  # nothing left running


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to self is POSIX")
def test_ctrl_c_on_an_executor_cancels_and_halts_its_chunks():
    """Pending chunks are cancelled and the running ones stop (they run on worker threads,
    where no signal arrives): the pool is idle at once, and the next study runs normally."""
    with ThreadPoolExecutor(2) as pool:
        call = lambda: geosmc.monte_carlo(  # noqa: E731
            2000, chunk_size=100, progress=False, executor=pool
        )
        assert _interrupted_after(call) < 0.5
        started = time.perf_counter()
        pool.submit(lambda: None).result(timeout=5)  # a free worker within a step's time
        assert time.perf_counter() - started < 0.5
        res = geosmc.monte_carlo(4, t_final=1.0, progress=False, executor=pool)
        assert res.failed == 0


# ----------------------------------------------------------------------------- 2. threads


def test_shared_objects_take_python_array_likes_from_many_threads():
    """8 threads on one RigidBody, TrackingError and the lie maps, with inputs whose
    __array__ is Python code (pandas/xarray style): no borrow error, the same numbers. (The
    controllers' version is in test_contract.py.)"""
    body = geosmc.RigidBody(PAPER_M)
    err = dynamics.tracking_error(QUAT, [0.1, 0.0, 0.0], [1, 0, 0, 0], [0, 0, 0.1], PAPER_M)
    q, w, tau = SlowArray(QUAT), SlowArray([0.1, -0.2, 0.3]), SlowArray([0.0, 0.0, 0.01])
    want = body.step(QUAT, [0.1, -0.2, 0.3], [0.0, 0.0, 0.01], 1e-3)

    def work():
        for _ in range(100):
            got = body.step(q, w, tau, 1e-3)
            assert all(np.array_equal(a, b) for a, b in zip(got, want, strict=True))
            _ = err.q_e, err.tau_c, lie.qmul(q, q), lie.rotation(q)

    errors = errors_in_threads(work)
    assert not errors, errors[:3]


def test_every_class_documents_its_thread_safety():
    for cls in (geosmc.RigidBody, dynamics.TrackingError, geosmc.Controller):
        assert "thread" in (cls.__doc__ or "").lower(), cls


# ----------------------------------------------------------------------------- 3. pickle


def _round_trips(obj):
    return [pickle.loads(pickle.dumps(obj)), copy.copy(obj), copy.deepcopy(obj)]


def test_rigid_body_and_tracking_error_pickle_and_copy():
    body = geosmc.RigidBody(PAPER_M)
    err = dynamics.tracking_error(QUAT, [0.1, 0.0, 0.0], [1, 0, 0, 0], [0, 0, 0.1], PAPER_M)
    for b in _round_trips(body):
        assert type(b) is geosmc.RigidBody
        np.testing.assert_array_equal(b.inertia, body.inertia)
        np.testing.assert_array_equal(
            b.step(QUAT, [0, 0, 1.0], [0, 0, 0], 1e-3)[0],
            body.step(QUAT, [0, 0, 1.0], [0, 0, 0], 1e-3)[0],
        )
    for e in _round_trips(err):
        for field in ("q_e", "omega_e", "qdot_e", "p_e", "w_r", "tau_c"):
            np.testing.assert_array_equal(getattr(e, field), getattr(err, field), field)


@pytest.mark.parametrize("case", LAW_CASES)
def test_every_controller_pickles_with_its_state(case):
    c = LAW_CASES[case](PAPER_M)
    for _ in range(3):  # move the internal state (a sign, an integral) off its reset value
        c.torque([-0.9, 0.3, 0.3, 0.1], [0.1, 0, 0], [1, 0, 0, 0], [0, 0, 0.1], t=0.5)
    for d in _round_trips(c):
        assert d == c and same_state(d.state, c.state) and d is not c


def test_errors_and_results_pickle():
    e = geosmc.SimulationError("message", 3, 0.003)
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is geosmc.SimulationError and back.args == e.args
    r = geosmc.simulate("gsmc", t_final=0.01)
    m = geosmc.monte_carlo(2, t_final=0.01, progress=False)
    for obj in (r, m):
        for b in _round_trips(obj):
            assert b == obj


# ----------------------------------------------------------------------------- 4. time grid
# (the refusal of t_final off the grid and the always-recorded last sample are in
# test_simulate_record.py; monte_carlo follows the same rule)


def test_monte_carlo_refuses_a_t_final_off_the_grid():
    expect_error(lambda: geosmc.monte_carlo(2, t_final=0.0015, progress=False), "t_final")
    expect_error(lambda: geosmc.monte_carlo(2, t_final=1.0, dt=3.0, progress=False), "t_final")


def test_the_last_sample_is_recorded_whatever_record_every():
    r = geosmc.simulate("gsmc", t_final=1.5, record_every=1000)
    np.testing.assert_array_equal(r.t, [0.0, 1.0, 1.5])


# ----------------------------------------------------------------------------- 5. divergence


def test_diverged_runs_warn_count_and_can_raise():
    with pytest.warns(RuntimeWarning, match=r"6 of 6 runs became non-finite; the first is run 0"):
        res = geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False)
    assert res.failed == 6
    with pytest.raises(geosmc.SimulationError, match="6 of 6 runs"):
        geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False, errors="raise")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = geosmc.monte_carlo(6, dt=5.0, t_final=200.0, progress=False, errors="ignore")
        assert quiet.failed == 6
        fine = geosmc.monte_carlo(3, t_final=1.0, progress=False)  # no warning when all finite
        assert fine.failed == 0
    expect_error(lambda: geosmc.monte_carlo(2, errors="loud", progress=False), "errors")


# ----------------------------------------------------------------------------- 6. results


def test_simulation_results_compare_and_round_trip(tmp_path):
    a = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=1)
    b = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=1)
    c = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=2)
    assert a == b and a != c  # used to raise ValueError (dataclass == on arrays)
    assert a.allclose(b) and not a.allclose(c)
    nudged = SimulationResult(**{**a.to_dict(), "q": a.q * (1 + 1e-12)})
    assert nudged != a and nudged.allclose(a, rtol=1e-9)
    with pytest.raises(TypeError):
        hash(a)
    # load takes the path save was given (save("x") writes x.npz).
    written = a.save(tmp_path / "run")
    assert written == tmp_path / "run.npz"
    assert SimulationResult.load(tmp_path / "run") == a
    assert SimulationResult.load(written) == a


def _tampered(tmp_path, result, **changes):
    arrays = {k: v for k, v in result.to_dict().items() if v is not None}
    arrays.update(changes)
    arrays = {k: v for k, v in arrays.items() if v is not None}
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    return path


def test_load_checks_what_it_reads(tmp_path):
    r = geosmc.simulate("gsmc", t_final=0.01)
    bad = {
        "missing arrays": {"q": None},
        "unknown arrays": {"extra": np.zeros(3)},
        r"q must have shape \(11, 4\)": {"q": np.zeros((11, 3))},
        "q must be float64": {"q": r.q.astype(np.float32)},
        "tau must be finite": {"tau": np.full_like(r.tau, np.inf)},
        "controller must be a string": {"controller": np.zeros(2)},
    }
    for message, change in bad.items():
        path = _tampered(tmp_path, r, **change)
        with pytest.raises(ValueError, match=message):
            SimulationResult.load(path)
    # NaN is allowed only where a column is optional (rows without a value).
    with_nan = r.s.copy()
    with_nan[0] = np.nan
    assert np.isnan(SimulationResult.load(_tampered(tmp_path, r, s=with_nan)).s[0]).all()


def test_monte_carlo_results_save_load_and_to_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    res = geosmc.monte_carlo(3, t_final=1.0, progress=False, omega0_max=0.5)
    assert MonteCarloResult.load(res.save(tmp_path / "study")) == res
    assert MonteCarloResult.load(tmp_path / "study") == res
    np.savez(tmp_path / "bad.npz", controller="gsmc", scenario="ideal", tol=1e-3, index=[0])
    with pytest.raises(ValueError, match="not a geosmc MonteCarloResult"):
        MonteCarloResult.load(tmp_path / "bad.npz")
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 3
    assert {"q_err_final", "converged", "q0_3", "inertia_model_2_2"} <= set(df.columns)
    np.testing.assert_array_equal(df["q0_1"], res["q0"][:, 1])


# ----------------------------------------------------------------------------- 7. numbers

M = PAPER_M
#: Every real scalar parameter of the public entry points: (call with the value x, a valid x).
REALS = {
    # A binary fraction, so that float32 holds it exactly and t_final stays on its grid.
    "simulate-dt": (lambda x: geosmc.simulate("gsmc", t_final=2**-5, dt=x), 2**-10),
    "simulate-t_final": (lambda x: geosmc.simulate("gsmc", t_final=x), 1.0),
    "simulate-omega_d_frequency": (
        lambda x: geosmc.simulate(
            "gsmc", t_final=0.01, omega_d_amplitude=[0.01, 0, 0], omega_d_frequency=x
        ),
        1.0,
    ),
    "simulate-tau_max": (lambda x: geosmc.simulate("gsmc", t_final=0.01, tau_max=x), 1.0),
    "simulate-inertia_scale": (
        lambda x: geosmc.simulate("gsmc", t_final=0.01, inertia_scale=x),
        1.0,
    ),
    "simulate-lam": (lambda x: geosmc.simulate("gsmc", t_final=0.01, lam=x), 1.0),
    "monte_carlo-tol": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, tol=x, progress=False),
        1.0,
    ),
    "monte_carlo-inertia_spread": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, inertia_spread=x, progress=False),
        0.25,
    ),
    "monte_carlo-omega0_max": (
        lambda x: geosmc.monte_carlo(1, t_final=0.01, omega0_max=x, progress=False),
        1.0,
    ),
    "GSMC-m0": (lambda x: geosmc.GSMC(M, m0=x), 6.0),
    "GSMC-lam": (lambda x: geosmc.GSMC(M, lam=x), 1.0),
    "GSMC-hysteresis": (lambda x: geosmc.GSMC(M, sign_mode="hysteresis", hysteresis=x), 0.25),
    "EuclideanSMC-m0": (lambda x: geosmc.EuclideanSMC(M, m0=x), 6.0),
    "QuaternionPD-k_p": (lambda x: geosmc.QuaternionPD(M, k_p=x), 1.0),
    "HybridQuaternion-delta": (lambda x: geosmc.HybridQuaternion(M, delta=x), 0.25),
    "GeometricSO3-k_R": (lambda x: geosmc.GeometricSO3(M, k_R=x), 1.0),
    "MRPFeedback-K": (lambda x: geosmc.MRPFeedback(M, K=x), 1.0),
    "MRPFeedback-Ki": (lambda x: geosmc.MRPFeedback(M, Ki=x), 1.0),
    "MRPFeedback-integral_limit": (
        lambda x: geosmc.MRPFeedback(M, Ki=0.1, integral_limit=x),
        1.0,
    ),
    "torque-t": (
        lambda x: geosmc.GSMC(M).torque(QUAT, [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], t=x),
        1.0,
    ),
    "RigidBody.step-dt": (
        lambda x: geosmc.RigidBody(M).step(QUAT, [0, 0, 0], [0, 0, 0], x),
        1.0,
    ),
    "tangent_mul-lam": (
        lambda x: lie.tangent_mul((QUAT, np.zeros(4)), (QUAT, np.zeros(4)), x),
        1.0,
    ),
    "sliding_variable-lam": (lambda x: lie.sliding_variable((QUAT, np.zeros(4)), x), 1.0),
    "tracking_error-lam": (
        lambda x: dynamics.tracking_error(QUAT, [0, 0, 0], [1, 0, 0, 0], [0, 0, 0], M, lam=x),
        1.0,
    ),
    "inertia_matrix-m0": (lambda x: dynamics.inertia_matrix(QUAT, M, x), 6.0),
    "coriolis_matrix-m0": (lambda x: dynamics.coriolis_matrix(QUAT, np.zeros(4), M, x), 6.0),
    "lagrange_qddot-m0": (
        lambda x: dynamics.lagrange_qddot(QUAT, np.zeros(4), [0, 0, 0], M, x),
        6.0,
    ),
}

#: Every integer parameter: (id, call with the value n ≥ 1).
COUNTS = {
    "simulate-seed": lambda n: geosmc.simulate("gsmc", "noisy", t_final=0.01, seed=n),
    "simulate-record_every": lambda n: geosmc.simulate("gsmc", t_final=0.01, record_every=n),
    "monte_carlo-runs": lambda n: geosmc.monte_carlo(n, t_final=0.01, progress=False),
    "monte_carlo-seed": lambda n: geosmc.monte_carlo(1, t_final=0.01, seed=n, progress=False),
    "monte_carlo-threads": lambda n: geosmc.monte_carlo(1, t_final=0.01, threads=n, progress=False),
    "monte_carlo-chunk_size": lambda n: geosmc.monte_carlo(
        2, t_final=0.01, chunk_size=n, progress=False
    ),
    "benchmark-runs": lambda n: geosmc.benchmark(
        None, controllers=["gsmc"], runs=n, plots=False, progress=False
    )["tables"]["random_starts"],
}


def _param(key: str) -> str:
    return key.rsplit("-", 1)[1]


def _same(a, b) -> bool:
    if isinstance(a, tuple | list):
        return all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b)
    if isinstance(a, SimulationResult | MonteCarloResult | geosmc.Controller):
        return a == b
    if isinstance(a, dict):
        return a.keys() == b.keys()
    return True


@pytest.mark.parametrize("key", list(REALS))
def test_reals_take_numpy_scalars_and_refuse_bools_and_strings(key):
    """One rule everywhere: numpy integer and float scalars work like Python numbers; a bool
    and a string are refused with an error naming the argument (also on Python 3.10, where
    pyo3's note naming it does not exist)."""
    (call, good), name = REALS[key], _param(key)
    plain = call(good)
    assert _same(call(np.float64(good)), plain)
    call(np.float32(good))  # accepted (as float32's value, the nearest to good)
    if float(good).is_integer():
        assert _same(call(np.int64(good)), call(int(good)))
    for bad in (True, np.True_, str(good), [good]):
        with pytest.raises(TypeError, match=rf"^{name}: must be a real number"):
            call(bad)


@pytest.mark.parametrize("key", list(COUNTS))
def test_integers_take_numpy_integers_and_refuse_bools_floats_and_strings(key):
    call, name = COUNTS[key], _param(key)
    assert _same(call(np.int64(1)), call(1))
    for bad in (True, 1.0, "1", np.float64(1.0)):
        with pytest.raises(TypeError, match=rf"^{name}: must be an integer"):
            call(bad)


def test_a_string_is_never_parsed():
    for noise in ("0.1", ("0.1", "0.1")):
        expect_error(lambda n=noise: geosmc.simulate("gsmc", t_final=0.01, noise=n), "noise")


# ----------------------------------------------------------------------------- 8. messages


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


# ----------------------------------------------------------------------------- 9. physics


def test_an_inertia_no_rigid_body_has_is_refused():
    for m in (np.diag([1.0, 1.0, 3.0]), np.diag([10.0, 1.0, 1.0])):
        with pytest.raises(
            ValueError,
            match=r"^inertia: must be a rigid body's inertia.*"
            r"triangle inequality",
        ):
            geosmc.RigidBody(m)
        expect_error(lambda m=m: geosmc.GSMC(m), "inertia")
        expect_error(lambda m=m: geosmc.simulate("gsmc", inertia=m, t_final=0.01), "inertia")
    geosmc.RigidBody(np.diag([1.0, 2.0, 3.0]))  # a flat plate: equality is physical


def test_threads_are_capped():
    expect_error(lambda: geosmc.monte_carlo(4, threads=3000, progress=False), "threads")
    res = geosmc.monte_carlo(4, threads=256, t_final=0.01, progress=False)
    assert len(res) == 4


# ----------------------------------------------------------------------------- 10. CLI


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


# ----------------------------------------------------------------------------- 12. Fig. 4(c)


def test_fig4c_shows_a_moving_rms_of_the_torque():
    t = np.arange(0, 10, 1e-3)
    x = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)  # ±1 every sample
    np.testing.assert_allclose(moving_rms(t, x), 1.0)
    ramp = moving_rms(t, t)
    assert abs(ramp[5000] - math.sqrt(np.mean(t[4500:5500] ** 2))) < 1e-12
    r = geosmc.simulate("euclidean_smc", "noisy", t_final=20.0, seed=0)
    raw, shown = panels(False)[2][2](r), panels(True)[2][2](r)
    # The raw ‖τ‖ jumps by the noise every sample; what Fig. 4(c) plots is smooth.
    assert np.abs(np.diff(shown)).max() < 0.02 * np.abs(np.diff(raw)).max()


# ----------------------------------------------------------------------------- 13, 14. release


def test_the_release_check_knows_a_shippable_wheel():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import check_dist
    finally:
        sys.path.pop(0)
    good = "geosmc-0.1.0-cp310-abi3-manylinux2014_x86_64.manylinux_2_17_x86_64.whl"
    assert check_dist.WHEEL.fullmatch(good)
    for bad in (
        "geosmc-0.1.0-cp310-abi3-linux_x86_64.whl",  # what `pip wheel .` gives: PyPI refuses it
        "geosmc-0.1.0-cp310-abi3-manylinux_2_34_x86_64.whl",  # a plain maturin build here
        "geosmc-0.1.0-cp311-cp311-manylinux2014_x86_64.manylinux_2_17_x86_64.whl",
    ):
        assert not check_dist.WHEEL.fullmatch(bad), bad
    assert "release_check.sh" in (ROOT / ".ci" / "run").read_text()


def test_the_license_files_exist_and_are_declared():
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert 'license = "MIT OR Apache-2.0"' in pyproject
    assert 'license-files = ["LICENSE-MIT", "LICENSE-APACHE"]' in pyproject
    assert 'license = "MIT OR Apache-2.0"' in (ROOT / "Cargo.toml").read_text()
    assert "Permission is hereby granted" in (ROOT / "LICENSE-MIT").read_text()
    assert "Apache License" in (ROOT / "LICENSE-APACHE").read_text()
    assert "Version 2.0" in (ROOT / "LICENSE-APACHE").read_text()
