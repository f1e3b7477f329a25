"""Ctrl-C is a KeyboardInterrupt wherever it lands: in a long call, an executor, an argument's
conversion, a user's loop, and a study too large to store."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from strategies import PAPER_M

import geosmc

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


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
