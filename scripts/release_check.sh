#!/usr/bin/env bash
# The release artifacts, built and tested as a user gets them: a stripped abi3 wheel for
# manylinux2014 (glibc 2.17) built with maturin and zig, and the sdist; their contents checked
# (scripts/check_dist.py); the sdist built from source; then the wheel installed in a fresh
# venv with no Rust on PATH and the Python tests run against it on CPython 3.10 (the abi3
# floor) and 3.13 (the newest). Run from an activated venv (.ci/run does).
#
# The wheel is built with the `dist` profile (one codegen unit, thin LTO: 15-27 % faster Monte
# Carlo than `release`, benches/README.md, "Build and CI times"); `pip install .` from source
# uses `release`, which builds in about half the time. The sdist is built from source with the `dev` profile (no optimization, no debug info): the
# same code, compiled from what the sdist holds alone, into a wheel that installs and runs a
# closed loop. What that proves: the sdist has every source, manifest and lock file that a
# build needs, and its PEP 517 build produces a working extension; the optimized code itself
# is the wheel's, tested above and below.
set -euo pipefail
cd "$(dirname "$0")/.."
dist=$(mktemp -d)
pip install -q ziglang auditwheel "maturin>=1.9.4,<2"
maturin build --profile dist --zig --compatibility manylinux2014 --out "$dist"
maturin sdist --out "$dist"
python scripts/check_dist.py "$dist"
echo "-- the sdist builds from source (dev profile) and its wheel runs a closed loop"
sdist_wheels=$(mktemp -d)
CARGO_PROFILE_DEV_DEBUG=0 MATURIN_PEP517_ARGS="--profile dev" \
    pip wheel -q --no-deps --no-build-isolation -w "$sdist_wheels" "$dist"/geosmc-*.tar.gz
smoke=$(mktemp -d)
python -m venv "$smoke"
"$smoke/bin/python" -m pip install -q "$sdist_wheels"/geosmc-*.whl
"$smoke/bin/python" -c '
import geosmc
r = geosmc.simulate("gsmc", t_final=1.0)
assert r.q_err[-1] < r.q_err[0], "the closed loop does not converge"
print("sdist wheel: a closed loop ran, q_err", r.q_err[0], "->", r.q_err[-1])
'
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
