"""geosmc — geometric sliding-mode attitude control on S³ (Espindola & Tang).

A Rust core with numpy bindings. Public API:

- :mod:`geosmc.lie` — S³ and TS³: ``qmul``, ``qinv``, ``J``, ``L``, ``Q``, ``W``, ``rotation``,
  ``qexp``, ``qlog``, ``tangent_mul``, ``tangent_inv``, ``sliding_variable``;
- :mod:`geosmc.dynamics` — the Lagrangian model, Euler's equations, the tracking error;
- :class:`RigidBody` — one RK4 step of the rigid body under a held torque;
- :class:`GSMC` (eq:CtrlS1) and :class:`EuclideanSMC` (eq:s0, a reconstruction) — ``.torque``;
- :func:`simulate` — the paper's sampled-data closed loop, scenarios of Table 1;
- :func:`monte_carlo` — batch studies in parallel (rayon, or any executor / dask).

Quaternions are Hamilton, scalar first.
"""

from geosmc import dynamics, lie
from geosmc._core import GSMC, EuclideanSMC, RigidBody, SimulationError, __version__
from geosmc.monte_carlo import MonteCarloResult, monte_carlo
from geosmc.simulation import (
    PAPER_INERTIA,
    SCENARIOS,
    TABLE1,
    SimulationResult,
    simulate,
)

__all__ = [
    "GSMC",
    "PAPER_INERTIA",
    "SCENARIOS",
    "TABLE1",
    "EuclideanSMC",
    "MonteCarloResult",
    "RigidBody",
    "SimulationError",
    "SimulationResult",
    "__version__",
    "dynamics",
    "lie",
    "monte_carlo",
    "simulate",
]
