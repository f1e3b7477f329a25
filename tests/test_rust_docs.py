"""The Rust API stands on its own: every public item of the core (``rust/src``) and of the batch
engine (``rust/batch/src``) has a doc comment with an example (a doctest, run by ``cargo
test``), and every function that returns a ``Result`` says when it fails (``# Errors``; clippy's
``missing_errors_doc`` checks the same in ``.ci/run``).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

RUST = Path(__file__).resolve().parents[1] / "rust"
# The bindings (rust/python) are documented for Python (tests/test_stubs.py).
SOURCES = (RUST / "src", RUST / "batch" / "src")
ITEM = re.compile(r"^\s*pub (?:const )?(fn|struct|enum|trait|const|type) (\w+)")


def public_items() -> list[tuple[str, int, str, str, list[str]]]:
    """(file, line, kind, name, doc lines) of every `pub` item of the core and the engine."""
    out = []
    for path in sorted(p for src in SOURCES for p in src.rglob("*.rs")):
        lines = path.read_text().splitlines()
        for i, line in enumerate(lines):
            m = ITEM.match(line)
            if not m:
                continue
            doc: list[str] = []
            j = i - 1
            while j >= 0:
                s = lines[j].strip()
                if s == ")]":  # the end of an attribute over several lines (`#[law(…)]`)
                    while j >= 0 and not lines[j].strip().startswith("#["):
                        j -= 1
                elif s.startswith("///"):
                    doc.insert(0, s[3:])
                elif not s.startswith("#["):
                    break
                j -= 1
            out.append((str(path.relative_to(RUST)), i + 1, m.group(1), m.group(2), doc))
    return out


ITEMS = public_items()


def test_the_scan_finds_the_api():
    names = {name for _, _, _, name, _ in ITEMS}
    assert {"qmul", "Gsmc", "AnyController", "ControlLaw", "run", "ParamError"} <= names
    assert len(ITEMS) > 120


@pytest.mark.parametrize(
    ("path", "line", "kind", "name", "doc"),
    ITEMS,
    ids=[f"{p}:{name}" for p, _, _, name, _ in ITEMS],
)
def test_every_public_item_has_a_doctest(path, line, kind, name, doc):
    text = "\n".join(doc)
    assert len(text.split()) >= 3, f"{path}:{line} {kind} {name} has no doc comment"
    assert "```" in text, f"{path}:{line} {kind} {name} has no example (doctest)"


@pytest.mark.parametrize(
    ("path", "line", "kind", "name", "doc"),
    [i for i in ITEMS if i[2] == "fn"],
    ids=[f"{p}:{name}" for p, _, k, name, _ in ITEMS if k == "fn"],
)
def test_every_fallible_function_documents_its_errors(path, line, kind, name, doc):
    source = (RUST / path).read_text().splitlines()
    signature = " ".join(source[line - 1 : line + 6])
    head = signature.split("{")[0]
    if "-> Result<" in head:
        text = "\n".join(doc)
        assert "# Errors" in text, f"{path}:{line} fn {name} returns Result without # Errors"
