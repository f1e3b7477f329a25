"""geosmc.monte_carlo: determinism whatever the threads, chunks or executor; metrics."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np
import pytest

import geosmc

# Short runs keep the suite fast; the determinism argument does not depend on their length.
SHORT = {"t_final": 5.0, "dt": 1e-3}


def _same(a: geosmc.MonteCarloResult, b: geosmc.MonteCarloResult) -> None:
    assert a.data.keys() == b.data.keys()
    for k in a.data:
        # Bitwise: the same runs computed in the same order of operations.
        np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.fixture(scope="module")
def reference() -> geosmc.MonteCarloResult:
    return geosmc.monte_carlo(24, threads=1, progress=False, omega0_max=1.0, seed=3, **SHORT)


def test_shapes_and_parameters(reference):
    n = len(reference)
    assert n == 24
    assert reference["q0"].shape == (n, 4) and reference["omega0"].shape == (n, 3)
    assert reference["inertia_model"].shape == (n, 3, 3)
    np.testing.assert_allclose(np.linalg.norm(reference["q0"], axis=1), 1.0, atol=1e-15)
    assert (np.linalg.norm(reference["omega0"], axis=1) <= 1.0 + 1e-12).all()
    np.testing.assert_array_equal(reference["index"], np.arange(n))
    assert (reference["failed_step"] == -1).all()
    # M̂ within ±30 % of M entrywise, symmetric and positive definite.
    m = geosmc.PAPER_INERTIA
    for mh in reference["inertia_model"]:
        np.testing.assert_array_equal(mh, mh.T)
        assert (np.abs(mh - m) <= 0.3 * np.abs(m) + 1e-12).all()
        assert np.linalg.eigvalsh(mh)[0] > 0


def test_thread_count_and_chunking_do_not_change_results(reference):
    two = geosmc.monte_carlo(24, threads=2, progress=False, omega0_max=1.0, seed=3, **SHORT)
    chunked = geosmc.monte_carlo(
        24, threads=2, chunk_size=5, progress=False, omega0_max=1.0, seed=3, **SHORT
    )
    _same(reference, two)
    _same(reference, chunked)


def test_prefix_of_a_larger_study_is_the_smaller_study(reference):
    more = geosmc.monte_carlo(30, threads=2, progress=False, omega0_max=1.0, seed=3, **SHORT)
    for k in reference.data:
        np.testing.assert_array_equal(more[k][:24], reference[k], err_msg=k)


def test_seed_changes_the_draws(reference):
    other = geosmc.monte_carlo(24, threads=2, progress=False, omega0_max=1.0, seed=4, **SHORT)
    assert not np.array_equal(other["q0"], reference["q0"])


def _spawn_pool(max_workers: int) -> ProcessPoolExecutor:
    """Worker processes started fresh: forking a process that runs rayon's threads can
    deadlock the child (Python 3.13 warns of it)."""
    return ProcessPoolExecutor(max_workers, mp_context=multiprocessing.get_context("spawn"))


@pytest.mark.parametrize("pool", [ThreadPoolExecutor, _spawn_pool])
def test_executor_gives_the_local_result(reference, pool):
    with pool(max_workers=2) as ex:
        res = geosmc.monte_carlo(
            24, executor=ex, chunk_size=7, progress=False, omega0_max=1.0, seed=3, **SHORT
        )
    _same(reference, res)


def test_dask_local_cluster_gives_the_local_result(reference):
    distributed = pytest.importorskip("dask.distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        res = geosmc.monte_carlo(
            24, executor=client, chunk_size=6, progress=False, omega0_max=1.0, seed=3, **SHORT
        )
    _same(reference, res)


def test_fixed_start_matches_simulate():
    # With no spread and a fixed start, every run is simulate()'s Table 1 run.
    res = geosmc.monte_carlo(
        2, inertia_spread=0.0, q0=geosmc.TABLE1["q0"], progress=False, t_final=20.0
    )
    sim = geosmc.simulate("gsmc", "ideal", t_final=20.0)
    np.testing.assert_array_equal(res["q_err_final"], sim.q_err[-1])
    np.testing.assert_array_equal(res["energy_final"], sim.energy[-1])
    np.testing.assert_array_equal(res["peak_tau"], np.linalg.norm(sim.tau, axis=1).max())
    above = sim.t[sim.q_err > 0.05]
    np.testing.assert_array_equal(res["t_last_q_err_above_0.05"], above[-1])


def test_noise_streams_differ_per_run_and_repeat_per_seed():
    kw = {"q0": geosmc.TABLE1["q0"], "inertia_spread": 0.0, "progress": False, **SHORT}
    a = geosmc.monte_carlo(3, scenario="noisy", **kw)
    b = geosmc.monte_carlo(3, scenario="noisy", **kw)
    _same(a, b)
    assert len(set(a["energy_final"])) == 3  # same start, different noise per run


def test_converged_flags():
    res = geosmc.monte_carlo(4, progress=False, t_final=100.0, q0=geosmc.TABLE1["q0"])
    assert res.converged.all() and res.attitude_converged.all()
    d = res.to_dict()
    assert d["converged"].dtype == bool


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"runs": -1}, "runs"),
        ({"controller": "pid"}, "controller"),
        ({"scenario": "windy"}, "scenario"),
        ({"seed": -1}, "seed"),
        ({"threads": 0}, "threads"),
        ({"inertia_spread": 1.5}, "inertia_spread"),
        ({"inertia_spread": float("nan")}, "inertia_spread"),
        ({"omega0_max": -1.0}, "omega0_max"),
        ({"q0": "sideways"}, "q0"),
        ({"q0": [0, 0, 0, 0]}, "q0"),
        ({"q_d0": "nowhere"}, "q_d0"),
        ({"noise": (-0.1, 0.1)}, "noise"),
        ({"tol": 0.0}, "tol"),
        ({"dt": 0.0}, "dt"),
        ({"t_final": -1.0}, "t_final"),
        ({"chunk_size": 0}, "chunk_size"),
    ],
)
def test_bad_arguments_raise_value_error_naming_them(kwargs, name):
    args = {"runs": 2, "progress": False, "t_final": 1.0, **kwargs}
    runs = args.pop("runs")
    with pytest.raises(ValueError, match=rf"^{name}\b"):
        geosmc.monte_carlo(runs, **args)


def test_m0_must_fit_the_nominal_model():
    with pytest.raises(ValueError, match="^m0"):
        geosmc.monte_carlo(2, m0=20.0, progress=False, t_final=1.0)


def test_metric_names_are_one_scheme_across_the_package():
    """The core's metric names are the package's: the same metric has the same name in a
    study, in a run's metrics (geosmc.metrics) and in the summaries' headers."""
    from geosmc import metrics
    from geosmc.monte_carlo import METRICS

    assert METRICS == tuple(geosmc._core.MONTE_CARLO_METRICS)
    assert set(METRICS) <= set(metrics.LABELS)
    run = metrics.run_metrics(geosmc.simulate("gsmc", t_final=61.0, record_every=10))
    shared = set(METRICS) & set(run)
    assert shared >= {
        "q_err_final",
        "t_last_q_err_above_0.05",
        "t_last_q_err_above_0.01",
        "t_last_s_above_0.01",
        "peak_tau",
        "energy_final",
    }


def test_a_controller_object_is_the_name_with_its_gains():
    kw = {"progress": False, "omega0_max": 0.5, "seed": 2, **SHORT}
    for name, cls in geosmc.REGISTRY.items():
        _same(
            geosmc.monte_carlo(6, controller=name, **kw),
            geosmc.monte_carlo(6, controller=cls(geosmc.PAPER_INERTIA), **kw),
        )
    # Its gains are the ones used.
    a = geosmc.monte_carlo(4, controller=geosmc.GSMC(geosmc.PAPER_INERTIA, lam=0.3), **kw)
    b = geosmc.monte_carlo(4, controller="gsmc", lam=0.3, **kw)
    _same(a, b)
    assert not np.array_equal(a["q_err_final"], geosmc.monte_carlo(4, **kw)["q_err_final"])


def test_a_law_without_switching_reports_no_switch_and_the_baseline_has_s():
    res = geosmc.monte_carlo(3, controller="euclidean_smc", progress=False, **SHORT)
    assert (res["switches"] == 0).all() and np.isfinite(res["t_last_s_above_0.01"]).all()


@pytest.mark.parametrize(
    ("kwargs", "key", "where"),
    [
        ({"controller": "euclidean_smc", "sign_mode": "hysteresis"}, "sign_mode", "'gsmc'"),
        ({"controller": geosmc.GSMC(geosmc.PAPER_INERTIA), "lam": 0.2}, "lam", "set gains"),
        ({"inertia_scale": 1.3, "inertia_model": geosmc.PAPER_INERTIA}, "inertia", "give one"),
        ({"progres": False}, "progres", "monte_carlo()"),
        ({"plant": "lagrange"}, "plant", "Euler's equations only"),
        ({"q0": None, "record_every": 2}, "record_every", "monte_carlo()"),
    ],
)
def test_a_keyword_that_does_not_apply_is_a_type_error(kwargs, key, where):
    with pytest.raises(TypeError) as info:
        geosmc.monte_carlo(2, progress=False, t_final=0.1, **kwargs)
    assert key in str(info.value) and where in str(info.value), str(info.value)
