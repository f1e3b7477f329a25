"""Controllers written in Python in the same harness: a subclass of ``geosmc.Controller`` or
any object with ``torque(q, omega, q_d, omega_d, omega_d_dot)`` runs in ``simulate``, which
calls it back every sample in the core's closed loop.
"""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from helpers import python_loop
from strategies import PAPER_M

import geosmc
from geosmc import TABLE1, lie, simulate


class PD(geosmc.Controller):
    """A quaternion PD law with feed-forward, written in Python: τ = −k_p q⃗_e − k_d ω_e + FF
    (the prototype of a law before it is ported to the core)."""

    def __init__(self, inertia, k_p=1.2, k_d=3.9):
        self.m = np.asarray(inertia, dtype=float)
        self.k_p, self.k_d = k_p, k_d
        self.calls = 0
        self.resets = 0

    def torque(self, q, omega, q_d, omega_d, omega_d_dot=None):
        self.calls += 1
        q_e = lie.qmul(lie.qinv(q_d), q)
        v = lie.rotation(q_e).T @ omega_d
        ff = np.cross(omega, self.m @ omega) - self.m @ np.cross(omega, v)
        if omega_d_dot is not None:
            ff = ff + self.m @ (lie.rotation(q_e).T @ omega_d_dot)
        return -self.k_p * q_e[1:] - self.k_d * (omega - v) + ff

    def reset(self):
        self.resets += 1

    def with_inertia(self, inertia):
        return PD(inertia, self.k_p, self.k_d)


class Damper:
    """Duck-typed: not a geosmc.Controller, only a torque method."""

    def torque(self, q, omega, q_d, omega_d, omega_d_dot):
        return -2.0 * np.asarray(omega)


def test_a_python_subclass_runs_in_simulate_and_converges():
    pd = PD(PAPER_M)
    # Sampled at 100 Hz: 10⁴ calls into Python rather than 10⁵ at the default 1 kHz.
    r = simulate(pd, "ideal", t_final=100.0, dt=1e-2, record_every=10)
    assert r.controller == "PD"
    assert r.s is None and r.s_measured is None and r.h is None  # no sliding variable
    assert (
        min(r.q_err[-1], np.linalg.norm(lie.qmul(lie.qinv(r.q_d[-1]), r.q[-1]) + [1, 0, 0, 0]))
        < 1e-2
    )
    assert pd.calls == 10_001 and pd.resets == 1  # one call per sample; reset first


def test_a_python_loop_reproduces_simulate_of_a_python_controller_bit_for_bit():
    n, dt = 500, 1e-3
    r = simulate(PD(PAPER_M), t_final=n * dt, dt=dt)
    py = python_loop(
        PD(PAPER_M),
        PAPER_M,
        n,
        dt,
        TABLE1["q0"],
        TABLE1["omega0"],
        lambda k: (r.q_d[k], r.omega_d[k], np.zeros(3)),
    )
    for name in ("q", "omega", "tau", "energy"):
        np.testing.assert_array_equal(getattr(r, name), py[name], err_msg=name)


def test_a_duck_typed_object_runs_too():
    r = simulate(Damper(), t_final=1.0)
    assert r.controller == "Damper" and r.s is None
    np.testing.assert_allclose(r.tau, -2.0 * r.omega, rtol=0, atol=0)


def test_diagnostics_of_a_python_controller_are_recorded():
    class WithS(PD):
        def diagnostics(self, q, omega, q_d, omega_d):
            q_e = lie.qmul(lie.qinv(q_d), q)
            return {"s": 0.5 * lie.J(q_e) @ (omega - lie.rotation(q_e).T @ omega_d), "h": 1.0}

    r = simulate(WithS(PAPER_M), "noisy", t_final=0.5)
    assert r.s.shape == (len(r.t), 4) and r.s_measured.shape == (len(r.t), 4)
    assert (r.h == 1.0).all()
    assert not np.array_equal(r.s, r.s_measured)  # the true state beside the measured one


def test_an_exception_in_torque_stops_the_run_and_reaches_the_caller():
    class Fails(PD):
        def torque(self, *args):
            if self.calls == 10:
                raise ZeroDivisionError("the prototype failed")
            return super().torque(*args)

    with pytest.raises(ZeroDivisionError, match="prototype"):
        simulate(Fails(PAPER_M), t_final=1.0)


@pytest.mark.parametrize(
    ("result", "message"),
    [([0.0, 0.0], "torque()"), ("x", "torque()"), ([np.nan, 0.0, 0.0], "torque()")],
)
def test_a_bad_torque_is_a_value_error_naming_torque(result, message):
    class Bad:
        def torque(self, *args):
            return result

    with pytest.raises(ValueError, match=r"^torque\(\)"):
        simulate(Bad(), t_final=0.01)


def test_an_object_without_torque_is_refused():
    with pytest.raises(TypeError, match="torque"):
        simulate(object(), t_final=0.01)


def test_the_uncertain_scenarios_need_with_inertia():
    r = simulate(PD(PAPER_M), "uncertain_plus", t_final=1.0)  # PD defines it
    assert r.controller == "PD"

    class NoModel(geosmc.Controller):
        def torque(self, q, omega, q_d, omega_d, omega_d_dot=None):
            return -np.asarray(omega)

    with pytest.raises(TypeError, match="with_inertia"):
        simulate(NoModel(), "uncertain_minus", t_final=0.01)
    with pytest.raises(TypeError, match="with_inertia"):
        simulate(Damper(), "uncertain_plus", t_final=0.01)


def test_monte_carlo_refuses_a_python_controller_with_a_clear_error():
    with pytest.raises(TypeError, match="compiled controllers only"):
        geosmc.monte_carlo(2, controller=PD(PAPER_M), progress=False, t_final=0.1)


def test_a_python_subclass_pickles_with_its_attributes():
    pd = PD(PAPER_M, k_p=2.0)
    pd.calls = 7
    back = pickle.loads(pickle.dumps(pd))
    assert type(back) is PD and back.k_p == 2.0 and back.calls == 7
    assert isinstance(back, geosmc.Controller)
    assert repr(pd).startswith("<PD")
    assert pd.params == {} and pd.state == {}


def test_the_base_class_methods_of_a_python_subclass():
    class OnlyTorque(geosmc.Controller):
        def torque(self, q, omega, q_d, omega_d, omega_d_dot=None):
            return np.zeros(3)

    c = OnlyTorque()
    args = ([1, 0, 0, 0], [0, 0, 0], [1, 0, 0, 0], [0, 0, 0])
    assert c.diagnostics(*args) == {}
    c.reset()  # nothing to reset
    with pytest.raises(NotImplementedError):
        _ = c.inertia
    with pytest.raises(NotImplementedError):
        c.with_inertia(PAPER_M)
    with pytest.raises(NotImplementedError):
        geosmc.Controller().torque(*args)


def test_a_subclass_of_a_compiled_law_that_overrides_torque_runs_its_override():
    """Overriding torque (or diagnostics, reset) in Python makes it a Python controller: the
    loop calls the override, never the compiled law behind its back."""

    class Doubled(geosmc.GSMC):
        def torque(self, *args):
            return 2.0 * super().torque(*args)

    r = simulate(Doubled(PAPER_M), t_final=0.01)
    plain = simulate("gsmc", t_final=0.01)
    np.testing.assert_array_equal(r.tau[0], 2.0 * plain.tau[0])
    assert r.controller == "Doubled"
    assert r.s is not None  # the compiled diagnostics are still there
    with pytest.raises(TypeError, match="overridden in Python"):
        geosmc.monte_carlo(2, controller=Doubled(PAPER_M), progress=False, t_final=0.1)

    class Renamed(geosmc.GSMC):
        pass  # no override: still the compiled law, under its own name

    r = simulate(Renamed(PAPER_M), t_final=0.01)
    np.testing.assert_array_equal(r.tau, plain.tau)
    assert r.controller == "Renamed"
