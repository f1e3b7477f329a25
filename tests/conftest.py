"""pytest configuration of the Python suite: hypothesis profiles and shared fixtures.

Profiles (select with ``HYPOTHESIS_PROFILE=...``; ``ci`` is the default):

- ``ci``: 100 examples per property (derandomized when ``CI=true``), no deadline (the first
  call into the compiled module and numpy's first linear-algebra call are slow, and timing is
  not what is tested);
- ``dev``: 20 examples, for a quick local loop;
- ``thorough``: 2000 examples, for an occasional deep run.

The strategies live in ``tests/strategies.py``; this file puts ``tests/`` on ``sys.path``
so that ``from strategies import ...`` works under any pytest import mode.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import settings

_HERE = str(Path(__file__).resolve().parent)
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

from strategies import PAPER_M  # noqa: E402

import geosmc  # noqa: E402
from geosmc.metrics import PAPER_CONTROLLERS  # noqa: E402

# Under CI (CI=true) the examples are derandomized, so a run is reproducible; locally each
# run explores new examples (that is how the edge cases near −1̄ and 1e-300 were found).
settings.register_profile(
    "ci",
    max_examples=100,
    deadline=None,
    print_blob=True,
    derandomize=os.environ.get("CI") == "true",
)
settings.register_profile("dev", max_examples=20, deadline=None)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture
def paper_m() -> np.ndarray:
    """eq:M, a fresh copy per test."""
    return PAPER_M.copy()


@pytest.fixture
def paper_m0() -> float:
    """m0 = 6 of Table 1, inside [λmin(M), λmax(M)] of eq:M."""
    return 6.0


@pytest.fixture(scope="session")
def paper_runs() -> dict[tuple[str, str], geosmc.SimulationResult]:
    """Every scenario of Table 1 for the paper's two controllers, 100 s at dt = 1 ms (~0.3 s
    in all), shared by the modules that check them."""
    return {(c, sc): geosmc.simulate(c, sc) for c in PAPER_CONTROLLERS for sc in geosmc.SCENARIOS}
