"""The documentation site, opened in a real browser: headless Chromium (Debian's
``chromium-headless-shell`` or ``chromium``) driven by playwright, over HTTP from a local
server.

Every page reachable from the index is opened. The check fails on a page that does not load,
an internal link to a missing page or to a missing anchor, an image that the browser cannot
show, and a page that should have figures (:data:`FIGURES`) without any. Links into the Rust
API (``rust/``) are checked to resolve, not crawled. Screenshots of the index, a controller
page and the API reference are kept in ``--screenshots`` (a temporary directory unless
given), whose path is printed.

    python scripts/check_docs.py docs/_build/html [--screenshots DIR]
"""

from __future__ import annotations

import argparse
import functools
import http.server
import shutil
import sys
import tempfile
import threading
from pathlib import Path
from urllib.parse import urldefrag, urlparse

from geosmc.controllers import REGISTRY

#: Pages that must show at least one figure (the figures are drawn when the site is built).
FIGURES = [
    "index.html",
    "conventions.html",
    "reproduction.html",
    "benchmark.html",
    "wheels.html",
    "basilisk.html",
    # Every law's page has its figure: the registry's laws, not a list kept by hand.
    *(f"controllers/{law}.html" for law in REGISTRY),
    "gallery/plot_monte_carlo.html",
    "gallery/plot_python_controller.html",
    "gallery/plot_reaction_wheels.html",
]
#: Pages photographed.
SCREENSHOTS = ["index.html", "controllers/gsmc.html", "api.html"]

PAGE_JS = """() => ({
    title: document.title,
    ids: [...document.querySelectorAll('[id]')].map(e => e.id),
    links: [...document.querySelectorAll('a[href]')].map(a => a.href),
    images: [...document.querySelectorAll('article img, .body img, main img')].map(i => ({
        src: i.src, ok: i.complete && i.naturalWidth > 0})),
})"""


def browser_executable() -> str:
    for name in ["chromium-headless-shell", "chromium", "chromium-browser"]:
        found = shutil.which(name)
        if found:
            return found
    sys.exit(
        "check_docs: no Chromium found; install Debian's package: "
        "apt-get install chromium-headless-shell"
    )


def serve(root: Path) -> tuple[http.server.ThreadingHTTPServer, str]:
    handler = functools.partial(_QuietHandler, directory=str(root))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server, f"http://127.0.0.1:{server.server_address[1]}/"


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args) -> None:
        pass


def check(root: Path, shots: Path) -> list[str]:
    from playwright.sync_api import sync_playwright

    problems: list[str] = []
    server, base = serve(root)
    pages: dict[str, dict] = {}
    queue = [("index.html", "the start")]
    referrer: dict[str, str] = {}
    anchors: list[tuple[str, str, str]] = []  # (from page, to page, anchor)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=browser_executable())
            page = browser.new_page(viewport={"width": 1280, "height": 900})
            while queue:
                name, source = queue.pop()
                if name in pages:
                    continue
                referrer[name] = source
                response = page.goto(base + name, wait_until="load")
                if response is None or not response.ok:
                    status = response.status if response else "no response"
                    problems.append(f"{name} (linked from {source}): does not load ({status})")
                    pages[name] = {"ids": [], "images": []}
                    continue
                info = page.evaluate(PAGE_JS)
                pages[name] = info
                for bad in (i["src"] for i in info["images"] if not i["ok"]):
                    problems.append(f"{name}: the image {bad} does not show")
                if name in SCREENSHOTS:
                    shot = shots / (name.replace("/", "_").removesuffix(".html") + ".png")
                    page.screenshot(path=str(shot), full_page=False)
                for link in info["links"]:
                    url, fragment = urldefrag(link)
                    if not url.startswith(base):
                        continue  # an external link (none is fetched)
                    target = urlparse(url).path.lstrip("/") or "index.html"
                    if target.endswith("/"):
                        target += "index.html"
                    if target.startswith("rust/") or not target.endswith(".html"):
                        if not (root / target).is_file():
                            problems.append(f"{name}: links to {target}, which is missing")
                        continue
                    if fragment:
                        anchors.append((name, target, fragment))
                    if target not in pages:
                        queue.append((target, name))
            browser.close()
    finally:
        server.shutdown()
    for source, target, fragment in anchors:
        if target in pages and pages[target]["ids"] and fragment not in pages[target]["ids"]:
            problems.append(f"{source}: links to {target}#{fragment}, an anchor it lacks")
    for name in FIGURES:
        if name not in pages:
            problems.append(f"{name}: not reachable from the index")
        elif not pages[name]["images"]:
            problems.append(f"{name}: has no figure")
    print(f"check_docs: {len(pages)} pages opened in Chromium, {len(anchors)} anchors checked")
    return problems


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("site", type=Path, help="the built site (docs/_build/html)")
    parser.add_argument("--screenshots", type=Path, help="where the screenshots go")
    args = parser.parse_args()
    if not (args.site / "index.html").is_file():
        sys.exit(f"check_docs: {args.site} has no index.html; build the site first")
    shots = args.screenshots or Path(tempfile.mkdtemp(prefix="geosmc-docs-screenshots-"))
    shots.mkdir(parents=True, exist_ok=True)
    problems = check(args.site, shots)
    print(f"check_docs: screenshots in {shots}")
    for problem in problems:
        print(f"check_docs: {problem}", file=sys.stderr)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
