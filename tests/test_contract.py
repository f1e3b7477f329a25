"""The controller contract, parametrized over every compiled law of the registry (with its
Table 1 gains) and the GSMC's sign modes (``helpers.LAW_CASES``). A new law of the registry
is checked here without any edit. The Rust side of the contract (no allocation in a step,
f32 against f64, the same properties in the core) is ``tests/rust/contract.rs``, ``alloc.rs`` and
``f32.rs``.

- on the reference (q = q_d, ω = ω_d) the torque is the feed-forward alone;
- ``diagnostics`` does not change the state, and ``reset`` restores the initial state;
- a Python loop of ``torque`` + ``RigidBody.step`` reproduces ``simulate`` bit for bit;
- pickle, ``copy`` and ``deepcopy`` give the same law, state included, and the same torque;
- ``params``, ``repr``, ``==`` and ``with_inertia`` describe and rebuild the law;
- concurrent calls on one object from 8 threads are serialized, never refused;
- a reduced almost-global Monte Carlo converges.
"""

from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest
from helpers import (
    LAW_CASES,
    Q0_NEGATIVE,
    SlowArray,
    errors_in_threads,
    python_loop,
    same_state,
)
from hypothesis import given
from strategies import EPS, IDENTITY_Q, PAPER_M, assert_close, inertias, unit_quaternions, vectors3

import geosmc
from geosmc import TABLE1, simulate

CASES = list(LAW_CASES)


def make(case: str, m: np.ndarray = PAPER_M) -> geosmc.Controller:
    return LAW_CASES[case](m)


def switched(case: str) -> geosmc.Controller:
    """The law after a command from q0,e = −0.9, which flips the sign of the switching laws."""
    c = make(case)
    c.torque(Q0_NEGATIVE, np.zeros(3), IDENTITY_Q, np.zeros(3))
    return c


@pytest.mark.parametrize("case", CASES)
@given(q_d=unit_quaternions(), omega_d=vectors3(2.0), omega_d_dot=vectors3(2.0), mm=inertias())
def test_on_the_reference_the_torque_is_the_feed_forward(case, q_d, omega_d, omega_d_dot, mm):
    """At q = q_d, ω = ω_d the feedback vanishes and τ = M̂ ω̇_d − (M̂ ω_d) × ω_d, what Euler's
    equation eq:DynB needs to follow ω̇ = ω̇_d. Tolerance: q_e = 1̄ to ~4 EPS, so the
    feedback is a few EPS times the gains; the feed-forward terms (≤ λmax(M̂)(‖ω̇_d‖ +
    ‖ω_d‖²)) are rounded at ~16 EPS of that. A missing feed-forward term is of order 1."""
    m_hat, _ = mm
    c = make(case, m_hat)
    tau = c.torque(q_d, omega_d, q_d, omega_d, omega_d_dot)
    expected = m_hat @ omega_d_dot - np.cross(m_hat @ omega_d, omega_d)
    lmax = float(np.linalg.eigvalsh(m_hat)[-1])
    scale = 10.0 * lmax * (1.0 + np.linalg.norm(omega_d) + np.linalg.norm(omega_d_dot)) ** 2
    assert_close(tau, expected, 256 * EPS * scale, f"{case}: feed-forward")


@pytest.mark.parametrize("case", CASES)
def test_diagnostics_do_not_change_the_state_and_reset_restores_it(case):
    c = switched(case)
    state = c.state
    args = (Q0_NEGATIVE, np.zeros(3), IDENTITY_Q, np.zeros(3))
    d1 = c.diagnostics(*args)
    d2 = c.diagnostics(-Q0_NEGATIVE, np.ones(3), IDENTITY_Q, np.zeros(3))
    assert same_state(c.state, state), "diagnostics changed the state"
    assert set(d1) <= {"s", "h"} and set(d1) == set(d2)
    if "h" in d1:
        assert d1["h"] == state["h"]
    c.reset()
    assert c == make(case), "reset did not restore the initial state"


@pytest.mark.parametrize("case", CASES)
def test_a_python_loop_of_torque_and_step_reproduces_simulate_bit_for_bit(case):
    n, dt = 1500, 1e-3
    r = simulate(make(case), "ideal", t_final=n * dt, dt=dt, q0=Q0_NEGATIVE)
    py = python_loop(
        make(case),
        PAPER_M,
        n,
        dt,
        Q0_NEGATIVE,
        TABLE1["omega0"],
        lambda k: (r.q_d[k], r.omega_d[k], None),
    )
    for name in ("q", "omega", "q_d", "tau", "s", "energy"):
        np.testing.assert_array_equal(getattr(r, name), py[name], err_msg=f"{case}: {name}")


@pytest.mark.parametrize("case", CASES)
def test_pickle_copy_and_deepcopy_keep_the_law_and_its_state(case):
    c = switched(case)
    args = (np.array([0.6, 0.0, 0.8, 0.0]), np.array([0.1, -0.2, 0.3]), IDENTITY_Q, np.zeros(3))
    for twin in (pickle.loads(pickle.dumps(c)), copy.copy(c), copy.deepcopy(c)):
        assert type(twin) is type(c)
        assert twin == c and same_state(twin.state, c.state) and twin is not c
        a, b = copy.deepcopy(c), twin
        np.testing.assert_array_equal(a.torque(*args), b.torque(*args))
    # The copies are independent: stepping one does not move the other.
    twin = copy.copy(c)
    twin.reset()
    assert same_state(c.state, switched(case).state)


@pytest.mark.parametrize("case", CASES)
def test_params_repr_and_equality_describe_the_law(case):
    c = make(case)
    cls = type(c)
    assert cls.name in geosmc.REGISTRY and geosmc.REGISTRY[cls.name] is cls
    assert isinstance(cls.label, str) and cls.label
    rebuilt = cls(c.inertia, **c.params)
    assert rebuilt == c
    text = repr(c)
    assert text.startswith(f"{cls.__name__}(inertia=")
    for key in c.params:
        assert f"{key}=" in text, (key, text)
    # The repr is Python: evaluating it gives the same law.
    assert eval(text, {cls.__name__: cls}) == c  # noqa: S307
    s = switched(case)
    assert (c == s) == same_state(c.state, s.state)  # equality includes the internal state
    assert c != cls(1.1 * c.inertia, **c.params)
    assert c != "not a controller"
    with pytest.raises(TypeError):
        hash(c)  # mutable state: not hashable


@pytest.mark.parametrize("case", CASES)
def test_with_inertia_replaces_the_model_and_keeps_gains_and_state(case):
    c = switched(case)
    other = c.with_inertia(1.3 * PAPER_M)
    assert type(other) is type(c)
    np.testing.assert_array_equal(other.inertia, 1.3 * PAPER_M)
    assert same_state(other.state, c.state)
    gains = {k: v for k, v in c.params.items() if k != "m0"}
    for key, value in gains.items():
        np.testing.assert_array_equal(other.params[key], value, err_msg=key)
    assert c.with_inertia(c.inertia) == c
    # m0 is kept in range for any model (it never acts on the torque).
    small = c.with_inertia(0.3 * PAPER_M)
    if "m0" in small.params:
        lo, _, hi = np.linalg.eigvalsh(0.3 * PAPER_M)
        assert lo - 1e-12 <= small.params["m0"] <= hi + 1e-12


@pytest.mark.parametrize("case", CASES)
def test_concurrent_calls_on_one_object_are_serialized(case):
    c = make(case)
    q, w = SlowArray([0.6, 0.0, 0.8, 0.0]), SlowArray([0.1, -0.2, 0.3])
    q_d, w_d = SlowArray(IDENTITY_Q), SlowArray([0.0, 0.0, 0.1])

    # One call first: a law that switches takes its sign from this start, and keeps it.
    c.torque(q, w, q_d, w_d)
    tau, diag = c.torque(q, w, q_d, w_d), c.diagnostics(q, w, q_d, w_d)
    state, params = c.state, c.params
    seen = []

    def work():
        for _ in range(200):
            seen.append((c.torque(q, w, q_d, w_d), c.diagnostics(q, w, q_d, w_d)))
            assert same_state(c.state, state) and c.params.keys() == params.keys()
            np.testing.assert_array_equal(c.inertia, PAPER_M)

    errors = errors_in_threads(work)
    assert not errors, errors[:3]
    # Serialized calls give every thread the answers of one thread, to the bit.
    assert len(seen) == 8 * 200
    for t, d in seen:
        np.testing.assert_array_equal(t, tau)
        assert d.keys() == diag.keys()
        for key in d:
            np.testing.assert_array_equal(d[key], diag[key])


#: Integral action slows the transient: the MRP law with Ki = 0.01 is at ~1e-3 after 200 s
#: and ~2e-8 after 600 s on these starts (measured), so it gets the longer horizon.
HORIZON = {"mrp_feedback/integral": 600.0}


@pytest.mark.parametrize("case", CASES)
def test_a_reduced_almost_global_monte_carlo_converges(case):
    """Random q(0), q_d(0) on S³ and ω(0) in the 0.5 rad/s ball, M̂ = M, 200 s: every run
    reaches a sign-free attitude error below 1e-3 (the laws that switch may end at −1̄)."""
    res = geosmc.monte_carlo(
        8,
        controller=make(case),
        inertia_spread=0.0,
        q_d0="random",
        omega0_max=0.5,
        seed=5,
        progress=False,
        t_final=HORIZON.get(case, 200.0),
    )
    assert (res["failed_step"] == -1).all()
    assert res.attitude_converged.all(), res["attitude_err_final"]
