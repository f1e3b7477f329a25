"""Sphinx configuration of geosmc's documentation site.

Built by ``sphinx-build -W -b html docs docs/_build/html`` (the README's docs command, which
``.ci/run`` runs with warnings as errors): Markdown pages (MyST), the furo theme, the API
reference from the docstrings (autodoc + napoleon: the docstrings are Google style), a gallery
of executed examples (sphinx-gallery) and figures drawn at build time. Every ``python``
block of a page is run when the page is read (``_ext/run_blocks``), and its output is shown
under it, as is every ``run-figures`` block with its figures; the C API page is rendered
from ``include/geosmc.h`` (``_ext/c_header``). Nothing shown is a checked-in image or a pasted
output.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "geosmc"
author = "the geosmc authors"
copyright = "2026, the geosmc authors"  # noqa: A001 — Sphinx's name for it

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    # MathJax served from the site itself, not a CDN: the equations render offline too.
    "sphinx-mathjax-offline",
    "sphinx_gallery.gen_gallery",
    "run_blocks",
    "c_header",
    "rust_api",
    "benchmark_rows",
    "law_pages",
]

myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "_generated", "examples/README.txt", "Thumbs.db", ".DS_Store"]

html_theme = "furo"
html_title = "geosmc"
html_static_path: list[str] = []

autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = False

sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "show_signature": False,
}
