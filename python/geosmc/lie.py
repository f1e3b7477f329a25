"""The unit-quaternion group S³ and the Lie group TS³ (§2, §3 and App. A of the paper).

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
    qexp,
    qinv,
    qlog,
    qmul,
    rotation,
    sliding_variable,
    tangent_inv,
    tangent_mul,
)

__all__ = [
    "J",
    "L",
    "Q",
    "W",
    "from_scalar_last",
    "qexp",
    "qinv",
    "qlog",
    "qmul",
    "rotation",
    "sliding_variable",
    "tangent_inv",
    "tangent_mul",
    "to_scalar_last",
]


def to_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[q0, qx, qy, qz]`` → ``[qx, qy, qz, q0]``, the order of SciPy's ``Rotation.from_quat``.

    Works on a single quaternion or on an array whose last axis has length 4.
    """
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise ValueError(f"q: last axis must have length 4, got shape {a.shape}")
    return np.concatenate([a[..., 1:], a[..., :1]], axis=-1)


def from_scalar_last(q: ArrayLike) -> NDArray[np.float64]:
    """``[qx, qy, qz, q0]`` (SciPy's ``Rotation.as_quat``) → ``[q0, qx, qy, qz]``."""
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise ValueError(f"q: last axis must have length 4, got shape {a.shape}")
    return np.concatenate([a[..., 3:], a[..., :3]], axis=-1)
