"""Property tests of geosmc.dynamics and geosmc.RigidBody: the Lagrangian model (eq:EL-model,
eq:Dq, eq:Cqqp, eq:bTau, lem2), Euler's equations (eq:KinQ, eq:DynB), the intrinsic tracking
error and its Lagrangian model (eq:gErr … eq:Tff), and the RK4 plant.

Tolerances are absolute, in units of EPS = 2.2e-16 times the size of the quantities
compared (λmax(M) for the inertia, ‖q̇‖ and ‖ω‖ for the rates), and times the condition
number κ = λmax/λmin ≤ 40 of the random inertias where a linear system is solved.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from strategies import (
    EPS,
    PAPER_M,
    assert_close,
    hat,
    inertias,
    j_ref,
    quaternions_and_tangents,
    rotation_ref,
    unit_quaternions,
    vectors3,
    vectors4,
)

import geosmc
from geosmc import dynamics as dy
from geosmc.lie import Q, qinv, qmul, rotation, tangent_inv, tangent_mul


def eig_range(m: np.ndarray) -> tuple[float, float]:
    lo, _, hi = np.linalg.eigvalsh(m)
    return float(lo), float(hi)


# ----------------------------------------------------------------------------- lem2


@given(unit_quaternions(), inertias())
def test_lem2_inertia_matrix_bounds(q, mm):
    m, m0 = mm
    d = dy.inertia_matrix(q, m, m0)
    assert d.shape == (4, 4) and d.dtype == np.float64
    lmin, lmax = eig_range(m)
    # D is a sum of products of unit-size J(q) with M: entries of size λmax, round-off of a
    # few tens of EPS · λmax; eigvalsh adds ~4 EPS · λmax.
    tol = 64 * EPS * lmax
    assert_close(d, d.T, tol, "D symmetric")
    assert_close(d, j_ref(q) @ m @ j_ref(q).T + m0 * np.outer(q, q), tol, "eq:Dq")
    ev = np.linalg.eigvalsh(d)
    assert ev[0] >= lmin - tol
    assert ev[-1] <= lmax + tol
    # D(q) = Q(q) diag(m0, M) Qᵀ(q), so its spectrum is exactly {m0} ∪ spec(M).
    assert_close(ev, np.sort(np.concatenate([[m0], np.linalg.eigvalsh(m)])), tol, "spectrum")


def d_dot(q: np.ndarray, qd: np.ndarray, m: np.ndarray, m0: float) -> np.ndarray:
    """Ḋ of eq:Dq along (q, q̇), exactly, by the linearity of J."""
    return (
        j_ref(qd) @ m @ j_ref(q).T
        + j_ref(q) @ m @ j_ref(qd).T
        + m0 * (np.outer(qd, q) + np.outer(q, qd))
    )


@given(quaternions_and_tangents(scale=2.0), inertias())
def test_lem2_d_dot_minus_2c_is_skew(g, mm):
    q, qd = g
    m, m0 = mm
    c = dy.coriolis_matrix(q, qd, m, m0)
    assert c.shape == (4, 4) and c.dtype == np.float64
    n = d_dot(q, qd, m, m0) - 2.0 * c
    # Entries of size λmax ‖q̇‖ (C has the product D Q(q̇) Qᵀ(q) of three factors), each
    # a sum of ~16 products: 256 EPS · λmax · (1 + ‖q̇‖) bounds the round-off.
    tol = 256 * EPS * eig_range(m)[1] * (1.0 + np.linalg.norm(qd))
    assert_close(n + n.T, np.zeros((4, 4)), tol, "Ḋ − 2C skew")


@given(quaternions_and_tangents(scale=2.0), inertias(), vectors3())
def test_coriolis_matrix_matches_eq_cqqp(g, mm, h):
    q, qd = g
    m, m0 = mm
    d = j_ref(q) @ m @ j_ref(q).T + m0 * np.outer(q, q)
    tol = 256 * EPS * eig_range(m)[1] * (1.0 + np.linalg.norm(qd)) * (1.0 + np.linalg.norm(h))
    expected = -j_ref(q) @ hat(h) @ j_ref(q).T - d @ Q(qd) @ Q(q).T
    assert_close(dy.coriolis_matrix(q, qd, m, m0, h=h), expected, tol, "explicit h")
    # The default h is the plant's M ω with ω = 2 Jᵀ(q) q̇.
    h_plant = m @ (2.0 * j_ref(q).T @ qd)
    assert_close(
        dy.coriolis_matrix(q, qd, m, m0),
        dy.coriolis_matrix(q, qd, m, m0, h=h_plant),
        tol,
        "default h = M ω",
    )


# ----------------------------------------------------------------------------- eq:EL-model


@given(unit_quaternions(), vectors3(scale=3.0), vectors3(scale=10.0), inertias())
def test_euler_rhs_is_eq_kinq_and_eq_dynb(q, w, tau, mm):
    m, _ = mm
    qdot, wdot = dy.euler_rhs(q, w, tau, m)
    assert qdot.shape == (4,) and wdot.shape == (3,)
    assert qdot.dtype == np.float64 and wdot.dtype == np.float64
    lmin, lmax = eig_range(m)
    assert_close(qdot, 0.5 * j_ref(q) @ w, 64 * EPS * (1 + np.linalg.norm(w)), "eq:KinQ")
    # M ω̇ − (M ω)^ ω − τ: the residual of a solve with M, of size κ EPS times the terms.
    scale = lmax * np.linalg.norm(w) ** 2 + np.linalg.norm(tau) + 1.0
    residual = m @ wdot - np.cross(m @ w, w) - tau
    assert_close(residual, np.zeros(3), 64 * EPS * (lmax / lmin) * scale, "eq:DynB")


@given(unit_quaternions(), vectors3(scale=3.0), vectors3(scale=10.0), inertias())
def test_lagrange_qddot_equals_euler(q, w, tau, mm):
    m, m0 = mm
    qdot, wdot = dy.euler_rhs(q, w, tau, m)
    expected = 0.5 * j_ref(qdot) @ w + 0.5 * j_ref(q) @ wdot
    got = dy.lagrange_qddot(q, qdot, tau, m, m0)
    assert got.shape == (4,) and got.dtype == np.float64
    lmin, lmax = eig_range(m)
    # Both sides solve with an inertia of condition number κ = λmax/λmin (M, resp. D):
    # relative round-off ≲ 64 κ EPS of the size ‖ω‖² + ‖ω̇‖ + ‖τ‖/λmin of the terms.
    scale = 1.0 + np.linalg.norm(w) ** 2 + np.linalg.norm(wdot) + np.linalg.norm(tau) / lmin
    assert_close(got, expected, 64 * EPS * (lmax / lmin) * scale)


@given(unit_quaternions(), vectors3(scale=10.0), vectors4(scale=10.0))
def test_generalized_and_body_torque_round_trip(q, tau, tau_bar):
    tb = dy.generalized_torque(q, tau)
    assert tb.shape == (4,) and tb.dtype == np.float64
    # A few products of unit-size J(q) with the torque: 64 EPS times its size.
    tol = 64 * EPS * (1.0 + np.linalg.norm(tau) + np.linalg.norm(tau_bar))
    assert_close(tb, 0.5 * j_ref(q) @ tau, tol, "eq:bTau")
    assert abs(q @ tb) <= tol  # τ̄ is tangent to S³
    back = dy.body_torque(q, tb)
    assert back.shape == (3,) and back.dtype == np.float64
    assert_close(back, tau, tol, "τ = 2 Jᵀ(q) τ̄ of τ̄ = ½ J(q) τ")
    # The other way round only the tangent part of τ̄ survives: ½ J 2Jᵀ = I − q qᵀ.
    assert_close(dy.body_torque(q, tau_bar), 2.0 * j_ref(q).T @ tau_bar, tol, "2 Jᵀ τ̄")
    tangent_part = tau_bar - (q @ tau_bar) * q
    assert_close(dy.generalized_torque(q, dy.body_torque(q, tau_bar)), tangent_part, tol)


# ----------------------------------------------------------------------------- tracking error


@given(
    unit_quaternions(),
    vectors3(scale=3.0),
    unit_quaternions(),
    vectors3(scale=3.0),
    inertias(),
)
def test_tracking_error_definitions(q, w, q_d, w_d, mm):
    m, _ = mm
    err = dy.tracking_error(q, w, q_d, w_d, m)
    assert isinstance(err, dy.TrackingError)
    for name, shape in (
        ("q_e", (4,)),
        ("omega_e", (3,)),
        ("qdot_e", (4,)),
        ("p_e", (4,)),
        ("w_r", (3,)),
        ("tau_c", (3,)),
    ):
        value = getattr(err, name)
        assert value.shape == shape and value.dtype == np.float64, name
    tol = 64 * EPS * (1.0 + np.linalg.norm(w) + np.linalg.norm(w_d))
    q_e = qmul(qinv(q_d), q)
    assert_close(err.q_e, q_e, 64 * EPS, "eq:qErr q_e = q_d⁻¹ ⊗ q")
    assert_close(err.q_e, Q(q_d).T @ q, 64 * EPS, "eq:qErr q_e = Qᵀ(q_d) q")
    omega_e = w - rotation(q_e).T @ w_d
    assert_close(err.omega_e, omega_e, tol, "ω_e = ω − Rᵀ(q_e) ω_d")
    assert_close(err.qdot_e, 0.5 * j_ref(q_e) @ omega_e, tol, "eq:qErrp")
    assert abs(err.q_e @ err.qdot_e) <= tol
    # eq:w and eq:Tff (with τ = 0 and ω̇_d = 0 by default), v = Rᵀ(q_e) ω_d.
    lmax = eig_range(m)[1]
    v = rotation_ref(q_e).T @ w_d
    tol_m = 64 * EPS * lmax * (1.0 + np.linalg.norm(w) + np.linalg.norm(w_d)) ** 2
    w_r = m @ omega_e - (np.trace(m) * np.eye(3) - 2.0 * m) @ v
    assert_close(err.w_r, w_r, tol_m, "eq:w")
    assert_close(err.tau_c, np.cross(m @ v, v), tol_m, "eq:Tff with τ = 0, ω̇_d = 0")


@given(
    quaternions_and_tangents(),
    unit_quaternions(),
    vectors3(scale=3.0),
    vectors3(scale=3.0),
    inertias(),
)
def test_tracking_error_p_e_is_the_group_error(g, q_d, w, w_d, mm):
    q, _ = g
    m, _ = mm
    for lam in (0.1, 2.0):
        err = dy.tracking_error(q, w, q_d, w_d, m, lam=lam)
        g_state = (q, 0.5 * j_ref(q) @ w)
        g_des = (q_d, 0.5 * j_ref(q_d) @ w_d)
        # eq:gErr: g_e = g_d⁻¹ · g on TS³; a few nested products of size ‖ω‖ + λ.
        p_e = tangent_mul(tangent_inv(g_des), g_state, lam)[1]
        tol = 256 * EPS * (1.0 + np.linalg.norm(w) + np.linalg.norm(w_d) + lam)
        assert_close(err.p_e, p_e, tol, f"p_e, lam={lam}")


@given(
    unit_quaternions(),
    vectors3(scale=2.0),
    unit_quaternions(),
    vectors3(scale=2.0),
    vectors3(scale=2.0),
    vectors3(scale=5.0),
    inertias(),
)
def test_error_model_holds(q, w, q_d, w_d, w_d_dot, tau, mm):
    """eq:ER-model: D(q_e) q̈_e + C(q_e, q̇_e; w_r) q̇_e = ½ J(q_e) τ_c along the true error
    trajectory, with q̈_e = ½ J(q̇_e) ω_e + ½ J(q_e) ω̇_e and
    ω̇_e = ω̇ + ω_e × v − Rᵀ(q_e) ω̇_d, v = Rᵀ(q_e) ω_d."""
    m, m0 = mm
    err = dy.tracking_error(q, w, q_d, w_d, m, tau=tau, omega_d_dot=w_d_dot)
    _, wdot = dy.euler_rhs(q, w, tau, m)
    q_e, w_e, qd_e = err.q_e, err.omega_e, err.qdot_e
    rt = rotation(q_e).T
    v = rt @ w_d
    wdot_e = wdot + np.cross(w_e, v) - rt @ w_d_dot
    qdd_e = 0.5 * j_ref(qd_e) @ w_e + 0.5 * j_ref(q_e) @ wdot_e
    d = dy.inertia_matrix(q_e, m, m0)
    c = dy.coriolis_matrix(q_e, qd_e, m, m0, h=err.w_r)
    lhs = d @ qdd_e + c @ qd_e
    rhs = 0.5 * j_ref(q_e) @ err.tau_c
    # Terms of size λmax (‖ω‖ + ‖ω_d‖)² and ‖τ‖ + λmax ‖ω̇_d‖, and ω̇ comes from a solve with M
    # (condition κ): 256 κ EPS times that size bounds the round-off.
    lmin, lmax = eig_range(m)
    size = lmax * (1.0 + np.linalg.norm(w) + np.linalg.norm(w_d)) ** 2
    size += np.linalg.norm(tau) + lmax * np.linalg.norm(w_d_dot)
    assert_close(lhs, rhs, 256 * EPS * (lmax / lmin) * size, "eq:ER-model")
    # eq:Tff in full: τ_c = (M v)^ v − M Rᵀ(q_e) ω̇_d + τ.
    tau_c = np.cross(m @ v, v) - m @ (rt @ w_d_dot) + tau
    assert_close(err.tau_c, tau_c, 64 * EPS * size, "eq:Tff")


# ----------------------------------------------------------------------------- RigidBody


def rk4_reference(q, w, tau, m, dt):
    """One RK4 step of eq:KinQ, eq:DynB in numpy, then q renormalized."""
    m_inv = np.linalg.inv(m)

    def f(x):
        qq, ww = x[:4], x[4:]
        return np.concatenate([0.5 * j_ref(qq) @ ww, m_inv @ (np.cross(m @ ww, ww) + tau)])

    x = np.concatenate([q, w])
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    y = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return y[:4] / np.linalg.norm(y[:4]), y[4:]


@given(unit_quaternions(), vectors3(scale=3.0), vectors3(scale=10.0), inertias())
def test_step_is_one_rk4_step(q, w, tau, mm):
    m, _ = mm
    body = geosmc.RigidBody(m)
    dt = 0.01
    q1, w1 = body.step(q, w, tau, dt)
    assert q1.shape == (4,) and w1.shape == (3,)
    assert q1.dtype == np.float64 and w1.dtype == np.float64
    rq, rw = rk4_reference(q, w, tau, m, dt)
    # Same arithmetic up to the order of the operations and the inverse of M (condition κ):
    # differences of a few tens of κ EPS times the size of the state and its increment.
    lmin, lmax = eig_range(m)
    tol = 64 * EPS * (lmax / lmin) * (1.0 + np.linalg.norm(w) + np.linalg.norm(tau) / lmin)
    assert_close(q1, rq, tol, "q")
    assert_close(w1, rw, tol, "ω")


def test_rigid_body_inertia_property(paper_m):
    body = geosmc.RigidBody(paper_m)
    assert body.inertia.shape == (3, 3) and body.inertia.dtype == np.float64
    # eq:M is exactly symmetric, so the stored (symmetrized) M is eq:M bit for bit.
    np.testing.assert_array_equal(body.inertia, paper_m)


@pytest.mark.parametrize(
    "omega0",
    [
        [0.3, -0.2, 0.5],
        [0.01, 0.8, 0.01],  # near the intermediate axis: the tumbling case
        [-1.0, 0.1, 0.2],
    ],
)
def test_torque_free_motion_conserves_energy_and_momentum(paper_m, omega0):
    body = geosmc.RigidBody(paper_m)
    q = np.array([0.0, 1.0, 2.0, 3.0]) / np.sqrt(14.0)
    w = np.array(omega0, dtype=np.float64)
    zero = np.zeros(3)
    dt, steps = 1e-3, 10_000  # 10 s

    def energy(w):
        return 0.5 * w @ paper_m @ w

    def momentum(q, w):  # inertial angular momentum R(q) M ω
        return rotation_ref(q) @ paper_m @ w

    e0, h0 = energy(w), momentum(q, w)
    worst_norm = 0.0
    for _ in range(steps):
        q, w = body.step(q, w, zero, dt)
        worst_norm = max(worst_norm, abs(np.linalg.norm(q) - 1.0))
    # RK4's global error is O(dt⁴) ≈ (‖ω‖ dt)⁴ · t ≈ 1e-12 · 10 for ‖ω‖ ≤ 1 rad/s, plus
    # 10⁴ steps of round-off (≈ 1e4 · EPS ≈ 2e-12): 1e-10 relative bounds both.
    assert abs(energy(w) - e0) <= 1e-10 * e0
    assert np.linalg.norm(momentum(q, w) - h0) <= 1e-10 * np.linalg.norm(h0)
    # Renormalized after every step: off unit norm by a few EPS only.
    assert worst_norm < 1e-12
    assert q.shape == (4,) and w.shape == (3,)
    assert q.dtype == np.float64 and w.dtype == np.float64


def test_torque_changes_the_step(paper_m):
    body = geosmc.RigidBody(paper_m)
    q = np.array([1.0, 0.0, 0.0, 0.0])
    w = np.array([0.1, 0.2, 0.3])
    q0, w0 = body.step(q, w, np.zeros(3), 0.01)
    q1, w1 = body.step(q, w, np.array([1.0, 0.0, 0.0]), 0.01)
    # A torque of 1 N m over 10 ms changes ω by ≈ dt/M11 ≈ 2.8e-3 rad/s about x.
    assert w1[0] - w0[0] > 1e-3
    assert not np.array_equal(q0, q1)
    # From rest, ω(dt) = M⁻¹ τ dt: ω̈(0) = 0 and the first neglected term is of order
    # ‖M⁻¹τ‖³ dt³ ≈ 1e-11, so 1e-9 is generous.
    _, w2 = body.step(q, np.zeros(3), np.array([0.0, 0.0, 2.0]), 1e-3)
    assert_close(w2, np.linalg.solve(paper_m, [0.0, 0.0, 2.0]) * 1e-3, 1e-9)


@given(unit_quaternions(), vectors3(scale=1.0))
def test_step_keeps_unit_norm(q, w):
    body = geosmc.RigidBody(PAPER_M)
    for _ in range(200):
        q, w = body.step(q, w, np.array([0.1, -0.2, 0.3]), 0.05)
    assert abs(np.linalg.norm(q) - 1.0) < 1e-12
