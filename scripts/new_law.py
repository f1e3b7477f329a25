"""Writes a new control law's scaffolding: its file, its registry line, its test and its page.

    python scripts/new_law.py NAME [--class CLASS] [--root DIR]

``NAME`` is the law's registry name in snake case (``rate_damper``); the Rust type and the
Python class are its camel case (``RateDamper``) unless ``--class`` says otherwise. The script
writes

- ``rust/src/controllers/NAME.rs``: the law, declared once on its fields (``#[derive(Law)]``:
  its parameters' names, rules, defaults and documentation), with a working starting point,
  a PD law on ``q⃗_e`` without feed-forward, ``τ = −k_p q⃗_e − k_d ω_e``, to replace with
  yours;
- its line in the ``registry!`` of ``rust/src/controllers/mod.rs``, which adds it to every
  API (the closed loop, the batch engine's lanes, Python, the C API);
- ``tests/test_law_NAME.py``: it flies from Python, alone and in the batch engine's lanes
  (each lane equal to its run alone, to the bit), and refuses a bad gain by name;
- ``docs/controllers/NAME.md``: its page, whose parameter table comes from the registry.

and nothing else. Then rebuild and regenerate what is generated from the registry::

    pip install -e '.[test]' && python scripts/generate_laws.py && scripts/embedded.sh --header

(``tests/test_generated.py`` fails until the last two have run). ``scripts/check_new_law.sh``
does all of this for a scratch law in a copy of the repository, as CI does.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

LAW = """//! {class_name}: a control law of your own (`scripts/new_law.py` wrote this starting
//! point, a PD law on the attitude error without the feed-forward):
//!
//! `τ = −k_p q⃗_e − k_d ω_e`.
//!
//! Replace the law in `Controller::command` with yours, and its parameters on the struct's
//! fields: each `#[law(param)]` field is a constructor parameter in every API, its doc
//! comment the parameter's documentation. Cite the equations you implement.

use geosmc_derive::Law;
use nalgebra::{{Matrix3, RealField, SimdRealField, Vector3, Vector4}};

use super::{{Command, Controller, Desired, Diagnostics, matched}};
use crate::error::positive;
use crate::fixed::{{mat_vec, neg, scale, sub}};
use crate::inertia::{{Inertia, check_gain}};
use crate::s3::vec_part;
use crate::tracking::TrackingError;

/// {class_name} with its model `M̂`, `k_p > 0` and `k_d` (3×3 SPD).
///
/// # Examples
/// ```
/// use geosmc::controllers::{type_name};
/// use geosmc::{{Controller, Desired, Inertia}};
/// use nalgebra::{{Matrix3, Vector3, Vector4}};
/// let mut law = {type_name}::<f64>::table1(Inertia::new(Matrix3::identity() * 6.0)?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let tau = law.command(&Vector4::new(0.8, 0.6, 0.0, 0.0), &Vector3::zeros(), &d).tau;
/// assert!(tau[0] < 0.0); // it turns back about x
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(
    name = "{name}",
    class = "{class_name}",
    label = "{class_name}",
    summary = "{class_name}: τ = −k_p q⃗_e − k_d ω_e (a PD law without feed-forward; \\
        scripts/new_law.py's starting point)."
)]
pub struct {type_name}<T: SimdRealField + Copy> {{
    /// The controller's model `M̂`.
    #[law(model)]
    inertia: Inertia<T>,
    /// k_p > 0; default matched to Table 1's GSMC, 2λK = 0.6
    #[law(param, rule = positive)]
    k_p: T,
    /// k_d, symmetric positive definite (a scalar k is k·I3); default matched to Table 1's
    /// GSMC, K I3 + λ M̂
    #[law(param, rule = check_gain)]
    k_d: Matrix3<T>,
}}

impl<T: RealField + Copy> {type_name}<T> {{
    /// The default gains, matched to Table 1's GSMC ([`matched`]).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::{type_name};
    /// use geosmc::Inertia;
    /// let law = {type_name}::<f64>::table1(Inertia::new(nalgebra::Matrix3::identity())?);
    /// assert!((law.k_p() - 0.6).abs() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {{
        Self {{
            k_p: matched::attitude_gain(2.0),
            k_d: matched::rate_gain(&inertia),
            inertia,
        }}
    }}
}}

impl<T: SimdRealField + Copy> Controller<T> for {type_name}<T> {{
    /// `τ = −k_p q⃗_e − k_d ω_e`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {{
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        let tau = sub(&scale(&neg(&vec_part(&e.q_e)), self.k_p), &mat_vec(&self.k_d, &e.omega_e));
        Command {{
            tau,
            diagnostics: Some(Diagnostics::default()),
            error: Some(e),
        }}
    }}

    /// No sliding variable, no sign.
    fn diagnostics(
        &self,
        _q: &Vector4<T>,
        _omega: &Vector3<T>,
        _d: &Desired<T>,
    ) -> Diagnostics<T> {{
        Diagnostics::default()
    }}

    /// No internal state.
    fn reset(&mut self) {{}}
}}
"""

TEST = '''"""{class_name} ({name}): it flies from Python, alone and in the batch engine's
lanes, and its parameters are checked (written by scripts/new_law.py; replace with the
law's own claims)."""

from __future__ import annotations

import numpy as np
import pytest

import geosmc


def test_it_turns_the_body_towards_the_reference():
    r = geosmc.simulate("{name}", t_final=20.0, record_every=100)
    assert r.q_err[-1] < r.q_err[0]


def test_every_lane_of_a_batch_is_its_run_alone():
    q0 = np.array([[0.0, 0.6, 0.0, 0.8], [0.8, 0.0, 0.6, 0.0]])
    batch = geosmc.simulate_batch("{name}", q0=q0, t_final=2.0, record_every=100)
    for i, q in enumerate(q0):
        alone = geosmc.simulate("{name}", q0=q, t_final=2.0, record_every=100)
        np.testing.assert_array_equal(batch.q[i], alone.q)


def test_a_bad_gain_is_refused_by_name():
    with pytest.raises(ValueError, match="k_p"):
        geosmc.{class_name}(geosmc.PAPER_INERTIA, k_p=-1.0)
'''

PAGE = """# {class_name}

`geosmc.{class_name}`, registry name `{name}`, in `rust/src/controllers/{name}.rs`.

## The law

$$ \\tau = -k_p\\,\\vec q_e - k_d\\,\\omega_e $$

(`scripts/new_law.py`'s starting point: replace it with the law, its source and its claims.)

## Parameters

From the registry (the declarations on the law's fields):

<!-- law-params: {name} -->

## Claims and the tests that check them

| claim | test |
|---|---|
| it turns the body towards the reference; each lane of a batch is its run alone \
| `tests/test_law_{name}.py` |

## How it flies

```{{run-figures}}
import matplotlib.pyplot as plt
import geosmc

r = geosmc.simulate("{name}", t_final=100.0, record_every=10)
fig, ax = plt.subplots(figsize=(8, 3.5))
ax.semilogy(r.t, r.q_err)
ax.set(xlabel="t (s)", ylabel="‖q_e − 1̄‖", title="{class_name} on Table 1's ideal run")
```
"""


def camel(name: str) -> str:
    return "".join(part.capitalize() for part in name.split("_"))


def write(path: Path, text: str) -> None:
    if path.exists():
        raise SystemExit(f"{path} exists: a law of that name is already there")
    path.write_text(text)
    print(f"wrote {path}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("name", help="the registry name, in snake case (rate_damper)")
    parser.add_argument("--class", dest="class_name", help="the class name (default: CamelCase)")
    parser.add_argument("--root", type=Path, default=ROOT, help="the repository (default: this)")
    args = parser.parse_args(argv)
    name, root = args.name, args.root
    if not re.fullmatch(r"[a-z][a-z0-9]*(_[a-z0-9]+)*", name):
        parser.error(f"{name!r}: the name must be snake case (letters, digits, underscores)")
    type_name = camel(name)
    class_name = args.class_name or type_name
    registry = root / "rust" / "src" / "controllers" / "mod.rs"
    text = registry.read_text()
    block = re.search(r"^registry! \{\n(.*?)^\}", text, re.S | re.M)
    if block is None:
        raise SystemExit(f"{registry}: no registry! block")
    if re.search(rf"^\s*{name}::", block.group(1), re.M):
        raise SystemExit(f"{name} is already in the registry")
    fields = {"name": name, "type_name": type_name, "class_name": class_name}
    law = root / "rust" / "src" / "controllers" / f"{name}.rs"
    write(law, LAW.format(**fields))
    if shutil.which("rustfmt"):  # the lint of .ci/run checks the format
        subprocess.run(["rustfmt", "--edition", "2024", str(law)], check=True)
    write(root / "tests" / f"test_law_{name}.py", TEST.format(**fields))
    write(root / "docs" / "controllers" / f"{name}.md", PAGE.format(**fields))
    line = f"    /// {class_name} (scripts/new_law.py).\n    {name}::{type_name},\n"
    registry.write_text(text[: block.end(1)] + line + text[block.end(1) :])
    print(f"added {name}::{type_name} to the registry in {registry}")
    print(
        "next: pip install -e '.[test]' && python scripts/generate_laws.py"
        " && scripts/embedded.sh --header"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
