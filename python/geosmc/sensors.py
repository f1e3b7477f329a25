"""Flight sensors and the estimator that fuses them: the loop that flies.

``simulate(..., sensors=Sensors(star_tracker=..., gyro=...), estimator="mekf")`` replaces
the paper's measurement noise with a star tracker and a rate gyro, fused by a
multiplicative extended Kalman filter (MEKF; Lefferts, Markley & Shuster 1982; Markley &
Crassidis 2014, ch. 6). The controller sees the estimate ``(q̂, ω̂ = ω_m − b̂)``; the metrics
are computed from the truth. The record keeps truth, measurement and estimate apart:
``q``/``omega`` (truth), ``omega_gyro`` (the gyro's reading), ``q_hat``/``omega_hat``/
``bias_hat`` (the estimate), ``bias`` (the gyro's true bias), ``estimation_error``
(``log(q̂⁻¹ ⊗ q)``, rad), the filter's ``sigma_attitude``/``sigma_bias`` and its
consistency statistics ``nees`` (χ², 6 degrees of freedom) and ``nis`` (χ², 3; NaN where
no star-tracker update was applied).

Every angle is in radians and every rate in rad/s; :data:`ARCSEC` converts.

- :class:`StarTracker`: the attitude with a Gaussian rotation error in the body frame, σ
  across and about its boresight, one measurement every ``period`` seconds (a whole number
  of loop steps), delivered ``latency`` loop samples later, none in the ``outages``.
- :class:`Gyro`: Farrenkopf's model ``ω_m = ω + b + η_v``, ``ḃ = η_u``, sampled every loop
  step in its discrete form (``rust/src/sensors/gyro.rs``).
- :class:`Mekf`: the filter's start, ``P₀ = diag(σ_ϑ² I, σ_b² I)``; its noise model is the
  sensors' own (a matched filter). The initial estimate's attitude error is drawn from
  ``N(0, σ_ϑ² I)`` per run (or fixed by ``initial_error``), its bias estimate is zero.

The sensors and the filter run in float64 in every study, ``precision="f32"`` included
(the loop's precision is the controller's and the plant's); the ``f32`` MEKF is the C API's.

Examples:
    >>> import geosmc
    >>> from geosmc.sensors import ARCSEC, Gyro, Sensors, StarTracker
    >>> sensors = Sensors(
    ...     star_tracker=StarTracker(5 * ARCSEC, 40 * ARCSEC, period=0.1),
    ...     gyro=Gyro(4.4e-5, 1e-7, bias=[1e-4, 0.0, -5e-5]),
    ... )
    >>> r = geosmc.simulate("gsmc", sensors=sensors, estimator="mekf", t_final=20.0,
    ...                     record_every=100)
    >>> r.q_hat.shape, bool(abs(r.estimation_error[-1]).max() < 60 * ARCSEC)
    ((201, 4), True)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from geosmc import _core

__all__ = ["ARCSEC", "Gyro", "Mekf", "Sensors", "StarTracker", "estimation_spec"]

#: One arcsecond in radians.
ARCSEC = math.pi / 648_000.0


class StarTracker:
    """A star tracker.

    Args:
        cross_boresight: the 1σ error across the boresight (rad), ≥ 0.
        about_boresight: the 1σ error about the boresight (rad), ≥ 0 (a star tracker's roll
            is typically 5–10 times worse).
        boresight: the boresight in the body frame (normalized here); default +z.
        period: the time between measurements (s), > 0, a whole number of the run's steps.
        latency: the delay from a measurement's time to its arrival, in loop samples (an
            int, at most the period in samples). The MEKF applies it at the time it was
            taken, exactly (its cross-covariance, ``rust/src/estimation/mekf.rs``).
        outages: ``(start, end)`` windows (s) in which no measurement is taken; at most 4.

    Raises:
        ValueError: an argument breaks its rule (the message names it).
    """

    def __init__(
        self,
        cross_boresight: float,
        about_boresight: float,
        *,
        boresight: Sequence[float] = (0.0, 0.0, 1.0),
        period: float = 0.1,
        latency: int = 0,
        outages: Sequence[tuple[float, float]] = (),
    ) -> None:
        if isinstance(latency, bool) or not isinstance(latency, int):
            raise TypeError(f"latency: must be an int (loop samples), got {latency!r}")
        spec = (
            cross_boresight,
            about_boresight,
            list(boresight) if not hasattr(boresight, "shape") else boresight,
            period,
            latency,
            list(outages),
        )
        _core.check_sensor("star_tracker", spec)
        norm = math.sqrt(sum(float(v) ** 2 for v in spec[2]))
        self.cross_boresight = float(cross_boresight)
        self.about_boresight = float(about_boresight)
        self.boresight = tuple(float(v) / norm for v in spec[2])
        self.period = float(period)
        self.latency = latency
        self.outages = tuple((float(a), float(b)) for a, b in spec[5])

    def _spec(self) -> tuple[Any, ...]:
        return (
            self.cross_boresight,
            self.about_boresight,
            list(self.boresight),
            self.period,
            self.latency,
            list(self.outages),
        )

    def __repr__(self) -> str:
        return (
            f"StarTracker({self.cross_boresight / ARCSEC:.3g} arcsec across, "
            f"{self.about_boresight / ARCSEC:.3g} arcsec about the boresight "
            f"{list(self.boresight)}, period={self.period} s, latency={self.latency}, "
            f"outages={list(self.outages)})"
        )


class Gyro:
    """A rate gyro with Farrenkopf's noise.

    Args:
        angle_random_walk: σ_v (rad/s^½), ≥ 0. A datasheet's ARW in °/√h is
            ``arw_deg_per_rt_h * π/180 / 60``.
        rate_random_walk: σ_u (rad/s^{3/2}), ≥ 0: the bias's random walk.
        bias: the bias at t = 0 (rad/s, body frame); default zero.

    Raises:
        ValueError: an argument breaks its rule (the message names it).
    """

    def __init__(
        self,
        angle_random_walk: float,
        rate_random_walk: float = 0.0,
        *,
        bias: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> None:
        spec = (
            angle_random_walk,
            rate_random_walk,
            list(bias) if not hasattr(bias, "shape") else bias,
        )
        _core.check_sensor("gyro", spec)
        self.angle_random_walk = float(angle_random_walk)
        self.rate_random_walk = float(rate_random_walk)
        self.bias = tuple(float(v) for v in spec[2])

    def _spec(self) -> tuple[Any, ...]:
        return (self.angle_random_walk, self.rate_random_walk, list(self.bias))

    def __repr__(self) -> str:
        return (
            f"Gyro(angle_random_walk={self.angle_random_walk:g}, "
            f"rate_random_walk={self.rate_random_walk:g}, bias={list(self.bias)})"
        )


class Sensors:
    """The flight sensors: a star tracker and a gyro.

    Args:
        star_tracker: a :class:`StarTracker`.
        gyro: a :class:`Gyro`.
    """

    def __init__(self, star_tracker: StarTracker, gyro: Gyro) -> None:
        if not isinstance(star_tracker, StarTracker):
            raise TypeError(
                f"star_tracker: must be a geosmc.sensors.StarTracker, got "
                f"{type(star_tracker).__name__}"
            )
        if not isinstance(gyro, Gyro):
            raise TypeError(f"gyro: must be a geosmc.sensors.Gyro, got {type(gyro).__name__}")
        self.star_tracker = star_tracker
        self.gyro = gyro

    def _spec(self) -> tuple[Any, ...]:
        return (self.star_tracker._spec(), self.gyro._spec())

    def __repr__(self) -> str:
        return f"Sensors(star_tracker={self.star_tracker!r}, gyro={self.gyro!r})"


class Mekf:
    """The MEKF's start (the estimator of ``estimator="mekf"``, with these defaults).

    Args:
        attitude_sigma: σ_ϑ of ``P₀`` (rad), ≥ 0; default 1°.
        bias_sigma: σ_b of ``P₀`` (rad/s), ≥ 0; default 0.1 °/s.
        initial_error: ``None`` (each run draws its initial attitude error from
            ``N(0, σ_ϑ² I)``) or the error ``δϑ₀`` (rad, body frame, ``q₀ = q̂₀ ⊗ exp(δϑ₀)``)
            of every run.

    Raises:
        ValueError: an argument breaks its rule (the message names it).
    """

    def __init__(
        self,
        attitude_sigma: float = math.radians(1.0),
        bias_sigma: float = math.radians(0.1),
        *,
        initial_error: Sequence[float] | None = None,
    ) -> None:
        error = None if initial_error is None else [v for v in initial_error]
        spec = (attitude_sigma, bias_sigma, error)
        _core.check_sensor("mekf", spec)
        self.attitude_sigma = float(attitude_sigma)
        self.bias_sigma = float(bias_sigma)
        self.initial_error = None if error is None else tuple(float(v) for v in error)

    def _spec(self) -> tuple[Any, ...]:
        error = None if self.initial_error is None else list(self.initial_error)
        return (self.attitude_sigma, self.bias_sigma, error)

    def __repr__(self) -> str:
        return (
            f"Mekf(attitude_sigma={self.attitude_sigma:g}, bias_sigma={self.bias_sigma:g}, "
            f"initial_error={self.initial_error})"
        )


def estimation_spec(sensors: Any, estimator: Any) -> tuple[Any, ...] | None:
    """What the core takes as ``sensors``: ``None`` (no flight sensors) or the spec of the
    sensors and the estimator. ``estimator`` is ``None`` or ``"mekf"`` (the MEKF with
    :class:`Mekf`'s defaults) or a :class:`Mekf`; it needs sensors."""
    if sensors is None:
        if estimator is not None:
            raise ValueError("estimator: applies only with sensors (sensors=geosmc.Sensors(...))")
        return None
    if not isinstance(sensors, Sensors):
        raise TypeError(f"sensors: must be None or a geosmc.Sensors, got {type(sensors).__name__}")
    if estimator is None or (isinstance(estimator, str) and estimator == "mekf"):
        estimator = Mekf()
    if not isinstance(estimator, Mekf):
        raise ValueError(f"estimator: must be 'mekf' or a geosmc.Mekf, got {estimator!r}")
    return (sensors._spec(), estimator._spec())
