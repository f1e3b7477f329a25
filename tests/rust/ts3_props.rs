//! The Lie group TS³ (eq:GPct, lem3) and its sliding subgroup H (eq:s, eq:SubG, lem4). The
//! group axioms of lem3 (associativity, identity, inverse) are in `group_axioms.rs`, which
//! runs one suite over every group of the crate.
//!
//! Tolerances. The group law is a sum of a handful of 4×4 matrix–vector products of unit
//! quaternions with vectors of norm ≤ ‖p1‖ + ‖p2‖ + 2λ (each `λ(q0 q − 1̄)` has norm ≤ 2λ), so
//! the rounding error of one product is ≲ 16 ε · scale with
//! `scale = (1 + λ)(1 + Σ‖p_i‖)`; two nested products (associativity) double that. The
//! tolerance `128 ε · scale` covers both with margin; a wrong sign or term in eq:GPct
//! would give an error of order `scale`.

use crate::common;

use common::{EPS, max_abs, quat_and_tangent, unit_quat};
use geosmc::s3::qmul;
use geosmc::{Ts3, Ts3Element};
use nalgebra::Vector4;
use proptest::prelude::*;

/// λ ∈ [0.01, 10].
fn lambda() -> impl Strategy<Value = f64> {
    0.01..=10.0f64
}

/// An element `(q, p)` of TS³ with `qᵀp = 0` to round-off.
fn element() -> impl Strategy<Value = Ts3Element<f64>> {
    quat_and_tangent(2.0).prop_map(|(q, p)| Ts3Element::new(q, p))
}

fn scale(lambda: f64, gs: &[&Ts3Element<f64>]) -> f64 {
    (1.0 + lambda) * (1.0 + gs.iter().map(|g| g.p.norm()).sum::<f64>())
}

proptest! {
    /// eq:GPct — the product is in TS³: `q12 = q1 ⊗ q2` is unit and `q12ᵀ p12 = 0`.
    #[test]
    fn lem3_product_is_tangent(l in lambda(), g1 in element(), g2 in element()) {
        let g = Ts3::new(l).unwrap();
        let g12 = g.mul(&g1, &g2);
        prop_assert!((g12.q - qmul(&g1.q, &g2.q)).norm() <= 16.0 * EPS);
        prop_assert!((g12.q.norm() - 1.0).abs() <= 16.0 * EPS);
        let tol = 128.0 * EPS * scale(l, &[&g1, &g2]);
        prop_assert!(g12.q.dot(&g12.p).abs() <= tol, "q12ᵀp12 = {}", g12.q.dot(&g12.p));
    }

    /// lem4 — the identity is in H: `s(e) = 0` exactly.
    #[test]
    fn lem4_identity_in_h(l in lambda()) {
        let g = Ts3::new(l).unwrap();
        prop_assert_eq!(g.sliding_variable(&g.identity()), Vector4::zeros());
    }

    /// lem4 — elements of H built by `on_subgroup` are in TS³ and in H.
    #[test]
    fn lem4_on_subgroup_is_in_h(l in lambda(), q in unit_quat()) {
        let g = Ts3::new(l).unwrap();
        let h = g.on_subgroup(&q);
        let tol = 64.0 * EPS * (1.0 + l);
        prop_assert!(max_abs(&g.sliding_variable(&h)) <= tol);
        prop_assert!(h.q.dot(&h.p).abs() <= tol);
    }

    /// lem4 — H is closed under the product: `s(h1·h2) = 0`.
    #[test]
    fn lem4_closure(l in lambda(), q1 in unit_quat(), q2 in unit_quat()) {
        let g = Ts3::new(l).unwrap();
        let (h1, h2) = (g.on_subgroup(&q1), g.on_subgroup(&q2));
        let s = g.sliding_variable(&g.mul(&h1, &h2));
        let tol = 128.0 * EPS * scale(l, &[&h1, &h2]);
        prop_assert!(max_abs(&s) <= tol, "s(h1·h2) = {s:?}");
    }

    /// lem4 — H is closed under the inverse: `s(h⁻¹) = 0`.
    #[test]
    fn lem4_inverse_in_h(l in lambda(), q in unit_quat()) {
        let g = Ts3::new(l).unwrap();
        let h = g.on_subgroup(&q);
        let s = g.sliding_variable(&g.inv(&h));
        prop_assert!(max_abs(&s) <= 64.0 * EPS * (1.0 + l), "s(h⁻¹) = {s:?}");
    }

    /// `docs/conventions.md` — `s(g1·g2) = q1 ⊗ s(g2) + s(g1) ⊗ q2`: in the coordinates (q, s), TS³ is the
    /// ordinary tangent group of S³.
    #[test]
    fn sliding_variable_of_product(l in lambda(), g1 in element(), g2 in element()) {
        let g = Ts3::new(l).unwrap();
        let lhs = g.sliding_variable(&g.mul(&g1, &g2));
        let rhs = qmul(&g1.q, &g.sliding_variable(&g2)) + qmul(&g.sliding_variable(&g1), &g2.q);
        let tol = 128.0 * EPS * scale(l, &[&g1, &g2]);
        prop_assert!(max_abs(&(lhs - rhs)) <= tol, "{lhs:?} vs {rhs:?}");
    }

    /// The sliding variable is tangent: `qᵀ s(g) = 0` for g ∈ TS³ (`qᵀ(q0 q − 1̄) = 0`).
    #[test]
    fn sliding_variable_is_tangent(l in lambda(), g1 in element()) {
        let g = Ts3::new(l).unwrap();
        let s = g.sliding_variable(&g1);
        prop_assert!(g1.q.dot(&s).abs() <= 64.0 * EPS * scale(l, &[&g1]));
    }
}
