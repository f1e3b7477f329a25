"""Checks the release artifacts in a folder: one wheel and one sdist, as PyPI accepts them.

    python scripts/check_dist.py dist

The wheel must be abi3 for CPython >= 3.10 and tagged manylinux2014 (glibc 2.17) or older,
hold the package, its stubs and ``py.typed``, a stripped extension and both license files,
and ``auditwheel show`` must agree with its tag. The sdist must hold what a build from source
needs (the Rust crate, the Python package) and the license files. Exits 1 with every failure
listed.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tarfile
import tempfile
import zipfile
from pathlib import Path

#: The wheel's tag: abi3 from CPython 3.10, glibc 2.17 (manylinux2014) at the newest.
WHEEL = re.compile(
    r"geosmc-(?P<version>[^-]+)-cp310-abi3-manylinux2014_x86_64\.manylinux_2_17_x86_64\.whl"
)
LICENSES = ("LICENSE-MIT", "LICENSE-APACHE")
PACKAGE = (
    "__init__.py",
    "__main__.py",
    "_core.pyi",
    "_keywords.py",
    "_laws.py",
    "py.typed",
    "benchmark/__init__.py",
    "simulation.py",
)
#: The most bytes the stripped extension may take. It catches a build that is not stripped or
#: not optimized (several times larger), or copies of the batched loop that multiply again: the
#: engine has one per lane width, instruction set and precision (five for Monte Carlo, three
#: for ``simulate_batch``, since the AVX-512 ones), and the extension is 2.51 MB with them and
#: the wheels and the MEKF (1.6 MB with four and two, before those; 4.73 MB when there was one
#: per law as well; benches/README.md, "Build and CI times" and "The ideal loop by stage").
MAX_EXTENSION_BYTES = 3_000_000
SDIST = (
    "Cargo.toml",
    "Cargo.lock",
    "pyproject.toml",
    "README.md",
    "rust/src/lib.rs",
    "rust/batch/Cargo.toml",
    "rust/derive/Cargo.toml",
    "rust/derive/src/lib.rs",
    "rust/python/Cargo.toml",
)


def check_wheel(path: Path) -> list[str]:
    bad = []
    match = WHEEL.fullmatch(path.name)
    if not match:
        bad.append(f"{path.name}: not tagged cp310-abi3-manylinux2014_x86_64")
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        info = next((n.split("/")[0] for n in names if n.endswith(".dist-info/METADATA")), None)
        for lic in LICENSES:
            if f"{info}/licenses/{lic}" not in names:
                bad.append(f"{path.name}: no {lic} in {info}/licenses")
        for f in PACKAGE:
            if f"geosmc/{f}" not in names:
                bad.append(f"{path.name}: no geosmc/{f}")
        so = [n for n in names if n.startswith("geosmc/_core") and n.endswith(".so")]
        if so != ["geosmc/_core.abi3.so"]:
            bad.append(f"{path.name}: extension modules {so}, want geosmc/_core.abi3.so")
        else:
            with tempfile.TemporaryDirectory() as tmp:
                lib = Path(z.extract(so[0], tmp))
                sections = subprocess.run(
                    ["readelf", "-S", "-W", str(lib)], capture_output=True, text=True, check=True
                ).stdout
                if ".symtab" in sections or ".debug_info" in sections:
                    bad.append(f"{path.name}: the extension is not stripped")
                size = lib.stat().st_size
                if size > MAX_EXTENSION_BYTES:
                    bad.append(
                        f"{path.name}: the extension is {size} bytes (> {MAX_EXTENSION_BYTES})"
                    )
        metadata = z.read(f"{info}/METADATA").decode()
        if "License-Expression: MIT OR Apache-2.0" not in metadata:
            bad.append(f"{path.name}: METADATA has no License-Expression: MIT OR Apache-2.0")
        if "Requires-Python: >=3.10" not in metadata:
            bad.append(f"{path.name}: METADATA has no Requires-Python: >=3.10")
    audit = subprocess.run(
        [sys.executable, "-m", "auditwheel", "show", str(path)], capture_output=True, text=True
    )
    if 'consistent with the following platform tag:\n"manylinux_2_17_x86_64"' not in audit.stdout:
        bad.append(f"{path.name}: auditwheel does not confirm manylinux_2_17:\n{audit.stdout}")
    return bad


def check_sdist(path: Path) -> list[str]:
    bad = []
    with tarfile.open(path) as t:
        names = {n.split("/", 1)[1] for n in t.getnames() if "/" in n}
    for f in (*SDIST, *LICENSES, "python/geosmc/__init__.py"):
        if f not in names:
            bad.append(f"{path.name}: no {f}")
    return bad


def main(argv: list[str]) -> int:
    folder = Path(argv[1] if len(argv) > 1 else "dist")
    wheels, sdists = sorted(folder.glob("*.whl")), sorted(folder.glob("*.tar.gz"))
    bad = []
    if len(wheels) != 1 or len(sdists) != 1:
        bad.append(f"{folder}: want one wheel and one sdist, found {wheels + sdists}")
    for w in wheels:
        bad += check_wheel(w)
    for s in sdists:
        bad += check_sdist(s)
    for line in bad:
        print(f"check_dist: {line}", file=sys.stderr)
    if not bad:
        print(f"check_dist: {', '.join(p.name for p in wheels + sdists)}: ok")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
