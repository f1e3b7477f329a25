"""The sampled-data closed loop of §5: :func:`simulate` and its result.

Each step of length ``dt``: measure (with the paper's noise if enabled), compute τ once, hold
it over the step (zero-order hold), advance the plant with RK4, renormalize q. The energy is
``E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½``. Everything runs in the Rust core with the GIL released.

The scenarios are the paper's Table 1 setup (see :data:`TABLE1`):

- ``"ideal"``: the controller knows M;
- ``"uncertain_plus"`` / ``"uncertain_minus"``: the controller uses M̂ = 1.3 M / 0.7 M;
- ``"noisy"``: measurement noise ``q_m = (q + n1 ν)/‖q + n1 ν‖``, ``ω_m = ω + n2 u`` with
  ``n1, n2 ~ U(0, 0.1)``, ``ν ~ N(0, I4)``, ``u ~ N(0, I3)`` drawn every sample (seeded).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geosmc import _core

#: The inertia of the paper's simulations, eq:M (kg m²).
PAPER_INERTIA = np.array(
    [[3.6046, -0.0706, 0.1491], [-0.0706, 8.6868, 0.0449], [0.1491, 0.0449, 9.3484]]
)

_U = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)

#: Table 1 of the paper, with the decisions of NOTES where it is silent.
TABLE1: dict[str, Any] = {
    "inertia": PAPER_INERTIA,
    "inertia_model": None,  # None: inertia_scale * inertia
    "inertia_scale": 1.0,
    "m0": 6.0,
    "lam": 0.1,
    "k_r": 3.0 * np.eye(4),
    "lambda_": 0.1 * np.eye(4),
    "k_s": 3.0 * np.eye(4),
    "q0": np.concatenate([[0.0], _U]),
    "omega0": np.zeros(3),
    "q_d0": np.array([1.0, 0.0, 0.0, 0.0]),
    "omega_d": np.array([0.0, 0.0, 0.1]),
    "omega_d_amplitude": None,
    "omega_d_frequency": 0.0,
    "noise": None,
    "sign_mode": "none",
    "hysteresis": 0.1,
    "tau_max": None,
    "disturbance": None,
    "plant": "euler",
}

#: The paper's four cases, as overrides of :data:`TABLE1`.
SCENARIOS: dict[str, dict[str, Any]] = {
    "ideal": {},
    "uncertain_plus": {"inertia_scale": 1.3},
    "uncertain_minus": {"inertia_scale": 0.7},
    "noisy": {"noise": (0.1, 0.1)},
}

#: The controllers :func:`simulate` knows.
CONTROLLERS = ("gsmc", "euclidean_smc")

#: Human-readable names, used in plots and summaries.
CONTROLLER_LABELS = {
    "gsmc": "GSMC (eq:CtrlS1)",
    "euclidean_smc": "Euclidean SMC (eq:s0, reconstruction)",
}


@dataclass(frozen=True)
class SimulationResult:
    """The record of one closed-loop run; every array has one row per recorded sample.

    ``q_err[k] = ‖q_e − 1̄‖`` and ``s`` are evaluated at the true state; ``q_err_measured``
    and ``s_measured`` at the measurement the controller saw (equal without noise).
    ``s`` is the GSMC's eq:s1, or the baseline's eq:s0.
    """

    controller: str
    scenario: str
    t: NDArray[np.float64]
    q: NDArray[np.float64]
    omega: NDArray[np.float64]
    q_d: NDArray[np.float64]
    omega_d: NDArray[np.float64]
    tau: NDArray[np.float64]
    s: NDArray[np.float64]
    s_measured: NDArray[np.float64]
    q_err: NDArray[np.float64]
    q_err_measured: NDArray[np.float64]
    energy: NDArray[np.float64]

    _ARRAYS = (
        "t",
        "q",
        "omega",
        "q_d",
        "omega_d",
        "tau",
        "s",
        "s_measured",
        "q_err",
        "q_err_measured",
        "energy",
    )

    def to_dict(self) -> dict[str, Any]:
        """A plain dict of the arrays (and the two names), e.g. for ``pandas.DataFrame``."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def save(self, path: str | Path) -> Path:
        """Writes the result to an ``.npz`` file; returns its path."""
        path = Path(path)
        arrays = {name: getattr(self, name) for name in self._ARRAYS}
        np.savez(path, controller=self.controller, scenario=self.scenario, **arrays)
        return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Reads a result written by :meth:`save`."""
        with np.load(Path(path), allow_pickle=False) as data:
            arrays = {name: np.array(data[name]) for name in cls._ARRAYS}
            return cls(controller=str(data["controller"]), scenario=str(data["scenario"]), **arrays)

    def norms(self) -> dict[str, NDArray[np.float64]]:
        """‖s‖, ‖s_measured‖ and ‖τ‖ per sample."""
        return {
            "s": np.linalg.norm(self.s, axis=1),
            "s_measured": np.linalg.norm(self.s_measured, axis=1),
            "tau": np.linalg.norm(self.tau, axis=1),
        }


def scenario_parameters(scenario: str, overrides: Mapping[str, Any] | None = None) -> dict:
    """The full parameter set of a scenario of Table 1 with ``overrides`` applied."""
    if scenario not in SCENARIOS:
        raise ValueError(f"scenario: must be one of {sorted(SCENARIOS)}, got {scenario!r}")
    params = {**TABLE1, **SCENARIOS[scenario]}
    for key, value in (overrides or {}).items():
        if key not in TABLE1:
            raise TypeError(
                f"simulate() got an unknown override {key!r}; known: {', '.join(sorted(TABLE1))}"
            )
        params[key] = value
    if params["noise"] is not None:
        params["noise"] = _noise_pair(params["noise"])
    return params


def _noise_pair(noise: Any) -> tuple[float, float]:
    """``noise`` as ``(n1_max, n2_max)``: a pair, or one number for both."""
    rule = f"noise: must be None, a number or a pair (n1_max, n2_max), got {noise!r}"
    try:
        values = np.asarray(noise, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(rule) from None
    if values.size == 1 and np.ndim(noise) == 0:
        return (float(values[0]), float(values[0]))
    if values.size != 2:
        raise ValueError(rule)
    return (float(values[0]), float(values[1]))


def check_seed(seed: Any) -> int:
    """``seed`` as an int in ``[0, 2**64)``, or a ValueError naming it."""
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= seed < 2**64:
        raise ValueError(f"seed: must be an integer in [0, 2**64), got {seed!r}")
    return int(seed)


def simulate(
    controller: str = "gsmc",
    scenario: str = "ideal",
    *,
    t_final: float = 100.0,
    dt: float = 1e-3,
    record_every: int = 1,
    seed: int = 0,
    **overrides: Any,
) -> SimulationResult:
    """Runs the sampled-data closed loop of a Table 1 scenario.

    Args:
        controller: ``"gsmc"`` (eq:CtrlS1) or ``"euclidean_smc"`` (eq:s0, a reconstruction).
        scenario: ``"ideal"``, ``"uncertain_plus"``, ``"uncertain_minus"`` or ``"noisy"``.
        t_final: the run covers ``[0, N dt]`` with ``N = round(t_final / dt)`` (s).
        dt: the sample time (s), > 0.
        record_every: record every k-th sample (k ≥ 1).
        seed: the seed of the measurement noise.
        **overrides: any key of :data:`TABLE1`: ``inertia`` (plant M), ``inertia_model``
            (controller M̂, default ``inertia_scale * inertia``), ``m0``, ``lam``, ``k_r``,
            ``lambda_``, ``k_s``, ``q0``, ``omega0``, ``q_d0``, ``omega_d`` (constant, or the
            offset of a sinusoid ``omega_d + omega_d_amplitude * sin(omega_d_frequency t)``),
            ``noise`` (None, a number or ``(n1_max, n2_max)``), ``sign_mode`` (``"none"``,
            ``"memoryless"``, ``"hysteresis"``), ``hysteresis`` (δ), ``tau_max`` (|τ_i| limit,
            N m), ``disturbance`` (constant torque, N m), ``plant`` (``"euler"`` or
            ``"lagrange"``).

    Raises:
        ValueError: a parameter breaks its rule (the message names it).
        SimulationError: the state became non-finite (with the step and time).
    """
    if controller not in CONTROLLERS:
        raise ValueError(f"controller: must be one of {list(CONTROLLERS)}, got {controller!r}")
    params = scenario_parameters(scenario, overrides)
    check_seed(seed)
    if isinstance(record_every, bool) or not isinstance(record_every, int | np.integer):
        raise ValueError(f"record_every: must be an integer >= 1, got {record_every!r}")
    out = _core.simulate(
        controller,
        t_final=t_final,
        dt=dt,
        # Any value above the step count records only t = 0; 2**62 exceeds every valid count.
        record_every=int(min(record_every, 2**62)),
        seed=int(seed),
        **params,
    )
    return SimulationResult(controller=controller, scenario=scenario, **out)
