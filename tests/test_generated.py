"""The code generated from each law's parameters (``ControlLaw::PARAMS``): the Python classes
(``geosmc._laws``) and the C constructors (``embedded/capi/src/laws.rs``) are what
``scripts/generate_laws.py`` writes now, and each class is the law it describes."""

from __future__ import annotations

import ast
import importlib.util
import inspect
import pickle
import shutil
from pathlib import Path

import numpy as np
import pytest

import geosmc
from geosmc import _core, _laws
from geosmc.controllers import REGISTRY

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "generate_laws.py"
LAWS = _core.laws()
M = np.diag([3.6, 8.7, 9.3])


def _generator():
    spec = importlib.util.spec_from_file_location("generate_laws", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.skipif(
    not SCRIPT.exists() or shutil.which("cargo") is None,
    reason="needs the repository and Rust (not the installed wheel's test run)",
)
def test_generated_files_are_fresh():
    """Regenerate with ``python scripts/generate_laws.py`` (then ``scripts/embedded.sh
    --header``) after changing a law's parameters or the registry. The generator formats
    with rustfmt: where Rust is installed without it this fails, saying so, rather than
    skipping."""
    assert shutil.which("rustfmt"), "rustfmt is needed (rustup component add rustfmt)"
    for path, text in _generator().outputs().items():
        assert path.read_text() == text, f"{path} is stale: run python scripts/generate_laws.py"


def test_every_law_of_the_registry_has_its_class():
    assert [law["name"] for law in LAWS] == list(REGISTRY)
    assert [law["class"] for law in LAWS] == list(_laws.__all__)
    for law in LAWS:
        cls = getattr(geosmc, law["class"])
        assert (cls.name, cls.label) == (law["name"], law["label"])
        assert law["summary"].split()[0] in cls.__doc__


@pytest.mark.parametrize("law", LAWS, ids=[law["name"] for law in LAWS])
def test_the_signature_is_the_described_parameters(law):
    cls = REGISTRY[law["name"]]
    sig = inspect.signature(cls)
    names = list(sig.parameters)
    assert names == ["inertia", *(p["name"] for p in law["params"])]
    for p in law["params"]:
        shown = sig.parameters[p["name"]]
        assert shown.kind is inspect.Parameter.KEYWORD_ONLY
        assert shown.default == ast.literal_eval(p["default"]), p["name"]


@pytest.mark.parametrize("law", LAWS, ids=[law["name"] for law in LAWS])
def test_a_shown_default_is_the_default(law):
    """Passing a parameter's shown default is the same law as passing nothing, and an
    explicit value of each parameter is kept (its ``params`` entry)."""
    cls = REGISTRY[law["name"]]
    base = cls(M)
    for p in law["params"]:
        value = ast.literal_eval(p["default"])
        if value is not None:
            assert cls(M, **{p["name"]: value}) == base, p["name"]
    for name, value in base.params.items():
        again = cls(M, **{name: value})
        assert again == base and pickle.loads(pickle.dumps(again)) == base, name


@pytest.mark.parametrize("law", LAWS, ids=[law["name"] for law in LAWS])
def test_arguments_are_refused_by_name(law):
    cls = REGISTRY[law["name"]]
    with pytest.raises(TypeError, match="no_such_gain"):
        cls(M, no_such_gain=1.0)
    with pytest.raises(TypeError, match="no_such_gain"):
        geosmc.Controller.__new__(cls, M, no_such_gain=1.0)
    with pytest.raises(TypeError, match="inertia"):
        geosmc.Controller.__new__(cls)
    for p in law["params"]:
        bad = "fast" if p["kind"] != "choice" else 1.0
        with pytest.raises((TypeError, ValueError), match=p["name"]):
            cls(M, **{p["name"]: bad})
