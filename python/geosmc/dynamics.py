"""The 4-DOF Lagrangian model, Euler's equations and the intrinsic tracking error.

``D(q) q̈ + C(q, q̇) q̇ = τ̄`` with ``τ̄ = ½ J(q) τ`` (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau);
``q̇ = ½ J(q) ω``, ``M ω̇ = (M ω)^ ω + τ`` (eq:KinQ, eq:DynB); the error of eq:gErr … eq:Tff.

``inertia`` is a 3×3 symmetric positive-definite matrix and ``m0`` must lie in
``[λmin(M), λmax(M)]`` (lem2); anything else raises ``ValueError`` naming the argument.
"""

from geosmc._core import (
    RigidBody,
    TrackingError,
    body_torque,
    coriolis_matrix,
    euler_rhs,
    generalized_torque,
    inertia_matrix,
    lagrange_qddot,
    tracking_error,
)

__all__ = [
    "RigidBody",
    "TrackingError",
    "body_torque",
    "coriolis_matrix",
    "euler_rhs",
    "generalized_torque",
    "inertia_matrix",
    "lagrange_qddot",
    "tracking_error",
]
