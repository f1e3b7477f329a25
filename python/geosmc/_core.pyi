# Type stubs of the compiled module geosmc._core (checked with mypy.stubtest in the tests).
from collections.abc import Sequence
from typing import Any, Literal, final

import numpy as np
from numpy.typing import ArrayLike, NDArray
from typing_extensions import Self, disjoint_base

__version__: str
__all__ = [
    "MONTE_CARLO_METRICS",
    "RECORD_COLUMNS",
    "RECORD_WIDTHS",
    "Controller",
    "J",
    "L",
    "Q",
    "RigidBody",
    "SimulationError",
    "TrackingError",
    "W",
    "__version__",
    "attitude_error",
    "body_torque",
    "check_sensor",
    "check_wheels",
    "coriolis_matrix",
    "euler_rhs",
    "from_rotation",
    "generalized_torque",
    "halt_studies",
    "hat",
    "laws",
    "inertia_matrix",
    "lagrange_qddot",
    "model_inertia",
    "monte_carlo",
    "pyramid_axes",
    "qexp",
    "qinv",
    "qlog",
    "qmul",
    "resume_studies",
    "rotation",
    "simulate",
    "simulate_batch",
    "sliding_variable",
    "steps",
    "tangent_inv",
    "tangent_mul",
    "tracking_error",
    "vee",
]

_F = NDArray[np.float64]
_Pair = tuple[_F, _F]
_Element = tuple[ArrayLike, ArrayLike] | Sequence[ArrayLike] | ArrayLike

# geosmc.lie
def qmul(a: ArrayLike, b: ArrayLike) -> _F: ...
def qinv(q: ArrayLike) -> _F: ...
def J(x: ArrayLike) -> _F: ...
def L(x: ArrayLike) -> _F: ...
def Q(x: ArrayLike) -> _F: ...
def W(x: ArrayLike) -> _F: ...
def rotation(q: ArrayLike) -> _F: ...
def qexp(theta: ArrayLike) -> _F: ...
def qlog(q: ArrayLike) -> _F: ...
def tangent_mul(g1: _Element, g2: _Element, lam: float) -> _Pair: ...
def tangent_inv(g: _Element) -> _Pair: ...
def sliding_variable(g: _Element, lam: float) -> _F: ...
def hat(u: ArrayLike) -> _F: ...
def vee(a: ArrayLike) -> _F: ...
def from_rotation(r: ArrayLike) -> _F: ...
def attitude_error(r: ArrayLike, r_d: ArrayLike) -> _F: ...

# geosmc.dynamics
def inertia_matrix(q: ArrayLike, inertia: ArrayLike, m0: float) -> _F: ...
def coriolis_matrix(
    q: ArrayLike, qdot: ArrayLike, inertia: ArrayLike, m0: float, h: ArrayLike | None = None
) -> _F: ...
def euler_rhs(q: ArrayLike, omega: ArrayLike, tau: ArrayLike, inertia: ArrayLike) -> _Pair: ...
def lagrange_qddot(
    q: ArrayLike, qdot: ArrayLike, tau: ArrayLike, inertia: ArrayLike, m0: float
) -> _F: ...
def generalized_torque(q: ArrayLike, tau: ArrayLike) -> _F: ...
def body_torque(q: ArrayLike, tau_bar: ArrayLike) -> _F: ...
def tracking_error(
    q: ArrayLike,
    omega: ArrayLike,
    q_d: ArrayLike,
    omega_d: ArrayLike,
    inertia: ArrayLike,
    *,
    lam: float = 0.1,
    tau: ArrayLike | None = None,
    omega_d_dot: ArrayLike | None = None,
) -> TrackingError: ...

@final
class TrackingError:
    def __new__(
        cls,
        q_e: ArrayLike,
        omega_e: ArrayLike,
        qdot_e: ArrayLike,
        p_e: ArrayLike,
        w_r: ArrayLike,
        tau_c: ArrayLike,
    ) -> TrackingError: ...
    def __getnewargs__(self) -> tuple[_F, _F, _F, _F, _F, _F]: ...
    @property
    def q_e(self) -> _F: ...
    @property
    def omega_e(self) -> _F: ...
    @property
    def qdot_e(self) -> _F: ...
    @property
    def p_e(self) -> _F: ...
    @property
    def w_r(self) -> _F: ...
    @property
    def tau_c(self) -> _F: ...

@final
class RigidBody:
    def __new__(cls, inertia: ArrayLike) -> RigidBody: ...
    def __getnewargs__(self) -> tuple[_F]: ...
    @property
    def inertia(self) -> _F: ...
    def step(self, q: ArrayLike, omega: ArrayLike, tau: ArrayLike, dt: float) -> _Pair: ...

# controllers
_Plant = Literal["euler", "lagrange"]

@disjoint_base
class Controller:
    def __new__(cls, *_args: Any, **_kwargs: Any) -> Self: ...
    def torque(
        self,
        q: ArrayLike,
        omega: ArrayLike,
        q_d: ArrayLike,
        omega_d: ArrayLike,
        omega_d_dot: ArrayLike | None = None,
        t: float = 0.0,
        *,
        wheel_momentum: ArrayLike | None = None,
    ) -> _F: ...
    def diagnostics(
        self, q: ArrayLike, omega: ArrayLike, q_d: ArrayLike, omega_d: ArrayLike
    ) -> dict[str, Any]: ...
    def reset(self) -> None: ...
    @property
    def state(self) -> dict[str, Any]: ...
    @property
    def inertia(self) -> _F: ...
    @property
    def params(self) -> dict[str, Any]: ...
    def with_inertia(self, inertia: ArrayLike) -> Self: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __getnewargs_ex__(self) -> tuple[tuple[Any, ...], dict[str, Any]]: ...
    def __getstate__(self) -> dict[str, Any]: ...
    def __setstate__(self, state: dict[str, Any]) -> None: ...

def laws() -> list[dict[str, Any]]: ...

# closed loop
class SimulationError(RuntimeError): ...

RECORD_COLUMNS: list[str]
RECORD_WIDTHS: list[int]
MONTE_CARLO_METRICS: list[str]

def model_inertia(
    inertia: ArrayLike, inertia_model: ArrayLike | None = None, inertia_scale: float | None = None
) -> _F: ...
def steps(t_final: float, dt: float) -> int: ...
def simulate(
    controller: Any,
    *,
    inertia: ArrayLike,
    q0: ArrayLike,
    omega0: ArrayLike,
    q_d0: ArrayLike,
    omega_d: ArrayLike,
    omega_d_amplitude: ArrayLike | None = None,
    omega_d_frequency: float = 0.0,
    noise: tuple[float, float] | None = None,
    seed: int = 0,
    tau_max: float | None = None,
    disturbance: ArrayLike | None = None,
    t_final: float = 100.0,
    dt: float = 1e-3,
    record_every: int = 1,
    plant: _Plant = "euler",
    actuator: tuple[Any, ...] | None = None,
    sensors: tuple[Any, ...] | None = None,
) -> dict[str, Any]: ...

# flight sensors and the MEKF
def check_sensor(kind: str, spec: tuple[Any, ...]) -> None: ...

# reaction wheels
def check_wheels(
    axes: ArrayLike,
    spin_inertia: ArrayLike,
    max_torque: ArrayLike,
    max_speed: ArrayLike,
    speed0: ArrayLike,
    friction: tuple[ArrayLike, ArrayLike] | None,
) -> _F: ...
def pyramid_axes(cant: float) -> _F: ...
def simulate_batch(
    controller: Any,
    *,
    inertia: ArrayLike,
    q0: Sequence[ArrayLike],
    omega0: Sequence[ArrayLike],
    q_d0: Sequence[ArrayLike],
    seeds: Sequence[int],
    omega_d: ArrayLike,
    omega_d_amplitude: ArrayLike | None = None,
    omega_d_frequency: float = 0.0,
    noise: tuple[float, float] | None = None,
    tau_max: float | None = None,
    disturbance: ArrayLike | None = None,
    t_final: float = 100.0,
    dt: float = 1e-3,
    record_every: int = 1,
    plant: _Plant = "euler",
    actuator: tuple[Any, ...] | None = None,
    sensors: tuple[Any, ...] | None = None,
    threads: int | None = None,
    isa: str | None = None,
) -> dict[str, Any]: ...
def monte_carlo(
    controller: Controller,
    *,
    start: int,
    stop: int,
    threads: int | None = None,
    inertia: ArrayLike,
    inertia_spread: float = 0.0,
    q0: ArrayLike | None = None,
    omega0: ArrayLike | None = None,
    omega0_max: float = 0.0,
    q_d0: ArrayLike | None = None,
    omega_d: ArrayLike,
    omega_d_amplitude: ArrayLike | None = None,
    omega_d_frequency: float = 0.0,
    noise: tuple[float, float] | None = None,
    seed: int = 0,
    tau_max: float | None = None,
    disturbance: ArrayLike | None = None,
    t_final: float = 100.0,
    dt: float = 1e-3,
    actuator: tuple[Any, ...] | None = None,
    sensors: tuple[Any, ...] | None = None,
    lanes: int | str = "auto",
    isa: str = "auto",
    precision: str = "f64",
) -> dict[str, Any]: ...
def halt_studies() -> None: ...
def resume_studies() -> None: ...
