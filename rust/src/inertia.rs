//! The inertia tensor `M = Mᵀ > 0` of the rigid body (eq:DynB), validated once.

use nalgebra::{convert, Matrix3, Matrix4, RealField, SymmetricEigen};

use crate::error::ParamError;

/// The eigenvalues of a symmetric 3×3 matrix in ascending order, by nalgebra's symmetric
/// QR iteration with a bounded number of sweeps (`try_new`: it returns `None` instead of
/// looping or panicking). The matrix is scaled by its largest entry first so that huge or
/// tiny entries do not overflow. A closed-form (trigonometric) solution was tried first and
/// dropped: `acos` is ill-conditioned for nearly equal eigenvalues (5e-8 relative error).
#[must_use]
pub fn symmetric_eigenvalues<T: RealField + Copy>(a: &Matrix3<T>) -> Option<[T; 3]> {
    let big = a.iter().fold(T::zero(), |m, v| m.max(v.abs()));
    if !big.is_finite() {
        return None;
    }
    if big == T::zero() {
        return Some([T::zero(); 3]);
    }
    let eig = SymmetricEigen::try_new(a / big, T::default_epsilon(), 256)?;
    let mut e = [eig.eigenvalues[0], eig.eigenvalues[1], eig.eigenvalues[2]];
    // Ascending order (three elements: a small sorting network).
    for (i, j) in [(0, 1), (1, 2), (0, 1)] {
        if e[i] > e[j] {
            e.swap(i, j);
        }
    }
    Some(e.map(|x| x * big))
}

/// The validated inertia tensor `M`, with `M⁻¹`, `λmin(M)` and `λmax(M)` computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: RealField + Copy> {
    m: Matrix3<T>,
    m_inv: Matrix3<T>,
    lambda_min: T,
    lambda_max: T,
}

impl<T: RealField + Copy> Inertia<T> {
    /// Validates `M`: every entry finite, symmetric to within `√ε · max|Mij|` (then
    /// symmetrized exactly), and positive definite (`λmin(M) > 0`).
    pub fn new(m: Matrix3<T>) -> Result<Self, ParamError> {
        if m.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::NotFinite);
        }
        let big = m.iter().fold(T::zero(), |a, v| a.max(v.abs()));
        let tol = T::default_epsilon().sqrt() * big;
        if (m - m.transpose()).iter().any(|v| v.abs() > tol) {
            return Err(ParamError::NotSymmetric);
        }
        let m = (m + m.transpose()) * convert::<f64, T>(0.5);
        let [lambda_min, _, lambda_max] =
            symmetric_eigenvalues(&m).ok_or(ParamError::NotPositiveDefinite)?;
        // Positive definite, and well enough conditioned that M⁻¹ exists in this precision.
        // Written as a negated `>` so that a NaN eigenvalue is refused too.
        let floor = lambda_max * T::default_epsilon() * convert(16.0);
        if lambda_min.partial_cmp(&floor) != Some(core::cmp::Ordering::Greater) {
            return Err(ParamError::NotPositiveDefinite);
        }
        let m_inv = m.try_inverse().ok_or(ParamError::NotPositiveDefinite)?;
        Ok(Self {
            m,
            m_inv,
            lambda_min,
            lambda_max,
        })
    }

    /// `M`.
    #[must_use]
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.m
    }

    /// `M⁻¹`.
    #[must_use]
    pub fn inverse(&self) -> &Matrix3<T> {
        &self.m_inv
    }

    /// `λmin(M)`.
    #[must_use]
    pub fn lambda_min(&self) -> T {
        self.lambda_min
    }

    /// `λmax(M)`.
    #[must_use]
    pub fn lambda_max(&self) -> T {
        self.lambda_max
    }

    /// `M` scaled by a positive factor `k` (the uncertain model `M̂ = k M`).
    pub fn scaled(&self, k: T) -> Result<Self, ParamError> {
        Self::new(self.m * k)
    }

    /// Checks `λmin(M) ≤ m0 ≤ λmax(M)` (lem2), to within round-off of the eigenvalues.
    pub fn check_m0(&self, m0: T) -> Result<T, ParamError> {
        if !m0.is_finite() {
            return Err(ParamError::NotFinite);
        }
        let slack = T::default_epsilon() * convert(1e3);
        if m0 < self.lambda_min * (T::one() - slack) || m0 > self.lambda_max * (T::one() + slack) {
            return Err(ParamError::M0OutOfRange);
        }
        Ok(m0)
    }
}

/// Checks that a 4×4 gain (`K_r`, `K_s`, `Λ`) is finite, symmetric and positive definite
/// (by Cholesky, which needs no allocation for a fixed size); returns it symmetrized.
pub fn check_gain4<T: RealField + Copy>(k: &Matrix4<T>) -> Result<Matrix4<T>, ParamError> {
    if k.iter().any(|v| !v.is_finite()) {
        return Err(ParamError::NotFinite);
    }
    let big = k.iter().fold(T::zero(), |a, v| a.max(v.abs()));
    let tol = T::default_epsilon().sqrt() * big;
    if (k - k.transpose()).iter().any(|v| v.abs() > tol) {
        return Err(ParamError::NotSymmetric);
    }
    let k = (k + k.transpose()) * convert::<f64, T>(0.5);
    if big == T::zero() || k.cholesky().is_none() {
        return Err(ParamError::NotPositiveDefinite);
    }
    Ok(k)
}
