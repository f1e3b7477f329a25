//! The Lie group TS³ = S³ × T_qS³ and its sliding subgroup H (§3 of the paper).
//!
//! A group element is `g = (q, p)` with `q ∈ S³` and `p ∈ T_qS³` (`qᵀp = 0`). The group law
//! eq:GPct depends on the scalar `λ > 0`, so `λ` is a parameter of the group: [`Ts3`].
//!
//! A useful identity (NOTES): `s(g1·g2) = q1 ⊗ s(g2) + s(g1) ⊗ q2`, so in the coordinates
//! `(q, s)` TS³ is the ordinary tangent group of S³, and H = {s = 0} is the copy of S³ in it.

use nalgebra::{RealField, Vector4};

use crate::s3::{conj, identity, qmat, wmat};

/// An element `g = (q, p)` of TS³.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangent<T: RealField + Copy> {
    /// The point `q ∈ S³`.
    pub q: Vector4<T>,
    /// The tangent vector `p ∈ T_qS³`.
    pub p: Vector4<T>,
}

impl<T: RealField + Copy> Tangent<T> {
    /// The pair `(q, p)`.
    #[must_use]
    pub fn new(q: Vector4<T>, p: Vector4<T>) -> Self {
        Self { q, p }
    }
}

/// The part of `p` tangent to S³ at the unit `q`: `p − (qᵀp) q`, so that `qᵀp = 0`.
#[must_use]
pub fn tangent_part<T: RealField + Copy>(q: &Vector4<T>, p: &Vector4<T>) -> Vector4<T> {
    p - q * q.dot(p)
}

/// The group TS³ with the parameter `λ` of its law eq:GPct.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ts3<T: RealField + Copy> {
    /// `λ > 0` of eq:GPct and eq:s.
    pub lambda: T,
}

/// `λ (q0 q − 1̄)`, the term eq:GPct and eq:s add to a tangent vector.
fn lift<T: RealField + Copy>(lambda: T, q: &Vector4<T>) -> Vector4<T> {
    (q * q[0] - identity::<T>()) * lambda
}

impl<T: RealField + Copy> Ts3<T> {
    /// TS³ with the parameter `λ`.
    #[must_use]
    pub fn new(lambda: T) -> Self {
        Self { lambda }
    }

    /// lem3 — the identity `e = (1̄, 0)`.
    #[must_use]
    pub fn identity(&self) -> Tangent<T> {
        Tangent::new(identity(), Vector4::zeros())
    }

    /// eq:GPct — the group law
    /// `g1·g2 = (Q(q1) q2, Q(q1) p2 + W(q2) p1 + λQ(q1)(q0,2 q2 − 1̄) + λW(q2)(q0,1 q1 − 1̄)
    ///  − λ(q0,12 Q(q1) q2 − 1̄))`.
    #[must_use]
    pub fn mul(&self, g1: &Tangent<T>, g2: &Tangent<T>) -> Tangent<T> {
        let l = self.lambda;
        let q1m = qmat(&g1.q);
        let w2 = wmat(&g2.q);
        let q12 = q1m * g2.q;
        let p12 =
            q1m * g2.p + w2 * g1.p + q1m * lift(l, &g2.q) + w2 * lift(l, &g1.q) - lift(l, &q12);
        Tangent::new(q12, p12)
    }

    /// lem3 — the inverse `g⁻¹ = (q*, p*)` (conjugates); it does not depend on `λ`.
    #[must_use]
    pub fn inv(&self, g: &Tangent<T>) -> Tangent<T> {
        Tangent::new(conj(&g.q), conj(&g.p))
    }

    /// eq:s — the sliding variable `s(g) = p + λ(q0 q − 1̄)`.
    #[must_use]
    pub fn sliding_variable(&self, g: &Tangent<T>) -> Vector4<T> {
        g.p + lift(self.lambda, &g.q)
    }

    /// eq:SubG — the element of the sliding subgroup H over `q`: `p = −λ(q0 q − 1̄)`, the
    /// unique `p` with `s(q, p) = 0`.
    #[must_use]
    pub fn on_subgroup(&self, q: &Vector4<T>) -> Tangent<T> {
        Tangent::new(*q, -lift(self.lambda, q))
    }
}
