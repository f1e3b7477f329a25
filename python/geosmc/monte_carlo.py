"""Batch Monte Carlo studies of the closed loop, in parallel in Rust.

:func:`monte_carlo` runs ``runs`` closed loops whose parameters (initial attitude and rate,
desired attitude, a random ±``inertia_spread`` perturbation of the controller's M̂) are drawn
from ``(seed, run index)`` alone, so the results are identical for any thread count, chunking
or executor. Runs execute in the Rust core on rayon with the GIL released; only metrics are
kept, never trajectories.
"""

from __future__ import annotations

import inspect
import math
import os
import warnings
from collections.abc import Iterable
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geosmc import _core
from geosmc._core import SimulationError
from geosmc.actuators import ReactionWheels
from geosmc.controllers import name as controller_name
from geosmc.sensors import Mekf, Sensors, estimation_spec
from geosmc.simulation import (
    TABLE1,
    _noise_pair,
    actuator_spec,
    arrays_match,
    check_auto,
    check_count,
    check_flag,
    check_real,
    check_seed,
    npz_path,
    read_npz,
    resolve,
)

#: The per-run metric arrays a study returns (the core's names; the same names as in
#: :func:`geosmc.metrics.run_metrics` and the summaries of ``reproduce``).
METRICS = tuple(_core.MONTE_CARLO_METRICS)

#: The most threads a study may ask for (results do not depend on the thread count; more
#: only adds start-up cost). The core refuses more too.
MAX_THREADS = 256

#: The per-run parameters a study returns.
PARAMETERS = ("index", "q0", "omega0", "q_d0", "inertia_model")

#: The plant and scenario keys a study accepts as overrides (Euler's equations only; ``q0``,
#: ``q_d0`` and ``noise`` are arguments of :func:`monte_carlo`).
_PLANT_KEYS = tuple(k for k in TABLE1 if k not in ("plant", "q0", "q_d0", "noise"))


#: The trailing shape of each per-run parameter array (one row per run).
_PARAMETER_SHAPES = {"index": (), "q0": (4,), "omega0": (3,), "q_d0": (4,), "inertia_model": (3, 3)}

#: The bytes of one run's row of a result: every metric, every parameter and ``failed_step``,
#: 8 bytes each.
BYTES_PER_RUN = 8 * (len(METRICS) + sum(math.prod(s) for s in _PARAMETER_SHAPES.values()) + 1)

#: The largest result a study may build: 4 GiB (about 16 million runs). Its chunks and their
#: concatenation hold it about twice at the peak, so a larger study is refused up front,
#: saying what it needs, rather than grown until memory runs out.
RESULT_LIMIT = 4 * 2**30


@dataclass(frozen=True, eq=False)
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

    def __getitem__(self, key: str | int) -> Any:
        """``r["peak_tau"]``: a metric or parameter, one entry per run; ``r[i]``: run ``i``
        (negative counts from the end) as a dict of its values (copies), with ``converged``
        and ``attitude_converged``."""
        if isinstance(key, str):
            if key not in self.data:
                raise KeyError(f"{key!r}: not a metric or parameter of the study")
            return self.data[key]
        if isinstance(key, bool | np.bool_) or not isinstance(key, int | np.integer):
            raise TypeError(f"key: must be a name or a run index, got {type(key).__name__}")
        n = len(self)
        i = int(key) + n if key < 0 else int(key)
        if not 0 <= i < n:
            raise IndexError(f"run {key} of a study of {n}")
        return {
            name: np.array(a[i]) if a.ndim > 1 else a[i].item()
            for name, a in self.to_dict().items()
        }

    def __len__(self) -> int:
        return int(self.data["index"].shape[0])

    @property
    def converged(self) -> NDArray[np.bool_]:
        return np.asarray(self.data["q_err_final"] < self.tol)

    @property
    def attitude_converged(self) -> NDArray[np.bool_]:
        return np.asarray(self.data["attitude_err_final"] < self.tol)

    @property
    def failed(self) -> int:
        """The number of runs whose state became non-finite (their metrics are NaN)."""
        return int(np.count_nonzero(self.data["failed_step"] >= 0))

    def __eq__(self, other: object) -> bool:
        """Equal names and tolerance and bit-identical arrays (NaN matches NaN)."""
        if not isinstance(other, MonteCarloResult):
            return NotImplemented
        return self.allclose(other, rtol=0.0, atol=0.0) and self.tol == other.tol

    __hash__ = None  # type: ignore[assignment]  # the arrays are mutable

    def allclose(self, other: MonteCarloResult, rtol: float = 1e-9, atol: float = 0.0) -> bool:
        """The same controller, scenario and arrays, every value within ``atol + rtol·|b|``
        (``numpy.allclose``; NaN matches NaN)."""
        return (
            self.controller == other.controller
            and self.scenario == other.scenario
            and self.data.keys() == other.data.keys()
            and all(
                arrays_match(a, other.data[k], rtol=rtol, atol=atol) for k, a in self.data.items()
            )
        )

    def save(self, path: str | Path) -> Path:
        """Writes the study to an ``.npz`` file; returns the path written (``path``, with
        ``.npz`` appended when it has another suffix)."""
        meta = {"controller": self.controller, "scenario": self.scenario, "tol": self.tol}
        np.savez(npz_path(path), **meta, **self.data)
        return npz_path(path)

    @classmethod
    def load(cls, path: str | Path) -> MonteCarloResult:
        """Reads a study written by :meth:`save` (the path given to ``save`` or the one it
        returned), checking the names, shapes, dtypes and finiteness (NaN only in metrics)."""
        path, arrays = read_npz(path, cls.__name__)

        def bad(what: str) -> ValueError:
            return ValueError(f"{path}: not a geosmc MonteCarloResult: {what}")

        meta = ("controller", "scenario", "tol")
        want = {*meta, *METRICS, *PARAMETERS, "failed_step"}
        if sorted(arrays) != sorted(want):
            raise bad(f"arrays {sorted(set(arrays) ^ want)} missing or unknown")
        for key in meta[:2]:
            if arrays[key].shape != () or arrays[key].dtype.kind != "U":
                raise bad(f"{key} must be a string")
        tol = arrays.pop("tol")
        if tol.shape != () or tol.dtype != np.float64 or not (np.isfinite(tol) and tol > 0):
            raise bad("tol must be a positive float")
        runs = arrays["index"].shape[0] if arrays["index"].ndim == 1 else -1
        for name, a in arrays.items():
            if name in meta:
                continue
            trailing = _PARAMETER_SHAPES.get(name, ())
            if a.shape != (runs, *trailing):
                raise bad(f"{name} must have shape {(runs, *trailing)}, got {a.shape}")
            integer = name in ("index", "failed_step")
            if (a.dtype.kind in "iu") != integer or (not integer and a.dtype != np.float64):
                raise bad(f"{name} must be {'integer' if integer else 'float64'}, got {a.dtype}")
            if name in PARAMETERS and not np.isfinite(a).all():
                raise bad(f"{name} must be finite")
        return cls(
            controller=str(arrays.pop("controller")),
            scenario=str(arrays.pop("scenario")),
            tol=float(tol),
            data=arrays,
        )

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``, one row per run: the metrics, ``converged``,
        ``attitude_converged``, ``failed_step`` and the parameters flattened (``q0_0`` …
        ``q0_3``, ``inertia_model_0_0`` …). Needs pandas (``pip install 'geosmc[pandas]'``)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError(
                "MonteCarloResult.to_pandas needs pandas: pip install 'geosmc[pandas]'"
            ) from None
        columns: dict[str, NDArray[Any]] = {}
        for name, a in self.to_dict().items():
            if a.ndim == 1:
                columns[name] = a
                continue
            for idx in np.ndindex(*a.shape[1:]):
                columns["_".join([name, *map(str, idx)])] = a[(slice(None), *idx)]
        return pd.DataFrame(columns)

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
    errors: str = "warn",
    lanes: int | str = "auto",
    isa: str = "auto",
    precision: str = "f64",
    actuator: ReactionWheels | None = None,
    sensors: Sensors | None = None,
    estimator: str | Mekf | None = None,
    **overrides: Any,
) -> MonteCarloResult:
    """Runs a Monte Carlo study of the closed loop of a Table 1 scenario.

    Args:
        runs: the number of runs (≥ 0; at most what a 4 GiB result holds,
            :data:`RESULT_LIMIT`, about 16 million: a larger study is refused, saying how much
            it needs).
        controller: a compiled controller object (its gains and its model M̂, the nominal one)
            or a registry name (Table 1's gains); see :func:`geosmc.simulate`. Python
            controllers run in :func:`geosmc.simulate` only.
        scenario: the Table 1 scenario whose body, gains, model, noise and reference the
            study takes (see :func:`geosmc.simulate`); the starts and models are drawn
            around it by the arguments below (by default q0 uniform on S³ and a 30 % model
            spread). Its single run is ``inertia_spread=0.0, q0=geosmc.TABLE1["q0"]``.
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
        chunk_size: runs per chunk (default: about 20 chunks, each a multiple of 16 runs).
        t_final, dt: the length and sample time of each run (s).
        tol: the convergence threshold of ``converged`` / ``attitude_converged``.
        errors: what a run whose state or torque becomes non-finite (or whose ‖τ‖² or
            energy overflows the precision) does: ``"warn"`` (a
            ``RuntimeWarning`` with the count and the first such run; the default),
            ``"raise"`` (a :class:`geosmc.SimulationError` for the first such run, after the
            study) or ``"ignore"``. Its metrics are NaN and ``failed_step`` says when;
            :attr:`MonteCarloResult.failed` counts them.
        lanes: how many runs advance side by side in SIMD lanes (the batch engine):
            ``"auto"`` (one register per value: float64 8 with AVX-512, 4 with AVX2, else 2;
            float32 8 with AVX2 or AVX-512, else 4), 1 (one run at a time, the scalar path),
            or the width ``"auto"`` picks, given explicitly (only that width is built per
            precision and instruction set; another is a ``ValueError`` that names the built
            ones).
            Every run's metrics are the same bits at any width and instruction set.
        isa: the instruction set of the lanes: ``"auto"`` (the widest the CPU has: AVX-512,
            then AVX2 + FMA, then the build's baseline), ``"baseline"`` (SSE2 on x86-64),
            ``"avx2"`` or ``"avx512"`` (F, DQ and VL; float32 runs its AVX2 copy there, which
            was faster); one the CPU lacks is a ``ValueError``. Results do not depend on it.
        precision: ``"f64"`` (the default) or ``"f32"``: the whole study (the body, the
            controller's gains and model, the draws, the reference, ``dt``) with every number
            rounded to float32, integrated in float32; the metrics are reported as float64
            (exactly). Run ``i`` is the same run in either precision (the same random numbers),
            so the two can be compared run by run. A value that rounds to 0 or ∞ in float32
            (a gain, ``dt``, a limit, the inertia or its inverse) is a ``ValueError`` naming it.
        actuator: ``None`` (ideal torque) or a :class:`geosmc.ReactionWheels`: every run flies
            these wheels (the same initial speeds and failures; ``inertia`` is the whole
            spacecraft's), in the lanes as on ideal torque. The draws are the same, so run
            ``i`` on wheels and run ``i`` without them start alike.
        sensors, estimator: as for :func:`geosmc.simulate`: every run flies the same star
            tracker and gyro through the MEKF, drawn from stream ``i`` of ``seed``, in place
            of the paper's noise (give ``noise=None`` with a noisy scenario). The metrics
            are the truth's.
        **overrides: the keys of :data:`geosmc.TABLE1` except ``plant``, ``q0``, ``q_d0`` and
            ``noise`` (arguments above); the model (``inertia_model`` or ``inertia_scale``);
            with a controller name, that law's gains.

    Raises:
        TypeError: a keyword that does not apply (as for :func:`geosmc.simulate`).
        ValueError: a parameter breaks its rule (the message names it).
        SimulationError: with ``errors="raise"``, a run became non-finite.
    """
    if errors not in ("warn", "raise", "ignore"):
        raise ValueError(f"errors: must be 'warn', 'raise' or 'ignore', got {errors!r}")
    if not (isinstance(precision, str) and precision in ("f64", "f32")):
        raise ValueError(f"precision: must be 'f64' or 'f32', got {precision!r}")
    runs = check_count(runs, "runs")
    if runs * BYTES_PER_RUN > RESULT_LIMIT:
        raise ValueError(
            f"runs: {runs} runs need {runs * BYTES_PER_RUN / 2**30:.3g} GiB of results "
            f"({BYTES_PER_RUN} bytes a run; limit {RESULT_LIMIT // 2**30} GiB); run the study "
            "in parts, each with its own seed"
        )
    progress = check_flag(progress, "progress")
    lanes, isa = check_auto(lanes, "lanes"), check_auto(isa, "isa")
    check_seed(seed)
    tol = check_real(tol, "tol")
    if tol <= 0:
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
        controller,
        scenario,
        overrides,
        caller="monte_carlo",
        plant_keys=_PLANT_KEYS,
        own=tuple(inspect.signature(monte_carlo).parameters),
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
        lanes=lanes,
        isa=isa,
        precision=precision,
        actuator=actuator_spec(actuator),
        sensors=estimation_spec(sensors, estimator),
    )
    if threads is not None:
        threads = check_count(threads, "threads", low=1, high=MAX_THREADS)
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise TypeError(
            "executor: must be None, a concurrent.futures.Executor or a dask.distributed "
            f"Client (an object with a submit method), got {type(executor).__name__}"
        )
    workers = threads or os.cpu_count() or 1
    if chunk_size is None:
        # A multiple of 16 runs: whole batches of lanes at every width.
        size = 16 * math.ceil(max(8, math.ceil(runs / 20), workers) / 16)
    else:
        size = check_count(chunk_size, "chunk_size", low=1)
    chunks = _chunks(runs, size) or [(0, 0)]
    name = controller_name(ctrl)
    bar = None
    if progress and len(chunks) > 1:
        from tqdm.auto import tqdm

        bar = tqdm(total=runs, unit="run", desc=f"monte_carlo {name}/{scenario}")
    _core.resume_studies()
    futures: list[Any] = []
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
    except KeyboardInterrupt:
        # Ctrl-C: nothing may keep running. Pending chunks are cancelled; chunks running on
        # this process's threads stop within 1024 steps (halt_studies); a remote worker's
        # running chunk ends on its own, and its result is dropped.
        for fut in futures:
            fut.cancel()
        _core.halt_studies()
        raise
    finally:
        if bar is not None:
            bar.close()
    result = MonteCarloResult(controller=name, scenario=scenario, tol=tol, data=_concat(parts))
    _report_failures(result, errors, dt, "float32" if precision == "f32" else "float64")
    return result


def _report_failures(result: MonteCarloResult, errors: str, dt: float, precision: str) -> None:
    """Warns of (or raises for) the runs whose state became non-finite, as ``errors`` says."""
    if errors == "ignore" or result.failed == 0:
        return
    steps = result.data["failed_step"]
    first = int(np.flatnonzero(steps >= 0)[0])
    step = int(steps[first])
    message = (
        f"{result.failed} of {len(result)} runs became non-finite; the first is run {first} "
        f"(index {int(result.data['index'][first])}), at step {step} (t = {step * dt:g} s). "
        "A state that diverges needs a smaller dt or a torque limit; a torque, ‖τ‖² or energy "
        f"that overflows {precision}, a model and gains inside its range"
    )
    if errors == "raise":
        raise SimulationError(message, step, step * dt)
    warnings.warn(message, RuntimeWarning, stacklevel=3)
