//! The 4-DOF Lagrangian model of rigid-body rotation (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau):
//! `D(q) q̈ + C(q, q̇) q̇ = τ̄` on the configuration manifold S³.

use nalgebra::{convert, Matrix4, RealField, Vector3, Vector4};

use crate::error::ParamError;
use crate::inertia::Inertia;
use crate::s3::{conj, hat, jmap, pure, qmat, qmul, vec_part};

/// eq:bTau — `τ̄ = ½ J(q) τ`, the body torque as a generalized force in ℝ⁴.
#[must_use]
pub fn tau_bar<T: RealField + Copy>(q: &Vector4<T>, tau: &Vector3<T>) -> Vector4<T> {
    jmap(q) * tau * convert::<f64, T>(0.5)
}

/// eq:bTau inverted — `τ = 2 Jᵀ(q) τ̄` (App. A, property 3 of J: `Jᵀ(q) J(q) = ‖q‖² I3`).
#[must_use]
pub fn tau_from_bar<T: RealField + Copy>(q: &Vector4<T>, tau_bar: &Vector4<T>) -> Vector3<T> {
    jmap(q).transpose() * tau_bar * convert::<f64, T>(2.0)
}

/// eq:KinQ inverted — the body angular velocity `ω = 2 Jᵀ(q) q̇` of a tangent `q̇`.
#[must_use]
pub fn body_rate<T: RealField + Copy>(q: &Vector4<T>, qdot: &Vector4<T>) -> Vector3<T> {
    jmap(q).transpose() * qdot * convert::<f64, T>(2.0)
}

/// The Lagrangian model: an inertia `M` and the virtual inertia `m0` (lem2 requires
/// `λmin(M) ≤ m0 ≤ λmax(M)`, checked by [`Lagrangian::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lagrangian<T: RealField + Copy> {
    /// The inertia `M` (of the body, or the controller's model `M̂` of it).
    pub inertia: Inertia<T>,
    /// The virtual inertia `m0`.
    pub m0: T,
}

impl<T: RealField + Copy> Lagrangian<T> {
    /// The model with inertia `M` and virtual inertia `m0 ∈ [λmin(M), λmax(M)]`.
    pub fn new(inertia: Inertia<T>, m0: T) -> Result<Self, ParamError> {
        let m0 = inertia.check_m0(m0)?;
        Ok(Self { inertia, m0 })
    }

    /// eq:Dq — `D(q) = J(q) M Jᵀ(q) + m0 q qᵀ`.
    #[must_use]
    pub fn d(&self, q: &Vector4<T>) -> Matrix4<T> {
        let j = jmap(q);
        j * self.inertia.matrix() * j.transpose() + q * q.transpose() * self.m0
    }

    /// eq:Cqqp (eq:Cveps) — `C(q, q̇; h) = −J(q) h^ Jᵀ(q) − D(q) Q(q̇) Qᵀ(q)`.
    ///
    /// For the plant `h = M ω` with `ω = 2 Jᵀ(q) q̇` ([`Lagrangian::c_plant`]); for the error
    /// model eq:ER-model `h = w_r` of eq:w.
    #[must_use]
    pub fn c(&self, q: &Vector4<T>, qdot: &Vector4<T>, h: &Vector3<T>) -> Matrix4<T> {
        let j = jmap(q);
        -(j * hat(h) * j.transpose()) - self.d(q) * qmat(qdot) * qmat(q).transpose()
    }

    /// eq:Cqqp with the plant's `h = M ω`, `ω = 2 Jᵀ(q) q̇`.
    #[must_use]
    pub fn c_plant(&self, q: &Vector4<T>, qdot: &Vector4<T>) -> Matrix4<T> {
        let h = self.inertia.matrix() * body_rate(q, qdot);
        self.c(q, qdot, &h)
    }

    /// eq:Dq applied to a vector without forming `D`:
    /// `D(q) x = J(q) M Jᵀ(q) x + m0 q (qᵀ x)`, with `Jᵀ(q) x = vec(q* ⊗ x)` and
    /// `J(q) y = q ⊗ [0, y]` (eq:J). About 60 flops instead of the 4×4 product's 200.
    #[must_use]
    pub fn d_mul(&self, q: &Vector4<T>, x: &Vector4<T>) -> Vector4<T> {
        let jt_x = vec_part(&qmul(&conj(q), x));
        qmul(q, &pure(&(self.inertia.matrix() * jt_x))) + q * (q.dot(x) * self.m0)
    }

    /// eq:Dq and eq:Cqqp applied to vectors without forming `D` or `C`:
    /// `D(q) a + C(q, q̇; h) b = D(q)(a − q̇ ⊗ (q* ⊗ b)) − J(q)(h × Jᵀ(q) b)`, since
    /// `C(q, q̇; h) b = −J(q) h^ Jᵀ(q) b − D(q) Q(q̇) Qᵀ(q) b` and `Q(q̇) Qᵀ(q) b = q̇ ⊗ (q* ⊗ b)`
    /// (eq:Q, `Qᵀ(q) = Q(q*)`), with `Jᵀ(q) b = vec(q* ⊗ b)` and `J(q) y = q ⊗ [0, y]`.
    #[must_use]
    pub fn d_mul_plus_c_mul(
        &self,
        q: &Vector4<T>,
        a: &Vector4<T>,
        qdot: &Vector4<T>,
        h: &Vector3<T>,
        b: &Vector4<T>,
    ) -> Vector4<T> {
        let qc_b = qmul(&conj(q), b);
        let gyro = qmul(q, &pure(&h.cross(&vec_part(&qc_b))));
        self.d_mul(q, &(a - qmul(qdot, &qc_b))) - gyro
    }

    /// eq:EL-model for the plant, solved for `q̈`: `h = M ω` with `ω = 2 Jᵀ(q) q̇`, and the
    /// body torque applied as `τ̄ = ½ J(q) τ` (eq:bTau).
    #[must_use]
    pub fn plant_qddot(&self, q: &Vector4<T>, qdot: &Vector4<T>, tau: &Vector3<T>) -> Vector4<T> {
        let h = self.inertia.matrix() * body_rate(q, qdot);
        self.qddot(q, qdot, &h, &tau_bar(q, tau))
    }

    /// eq:EL-model solved for `q̈ = D(q)⁻¹ (τ̄ − C(q, q̇; h) q̇)`.
    ///
    /// `D(q)` is solved by Cholesky (no allocation for a fixed size); where it is not
    /// positive definite (only for `q` far from S³) the result is NaN, never a panic.
    #[must_use]
    pub fn qddot(
        &self,
        q: &Vector4<T>,
        qdot: &Vector4<T>,
        h: &Vector3<T>,
        tau_bar: &Vector4<T>,
    ) -> Vector4<T> {
        let rhs = tau_bar - self.c(q, qdot, h) * qdot;
        match self.d(q).cholesky() {
            Some(ch) => ch.solve(&rhs),
            None => Vector4::repeat(T::zero() / T::zero()),
        }
    }
}
