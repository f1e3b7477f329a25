"""``geosmc.simulate_batch``: N runs from given initial conditions, each one exactly the
``simulate`` of its start and seed (the batch engine's lanes, threads, and the scalar paths
of a Python controller and of the Lagrangian plant), with the same checks of its arguments.
"""

import numpy as np
import pytest
from helpers import available_isas

import geosmc
from geosmc.simulation import CONTROLLERS

RUN = dict(t_final=1.5, record_every=7)


def starts(n, seed=0):
    """n starts on both sides of q0,e = 0, at different rates and references."""
    rng = np.random.default_rng(seed)
    q0 = rng.normal(size=(n, 4))
    q0 /= np.linalg.norm(q0, axis=1, keepdims=True)
    q0[0] = [-0.2, 0.9, 0.3, 0.1]
    omega0 = rng.uniform(-0.2, 0.2, size=(n, 3))
    q_d0 = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    q_d0[1] = [0.8, 0.0, 0.6, 0.0]
    return q0, omega0, q_d0


def one_by_one(controller, scenario, q0, omega0, q_d0, seeds, **kw):
    return [
        geosmc.simulate(controller, scenario, q0=q, omega0=w, q_d0=d, seed=s, **{**RUN, **kw})
        for q, w, d, s in zip(q0, omega0, q_d0, seeds, strict=True)
    ]


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("scenario", ["ideal", "uncertain_minus", "noisy"])
def test_each_run_is_its_simulate_bit_for_bit(controller, scenario):
    # 7 runs: whole batches of lanes and a padded last one.
    q0, omega0, q_d0 = starts(7)
    alone = one_by_one(controller, scenario, q0, omega0, q_d0, range(3, 10), tau_max=0.3)
    for isa in available_isas():
        r = geosmc.simulate_batch(
            controller,
            scenario,
            q0=q0,
            omega0=omega0,
            q_d0=q_d0,
            seed=3,
            isa=isa,
            tau_max=0.3,
            **RUN,
        )
        assert len(r) == 7 and r.controller == alone[0].controller
        for i, expected in enumerate(alone):
            assert r[i] == expected, f"{controller} {scenario} {isa} run {i}"


def test_the_record_has_a_leading_run_axis():
    q0, omega0, _ = starts(5)
    r = geosmc.simulate_batch("quaternion_pd", q0=q0, omega0=omega0, **RUN)
    samples = len(geosmc.simulate("quaternion_pd", **RUN).t)  # every 7th sample and the last
    assert r.q.shape == (5, samples, 4) and r.t.shape == (5, samples)
    assert r.tau.shape == (5, samples, 3) and r.s is None and r.h is None
    assert r[-1] == r[4] and [x == r[i] for i, x in enumerate(r)] == [True] * 5
    assert set(r.to_dict()) == {"controller", "scenario", *geosmc.SimulationResult.columns()}
    # One rate or reference for every run broadcasts; the default is Table 1's.
    same = geosmc.simulate_batch(q0=q0, omega0=np.zeros(3), q_d0=[1, 0, 0, 0], **RUN)
    default = geosmc.simulate_batch(q0=q0, **RUN)
    assert all(a == b for a, b in zip(same, default, strict=True))


def test_threads_and_seeds_lists_do_not_change_a_run():
    q0, omega0, q_d0 = starts(9)
    kw = dict(q0=q0, omega0=omega0, q_d0=q_d0, **RUN)
    one = geosmc.simulate_batch("gsmc", "noisy", threads=1, seed=40, **kw)
    two = geosmc.simulate_batch("gsmc", "noisy", threads=2, seed=list(range(40, 49)), **kw)
    assert all(a == b for a, b in zip(one, two, strict=True))
    assert one[0] != one[1]  # each run its own noise


def test_a_python_controller_and_the_lagrange_plant_run_one_by_one():
    q0, omega0, q_d0 = starts(3)

    class Damped:
        def torque(self, q, omega, q_d, omega_d, omega_d_dot):
            return -2.0 * np.asarray(omega) - 3.0 * np.asarray(q)[1:]

    for controller, kw in ((Damped(), {}), ("gsmc", {"plant": "lagrange"})):
        r = geosmc.simulate_batch(controller, q0=q0, omega0=omega0, q_d0=q_d0, **kw, **RUN)
        alone = one_by_one(controller, "ideal", q0, omega0, q_d0, range(3), **kw)
        assert all(a == b for a, b in zip(r, alone, strict=True))


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        (dict(q0=[1.0, 0, 0, 0]), ValueError, r"q0: must have shape \(N, 4\)"),
        (dict(q0=np.zeros((0, 4))), ValueError, "q0: must have shape"),
        (dict(q0=np.eye(4)[:2] * [[1], [0]]), ValueError, r"q0\[1\]"),
        (dict(q0=np.eye(4)[:2], omega0=np.zeros((3, 3))), ValueError, r"omega0: must have shape"),
        (dict(q0=np.eye(4)[:2], q_d0=[[np.nan, 0, 0, 1]] * 2), ValueError, r"q_d0\[0\]"),
        (dict(q0=np.eye(4)[:2], seed=[1]), ValueError, "seed: must be an int or one seed"),
        (dict(q0=np.eye(4)[:2], seed=-1), ValueError, "seed"),
        (dict(q0=np.eye(4)[:2], seed=2**64 - 1), ValueError, "seed"),
        (dict(q0=np.eye(4)[:2], seed=1.5), TypeError, r"seed\[0\]"),
        (dict(q0=np.eye(4)[:2], isa="sse9"), ValueError, "isa"),
        (dict(q0=np.eye(4)[:2], threads=0), ValueError, "threads"),
        (dict(q0=np.eye(4)[:2], dt=0.0), ValueError, "dt"),
        (dict(q0=np.eye(4)[:2], lamb=1.0), TypeError, "did you mean 'lam'"),
        (
            dict(q0=np.tile(np.eye(4)[0], (30, 1)), t_final=1e3, record_every=1),
            ValueError,
            "30 runs",
        ),
    ],
)
def test_bad_arguments_are_named(kwargs, error, match):
    with pytest.raises(error, match=match):
        geosmc.simulate_batch("gsmc", **{"t_final": 1.0, **kwargs})


def test_a_failing_run_is_named():
    q0 = np.tile([0.0, 1.0, 0.0, 0.0], (3, 1))
    with pytest.raises(geosmc.SimulationError, match="run 0: the controller's torque") as e:
        geosmc.simulate_batch("gsmc", q0=q0, lam=1e308, t_final=0.01)
    assert e.value.args[1:] == (0, 0.0)
