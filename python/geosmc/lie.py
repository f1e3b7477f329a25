"""The unit-quaternion group S³, the Lie group TS³ (§2, §3 and App. A of the paper), and the
maps of SO(3) that Lee's controller uses (``hat``, ``vee``, ``rotation`` and back, e_R).

Quaternions are Hamilton, scalar first: ``q = [q0, qx, qy, qz]``. Every function takes and
returns float64 numpy arrays; any real array-like is accepted. A unit-quaternion argument
that is merely off unit norm is normalized; a zero, non-finite or wrongly shaped argument
raises ``ValueError`` naming the argument.

A TS³ element ``g`` is a pair ``(q, p)`` with ``p`` tangent to ``q`` (``q·p = 0``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from geosmc._core import (
    J,
    L,
    Q,
    W,
    attitude_error,
    from_rotation,
    hat,
    qexp,
    qinv,
    qlog,
    qmul,
    rotation,
    sliding_variable,
    tangent_inv,
    tangent_mul,
    vee,
)

__all__ = [
    "J",
    "L",
    "Q",
    "W",
    "attitude_error",
    "from_rotation",
    "from_scalar_last",
    "hat",
    "qexp",
    "qinv",
    "qlog",
    "qmul",
    "rotation",
    "sliding_variable",
    "tangent_inv",
    "tangent_mul",
    "to_scalar_last",
    "vee",
]


def _quaternion_array(q: ArrayLike, name: str = "q") -> NDArray[np.float64]:
    """``q`` as a finite float64 array whose last axis has length 4, or a ValueError."""
    try:
        a = np.asarray(q)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: must be a real numeric array with last axis 4 ({exc})") from None
    if a.dtype.kind not in "iuf":
        raise ValueError(f"{name}: must be a real numeric array, got dtype {a.dtype}")
    if a.shape[-1:] != (4,):
        raise ValueError(f"{name}: last axis must have length 4, got shape {a.shape}")
    a = a.astype(np.float64)
    if not np.isfinite(a).all():
        raise ValueError(f"{name}: must be finite (no NaN or infinity)")
    return a


def to_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[q0, qx, qy, qz]`` → ``[qx, qy, qz, q0]``, the order of SciPy's ``Rotation.from_quat``.

    Works on one quaternion or on an array whose last axis has length 4 (a pure reordering:
    no normalization, so a batch may hold any finite values).
    """
    a = _quaternion_array(q)
    return np.concatenate([a[..., 1:], a[..., :1]], axis=-1)


def from_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[qx, qy, qz, q0]`` (SciPy's ``Rotation.as_quat``) → ``[q0, qx, qy, qz]``."""
    a = _quaternion_array(q)
    return np.concatenate([a[..., 3:], a[..., :3]], axis=-1)
