"""Results compare, save, load (checking what they read), convert and copy by value."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import geosmc
from geosmc.monte_carlo import MonteCarloResult
from geosmc.simulation import SimulationResult

ROOT = Path(__file__).resolve().parents[1]
QUAT = np.array([0.6, 0.0, 0.8, 0.0])


def test_simulation_results_compare_and_round_trip(tmp_path):
    a = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=1)
    b = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=1)
    c = geosmc.simulate("gsmc", "noisy", t_final=0.1, seed=2)
    assert a == b and a != c  # used to raise ValueError (dataclass == on arrays)
    assert a.allclose(b) and not a.allclose(c)
    nudged = SimulationResult(**{**a.to_dict(), "q": a.q * (1 + 1e-12)})
    assert nudged != a and nudged.allclose(a, rtol=1e-9)
    with pytest.raises(TypeError):
        hash(a)
    # load takes the path save was given (save("x") writes x.npz).
    written = a.save(tmp_path / "run")
    assert written == tmp_path / "run.npz"
    assert SimulationResult.load(tmp_path / "run") == a
    assert SimulationResult.load(written) == a


def _tampered(tmp_path, result, **changes):
    arrays = {k: v for k, v in result.to_dict().items() if v is not None}
    arrays.update(changes)
    arrays = {k: v for k, v in arrays.items() if v is not None}
    path = tmp_path / "bad.npz"
    np.savez(path, **arrays)
    return path


def test_load_checks_what_it_reads(tmp_path):
    r = geosmc.simulate("gsmc", t_final=0.01)
    bad = {
        "missing arrays": {"q": None},
        "unknown arrays": {"extra": np.zeros(3)},
        r"q must have shape \(11, 4\)": {"q": np.zeros((11, 3))},
        "q must be float64": {"q": r.q.astype(np.float32)},
        "tau must be finite": {"tau": np.full_like(r.tau, np.inf)},
        "controller must be a string": {"controller": np.zeros(2)},
    }
    for message, change in bad.items():
        path = _tampered(tmp_path, r, **change)
        with pytest.raises(ValueError, match=message):
            SimulationResult.load(path)
    # NaN is allowed only where a column is optional (rows without a value).
    with_nan = r.s.copy()
    with_nan[0] = np.nan
    assert np.isnan(SimulationResult.load(_tampered(tmp_path, r, s=with_nan)).s[0]).all()


def test_monte_carlo_results_save_load_and_to_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    res = geosmc.monte_carlo(3, t_final=1.0, progress=False, omega0_max=0.5)
    assert MonteCarloResult.load(res.save(tmp_path / "study")) == res
    assert MonteCarloResult.load(tmp_path / "study") == res
    np.savez(tmp_path / "bad.npz", controller="gsmc", scenario="ideal", tol=1e-3, index=[0])
    with pytest.raises(ValueError, match="not a geosmc MonteCarloResult"):
        MonteCarloResult.load(tmp_path / "bad.npz")
    df = res.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 3
    assert {"q_err_final", "converged", "q0_3", "inertia_model_2_2"} <= set(df.columns)
    np.testing.assert_array_equal(df["q0_1"], res["q0"][:, 1])
