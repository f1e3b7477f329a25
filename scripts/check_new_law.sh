#!/usr/bin/env bash
# A scratch law written by scripts/new_law.py, in a copy of the repository, with no other
# edit: it flies from Python (alone and in the batch engine's lanes, tests/test_law_*.py),
# through the C API (the generated constructors compile, and the fuzz test flies every law
# of the registry by name), and it has its docs page with its parameter table.
#
#   scripts/check_new_law.sh      (from anywhere; CI runs it, benches/README.md times it)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The tracked files as they are in the working tree.
(cd "$root" && git ls-files -z | tar --null -T - -cf -) | tar -xf - -C "$work"
cd "$work"
python3 scripts/new_law.py scratch_law
# What it wrote passes the lint as it stands.
cargo fmt --check
# The copy's crates build beside the repository's own, in its target folder: the
# dependencies the README's commands built (release) are reused.
export CARGO_TARGET_DIR="$root/target"
python3 -m venv "$work/venv"
# shellcheck disable=SC1091
. "$work/venv/bin/activate"
python -m pip install -q --upgrade pip
python -m pip install -q maturin numpy pytest hypothesis ruff sphinx
maturin develop -q
python scripts/generate_laws.py
ruff check -q tests/test_law_scratch_law.py && ruff format -q --check tests/test_law_scratch_law.py
python -m pytest -q -p no:cacheprovider -o addopts= tests/test_law_scratch_law.py
python - <<'PY'
import sys

sys.path.insert(0, "docs/_ext")
import law_pages

law_pages.every_law_has_a_page(None)
print(law_pages.params_table("scratch_law"))
PY
# The C API's tests build where the embedded checks of .ci/run built theirs.
(cd embedded && CARGO_TARGET_DIR="$root/embedded/target" \
    cargo test -q -p geosmc-capi-check --test fuzz a_torque_is_finite_or_refused)
echo "scratch_law: flies from Python, in the batch engine and from the C API, and has its page"
