"""Every code block of the README runs as written: each ``python`` block is executed on its
own (in a scratch directory), the two ``sh`` commands of the Quick start and the docs command
are the ones ``.ci/run`` runs (CI executes them on a fresh machine), and each ``c`` block is
compiled against the C API and run (tests/test_embedded.py). The documentation site runs its
own blocks when it is built (docs/_ext/run_blocks.py). The README's benchmark headline is the
benchmark page's cells."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCK = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
BLOCKS = [(lang, code) for lang, code in BLOCK.findall(README)]
PYTHON = [code for lang, code in BLOCKS if lang == "python"]


def test_the_readme_has_code_and_every_block_has_a_language():
    assert len(PYTHON) >= 1
    for lang, code in BLOCKS:
        assert lang in ("python", "sh", "text", "c", "mermaid"), (
            f"a block without a language: {code[:60]!r}"
        )


def test_the_readme_is_a_front_door():
    """At most 200 lines: what geosmc is, install, the two commands, an example, the
    benchmark's headline and where the docs are; the rest is on the site."""
    assert len(README.splitlines()) <= 200


@pytest.mark.parametrize("code", PYTHON, ids=[f"block{i}" for i in range(len(PYTHON))])
def test_every_python_block_runs_as_written(code, tmp_path, monkeypatch):
    if "from Basilisk" in code:
        pytest.importorskip(
            "Basilisk", reason="the block needs Basilisk (pip install 'geosmc[basilisk]')"
        )
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {"__name__": "__readme__"})  # noqa: S102


def test_the_quick_start_commands_are_what_ci_runs():
    ci = (ROOT / ".ci" / "run").read_text()
    quick = README.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = [code.strip() for lang, code in BLOCK.findall(quick) if lang == "sh"]
    assert len(commands) == 2, commands
    install_and_run, test = commands
    assert test in ci
    assert "geosmc reproduce --out" in install_and_run and "geosmc reproduce --out" in ci


def test_the_docs_command_is_what_ci_runs():
    docs = README.split("## Documentation", 1)[1].split("\n## ", 1)[0]
    commands = [code.strip() for lang, code in BLOCK.findall(docs) if lang == "sh"]
    assert len(commands) == 1 and "sphinx-build -W" in commands[0], commands
    ci = (ROOT / ".ci" / "run").read_text()
    assert commands[0] in ci
    assert "scripts/check_docs.py docs/_build/html" in ci


#: The README's headline columns: (the benchmark page's table, by its caption, and its column).
HEADLINE = {
    "table1: settling (s)": ("Settling time (s)", "table1"),
    "table1: peak ‖τ‖ (N m)": ("Where the laws differ", "table1: peak ‖τ‖ (N m)"),
    "noise: error angle p99 (°)": (
        "Where the laws differ",
        "noise: error angle p99, last 50 s (°)",
    ),
    "unwinding: ∫‖ω_e‖dt (rad)": ("Where the laws differ", "unwinding: ∫‖ω_e‖dt (rad)"),
    "rw_table1: motor work (J)": ("Where the laws differ", "rw_table1: ∫Σ\\|uᵢΩᵢ\\|dt (J)"),
    "flight_sensors: pointing p99 (″)": (
        "Where the laws differ",
        "flight_sensors: pointing error p99, last 50 s (″)",
    ),
}
CELL = re.compile(r"(?<!\\)\|")


def markdown_table(text: str, after: str) -> dict[str, dict[str, str]]:
    """The first table after ``after`` in ``text``: its rows by their first cell."""
    lines = text[text.index(after) :].split("\n")
    start = next(k for k, line in enumerate(lines) if line.startswith("| controller"))
    head = [c.strip() for c in CELL.split(lines[start].strip().strip("|"))]
    rows = {}
    for line in lines[start + 2 :]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in CELL.split(line.strip().strip("|"))]
        rows[cells[0]] = dict(zip(head, cells, strict=True))
    return rows


def test_the_headline_is_the_benchmark_pages():
    """Every cell of the README's headline is the benchmark page's (whose tables
    tests/test_benchmark.py recomputes), and every law of the page has its row."""
    page = (ROOT / "docs" / "benchmark.md").read_text()
    headline = markdown_table(README, "<!-- headline: begin -->")
    settling = markdown_table(page, "Settling time (s)")
    assert list(headline) == list(settling)
    for name, row in headline.items():
        for column, (caption, source) in HEADLINE.items():
            assert row[column] == markdown_table(page, caption)[name][source], (name, column)
