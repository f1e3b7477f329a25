"""Actuators between a controller's torque command and the body: reaction wheels.

``simulate(..., actuator=ReactionWheels(...))`` flies a law on wheels: each sample the
commanded body torque is allocated over the healthy wheels (the minimum-norm
``u = −Gᵀ(GGᵀ)⁻¹ τ_c`` of Basilisk's ``rwMotorTorque``), each motor torque is clipped to
``max_torque``, a wheel at ``max_speed`` gets no torque that would spin it faster, and the
body and wheel speeds are integrated together (Schaub & Junkins §4.5, balanced wheels). The
compiled laws see the wheels' momentum ``Σ h_s,i ĝᵢ`` and add its gyroscopic term; a Python
controller's torque is used as it returns it.

The plant's ``inertia`` is the whole spacecraft's, wheels included (each wheel's spin inertia
about its axis is part of it). The laws' model M̂ stands for ``M − Σ J_s,i ĝᵢ ĝᵢᵀ``, the
inertia the hub's equation has on wheels; with the default M̂ = M the difference is the
wheels' spin inertia, small beside the body's.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geosmc import _core

__all__ = ["ReactionWheels"]


def _per_wheel(value: Any, name: str, n: int) -> Any:
    """One number for every wheel, or one per wheel (the core checks each)."""
    if isinstance(value, bool | np.bool_):
        raise TypeError(f"{name}: must be a number or one number per wheel, got {value!r}")
    if np.ndim(value) == 0 and isinstance(value, int | float | np.number):
        return np.full(n, float(value))
    return value


class ReactionWheels:
    """A set of one to four balanced reaction wheels.

    Args:
        axes: the spin axes in the body frame, ``(N, 3)`` (normalized here).
        spin_inertia: each wheel's spin inertia J_s about its axis (kg m²), > 0: one number
            for all, or N.
        max_torque: each motor's torque limit (N m), > 0.
        max_speed: each wheel's speed limit relative to the body (rad/s), > 0.
        speed0: the wheels' initial speeds relative to the body (rad/s); default 0.
        failures: ``(wheel, t)`` or ``(wheel, t, mode)``: wheel ``wheel`` (0-based) fails at
            time ``t`` (s), a whole number of steps ``dt`` of the run. ``mode`` is
            ``"unpowered"`` (the default: no motor torque, the wheel coasts, slowed by its
            friction if any) or ``"stuck"`` (its bearing seizes: it stops relative to the
            body at once, its momentum going to the body, and turns with it from then on).
            Either way the others share the command.
        friction: ``None``, or the bearing friction ``(coulomb, viscous)``: the Coulomb
            torque f_C (N m) and the viscous coefficient c_v (N m s/rad), ≥ 0, each one number
            for all wheels or N. The friction torque is ``−(f_C sign Ω + c_v Ω)``, linear below
            10⁻⁴ rad/s: Basilisk's model without its Stribeck term
            (``rust/src/actuators/friction.rs``). The record's ``wheel_torque`` is the motors'
            part.

    Raises:
        ValueError: an argument breaks its rule (the message names it): axes that are zero,
            not finite or more than four; a non-positive inertia or limit.

    Examples:
        >>> import geosmc
        >>> w = geosmc.ReactionWheels.pyramid(0.6155, 0.01, max_torque=0.1, max_speed=600.0)
        >>> len(w), w.axes.shape
        (4, (4, 3))
        >>> r = geosmc.simulate("gsmc", actuator=w.fail(0, t=20.0), t_final=40.0,
        ...                     record_every=1000)
        >>> r.wheel_speed.shape, float(r.wheel_torque[-1, 0])
        ((41, 4), 0.0)
    """

    def __init__(
        self,
        axes: Any,
        spin_inertia: Any,
        *,
        max_torque: Any,
        max_speed: Any,
        speed0: Any = 0.0,
        failures: Sequence[tuple[Any, ...]] = (),
        friction: tuple[Any, Any] | None = None,
    ) -> None:
        try:
            n = len(axes)
        except TypeError:
            raise ValueError(f"axes: must be an (N, 3) array of spin axes, got {axes!r}") from None
        given = {
            "spin_inertia": spin_inertia,
            "max_torque": max_torque,
            "max_speed": max_speed,
            "speed0": speed0,
        }
        per = {k: _per_wheel(v, k, n) for k, v in given.items()}
        if friction is not None:
            if not isinstance(friction, tuple | list) or len(friction) != 2:
                raise ValueError(
                    f"friction: must be None or a pair (coulomb, viscous), got {friction!r}"
                )
            friction = (
                _per_wheel(friction[0], "friction", n),
                _per_wheel(friction[1], "friction", n),
            )
        self._axes = np.asarray(
            _core.check_wheels(
                axes,
                per["spin_inertia"],
                per["max_torque"],
                per["max_speed"],
                per["speed0"],
                friction,
            )
        )
        self._friction = (
            None
            if friction is None
            else (
                np.asarray(friction[0], dtype=np.float64).copy(),
                np.asarray(friction[1], dtype=np.float64).copy(),
            )
        )
        self._values = {k: np.asarray(v, dtype=np.float64).copy() for k, v in per.items()}
        self._failures = tuple(self._failure(f) for f in failures)

    def _failure(self, failure: Any) -> tuple[int, float, str]:
        """A ``(wheel, t[, mode])`` failure; the core checks the index, the time and the mode
        when it runs."""
        rule = (
            "failures: must hold (wheel, t) pairs or (wheel, t, mode) triples, wheel an int "
            "index, t a time in s"
        )
        try:
            wheel, t, *rest = failure
        except (TypeError, ValueError):
            raise ValueError(f"{rule}, got {failure!r}") from None
        if len(rest) > 1 or (rest and not isinstance(rest[0], str)):
            raise ValueError(f"{rule}, got {failure!r}")
        mode = rest[0] if rest else "unpowered"
        if isinstance(wheel, bool | np.bool_) or not isinstance(wheel, int | np.integer):
            raise ValueError(f"{rule}, got wheel {wheel!r}")
        if isinstance(t, bool | np.bool_) or not isinstance(t, int | float | np.number):
            raise ValueError(f"{rule}, got t {t!r}")
        return int(wheel), float(t), mode

    @classmethod
    def pyramid(
        cls, cant: float, spin_inertia: Any, *, max_torque: Any, max_speed: Any, **kwargs: Any
    ) -> ReactionWheels:
        """Four wheels in a pyramid about the body z axis: wheel i's axis has azimuth
        45° + i·90° and elevation ``cant`` (rad); any three span 3-D for 0 < cant < π/2
        (``asin(1/√3) ≈ 0.6155`` loads the three axes equally)."""
        axes = _core.pyramid_axes(cant)
        return cls(axes, spin_inertia, max_torque=max_torque, max_speed=max_speed, **kwargs)

    @classmethod
    def orthogonal(
        cls, spin_inertia: Any, *, max_torque: Any, max_speed: Any, **kwargs: Any
    ) -> ReactionWheels:
        """Three wheels along the body axes x, y, z."""
        return cls(np.eye(3), spin_inertia, max_torque=max_torque, max_speed=max_speed, **kwargs)

    def fail(self, wheel: int, t: float, mode: str = "unpowered") -> ReactionWheels:
        """The same wheels with wheel ``wheel`` also failing at time ``t``: ``"unpowered"``
        or ``"stuck"`` (see the class)."""
        return ReactionWheels(
            self._axes,
            self._values["spin_inertia"],
            max_torque=self._values["max_torque"],
            max_speed=self._values["max_speed"],
            speed0=self._values["speed0"],
            failures=(*self._failures, (wheel, t, mode)),
            friction=self._friction,
        )

    def __len__(self) -> int:
        return int(self._axes.shape[0])

    @property
    def axes(self) -> NDArray[np.float64]:
        """The unit spin axes, ``(N, 3)`` (body frame)."""
        return self._axes.copy()

    @property
    def spin_inertia(self) -> NDArray[np.float64]:
        """Each wheel's spin inertia J_s (kg m²)."""
        return self._values["spin_inertia"].copy()

    @property
    def max_torque(self) -> NDArray[np.float64]:
        """Each motor's torque limit (N m)."""
        return self._values["max_torque"].copy()

    @property
    def max_speed(self) -> NDArray[np.float64]:
        """Each wheel's speed limit (rad/s)."""
        return self._values["max_speed"].copy()

    @property
    def speed0(self) -> NDArray[np.float64]:
        """The initial wheel speeds (rad/s)."""
        return self._values["speed0"].copy()

    @property
    def friction(self) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
        """The bearing friction ``(coulomb, viscous)`` per wheel, or None."""
        if self._friction is None:
            return None
        return (self._friction[0].copy(), self._friction[1].copy())

    @property
    def failures(self) -> tuple[tuple[int, float, str], ...]:
        """The ``(wheel, t, mode)`` failures."""
        return self._failures

    def _spec(self) -> tuple[Any, ...]:
        """What ``_core.simulate`` takes as ``actuator``."""
        v = self._values
        return (
            self._axes,
            v["spin_inertia"],
            v["max_torque"],
            v["max_speed"],
            v["speed0"],
            list(self._failures),
            self._friction,
        )

    def __repr__(self) -> str:
        return (
            f"ReactionWheels({len(self)} wheels, spin_inertia={self.spin_inertia.tolist()}, "
            f"max_torque={self.max_torque.tolist()}, max_speed={self.max_speed.tolist()}, "
            f"failures={list(self._failures)}"
            + (
                ""
                if self._friction is None
                else f", friction=({self._friction[0].tolist()}, {self._friction[1].tolist()})"
            )
            + ")"
        )
