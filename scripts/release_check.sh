#!/usr/bin/env bash
# The release artifacts, built and tested as a user gets them: a stripped abi3 wheel for
# manylinux2014 (glibc 2.17) built with maturin and zig, and the sdist; their contents checked
# (scripts/check_dist.py); the sdist built from source; then the wheel installed in a fresh
# venv with no Rust on PATH and the Python tests run against it on CPython 3.10 (the abi3
# floor) and 3.13 (the newest). Run from an activated venv (.ci/run does).
set -euo pipefail
cd "$(dirname "$0")/.."
dist=$(mktemp -d)
pip install -q ziglang auditwheel "maturin>=1.9.4,<2"
maturin build --release --zig --compatibility manylinux2014 --out "$dist"
maturin sdist --out "$dist"
python scripts/check_dist.py "$dist"
echo "-- the sdist builds"
pip wheel -q --no-deps --no-build-isolation -w "$(mktemp -d)" "$dist"/geosmc-*.tar.gz
wheel=$(ls "$dist"/*.whl)
for version in 3.10 3.13; do
    python=$(ls -d "$HOME"/.pyenv/versions/"$version".*/bin/python | sort -V | tail -1)
    env=$(mktemp -d)
    echo "-- the wheel on $("$python" --version), no Rust on PATH"
    "$python" -m venv "$env"
    "$env/bin/python" -m pip install -q --upgrade pip
    "$env/bin/python" -m pip install -q "$wheel[test]"
    (
        export PATH="$env/bin:/usr/local/bin:/usr/bin:/bin"
        if command -v cargo >/dev/null; then echo "cargo is on PATH" >&2; exit 1; fi
        where=$(python -c 'import geosmc; print(geosmc.__file__)')
        case "$where" in "$env"/*) ;; *) echo "geosmc imported from $where" >&2; exit 1 ;; esac
        pytest -q -p no:cacheprovider
    )
done
