"""geosmc — geometric sliding-mode attitude control on S³ (Espindola & Tang).

A Rust core with numpy bindings. Public modules:

- :mod:`geosmc.lie` — S³ and TS³: ``qmul``, ``qinv``, ``J``, ``L``, ``Q``, ``W``, ``rotation``,
  ``qexp``, ``qlog``, ``tangent_mul``, ``tangent_inv``, ``sliding_variable``;
- :mod:`geosmc.dynamics` — the Lagrangian model, Euler's equations, the tracking error;
- :class:`geosmc.RigidBody` — one RK4 step of the rigid body under a held torque.

Quaternions are Hamilton, scalar first.
"""

from geosmc import dynamics, lie
from geosmc._core import RigidBody, __version__

__all__ = ["RigidBody", "__version__", "dynamics", "lie"]
