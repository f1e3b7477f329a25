#!/usr/bin/env bash
# The release artifacts, built and tested as a user gets them: the sdist, and from it a
# stripped abi3 wheel for manylinux2014 (glibc 2.17) built with maturin and zig; their contents
# checked (scripts/check_dist.py); then the wheel installed in a fresh venv with no Rust on
# PATH and the Python tests run against it on CPython 3.10 (the abi3 floor) and 3.13 (the
# newest). Run from an activated venv (.ci/run does).
#
# The wheel is built from the sdist, as `pip install geosmc-*.tar.gz` or `python -m build`
# would build it: one build proves that the sdist holds every source, manifest and lock file
# that a build needs, and makes the artifact that is then tested. It uses the `dist` profile
# (one codegen unit, thin LTO: 15-27 % faster Monte Carlo than `release`, benches/README.md,
# "Build and CI times"); `pip install .` from a clone uses `release`, which builds in about
# half the time.
set -euo pipefail
cd "$(dirname "$0")/.."
dist=$(mktemp -d)
pip install -q ziglang auditwheel "maturin>=1.9.4,<2"

# The test venvs (CPython 3.10, the abi3 floor, and 3.13, the newest) get the wheel's
# dependencies and its test extra while the wheel builds: the downloads overlap the build's
# single-codegen-unit compile, which keeps one core busy.
requirements=$(mktemp) venvs_log=$(mktemp)
python -c '
import tomllib
project = tomllib.load(open("pyproject.toml", "rb"))["project"]
print("\n".join(project["dependencies"] + project["optional-dependencies"]["test"]))
' > "$requirements"
declare -A envs
for version in 3.10 3.13; do
    python=$(ls -d "$HOME"/.pyenv/versions/"$version".*/bin/python | sort -V | tail -1)
    envs[$version]=$(mktemp -d)
    "$python" -m venv "${envs[$version]}"
done
(
    for version in 3.10 3.13; do
        "${envs[$version]}/bin/python" -m pip install -q --upgrade pip
        "${envs[$version]}/bin/python" -m pip install -q -r "$requirements"
    done
) > "$venvs_log" 2>&1 &
venvs=$!

maturin sdist --out "$dist"
src=$(mktemp -d)
tar -xzf "$dist"/geosmc-*.tar.gz -C "$src"
echo "-- the wheel, built from the sdist alone"
(cd "$src"/geosmc-* && maturin build --profile dist --zig --compatibility manylinux2014 --out "$dist")
python scripts/check_dist.py "$dist"
wheel=$(ls "$dist"/*.whl)
wait "$venvs" || { cat "$venvs_log" >&2; echo "the test venvs could not be installed" >&2; exit 1; }
for version in 3.10 3.13; do
    env=${envs[$version]}
    echo "-- the wheel on $("$env/bin/python" --version), no Rust on PATH"
    "$env/bin/python" -m pip install -q "$wheel[test]"
    (
        export PATH="$env/bin:/usr/local/bin:/usr/bin:/bin"
        if command -v cargo >/dev/null; then echo "cargo is on PATH" >&2; exit 1; fi
        where=$(python -c 'import geosmc; print(geosmc.__file__)')
        case "$where" in "$env"/*) ;; *) echo "geosmc imported from $where" >&2; exit 1 ;; esac
        # The wheel runs every test but the few marked slow (the figures, the GIF, the long
        # runs and Basilisk side by side: the same Python code and loop, which the README's
        # test command runs on 3.11 from source). 3.10 ran them too until the reaction
        # wheels brought .ci/run to its 20 minutes (benches/README.md, "Build and CI times").
        pytest -q -p no:cacheprovider -m "not slow"
    )
done
