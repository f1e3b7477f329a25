"""Controllers as objects: the base class :class:`Controller`, the compiled laws of the core's
registry, and the lookup of a law by its name.

A controller maps a measurement ``(q, ω)`` and a reference ``(q_d, ω_d, ω̇_d)`` to a body
torque. Every compiled law has the same methods, defined once on :class:`Controller`:

- ``torque(q, omega, q_d, omega_d, omega_d_dot=None)``: the torque (3,); updates the internal
  state (the sign ``h`` of the sign-switching laws);
- ``diagnostics(q, omega, q_d, omega_d)``: a dict with ``"s"`` (the sliding variable, where
  the law has one) and ``"h"`` (the sign, where it has one), without changing the state;
- ``reset()``; ``state`` (a dict, e.g. ``{"h": 1.0}``); ``inertia`` (the model M̂);
  ``with_inertia(M̂)`` (the same law, gains and state with another model);
- ``params`` (the gains: the constructor's keyword arguments), ``repr``, ``==`` (same class,
  model, gains and state), and ``pickle`` / ``copy`` / ``deepcopy`` that keep the state.

The classes are thread-safe: concurrent calls on one object are serialized around the
arithmetic, never refused.

**A controller of your own.** Subclass :class:`Controller` in Python and define ``torque``
(and, if it has them, ``diagnostics``, ``reset`` and ``with_inertia``), or pass any object
with such a ``torque`` method: :func:`geosmc.simulate` calls it back every sample in the same
closed loop, so a law prototyped in Python is compared with the compiled ones in the same
harness. It costs one Python call per sample, beside the law's own arithmetic (measured by
``python benches/bench_python.py``; its number is quoted in one place, the README's "A
controller of your own"). A controller without a sliding variable records
``s = None``.
"""

from __future__ import annotations

from functools import cache
from typing import Any

from geosmc import _core, _laws
from geosmc._core import Controller
from geosmc._laws import *  # noqa: F403 — every law's class, by _laws.__all__

__all__ = ["REGISTRY", "Controller", *_laws.__all__]


def _compiled_laws() -> dict[str, type[Controller]]:
    """The compiled laws: the generated classes of geosmc._laws, by registry name."""
    classes = (getattr(_laws, c) for c in _laws.__all__)
    return {cls.name: cls for cls in classes}


#: Every compiled law, by its registry name (``"gsmc"``, ``"euclidean_smc"``, …). A name
#: stands for the law with its default gains, which are the paper's Table 1.
REGISTRY: dict[str, type[Controller]] = _compiled_laws()


@cache
def gain_names(law: str) -> tuple[str, ...]:
    """The keyword arguments (gains) of the law named ``law``, in constructor order: every
    parameter the law describes (``ControlLaw::PARAMS``), the optional ones included
    (``MRPFeedback``'s ``Ki`` and ``integral_limit``)."""
    return next(tuple(p["name"] for p in d["params"]) for d in _core.laws() if d["name"] == law)


def name(controller: Any) -> str:
    """The name of a controller (or of its class): the ``name`` its own class defines (a
    law's registry name), else its class name. A subclass of a law is reported under its own
    class name, not the law's."""
    cls = controller if isinstance(controller, type) else type(controller)
    return str(vars(cls).get("name", cls.__name__))


def label(controller: Any) -> str:
    """A label for plots and tables: the ``label`` its own class defines, else its name."""
    if isinstance(controller, str) and controller in REGISTRY:
        controller = REGISTRY[controller]
    cls = controller if isinstance(controller, type) else type(controller)
    return str(vars(cls).get("label", name(cls)))
