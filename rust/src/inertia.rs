//! The inertia tensor `M = Mᵀ > 0` of the rigid body (eq:DynB), validated once.

use nalgebra::{Matrix3, RealField, SMatrix, Scalar, SimdRealField, SymmetricEigen, convert};

use crate::error::{ParamError, Rule, finite};
use crate::precision::{Cast, round};

/// The eigenvalues of a symmetric 3×3 matrix in ascending order, by nalgebra's symmetric
/// QR iteration with a bounded number of sweeps (`try_new`: it returns `None` instead of
/// looping or panicking). The matrix is scaled by its largest entry first so that huge or
/// tiny entries do not overflow. A closed-form (trigonometric) solution was tried first and
/// dropped: `acos` is ill-conditioned for nearly equal eigenvalues (5e-8 relative error).
///
/// # Examples
/// ```
/// use geosmc::inertia::symmetric_eigenvalues;
/// let a = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(3.0, 1.0, 2.0));
/// assert_eq!(symmetric_eigenvalues(&a), Some([1.0, 2.0, 3.0]));
/// ```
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

/// `(A + Aᵀ)/2`, without overflow for entries near the largest float, and `A` itself
/// (bit for bit) when it is already symmetric.
fn symmetrized<T: RealField + Copy, const N: usize>(a: &SMatrix<T, N, N>) -> SMatrix<T, N, N> {
    let at = a.transpose();
    if *a == at {
        return *a;
    }
    let half: T = convert(0.5);
    a * half + at * half
}

/// The validated inertia tensor `M`, with `M⁻¹`, `λmin(M)` and `λmax(M)` computed once.
///
/// # Examples
/// ```
/// use geosmc::Inertia;
/// let m = Inertia::new(nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 2.0, 3.0)))?;
/// assert_eq!((m.lambda_min(), m.lambda_max()), (1.0, 3.0));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia<T: Scalar + Copy> {
    m: Matrix3<T>,
    m_inv: Matrix3<T>,
    lambda_min: T,
    lambda_max: T,
}

impl<T: RealField + Copy> Cast for Inertia<T> {
    type In<U: RealField + Copy> = Inertia<U>;

    /// `M`, `M⁻¹`, `λmin` and `λmax`, each rounded (not recomputed).
    fn cast<U: RealField + Copy>(&self) -> Inertia<U> {
        Inertia {
            m: self.m.map(round),
            m_inv: self.m_inv.map(round),
            lambda_min: round(self.lambda_min),
            lambda_max: round(self.lambda_max),
        }
    }
}

impl<T: RealField + Copy> Inertia<T> {
    /// Refuses this inertia, named `name`, if `M`, `M⁻¹` or an eigenvalue rounds to 0 or ∞
    /// in `U` ([`kept`](crate::precision::kept); `M⁻¹` is rounded, not recomputed, so a tiny
    /// `M` whose inverse overflows `U` is refused here).
    ///
    /// # Errors
    /// [`Rule::Rounds`] naming `name`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// assert!(Inertia::new(Matrix3::<f64>::identity() * 6.0)?.check_cast::<f32>("inertia").is_ok());
    /// // 1e-40 is a float32 (a subnormal), but its inverse 1e40 is not.
    /// let tiny = Inertia::new(Matrix3::<f64>::identity() * 1e-40)?;
    /// assert_eq!(tiny.check_cast::<f32>("inertia").unwrap_err().to_string(), "inertia: rounds to ∞ in float32");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn check_cast<U: RealField + Copy>(&self, name: &'static str) -> Result<(), ParamError> {
        use crate::precision::kept;
        kept::<T, U>(name, self.m.as_slice())?;
        kept::<T, U>(name, self.m_inv.as_slice())?;
        kept::<T, U>(name, &[self.lambda_min])?;
        kept::<T, U>(name, &[self.lambda_max])
    }
}

/// What the equations read, at any width: a scalar inertia, or `L` inertias side by side in
/// SIMD lanes (the batch engine).
impl<T: SimdRealField + Copy> Inertia<T> {
    /// `M`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// assert_eq!(*Inertia::new(Matrix3::<f64>::identity())?.matrix(), Matrix3::identity());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn matrix(&self) -> &Matrix3<T> {
        &self.m
    }

    /// `M⁻¹`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity() * 2.0)?;
    /// assert_eq!(*m.inverse(), Matrix3::identity() * 0.5);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn inverse(&self) -> &Matrix3<T> {
        &self.m_inv
    }

    /// `L` validated inertias side by side, lane `i` holding `lanes[i]`: the batch engine's
    /// model, built only from checked scalar inertias (nothing is validated at width `L`).
    /// `None` unless there is exactly one inertia per lane.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::{Matrix3, SimdValue};
    /// use simba::simd::AutoF64x2;
    /// let (a, b) = (Inertia::new(Matrix3::<f64>::identity())?, Inertia::new(Matrix3::identity() * 2.0)?);
    /// let both = Inertia::<AutoF64x2>::from_lanes(&[a, b]).unwrap();
    /// assert_eq!(both.matrix()[(0, 0)].extract(1), 2.0);
    /// assert!(Inertia::<AutoF64x2>::from_lanes(&[a]).is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn from_lanes(lanes: &[Inertia<T::Element>]) -> Option<Self>
    where
        T::Element: Scalar + Copy,
    {
        let first = lanes.first().filter(|_| lanes.len() == T::LANES)?;
        let mut out = Self {
            m: first.m.map(T::splat),
            m_inv: first.m_inv.map(T::splat),
            lambda_min: T::splat(first.lambda_min),
            lambda_max: T::splat(first.lambda_max),
        };
        for (lane, inertia) in lanes.iter().enumerate() {
            for k in 0..9 {
                out.m[k].replace(lane, inertia.m[k]);
                out.m_inv[k].replace(lane, inertia.m_inv[k]);
            }
            out.lambda_min.replace(lane, inertia.lambda_min);
            out.lambda_max.replace(lane, inertia.lambda_max);
        }
        Some(out)
    }
}

impl<T: RealField + Copy> Inertia<T> {
    /// Validates `M`: every entry finite, symmetric to within `√ε · max|Mij|` (then
    /// symmetrized exactly), positive definite (`λmin(M) > 0`), a rigid body's (the principal
    /// moments satisfy the triangle inequality `λ3 ≤ λ1 + λ2`, to `√ε` relative: a flat plate
    /// has equality), and invertible in this precision.
    ///
    /// # Errors
    /// A [`ParamError`] naming `inertia`: not finite, not symmetric, not positive definite
    /// (which includes a condition number beyond `1/(16ε)`), not a rigid body's
    /// ([`Rule::NotARigidBody`]), or so small that `M⁻¹` overflows.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{error::Rule, Inertia};
    /// use nalgebra::Matrix3;
    /// assert!(Inertia::new(Matrix3::<f64>::identity()).is_ok());
    /// let e = Inertia::new(-Matrix3::<f64>::identity()).unwrap_err();
    /// assert_eq!((e.param, e.rule), ("inertia", Rule::NotPositiveDefinite));
    /// // diag(1, 1, 3) is positive definite, but no body has it (3 > 1 + 1); a flat plate,
    /// // diag(1, 2, 3), and a tiny but well-conditioned inertia are fine.
    /// let rod = Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 1.0, 3.0));
    /// assert!(matches!(Inertia::new(rod).unwrap_err().rule, Rule::NotARigidBody { .. }));
    /// assert!(Inertia::new(Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, 2.0, 3.0))).is_ok());
    /// assert_eq!(Inertia::new(Matrix3::<f64>::identity() * 1e-200)?.inverse()[(0, 0)], 1e200);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(m: Matrix3<T>) -> Result<Self, ParamError> {
        const P: &str = "inertia";
        let pd = ParamError::new(P, Rule::NotPositiveDefinite);
        if m.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new(P, Rule::NotFinite));
        }
        let big = m.iter().fold(T::zero(), |a, v| a.max(v.abs()));
        let tol = T::default_epsilon().sqrt() * big;
        if (m - m.transpose()).iter().any(|v| v.abs() > tol) {
            return Err(ParamError::new(P, Rule::NotSymmetric));
        }
        let m = symmetrized(&m);
        let [lambda_min, lambda_mid, lambda_max] = symmetric_eigenvalues(&m).ok_or(pd)?;
        // Positive definite, and well enough conditioned that M⁻¹ exists in this precision.
        // Written as a negated `>` so that a NaN eigenvalue is refused too.
        let floor = lambda_max * T::default_epsilon() * convert(16.0);
        if lambda_min.partial_cmp(&floor) != Some(core::cmp::Ordering::Greater) {
            return Err(pd);
        }
        // λ3 ≤ λ1 + λ2: each principal moment is ∫(r² − x_i²) dm, so any two sum to at least
        // the third (equality for a planar body).
        let slack = T::default_epsilon().sqrt() * lambda_max;
        if lambda_max > lambda_min + lambda_mid + slack {
            let f = |x: T| x.to_subset().unwrap_or(f64::NAN);
            return Err(ParamError::new(
                P,
                Rule::NotARigidBody {
                    moments: [f(lambda_min), f(lambda_mid), f(lambda_max)],
                },
            ));
        }
        // Inverted at unit scale, so that a tiny but well-conditioned M (1e-200 I) does not
        // underflow its determinant; refused only if M⁻¹ itself overflows.
        let m_inv = (m / lambda_max).try_inverse().ok_or(pd)? / lambda_max;
        if m_inv.iter().any(|v| !v.is_finite()) {
            return Err(ParamError::new(P, Rule::InverseOverflows));
        }
        Ok(Self {
            m,
            m_inv,
            lambda_min,
            lambda_max,
        })
    }

    /// `λmin(M)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(4.0, 2.0, 3.0)))?;
    /// assert_eq!(m.lambda_min(), 2.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn lambda_min(&self) -> T {
        self.lambda_min
    }

    /// `λmax(M)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(4.0, 2.0, 3.0)))?;
    /// assert_eq!(m.lambda_max(), 4.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn lambda_max(&self) -> T {
        self.lambda_max
    }

    /// `M` scaled by a positive factor `k` (the uncertain model `M̂ = k M`).
    ///
    /// # Errors
    /// `inertia_scale` must be positive and finite, and `k M` a valid inertia (it can
    /// overflow).
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(m.scaled(1.3)?.lambda_max(), 1.3);
    /// assert_eq!(m.scaled(0.0).unwrap_err().param, "inertia_scale");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn scaled(&self, k: T) -> Result<Self, ParamError> {
        let k = crate::error::positive(k, "inertia_scale")?;
        Self::new(self.m * k).map_err(|e| e.named("inertia_scale"))
    }

    /// Checks `λmin(M) ≤ m0 ≤ λmax(M)` (lem2), to within round-off of the eigenvalues.
    ///
    /// # Errors
    /// `m0` must be finite and in the range; the error carries the range.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
    /// assert_eq!(m.check_m0(2.5), Ok(2.5));
    /// assert_eq!(
    ///     m.check_m0(6.0).unwrap_err().to_string(),
    ///     "m0: must lie in [lambda_min(M), lambda_max(M)] = [1.000000, 3.000000] (lem2), got 6"
    /// );
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn check_m0(&self, m0: T) -> Result<T, ParamError> {
        let m0 = finite(m0, "m0")?;
        let slack = T::default_epsilon() * convert(1e3);
        if m0 < self.lambda_min * (T::one() - slack) || m0 > self.lambda_max * (T::one() + slack) {
            let bound = |x: T| x.to_subset().unwrap_or(f64::NAN);
            let rule = Rule::M0OutOfRange {
                lo: bound(self.lambda_min),
                hi: bound(self.lambda_max),
            };
            return Err(ParamError::new("m0", rule).got(bound(m0)));
        }
        Ok(m0)
    }

    /// `m0` clamped into `[λmin(M), λmax(M)]`: the virtual inertia kept valid when a
    /// controller is rebuilt with another model `M̂` (m0 does not act on the torque, see
    /// [`Lagrangian`](crate::Lagrangian)). A NaN `m0` gives `λmin`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Inertia;
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)))?;
    /// assert_eq!((m.clamp_m0(6.0), m.clamp_m0(2.0), m.clamp_m0(0.5)), (3.0, 2.0, 1.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn clamp_m0(&self, m0: T) -> T {
        if m0 >= self.lambda_max {
            self.lambda_max
        } else if m0 >= self.lambda_min {
            m0
        } else {
            self.lambda_min
        }
    }
}

/// Checks that a square gain (`K_r`, `K_s`, `Λ` in 4×4; 3×3 gains of other laws) is finite,
/// symmetric to within `√ε · max|Kij|` and positive definite (by Cholesky, which needs no
/// allocation for a fixed size); returns it symmetrized.
///
/// # Errors
/// A [`ParamError`] naming `param`.
///
/// # Examples
/// ```
/// use geosmc::inertia::check_gain;
/// use nalgebra::Matrix4;
/// assert!(check_gain((Matrix4::<f64>::identity() * 3.0), "k_r").is_ok());
/// assert_eq!(check_gain(Matrix4::<f64>::zeros(), "k_r").unwrap_err().param, "k_r");
/// ```
pub fn check_gain<T: RealField + Copy, const N: usize>(
    k: SMatrix<T, N, N>,
    param: &'static str,
) -> Result<SMatrix<T, N, N>, ParamError> {
    if k.iter().any(|v| !v.is_finite()) {
        return Err(ParamError::new(param, Rule::NotFinite));
    }
    let big = k.iter().fold(T::zero(), |a, v| a.max(v.abs()));
    let tol = T::default_epsilon().sqrt() * big;
    if (k - k.transpose()).iter().any(|v| v.abs() > tol) {
        return Err(ParamError::new(param, Rule::NotSymmetric));
    }
    let k = symmetrized(&k);
    if big == T::zero() || k.cholesky().is_none() {
        return Err(ParamError::new(param, Rule::NotPositiveDefinite));
    }
    Ok(k)
}

impl<W: SimdRealField + Copy> crate::lanes::Packed for Inertia<W>
where
    W::Element: Scalar + Copy,
{
    type Lane = Inertia<W::Element>;

    fn from_lanes(lanes: &[Inertia<W::Element>]) -> Option<Self> {
        Inertia::from_lanes(lanes)
    }
}
