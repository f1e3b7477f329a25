"""The sampled-data closed loop of §5: :func:`simulate` and its result.

Each step of length ``dt``: measure (with the paper's noise if enabled), compute τ once, hold
it over the step (zero-order hold), advance the plant with RK4, renormalize q. The energy is
``E(t_k) = (Σ_{j<k} τ_jᵀ τ_j dt)^½``. A compiled controller runs in the Rust core with the
GIL released; a Python controller is called back every sample.

The scenarios are the paper's Table 1 setup (see :data:`TABLE1`):

- ``"ideal"``: the controller knows M;
- ``"uncertain_plus"`` / ``"uncertain_minus"``: the controller uses M̂ = 1.3 M / 0.7 M;
- ``"noisy"``: measurement noise ``q_m = (q + n1 ν)/‖q + n1 ν‖``, ``ω_m = ω + n2 u`` with
  ``n1, n2 ~ U(0, 0.1)``, ``ν ~ N(0, I4)``, ``u ~ N(0, I3)`` drawn every sample (seeded).

Every keyword is checked against what it applies to: a gain that the chosen controller does
not have, a gain given beside a controller object, or two ways of setting the model raise
``TypeError`` naming the keyword and where it belongs. Nothing is silently ignored.
"""

from __future__ import annotations

import inspect
import math
import zipfile
from collections.abc import Mapping
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from geosmc import _core
from geosmc._keywords import did_you_mean
from geosmc.actuators import ReactionWheels
from geosmc.controllers import REGISTRY, gain_names
from geosmc.controllers import name as controller_name
from geosmc.sensors import Mekf, Sensors, estimation_spec

#: The inertia of the paper's simulations, eq:M (kg m²).
PAPER_INERTIA = np.array(
    [[3.6046, -0.0706, 0.1491], [-0.0706, 8.6868, 0.0449], [0.1491, 0.0449, 9.3484]]
)

_U = np.array([1.0, 2.0, 3.0]) / np.sqrt(14.0)

#: Table 1 of the paper, with the decisions where it is silent (the docs' Decisions page):
#: the plant, the start, the reference and the disturbances. The controllers' gains are their
#: constructors' defaults (e.g. ``GSMC(M)`` is Table 1's GSMC); the model M̂ is set by the scenario.
TABLE1: dict[str, Any] = {
    "inertia": PAPER_INERTIA,
    "q0": np.concatenate([[0.0], _U]),
    "omega0": np.zeros(3),
    "q_d0": np.array([1.0, 0.0, 0.0, 0.0]),
    "omega_d": np.array([0.0, 0.0, 0.1]),
    "omega_d_amplitude": None,
    "omega_d_frequency": 0.0,
    "noise": None,
    "tau_max": None,
    "disturbance": None,
    "plant": "euler",
}

#: The keywords that set the controller's model M̂: ``inertia_model`` (M̂ itself) or
#: ``inertia_scale`` (M̂ = k M), never both. Without either, M̂ = M.
MODEL_KEYS = ("inertia_model", "inertia_scale")

#: The paper's four cases, as overrides of :data:`TABLE1` and of the model.
SCENARIOS: dict[str, dict[str, Any]] = {
    "ideal": {},
    "uncertain_plus": {"inertia_scale": 1.3},
    "uncertain_minus": {"inertia_scale": 0.7},
    "noisy": {"noise": (0.1, 0.1)},
}

#: The controllers known by name (the core's registry).
CONTROLLERS = tuple(REGISTRY)


#: Each record column's width (0: a 1-D array), from the core.
_WIDTHS = dict(zip(_core.RECORD_COLUMNS, _core.RECORD_WIDTHS, strict=True))

#: The columns with one entry per wheel (the core records four; a result keeps N).
_PER_WHEEL = ("wheel_speed", "wheel_torque")


def npz_path(path: str | Path) -> Path:
    """The file ``np.savez`` writes for ``path`` (it appends ``.npz`` when missing)."""
    path = Path(path)
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


def read_npz(path: str | Path, what: str) -> tuple[Path, dict[str, np.ndarray]]:
    """The arrays of the ``.npz`` file written by a ``save`` (given the path given to ``save``
    or the one it returned); a ``ValueError`` that says what is wrong, not numpy's advice
    about pickles, for a file that is not an ``.npz`` archive."""
    path = Path(path) if Path(path).exists() else npz_path(path)
    rule = f"{path}: not a geosmc {what}: not an .npz archive written by its save()"
    try:
        data = np.load(path, allow_pickle=False)
    except (ValueError, EOFError, zipfile.BadZipFile):
        # numpy's own message advises allow_pickle=True: wrong (and unsafe) here.
        raise ValueError(rule) from None
    if not isinstance(data, np.lib.npyio.NpzFile):  # a single .npy array
        raise ValueError(f"{rule} (a single .npy array)")
    with data:
        return path, {n: np.array(data[n]) for n in data.files}


def _flat_columns(arrays: Mapping[str, Any], lead: int) -> dict[str, NDArray[Any]]:
    """Columns for a DataFrame: each array's first ``lead`` axes become rows and its
    remaining axis one column per component (``q_0`` … ``q_3``); None arrays are left out."""
    out: dict[str, NDArray[Any]] = {}
    for name, a in arrays.items():
        if a is None:
            continue
        a = np.asarray(a)
        rows = a.reshape(-1, *a.shape[lead:])
        if rows.ndim == 1:
            out[name] = rows
        else:
            for j in range(rows.shape[1]):
                out[f"{name}_{j}"] = rows[:, j]
    return out


def _pandas(caller: str) -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(f"{caller} needs pandas: pip install 'geosmc[pandas]'") from None
    return pd


def arrays_match(a: Any, b: Any, *, rtol: float = 0.0, atol: float = 0.0) -> bool:
    """Two optional arrays agree: both None, or the same shape and values within
    ``atol + rtol·|b|`` (exactly, by default), NaN matching NaN."""
    if a is None or b is None:
        return a is None and b is None
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape:
        return False
    if rtol == 0.0 and atol == 0.0:
        return bool(np.array_equal(a, b, equal_nan=True))
    return bool(np.allclose(a, b, rtol=rtol, atol=atol, equal_nan=True))


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """The record of one closed-loop run; every array has one row per recorded sample.

    ``q_err[k] = ‖q_e − 1̄‖``, ``s`` and ``h`` are evaluated at the true state;
    ``q_err_measured`` and ``s_measured`` at the measurement the controller saw (equal
    without noise). ``s`` is the controller's sliding variable (the GSMC's eq:s1, the
    baseline's eq:s0) and ``h`` its sign; each is ``None`` for a controller without one.
    ``q_e = q_d⁻¹ ⊗ q`` (eq:qErr) and ``ω_e = ω − Rᵀ(q_e) ω_d`` are the true tracking errors.
    On reaction wheels (``actuator=``), ``wheel_speed`` and ``wheel_torque`` are
    ``(samples, N)``: each wheel's speed relative to the body (rad/s) and its motor torque
    held over the step (N m); ``tau`` is then the torque the motors deliver to the body,
    ``−Σ uᵢ ĝᵢ``. Both are ``None`` without wheels.
    With flight sensors (``sensors=``), the controller sees the MEKF's estimate and the
    record keeps it beside the truth: ``q_hat``, ``omega_hat``, ``bias_hat``, the gyro's
    reading ``omega_gyro`` and true ``bias``, the true ``estimation_error`` (rad), the
    filter's ``sigma_attitude`` and ``sigma_bias``, and ``nees`` / ``nis``
    (:mod:`geosmc.sensors`); ``q_err_measured`` is then the estimate's error. All are
    ``None`` without sensors.
    """

    controller: str
    scenario: str
    t: NDArray[np.float64]
    q: NDArray[np.float64]
    omega: NDArray[np.float64]
    q_d: NDArray[np.float64]
    omega_d: NDArray[np.float64]
    tau: NDArray[np.float64]
    s: NDArray[np.float64] | None
    s_measured: NDArray[np.float64] | None
    h: NDArray[np.float64] | None
    q_e: NDArray[np.float64]
    omega_e: NDArray[np.float64]
    q_err: NDArray[np.float64]
    q_err_measured: NDArray[np.float64]
    energy: NDArray[np.float64]
    wheel_speed: NDArray[np.float64] | None = None
    wheel_torque: NDArray[np.float64] | None = None
    q_hat: NDArray[np.float64] | None = None
    omega_hat: NDArray[np.float64] | None = None
    omega_gyro: NDArray[np.float64] | None = None
    bias_hat: NDArray[np.float64] | None = None
    bias: NDArray[np.float64] | None = None
    estimation_error: NDArray[np.float64] | None = None
    sigma_attitude: NDArray[np.float64] | None = None
    sigma_bias: NDArray[np.float64] | None = None
    nees: NDArray[np.float64] | None = None
    nis: NDArray[np.float64] | None = None

    @classmethod
    def columns(cls) -> tuple[str, ...]:
        """The names of the record's arrays (the core's columns, in order)."""
        return tuple(f.name for f in fields(cls))[2:]

    def to_dict(self) -> dict[str, Any]:
        """A plain dict of the arrays (and the two names), e.g. for ``pandas.DataFrame``."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @classmethod
    def optional(cls) -> tuple[str, ...]:
        """The columns that are None for a controller without them (s, s_measured, h), a
        run without wheels (wheel_speed, wheel_torque) or without flight sensors (q_hat …
        nis)."""
        return tuple(f.name for f in fields(cls) if "None" in str(f.type))

    def __eq__(self, other: object) -> bool:
        """Equal names and bit-identical arrays (NaN rows of an optional column match)."""
        if not isinstance(other, SimulationResult):
            return NotImplemented
        return self.allclose(other, rtol=0.0, atol=0.0)

    __hash__ = None  # type: ignore[assignment]  # the arrays are mutable

    def allclose(self, other: SimulationResult, rtol: float = 1e-9, atol: float = 0.0) -> bool:
        """The same controller, scenario and columns, every value within ``atol + rtol·|b|``
        (``numpy.allclose``; NaN matches NaN, an absent column only an absent one)."""
        return (
            self.controller == other.controller
            and self.scenario == other.scenario
            and all(
                arrays_match(getattr(self, n), getattr(other, n), rtol=rtol, atol=atol)
                for n in self.columns()
            )
        )

    def save(self, path: str | Path) -> Path:
        """Writes the result to an ``.npz`` file (absent columns are left out); returns the
        path written (``path``, with ``.npz`` appended when it has another suffix)."""
        arrays = {n: getattr(self, n) for n in self.columns() if getattr(self, n) is not None}
        np.savez(npz_path(path), controller=self.controller, scenario=self.scenario, **arrays)
        return npz_path(path)

    @classmethod
    def load(cls, path: str | Path) -> SimulationResult:
        """Reads a result written by :meth:`save`, given the path given to ``save`` or the one
        it returned. The file is checked: the names, each column's shape, float64 values,
        finite (NaN allowed only in the optional columns); a ``ValueError`` says what is wrong.
        """
        path, contents = read_npz(path, cls.__name__)
        return cls(**_checked_record(contents, path, cls.columns(), cls.optional()))

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``, one row per sample: ``t`` and every column flattened
        (``q_0`` … ``q_3``, ``omega_0`` …; absent ones left out). Needs pandas
        (``pip install 'geosmc[pandas]'``)."""
        pd = _pandas("SimulationResult.to_pandas")
        return pd.DataFrame(_flat_columns({n: getattr(self, n) for n in self.columns()}, 1))

    def norms(self) -> dict[str, NDArray[np.float64]]:
        """‖τ‖ per sample, and ‖s‖, ‖s_measured‖ where the controller has s."""
        out = {"tau": np.linalg.norm(self.tau, axis=1)}
        if self.s is not None and self.s_measured is not None:
            out["s"] = np.linalg.norm(self.s, axis=1)
            out["s_measured"] = np.linalg.norm(self.s_measured, axis=1)
        return out


def _checked_record(
    contents: dict[str, np.ndarray],
    path: Path,
    columns: tuple[str, ...],
    optional: tuple[str, ...],
    kind: str = "SimulationResult",
) -> dict[str, Any]:
    """The arguments of a :class:`SimulationResult` (or, ``kind="SimulationBatch"``, of a
    batch: every array with a leading run axis) from the arrays of a file, each rule checked
    (a ``ValueError`` naming the file and the array)."""

    def bad(what: str) -> ValueError:
        return ValueError(f"{path}: not a geosmc {kind}: {what}")

    names = {"controller", "scenario", *columns}
    if unknown := sorted(set(contents) - names):
        raise bad(f"unknown arrays {unknown}")
    if missing := sorted(names - set(contents) - set(optional)):
        raise bad(f"missing arrays {missing}")
    out: dict[str, Any] = {}
    for key in ("controller", "scenario"):
        if contents[key].shape != () or contents[key].dtype.kind != "U":
            raise bad(f"{key} must be a string")
        out[key] = str(contents[key])
    axes = 2 if kind == "SimulationBatch" else 1
    lead = contents["t"].shape
    if len(lead) != axes or min(lead) < 1:
        raise bad(
            f"t must be a {axes}-D array with at least one row, got shape {contents['t'].shape}"
        )
    for name in columns:
        a = contents.get(name)
        if a is None:
            out[name] = None
            continue
        width = _WIDTHS[name]
        if name in _PER_WHEEL and a.ndim == len(lead) + 1 and 1 <= a.shape[-1] <= width:
            width = a.shape[-1]  # one column per wheel, up to the core's four
        shape = lead if width == 0 else (*lead, width)
        if a.shape != shape:
            raise bad(f"{name} must have shape {shape}, got {a.shape}")
        if a.dtype != np.float64:
            raise bad(f"{name} must be float64, got {a.dtype}")
        finite = np.isfinite(a) | (np.isnan(a) if name in optional else False)
        if not finite.all():
            raise bad(f"{name} must be finite{' or NaN' if name in optional else ''}")
        out[name] = a
    return out


def _noise_pair(noise: Any) -> tuple[float, float] | None:
    """``noise`` as ``(n1_max, n2_max)``: None, one number for both, or a pair of numbers
    (never a string or a bool)."""
    if noise is None:
        return None
    rule = f"noise: must be None, a number or a pair (n1_max, n2_max), got {noise!r}"
    items = noise if isinstance(noise, tuple | list | np.ndarray) else [noise]
    values = []
    for v in np.asarray(items, dtype=object).ravel():
        if isinstance(v, bool | np.bool_ | str | bytes) or not isinstance(
            v, int | float | np.number
        ):
            raise ValueError(rule)
        values.append(float(v))
    if len(values) == 1 and not isinstance(noise, tuple | list | np.ndarray):
        return (values[0], values[0])
    if len(values) != 2:
        raise ValueError(rule)
    return (values[0], values[1])


def check_count(value: Any, name: str, low: int = 0, high: int = 2**64 - 1) -> int:
    """The one rule for integer arguments, as the core's: a Python int or a numpy integer
    scalar (never a bool, a float or a string; a ``TypeError`` naming ``name``), in
    ``[low, high]`` (a ``ValueError`` naming it)."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise TypeError(f"{name}: must be an integer, got {type(value).__name__} {value!r}")
    if not low <= value <= high:
        rule = f">= {low}" if high == 2**64 - 1 else f"in [{low}, {high}]"
        raise ValueError(f"{name}: must be an integer {rule}, got {value!r}")
    return int(value)


def check_flag(value: Any, name: str) -> bool:
    """The one rule for true/false options: a Python or numpy bool only (a ``TypeError``
    naming ``name`` for anything else: a string such as ``"no"`` is not false, and None is
    not a choice)."""
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"{name}: must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def check_auto(value: Any, name: str) -> Any:
    """``value`` of an option whose default is ``"auto"`` (``lanes``, ``isa``): None is not
    a way to say it (a ``TypeError``); the value itself is checked by the core."""
    if value is None:
        raise TypeError(f"{name}: must be 'auto' or a value the docs list, got None")
    return value


def check_real(value: Any, name: str) -> float:
    """The one rule for real arguments, as the core's: a Python int or float or a numpy
    integer or floating scalar (never a bool or a string; a ``TypeError`` naming ``name``),
    finite (a ``ValueError``)."""
    if isinstance(value, bool | np.bool_) or not isinstance(
        value, int | float | np.integer | np.floating
    ):
        raise TypeError(f"{name}: must be a real number, got {type(value).__name__} {value!r}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    return x


def check_seed(seed: Any) -> int:
    """``seed`` as an int in ``[0, 2**64)`` (:func:`check_count`)."""
    return check_count(seed, "seed")


def _unknown(
    caller: str, key: str, law: str | None, plant_keys: tuple[str, ...], own: tuple[str, ...]
) -> TypeError:
    """The TypeError of a keyword that applies to nothing of this call, saying where it
    belongs (and, for a misspelling, what it is close to)."""
    owners = [n for n in REGISTRY if key in gain_names(n)]
    if law is not None and owners:
        return TypeError(
            f"{caller}() got the keyword {key!r}, a gain of {', '.join(map(repr, owners))}, "
            f"not of {law!r}"
        )
    if law is None and owners:
        return TypeError(
            f"{caller}() got the gain {key!r} beside a controller object: set gains on the "
            f"controller (e.g. {REGISTRY[owners[0]].__name__}(M, {key}=...)), not here"
        )
    law_gains = gain_names(law) if law is not None else ()
    hint = did_you_mean(key, (*own, *plant_keys, *MODEL_KEYS, *law_gains))
    gains = f"; gains of {law!r}: {', '.join(law_gains)}" if law is not None else ""
    return TypeError(
        f"{caller}() got an unexpected keyword argument {key!r}{hint}; plant and scenario: "
        f"{', '.join(plant_keys)}; model: {', '.join(MODEL_KEYS)}{gains}"
    )


def resolve(
    controller: Any,
    scenario: str,
    overrides: Mapping[str, Any],
    *,
    caller: str = "simulate",
    plant_keys: tuple[str, ...] = tuple(TABLE1),
    own: tuple[str, ...] = (),
) -> tuple[Any, dict[str, Any]]:
    """The controller object and the plant/scenario parameters of a run.

    ``controller`` is a name of :data:`geosmc.controllers.REGISTRY` or a controller object. A
    name is the law built for the plant's ``inertia`` with its default gains (Table 1's, or
    matched to Table 1's GSMC, which assumes M̂ = M) and any gain keywords of ``overrides``;
    when the scenario, ``inertia_model`` or ``inertia_scale`` sets the model M̂, it is then
    rebuilt with ``with_inertia(M̂)``, exactly as an object is: the gains stay those of the
    nominal model, and only the model is wrong. An object is used with its own gains and model
    otherwise. Raises ``TypeError`` for a keyword that does not apply, ``ValueError`` for an
    unknown name or scenario.
    """
    if not isinstance(scenario, str) or scenario not in SCENARIOS:
        raise ValueError(f"scenario: must be one of {sorted(SCENARIOS)}, got {scenario!r}")
    plant = {k: TABLE1[k] for k in plant_keys}
    model: dict[str, Any] = {}
    for key, value in SCENARIOS[scenario].items():
        (model if key in MODEL_KEYS else plant)[key] = value
    gains: dict[str, Any] = {}
    for key, value in overrides.items():
        if key in plant_keys:
            plant[key] = value
        elif key in MODEL_KEYS:
            if key == "inertia_model" and "inertia_scale" in model:
                if "inertia_scale" in overrides:
                    raise TypeError(
                        f"{caller}(): inertia_model and inertia_scale both set the "
                        "controller's model; give one"
                    )
                raise TypeError(
                    f"{caller}(): scenario {scenario!r} sets the model (inertia_scale = "
                    f"{model['inertia_scale']}); give inertia_model with scenario='ideal'"
                )
            if key == "inertia_scale" and "inertia_model" in model:
                raise TypeError(
                    f"{caller}(): inertia_model and inertia_scale both set the controller's "
                    "model; give one"
                )
            model[key] = value
        else:
            gains[key] = value
    if "noise" in plant:
        plant["noise"] = _noise_pair(plant["noise"])
    if isinstance(controller, str):
        if controller not in REGISTRY:
            raise ValueError(
                f"controller: must be one of {list(REGISTRY)} or a controller object, "
                f"got {controller!r}"
            )
        for key in gains:
            if key not in gain_names(controller):
                raise _unknown(caller, key, controller, plant_keys, own)
        # The law with its gains for the plant's inertia (the default gains are tuned with
        # M̂ = M, the matched rule), then given the scenario's model as an object would be;
        # an explicit m0 is checked against that model (lem2).
        cls = REGISTRY[controller]
        plant_m = plant.get("inertia", TABLE1["inertia"])
        ctrl = cls(plant_m, **{k: v for k, v in gains.items() if k != "m0"})
        if model:
            m_hat = _core.model_inertia(
                plant_m, model.get("inertia_model"), model.get("inertia_scale")
            )
            ctrl = ctrl.with_inertia(m_hat)
        if "m0" in gains:
            ctrl = cls(ctrl.inertia, **{**ctrl.params, "m0": gains["m0"]})
        return ctrl, plant
    for key in gains:
        raise _unknown(caller, key, None, plant_keys, own)
    if "inertia_model" in model:
        raise TypeError(
            f"{caller}(): inertia_model with a controller object: the object carries its own "
            "model; pass controller.with_inertia(M_hat) instead"
        )
    if "inertia_scale" in model:
        m_hat = _core.model_inertia(
            plant.get("inertia", TABLE1["inertia"]), None, model["inertia_scale"]
        )
        with_inertia = getattr(controller, "with_inertia", None)
        if with_inertia is None:
            raise TypeError(
                f"{caller}(): scenario {scenario!r} rebuilds the controller with M̂ = "
                f"{model['inertia_scale']} M, and {type(controller).__name__} has no "
                "with_inertia(M_hat)"
            )
        try:
            controller = with_inertia(m_hat)
        except NotImplementedError:
            raise TypeError(
                f"{caller}(): scenario {scenario!r} rebuilds the controller with M̂ = "
                f"{model['inertia_scale']} M, and {type(controller).__name__} does not "
                "define with_inertia(M_hat)"
            ) from None
    return controller, plant


def actuator_spec(actuator: Any) -> tuple[Any, ...] | None:
    """What the core takes as ``actuator``: ``None`` (ideal torque) or the wheels' spec; any
    other value is a ``TypeError``."""
    if actuator is None:
        return None
    if not isinstance(actuator, ReactionWheels):
        raise TypeError(
            f"actuator: must be None or a geosmc.ReactionWheels, got {type(actuator).__name__}"
        )
    return actuator._spec()


def per_wheel_columns(out: dict[str, Any], actuator: ReactionWheels | None) -> None:
    """Keeps one column per wheel of ``actuator`` in the wheel columns of a record (the core
    records four), in place; a leading run axis is kept."""
    for name in _PER_WHEEL:
        if out[name] is not None and actuator is not None:
            out[name] = np.ascontiguousarray(out[name][..., : len(actuator)])


def simulate(
    controller: Any = "gsmc",
    scenario: str = "ideal",
    *,
    t_final: float = 100.0,
    dt: float = 1e-3,
    record_every: int = 1,
    seed: int = 0,
    actuator: ReactionWheels | None = None,
    sensors: Sensors | None = None,
    estimator: str | Mekf | None = None,
    **overrides: Any,
) -> SimulationResult:
    """Runs the sampled-data closed loop of a Table 1 scenario.

    Args:
        controller: a controller object (a :class:`geosmc.Controller`: its gains and model
            are used; or any object with a ``torque(q, omega, q_d, omega_d, omega_d_dot)``
            method, called back every sample), or a registry name (``"gsmc"``,
            ``"euclidean_smc"``, …): shorthand for that law with Table 1's gains.
        scenario: ``"ideal"``, ``"uncertain_plus"``, ``"uncertain_minus"`` or ``"noisy"``.
            The uncertain ones build the controller with, or rebuild a controller object with
            (``with_inertia``), M̂ = 1.3 M / 0.7 M.
        t_final: the run covers ``[0, N dt]`` with ``N = round(t_final / dt)`` (s).
        dt: the sample time (s), > 0.
        record_every: record every k-th sample (k ≥ 1).
        seed: the seed of the measurement noise.
        actuator: ``None`` (the paper's loop: the command is the body torque) or a
            :class:`geosmc.ReactionWheels`: the command is allocated over the wheels, within
            their limits (``inertia`` is then the whole spacecraft's, wheels included; see
            :mod:`geosmc.actuators`). The record gains ``wheel_speed`` and ``wheel_torque``.
        sensors: ``None`` (the scenario's measurement: exact, or the paper's noise) or a
            :class:`geosmc.Sensors`: a star tracker and a gyro, in place of the paper's noise
            (a scenario with noise is refused), drawn from ``seed``.
        estimator: with ``sensors``, ``"mekf"`` (the default) or a :class:`geosmc.Mekf`: the
            controller sees its estimate (:mod:`geosmc.sensors`).
        **overrides: any key of :data:`TABLE1` (``inertia`` is the plant's M; ``omega_d`` is
            constant, or the offset of ``omega_d + omega_d_amplitude * sin(omega_d_frequency
            t)``; ``noise`` is None, a number or ``(n1_max, n2_max)``; ``tau_max`` the ``|τ_i|``
            limit, N m; ``disturbance`` a constant torque, N m; ``plant`` ``"euler"`` or
            ``"lagrange"``); the model, ``inertia_model`` (M̂) or ``inertia_scale`` (M̂ = k M);
            and, with a controller name only, that law's gains (``lam``, ``k_r``, …).

    Raises:
        TypeError: a keyword that does not apply to this controller, scenario or plant.
        ValueError: a parameter breaks its rule (the message names it).
        SimulationError: the state became non-finite (with the step and time).
    """
    ctrl, plant = resolve(
        controller, scenario, overrides, own=tuple(inspect.signature(simulate).parameters)
    )
    check_seed(seed)
    record_every = check_count(record_every, "record_every", low=1, high=2**64 - 1)
    spec = actuator_spec(actuator)
    out = _core.simulate(
        ctrl,
        t_final=t_final,
        dt=dt,
        # Any value above the step count records only t = 0; 2**62 exceeds every valid count.
        record_every=int(min(record_every, 2**62)),
        seed=int(seed),
        actuator=spec,
        sensors=estimation_spec(sensors, estimator),
        **plant,
    )
    per_wheel_columns(out, actuator)
    return SimulationResult(controller=controller_name(ctrl), scenario=scenario, **out)


#: The keys of :data:`TABLE1` that :func:`simulate_batch` takes per run.
_PER_RUN = ("q0", "omega0", "q_d0")


class SimulationBatch:
    """The records of N runs of :func:`simulate_batch`: every column of
    :class:`SimulationResult` with a leading run axis (``r.q`` has shape ``(N, samples, 4)``,
    ``r.t`` ``(N, samples)``; an optional column is ``None`` for a controller without it).
    ``r[i]`` is run ``i`` as a :class:`SimulationResult`, a copy (changing it leaves the
    batch as it was); ``len(r)`` is N. Two batches are ``==`` when their names and arrays
    are bit-identical, as two results are.
    """

    def __init__(self, controller: str, scenario: str, arrays: Mapping[str, Any]) -> None:
        self.controller = controller
        self.scenario = scenario
        self._arrays = {n: arrays[n] for n in SimulationResult.columns()}

    def __getattr__(self, name: str) -> Any:
        arrays = self.__dict__.get("_arrays", {})
        if name in arrays:
            return arrays[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def __dir__(self) -> list[str]:
        return sorted({*super().__dir__(), *self._arrays})

    def __len__(self) -> int:
        return int(self._arrays["t"].shape[0])

    def __getitem__(self, i: int) -> SimulationResult:
        """Run ``i`` (negative counts from the end)."""
        n = len(self)
        if isinstance(i, bool | np.bool_) or not isinstance(i, int | np.integer):
            raise TypeError(f"run index: must be an integer, got {type(i).__name__}")
        index = int(i) + n if i < 0 else int(i)
        if not 0 <= index < n:
            raise IndexError(f"run {i} of a batch of {n}")
        return SimulationResult(
            controller=self.controller,
            scenario=self.scenario,
            **{k: None if a is None else a[index].copy() for k, a in self._arrays.items()},
        )

    def __iter__(self) -> Any:
        return (self[i] for i in range(len(self)))

    def __eq__(self, other: object) -> bool:
        """Equal names and bit-identical arrays (NaN matching NaN), as for results."""
        if not isinstance(other, SimulationBatch):
            return NotImplemented
        return self.allclose(other, rtol=0.0, atol=0.0)

    __hash__ = None  # type: ignore[assignment]  # the arrays are mutable

    def allclose(self, other: SimulationBatch, rtol: float = 1e-9, atol: float = 0.0) -> bool:
        """:meth:`SimulationResult.allclose`, run by run at once."""
        return (
            self.controller == other.controller
            and self.scenario == other.scenario
            and all(
                arrays_match(self._arrays[n], other._arrays[n], rtol=rtol, atol=atol)
                for n in SimulationResult.columns()
            )
        )

    def to_dict(self) -> dict[str, Any]:
        """A plain dict of the arrays (and the two names)."""
        return {"controller": self.controller, "scenario": self.scenario, **self._arrays}

    def save(self, path: str | Path) -> Path:
        """Writes the batch to an ``.npz`` file, as :meth:`SimulationResult.save` does;
        returns the path written."""
        arrays = {n: a for n, a in self._arrays.items() if a is not None}
        np.savez(npz_path(path), controller=self.controller, scenario=self.scenario, **arrays)
        return npz_path(path)

    @classmethod
    def load(cls, path: str | Path) -> SimulationBatch:
        """Reads a batch written by :meth:`save`, checked as :meth:`SimulationResult.load`
        checks a result (every array with its leading run axis)."""
        path, contents = read_npz(path, cls.__name__)
        checked = _checked_record(
            contents, path, SimulationResult.columns(), SimulationResult.optional(), cls.__name__
        )
        return cls(checked.pop("controller"), checked.pop("scenario"), checked)

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame``, one row per run and sample: ``run``, then the columns of
        :meth:`SimulationResult.to_pandas`. Needs pandas."""
        pd = _pandas("SimulationBatch.to_pandas")
        runs, samples = self._arrays["t"].shape
        return pd.DataFrame(
            {"run": np.repeat(np.arange(runs), samples), **_flat_columns(self._arrays, 2)}
        )


def _per_run(value: Any, name: str, width: int, runs: int, default: Any) -> NDArray[np.float64]:
    """``value`` as a float64 array of one row per run: an ``(N, width)`` array, or one
    ``(width,)`` row for every run (``None``: ``default``; broadcast, not copied)."""
    a = np.asarray(default if value is None else value)
    if a.dtype.kind not in "iuf":
        raise ValueError(f"{name}: must be a real numeric array, got dtype {a.dtype}")
    if a.shape == (width,):
        a = np.broadcast_to(a, (runs, width))
    elif a.shape != (runs, width):
        raise ValueError(
            f"{name}: must have shape ({runs}, {width}) (one row per run of q0) or ({width},), "
            f"got {a.shape}"
        )
    return a.astype(np.float64, copy=False)


def simulate_batch(
    controller: Any = "gsmc",
    scenario: str = "ideal",
    *,
    q0: Any,
    omega0: Any = None,
    q_d0: Any = None,
    t_final: float = 100.0,
    dt: float = 1e-3,
    record_every: int = 100,
    seed: Any = 0,
    threads: int | None = None,
    isa: str = "auto",
    actuator: ReactionWheels | None = None,
    sensors: Sensors | None = None,
    estimator: str | Mekf | None = None,
    **overrides: Any,
) -> SimulationBatch:
    """Runs the closed loop of :func:`simulate` from N given initial conditions at once.

    Run ``i`` is exactly ``simulate(controller, scenario, q0=q0[i], omega0=omega0[i],
    q_d0=q_d0[i], seed=seeds[i], ...)``, to the bit. The runs of a compiled controller on
    the Euler plant, with ideal torque or on reaction wheels, advance side by side in SIMD
    lanes (the batch engine, see :func:`geosmc.monte_carlo`) on ``threads`` threads with the
    GIL released; a Python controller or ``plant="lagrange"`` runs them one after the other.

    Args:
        controller, scenario, t_final, dt, overrides: as for :func:`simulate` (every
            override but ``q0``, ``omega0`` and ``q_d0``, which are per run here).
        q0: the initial attitudes, an ``(N, 4)`` array (N ≥ 1; each row is normalized).
        omega0: the initial rates, ``(N, 3)``, or one ``(3,)`` rate for every run (default:
            Table 1's, at rest).
        q_d0: the references' initial attitudes, ``(N, 4)`` or one ``(4,)`` for every run
            (default: Table 1's identity).
        record_every: record every k-th sample. The default, 100 (every 0.1 s at 1 ms),
            keeps 1000 Table 1 runs at 0.4 GB; every sample of them would be 38 GB. The
            whole record is limited to 2 GiB.
        seed: the noise seeds: one int, for seeds ``seed, seed + 1, …, seed + N − 1``, or
            N ints.
        threads: worker threads (None: all cores); the result does not depend on it.
        isa: the lanes' instruction set, ``"auto"``, ``"baseline"``, ``"avx2"`` or
            ``"avx512"`` (8 lanes).
        actuator: as for :func:`simulate`: every run flies the same wheels (their initial
            speeds and failures); ``wheel_speed`` and ``wheel_torque`` gain the run axis.
        sensors, estimator: as for :func:`simulate`: every run has the same sensors and
            estimator, its noise drawn from its own seed.

    Returns:
        A :class:`SimulationBatch`: ``r.q`` has shape ``(N, samples, 4)``; ``r[i]`` is run
        ``i``'s :class:`SimulationResult`.

    Raises:
        TypeError, ValueError: as :func:`simulate` (an array of the wrong shape names it).
        SimulationError: a run's state became non-finite (the message names the run).
    """
    own = tuple(inspect.signature(simulate_batch).parameters)
    plant_keys = tuple(k for k in TABLE1 if k not in _PER_RUN)
    ctrl, plant = resolve(
        controller, scenario, overrides, caller="simulate_batch", plant_keys=plant_keys, own=own
    )
    isa = check_auto(isa, "isa")
    q = np.asarray(q0)
    if q.ndim != 2 or q.shape[1] != 4 or q.shape[0] < 1:
        raise ValueError(f"q0: must have shape (N, 4) with N >= 1 (one row per run), got {q.shape}")
    runs = q.shape[0]
    if isinstance(seed, int | np.integer) and not isinstance(seed, bool | np.bool_):
        first = check_count(seed, "seed", high=2**64 - runs)
        seeds = np.arange(runs, dtype=np.uint64) + np.uint64(first)
    else:
        items = seed if isinstance(seed, list | tuple | np.ndarray) else [seed]
        seeds = np.array(
            [check_count(s, f"seed[{i}]") for i, s in enumerate(items)], dtype=np.uint64
        )
        if len(seeds) != runs:
            raise ValueError(f"seed: must be an int or one seed per run ({runs}), got {len(seeds)}")
    record_every = check_count(record_every, "record_every", low=1, high=2**64 - 1)
    spec = actuator_spec(actuator)
    out = _core.simulate_batch(
        ctrl,
        q0=_per_run(q, "q0", 4, runs, None),
        omega0=_per_run(omega0, "omega0", 3, runs, TABLE1["omega0"]),
        q_d0=_per_run(q_d0, "q_d0", 4, runs, TABLE1["q_d0"]),
        seeds=seeds,
        t_final=t_final,
        dt=dt,
        record_every=int(min(record_every, 2**62)),
        threads=threads,
        isa=isa,
        actuator=spec,
        sensors=estimation_spec(sensors, estimator),
        **plant,
    )
    per_wheel_columns(out, actuator)
    return SimulationBatch(controller_name(ctrl), scenario, out)
