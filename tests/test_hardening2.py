"""What a hostile new user found on the new surface (issue "Hardening, second pass"), one
section per defect, numbered as in the issue: each test failed before the change that it comes
with. Defect 1 (every constructor keyword accepted by name) is
``test_simulate_args.py::test_every_gain_of_a_name_is_accepted_and_acts``."""

from __future__ import annotations

import copy
import inspect
import os
import pickle
import signal
import sys
import threading

import numpy as np
import pytest
from strategies import PAPER_M

import geosmc
from geosmc.__main__ import main
from geosmc.controllers import REGISTRY

# ------------------------------------------- 2. Ctrl-C during argument conversion


class InterruptingArray:
    """An array-like whose conversion is interrupted (Ctrl-C arriving while numpy reads it)."""

    def __array__(self, dtype=None, copy=None):
        raise KeyboardInterrupt


class InterruptingScalar:
    """A scalar-like whose inspection is interrupted, whichever way it is read."""

    @property
    def ndim(self):
        raise KeyboardInterrupt

    def __array__(self, dtype=None, copy=None):
        raise KeyboardInterrupt

    def __float__(self):
        raise KeyboardInterrupt


class InterruptingPair:
    """A TS³ pair whose iteration is interrupted."""

    def __iter__(self):
        raise KeyboardInterrupt


Q1 = np.array([1.0, 0.0, 0.0, 0.0])
W0 = np.zeros(3)
ARRAY_CALLS = {
    "RigidBody.step": lambda x: geosmc.RigidBody(PAPER_M).step(Q1, W0, x, 1e-3),
    "lie.qmul": lambda x: geosmc.lie.qmul(x, Q1),
    "dynamics.inertia_matrix": lambda x: geosmc.dynamics.inertia_matrix(x, PAPER_M, 6.0),
    "Controller.torque": lambda x: geosmc.GSMC(PAPER_M).torque(Q1, x, Q1, W0),
    "GSMC(inertia)": lambda x: geosmc.GSMC(x),
    "GSMC(k_r)": lambda x: geosmc.GSMC(PAPER_M, k_r=x),
    "simulate(omega0)": lambda x: geosmc.simulate("gsmc", t_final=0.01, omega0=x),
    "monte_carlo(disturbance)": lambda x: geosmc.monte_carlo(
        2, t_final=0.01, progress=False, disturbance=x
    ),
}
SCALAR_CALLS = {
    "GSMC(lam)": lambda x: geosmc.GSMC(PAPER_M, lam=x),
    "GSMC(k_r scalar)": lambda x: geosmc.GSMC(PAPER_M, k_r=x),
    "simulate(tau_max)": lambda x: geosmc.simulate("gsmc", t_final=0.01, tau_max=x),
    "RigidBody.step(dt)": lambda x: geosmc.RigidBody(PAPER_M).step(Q1, W0, W0, x),
}


@pytest.mark.parametrize("name", list(ARRAY_CALLS))
def test_ctrl_c_while_an_array_is_converted_is_a_keyboard_interrupt(name):
    with pytest.raises(KeyboardInterrupt):
        ARRAY_CALLS[name](InterruptingArray())


@pytest.mark.parametrize("name", list(SCALAR_CALLS))
def test_ctrl_c_while_a_scalar_is_converted_is_a_keyboard_interrupt(name):
    with pytest.raises(KeyboardInterrupt):
        SCALAR_CALLS[name](InterruptingScalar())


def test_ctrl_c_while_a_pair_is_converted_is_a_keyboard_interrupt():
    g = (Q1, np.zeros(4))
    with pytest.raises(KeyboardInterrupt):
        geosmc.lie.tangent_mul(InterruptingPair(), g, 0.1)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to self is POSIX")
def test_ctrl_c_in_a_users_loop_is_a_keyboard_interrupt():
    """The issue's probe: SIGINT sent into a loop of ``body.step`` with list arguments, 20
    times; each must end as ``KeyboardInterrupt``, never as a ``ValueError`` blaming an
    argument."""
    body = geosmc.RigidBody(PAPER_M)
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        for k in range(20):
            timer = threading.Timer(0.01 + 0.003 * k, os.kill, (os.getpid(), signal.SIGINT))
            timer.start()
            try:
                with pytest.raises(KeyboardInterrupt):
                    q, w = [1.0, 0.0, 0.0, 0.0], [0.1, 0.2, 0.3]
                    while True:
                        q, w = body.step(list(q), list(w), [0.0, 0, 0], 1e-3)
            finally:
                timer.cancel()
    finally:
        signal.signal(signal.SIGINT, previous)


# ------------------------------------------------- 3. the record limit applies to records only


def test_a_long_monte_carlo_run_is_not_refused_for_a_record_it_does_not_keep():
    # 8·10⁶ steps: a record of them would need 2.2 GiB, but monte_carlo keeps none.
    res = geosmc.monte_carlo(2, t_final=8000.0, dt=1e-3, progress=False)
    assert res.failed == 0 and np.isfinite(res["q_err_final"]).all()
    # simulate keeps one, and still refuses it, saying how much it needs.
    with pytest.raises(ValueError, match="record_every: recording .* GiB"):
        geosmc.simulate("gsmc", t_final=8000.0)


# ------------------------------------------------- 4. a metric that overflows is a failure

HUGE = 1e160 * np.eye(3)  # finite torques whose square overflows float64


def test_an_overflowing_energy_is_a_simulation_error_not_an_inf():
    for call in (
        lambda: geosmc.simulate("gsmc", inertia=HUGE, t_final=1.0),
        lambda: geosmc.simulate_batch("gsmc", q0=np.tile(Q1, (2, 1)), inertia=HUGE, t_final=1.0),
    ):
        with pytest.raises(geosmc.SimulationError, match="its square or the energy overflows"):
            call()


@pytest.mark.parametrize("lanes", ["auto", 1])
@pytest.mark.parametrize("t_final", [1.0, 0.0], ids=["energy", "last-sample"])
@pytest.mark.parametrize(
    ("precision", "inertia"), [("f64", HUGE), ("f32", 1e30 * np.eye(3))], ids=["f64", "f32"]
)
def test_an_overflowing_metric_is_a_failed_run(precision, inertia, t_final, lanes):
    """On the batched lanes and the scalar path alike; at t_final = 0 only the last (and
    only) sample's torque overflows, which MetricsRecorder::finished finds."""
    with pytest.warns(RuntimeWarning, match="2 of 2 runs became non-finite"):
        res = geosmc.monte_carlo(
            2, precision=precision, inertia=inertia, t_final=t_final, lanes=lanes, progress=False
        )
    # found at the end of the run (E² only grows), so failed_step is the last step
    assert res.failed == 2 and (res.data["failed_step"] == round(t_final / 1e-3)).all()
    for metric in ("peak_tau", "energy_final", "tau_variation"):
        assert np.isnan(res[metric]).all(), metric  # a failed run's metrics, never inf


@pytest.mark.parametrize("lanes", ["auto", 1])
def test_the_largest_finite_torques_still_run(lanes):
    """The check costs no run that was fine: 1e150·I has ‖τ‖² ≈ 1e300, inside float64."""
    r = geosmc.simulate("gsmc", inertia=1e150 * np.eye(3), t_final=0.01)
    assert np.isfinite(r.energy).all()
    res = geosmc.monte_carlo(4, inertia=1e150 * np.eye(3), t_final=0.1, lanes=lanes, progress=False)
    assert res.failed == 0 and np.isfinite(res["peak_tau"]).all()


# ------------------------------------------- 5. values that round to 0 or ∞ in float32


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"inertia": 1e39 * np.eye(3)}, "inertia: rounds to ∞ in float32"),
        ({"inertia": 1e-40 * np.eye(3)}, "inertia: rounds to ∞ in float32"),  # its inverse
        ({"dt": 1e-46, "t_final": 1e-45}, "dt: rounds to 0 in float32"),
        ({"lam": 1e-46}, "lam: rounds to 0 in float32"),
        ({"hysteresis": 1e-46, "sign_mode": "hysteresis"}, "hysteresis: rounds to 0 in float32"),
        ({"tau_max": 1e-46}, "tau_max: rounds to 0 in float32"),
        ({"controller": "mrp_feedback", "Ki": 1e-46}, "Ki: rounds to 0 in float32"),
        ({"omega0_max": 1e-46}, "omega0_max: rounds to 0 in float32"),
        ({"disturbance": [1e39, 0.0, 0.0]}, "disturbance: rounds to ∞ in float32"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_a_value_that_rounds_away_in_float32_is_refused(kwargs, message):
    kwargs = {"t_final": 1.0, **kwargs}
    geosmc.monte_carlo(1, progress=False, errors="ignore", **kwargs)  # valid in float64 ...
    with pytest.raises(ValueError, match=f"^{message}$"):  # ... and refused in float32
        geosmc.monte_carlo(1, precision="f32", progress=False, **kwargs)


def test_a_small_entry_of_a_vector_may_round_to_zero():
    res = geosmc.monte_carlo(
        2, precision="f32", t_final=0.1, disturbance=[1e-3, 1e-46, 0.0], progress=False
    )
    assert res.failed == 0


# ------------------------------------------------ 6. Ctrl-C and memory on huge studies


def test_a_study_too_large_to_store_is_refused_saying_what_it_needs():
    with pytest.raises(ValueError, match=r"^runs: 1000000000000 runs need 2\.53e\+05 GiB"):
        geosmc.monte_carlo(10**12)


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT to self is POSIX")
def test_ctrl_c_on_a_huge_study_is_a_keyboard_interrupt():
    """10⁷ runs of 100 s: the Ctrl-C ends the call (the skipped runs are not begun;
    ``tests/rust/batch_loop.rs::a_halted_study_skips_the_runs_it_has_not_begun``)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    try:
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            geosmc.monte_carlo(10**7, progress=False)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)


# ----------------------------------------------------------- 7. the demo's time grid


@pytest.mark.parametrize(
    ("dt", "rule"),
    [("1e-300", "too many steps"), ("20", "whole number of steps"), ("0.3", "whole number")],
)
def test_demo_follows_the_time_grid_of_reproduce(dt, rule, capsys):
    with pytest.raises(SystemExit) as info:
        main(["demo", "--dt", dt])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "geosmc demo: error: t_final:" in err and rule in err, err


def test_demo_runs_on_its_grid(capsys):
    assert main(["demo", "--t-final", "1", "--dt", "0.01"]) == 0
    assert "100 RK4 steps of 0.01 s (1 s)" in capsys.readouterr().out


# ------------------------------------------------------------------------- 8. pickling


class Tagged(geosmc.GSMC):
    """A subclass of a compiled law with attributes of its own."""


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
@pytest.mark.parametrize("name", list(REGISTRY))
def test_every_law_pickles_at_every_protocol(name, protocol):
    c = REGISTRY[name](PAPER_M)
    c.torque([0.6, 0.0, 0.8, 0.0], [0.1, 0.2, 0.3], [1.0, 0, 0, 0], [0.0, 0, 0], t=0.5)
    again = pickle.loads(pickle.dumps(c, protocol=protocol))
    assert type(again) is type(c) and again == c
    assert again.state.keys() == c.state.keys()
    for key, value in c.state.items():
        np.testing.assert_array_equal(again.state[key], value, err_msg=key)


@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_a_subclass_with_its_own_attributes_round_trips(protocol):
    t = Tagged(PAPER_M, lam=0.2, sign_mode="hysteresis")
    t.tag = "flight 7"
    for again in (pickle.loads(pickle.dumps(t, protocol=protocol)), copy.deepcopy(t)):
        assert type(again) is Tagged and again == t and again.tag == "flight 7"
        assert again.params["lam"] == 0.2


# ------------------------------------------------------------ 9. true/false options


@pytest.mark.parametrize(
    "call",
    [
        lambda: geosmc.monte_carlo(2, t_final=0.01, progress="no"),
        lambda: geosmc.benchmark(None, quick="no", plots=False, progress=False),
        lambda: geosmc.benchmark(None, quick=True, plots="no", progress=False),
        lambda: geosmc.benchmark(None, quick=True, plots=False, progress=None),
    ],
    ids=["monte_carlo-progress", "benchmark-quick", "benchmark-plots", "benchmark-progress"],
)
def test_a_flag_is_a_bool(call):
    with pytest.raises(TypeError, match="must be True or False"):
        call()


def test_a_flag_takes_a_numpy_bool():
    res = geosmc.monte_carlo(2, t_final=0.01, progress=np.False_)
    assert len(res["q_err_final"]) == 2


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: geosmc.monte_carlo(2, t_final=0.01, progress=False, lanes=None), "lanes"),
        (lambda: geosmc.monte_carlo(2, t_final=0.01, progress=False, isa=None), "isa"),
        (lambda: geosmc.simulate_batch(q0=np.eye(4)[:2], t_final=0.01, isa=None), "isa"),
    ],
)
def test_none_is_not_auto(call, name):
    with pytest.raises(TypeError, match=f"^{name}: must be 'auto'"):
        call()


# ------------------------------------------- 10. an amplitude without a frequency


def test_an_amplitude_without_a_frequency_is_refused():
    with pytest.raises(ValueError, match="omega_d_amplitude: applies only with a nonzero"):
        geosmc.simulate("gsmc", t_final=0.01, omega_d_amplitude=[0.05, 0.0, 0.0])
    with pytest.raises(ValueError, match="omega_d_amplitude"):
        geosmc.monte_carlo(2, t_final=0.01, progress=False, omega_d_amplitude=[0.05, 0, 0])


# ----------------------------------------------------------------- 11. documentation


def test_the_python_controller_cost_is_quoted_in_one_place():
    assert "µs" not in (geosmc.controllers.__doc__ or "")


# ----------------------------------------------------------------------- usability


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
    bench = sys.modules["geosmc.benchmark"]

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
def test_a_batch_record_costs_about_its_size_in_memory():
    """2·10⁵ runs of 2 samples (a 113 MB record): the peak memory grew 5.1× the record
    before (measured at 3·10⁵ runs: one buffer per column and run, then stacked); each run
    now writes its rows in place. The measure is the process's peak RSS, in a fresh
    interpreter."""
    code = (
        "import resource, numpy as np, geosmc\n"
        "q0 = np.tile([1.0, 0, 0, 0], (200000, 1))\n"
        "base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
        "b = geosmc.simulate_batch('gsmc', q0=q0, t_final=0.001)\n"
        "rec = sum(a.nbytes for a in b.to_dict().values() if isinstance(a, np.ndarray))\n"
        "print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) * 1024 / rec)\n"
    )
    import subprocess

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert float(out.stdout) < 1.5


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
