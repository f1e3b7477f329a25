"""The controllers' pages from the registry (``geosmc._core.laws()``, what each law declares on
its fields in ``rust/src/controllers/``), so that a new law is written in no list:

- ``<!-- law-index -->``: the controllers index's table (name, class and signature, summary);
- ``<!-- law-toctree -->``: the toctree of the law pages, in registry order;
- ``<!-- law-autoclasses -->``: an ``autoclass`` per law (the API reference);
- ``<!-- law-params: NAME -->``: the table of a law's parameters (name, kind, default, rule).

The build fails on a law of the registry without its page ``controllers/NAME.md`` (which
``scripts/new_law.py`` writes with the law), and on a page whose placeholder names no law."""

from __future__ import annotations

import re
from pathlib import Path

from sphinx.errors import ExtensionError

import geosmc

PAGES = Path(__file__).resolve().parents[1] / "controllers"
PARAMS = re.compile(r"<!-- law-params: (\w+) -->")


def laws() -> list[dict]:
    return geosmc._core.laws()


def signature(law: dict) -> str:
    """``GSMC(inertia, *, m0, lam=0.1, …)``: the class as it is called."""
    args = [
        p["name"] if p["default"] == "None" else f"{p['name']}={p['default']}"
        for p in law["params"]
    ]
    return f"{law['class']}(inertia, *, {', '.join(args)})"


def cell(text: str) -> str:
    return text.replace("|", "\\|")


def index_table() -> str:
    rows = [
        f"| [`{law['name']}`]({law['name']}.md) | `{cell(signature(law))}` "
        f"| {cell(law['summary'])} |"
        for law in laws()
    ]
    return "| name | class | the law and its source |\n|---|---|---|\n" + "\n".join(rows) + "\n"


def toctree() -> str:
    names = "\n".join(law["name"] for law in laws())
    return f"```{{toctree}}\n:maxdepth: 1\n\n{names}\n```\n"


def autoclasses() -> str:
    lines = "\n".join(f".. autoclass:: geosmc.{law['class']}" for law in laws())
    return f"```{{eval-rst}}\n.. autoclass:: geosmc.Controller\n   :members:\n{lines}\n```\n"


def params_table(name: str) -> str:
    law = next((law for law in laws() if law["name"] == name), None)
    if law is None:
        raise ExtensionError(f"<!-- law-params: {name} -->: no law of the registry is {name!r}")
    rows = [
        f"| `{p['name']}` | {p['kind']} | `{cell(p['default'])}` | {cell(p['doc'])} |"
        for p in law["params"]
    ]
    return (
        "| parameter | kind | default | what it is, its rule and its default |\n"
        "|---|---|---|---|\n" + "\n".join(rows) + "\n"
    )


def source_read(app, docname: str, source: list[str]) -> None:
    text = source[0]
    text = text.replace("<!-- law-index -->", index_table())
    text = text.replace("<!-- law-toctree -->", toctree())
    text = text.replace("<!-- law-autoclasses -->", autoclasses())
    source[0] = PARAMS.sub(lambda m: params_table(m.group(1)), text)


def every_law_has_a_page(app) -> None:
    missing = [law["name"] for law in laws() if not (PAGES / f"{law['name']}.md").exists()]
    if missing:
        raise ExtensionError(
            f"the registry's {missing} have no page docs/controllers/NAME.md "
            "(python scripts/new_law.py writes one with the law)"
        )


def setup(app):
    app.connect("builder-inited", every_law_has_a_page)
    app.connect("source-read", source_read)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
