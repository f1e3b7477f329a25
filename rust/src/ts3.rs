//! The Lie group TS³ = S³ × T_qS³ and its sliding subgroup H (§3 of the paper).
//!
//! A group element is `g = (q, p)` with `q ∈ S³` and `p ∈ T_qS³` (`qᵀp = 0`). The group law
//! eq:GPct depends on the scalar `λ > 0`, so `λ` is a parameter of the group: [`Ts3`].
//!
//! A useful identity (`docs/conventions.md`): `s(g1·g2) = q1 ⊗ s(g2) + s(g1) ⊗ q2`, so in the coordinates
//! `(q, s)` TS³ is the ordinary tangent group of S³, and H = {s = 0} is the copy of S³ in it.

use nalgebra::{RealField, Vector4};

use crate::error::{ParamError, positive};
use crate::s3::{conj, identity, qmat, wmat};

/// An element `g = (q, p)` of TS³: a point `q` of S³ and a tangent vector `p` there.
///
/// (Lie-group libraries keep the word "tangent" for the vectors of the Lie algebra, hence
/// the name.)
///
/// # Examples
/// ```
/// use geosmc::Ts3Element;
/// use nalgebra::Vector4;
/// let g = Ts3Element::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector4::new(0.0, 0.1, 0.0, 0.0));
/// assert_eq!(g.q.dot(&g.p), 0.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ts3Element<T: RealField + Copy> {
    /// The point `q ∈ S³`.
    pub q: Vector4<T>,
    /// The tangent vector `p ∈ T_qS³`.
    pub p: Vector4<T>,
}

impl<T: RealField + Copy> Ts3Element<T> {
    /// The pair `(q, p)`.
    /// # Examples
    /// ```
    /// use geosmc::Ts3Element;
    /// use nalgebra::Vector4;
    /// let g = Ts3Element::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector4::zeros());
    /// assert_eq!(g.p, Vector4::zeros());
    /// ```
    #[must_use]
    pub fn new(q: Vector4<T>, p: Vector4<T>) -> Self {
        Self { q, p }
    }
}

/// The part of `p` tangent to S³ at the unit `q`: `p − (qᵀp) q`, so that `qᵀp = 0`.
/// # Examples
/// ```
/// use geosmc::ts3::tangent_part;
/// use nalgebra::Vector4;
/// let q = Vector4::new(0.5_f64, 0.5, -0.5, 0.5);
/// let p = tangent_part(&q, &Vector4::new(1.0, 2.0, 3.0, 4.0));
/// assert!(q.dot(&p).abs() < 1e-15);
/// ```
#[must_use]
pub fn tangent_part<T: RealField + Copy>(q: &Vector4<T>, p: &Vector4<T>) -> Vector4<T> {
    p - q * q.dot(p)
}

/// The group TS³ with the parameter `λ > 0` of its law eq:GPct.
///
/// # Examples
/// ```
/// use geosmc::Ts3;
/// let group = Ts3::new(0.1).unwrap();
/// assert_eq!(group.lambda(), 0.1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ts3<T: RealField + Copy> {
    lambda: T,
}

/// `λ (q0 q − 1̄)`, the term eq:GPct and eq:s add to a tangent vector.
fn lift<T: RealField + Copy>(lambda: T, q: &Vector4<T>) -> Vector4<T> {
    (q * q[0] - identity::<T>()) * lambda
}

impl<T: RealField + Copy> Ts3<T> {
    /// TS³ with the parameter `λ` (named `lam` in the API).
    ///
    /// # Errors
    /// `lam` must be finite and positive.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Ts3;
    /// assert!(Ts3::new(0.1).is_ok());
    /// assert_eq!(Ts3::new(-1.0).unwrap_err().param, "lam");
    /// ```
    pub fn new(lambda: T) -> Result<Self, ParamError> {
        Ok(Self {
            lambda: positive(lambda, "lam")?,
        })
    }

    /// `λ`.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::Ts3::new(0.5).unwrap().lambda(), 0.5);
    /// ```
    #[must_use]
    pub fn lambda(&self) -> T {
        self.lambda
    }

    /// lem3 — the identity `e = (1̄, 0)`.
    /// # Examples
    /// ```
    /// use geosmc::Ts3;
    /// use nalgebra::Vector4;
    /// let g = Ts3::new(0.1).unwrap().identity();
    /// assert_eq!((g.q, g.p), (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector4::zeros()));
    /// ```
    #[must_use]
    pub fn identity(&self) -> Ts3Element<T> {
        Ts3Element::new(identity(), Vector4::zeros())
    }

    /// eq:GPct — the group law
    /// `g1·g2 = (Q(q1) q2, Q(q1) p2 + W(q2) p1 + λQ(q1)(q0,2 q2 − 1̄) + λW(q2)(q0,1 q1 − 1̄)
    ///  − λ(q0,12 Q(q1) q2 − 1̄))`.
    /// # Examples
    /// ```
    /// use geosmc::{Ts3, Ts3Element};
    /// use nalgebra::Vector4;
    /// let group = Ts3::new(0.1).unwrap();
    /// let g = group.on_subgroup(&Vector4::new(0.5, 0.5, -0.5, 0.5));
    /// let e = group.mul(&g, &group.identity());
    /// assert!((e.q - g.q).norm() < 1e-15 && (e.p - g.p).norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn mul(&self, g1: &Ts3Element<T>, g2: &Ts3Element<T>) -> Ts3Element<T> {
        let l = self.lambda;
        let q1m = qmat(&g1.q);
        let w2 = wmat(&g2.q);
        let q12 = q1m * g2.q;
        let p12 =
            q1m * g2.p + w2 * g1.p + q1m * lift(l, &g2.q) + w2 * lift(l, &g1.q) - lift(l, &q12);
        Ts3Element::new(q12, p12)
    }

    /// lem3 — the inverse `g⁻¹ = (q*, p*)` (conjugates); it does not depend on `λ`.
    /// # Examples
    /// ```
    /// use geosmc::Ts3;
    /// use nalgebra::Vector4;
    /// let group = Ts3::new(0.1).unwrap();
    /// let g = group.on_subgroup(&Vector4::new(0.5, 0.5, -0.5, 0.5));
    /// let e = group.mul(&g, &group.inv(&g));
    /// assert!((e.q - group.identity().q).norm() < 1e-15 && e.p.norm() < 1e-15);
    /// ```
    #[must_use]
    pub fn inv(&self, g: &Ts3Element<T>) -> Ts3Element<T> {
        Ts3Element::new(conj(&g.q), conj(&g.p))
    }

    /// eq:s — the sliding variable `s(g) = p + λ(q0 q − 1̄)`.
    /// # Examples
    /// ```
    /// use geosmc::Ts3;
    /// let group = Ts3::new(0.1).unwrap();
    /// assert_eq!(group.sliding_variable(&group.identity()), nalgebra::Vector4::zeros());
    /// ```
    #[must_use]
    pub fn sliding_variable(&self, g: &Ts3Element<T>) -> Vector4<T> {
        g.p + lift(self.lambda, &g.q)
    }

    /// eq:SubG — the element of the sliding subgroup H over `q`: `p = −λ(q0 q − 1̄)`, the
    /// unique `p` with `s(q, p) = 0`.
    /// # Examples
    /// ```
    /// use geosmc::Ts3;
    /// use nalgebra::Vector4;
    /// let group = Ts3::new(0.1).unwrap();
    /// let g = group.on_subgroup(&Vector4::new(0.5, 0.5, -0.5, 0.5));
    /// assert!(group.sliding_variable(&g).norm() < 1e-16);
    /// ```
    #[must_use]
    pub fn on_subgroup(&self, q: &Vector4<T>) -> Ts3Element<T> {
        Ts3Element::new(*q, -lift(self.lambda, q))
    }
}
