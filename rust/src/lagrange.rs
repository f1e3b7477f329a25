//! The 4-DOF Lagrangian model of rigid-body rotation (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau):
//! `D(q) q̈ + C(q, q̇) q̇ = τ̄` on the configuration manifold S³.

use nalgebra::{Matrix4, RealField, SimdRealField, Vector3, Vector4, convert};

use crate::error::ParamError;
use crate::fixed::{add, cross, dot, mat_vec, scale, sub, tr_mat_vec};
use crate::inertia::Inertia;
use crate::lanes::{field, gather};
use crate::precision::{Cast, round};
use crate::s3::{conj, hat, jmap, pure, qmat, qmul, vec_part};

/// eq:bTau — `τ̄ = ½ J(q) τ`, the body torque as a generalized force in ℝ⁴.
///
/// # Examples
/// ```
/// use geosmc::lagrange::{tau_bar, tau_from_bar};
/// use nalgebra::{Vector3, Vector4};
/// let (q, tau) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, -0.2, 0.3));
/// assert!((tau_from_bar(&q, &tau_bar(&q, &tau)) - tau).norm() < 1e-15);
/// ```
#[must_use]
pub fn tau_bar<T: RealField + Copy>(q: &Vector4<T>, tau: &Vector3<T>) -> Vector4<T> {
    jmap(q) * tau * convert::<f64, T>(0.5)
}

/// eq:bTau inverted — `τ = 2 Jᵀ(q) τ̄` (App. A, property 3 of J: `Jᵀ(q) J(q) = ‖q‖² I3`).
///
/// # Examples
/// ```
/// use geosmc::lagrange::tau_from_bar;
/// use nalgebra::Vector4;
/// // The normal direction q of S³ carries no torque: Jᵀ(q) q = 0.
/// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
/// assert_eq!(tau_from_bar(&q, &q), nalgebra::Vector3::zeros());
/// ```
#[must_use]
#[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
pub fn tau_from_bar<T: SimdRealField + Copy>(q: &Vector4<T>, tau_bar: &Vector4<T>) -> Vector3<T> {
    scale(&tr_mat_vec(&jmap(q), tau_bar), convert::<f64, T>(2.0)) // 2 Jᵀ(q) τ̄
}

/// eq:KinQ inverted — the body angular velocity `ω = 2 Jᵀ(q) q̇` of a tangent `q̇`.
///
/// # Examples
/// ```
/// use geosmc::{lagrange::body_rate, plant::kinematics};
/// use nalgebra::{Vector3, Vector4};
/// let (q, w) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector3::new(0.1, -0.2, 0.3));
/// assert!((body_rate(&q, &kinematics(&q, &w)) - w).norm() < 1e-15);
/// ```
#[must_use]
pub fn body_rate<T: RealField + Copy>(q: &Vector4<T>, qdot: &Vector4<T>) -> Vector3<T> {
    jmap(q).transpose() * qdot * convert::<f64, T>(2.0)
}

/// The Lagrangian model: an inertia `M` and the virtual inertia `m0` (lem2 requires
/// `λmin(M) ≤ m0 ≤ λmax(M)`, checked by [`Lagrangian::new`]).
///
/// `m0` enters `D(q)` and `C(q, q̇)` only through `m0 q qᵀ`, which `τ = 2 Jᵀ(q) τ̄` annihilates
/// (`Jᵀ(q) q = 0`): it sets the bounds of lem2 but never acts on a body torque.
///
/// # Examples
/// ```
/// use geosmc::{Inertia, Lagrangian};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
/// let model = Lagrangian::new(m, 2.0)?;
/// // lem2: λmin(M) I ≤ D(q) ≤ λmax(M) I on S³.
/// let d = model.d(&Vector4::new(0.5, 0.5, -0.5, 0.5));
/// let e = d.symmetric_eigenvalues();
/// assert!(e.min() > 1.0 - 1e-12 && e.max() < 3.0 + 1e-12);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lagrangian<T: SimdRealField + Copy> {
    inertia: Inertia<T>,
    m0: T,
}

/// What the controllers read, at any width (lane `i` the model of run `i`).
impl<T: SimdRealField + Copy> Lagrangian<T> {
    /// `L` validated models side by side, lane `i` holding `lanes[i]`; `None` unless there
    /// is exactly one per lane.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, SimdValue};
    /// use simba::simd::AutoF64x2;
    /// let m = Inertia::new(Matrix3::<f64>::from_diagonal(&nalgebra::Vector3::new(1.0, 1.5, 2.0)))?;
    /// let (a, b) = (Lagrangian::new(m, 1.0)?, Lagrangian::new(m, 1.5)?);
    /// assert_eq!(Lagrangian::<AutoF64x2>::from_lanes(&[a, b]).unwrap().m0().extract(1), 1.5);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[Lagrangian<T::Element>]) -> Option<Self>
    where
        T::Element: RealField + Copy,
    {
        Some(Self {
            inertia: Inertia::from_lanes(&field::<T, _, _>(lanes, |l| l.inertia)?)?,
            m0: gather(|i| lanes[i].m0),
        })
    }
    /// The inertia `M` (of the body, or the controller's model `M̂` of it).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// assert_eq!(*Lagrangian::new(m, 1.0)?.inertia(), m);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    /// The virtual inertia `m0`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity() * 2.0)?;
    /// assert_eq!(Lagrangian::new(m, 2.0)?.m0(), 2.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn m0(&self) -> T {
        self.m0
    }

    /// eq:Dq applied to a vector without forming `D`:
    /// `D(q) x = J(q) M Jᵀ(q) x + m0 q (qᵀ x)`, with `Jᵀ(q) x = vec(q* ⊗ x)` and
    /// `J(q) y = q ⊗ [0, y]` (eq:J). About 60 flops instead of the 4×4 product's 200.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    /// let model = Lagrangian::new(Inertia::new(m)?, 2.0)?;
    /// let (q, x) = (Vector4::new(0.5, 0.5, -0.5, 0.5), Vector4::new(0.1, 0.2, -0.3, 0.4));
    /// assert!((model.d_mul(&q, &x) - model.d(&q) * x).norm() < 1e-14);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn d_mul(&self, q: &Vector4<T>, x: &Vector4<T>) -> Vector4<T> {
        let jt_x = vec_part(&qmul(&conj(q), x));
        // q ⊗ [0, M Jᵀ(q) x] + q (qᵀx m0)
        add(
            &qmul(q, &pure(&mat_vec(self.inertia.matrix(), &jt_x))),
            &scale(q, dot(q, x) * self.m0),
        )
    }

    /// eq:Dq and eq:Cqqp applied to vectors without forming `D` or `C`:
    /// `D(q) a + C(q, q̇; h) b = D(q)(a − q̇ ⊗ (q* ⊗ b)) − J(q)(h × Jᵀ(q) b)`, since
    /// `C(q, q̇; h) b = −J(q) h^ Jᵀ(q) b − D(q) Q(q̇) Qᵀ(q) b` and `Q(q̇) Qᵀ(q) b = q̇ ⊗ (q* ⊗ b)`
    /// (eq:Q, `Qᵀ(q) = Q(q*)`), with `Jᵀ(q) b = vec(q* ⊗ b)` and `J(q) y = q ⊗ [0, y]`.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    /// let model = Lagrangian::new(Inertia::new(m)?, 2.0)?;
    /// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
    /// let (a, b) = (Vector4::new(0.1, 0.2, -0.3, 0.4), Vector4::new(-0.2, 0.1, 0.0, 0.3));
    /// let qdot = Vector4::new(-0.05, 0.1, 0.0, 0.05);
    /// let h = Vector3::new(0.3, -0.1, 0.2);
    /// let full = model.d(&q) * a + model.c(&q, &qdot, &h) * b;
    /// assert!((model.d_mul_plus_c_mul(&q, &a, &qdot, &h, &b) - full).norm() < 1e-14);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn d_mul_plus_c_mul(
        &self,
        q: &Vector4<T>,
        a: &Vector4<T>,
        qdot: &Vector4<T>,
        h: &Vector3<T>,
        b: &Vector4<T>,
    ) -> Vector4<T> {
        let qc_b = qmul(&conj(q), b);
        let gyro = qmul(q, &pure(&cross(h, &vec_part(&qc_b))));
        sub(&self.d_mul(q, &sub(a, &qmul(qdot, &qc_b))), &gyro) // D(q)(a − q̇ ⊗ (q* ⊗ b)) − J(h × Jᵀb)
    }
}

/// Validation and the full matrices (scalar only).
impl<T: RealField + Copy> Lagrangian<T> {
    /// The model with inertia `M` and virtual inertia `m0 ∈ [λmin(M), λmax(M)]`.
    ///
    /// # Errors
    /// `m0` must be finite and lie in `[λmin(M), λmax(M)]` (lem2).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert!(Lagrangian::new(m, 1.0).is_ok());
    /// assert_eq!(Lagrangian::new(m, 5.0).unwrap_err().param, "m0");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, m0: T) -> Result<Self, ParamError> {
        let m0 = inertia.check_m0(m0)?;
        Ok(Self { inertia, m0 })
    }

    /// The model with `m0` clamped into `[λmin(M), λmax(M)]` (see [`Inertia::clamp_m0`]; a
    /// NaN gives `λmin`). Use [`Lagrangian::new`] to have an `m0` outside the range refused.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(Lagrangian::clamped(m, 6.0).m0(), 1.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn clamped(inertia: Inertia<T>, m0: T) -> Self {
        Self {
            inertia,
            m0: inertia.clamp_m0(m0),
        }
    }

    /// The same model with another inertia `M̂`, `m0` clamped into its range: how a
    /// controller is rebuilt with another model.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::Matrix3;
    /// let model = Lagrangian::new(Inertia::new(Matrix3::<f64>::identity() * 6.0)?, 6.0)?;
    /// let smaller = model.with_inertia(Inertia::new(Matrix3::identity() * 2.0)?);
    /// assert_eq!(smaller.m0(), 2.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        Self {
            inertia,
            m0: inertia.clamp_m0(self.m0),
        }
    }

    /// eq:Dq — `D(q) = J(q) M Jᵀ(q) + m0 q qᵀ`.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Matrix4, Vector4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::<f64>::identity())?, 1.0)?;
    /// // With M = I and m0 = 1, D(q) = J Jᵀ + q qᵀ = I4 on S³.
    /// let d = model.d(&Vector4::new(0.5, 0.5, -0.5, 0.5));
    /// assert!((d - Matrix4::identity()).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn d(&self, q: &Vector4<T>) -> Matrix4<T> {
        let j = jmap(q);
        j * self.inertia.matrix() * j.transpose() + q * q.transpose() * self.m0
    }

    /// eq:Cqqp (eq:Cveps) — `C(q, q̇; h) = −J(q) h^ Jᵀ(q) − D(q) Q(q̇) Qᵀ(q)`.
    ///
    /// For the plant `h = M ω` with `ω = 2 Jᵀ(q) q̇` ([`Lagrangian::c_plant`]); for the error
    /// model eq:ER-model `h = w_r` of eq:w.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian, plant::kinematics};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    /// let model = Lagrangian::new(Inertia::new(m)?, 2.0)?;
    /// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
    /// let qdot = kinematics(&q, &Vector3::new(0.1, -0.2, 0.3));
    /// // With the plant's h = M ω, C q̇ = model.c_plant(q, q̇) q̇.
    /// let h = m * geosmc::lagrange::body_rate(&q, &qdot);
    /// assert!((model.c(&q, &qdot, &h) - model.c_plant(&q, &qdot)).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn c(&self, q: &Vector4<T>, qdot: &Vector4<T>, h: &Vector3<T>) -> Matrix4<T> {
        let j = jmap(q);
        -(j * hat(h) * j.transpose()) - self.d(q) * qmat(qdot) * qmat(q).transpose()
    }

    /// eq:Cqqp with the plant's `h = M ω`, `ω = 2 Jᵀ(q) q̇`.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian, plant::kinematics};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::<f64>::identity())?, 1.0)?;
    /// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
    /// // At rest there are no Coriolis terms.
    /// assert_eq!(model.c_plant(&q, &Vector4::zeros()).norm(), 0.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn c_plant(&self, q: &Vector4<T>, qdot: &Vector4<T>) -> Matrix4<T> {
        let h = self.inertia.matrix() * body_rate(q, qdot);
        self.c(q, qdot, &h)
    }

    /// eq:EL-model for the plant, solved for `q̈`: `h = M ω` with `ω = 2 Jᵀ(q) q̇`, and the
    /// body torque applied as `τ̄ = ½ J(q) τ` (eq:bTau).
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::<f64>::identity())?, 1.0)?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// // From rest at 1̄, a torque τ gives q̈ = ½ J(1̄) M⁻¹ τ = [0, τ/2].
    /// let qdd = model.plant_qddot(&q, &Vector4::zeros(), &Vector3::new(0.2, 0.0, 0.0));
    /// assert!((qdd - Vector4::new(0.0, 0.1, 0.0, 0.0)).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn plant_qddot(&self, q: &Vector4<T>, qdot: &Vector4<T>, tau: &Vector3<T>) -> Vector4<T> {
        let h = self.inertia.matrix() * body_rate(q, qdot);
        self.qddot(q, qdot, &h, &tau_bar(q, tau))
    }

    /// eq:EL-model solved for `q̈ = D(q)⁻¹ (τ̄ − C(q, q̇; h) q̇)`.
    ///
    /// `D(q)` is solved by Cholesky (no allocation for a fixed size); where it is not
    /// positive definite (only for `q` far from S³) the result is NaN, never a panic.
    /// # Examples
    /// ```
    /// use geosmc::{Inertia, Lagrangian};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let model = Lagrangian::new(Inertia::new(Matrix3::<f64>::identity())?, 1.0)?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let tau_bar = Vector4::new(0.0, 0.1, 0.0, 0.0);
    /// let qdd = model.qddot(&q, &Vector4::zeros(), &Vector3::zeros(), &tau_bar);
    /// assert!((qdd - tau_bar).norm() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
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

impl<T: RealField + Copy> Cast for Lagrangian<T> {
    type In<U: RealField + Copy> = Lagrangian<U>;

    fn cast<U: RealField + Copy>(&self) -> Lagrangian<U> {
        Lagrangian {
            inertia: self.inertia.cast(),
            m0: round(self.m0),
        }
    }
}

impl<W: SimdRealField + Copy> crate::lanes::Packed for Lagrangian<W>
where
    W::Element: RealField + Copy,
{
    type Lane = Lagrangian<W::Element>;

    fn from_lanes(lanes: &[Lagrangian<W::Element>]) -> Option<Self> {
        Lagrangian::from_lanes(lanes)
    }
}

/// A law's model: `M̂` and `m0`, rebuilt with another `M̂` by [`Lagrangian::with_inertia`].
impl<T: RealField + Copy> crate::controllers::params::Model<T> for Lagrangian<T> {
    fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    fn with_inertia(&self, inertia: Inertia<T>) -> Self {
        Lagrangian::with_inertia(self, inertia)
    }
}

/// A law's model as its parameter `m0`: given, it is checked against the model's `M̂`
/// ([`Lagrangian::new`], lem2).
impl<T: RealField + Copy> crate::controllers::params::Field<T> for Lagrangian<T> {
    const KIND: crate::controllers::params::Kind = crate::controllers::params::Kind::Real;

    fn value(&self) -> Option<crate::Value<T>> {
        Some(crate::Value::Scalar(self.m0))
    }

    fn with_value(&self, value: crate::Value<T>, name: &'static str) -> Result<Self, ParamError> {
        match value {
            crate::Value::Scalar(m0) => Lagrangian::new(self.inertia, m0),
            _ => Err(ParamError::new(name, crate::error::Rule::WrongKind)),
        }
    }
}
