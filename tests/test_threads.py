"""Shared objects from many threads, and each class's documented thread safety."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from helpers import SlowArray, errors_in_threads
from strategies import PAPER_M

import geosmc
from geosmc import dynamics, lie

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


def test_shared_objects_take_python_array_likes_from_many_threads():
    """8 threads on one RigidBody, TrackingError and the lie maps, with inputs whose
    __array__ is Python code (pandas/xarray style): no borrow error, the same numbers. (The
    controllers' version is in test_contract.py.)"""
    body = geosmc.RigidBody(PAPER_M)
    err = dynamics.tracking_error(QUAT, [0.1, 0.0, 0.0], [1, 0, 0, 0], [0, 0, 0.1], PAPER_M)
    q, w, tau = SlowArray(QUAT), SlowArray([0.1, -0.2, 0.3]), SlowArray([0.0, 0.0, 0.01])
    want = body.step(QUAT, [0.1, -0.2, 0.3], [0.0, 0.0, 0.01], 1e-3)

    def work():
        for _ in range(100):
            got = body.step(q, w, tau, 1e-3)
            assert all(np.array_equal(a, b) for a, b in zip(got, want, strict=True))
            _ = err.q_e, err.tau_c, lie.qmul(q, q), lie.rotation(q)

    errors = errors_in_threads(work)
    assert not errors, errors[:3]


def test_every_class_documents_its_thread_safety():
    for cls in (geosmc.RigidBody, dynamics.TrackingError, geosmc.Controller):
        assert "thread" in (cls.__doc__ or "").lower(), cls
