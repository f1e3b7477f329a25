"""Property tests of geosmc.lie: S³ (eq:J, eq:L, eq:Q, App. A, Lemma PtyQ, §2) and the Lie
group TS³ with its sliding subgroup (eq:GPct, lem3, eq:s, eq:SubG, lem4).

Tolerances are absolute and stated in units of EPS = 2.2e-16 times the size of the
quantities compared: an entry of a product of a few 4×4 matrices is a sum of 4 products per
factor, so its round-off is a small multiple of EPS times the product of the factors' sizes.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from strategies import (
    EPS,
    IDENTITY_Q,
    assert_close,
    floats,
    hat,
    j_ref,
    l_ref,
    lambdas,
    on_subgroup,
    quaternions_and_tangents,
    rodrigues_axis_angle,
    rotation_ref,
    unit_quaternions,
    unit_vectors3,
    vectors3,
    vectors4,
)

from geosmc import lie
from geosmc.lie import J, L, Q, W, qexp, qinv, qlog, qmul, rotation

# Unit quaternions and matrices built from them have entries of size ≤ 1; a chain of up to
# three 4×4 products gives a round-off of at most ~4³ EPS ≈ 1.4e-14. 64 EPS covers that.
TOL_UNIT = 64 * EPS


def tol_for(*xs: np.ndarray) -> float:
    """64 EPS times the product of the sizes (1 + ‖x‖) of the non-unit factors."""
    return 64 * EPS * float(np.prod([1.0 + np.linalg.norm(x) for x in xs]))


# ----------------------------------------------------------------------------- the maps


@given(vectors4())
def test_j_l_q_w_match_their_definitions(x):
    # eq:J, eq:L, eq:Q entry by entry: the same few products, so round-off of size tol_for(x).
    assert_close(J(x), j_ref(x), tol_for(x), "J")
    assert_close(L(x), l_ref(x), tol_for(x), "L")
    assert_close(Q(x), np.column_stack([x, j_ref(x)]), tol_for(x), "Q = [x J(x)]")
    assert_close(W(x), np.column_stack([x, l_ref(x)]), tol_for(x), "W = [x L(x)]")
    for m, shape in ((J(x), (4, 3)), (L(x), (4, 3)), (Q(x), (4, 4)), (W(x), (4, 4))):
        assert m.shape == shape
        assert m.dtype == np.float64


@pytest.mark.parametrize("m", [J, L], ids=["J", "L"])
@given(x=vectors4(), y=vectors4(), k=floats(-3.0, 3.0))
def test_app_a_properties_of_j_and_l(m, x, y, k):
    # Products of two size-‖x‖, ‖y‖ factors: tolerance tol_for(x, y).
    # Property 1: Jᵀ(x) y = −Jᵀ(y) x.
    assert_close(m(x).T @ y, -(m(y).T @ x), tol_for(x, y), "pJ1")
    # Property 2: Jᵀ(x) (k x) = 0.
    assert_close(m(x).T @ (k * x), np.zeros(3), tol_for(x, k * x), "pJ2")
    # Property 3: Jᵀ(x) J(x) = ‖x‖² I3.
    assert_close(m(x).T @ m(x), (x @ x) * np.eye(3), tol_for(x, x), "pJ3")


@given(unit_quaternions())
def test_ptyq_1_q_of_unit_is_in_so4(x):
    qx = Q(x)
    assert_close(qx.T @ qx, np.eye(4), TOL_UNIT, "QᵀQ = I")
    assert_close(qx @ qx.T, np.eye(4), TOL_UNIT, "QQᵀ = I")
    # det of an orthogonal matrix is ±1 up to ~4! · 4 EPS; the sign is what matters.
    assert abs(np.linalg.det(qx) - 1.0) < TOL_UNIT


@given(vectors4(), vectors4())
def test_ptyq_2_q_y_qt_x(x, y):
    assert_close(Q(y) @ Q(x).T, J(y) @ J(x).T + np.outer(y, x), tol_for(x, y))


@given(unit_quaternions(), vectors4(), vectors4())
def test_ptyq_3_skew_iff_orthogonal(x, v, u):
    # An orthogonal unit y: project v away from x and normalize (norm bounded away from 0).
    w = v - (x @ v) * x
    assume(np.linalg.norm(w) > 0.1)
    y = w / np.linalg.norm(w)
    a = Q(y) @ Q(x).T
    # yᵀx = 0 ⇒ uᵀ Q(y) Qᵀ(x) u = 0 ∀u, i.e. the matrix is skew.
    assert_close(a + a.T, np.zeros((4, 4)), TOL_UNIT, "skew for yᵀx = 0")
    assert abs(u @ a @ u) <= tol_for(u, u)


@given(unit_quaternions(), unit_quaternions(), vectors4())
def test_ptyq_3_not_skew_when_not_orthogonal(x, y, u):
    c = float(y @ x)
    assume(abs(c) > 0.01)
    a = Q(y) @ Q(x).T
    # The symmetric part of Q(y)Qᵀ(x) = Q(y ⊗ x*) is (yᵀx) I4, so uᵀ a u = (yᵀx) ‖u‖².
    assert_close(0.5 * (a + a.T), c * np.eye(4), TOL_UNIT, "symmetric part (yᵀx) I")
    assert not np.allclose(a + a.T, 0.0, rtol=0.0, atol=1e-3)
    assume(np.linalg.norm(u) > 0.1)
    assert abs(u @ a @ u - c * (u @ u)) <= tol_for(u, u)
    assert abs(u @ a @ u) > 0.0


@given(vectors4(), vectors4())
def test_ptyq_4_q_of_product(x, y):
    assert_close(Q(Q(x) @ y), Q(x) @ Q(y), tol_for(x, y))


@given(vectors4(), vectors4())
def test_ptyq_5_q_of_transposed_product(x, y):
    assert_close(Q(Q(x).T @ y), Q(x).T @ Q(y), tol_for(x, y))


@given(vectors3())
def test_ptyq_6_q_of_pure_quaternion_is_skew(w):
    qw = Q(np.concatenate([[0.0], w]))
    # Q([0, w]) has entries ±w_i and exact zeros: skew exactly, no round-off.
    np.testing.assert_array_equal(qw + qw.T, np.zeros((4, 4)))


@given(vectors4(), vectors4())
def test_ptyq_7_q_x_y_equals_w_y_x(x, y):
    assert_close(Q(x) @ y, W(y) @ x, tol_for(x, y))


@given(vectors4(), vectors4())
def test_ptyq_8_q_and_w_commute(x, y):
    assert_close(Q(x) @ W(y), W(y) @ Q(x), tol_for(x, y))


@given(vectors4(), vectors4())
def test_ptyq_9_w_of_product(x, y):
    assert_close(W(Q(x) @ y), W(y) @ W(x), tol_for(x, y))


# ----------------------------------------------------------------------------- the group S³


@given(unit_quaternions(), unit_quaternions())
def test_qmul_is_q_and_w_multiplication(a, b):
    ab = qmul(a, b)
    assert ab.shape == (4,) and ab.dtype == np.float64
    assert_close(ab, Q(a) @ b, TOL_UNIT, "a ⊗ b = Q(a) b")
    assert_close(ab, W(b) @ a, TOL_UNIT, "a ⊗ b = W(b) a")
    assert abs(np.linalg.norm(ab) - 1.0) < TOL_UNIT


def test_qmul_hamilton_basis():
    # Hamilton convention, scalar first: i ⊗ j = k, j ⊗ k = i, k ⊗ i = j, i ⊗ i = −1.
    i, j, k = np.eye(4)[1], np.eye(4)[2], np.eye(4)[3]
    np.testing.assert_array_equal(qmul(i, j), k)
    np.testing.assert_array_equal(qmul(j, k), i)
    np.testing.assert_array_equal(qmul(k, i), j)
    np.testing.assert_array_equal(qmul(i, i), -IDENTITY_Q)


@given(unit_quaternions())
def test_qinv_is_the_conjugate(q):
    # lem3: q⁻¹ = [q0, −q⃗]; the group axioms are in the suite at the end of this module.
    assert_close(qinv(q), np.concatenate([[q[0]], -q[1:]]), TOL_UNIT, "q*")


@given(unit_quaternions(), floats(0.1, 10.0))
def test_qinv_normalizes(q, k):
    # Normalizing k q costs a few EPS per entry.
    assert_close(qinv(k * q), qinv(q), TOL_UNIT)


# ----------------------------------------------------------------------------- rotations


@given(unit_quaternions())
def test_rotation_in_so3_and_matches_formula(q):
    r = rotation(q)
    assert r.shape == (3, 3) and r.dtype == np.float64
    assert_close(r.T @ r, np.eye(3), TOL_UNIT, "RᵀR = I")
    assert abs(np.linalg.det(r) - 1.0) < TOL_UNIT
    assert_close(r, rotation_ref(q), TOL_UNIT, "R(q) = I + 2 q0 q⃗^ + 2 (q⃗^)²")


@given(unit_quaternions(), unit_quaternions())
def test_rotation_homomorphism(a, b):
    assert_close(rotation(qmul(a, b)), rotation(a) @ rotation(b), TOL_UNIT)
    # q and −q give the same attitude (double cover), exactly: R is quadratic in q.
    np.testing.assert_array_equal(rotation(-a), rotation(a))


@given(unit_quaternions(), vectors3())
def test_rotation_rotates_like_conjugation(q, v):
    # R(q) v = vec(q ⊗ [0, v] ⊗ q*): body to inertial. qmul normalizes [0, v], hence the
    # factor ‖v‖; the zero vector is not a quaternion.
    assume(np.linalg.norm(v) > 1e-6)
    rv = qmul(qmul(q, np.concatenate([[0.0], v])), qinv(q)) * np.linalg.norm(v)
    assert_close(rotation(q) @ v, rv[1:], tol_for(v), "R v = q v q*")
    assert abs(rv[0]) <= tol_for(v)


@given(unit_vectors3(), st.one_of(floats(0.0, 2 * np.pi), floats(0.0, 1e-3)))
def test_qexp_agrees_with_rodrigues(axis, angle):
    theta = angle * axis
    # R(exp θ) = exp(θ^) by Rodrigues' axis-angle formula; sin and cos are correct to a
    # few ulps, so the entries (of size ≤ 3) agree to TOL_UNIT.
    assert_close(rotation(qexp(theta)), rodrigues_axis_angle(theta), TOL_UNIT)
    expected = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * axis])
    assert_close(qexp(theta), expected, TOL_UNIT, "[cos(|θ|/2), sin(|θ|/2) θ/|θ|]")


# ----------------------------------------------------------------------------- exp and log


@given(unit_quaternions())
def test_exp_of_log_is_identity(q):
    # log is well conditioned except near q = −1̄, where the axis ‖q⃗‖⁻¹ q⃗ is computed from a
    # small ‖q⃗‖ but multiplied back by sin(|θ|/2) = ‖q⃗‖: the product keeps an absolute error
    # of a few EPS times 2π.
    assert_close(qexp(qlog(q)), q, TOL_UNIT)


@pytest.mark.parametrize(
    "q",
    [
        [1.0, 0.0, 0.0, 0.0],
        [-1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [-1.0, 1e-12, 0.0, 0.0],
        [1.0, 1e-12, -1e-12, 0.0],
        [1.0, 1e-9, 0.0, 0.0],
        # Vector parts whose squares underflow to subnormals (‖q⃗‖² < 2.2e-308), near ±1̄.
        [1.0, 0.0, 0.0, 1e-160],
        [-1.0, 0.0, 0.0, 1e-160],
        [-1.0, 1e-200, -1e-200, 0.0],
    ],
)
def test_exp_of_log_special_points(q):
    u = np.asarray(q) / np.linalg.norm(q)
    assert_close(qexp(qlog(u)), u, TOL_UNIT)


@given(
    unit_vectors3(),
    st.one_of(floats(0.0, 2 * np.pi - 0.1), floats(0.0, 1e-3), floats(0.0, 1e-7)),
)
def test_log_of_exp_is_identity(axis, angle):
    theta = angle * axis
    # The condition number of log at exp(θ) is at most 1/sin(|θ|/2) ≤ 1/sin(0.05) ≈ 20 for
    # |θ| < 2π − 0.1; times |θ| ≤ 2π and a few EPS it is ≈ 1e-13. 1e-12 covers it.
    assert_close(qlog(qexp(theta)), theta, 1e-12)


@given(unit_quaternions())
def test_log_angle_at_most_pi_on_the_upper_hemisphere(q):
    u = q if q[0] >= 0 else -q
    # |log q| = 2 atan2(‖q⃗‖, q0) ≤ π for q0 ≥ 0, up to a few EPS of round-off.
    assert np.linalg.norm(qlog(u)) <= np.pi + TOL_UNIT
    if q[0] < 0:
        assert np.linalg.norm(qlog(q)) >= np.pi - TOL_UNIT


# ----------------------------------------------------------------------------- SciPy order


@given(vectors4())
def test_scalar_last_round_trip(q):
    last = lie.to_scalar_last(q)
    np.testing.assert_array_equal(last, [q[1], q[2], q[3], q[0]])
    np.testing.assert_array_equal(lie.from_scalar_last(last), q)


@given(st.lists(vectors4(), min_size=1, max_size=5))
def test_scalar_last_round_trip_batched(qs):
    a = np.array(qs)
    np.testing.assert_array_equal(lie.from_scalar_last(lie.to_scalar_last(a)), a)
    np.testing.assert_array_equal(lie.to_scalar_last(a)[:, 3], a[:, 0])


# ----------------------------------------------------------------------------- TS³ (lem3)


def element_tol(lam: float, *gs) -> float:
    """Round-off of eq:GPct: a sum of ~10 products of unit-size matrices with vectors of size
    ‖p‖ and λ, nested up to twice; 256 EPS times (1 + Σ‖p‖ + λ)."""
    return 256 * EPS * (1.0 + sum(np.linalg.norm(g[1]) for g in gs) + lam)


@given(quaternions_and_tangents(), quaternions_and_tangents(), lambdas())
def test_tangent_mul_product_is_tangent(g1, g2, lam):
    q12, p12 = lie.tangent_mul(g1, g2, lam)
    assert q12.shape == (4,) and p12.shape == (4,)
    assert q12.dtype == np.float64 and p12.dtype == np.float64
    assert_close(q12, qmul(g1[0], g2[0]), TOL_UNIT, "q12 = q1 ⊗ q2")
    assert abs(q12 @ p12) <= element_tol(lam, g1, g2)


@given(quaternions_and_tangents())
def test_tangent_inverse_is_the_conjugate_pair(g):
    # lem3: g⁻¹ = (q*, p*). The input q is renormalized and p projected onto T_qS³ first,
    # which costs a few EPS times ‖p‖.
    gi = lie.tangent_inv(g)
    tol = element_tol(0.0, g, g)
    assert_close(gi[0], np.concatenate([[g[0][0]], -g[0][1:]]), TOL_UNIT, "q*")
    assert_close(gi[1], np.concatenate([[g[1][0]], -g[1][1:]]), tol, "p*")


@given(quaternions_and_tangents(), quaternions_and_tangents(), lambdas())
def test_elements_as_lists_or_arrays(g1, g2, lam):
    as_tuple = lie.tangent_mul(g1, g2, lam)
    as_lists = lie.tangent_mul([list(g1[0]), list(g1[1])], [list(g2[0]), list(g2[1])], lam)
    as_array = lie.tangent_mul(np.array(g1), np.array(g2), lam)
    for other in (as_lists, as_array):
        np.testing.assert_array_equal(other[0], as_tuple[0])
        np.testing.assert_array_equal(other[1], as_tuple[1])


# ----------------------------------------------------------------------------- H (lem4)


@given(unit_quaternions(), unit_quaternions(), lambdas())
def test_sliding_subgroup_closed(q1, q2, lam):
    g1, g2 = (q1, on_subgroup(q1, lam)), (q2, on_subgroup(q2, lam))
    tol = element_tol(lam, g1, g2)
    assert_close(lie.sliding_variable(g1, lam), np.zeros(4), tol, "g1 ∈ H")
    g12 = lie.tangent_mul(g1, g2, lam)
    assert_close(lie.sliding_variable(g12, lam), np.zeros(4), tol, "g1·g2 ∈ H")


@given(unit_quaternions(), lambdas())
def test_sliding_subgroup_inverse(q, lam):
    g = (q, on_subgroup(q, lam))
    gi = lie.tangent_inv(g)
    assert_close(lie.sliding_variable(gi, lam), np.zeros(4), element_tol(lam, g), "g⁻¹ ∈ H")
    assert_close(lie.sliding_variable((IDENTITY_Q, np.zeros(4)), lam), np.zeros(4), 0.0, "e ∈ H")


@given(quaternions_and_tangents(), lambdas())
def test_sliding_variable_definition(g, lam):
    q, p = g
    expected = p + lam * (q[0] * q - IDENTITY_Q)
    assert_close(lie.sliding_variable(g, lam), expected, element_tol(lam, g))


@given(quaternions_and_tangents(), quaternions_and_tangents(), lambdas())
def test_sliding_variable_of_product(g1, g2, lam):
    # docs/conventions.md: s(g1·g2) = q1 ⊗ s(g2) + s(g1) ⊗ q2, i.e. Q(q1) s2 + W(q2) s1 (s is
    # not a unit quaternion, so the products are taken with the matrices, not with qmul).
    s12 = lie.sliding_variable(lie.tangent_mul(g1, g2, lam), lam)
    s1, s2 = lie.sliding_variable(g1, lam), lie.sliding_variable(g2, lam)
    expected = Q(g1[0]) @ s2 + W(g2[0]) @ s1
    assert_close(s12, expected, element_tol(lam, g1, g2))


def test_hat_reference_is_cross_product():
    # Sanity check of the reference used above.
    u, v = np.array([1.0, 2.0, 3.0]), np.array([-0.5, 0.25, 4.0])
    np.testing.assert_array_equal(hat(u) @ v, np.cross(u, v))


# ------------------------------------------------------------------------ the group-axiom suite
# One suite over every group of the package (S³ under the Hamilton product, TS³ under eq:GPct
# for several λ), as tests/rust/group_axioms.rs does for the core: a new group gets every axiom by
# adding a line to GROUPS.


@dataclass(frozen=True)
class Group:
    name: str
    elements: st.SearchStrategy
    mul: Callable[[Any, Any], Any]
    inv: Callable[[Any], Any]
    identity: Any
    #: the largest entry of a − b
    distance: Callable[[Any, Any], float]
    #: the round-off scale of a product of these elements
    tol: Callable[..., float]


def _pair_distance(a, b) -> float:
    return max(float(np.abs(a[0] - b[0]).max()), float(np.abs(a[1] - b[1]).max()))


def _ts3(lam: float) -> Group:
    return Group(
        name=f"TS3(lam={lam})",
        elements=quaternions_and_tangents(),
        mul=lambda a, b: lie.tangent_mul(a, b, lam),
        inv=lie.tangent_inv,
        identity=(IDENTITY_Q, np.zeros(4)),
        distance=_pair_distance,
        tol=lambda *gs: element_tol(lam, *gs),
    )


GROUPS = [
    Group(
        name="S3",
        elements=unit_quaternions(),
        mul=qmul,
        inv=qinv,
        identity=IDENTITY_Q,
        distance=lambda a, b: float(np.abs(a - b).max()),
        tol=lambda *_: TOL_UNIT,
    ),
    *(_ts3(lam) for lam in (0.01, 0.1, 1.0, 10.0)),
    Group(
        name="SO3",
        elements=unit_quaternions().map(rotation),
        mul=lambda a, b: a @ b,
        inv=lambda a: a.T,
        identity=np.eye(3),
        distance=lambda a, b: float(np.abs(a - b).max()),
        tol=lambda *_: TOL_UNIT,
    ),
]


# ------------------------------------------------------------------------ SO(3) maps


@given(vectors3())
def test_vee_inverts_hat(u):
    np.testing.assert_array_equal(lie.vee(lie.hat(u)), u)
    np.testing.assert_array_equal(lie.hat(u), hat(u))


@given(unit_quaternions())
def test_from_rotation_inverts_rotation_up_to_sign(q):
    back = lie.from_rotation(rotation(q))
    assert back[0] >= 0.0
    # ±q are the same rotation; at q0 = 0 (180°) either sign has q0 ≥ 0.
    assert min(np.abs(back - q).max(), np.abs(back + q).max()) <= TOL_UNIT


@given(unit_quaternions(), unit_quaternions())
def test_lee_attitude_error_is_twice_q0_times_the_vector_part(q, q_d):
    q_e = qmul(qinv(q_d), q)
    expected = 2 * q_e[0] * q_e[1:]
    assert_close(lie.attitude_error(rotation(q), rotation(q_d)), expected, TOL_UNIT)


def test_from_rotation_refuses_a_matrix_that_is_not_a_rotation():
    for bad in (2 * np.eye(3), np.diag([1.0, 1.0, -1.0]), np.ones((3, 3))):
        with pytest.raises(ValueError, match="^r: must be a rotation matrix"):
            lie.from_rotation(bad)


@pytest.mark.parametrize("group", GROUPS, ids=[g.name for g in GROUPS])
@given(data=st.data())
def test_group_is_associative(group, data):
    a, b, c = (data.draw(group.elements) for _ in range(3))
    left, right = group.mul(group.mul(a, b), c), group.mul(a, group.mul(b, c))
    assert group.distance(left, right) <= group.tol(a, b, c), (left, right)


@pytest.mark.parametrize("group", GROUPS, ids=[g.name for g in GROUPS])
@given(data=st.data())
def test_group_identity_and_inverse_on_both_sides(group, data):
    a = data.draw(group.elements)
    e, tol = group.identity, group.tol(a, a)
    assert group.distance(group.mul(a, e), a) <= tol, "a e = a"
    assert group.distance(group.mul(e, a), a) <= tol, "e a = a"
    inv = group.inv(a)
    assert group.distance(group.mul(a, inv), e) <= tol, "a a⁻¹ = e"
    assert group.distance(group.mul(inv, a), e) <= tol, "a⁻¹ a = e"
    assert group.distance(group.inv(inv), a) <= tol, "(a⁻¹)⁻¹ = a"


@pytest.mark.parametrize("group", GROUPS, ids=[g.name for g in GROUPS])
@given(data=st.data())
def test_group_inverse_of_a_product(group, data):
    a, b = data.draw(group.elements), data.draw(group.elements)
    left, right = group.inv(group.mul(a, b)), group.mul(group.inv(b), group.inv(a))
    assert group.distance(left, right) <= group.tol(a, b), "(ab)⁻¹ = b⁻¹ a⁻¹"
