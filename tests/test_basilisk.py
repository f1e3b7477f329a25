"""geosmc on reaction wheels against Basilisk, side by side: the same spacecraft, wheels and
law in both, from the same start, at 1 ms for 100 s.

Basilisk (``bsk`` from PyPI, the ``basilisk`` extra): ``spacecraft`` + a
``reactionWheelStateEffector`` of balanced wheels + ``simpleNav`` + ``inertial3D`` +
``attTrackingError`` + ``mrpFeedback`` (with the wheels' speeds and configuration) +
``rwMotorTorque``. geosmc: ``MRPFeedback`` + ``ReactionWheels`` in ``simulate``.

**Call order.** Basilisk runs its modules in priority order within a step. In
``scenarioAttitudeFeedbackRW``'s order the wheels read their command before the controller
writes it, and the torque acts one sample late. Here the order is spacecraft → navigation →
reference → error → control → allocation → wheels: the wheels take the command computed from
the state at ``t_k`` and hold it over ``[t_k, t_k+1)``, with their limits applied at ``Ω(t_k)``,
which is geosmc's loop.

**Units and quirks.** ``rwFactory.create`` takes ``Omega`` and ``Omega_max`` in RPM, and it
zeroes ``fCoulomb`` unless ``useRWfriction=True`` (it keeps ``cViscous`` either way).

The states agree to 6e-14 (attitude), 4e-15 rad/s (rate) and 6e-14 relative (wheel speeds),
with and without the torque and speed limits active, and with bearing friction (Coulomb and
viscous; Basilisk evaluates it at each integrator stage, as geosmc does) (measured); the test
asks 1e-9.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import geosmc

bsk = pytest.importorskip(
    "Basilisk",
    reason="Basilisk is not installed (pip install 'geosmc[basilisk]', or pip install bsk)",
)

from Basilisk.architecture import messaging  # noqa: E402
from Basilisk.fswAlgorithms import (  # noqa: E402
    attTrackingError,
    inertial3D,
    mrpFeedback,
    rwMotorTorque,
)
from Basilisk.simulation import (  # noqa: E402
    reactionWheelStateEffector,
    simpleNav,
    spacecraft,
)
from Basilisk.utilities import RigidBodyKinematics as rbk  # noqa: E402
from Basilisk.utilities import (  # noqa: E402
    SimulationBaseClass,
    macros,
    simIncludeRW,
)

M = geosmc.PAPER_INERTIA
CANT = math.asin(1 / math.sqrt(3))
SIGMA0 = [0.1, 0.2, -0.3]
OMEGA0 = [0.001, -0.01, 0.03]
SPEED0 = [10.0, -20.0, 30.0, 0.0]
T_FINAL, DT, EVERY = 100.0, 1e-3, 1.0
J_S = 0.01


def basilisk_run(axes, max_torque, max_speed, k, p, friction):
    """Basilisk's states at every ``EVERY`` s: σ_BN, ω_BN_B and the wheel speeds."""
    sim = SimulationBaseClass.SimBaseClass()
    sim.CreateNewProcess("dynamics").addTask(sim.CreateNewTask("loop", macros.sec2nano(DT)))
    sc = spacecraft.Spacecraft()
    sc.ModelTag = "sc"
    sc.hub.mHub = 100.0
    sc.hub.IHubPntBc_B = M.tolist()
    sc.hub.sigma_BNInit = [[v] for v in SIGMA0]
    sc.hub.omega_BN_BInit = [[v] for v in OMEGA0]
    factory = simIncludeRW.rwFactory()
    for g, s0 in zip(axes, SPEED0, strict=True):
        factory.create(
            "custom",
            list(g),
            Js=J_S,
            u_max=max_torque,
            Omega_max=max_speed / macros.RPM,
            Omega=s0 / macros.RPM,
            RWModel=messaging.BalancedWheels,
            useRWfriction=True,  # without it, create() zeroes fCoulomb (not cViscous)
            fCoulomb=friction[0],
            cViscous=friction[1],
        )
    wheels = reactionWheelStateEffector.ReactionWheelStateEffector()
    wheels.ModelTag = "wheels"
    factory.addToSpacecraft(sc.ModelTag, wheels, sc)
    nav = simpleNav.SimpleNav()
    reference = inertial3D.inertial3D()
    reference.sigma_R0N = [0.0, 0.0, 0.0]
    error = attTrackingError.attTrackingError()
    control = mrpFeedback.mrpFeedback()
    control.K, control.P, control.Ki = k, p, -1.0
    allocation = rwMotorTorque.rwMotorTorque()
    allocation.controlAxes_B = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    order = [sc, nav, reference, error, control, allocation, wheels]
    for priority, module in zip(range(100, 30, -10), order, strict=True):
        module.ModelTag = module.ModelTag or type(module).__name__
        sim.AddModelToTask("loop", module, priority)
    nav.scStateInMsg.subscribeTo(sc.scStateOutMsg)
    error.attNavInMsg.subscribeTo(nav.attOutMsg)
    error.attRefInMsg.subscribeTo(reference.attRefOutMsg)
    vehicle = messaging.VehicleConfigMsgPayload()
    vehicle.ISCPntB_B = M.ravel().tolist()
    vehicle_msg = messaging.VehicleConfigMsg().write(vehicle)
    wheel_config = factory.getConfigMessage()
    control.guidInMsg.subscribeTo(error.attGuidOutMsg)
    control.vehConfigInMsg.subscribeTo(vehicle_msg)
    control.rwParamsInMsg.subscribeTo(wheel_config)
    control.rwSpeedsInMsg.subscribeTo(wheels.rwSpeedOutMsg)
    allocation.rwParamsInMsg.subscribeTo(wheel_config)
    allocation.vehControlInMsg.subscribeTo(control.cmdTorqueOutMsg)
    wheels.rwMotorCmdInMsg.subscribeTo(allocation.rwMotorTorqueOutMsg)
    state_log = sc.scStateOutMsg.recorder(macros.sec2nano(EVERY))
    speed_log = wheels.rwSpeedOutMsg.recorder(macros.sec2nano(EVERY))
    sim.AddModelToTask("loop", state_log)
    sim.AddModelToTask("loop", speed_log)
    sim.InitializeSimulation()
    sim.ConfigureStopTime(macros.sec2nano(T_FINAL))
    sim.ExecuteSimulation()
    n = len(axes)
    return (
        np.array(state_log.sigma_BN),
        np.array(state_log.omega_BN_B),
        speed_log.wheelSpeeds[:, :n],
    )


@pytest.mark.slow
@pytest.mark.parametrize(
    ("max_torque", "max_speed", "k", "p", "friction", "limits"),
    [
        (1.0, 600.0, 1.0, 3.0, (0.0, 0.0), "none active"),
        (0.02, 600.0, 5.0, 15.0, (0.0, 0.0), "the torque limit"),
        (0.02, 40.0, 5.0, 15.0, (0.0, 0.0), "the torque and speed limits"),
        (0.02, 600.0, 5.0, 15.0, (1e-3, 1e-5), "the torque limit, with friction"),
    ],
)
def test_mrp_feedback_on_wheels_flies_as_basilisk(max_torque, max_speed, k, p, friction, limits):
    wheels = geosmc.ReactionWheels.pyramid(
        CANT,
        J_S,
        max_torque=max_torque,
        max_speed=max_speed,
        speed0=SPEED0,
        friction=friction if any(friction) else None,
    )
    sigma, omega, speeds = basilisk_run(wheels.axes, max_torque, max_speed, k, p, friction)
    r = geosmc.simulate(
        geosmc.MRPFeedback(inertia=M, K=k, P=p),
        actuator=wheels,
        inertia=M,
        q0=rbk.MRP2EP(SIGMA0),
        omega0=OMEGA0,
        q_d0=[1.0, 0.0, 0.0, 0.0],
        omega_d=[0.0, 0.0, 0.0],
        t_final=T_FINAL,
        dt=DT,
        record_every=round(EVERY / DT),
    )
    assert len(r.t) == len(sigma) == int(T_FINAL / EVERY) + 1
    # Basilisk's σ_BN as a quaternion (scalar first, B relative to N: geosmc's q), on q's
    # hemisphere.
    q = np.array([rbk.MRP2EP(s) for s in sigma])
    q *= np.sign(np.sum(q * r.q, axis=1))[:, None]
    assert np.abs(q - r.q).max() < 1e-9, limits
    assert np.abs(omega - r.omega).max() < 1e-9, limits
    assert np.abs(speeds - r.wheel_speed).max() < 1e-9 * np.abs(speeds).max(), limits
    # The case does what it says: the limits it names are reached, the others are not.
    at_torque = np.abs(r.wheel_torque).max() >= max_torque
    at_speed = np.abs(r.wheel_speed).max() >= max_speed
    assert (at_torque, at_speed) == ("torque" in limits, "speed" in limits)
