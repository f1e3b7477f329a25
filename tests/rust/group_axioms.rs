//! One group-axiom suite, run over every Lie group of the crate (in the spirit of
//! sophus-rs's `test_suite()` and manif's `MANIF_TEST`): S³ with the Hamilton product (§2),
//! TS³ with the law eq:GPct for several λ (lem3), and SO(3) (rotation matrices, the group of
//! Lee's controller). A new group implements [`Group`] here and gets every axiom for free.
//!
//! Tolerances are `k ε · scale(elements)`, where `scale` bounds the size of the terms one
//! product sums (1 for unit quaternions; `(1 + λ)(1 + Σ‖p_i‖)` for TS³, whose law adds
//! products of unit quaternions with vectors of norm ≤ ‖p1‖ + ‖p2‖ + 2λ). One product rounds
//! to ≲ 16 ε · scale; two nested products double it; `k = 128` covers both with margin,
//! while a wrong sign or term in a law gives an error of order `scale`.

use crate::common;

use std::fmt::Debug;

use common::{EPS, max_abs, quat_and_tangent, unit_quat};
use geosmc::s3::{conj, identity, qmul};
use geosmc::{Ts3, Ts3Element};
use nalgebra::{Matrix3, Vector4};
use proptest::prelude::*;
use proptest::strategy::BoxedStrategy;
use proptest::test_runner::TestRunner;

/// A Lie group under test: its law, identity, inverse, a strategy for its elements, the
/// distance the tolerances are measured in and the scale of a set of elements.
trait Group {
    type Element: Clone + Debug;
    /// The name printed on a failure.
    fn name(&self) -> String;
    fn identity(&self) -> Self::Element;
    fn mul(&self, a: &Self::Element, b: &Self::Element) -> Self::Element;
    fn inv(&self, a: &Self::Element) -> Self::Element;
    fn element(&self) -> BoxedStrategy<Self::Element>;
    /// The largest entry of `a − b`.
    fn distance(&self, a: &Self::Element, b: &Self::Element) -> f64;
    /// The size of the terms a product of these elements sums.
    fn scale(&self, elements: &[&Self::Element]) -> f64;
}

/// The unit quaternions under the Hamilton product (§2): identity 1̄, inverse q*.
struct S3;

impl Group for S3 {
    type Element = Vector4<f64>;
    fn name(&self) -> String {
        "S³".into()
    }
    fn identity(&self) -> Vector4<f64> {
        identity()
    }
    fn mul(&self, a: &Vector4<f64>, b: &Vector4<f64>) -> Vector4<f64> {
        qmul(a, b)
    }
    fn inv(&self, a: &Vector4<f64>) -> Vector4<f64> {
        conj(a)
    }
    fn element(&self) -> BoxedStrategy<Vector4<f64>> {
        unit_quat().boxed()
    }
    fn distance(&self, a: &Vector4<f64>, b: &Vector4<f64>) -> f64 {
        max_abs(&(a - b))
    }
    fn scale(&self, _: &[&Vector4<f64>]) -> f64 {
        1.0
    }
}

/// TS³ with the law eq:GPct of parameter λ (lem3): identity (1̄, 0), inverse (q*, p*).
struct Ts3Group(Ts3<f64>);

impl Group for Ts3Group {
    type Element = Ts3Element<f64>;
    fn name(&self) -> String {
        format!("TS³ (λ = {})", self.0.lambda())
    }
    fn identity(&self) -> Ts3Element<f64> {
        self.0.identity()
    }
    fn mul(&self, a: &Ts3Element<f64>, b: &Ts3Element<f64>) -> Ts3Element<f64> {
        self.0.mul(a, b)
    }
    fn inv(&self, a: &Ts3Element<f64>) -> Ts3Element<f64> {
        self.0.inv(a)
    }
    fn element(&self) -> BoxedStrategy<Ts3Element<f64>> {
        quat_and_tangent(2.0)
            .prop_map(|(q, p)| Ts3Element::new(q, p))
            .boxed()
    }
    fn distance(&self, a: &Ts3Element<f64>, b: &Ts3Element<f64>) -> f64 {
        max_abs(&(a.q - b.q)).max(max_abs(&(a.p - b.p)))
    }
    fn scale(&self, gs: &[&Ts3Element<f64>]) -> f64 {
        (1.0 + self.0.lambda()) * (1.0 + gs.iter().map(|g| g.p.norm()).sum::<f64>())
    }
}

/// SO(3): rotation matrices under the matrix product, identity I3, inverse the transpose.
struct So3;

impl Group for So3 {
    type Element = Matrix3<f64>;
    fn name(&self) -> String {
        "SO(3)".into()
    }
    fn identity(&self) -> Matrix3<f64> {
        Matrix3::identity()
    }
    fn mul(&self, a: &Matrix3<f64>, b: &Matrix3<f64>) -> Matrix3<f64> {
        a * b
    }
    fn inv(&self, a: &Matrix3<f64>) -> Matrix3<f64> {
        a.transpose()
    }
    fn element(&self) -> BoxedStrategy<Matrix3<f64>> {
        unit_quat().prop_map(|q| geosmc::so3::rotation(&q)).boxed()
    }
    fn distance(&self, a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
        max_abs(&(a - b))
    }
    fn scale(&self, _: &[&Matrix3<f64>]) -> f64 {
        1.0
    }
}

/// Every group axiom of `g`: associativity, the two-sided identity, the two-sided inverse,
/// the inverse of the inverse, and the inverse of a product `(ab)⁻¹ = b⁻¹a⁻¹`.
fn group_axioms<G: Group>(g: &G) {
    let mut runner = TestRunner::default();
    let name = g.name();
    let three = (g.element(), g.element(), g.element());
    runner
        .run(&three, |(a, b, c)| {
            let lhs = g.mul(&a, &g.mul(&b, &c));
            let rhs = g.mul(&g.mul(&a, &b), &c);
            let tol = 128.0 * EPS * g.scale(&[&a, &b, &c]);
            prop_assert!(
                g.distance(&lhs, &rhs) <= tol,
                "{name}: (ab)c ≠ a(bc): {lhs:?} vs {rhs:?}"
            );
            Ok(())
        })
        .unwrap();
    runner
        .run(&g.element(), |a| {
            let e = g.identity();
            let tol = 128.0 * EPS * g.scale(&[&a]);
            prop_assert!(g.distance(&g.mul(&a, &e), &a) <= tol, "{name}: a e ≠ a");
            prop_assert!(g.distance(&g.mul(&e, &a), &a) <= tol, "{name}: e a ≠ a");
            let inv = g.inv(&a);
            prop_assert!(g.distance(&g.mul(&a, &inv), &e) <= tol, "{name}: a a⁻¹ ≠ e");
            prop_assert!(g.distance(&g.mul(&inv, &a), &e) <= tol, "{name}: a⁻¹ a ≠ e");
            prop_assert!(g.distance(&g.inv(&inv), &a) <= tol, "{name}: (a⁻¹)⁻¹ ≠ a");
            Ok(())
        })
        .unwrap();
    runner
        .run(&(g.element(), g.element()), |(a, b)| {
            let lhs = g.inv(&g.mul(&a, &b));
            let rhs = g.mul(&g.inv(&b), &g.inv(&a));
            let tol = 128.0 * EPS * g.scale(&[&a, &b]);
            prop_assert!(g.distance(&lhs, &rhs) <= tol, "{name}: (ab)⁻¹ ≠ b⁻¹a⁻¹");
            Ok(())
        })
        .unwrap();
}

#[test]
fn s3_is_a_group() {
    group_axioms(&S3);
}

#[test]
fn ts3_is_a_group_for_every_lambda() {
    for lambda in [0.01, 0.1, 1.0, 10.0] {
        group_axioms(&Ts3Group(Ts3::new(lambda).unwrap()));
    }
}

#[test]
fn so3_is_a_group() {
    group_axioms(&So3);
}

#[test]
fn the_identities_are_exact() {
    prop_assert_eq_exact();
}

/// `1̄ ⊗ q = q ⊗ 1̄ = q` and `e = (1̄, 0)` hold bit for bit, not only to round-off.
fn prop_assert_eq_exact() {
    let q = Vector4::new(0.5, -0.5, 0.5, 0.5);
    assert_eq!(qmul(&q, &identity()), q);
    assert_eq!(qmul(&identity(), &q), q);
    let e = Ts3::new(0.1).unwrap().identity();
    assert_eq!((e.q, e.p), (identity(), Vector4::zeros()));
}
