"""Every object pickles and copies by value, controllers with their state, at every protocol."""

from __future__ import annotations

import copy
import pickle
from pathlib import Path

import numpy as np
import pytest
from helpers import LAW_CASES, same_state
from strategies import PAPER_M

import geosmc
from geosmc import dynamics
from geosmc.controllers import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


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
