"""The controllers geosmc.GSMC (eq:s1, eq:CtrlS1, eq:Tff) and geosmc.EuclideanSMC (eq:s0, the
Slotine–Li reconstruction of docs/decisions.md): their torque against the formulas recomputed
in numpy, the sign modes of Remark 1 (corrected, docs/decisions.md), and the validation of
every argument.

The numpy references below are assembled from the primitives of geosmc.lie and
geosmc.dynamics (J, R, tracking_error, inertia_matrix, coriolis_matrix), which
test_lie.py and test_dynamics.py check against the paper on their own; here they only
assemble eq:CtrlS1 / the baseline, so a wrong term, sign or factor of the controller shows.

Tolerances are absolute, in units of EPS times a bound on the size of the terms summed
(see :func:`torque_scale`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from helpers import (
    AXIS,
    bad_gain3,
    bad_gain4,
    bad_hysteresis,
    bad_inertia,
    bad_m0,
    bad_pos,
    bad_sign_mode,
    bad_vec,
    expect_error,
    q_e_of,
    with_q0e,
)
from hypothesis import assume, given
from strategies import (
    EPS,
    IDENTITY_Q,
    PAPER_M,
    assert_close,
    floats,
    inertias,
    lambdas,
    spd_gains4,
    unit_quaternions,
    unit_vectors3,
    vectors3,
)

import geosmc
from geosmc import (
    GSMC,
    EuclideanSMC,
    GeometricSO3,
    HybridQuaternion,
    MRPFeedback,
    QuaternionPD,
    lie,
)
from geosmc import dynamics as dy

# ----------------------------------------------------------------------------- numpy references


def gsmc_reference(
    q: np.ndarray,
    omega: np.ndarray,
    q_d: np.ndarray,
    omega_d: np.ndarray,
    omega_d_dot: np.ndarray,
    m_hat: np.ndarray,
    m0: float,
    lam: float,
    k_r: np.ndarray,
    h: float = 1.0,
) -> tuple[np.ndarray, np.ndarray]:
    """eq:s1, eq:CtrlS1 and eq:Tff solved for τ, applied to h·q_e (Remark 1, corrected in
    docs/decisions.md): returns (τ, s)."""
    e = dy.tracking_error(q, omega, q_d, omega_d, m_hat)
    q_e, qdot_e = h * e.q_e, h * e.qdot_e  # ω_e, Rᵀ(q_e) and so w_r do not change sign
    s = qdot_e + lam * (q_e[0] * q_e - IDENTITY_Q)
    d = dy.inertia_matrix(q_e, m_hat, m0)
    c = dy.coriolis_matrix(q_e, qdot_e, m_hat, m0, h=e.w_r)  # eq:Cveps with eq:w
    tau_bar_c = (
        -lam * (d @ (q_e[0] * qdot_e + qdot_e[0] * q_e) + c @ (q_e[0] * q_e - IDENTITY_Q)) - k_r @ s
    )
    tau_c = 2.0 * lie.J(q_e).T @ tau_bar_c
    rt = lie.rotation(q_e).T
    v = rt @ omega_d
    tau = tau_c - np.cross(m_hat @ v, v) + m_hat @ (rt @ omega_d_dot)
    return tau, s


def baseline_reference(
    q: np.ndarray,
    omega: np.ndarray,
    q_d: np.ndarray,
    omega_d: np.ndarray,
    omega_d_dot: np.ndarray,
    m_hat: np.ndarray,
    m0: float,
    lam: np.ndarray,
    k_s: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The baseline of docs/decisions.md: returns (τ, s0)."""
    qdot = 0.5 * lie.J(q) @ omega
    qdot_d = 0.5 * lie.J(q_d) @ omega_d
    qddot_d = 0.5 * lie.J(qdot_d) @ omega_d + 0.5 * lie.J(q_d) @ omega_d_dot
    qdot_r = qdot_d - lam @ (q - q_d)
    qddot_r = qddot_d - lam @ (qdot - qdot_d)
    s0 = qdot - qdot_r
    d = dy.inertia_matrix(q, m_hat, m0)
    c = dy.coriolis_matrix(q, qdot, m_hat, m0, h=m_hat @ omega)  # eq:Cqqp, h = M̂ ω
    tau_bar = d @ qddot_r + c @ qdot_r - k_s @ s0
    return 2.0 * lie.J(q).T @ tau_bar, s0


def torque_scale(m_hat, gain, lam, omega, omega_d, omega_d_dot) -> float:
    """A bound (up to a small constant) on every term summed in either torque: products of
    at most λmax(M̂) or ‖K‖, (1 + λ) twice, and the rates (1 + ‖ω‖ + ‖ω_d‖) twice, plus the
    feed-forward λmax(M̂)‖ω̇_d‖. Each side evaluates O(100) flops of such terms in a different
    order, so the two agree to a few tens of EPS times this (measured: below 0.5 EPS)."""
    rates = 1.0 + np.linalg.norm(omega) + np.linalg.norm(omega_d)
    lmax = float(np.linalg.eigvalsh(m_hat)[-1])
    return (lmax + float(np.linalg.norm(gain, 2))) * (1.0 + lam) ** 2 * rates**2 + lmax * float(
        np.linalg.norm(omega_d_dot)
    )


def _s(c, q, omega, q_d, omega_d):
    """The controller's sliding variable at (q, ω) (its diagnostics' "s")."""
    return c.diagnostics(q, omega, q_d, omega_d)["s"]


Q_D = lie.qexp([0.3, -0.7, 0.2])
OMEGA = np.array([0.2, -0.1, 0.3])
OMEGA_D = np.array([0.0, 0.0, 0.1])


# ----------------------------------------------------------------------------- the GSMC


@pytest.mark.parametrize("mode", ["none", "memoryless"])
@given(
    q=unit_quaternions(),
    omega=vectors3(5.0),
    q_d=unit_quaternions(),
    omega_d=vectors3(2.0),
    omega_d_dot=vectors3(2.0),
    mm=inertias(),
    lam=lambdas(),
    k_r=spd_gains4(),
)
def test_gsmc_torque_is_eq_ctrls1(mode, q, omega, q_d, omega_d, omega_d_dot, mm, lam, k_r):
    m_hat, m0 = mm
    c = GSMC(m_hat, m0=m0, lam=lam, k_r=k_r, sign_mode=mode)
    tau = c.torque(q, omega, q_d, omega_d, omega_d_dot)
    assert isinstance(tau, np.ndarray)
    assert tau.shape == (3,) and tau.dtype == np.float64
    q0e = float(q_e_of(q, q_d)[0])
    assume(abs(q0e) > 1e-9)  # the sign choice at q0,e = 0 is a tie, tested separately
    h = -1.0 if (mode == "memoryless" and q0e < 0.0) else 1.0
    assert c.state["h"] == h
    tau_ref, s_ref = gsmc_reference(q, omega, q_d, omega_d, omega_d_dot, m_hat, m0, lam, k_r, h)
    tol = 64 * EPS * torque_scale(m_hat, k_r, lam, omega, omega_d, omega_d_dot)
    assert_close(tau, tau_ref, tol, "eq:CtrlS1 + eq:Tff")
    # s: ‖q̇_e‖ ≤ ½‖ω_e‖ plus λ·2; a handful of flops each.
    s_tol = 16 * EPS * (1.0 + lam + np.linalg.norm(omega) + np.linalg.norm(omega_d))
    assert_close(_s(c, q, omega, q_d, omega_d), s_ref, s_tol, "eq:s1")


@given(
    q=unit_quaternions(),
    omega=vectors3(5.0),
    q_d=unit_quaternions(),
    omega_d=vectors3(2.0),
    mm=inertias(),
    lam=lambdas(),
)
def test_gsmc_default_omega_d_dot_is_zero_and_default_k_r_is_3_identity(
    q, omega, q_d, omega_d, mm, lam
):
    m_hat, m0 = mm
    a = GSMC(m_hat, m0=m0, lam=lam).torque(q, omega, q_d, omega_d)
    b = GSMC(m_hat, m0=m0, lam=lam, k_r=3.0 * np.eye(4)).torque(q, omega, q_d, omega_d, np.zeros(3))
    np.testing.assert_array_equal(a, b)
    c = GSMC(m_hat, m0=m0, lam=lam).torque(q, omega, q_d, omega_d, None)
    np.testing.assert_array_equal(a, c)


@given(
    q=unit_quaternions(),
    omega=vectors3(5.0),
    q_d=unit_quaternions(),
    omega_d=vectors3(2.0),
    omega_d_dot=vectors3(2.0),
    mm=inertias(),
    t=floats(0.0, 1.0),
)
def test_torque_does_not_depend_on_m0(q, omega, q_d, omega_d, omega_d_dot, mm, t):
    """m0 enters D and C only through m0 q qᵀ, and the torque is τ = 2 Jᵀ(q) τ̄ with
    Jᵀ(q) q = 0 (App. A, property 2 of J): m0 q qᵀ x is annihilated, for both controllers
    (q = q_e for the GSMC). Round-off: Jᵀ(q) q ~ EPS, times m0 and the terms: the torque
    bound."""
    m_hat, _ = mm
    lo, _, hi = np.linalg.eigvalsh(m_hat)
    m0_a, m0_b = float(lo), float(lo + t * (hi - lo))
    args = (q, omega, q_d, omega_d, omega_d_dot)
    tol = 64 * EPS * torque_scale(m_hat, 3.0 * np.eye(4), 0.1, omega, omega_d, omega_d_dot)
    for cls in (GSMC, EuclideanSMC):
        a = cls(m_hat, m0=m0_a).torque(*args)
        b = cls(m_hat, m0=m0_b).torque(*args)
        assert_close(a, b, tol, f"{cls.__name__}: m0")


@given(q_d=unit_quaternions(), omega_d=vectors3(2.0), omega_d_dot=vectors3(2.0), mm=inertias())
def test_gsmc_on_the_reference_s_is_zero_and_torque_is_the_feed_forward(
    q_d, omega_d, omega_d_dot, mm
):
    """At q = q_d, ω = ω_d: q_e = 1̄, ω_e = 0, so s = 0 (eq:s1) and τ̄_c = 0; the torque is
    the one Euler's equation (eq:DynB) needs to follow ω̇ = ω̇_d: M ω̇_d − (M ω_d) × ω_d."""
    m_hat, m0 = mm
    for mode in ("none", "memoryless", "hysteresis"):
        c = GSMC(m_hat, m0=m0, sign_mode=mode)
        tau = c.torque(q_d, omega_d, q_d, omega_d, omega_d_dot)
        # q_e = Qᵀ(q_d) q_d = 1̄ up to ~4 EPS, so ω_e ~ 8 EPS ‖ω_d‖ and s ~ EPS (‖ω_d‖ + λ).
        s = _s(c, q_d, omega_d, q_d, omega_d)
        assert_close(s, np.zeros(4), 16 * EPS * (1.0 + np.linalg.norm(omega_d)), "s = 0")
        expected = m_hat @ omega_d_dot - np.cross(m_hat @ omega_d, omega_d)
        tol = 64 * EPS * torque_scale(m_hat, 3.0 * np.eye(4), 0.1, omega_d, omega_d, omega_d_dot)
        assert_close(tau, expected, tol, f"{mode}: feed-forward at q = q_d")
        assert c.state["h"] == 1.0


@given(
    q=unit_quaternions(),
    omega=vectors3(5.0),
    q_d=unit_quaternions(),
    omega_d=vectors3(2.0),
    omega_d_dot=vectors3(2.0),
    mm=inertias(),
    lam=lambdas(),
    k_r=spd_gains4(),
)
def test_memoryless_torque_is_the_same_for_q_and_minus_q(
    q, omega, q_d, omega_d, omega_d_dot, mm, lam, k_r
):
    """±q are the same attitude. With h = sign(q0,e) both select the nearer of ±1̄, and the
    law sees the same h·q_e: negation is exact in IEEE arithmetic (q_e is linear in q, R and
    so ω_e are quadratic), so the torques are bitwise equal. The paper's law (sign_mode
    "none") on −q is the memoryless law on q whenever q0,e(q) < 0."""
    m_hat, m0 = mm
    q0e = float(q_e_of(q, q_d)[0])
    assume(q0e != 0.0)
    args = (omega, q_d, omega_d, omega_d_dot)
    kw: dict[str, Any] = {"m0": m0, "lam": lam, "k_r": k_r}
    a = GSMC(m_hat, sign_mode="memoryless", **kw)
    b = GSMC(m_hat, sign_mode="memoryless", **kw)
    tau_q, tau_minus_q = a.torque(q, *args), b.torque(-q, *args)
    assert a.state["h"] == -b.state["h"]
    np.testing.assert_array_equal(tau_q, tau_minus_q)
    nearer = q if q0e > 0.0 else -q
    np.testing.assert_array_equal(tau_q, GSMC(m_hat, **kw).torque(nearer, *args))


def test_paper_law_is_not_sign_invariant():
    """The paper's law targets +1̄ only: at q and −q it commands different torques (the
    unwinding that Remark 1 addresses)."""
    q = with_q0e(Q_D, -0.9, AXIS)
    c = GSMC(PAPER_M)
    a, b = c.torque(q, OMEGA, Q_D, OMEGA_D), c.torque(-q, OMEGA, Q_D, OMEGA_D)
    assert np.linalg.norm(a - b) > 0.1 * np.linalg.norm(a)


def test_memoryless_tie_at_q0e_zero_selects_plus_one():
    """h = sign(q0,e) with +1 at q0,e = 0 (documented): q_e = [0, 1, 0, 0] exactly."""
    c = GSMC(PAPER_M, sign_mode="memoryless")
    c.torque([0.0, 1.0, 0.0, 0.0], OMEGA, IDENTITY_Q, OMEGA_D)
    assert c.state["h"] == 1.0
    c.torque([-1e-3, 1.0, 0.0, 0.0], OMEGA, IDENTITY_Q, OMEGA_D)
    assert c.state["h"] == -1.0


def test_memoryless_with_h_minus_one_is_tangent_and_mirrors_the_law():
    """Remark 1 corrected (docs/decisions.md): with h = −1 the law is applied to −q_e (and −q̇_e), so
    s = −q̇_e + λ(q0,e q_e − 1̄), tangent to S³ at q_e. The printed form q̇_e + λ(q0,e q_e + 1̄) is not
    (q_eᵀ(q0,e q_e + 1̄) = 2 q0,e), and the package does not compute it."""
    lam = 0.7
    c = GSMC(PAPER_M, lam=lam, sign_mode="memoryless")
    for q0e in (-0.9, -0.5, -0.05):
        q = with_q0e(Q_D, q0e, AXIS)
        c.torque(q, OMEGA, Q_D, OMEGA_D)
        assert c.state["h"] == -1.0
        s = _s(c, q, OMEGA, Q_D, OMEGA_D)
        e = dy.tracking_error(q, OMEGA, Q_D, OMEGA_D, PAPER_M)
        # q_eᵀ q̇_e = 0 and λ(q0 ‖q_e‖² − q0) = 0 up to a few EPS times the terms (≤ 1 + λ).
        assert abs(float(e.q_e @ s)) < 16 * EPS * (1.0 + lam)
        mirrored = -e.qdot_e + lam * (e.q_e[0] * e.q_e - IDENTITY_Q)
        assert_close(s, mirrored, 16 * EPS * (1.0 + lam), "law on −q_e")
        printed = e.qdot_e + lam * (e.q_e[0] * e.q_e + IDENTITY_Q)
        assert abs(float(e.q_e @ printed) - 2 * lam * e.q_e[0]) < 16 * EPS
        assert abs(float(e.q_e @ printed)) > 0.05 * lam


def test_hysteresis_switches_only_beyond_delta():
    """h flips only when h·q0,e < −δ (Mayhew et al.); the walk crosses each threshold from
    both sides, staying ≥ 0.01 away from it (q_e is exact to ~1e-16). Each torque equals the
    law applied to h·q_e with the h reported."""
    delta = 0.3
    c = GSMC(PAPER_M, sign_mode="hysteresis", hysteresis=delta)
    walk = [
        (0.9, 1.0),
        (-0.2, 1.0),  # h q0 = −0.2 > −δ: keep
        (-0.29, 1.0),
        (-0.31, -1.0),  # < −δ: flip
        (-0.9, -1.0),
        (0.2, -1.0),  # h q0 = −0.2: keep
        (0.29, -1.0),
        (0.31, 1.0),  # flip back
        (-0.29, 1.0),
        (0.0, 1.0),
        (-0.95, -1.0),
    ]
    for q0e, h in walk:
        q = with_q0e(Q_D, q0e, AXIS)
        tau = c.torque(q, OMEGA, Q_D, OMEGA_D)
        assert c.state["h"] == h, f"q0,e = {q0e}: h = {c.state['h']}, expected {h}"
        tau_ref, _ = gsmc_reference(
            q, OMEGA, Q_D, OMEGA_D, np.zeros(3), PAPER_M, 6.0, 0.1, 3.0 * np.eye(4), h
        )
        assert_close(
            tau, tau_ref, 64 * EPS * torque_scale(PAPER_M, 3 * np.eye(4), 0.1, OMEGA, OMEGA_D, 0)
        )
    c.reset()
    assert c.state["h"] == 1.0


def test_hysteresis_default_delta_is_0_1():
    c = GSMC(PAPER_M, sign_mode="hysteresis")
    c.torque(with_q0e(Q_D, -0.09, AXIS), OMEGA, Q_D, OMEGA_D)
    assert c.state["h"] == 1.0
    c.torque(with_q0e(Q_D, -0.11, AXIS), OMEGA, Q_D, OMEGA_D)
    assert c.state["h"] == -1.0


def test_sign_modes_walk():
    """Memoryless follows sign(q0,e) at every sample; "none" is always +1; sliding_variable
    reads h without updating it; reset() returns to +1."""
    none = GSMC(PAPER_M)
    memo = GSMC(PAPER_M, sign_mode="memoryless")
    for q0e in (0.5, -0.05, -0.9, 0.05, 0.9, -0.2):
        q = with_q0e(Q_D, q0e, AXIS)
        none.torque(q, OMEGA, Q_D, OMEGA_D)
        memo.torque(q, OMEGA, Q_D, OMEGA_D)
        assert none.state["h"] == 1.0
        assert memo.state["h"] == np.sign(q0e)
    assert memo.state["h"] == -1.0
    memo.reset()
    assert memo.state["h"] == 1.0
    hyst = GSMC(PAPER_M, sign_mode="hysteresis")
    q_far = with_q0e(Q_D, -0.9, AXIS)
    s_plus = _s(hyst, q_far, OMEGA, Q_D, OMEGA_D)
    assert hyst.state["h"] == 1.0  # diagnostics does not switch
    hyst.torque(q_far, OMEGA, Q_D, OMEGA_D)
    assert hyst.state["h"] == -1.0
    s_minus = _s(hyst, q_far, OMEGA, Q_D, OMEGA_D)
    # The two s are the law on +q_e and on −q_e: q̇_e flips, the λ-term is even in q_e.
    e = dy.tracking_error(q_far, OMEGA, Q_D, OMEGA_D, PAPER_M)
    assert_close(s_plus - s_minus, 2 * e.qdot_e, 16 * EPS, "s(+q_e) − s(−q_e) = 2 q̇_e")
    hyst.reset()
    assert hyst.state["h"] == 1.0


def test_a_refused_call_does_not_switch_h():
    c = GSMC(PAPER_M, sign_mode="memoryless")
    q = with_q0e(Q_D, -0.9, AXIS)
    expect_error(lambda: c.torque(q, [np.nan, 0, 0], Q_D, OMEGA_D), "omega")
    assert c.state["h"] == 1.0


def test_non_diagonal_k_r_and_round_off_asymmetry_are_accepted():
    k_r = np.array(
        [[3.0, 0.5, 0.0, 0.2], [0.5, 2.5, 0.3, 0.0], [0.0, 0.3, 3.5, 0.4], [0.2, 0.0, 0.4, 2.8]]
    )
    assert np.linalg.eigvalsh(k_r)[0] > 0
    q = with_q0e(Q_D, 0.3, AXIS)
    tau = GSMC(PAPER_M, k_r=k_r).torque(q, OMEGA, Q_D, OMEGA_D)
    tau_ref, _ = gsmc_reference(q, OMEGA, Q_D, OMEGA_D, np.zeros(3), PAPER_M, 6.0, 0.1, k_r)
    tol = 64 * EPS * torque_scale(PAPER_M, k_r, 0.1, OMEGA, OMEGA_D, np.zeros(3))
    assert_close(tau, tau_ref, tol)
    assert np.linalg.norm(tau - GSMC(PAPER_M).torque(q, OMEGA, Q_D, OMEGA_D)) > 1e-3
    # An asymmetry of 1e-12 · max|K| is round-off (the package allows √EPS · max|K|).
    k_asym = k_r.copy()
    k_asym[0, 1] += 1e-12 * 3.5
    tau_asym = GSMC(PAPER_M, k_r=k_asym).torque(q, OMEGA, Q_D, OMEGA_D)
    assert_close(tau_asym, tau, 1e-10)


def test_inputs_are_normalized_and_array_likes_accepted():
    q = with_q0e(Q_D, 0.3, AXIS)
    for cls in (GSMC, EuclideanSMC):
        c = cls(PAPER_M)
        a = c.torque(q, OMEGA, Q_D, OMEGA_D)
        # 2q is normalized (a unit q is used as given): the same quaternions to an ulp or two,
        # so the same torque to the round-off bound of the torque.
        tol = 64 * EPS * torque_scale(PAPER_M, 3.0 * np.eye(4), 0.1, OMEGA, OMEGA_D, 0.0)
        assert_close(c.torque(2 * q, OMEGA, 2 * Q_D, OMEGA_D), a, tol, "2q")
        np.testing.assert_array_equal(c.torque(list(q), list(OMEGA), tuple(Q_D), list(OMEGA_D)), a)
        np.testing.assert_array_equal(cls(PAPER_M.tolist()).inertia, PAPER_M)
        assert c.inertia.shape == (3, 3) and c.inertia.dtype == np.float64
        ints = c.torque([1, 0, 0, 0], [0, 0, 1], [1, 0, 0, 0], [0, 0, 1])
        floats_ = c.torque([1.0, 0, 0, 0], [0, 0, 1.0], [1.0, 0, 0, 0], [0, 0, 1.0])
        np.testing.assert_array_equal(ints, floats_)


def test_controller_model_is_m_hat():
    m_hat = 1.3 * PAPER_M
    assert_close(GSMC(m_hat, m0=6.0).inertia, m_hat, 0.0)
    assert_close(EuclideanSMC(m_hat, m0=6.0).inertia, m_hat, 0.0)
    q = with_q0e(Q_D, 0.3, AXIS)
    a = GSMC(m_hat).torque(q, OMEGA, Q_D, OMEGA_D)
    b = GSMC(PAPER_M).torque(q, OMEGA, Q_D, OMEGA_D)
    assert np.linalg.norm(a - b) > 1e-3


# ----------------------------------------------------------------------------- the baseline


@given(
    q=unit_quaternions(),
    omega=vectors3(5.0),
    q_d=unit_quaternions(),
    omega_d=vectors3(2.0),
    omega_d_dot=vectors3(2.0),
    mm=inertias(),
    lam=spd_gains4(lo=0.01, scale=1.0),
    k_s=spd_gains4(),
)
def test_baseline_torque_is_the_notes_reconstruction(
    q, omega, q_d, omega_d, omega_d_dot, mm, lam, k_s
):
    m_hat, m0 = mm
    c = EuclideanSMC(m_hat, m0=m0, lam=lam, k_s=k_s)
    tau = c.torque(q, omega, q_d, omega_d, omega_d_dot)
    assert isinstance(tau, np.ndarray)
    assert tau.shape == (3,) and tau.dtype == np.float64
    tau_ref, s_ref = baseline_reference(q, omega, q_d, omega_d, omega_d_dot, m_hat, m0, lam, k_s)
    lam_norm = float(np.linalg.norm(lam, 2))
    tol = 64 * EPS * torque_scale(m_hat, k_s, lam_norm, omega, omega_d, omega_d_dot)
    assert_close(tau, tau_ref, tol, "baseline τ")
    s_tol = 16 * EPS * (1.0 + lam_norm) * (1.0 + np.linalg.norm(omega) + np.linalg.norm(omega_d))
    assert_close(_s(c, q, omega, q_d, omega_d), s_ref, s_tol, "eq:s0")
    # eq:s0 as printed: s0 = q̇ − q̇_d + Λ(q − q_d).
    s0 = 0.5 * lie.J(q) @ omega - 0.5 * lie.J(q_d) @ omega_d + lam @ (q - q_d)
    assert_close(s_ref, s0, s_tol, "eq:s0 printed")


@given(q_d=unit_quaternions(), omega_d=vectors3(2.0), omega_d_dot=vectors3(2.0), mm=inertias())
def test_baseline_on_the_reference_s0_is_zero_and_torque_is_the_feed_forward(
    q_d, omega_d, omega_d_dot, mm
):
    """At q = q_d, ω = ω_d, s0 = 0 and τ̄ = D q̈_d + C q̇_d, which the Lagrangian model maps
    exactly (docs/conventions.md) to Euler's torque for ω̇ = ω̇_d: M ω̇_d − (M ω_d) × ω_d."""
    m_hat, m0 = mm
    c = EuclideanSMC(m_hat, m0=m0)
    s0 = _s(c, q_d, omega_d, q_d, omega_d)
    np.testing.assert_array_equal(s0, np.zeros(4))  # q̇ − q̇_d and q − q_d are exactly 0
    tau = c.torque(q_d, omega_d, q_d, omega_d, omega_d_dot)
    expected = m_hat @ omega_d_dot - np.cross(m_hat @ omega_d, omega_d)
    # D, C are built from J(q_d) and Q(q_d) of unit size; the identity JᵀJ = I, JᵀQ(q̇)Qᵀ…
    # holds to a few EPS per product: the same bound as the torque comparisons.
    tol = 64 * EPS * torque_scale(m_hat, 3.0 * np.eye(4), 0.1, omega_d, omega_d, omega_d_dot)
    assert_close(tau, expected, tol, "feed-forward")


def test_baseline_reset_is_a_no_op():
    c = EuclideanSMC(PAPER_M)
    q = with_q0e(Q_D, -0.6, AXIS)
    a = c.torque(q, OMEGA, Q_D, OMEGA_D)
    c.reset()
    np.testing.assert_array_equal(c.torque(q, OMEGA, Q_D, OMEGA_D), a)


# ----------------------------------------------------------------------------- validation
# As in test_validation.py: each bad argument from a valid baseline call must raise a
# ValueError whose message starts with "<name>: " (pyo3's TypeError for a scalar of the
# wrong Python type names the argument in __notes__), never a PanicException.


QUAT = with_q0e(Q_D, 0.4, AXIS)
VALID_CTOR = {
    "GSMC": (
        GSMC,
        {
            "inertia": PAPER_M,
            "m0": 6.0,
            "lam": 0.1,
            "k_r": 3.0 * np.eye(4),
            "sign_mode": "hysteresis",
            "hysteresis": 0.1,
        },
    ),
    "EuclideanSMC": (
        EuclideanSMC,
        {"inertia": PAPER_M, "m0": 6.0, "lam": 0.1 * np.eye(4), "k_s": 3.0 * np.eye(4)},
    ),
    "QuaternionPD": (QuaternionPD, {"inertia": PAPER_M, "k_p": 0.6, "k_d": 3.5 * np.eye(3)}),
    "HybridQuaternion": (
        HybridQuaternion,
        {"inertia": PAPER_M, "k_p": 0.6, "k_d": 3.5, "delta": 0.2},
    ),
    "GeometricSO3": (GeometricSO3, {"inertia": PAPER_M, "k_R": 0.3, "k_Omega": 3.5 * np.eye(3)}),
    "MRPFeedback": (
        MRPFeedback,
        {
            "inertia": PAPER_M,
            "K": 1.2,
            "P": 3.5 * np.eye(3),
            "Ki": 0.01,
            "integral_limit": 0.5,
            "gyroscopic": "body",
            "known_torque": [0.01, 0.0, -0.02],
        },
    ),
}


def bad_ki():
    """Ki: 0 is no integral action (Basilisk's meaning), so only negatives and non-numbers."""
    return [b for b in bad_pos() if b[0] not in ("zero", "minus-zero")]


def bad_limit():
    """integral_limit: 0 holds the integral at zero and inf is no limit (Basilisk's)."""
    return [b for b in bad_ki() if b[0] != "inf"]


def bad_gyroscopic():
    return [("unknown", "omega", "value"), ("upper", "Body", "value"), ("int", 1, "type")]


CTOR_BADS = {
    "inertia": bad_inertia,
    "m0": bad_m0,
    "k_r": bad_gain4,
    "k_s": bad_gain4,
    "sign_mode": bad_sign_mode,
    "hysteresis": bad_hysteresis,
    "k_p": bad_pos,
    "k_d": bad_gain3,
    "delta": bad_hysteresis,
    "k_R": bad_pos,
    "k_Omega": bad_gain3,
    "K": bad_pos,
    "P": bad_gain3,
    "Ki": bad_ki,
    "integral_limit": bad_limit,
    "gyroscopic": bad_gyroscopic,
    "known_torque": lambda: bad_vec(np.zeros(3), zero_bad=False),
}
#: The arguments whose None means "the default" (Table 1's, matched, or no integral).
NONE_IS_DEFAULT = {
    "m0",
    "k_r",
    "k_s",
    "k_p",
    "k_d",
    "k_R",
    "k_Omega",
    "K",
    "P",
    "Ki",
    "integral_limit",
    "known_torque",
}
#: λ is a scalar of the GSMC and the matrix Λ of the baseline: one spelling, two rules.
LAM_BADS = {"GSMC": bad_pos, "EuclideanSMC": bad_gain4}


def _ctor_cases():
    cases = []
    for cname, (_, valid) in VALID_CTOR.items():
        for arg in valid:
            bads = LAM_BADS[cname] if arg == "lam" else CTOR_BADS[arg]
            for bid, value, expect in bads():
                # None is the default for these (Table 1's, matched, or no integral action);
                # the GSMC's λ is a plain float, for which None is a wrong type.
                none_ok = arg in NONE_IS_DEFAULT or (cname == "EuclideanSMC" and arg == "lam")
                if value is None and none_ok:
                    continue
                cases.append(pytest.param(cname, arg, value, expect, id=f"{cname}-{arg}-{bid}"))
    return cases


def test_none_means_the_table1_default():
    """m0=None is Table 1's 6 (clamped into [λmin(M̂), λmax(M̂)]); gains None are Table 1's."""
    np.testing.assert_array_equal(GSMC(PAPER_M, m0=None, k_r=None).params["k_r"], 3 * np.eye(4))
    assert GSMC(PAPER_M).params["m0"] == 6.0
    assert GSMC(0.5 * PAPER_M).params["m0"] == pytest.approx(np.linalg.eigvalsh(0.5 * PAPER_M)[-1])
    b = EuclideanSMC(PAPER_M, lam=None, k_s=None).params
    np.testing.assert_array_equal(b["lam"], 0.1 * np.eye(4))
    np.testing.assert_array_equal(b["k_s"], 3 * np.eye(4))


def test_a_scalar_gain_is_a_multiple_of_the_identity():
    q = with_q0e(Q_D, 0.4, AXIS)
    for cls, kw, mat in (
        (GSMC, {"k_r": 2.5}, {"k_r": 2.5 * np.eye(4)}),
        (EuclideanSMC, {"lam": 0.3, "k_s": 4}, {"lam": 0.3 * np.eye(4), "k_s": 4 * np.eye(4)}),
    ):
        a, b = cls(PAPER_M, **kw), cls(PAPER_M, **mat)
        assert a == b
        np.testing.assert_array_equal(
            a.torque(q, OMEGA, Q_D, OMEGA_D), b.torque(q, OMEGA, Q_D, OMEGA_D)
        )
        for np_scalar in (np.float32(2.0), np.int64(2), np.array(2.0)):
            key = next(iter(kw))
            np.testing.assert_array_equal(
                cls(PAPER_M, **{key: np_scalar}).params[key], 2 * np.eye(4)
            )


@pytest.mark.parametrize("cname", list(VALID_CTOR))
def test_valid_constructor_baselines(cname):
    cls, valid = VALID_CTOR[cname]
    c = cls(**valid)
    assert c.torque(QUAT, OMEGA, Q_D, OMEGA_D).shape == (3,)


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(("cname", "arg", "value", "expect"), _ctor_cases())
def test_bad_constructor_argument_raises_value_error_naming_it(cname, arg, value, expect):
    cls, valid = VALID_CTOR[cname]
    kwargs = {**valid, arg: value}
    expect_error(lambda: cls(**kwargs), arg, allow_type_error=expect == "type")


@pytest.mark.parametrize("mode", ["none", "memoryless", "hysteresis"])
def test_every_sign_mode_name_is_accepted(mode):
    assert GSMC(PAPER_M, sign_mode=mode).state == {"h": 1.0}


def test_gsmc_m0_is_checked_against_the_controller_model():
    """lem2's range is that of M̂ (the controller's model): m0 = 3 is outside [λmin, λmax] of
    eq:M but inside that of 0.7 M = [2.52, 6.54]."""
    expect_error(lambda: GSMC(PAPER_M, m0=3.0), "m0")
    GSMC(0.7 * PAPER_M, m0=3.0)
    expect_error(lambda: EuclideanSMC(PAPER_M, m0=3.0), "m0")
    EuclideanSMC(0.7 * PAPER_M, m0=3.0)


CALL_ARGS = {
    "q": ("quat", QUAT),
    "omega": ("vec3", OMEGA),
    "q_d": ("quat", Q_D),
    "omega_d": ("vec3", OMEGA_D),
    "omega_d_dot": ("vec3", np.array([0.01, 0.0, -0.02])),
}


def _call_cases():
    cases = []
    for cname in VALID_CTOR:
        for method in ("torque", "diagnostics"):
            for arg, (kind, value) in CALL_ARGS.items():
                if method == "diagnostics" and arg == "omega_d_dot":
                    continue
                for bid, bad, expect in bad_vec(value, zero_bad=kind == "quat"):
                    if bad is None and arg == "omega_d_dot":
                        continue  # None means ω̇_d = 0
                    cases.append(
                        pytest.param(
                            cname, method, arg, bad, expect, id=f"{cname}.{method}-{arg}-{bid}"
                        )
                    )
    return cases


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(("cname", "method", "arg", "value", "expect"), _call_cases())
def test_bad_call_argument_raises_value_error_naming_it(cname, method, arg, value, expect):
    cls, valid = VALID_CTOR[cname]
    c = cls(**valid)
    kwargs = {k: v for k, (_, v) in CALL_ARGS.items()}
    if method == "diagnostics":
        del kwargs["omega_d_dot"]
    kwargs[arg] = value
    expect_error(lambda: getattr(c, method)(**kwargs), arg, allow_type_error=expect == "type")


@given(q=unit_quaternions(), q_d=unit_quaternions(), axis=unit_vectors3(), t=floats(0.0, 1.0))
def test_torque_is_finite_for_any_valid_input(q, q_d, axis, t):
    """No valid input produces NaN (e.g. at q0,e = 0, the memoryless tie, or q = −q_d)."""
    for q_ in (q, -q_d, with_q0e(q_d, 0.0, axis), with_q0e(q_d, 2 * t - 1, axis)):
        for c in (
            GSMC(PAPER_M, sign_mode="memoryless"),
            GSMC(PAPER_M, sign_mode="hysteresis"),
            EuclideanSMC(PAPER_M),
        ):
            assert np.all(np.isfinite(c.torque(q_, OMEGA, q_d, OMEGA_D)))


def test_exports():
    assert geosmc.GSMC is GSMC and geosmc.EuclideanSMC is EuclideanSMC


def test_errors_name_the_parameter_that_broke_the_rule():
    """Each rule is checked once, in the core, which names the parameter: a huge but finite
    Λ is a valid SPD gain (it was once reported as k_s), an infinite one is Λ's error, and
    every GSMC constructor error names its own argument (they were all once "k_r")."""
    EuclideanSMC(PAPER_M, lam=1e308 * np.eye(4))  # symmetric positive definite
    with pytest.raises(ValueError, match="^lam: must be finite"):
        EuclideanSMC(PAPER_M, lam=np.diag([np.inf, 1.0, 1.0, 1.0]))
    for kwargs, name in (
        ({"lam": -1.0}, "lam"),
        ({"hysteresis": 2.0}, "hysteresis"),
        ({"sign_mode": "sometimes"}, "sign_mode"),
        ({"k_r": -np.eye(4)}, "k_r"),
        ({"m0": 100.0}, "m0"),
    ):
        with pytest.raises(ValueError, match=f"^{name}: "):
            GSMC(PAPER_M, **kwargs)
    lem2 = r"^m0: must lie in \[lambda_min\(M\), lambda_max\(M\)\] = \[3\.599720, 9\.355045\]"
    with pytest.raises(ValueError, match=lem2):
        GSMC(PAPER_M, m0=1.0)


def test_integral_limit_needs_integral_action():
    with pytest.raises(ValueError, match="^integral_limit: applies only with integral action"):
        MRPFeedback(PAPER_M, integral_limit=0.5)
    assert "Ki" not in MRPFeedback(PAPER_M).params
    assert MRPFeedback(PAPER_M, Ki=0.01).params["Ki"] == 0.01


def test_the_matched_defaults_are_documented_ones():
    rate = 3.0 * np.eye(3) + 0.1 * PAPER_M
    for cls, attitude, value, rate_name in (
        (QuaternionPD, "k_p", 0.6, "k_d"),
        (HybridQuaternion, "k_p", 0.6, "k_d"),
        (GeometricSO3, "k_R", 0.3, "k_Omega"),
        (MRPFeedback, "K", 1.2, "P"),
    ):
        p = cls(PAPER_M).params
        assert p[attitude] == value, (cls, p[attitude])
        np.testing.assert_allclose(p[rate_name], rate, rtol=0, atol=1e-15)
    # The rate gain follows the model the law is built with (M̂), and with_inertia keeps it.
    np.testing.assert_allclose(
        QuaternionPD(2 * PAPER_M).params["k_d"], 3 * np.eye(3) + 0.2 * PAPER_M, atol=1e-15
    )
    kept = QuaternionPD(PAPER_M).with_inertia(2 * PAPER_M).params["k_d"]
    np.testing.assert_array_equal(kept, QuaternionPD(PAPER_M).params["k_d"])
