"""Batch Monte Carlo studies of the closed loop, in parallel in Rust.

:func:`monte_carlo` runs ``runs`` closed loops whose parameters (initial attitude and rate,
desired attitude, a random ±``inertia_spread`` perturbation of the controller's M̂) are drawn
from ``(seed, run index)`` alone, so the results are identical for any thread count, chunking
or executor. Runs execute in the Rust core on rayon with the GIL released; only metrics are
kept, never trajectories.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from concurrent.futures import Executor
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geosmc import _core
from geosmc.controllers import name as controller_name
from geosmc.simulation import TABLE1, _noise_pair, check_seed, resolve

#: The per-run metric arrays a study returns (the core's names; the same names as in
#: :func:`geosmc.metrics.run_metrics` and the summaries of ``reproduce``).
METRICS = tuple(_core.MONTE_CARLO_METRICS)

#: The per-run parameters a study returns.
PARAMETERS = ("index", "q0", "omega0", "q_d0", "inertia_model")

#: The plant and scenario keys a study accepts as overrides (Euler's equations only; ``q0``,
#: ``q_d0`` and ``noise`` are arguments of :func:`monte_carlo`).
_PLANT_KEYS = tuple(k for k in TABLE1 if k not in ("plant", "q0", "q_d0", "noise"))


@dataclass(frozen=True)
class MonteCarloResult:
    """One row per run. ``data`` holds the metric arrays (:data:`METRICS`), the parameters
    used (:data:`PARAMETERS`) and ``failed_step`` (−1 for a finite run, else the step at which
    the state became non-finite; its metrics are NaN). ``t_last_s_above_0.01`` is NaN for a
    controller without a sliding variable.

    ``converged`` is the paper's criterion on S³, final ``‖q_e − 1̄‖ < tol``;
    ``attitude_converged`` ignores the sign of q_e (final ``min ‖q_e ∓ 1̄‖ < tol``), which is
    what matters on SO(3) and for the sign-switching laws.
    """

    controller: str
    scenario: str
    tol: float
    data: dict[str, NDArray[Any]]

    def __getitem__(self, name: str) -> NDArray[Any]:
        return self.data[name]

    def __len__(self) -> int:
        return int(self.data["index"].shape[0])

    @property
    def converged(self) -> NDArray[np.bool_]:
        return np.asarray(self.data["q_err_final"] < self.tol)

    @property
    def attitude_converged(self) -> NDArray[np.bool_]:
        return np.asarray(self.data["attitude_err_final"] < self.tol)

    def to_dict(self) -> dict[str, NDArray[Any]]:
        """A plain dict of every array, with ``converged`` and ``attitude_converged``."""
        return {
            **self.data,
            "converged": self.converged,
            "attitude_converged": self.attitude_converged,
        }


def _run_chunk(
    controller: Any, params: dict[str, Any], start: int, stop: int, threads: int | None
) -> dict[str, NDArray[Any]]:
    """Runs ``start..stop`` of a study (module level so that executors can pickle it)."""
    return dict(_core.monte_carlo(controller, start=start, stop=stop, threads=threads, **params))


def _chunks(runs: int, size: int) -> list[tuple[int, int]]:
    return [(a, min(a + size, runs)) for a in range(0, runs, size)]


def _concat(parts: Iterable[dict[str, NDArray[Any]]]) -> dict[str, NDArray[Any]]:
    parts = list(parts)
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}


def monte_carlo(
    runs: int,
    *,
    controller: Any = "gsmc",
    scenario: str = "ideal",
    inertia_spread: float = 0.3,
    noise: Any = "scenario",
    q0: Any = "random",
    omega0_max: float = 0.0,
    q_d0: Any = "scenario",
    seed: int = 0,
    threads: int | None = None,
    progress: bool = True,
    executor: Executor | Any | None = None,
    chunk_size: int | None = None,
    t_final: float = 100.0,
    dt: float = 1e-3,
    tol: float = 1e-3,
    **overrides: Any,
) -> MonteCarloResult:
    """Runs a Monte Carlo study of the closed loop of a Table 1 scenario.

    Args:
        runs: the number of runs (≥ 0).
        controller: a compiled controller object (its gains and its model M̂, the nominal one)
            or a registry name (Table 1's gains); see :func:`geosmc.simulate`. Python
            controllers run in :func:`geosmc.simulate` only.
        scenario: the Table 1 scenario the runs start from (see :func:`geosmc.simulate`).
        inertia_spread: each run's M̂ is the nominal one with every entry scaled by
            ``1 + spread·u``, ``u ~ U(−1, 1)`` (symmetric, redrawn until positive definite);
            the controller is rebuilt with it (``with_inertia``, m0 clamped into
            ``[λmin(M̂), λmax(M̂)]``). 0 keeps M̂.
        noise: ``"scenario"`` (the scenario's), None, a number or ``(n1_max, n2_max)``.
        q0: ``"random"`` (uniform on S³) or one quaternion for every run.
        omega0_max: ω(0) uniform in the ball of this radius (rad/s), around ``omega0``.
        q_d0: ``"scenario"`` (Table 1's 1̄), ``"random"`` (uniform on S³) or a quaternion.
        seed: the seed of the parameters and of the noise (run i uses stream i).
        threads: threads for the local run (None: all cores); with an executor, threads per
            chunk (default 1: the executor provides the parallelism).
        progress: show a tqdm progress bar when there is more than one chunk.
        executor: any ``concurrent.futures.Executor`` or a ``dask.distributed.Client``:
            chunks are submitted to it and gathered in order.
        chunk_size: runs per chunk (default: about 20 chunks, at least 8 runs each).
        t_final, dt: the length and sample time of each run (s).
        tol: the convergence threshold of ``converged`` / ``attitude_converged``.
        **overrides: the keys of :data:`geosmc.TABLE1` except ``plant``, ``q0``, ``q_d0`` and
            ``noise`` (arguments above); the model (``inertia_model`` or ``inertia_scale``);
            with a controller name, that law's gains.

    Raises:
        TypeError: a keyword that does not apply (as for :func:`geosmc.simulate`).
        ValueError: a parameter breaks its rule (the message names it).
    """
    if isinstance(runs, bool) or not isinstance(runs, int | np.integer) or runs < 0:
        raise ValueError(f"runs: must be a non-negative integer, got {runs!r}")
    check_seed(seed)
    if not (isinstance(tol, int | float) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol: must be a positive number, got {tol!r}")
    for key in ("q0", "q_d0", "noise"):
        if key in overrides:
            raise TypeError(f"monte_carlo() takes {key!r} as its own argument, not an override")
    if "plant" in overrides:
        raise TypeError(
            "monte_carlo() integrates Euler's equations only (there is no plant= argument); "
            "use simulate(..., plant='lagrange') for the Lagrangian form"
        )
    ctrl, params = resolve(
        controller, scenario, overrides, caller="monte_carlo", plant_keys=_PLANT_KEYS
    )
    if isinstance(q0, str):
        if q0 != "random":
            raise ValueError(f"q0: must be 'random' or a quaternion, got {q0!r}")
        params["q0"] = None
    else:
        params["q0"] = q0
    if isinstance(q_d0, str):
        if q_d0 not in ("scenario", "random"):
            raise ValueError(f"q_d0: must be 'scenario', 'random' or a quaternion, got {q_d0!r}")
        params["q_d0"] = None if q_d0 == "random" else TABLE1["q_d0"]
    else:
        params["q_d0"] = q_d0
    if isinstance(noise, str) and noise == "scenario":
        params["noise"] = params.get("noise")  # the scenario's, as resolve() read it
    else:
        params["noise"] = _noise_pair(noise)
    params.update(
        inertia_spread=inertia_spread,
        omega0_max=omega0_max,
        seed=int(seed),
        t_final=t_final,
        dt=dt,
    )
    if threads is not None and (
        isinstance(threads, bool) or not isinstance(threads, int | np.integer) or threads < 1
    ):
        raise ValueError(f"threads: must be None or an integer >= 1, got {threads!r}")
    runs = int(runs)
    workers = threads or os.cpu_count() or 1
    if chunk_size is None:
        size = max(8, math.ceil(runs / 20), workers)
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size: must be an integer >= 1, got {chunk_size!r}")
    else:
        size = chunk_size
    chunks = _chunks(runs, size) or [(0, 0)]
    name = controller_name(ctrl)
    bar = None
    if progress and len(chunks) > 1:
        from tqdm.auto import tqdm

        bar = tqdm(total=runs, unit="run", desc=f"monte_carlo {name}/{scenario}")
    try:
        if executor is None:
            parts = []
            for a, b in chunks:
                parts.append(_run_chunk(ctrl, params, a, b, threads))
                if bar is not None:
                    bar.update(b - a)
        else:
            per_chunk = threads if threads is not None else 1
            futures = [
                executor.submit(_run_chunk, ctrl, params, a, b, per_chunk) for a, b in chunks
            ]
            parts = []
            for (a, b), fut in zip(chunks, futures, strict=True):
                parts.append(fut.result())
                if bar is not None:
                    bar.update(b - a)
    finally:
        if bar is not None:
            bar.close()
    return MonteCarloResult(controller=name, scenario=scenario, tol=tol, data=_concat(parts))
