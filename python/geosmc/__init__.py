"""geosmc — geometric sliding-mode attitude control on S³ (Espindola & Tang).

A Rust core with numpy bindings. Public API:

- :mod:`geosmc.lie` — S³ and TS³: ``qmul``, ``qinv``, ``J``, ``L``, ``Q``, ``W``, ``rotation``,
  ``qexp``, ``qlog``, ``tangent_mul``, ``tangent_inv``, ``sliding_variable``;
- :mod:`geosmc.dynamics` — the Lagrangian model, Euler's equations, the tracking error;
- :class:`RigidBody` — one RK4 step of the rigid body under a held torque;
- :mod:`geosmc.controllers` — :class:`Controller`, the base class, and the compiled laws
  :class:`GSMC` (eq:CtrlS1), :class:`EuclideanSMC` (eq:s0, a reconstruction) and the field's
  standard laws :class:`QuaternionPD`, :class:`HybridQuaternion`, :class:`GeometricSO3`,
  :class:`MRPFeedback`, all with ``torque``, ``diagnostics``, ``reset``, ``with_inertia``,
  ``params``; ``REGISTRY`` by name;
- :func:`simulate` — the paper's sampled-data closed loop, scenarios of Table 1, for a
  controller object, a name, or a controller written in Python; :func:`simulate_batch`
  runs it from N initial conditions at once (SIMD lanes, threads);
- :class:`ReactionWheels` — the actuator that flies (``simulate(..., actuator=wheels)``):
  allocation, torque and speed limits, failures (:mod:`geosmc.actuators`);
- :class:`Sensors` (:class:`StarTracker`, :class:`Gyro`) and :class:`Mekf` — the sensors
  and the estimator that fly (``simulate(..., sensors=..., estimator="mekf")``; the
  controller sees the estimate; :mod:`geosmc.sensors`);
- :func:`monte_carlo` — batch studies in parallel (rayon, or any executor / dask);
- :func:`benchmark` — every controller on every scenario, one set of metrics (the module
  ``geosmc.benchmark`` holds its scenarios, controllers and metrics);
- :mod:`geosmc.metrics` — the metrics of a run and the claims of §5.

Quaternions are Hamilton, scalar first.
"""

from geosmc import controllers, dynamics, lie
from geosmc._core import RigidBody, SimulationError, __version__
from geosmc.actuators import ReactionWheels
from geosmc.benchmark import benchmark
from geosmc.controllers import *  # noqa: F403 — every law's class, by controllers.__all__
from geosmc.monte_carlo import MonteCarloResult, monte_carlo
from geosmc.sensors import Gyro, Mekf, Sensors, StarTracker
from geosmc.simulation import (
    PAPER_INERTIA,
    SCENARIOS,
    TABLE1,
    SimulationBatch,
    SimulationResult,
    simulate,
    simulate_batch,
)

__all__ = [
    "PAPER_INERTIA",
    "SCENARIOS",
    "TABLE1",
    "Gyro",
    "Mekf",
    "MonteCarloResult",
    "ReactionWheels",
    "RigidBody",
    "SimulationError",
    "SimulationBatch",
    "SimulationResult",
    "Sensors",
    "StarTracker",
    "__version__",
    "benchmark",
    "dynamics",
    "lie",
    "monte_carlo",
    "simulate",
    "simulate_batch",
]
__all__ += controllers.__all__
