"""The sampled-data closed loop geosmc.simulate (NOTES, "Sampled-data loop"; §5, Table 1):
thm1 on the paper's scenarios, the "hardware in the loop" contract (a Python loop of
RigidBody.step and the controllers' .torque reproduces simulate), the record, the
overrides, Remark 1 (corrected) and the validation of every parameter.

A 100 s run at dt = 1 ms takes ~30 ms, so the paper's runs are used as they are.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from strategies import EPS, IDENTITY_Q, PAPER_M, assert_close
from test_validation import expect_error

import geosmc
from geosmc import GSMC, TABLE1, EuclideanSMC, RigidBody, SimulationError, lie, simulate
from geosmc.simulation import CONTROLLERS, SCENARIOS, SimulationResult, scenario_parameters

AXIS = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
#: q0,e = −0.9: a 52° error written with the "wrong" sign (q_d(0) = 1̄).
Q0_NEGATIVE = np.concatenate([[-0.9], np.sqrt(1.0 - 0.81) * AXIS])
K_R_FULL = np.array(
    [[3.0, 0.5, 0.0, 0.2], [0.5, 2.5, 0.3, 0.0], [0.0, 0.3, 3.5, 0.4], [0.2, 0.0, 0.4, 2.8]]
)
SINE = {
    "omega_d": np.array([0.1, -0.2, 0.3]),
    "omega_d_amplitude": np.array([0.5, 0.3, -0.4]),
    "omega_d_frequency": 0.7,
    "q_d0": lie.qexp([0.2, 0.1, -0.3]),
}


def q_e_of(q: np.ndarray, q_d: np.ndarray) -> np.ndarray:
    """eq:qErr, q_e = q_d⁻¹ ⊗ q, row by row."""
    return np.array([lie.qmul(lie.qinv(b), a) for a, b in zip(q, q_d, strict=True)])


@pytest.fixture(scope="module")
def paper_runs() -> dict[tuple[str, str], SimulationResult]:
    """Every scenario of Table 1 for both controllers, 100 s at dt = 1 ms (~0.3 s in all)."""
    return {(c, sc): simulate(c, sc) for c in CONTROLLERS for sc in SCENARIOS}


# ----------------------------------------------------------------------------- thm1 and §5


def test_thm1_ideal_gsmc_converges(paper_runs):
    r = paper_runs["gsmc", "ideal"]
    assert r.q_err[-1] < 1e-3
    # Still converging, not merely small: the loop on H contracts at ≈ λ = 0.1/s.
    assert r.q_err[-1] < 0.5 * r.q_err[np.searchsorted(r.t, 80.0)]
    assert r.q_err[0] == pytest.approx(np.sqrt(2.0), abs=1e-15)  # q0 = [0, ū]: 90° away


@pytest.mark.parametrize("controller", CONTROLLERS)
@pytest.mark.parametrize("scenario", ["uncertain_plus", "uncertain_minus"])
def test_uncertain_inertia_both_converge(paper_runs, controller, scenario):
    """thm1 assumes M̂ = M; with M̂ = 1.3 M or 0.7 M the mismatched feed-forward (eq:Tff with
    M̂) leaves a residual ball (~8e-4 at 100 s, see tests/closed_loop.rs): three orders below
    the start (√2) and no longer growing."""
    r = paper_runs[controller, scenario]
    assert r.q_err[-1] < 1.5e-3
    assert r.q_err[-1] < 1.2 * r.q_err[np.searchsorted(r.t, 80.0)]


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_noisy_true_error_stays_in_the_papers_band(paper_runs, controller):
    """§5: under the paper's noise ‖q_e − 1̄‖ of the true state stays within [0, 0.1] in the
    steady state (t ≥ 60 s)."""
    r = paper_runs[controller, "noisy"]
    steady = r.t >= 60.0
    assert r.q_err[steady].max() < 0.1
    # The noise reaches the controller: the measured error differs from the true one.
    assert np.abs(r.q_err_measured - r.q_err).max() > 1e-3
    assert np.abs(r.s_measured - r.s).max() > 1e-3


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_ideal_both_converge_and_noise_free_measurements_are_the_state(paper_runs, controller):
    for scenario in ("ideal", "uncertain_plus", "uncertain_minus"):
        r = paper_runs[controller, scenario]
        np.testing.assert_array_equal(r.q_err_measured, r.q_err)
        np.testing.assert_array_equal(r.s_measured, r.s)
    assert paper_runs[controller, "ideal"].q_err[-1] < 1e-3


# ----------------------------------------------------------------------------- the record


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_result_shapes_dtypes_and_time_grid(controller):
    r = simulate(controller, "ideal", t_final=1.0)
    n = 1001
    shapes = {
        "t": (n,),
        "q": (n, 4),
        "omega": (n, 3),
        "q_d": (n, 4),
        "omega_d": (n, 3),
        "tau": (n, 3),
        "s": (n, 4),
        "s_measured": (n, 4),
        "q_err": (n,),
        "q_err_measured": (n,),
        "energy": (n,),
    }
    for name, shape in shapes.items():
        a = getattr(r, name)
        assert isinstance(a, np.ndarray), name
        assert a.shape == shape, name
        assert a.dtype == np.float64, name
        assert np.all(np.isfinite(a)), name
    assert r.controller == controller and r.scenario == "ideal"
    # t_k = k dt exactly (the loop computes k · dt, it does not accumulate).
    np.testing.assert_array_equal(r.t, np.arange(n) * 1e-3)
    # Initial conditions of Table 1.
    np.testing.assert_array_equal(r.q[0], TABLE1["q0"])
    np.testing.assert_array_equal(r.omega[0], np.zeros(3))
    np.testing.assert_array_equal(r.q_d[0], IDENTITY_Q)
    np.testing.assert_array_equal(r.omega_d, np.tile(TABLE1["omega_d"], (n, 1)))
    assert r.energy[0] == 0.0
    # The quaternions stay on S³ (renormalized every step).
    assert np.abs(np.linalg.norm(r.q, axis=1) - 1.0).max() < 4 * EPS
    assert np.abs(np.linalg.norm(r.q_d, axis=1) - 1.0).max() < 4 * EPS


def test_run_covers_round_t_final_over_dt_steps():
    assert len(simulate("gsmc", t_final=0.0104).t) == 11  # N = round(10.4) = 10
    assert len(simulate("gsmc", t_final=0.0096).t) == 11  # N = round(9.6) = 10
    r = simulate("gsmc", t_final=0.0)
    assert len(r.t) == 1 and r.energy[0] == 0.0


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_record_is_self_consistent(paper_runs, controller):
    """The recorded q_err, energy and s are what their definitions give from the recorded
    q, q_d, τ, ω."""
    r = paper_runs[controller, "ideal"]
    # q_err = ‖q_d⁻¹ ⊗ q − 1̄‖: one quaternion product and a norm, a few EPS.
    sub = slice(None, None, 97)
    q_e = q_e_of(r.q[sub], r.q_d[sub])
    assert_close(r.q_err[sub], np.linalg.norm(q_e - IDENTITY_Q, axis=1), 8 * EPS, "q_err")
    # E_k = (Σ_{j<k} ‖τ_j‖² dt)^½; a running sum of N terms carries a relative error of at
    # most N EPS (both sides sum in the same order; measured ~2 EPS).
    e_sq = np.concatenate([[0.0], np.cumsum(np.sum(r.tau[:-1] ** 2, axis=1) * 1e-3)])
    assert_close(r.energy**2, e_sq, len(r.t) * EPS * e_sq[-1], "energy")
    assert np.all(np.diff(r.energy) >= 0.0)
    # s is the controller's sliding variable at the recorded state (eq:s1 / eq:s0): a few
    # flops of unit-size terms.
    c = GSMC(PAPER_M) if controller == "gsmc" else EuclideanSMC(PAPER_M)
    for k in range(0, len(r.t), 4999):
        s = c.sliding_variable(r.q[k], r.omega[k], r.q_d[k], r.omega_d[k])
        assert_close(r.s[k], s, 16 * EPS, f"s at t = {r.t[k]}")
    norms = r.norms()
    assert_close(norms["tau"], np.linalg.norm(r.tau, axis=1), 0.0)
    assert_close(norms["s"], np.linalg.norm(r.s, axis=1), 0.0)
    assert_close(norms["s_measured"], np.linalg.norm(r.s_measured, axis=1), 0.0)


@pytest.mark.parametrize("every", [1, 2, 7, 1000, 1001, 5000])
def test_record_every_takes_every_kth_row(every):
    full = simulate("gsmc", "noisy", t_final=1.0, seed=5)
    r = simulate("gsmc", "noisy", t_final=1.0, seed=5, record_every=every)
    n_steps = 1000
    assert len(r.t) == n_steps // every + 1
    for name in SimulationResult._ARRAYS:
        np.testing.assert_array_equal(getattr(r, name), getattr(full, name)[::every], name)


def test_record_every_accepts_numpy_integers():
    r = simulate("gsmc", t_final=0.01, record_every=np.int64(5))
    assert len(r.t) == 3


def test_save_load_round_trip(tmp_path):
    r = simulate("euclidean_smc", "noisy", t_final=0.5, seed=3)
    path = r.save(tmp_path / "run.npz")
    assert path == tmp_path / "run.npz" and path.is_file()
    back = SimulationResult.load(path)
    assert back.controller == "euclidean_smc" and back.scenario == "noisy"
    for name in SimulationResult._ARRAYS:
        a, b = getattr(r, name), getattr(back, name)
        assert b.dtype == a.dtype and b.shape == a.shape
        np.testing.assert_array_equal(b, a, name)
    # Without the suffix numpy appends it; save returns the path actually written.
    path2 = r.save(str(tmp_path / "bare"))
    assert path2 == tmp_path / "bare.npz" and path2.is_file()
    np.testing.assert_array_equal(SimulationResult.load(path2).tau, r.tau)


def test_to_dict():
    r = simulate("gsmc", t_final=0.1)
    d = r.to_dict()
    assert set(d) == {"controller", "scenario", *SimulationResult._ARRAYS}
    assert d["controller"] == "gsmc" and d["scenario"] == "ideal"
    for name in SimulationResult._ARRAYS:
        assert d[name] is getattr(r, name)


# ----------------------------------------------------------------------------- hardware in the loop


def python_loop(
    controller: str, n: int, dt: float, overrides: dict[str, Any], reference=None
) -> dict[str, np.ndarray]:
    """The sampled-data loop of NOTES written in Python around the package's RigidBody.step
    and .torque: measure, compute τ once, saturate, hold it (plus the disturbance) over the
    step, advance the plant. ``reference(k)`` gives (q_d, ω_d, ω̇_d) at t = k dt; by default
    the closed form q_d(t) = q_d(0) ⊗ exp(t ω_d) of a constant ω_d."""
    p = scenario_parameters("ideal", overrides)
    m = p["inertia"]
    m_hat = p["inertia_model"] if p["inertia_model"] is not None else p["inertia_scale"] * m
    if controller == "gsmc":
        c = GSMC(
            m_hat,
            m0=p["m0"],
            lam=p["lam"],
            k_r=p["k_r"],
            sign_mode=p["sign_mode"],
            hysteresis=p["hysteresis"],
        )
    else:
        c = EuclideanSMC(m_hat, m0=p["m0"], lambda_=p["lambda_"], k_s=p["k_s"])
    body = RigidBody(m)
    if reference is None:

        def reference(k):
            return lie.qmul(p["q_d0"], lie.qexp(p["omega_d"] * (k * dt))), p["omega_d"], None

    disturbance = np.zeros(3) if p["disturbance"] is None else np.asarray(p["disturbance"])
    for name in ("q0", "omega0", "q_d0", "omega_d"):
        p[name] = np.asarray(p[name], dtype=float)
    q, omega = p["q0"], p["omega0"]
    out: dict[str, list] = {k: [] for k in ("t", "q", "omega", "q_d", "tau", "s", "h")}
    energy_sq = [0.0]
    for k in range(n + 1):
        q_d, omega_d, omega_d_dot = reference(k)
        tau = c.torque(q, omega, q_d, omega_d, omega_d_dot)
        if p["tau_max"] is not None:
            tau = np.clip(tau, -p["tau_max"], p["tau_max"])
        for name, v in (("t", k * dt), ("q", q), ("omega", omega), ("q_d", q_d), ("tau", tau)):
            out[name].append(v)
        out["s"].append(c.sliding_variable(q, omega, q_d, omega_d))
        if k < n:
            q, omega = body.step(q, omega, tau + disturbance, dt)
            energy_sq.append(energy_sq[-1] + float(tau @ tau) * dt)
    res = {k: np.array(v) for k, v in out.items()}
    res["energy"] = np.sqrt(np.array(energy_sq))
    return res


HIL_CASES = {
    "table1": ("both", {}),
    "gains": ("gsmc", {"lam": 0.5, "k_r": K_R_FULL, "m0": 4.0}),
    "baseline-gains": ("euclidean_smc", {"lambda_": 0.3 * K_R_FULL, "k_s": K_R_FULL, "m0": 9.0}),
    "model-1.3M": ("both", {"inertia_scale": 1.3}),
    "explicit-model": ("both", {"inertia_model": PAPER_M + np.diag([0.5, -0.3, 0.2])}),
    "limit-and-disturbance": ("both", {"tau_max": 0.2, "disturbance": [0.05, -0.02, 0.01]}),
    "hysteresis-from-q0e<0": ("gsmc", {"sign_mode": "hysteresis", "q0": Q0_NEGATIVE}),
    "memoryless-from-q0e<0": ("gsmc", {"sign_mode": "memoryless", "q0": Q0_NEGATIVE}),
    "other-start": (
        "both",
        {
            "q0": lie.qexp([1.0, -0.5, 2.0]),
            "omega0": [0.3, -0.2, 0.1],
            "q_d0": lie.qexp([0.1, 0.2, 0.3]),
            "omega_d": [0.2, -0.1, 0.05],
        },
    ),
}


def _hil_params():
    out = []
    for case, (which, ov) in HIL_CASES.items():
        for c in CONTROLLERS if which == "both" else (which,):
            out.append(pytest.param(c, ov, id=f"{c}-{case}"))
    return out


def assert_loop_matches(r: SimulationResult, py: dict[str, np.ndarray], n: int) -> None:
    """Differences enter only at round-off: the binding renormalizes q at every call, which
    the Rust loop does not (≤ 1 ulp per step). The closed loop does not amplify them (it is
    stable), so a linear accumulation bound of n EPS times the size of each quantity holds
    with a wide margin (measured: ~10 EPS after 2000 steps)."""
    np.testing.assert_array_equal(r.t, py["t"])
    for name in ("q", "omega", "q_d", "tau", "s", "energy"):
        a, b = getattr(r, name), py[name]
        assert a.shape == b.shape, name
        assert_close(a, b, 4 * n * EPS * (1.0 + np.abs(b).max()), name)


@pytest.mark.parametrize(("controller", "overrides"), _hil_params())
def test_python_loop_of_step_and_torque_reproduces_simulate(controller, overrides):
    n, dt = 2000, 1e-3
    r = simulate(controller, "ideal", t_final=n * dt, dt=dt, **overrides)
    py = python_loop(controller, n, dt, overrides)
    assert_loop_matches(r, py, n)
    if "tau_max" in overrides:
        assert np.abs(py["tau"]).max() == pytest.approx(overrides["tau_max"])  # it saturated


def test_python_loop_reproduces_simulate_with_a_time_varying_reference():
    """The same contract with a sinusoidal ω_d: the loop is fed simulate's own q_d (checked
    against an independent integration below), the formula's ω_d, and ω̇_d = a f cos(f t),
    so it also shows that the controllers receive ω̇_d."""
    n, dt = 2000, 1e-3
    a, f = SINE["omega_d_amplitude"], SINE["omega_d_frequency"]
    for controller in CONTROLLERS:
        r = simulate(controller, "ideal", t_final=n * dt, dt=dt, **SINE)

        def reference(k, r=r):
            t = k * dt
            return r.q_d[k], SINE["omega_d"] + a * np.sin(f * t), a * f * np.cos(f * t)

        py = python_loop(controller, n, dt, SINE, reference)
        assert_loop_matches(r, py, n)
        # Without ω̇_d the torques differ by M̂ Rᵀ(q_e) ω̇_d ~ 0.2 N m: the test can tell.
        py0 = python_loop(controller, 10, dt, SINE, lambda k, r=r: reference(k)[:2] + (None,))
        assert np.abs(py0["tau"][:11] - r.tau[:11]).max() > 1e-2


# ----------------------------------------------------------------------------- plants, references


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_lagrange_plant_equals_euler_plant(controller):
    """Both plants integrate the same ODE (NOTES: the Lagrangian q̈ is Euler's q̈ exactly)
    with RK4 at dt = 1 ms, in two coordinates; they differ by the RK4 truncation, O(dt⁴) per
    unit time (≲ 1e-11 over 20 s), well below 1e-9."""
    a = simulate(controller, "ideal", t_final=20.0)
    b = simulate(controller, "ideal", t_final=20.0, plant="lagrange")
    for name in ("q", "omega", "tau"):
        assert np.abs(getattr(a, name) - getattr(b, name)).max() < 1e-9, name
    assert np.abs(a.q - b.q).max() > 0.0  # really a different integration


def rk4_reference(q_d0, omega_d_of_t, t_final: float, h: float) -> np.ndarray:
    """q̇_d = ½ J(q_d) ω_d(t) (eq:KinQ) by classical RK4 in numpy with step h, renormalized."""

    def j(x):
        return np.array(
            [
                [-x[1], -x[2], -x[3]],
                [x[0], -x[3], x[2]],
                [x[3], x[0], -x[1]],
                [-x[2], x[1], x[0]],
            ]
        )

    def rhs(t, x):
        return 0.5 * j(x) @ omega_d_of_t(t)

    q = np.array(q_d0, dtype=float)
    for k in range(round(t_final / h)):
        t = k * h
        k1 = rhs(t, q)
        k2 = rhs(t + h / 2, q + h / 2 * k1)
        k3 = rhs(t + h / 2, q + h / 2 * k2)
        k4 = rhs(t + h, q + h * k3)
        q = q + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        q /= np.linalg.norm(q)
    return q


def test_sinusoidal_reference_follows_the_kinematics():
    """simulate integrates q_d with RK4 at the loop's dt = 10 ms; a numpy RK4 at 1 ms is
    exact to ~1e-14 (it agrees with 0.5 ms to 1e-14). RK4's global error is O(dt⁴): with
    ‖ω_d‖ ≤ 1 rad/s and f = 0.7 rad/s, ~1e-12 at dt = 10 ms over 10 s (measured 3e-12).
    1e-9 is that bound with margin; a first-order or held-ω_d update errs by ~1e-3."""
    a, f, off = SINE["omega_d_amplitude"], SINE["omega_d_frequency"], SINE["omega_d"]
    r = simulate("gsmc", "ideal", t_final=10.0, dt=1e-2, **SINE)
    # ω_d(t) = offset + a sin(f t): one sin and a multiply-add.
    assert_close(r.omega_d, off + a * np.sin(f * r.t[:, None]), 4 * EPS, "ω_d(t)")
    q_fine = rk4_reference(SINE["q_d0"], lambda t: off + a * np.sin(f * t), 10.0, 1e-3)
    assert np.abs(r.q_d[-1] - q_fine).max() < 1e-9


def test_single_axis_sinusoid_has_a_closed_form():
    """For ω_d(t) = (w + a sin(f t)) n̂ about a fixed axis, q_d(t) = q_d(0) ⊗ exp(n̂ φ(t)) with
    φ = w t + a (1 − cos f t)/f; simulate's RK4 (dt = 1 ms) meets it to O(dt⁴) ~ 1e-14 per
    step, accumulated over 20 s: ≤ 1e-10."""
    n_hat = np.array([2.0, -1.0, 2.0]) / 3.0
    w, a, f = 0.2, 0.6, 0.9
    q_d0 = lie.qexp([0.3, 0.0, -0.4])
    r = simulate(
        "euclidean_smc",
        t_final=20.0,
        q_d0=q_d0,
        omega_d=w * n_hat,
        omega_d_amplitude=a * n_hat,
        omega_d_frequency=f,
        record_every=1000,
    )
    for t, q_d in zip(r.t, r.q_d, strict=True):
        phi = w * t + a * (1.0 - np.cos(f * t)) / f
        assert_close(q_d, lie.qmul(q_d0, lie.qexp(phi * n_hat)), 1e-10, f"t = {t}")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_tracking_a_sinusoidal_reference_converges(controller):
    """thm1 holds for any twice differentiable ω_d (the controllers use ω̇_d): from Table 1's
    start both controllers converge onto the moving reference. (The sampled-data loop holds
    τ over each step, so a time-varying reference leaves an O(dt) floor, ~1e-4 at 1 ms.)"""
    r = simulate(controller, "ideal", **SINE)
    assert r.q_err[r.t >= 60.0].max() < 1e-2
    assert r.q_err[r.t >= 80.0].max() < 1e-3
    assert r.q_err[-1] < 1e-3


def test_zero_amplitude_is_the_constant_reference():
    a = simulate("gsmc", t_final=5.0, omega_d_amplitude=np.zeros(3), omega_d_frequency=3.0)
    b = simulate("gsmc", t_final=5.0)
    np.testing.assert_array_equal(a.q, b.q)


# ----------------------------------------------------------------------------- overrides


def test_overrides_change_the_run():
    base = simulate("gsmc", t_final=20.0)
    for ov in (
        {"lam": 0.3},
        {"k_r": K_R_FULL},
        {"inertia_scale": 1.1},
        {"q0": lie.qexp([0.1, 0.2, 0.3])},
        {"omega0": [0.1, 0.0, 0.0]},
        {"omega_d": [0.0, 0.1, 0.0]},
        {"disturbance": [0.01, 0.0, 0.0]},
        {"tau_max": 0.1},
        {"inertia": PAPER_M * 1.05},
        {"inertia_model": PAPER_M * 0.95},
    ):
        r = simulate("gsmc", t_final=20.0, **ov)
        assert np.abs(r.q - base.q).max() > 1e-6, ov
    # Baseline gains.
    b = simulate("euclidean_smc", t_final=20.0)
    for ov in ({"lambda_": 0.2 * np.eye(4)}, {"k_s": K_R_FULL}):
        assert np.abs(simulate("euclidean_smc", t_final=20.0, **ov).q - b.q).max() > 1e-6
    # m0 does not act (Jᵀ(q) q = 0 removes m0 q qᵀ from τ = 2 Jᵀ τ̄, see test_controllers):
    # it changes the run only by round-off, n EPS per unit size as in the loop tests.
    for controller, ref in (("gsmc", base), ("euclidean_smc", b)):
        r = simulate(controller, t_final=20.0, m0=4.0)
        assert_close(r.q, ref.q, 4 * len(r.t) * EPS, f"{controller}: m0")
    # The GSMC ignores the baseline's gains and vice versa.
    np.testing.assert_array_equal(simulate("gsmc", t_final=20.0, k_s=K_R_FULL).q, base.q)
    np.testing.assert_array_equal(simulate("euclidean_smc", t_final=20.0, k_r=K_R_FULL).q, b.q)


def test_scenarios_are_overrides_of_table1():
    a = simulate("gsmc", "uncertain_plus", t_final=10.0)
    b = simulate("gsmc", "ideal", t_final=10.0, inertia_model=1.3 * PAPER_M)
    np.testing.assert_array_equal(a.q, b.q)
    c = simulate("gsmc", "noisy", t_final=10.0, noise=None)
    np.testing.assert_array_equal(c.q, simulate("gsmc", "ideal", t_final=10.0).q)
    d = simulate("gsmc", "ideal", t_final=10.0, noise=(0.1, 0.1))
    np.testing.assert_array_equal(d.q, simulate("gsmc", "noisy", t_final=10.0).q)
    e = simulate("gsmc", "ideal", t_final=10.0, noise=0.1)  # one number for both
    np.testing.assert_array_equal(e.q, d.q)
    # A noise of zero amplitude is a noise-free measurement, up to the renormalization of
    # q_m = (q + 0 ν)/‖q‖ (≤ 1 ulp per step, not amplified: n EPS as in the loop tests).
    z = simulate("gsmc", "ideal", t_final=10.0, noise=(0.0, 0.0))
    assert_close(z.q, simulate("gsmc", t_final=10.0).q, 4 * len(z.t) * EPS, "zero noise")


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_torque_limit_is_respected(controller):
    tau_max = 0.15
    r = simulate(controller, "noisy", tau_max=tau_max, t_final=30.0)
    assert np.abs(r.tau).max() <= tau_max
    assert np.isclose(np.abs(r.tau).max(), tau_max)  # active: the unlimited peak is ~0.5 N m
    assert np.abs(simulate(controller, "noisy", t_final=30.0).tau).max() > 2 * tau_max


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_disturbance_is_applied_but_not_recorded_in_tau(controller):
    """A constant disturbance d acts on the plant, unknown to the controller. Neither law has
    integral action, so the loop settles at a residual error (~0.1 for this d) where the
    body turns steadily: M ω̇ = (M ω)×ω + τ + d ≈ 0 with the recorded τ, which excludes d."""
    d = np.array([0.05, -0.03, 0.02])
    r = simulate(controller, disturbance=d)
    ideal = simulate(controller)
    assert r.q_err[-1] > 100 * ideal.q_err[-1]
    assert r.q_err[-1] < 0.2
    at_70 = r.q_err[np.searchsorted(r.t, 70.0)]
    assert abs(r.q_err[-1] - at_70) < 0.02 * r.q_err[-1]  # settled
    # Settled means ‖M ω̇‖ ≲ 1e-5 (measured); without d in the plant the balance would be
    # off by ‖d‖ = 0.062, with d in the record too by 2‖d‖.
    w = r.omega[-1]
    assert np.linalg.norm(np.cross(PAPER_M @ w, w) + r.tau[-1] + d) < 1e-3


# ----------------------------------------------------------------------------- Remark 1


def test_remark1_memoryless_converges_to_minus_identity_and_none_to_plus():
    """From q0,e = −0.9, the law on h·q_e with h = sign(q0,e) (Remark 1 corrected) takes the
    short way to −1̄; the paper's law goes the long way round to +1̄."""
    memo = simulate("gsmc", q0=Q0_NEGATIVE, sign_mode="memoryless")
    hyst = simulate("gsmc", q0=Q0_NEGATIVE, sign_mode="hysteresis")
    none = simulate("gsmc", q0=Q0_NEGATIVE)
    for r in (memo, hyst):
        q_e = lie.qmul(lie.qinv(r.q_d[-1]), r.q[-1])
        assert np.linalg.norm(q_e + IDENTITY_Q) < 1e-3
    q_e = lie.qmul(lie.qinv(none.q_d[-1]), none.q[-1])
    assert np.linalg.norm(q_e - IDENTITY_Q) < 1e-3
    # Same final attitude; the paper's law turned 308° instead of 52° and spent more.
    assert memo.energy[-1] < none.energy[-1]
    # Along the memoryless run s is tangent to S³ at q_e (s is a sum of O(1) terms).
    sub = slice(None, None, 100)
    q_e = q_e_of(memo.q[sub], memo.q_d[sub])
    assert np.abs(np.sum(q_e * memo.s[sub], axis=1)).max() < 16 * EPS


def test_remark1_memoryless_from_q_is_the_paper_law_from_minus_q():
    """±q are one attitude: the memoryless law from q0 (q0,e < 0) and the paper's law from
    −q0 see the same h·q_e at every sample, and RK4 of q̇ = ½ J(q) ω is odd in q, so the runs
    are mirror images bitwise: same τ, ω and s, and q ↦ −q."""
    memo = simulate("gsmc", q0=Q0_NEGATIVE, sign_mode="memoryless")
    none = simulate("gsmc", q0=-Q0_NEGATIVE)
    np.testing.assert_array_equal(memo.tau, none.tau)
    np.testing.assert_array_equal(memo.omega, none.omega)
    np.testing.assert_array_equal(memo.q, -none.q)
    np.testing.assert_array_equal(memo.s, none.s)


# ----------------------------------------------------------------------------- noise seeds


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_same_seed_same_run_different_seed_different_run(controller):
    a = simulate(controller, "noisy", t_final=5.0, seed=11)
    b = simulate(controller, "noisy", t_final=5.0, seed=11)
    c = simulate(controller, "noisy", t_final=5.0, seed=12)
    for name in SimulationResult._ARRAYS:
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), name)
    assert not np.array_equal(a.tau[0], c.tau[0])  # the first measurement is already noisy
    assert np.abs(a.q - c.q).max() > 1e-6
    # The seed only matters with noise.
    np.testing.assert_array_equal(
        simulate(controller, t_final=5.0, seed=11).q, simulate(controller, t_final=5.0).q
    )


def test_default_seed_is_zero():
    np.testing.assert_array_equal(
        simulate("gsmc", "noisy", t_final=2.0).tau,
        simulate("gsmc", "noisy", t_final=2.0, seed=0).tau,
    )


# ----------------------------------------------------------------------------- blow-up


@pytest.mark.parametrize(
    ("controller", "overrides"),
    [
        ("gsmc", {"k_r": 1e12 * np.eye(4), "dt": 1e-2}),
        ("gsmc", {"lam": 1e6, "dt": 1e-2}),
        ("euclidean_smc", {"k_s": 1e12 * np.eye(4), "dt": 1e-2}),
    ],
)
def test_non_finite_state_raises_simulation_error(controller, overrides):
    """Absurd gains with a coarse dt make the explicit loop diverge to infinity within a few
    steps; simulate must say so (with the step and time), not return NaN."""
    with pytest.raises(SimulationError) as info:
        simulate(controller, t_final=10.0, **overrides)
    exc = info.value
    assert isinstance(exc, RuntimeError)
    assert exc.__class__ is geosmc._core.SimulationError
    message, step, t = exc.args
    assert isinstance(message, str) and "non-finite" in message
    assert isinstance(step, int) and step >= 1
    assert t == pytest.approx(step * overrides["dt"], rel=1e-12)
    assert str(step) in message


# ----------------------------------------------------------------------------- validation


SIM_BADS: list[tuple[str, dict[str, Any], str, bool]] = [
    # (id, kwargs, name the error must carry, TypeError allowed)
    ("controller-unknown", {"controller": "pid"}, "controller", False),
    ("controller-case", {"controller": "GSMC"}, "controller", False),
    ("scenario-unknown", {"scenario": "real"}, "scenario", False),
    ("override-unknown", {"k_p": 1.0}, "k_p", True),  # Python's rule for unknown keywords
    ("override-typo", {"lambda": 0.1}, "lambda", True),
    ("dt-zero", {"dt": 0.0}, "dt", False),
    ("dt-negative", {"dt": -1e-3}, "dt", False),
    ("dt-nan", {"dt": float("nan")}, "dt", False),
    ("dt-inf", {"dt": float("inf")}, "dt", False),
    ("dt-str", {"dt": "x"}, "dt", True),
    ("t_final-negative", {"t_final": -1.0}, "t_final", False),
    ("t_final-nan", {"t_final": float("nan")}, "t_final", False),
    ("t_final-inf", {"t_final": float("inf")}, "t_final", False),
    ("t_final-too-many-steps", {"t_final": 1e10, "dt": 1e-6}, "t_final", False),
    ("record_every-zero", {"record_every": 0}, "record_every", False),
    ("record_every-negative", {"record_every": -3}, "record_every", False),
    ("record_every-float", {"record_every": 1.5}, "record_every", False),
    ("record_every-str", {"record_every": "2"}, "record_every", False),
    ("record_every-bool", {"record_every": True}, "record_every", False),
    ("record_every-None", {"record_every": None}, "record_every", False),
    ("seed-negative", {"seed": -1}, "seed", False),
    ("seed-float", {"seed": 1.5}, "seed", False),
    ("seed-bool", {"seed": True}, "seed", False),
    ("seed-str", {"seed": "0"}, "seed", False),
    ("seed-beyond-u64", {"seed": 2**64}, "seed", False),
    ("noise-negative-n1", {"noise": (-0.1, 0.1)}, "noise", False),
    ("noise-negative-n2", {"noise": (0.1, -0.1)}, "noise", False),
    ("noise-negative-scalar", {"noise": -0.1}, "noise", False),
    ("noise-nan", {"noise": (float("nan"), 0.1)}, "noise", False),
    ("noise-inf", {"noise": float("inf")}, "noise", False),
    ("noise-triple", {"noise": (0.1, 0.1, 0.1)}, "noise", False),
    ("noise-str", {"noise": "x"}, "noise", False),
    ("lam-zero", {"lam": 0.0}, "lam", False),
    ("lam-negative", {"lam": -0.1}, "lam", False),
    ("lam-nan", {"lam": float("nan")}, "lam", False),
    ("m0-below", {"m0": 1.0}, "m0", False),
    ("m0-above", {"m0": 100.0}, "m0", False),
    ("m0-nan", {"m0": float("nan")}, "m0", False),
    ("m0-outside-model-range", {"m0": 4.0, "inertia_scale": 0.3}, "m0", False),
    ("k_r-not-spd", {"k_r": np.diag([1.0, -1.0, 1.0, 1.0])}, "k_r", False),
    ("k_r-not-symmetric", {"k_r": 3 * np.eye(4) + np.triu(np.ones((4, 4)), 1)}, "k_r", False),
    ("k_r-shape", {"k_r": np.eye(3)}, "k_r", False),
    ("lambda_-not-spd", {"controller": "euclidean_smc", "lambda_": -np.eye(4)}, "lambda_", False),
    ("lambda_-shape", {"controller": "euclidean_smc", "lambda_": np.eye(5)}, "lambda_", False),
    ("k_s-not-spd", {"controller": "euclidean_smc", "k_s": np.zeros((4, 4))}, "k_s", False),
    ("k_s-nan", {"controller": "euclidean_smc", "k_s": np.full((4, 4), np.nan)}, "k_s", False),
    ("inertia-indefinite", {"inertia": np.diag([1.0, -1.0, 2.0])}, "inertia", False),
    ("inertia-shape", {"inertia": np.eye(4)}, "inertia", False),
    ("inertia_model-asym", {"inertia_model": np.triu(PAPER_M)}, "inertia_model", False),
    ("inertia_scale-zero", {"inertia_scale": 0.0}, "inertia_scale", False),
    ("inertia_scale-negative", {"inertia_scale": -1.3}, "inertia_scale", False),
    ("inertia_scale-nan", {"inertia_scale": float("nan")}, "inertia_scale", False),
    ("q0-zero", {"q0": np.zeros(4)}, "q0", False),
    ("q0-nan", {"q0": [np.nan, 0.0, 0.0, 1.0]}, "q0", False),
    ("q0-shape", {"q0": np.ones(3)}, "q0", False),
    ("omega0-shape", {"omega0": np.ones(4)}, "omega0", False),
    ("omega0-inf", {"omega0": [0.0, np.inf, 0.0]}, "omega0", False),
    ("q_d0-zero", {"q_d0": np.zeros(4)}, "q_d0", False),
    ("omega_d-nan", {"omega_d": [0.0, 0.0, np.nan]}, "omega_d", False),
    ("omega_d-shape", {"omega_d": [0.1]}, "omega_d", False),
    ("omega_d_amplitude-shape", {"omega_d_amplitude": [0.1, 0.2]}, "omega_d_amplitude", False),
    (
        "omega_d_frequency-nan",
        {"omega_d_amplitude": [0.1, 0.0, 0.0], "omega_d_frequency": float("nan")},
        "omega_d_frequency",
        False,
    ),
    ("sign_mode-unknown", {"sign_mode": "auto"}, "sign_mode", False),
    ("hysteresis-zero", {"sign_mode": "hysteresis", "hysteresis": 0.0}, "hysteresis", False),
    ("hysteresis-one", {"sign_mode": "hysteresis", "hysteresis": 1.0}, "hysteresis", False),
    ("hysteresis-nan", {"sign_mode": "hysteresis", "hysteresis": np.nan}, "hysteresis", False),
    ("tau_max-zero", {"tau_max": 0.0}, "tau_max", False),
    ("tau_max-negative", {"tau_max": -1.0}, "tau_max", False),
    ("tau_max-nan", {"tau_max": float("nan")}, "tau_max", False),
    ("disturbance-shape", {"disturbance": [0.1, 0.2]}, "disturbance", False),
    ("disturbance-nan", {"disturbance": [0.1, np.nan, 0.0]}, "disturbance", False),
    ("plant-unknown", {"plant": "newton"}, "plant", False),
]


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(
    ("kwargs", "name", "allow_type"),
    [pytest.param(kw, name, t, id=i) for i, kw, name, t in SIM_BADS],
)
def test_bad_simulate_parameter_raises_value_error_naming_it(kwargs, name, allow_type):
    kwargs = {"controller": "gsmc", "scenario": "noisy", "t_final": 0.5, **kwargs}
    expect_error(lambda: simulate(**kwargs), name, allow_type_error=allow_type)


def test_a_run_too_long_for_memory_is_refused_before_it_starts():
    """t_final = 1e6 s at dt = 1 µs is 1e12 samples (~240 TB of record): refused by name,
    at once, rather than allocating or running for days."""
    expect_error(lambda: simulate("gsmc", t_final=1e6, dt=1e-6), "record_every")


def test_huge_record_every_records_only_the_start():
    """Any integer k ≥ 1 is a valid record_every (only sample 0 is recorded when k > N); a
    value beyond the core's integer type must not surface as OverflowError."""
    try:
        r = simulate("gsmc", t_final=0.01, record_every=2**63)
    except ValueError as exc:
        assert str(exc).startswith("record_every:"), exc
    else:
        assert len(r.t) == 1
    r = simulate("gsmc", t_final=0.01, record_every=10**6)
    assert len(r.t) == 1
