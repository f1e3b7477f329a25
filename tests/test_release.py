"""Fig. 4(c)'s moving RMS, the release check and the license files."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

import geosmc
from geosmc.plots import moving_rms, panels

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


def test_fig4c_shows_a_moving_rms_of_the_torque():
    t = np.arange(0, 10, 1e-3)
    x = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)  # ±1 every sample
    np.testing.assert_allclose(moving_rms(t, x), 1.0)
    ramp = moving_rms(t, t)
    assert abs(ramp[5000] - math.sqrt(np.mean(t[4500:5500] ** 2))) < 1e-12
    r = geosmc.simulate("euclidean_smc", "noisy", t_final=20.0, seed=0)
    raw, shown = panels(False)[2][2](r), panels(True)[2][2](r)
    # The raw ‖τ‖ jumps by the noise every sample; what Fig. 4(c) plots is smooth.
    assert np.abs(np.diff(shown)).max() < 0.02 * np.abs(np.diff(raw)).max()


def test_the_release_check_knows_a_shippable_wheel():
    sys.path.insert(0, str(ROOT / "scripts"))
    try:
        import check_dist
    finally:
        sys.path.pop(0)
    good = "geosmc-0.1.0-cp310-abi3-manylinux2014_x86_64.manylinux_2_17_x86_64.whl"
    assert check_dist.WHEEL.fullmatch(good)
    for bad in (
        "geosmc-0.1.0-cp310-abi3-linux_x86_64.whl",  # what `pip wheel .` gives: PyPI refuses it
        "geosmc-0.1.0-cp310-abi3-manylinux_2_34_x86_64.whl",  # a plain maturin build here
        "geosmc-0.1.0-cp311-cp311-manylinux2014_x86_64.manylinux_2_17_x86_64.whl",
    ):
        assert not check_dist.WHEEL.fullmatch(bad), bad
    assert "release_check.sh" in (ROOT / ".ci" / "run").read_text()


def test_the_license_files_exist_and_are_declared():
    pyproject = (ROOT / "pyproject.toml").read_text()
    assert 'license = "MIT OR Apache-2.0"' in pyproject
    assert 'license-files = ["LICENSE-MIT", "LICENSE-APACHE"]' in pyproject
    assert 'license = "MIT OR Apache-2.0"' in (ROOT / "Cargo.toml").read_text()
    assert "Permission is hereby granted" in (ROOT / "LICENSE-MIT").read_text()
    assert "Apache License" in (ROOT / "LICENSE-APACHE").read_text()
    assert "Version 2.0" in (ROOT / "LICENSE-APACHE").read_text()
