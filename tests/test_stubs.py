"""The hand-written stubs python/geosmc/_core.pyi match the compiled module (mypy.stubtest),
and every public name is documented with the paper's equation label or what it is."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

import geosmc
from geosmc import controllers, dynamics, lie

PYPROJECT = Path(__file__).resolve().parents[1] / "pyproject.toml"


def test_stubtest_core(tmp_path):
    """``python -m mypy.stubtest geosmc._core`` exits 0. Run in a scratch directory so its
    cache does not land in the checkout; the project's mypy settings come from pyproject."""
    cmd = [sys.executable, "-m", "mypy.stubtest", "geosmc._core"]
    if PYPROJECT.is_file():
        cmd += ["--mypy-config-file", str(PYPROJECT)]
    proc = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    output = proc.stdout + proc.stderr
    print(output)
    assert proc.returncode == 0, f"stubtest failed (exit {proc.returncode}):\n{output}"


# name → the paper label its docstring must cite, or (None, words) for a name the paper does
# not label: its docstring must then say what it is, with one of the given words.
EXPECTED = {
    # geosmc.lie
    "J": "eq:J",
    "L": "eq:L",
    "Q": "eq:Q",
    "W": "eq:Q",
    "qmul": "eq:Q",
    "qinv": "lem3",
    "rotation": "§2",
    "qexp": (None, ("exponential",)),
    "qlog": (None, ("logarithm",)),
    "tangent_mul": "eq:GPct",
    "tangent_inv": "lem3",
    "sliding_variable": "eq:s",
    "to_scalar_last": (None, ("scipy", "scalar last", "scalar-last")),
    "from_scalar_last": (None, ("scipy", "scalar last", "scalar-last")),
    "vee": (None, ("vee",)),
    "from_rotation": (None, ("rotation matrix",)),
    "attitude_error": (None, ("lee",)),
    # geosmc.dynamics
    "inertia_matrix": "eq:Dq",
    "coriolis_matrix": "eq:Cqqp",
    "euler_rhs": "eq:DynB",
    "lagrange_qddot": "eq:EL-model",
    "generalized_torque": "eq:bTau",
    "body_torque": "eq:bTau",
    "tracking_error": "eq:gErr",
    "TrackingError": "eq:gErr",
    "RigidBody": (None, ("rigid body",)),
    # geosmc.controllers
    "Controller": (None, ("controller",)),
    "GSMC": "eq:CtrlS1",
    "EuclideanSMC": "eq:s0",
    "REGISTRY": (None, ("registry", "name")),
}

# Any paper label (eq:…, lem…, thm…, App. A, a section sign), or a citation of another paper
# (its year, as the standard laws cite theirs), for names not listed above.
LABEL = re.compile(r"eq:[A-Za-z]|\blem\d|\bthm\d|App\. ?A|§\d|Lemma PtyQ|\b(19|20)\d\d\b")

MODULES = {"lie": lie, "dynamics": dynamics, "controllers": controllers}
PUBLIC = [(m, n) for m, mod in MODULES.items() for n in mod.__all__]


def _doc(module: str, name: str) -> str:
    obj = getattr(MODULES[module], name)
    if name == "REGISTRY":  # a dict: documented by the comment on the module attribute
        return (controllers.__doc__ or "") + " registry by name"
    return (obj.__doc__ or "").strip()


@pytest.mark.parametrize(("module", "name"), PUBLIC, ids=[f"{m}.{n}" for m, n in PUBLIC])
def test_public_name_is_documented(module, name):
    doc = _doc(module, name)
    assert len(doc.split()) >= 5, f"{module}.{name} has no real docstring: {doc!r}"
    expected = EXPECTED.get(name)
    if expected is None:
        assert LABEL.search(doc), f"{module}.{name}: no paper label in {doc!r}"
    elif isinstance(expected, str):
        assert expected in doc, f"{module}.{name}: docstring does not cite {expected}: {doc!r}"
    else:
        _, words = expected
        assert any(w in doc.lower() for w in words), (
            f"{module}.{name}: docstring does not say what it is ({words}): {doc!r}"
        )


@pytest.mark.parametrize(
    ("cls", "member", "label"),
    [
        (dynamics.TrackingError, "q_e", "eq:qErr"),
        (dynamics.TrackingError, "omega_e", "ω_e"),
        (dynamics.TrackingError, "qdot_e", "eq:qErrp"),
        (dynamics.TrackingError, "p_e", "eq:gErr"),
        (dynamics.TrackingError, "w_r", "eq:w"),
        (dynamics.TrackingError, "tau_c", "eq:Tff"),
        (dynamics.RigidBody, "step", "eq:KinQ"),
        (dynamics.RigidBody, "inertia", "inertia"),
    ],
)
def test_class_members_are_documented(cls, member, label):
    doc = (getattr(cls, member).__doc__ or "").strip()
    assert label in doc, f"{cls.__name__}.{member}: docstring does not cite {label}: {doc!r}"


@pytest.mark.parametrize(
    "member", ["torque", "diagnostics", "reset", "state", "inertia", "params", "with_inertia"]
)
def test_every_shared_controller_method_is_documented(member):
    doc = (getattr(geosmc.Controller, member).__doc__ or "").strip()
    assert len(doc.split()) >= 5, f"Controller.{member}: {doc!r}"


def test_stubs_spell_the_option_strings_as_literals():
    stub = (Path(geosmc.__file__).parent / "_core.pyi").read_text()
    assert 'Literal["euler", "lagrange"]' in stub
    assert "plant: _Plant" in stub
    # The laws' classes are generated (geosmc._laws), a choice spelled as its Literal.
    laws = (Path(geosmc.__file__).parent / "_laws.py").read_text()
    assert 'sign_mode: Literal["none", "memoryless", "hysteresis"]' in laws
