"""The closed loop itself: the "hardware in the loop" contract (a Python loop of
``RigidBody.step`` and a controller's ``torque`` reproduces simulate bit for bit), the two
plant forms, time-varying references, Remark 1 (corrected), and non-finite runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import K_R_FULL, Q0_NEGATIVE, SINE, python_loop, q_e_of
from strategies import EPS, IDENTITY_Q, PAPER_M, assert_close

import geosmc
from geosmc import GSMC, TABLE1, EuclideanSMC, SimulationError, lie, simulate
from geosmc.metrics import PAPER_CONTROLLERS as CONTROLLERS

# ----------------------------------------------------------------------------- hardware in the loop


def constant_reference(r):
    """The reference of a run with constant ω_d, read off its record (q_d is advanced by
    increments in the core; reading it back keeps the comparison bitwise)."""
    return lambda k: (r.q_d[k], r.omega_d[k], None)


#: (controller, overrides of the plant and scenario): the object is used as built.
HIL_CASES = {
    "table1-gsmc": (lambda: GSMC(PAPER_M), {}),
    "table1-baseline": (lambda: EuclideanSMC(PAPER_M), {}),
    "gains": (lambda: GSMC(PAPER_M, lam=0.5, k_r=K_R_FULL, m0=4.0), {}),
    "baseline-gains": (lambda: EuclideanSMC(PAPER_M, lam=0.3 * K_R_FULL, k_s=K_R_FULL, m0=9.0), {}),
    "model-1.3M": (lambda: GSMC(1.3 * PAPER_M), {}),
    "explicit-model": (lambda: EuclideanSMC(PAPER_M + np.diag([0.5, -0.3, 0.2])), {}),
    "limit-and-disturbance": (
        lambda: GSMC(PAPER_M),
        {"tau_max": 0.2, "disturbance": [0.05, -0.02, 0.01]},
    ),
    "hysteresis-from-q0e<0": (lambda: GSMC(PAPER_M, sign_mode="hysteresis"), {"q0": Q0_NEGATIVE}),
    "memoryless-from-q0e<0": (lambda: GSMC(PAPER_M, sign_mode="memoryless"), {"q0": Q0_NEGATIVE}),
    "other-start": (
        lambda: EuclideanSMC(PAPER_M),
        {
            "q0": lie.qexp([1.0, -0.5, 2.0]),
            "omega0": [0.3, -0.2, 0.1],
            "q_d0": lie.qexp([0.1, 0.2, 0.3]),
            "omega_d": [0.2, -0.1, 0.05],
        },
    ),
}


def assert_bitwise(r, py) -> None:
    """The Python loop and simulate computed the same numbers in the same order."""
    np.testing.assert_array_equal(r.t, py["t"])
    for name in ("q", "omega", "q_d", "tau", "s", "energy"):
        np.testing.assert_array_equal(getattr(r, name), py[name], err_msg=name)


@pytest.mark.parametrize("case", list(HIL_CASES))
def test_python_loop_of_step_and_torque_reproduces_simulate_bit_for_bit(case):
    make, overrides = HIL_CASES[case]
    n, dt = 2000, 1e-3
    r = simulate(make(), "ideal", t_final=n * dt, dt=dt, **overrides)
    p = {**TABLE1, **overrides}
    py = python_loop(
        make(),
        PAPER_M,
        n,
        dt,
        p["q0"],
        p["omega0"],
        constant_reference(r),
        tau_max=p["tau_max"],
        disturbance=p["disturbance"],
    )
    assert_bitwise(r, py)
    if "tau_max" in overrides:
        assert np.abs(py["tau"]).max() == overrides["tau_max"]  # it saturated


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_python_loop_reproduces_simulate_with_a_time_varying_reference(controller):
    """The same contract with a sinusoidal ω_d: the loop is fed simulate's own q_d and ω_d,
    and ω̇_d = a (cos(f t) f) computed as the core does (C's cos, the core's order of
    products), so it also shows that the controllers receive ω̇_d."""
    n, dt = 2000, 1e-3
    a, f = SINE["omega_d_amplitude"], SINE["omega_d_frequency"]
    r = simulate(controller, "ideal", t_final=n * dt, dt=dt, **SINE)

    def reference(k, r=r):
        return r.q_d[k], r.omega_d[k], a * (math.cos(f * (k * dt)) * f)

    make = geosmc.REGISTRY[controller]
    py = python_loop(make(PAPER_M), PAPER_M, n, dt, TABLE1["q0"], TABLE1["omega0"], reference)
    assert_bitwise(r, py)
    # Without ω̇_d the torques differ by M̂ Rᵀ(q_e) ω̇_d ~ 0.2 N m: the test can tell.
    py0 = python_loop(
        make(PAPER_M),
        PAPER_M,
        10,
        dt,
        TABLE1["q0"],
        TABLE1["omega0"],
        lambda k: reference(k)[:2] + (None,),
    )
    assert np.abs(py0["tau"][:11] - r.tau[:11]).max() > 1e-2


# ----------------------------------------------------------------------------- plants, references


@pytest.mark.parametrize("controller", CONTROLLERS)
def test_lagrange_plant_equals_euler_plant(controller):
    """Both plants integrate the same ODE (docs/conventions.md: the Lagrangian q̈ is Euler's q̈
    exactly) with RK4 at dt = 1 ms, in two coordinates; they differ by the RK4 truncation,
    O(dt⁴) per unit time (≲ 1e-11 over 20 s), well below 1e-9."""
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


# ----------------------------------------------------------------------------- Remark 1


def test_remark1_memoryless_converges_to_minus_identity_and_none_to_plus():
    """From q0,e = −0.9, the law on h·q_e with h = sign(q0,e) (Remark 1 corrected) takes the
    short way to −1̄; the paper's law goes the long way round to +1̄."""
    memo = simulate(GSMC(PAPER_M, sign_mode="memoryless"), q0=Q0_NEGATIVE)
    hyst = simulate(GSMC(PAPER_M, sign_mode="hysteresis"), q0=Q0_NEGATIVE)
    none = simulate(GSMC(PAPER_M), q0=Q0_NEGATIVE)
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
    memo = simulate(GSMC(PAPER_M, sign_mode="memoryless"), q0=Q0_NEGATIVE)
    none = simulate(GSMC(PAPER_M), q0=-Q0_NEGATIVE)
    np.testing.assert_array_equal(memo.tau, none.tau)
    np.testing.assert_array_equal(memo.omega, none.omega)
    np.testing.assert_array_equal(memo.q, -none.q)
    np.testing.assert_array_equal(memo.s, none.s)


# ----------------------------------------------------------------------------- blow-up


@pytest.mark.parametrize(
    ("controller", "dt"),
    [
        (lambda: GSMC(PAPER_M, k_r=1e12), 1e-2),
        (lambda: GSMC(PAPER_M, lam=1e6), 1e-2),
        (lambda: EuclideanSMC(PAPER_M, k_s=1e12), 1e-2),
    ],
)
def test_non_finite_state_raises_simulation_error(controller, dt):
    """Absurd gains with a coarse dt make the explicit loop diverge to infinity within a few
    steps; simulate must say so (with the step and time), not return NaN."""
    overrides = {"dt": dt}
    with pytest.raises(SimulationError) as info:
        simulate(controller(), t_final=10.0, dt=dt)
    exc = info.value
    assert isinstance(exc, RuntimeError)
    assert exc.__class__ is geosmc._core.SimulationError
    message, step, t = exc.args
    assert isinstance(message, str) and "non-finite" in message
    assert isinstance(step, int) and step >= 1
    assert t == pytest.approx(step * overrides["dt"], rel=1e-12)
    assert str(step) in message
