//! The multiplicative extended Kalman filter (MEKF) of attitude and gyro bias: Lefferts,
//! Markley & Shuster, J. Guidance 5(5), 1982; Markley & Crassidis, *Fundamentals of
//! Spacecraft Attitude Determination and Control* (2014), ch. 6.
//!
//! The global estimate is `(q̂, b̂)`. The filter's state is the error `x = (δϑ, δb)`,
//! `q = q̂ ⊗ δq(δϑ)` (a body-frame rotation vector) and `b = b̂ + δb`, with covariance
//! `P` (6×6). With `ω̂ = ω_m − b̂` the error obeys `δϑ̇ = −[ω̂×] δϑ − δb − η_v`,
//! `δḃ = η_u`, so over a step `Δt` with `ω̂` held:
//!
//! - `q̂ ← q̂ ⊗ exp(ω̂ Δt)` (the exact rotation for a constant rate);
//! - `P ← Φ P Φᵀ + Q` with `Φ = [[A, B], [0, I]]`,
//!   `A = I − [ω̂×] sin θ/ω + [ω̂×]² (1 − cos θ)/ω²`,
//!   `B = [ω̂×] (1 − cos θ)/ω² − I Δt − [ω̂×]² (θ − sin θ)/ω³` (`ω = ‖ω̂‖`, `θ = ω Δt`), and
//!   `Q = [[(σ_v² Δt + σ_u² Δt³/3) I, −(σ_u² Δt²/2) I], [−(σ_u² Δt²/2) I, σ_u² Δt I]]`.
//!
//! Only the blocks are multiplied: `Φ P Φᵀ` is four 3×3 products for `AP₁₁ + BP₁₂ᵀ` and
//! `AP₁₂ + BP₂₂`, and two for the new `P₁₁`, with only its upper triangle formed.
//!
//! An attitude measurement `q_m = q ⊗ exp(v)`, `v ~ N(0, R)`, taken at the time of a
//! [`Mekf::capture`] and applied later by [`Mekf::update`] (a star tracker's latency),
//! measures the error at its own time: `y = log(q̂_c⁻¹ ⊗ q_m) = H x_c + v`, `H = [I 0]`.
//! The filter keeps the cross-covariance `C = Φ_acc P_c Hᵀ` of the present error with the
//! error at capture (propagated with every step since), so the update is exact for the
//! delayed measurement: `S = H P_c Hᵀ + R`, `K = C S⁻¹`, `x = K y`, and
//! `P ← P − K Cᵀ − C Kᵀ + K S Kᵀ`. This is the Joseph form `[I −K] Σ [I −K]ᵀ` of the
//! joint covariance `Σ` of the present error and the measurement; with no latency `C = P Hᵀ`
//! and it is `(I − KH) P (I − KH)ᵀ + K R Kᵀ` term by term. The reset then moves the error
//! into the estimate, `q̂ ← q̂ ⊗ exp(δϑ)`, `b̂ ← b̂ + δb`. `P` is kept symmetric by
//! construction (upper triangle, mirrored).

use nalgebra::{Matrix3, Matrix6, Matrix6x3, RealField, Vector3, Vector4, convert};

use crate::s3::{conj, exp, log, qmul};

/// The state the filter keeps at an attitude measurement's time, until it arrives.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Capture<T: RealField + Copy> {
    /// `q̂` at the capture.
    q: Vector4<T>,
    /// `H P_c Hᵀ`, the attitude block of `P` at the capture.
    s: Matrix3<T>,
    /// `C = Φ_acc P_c Hᵀ`: the present error's covariance with the error at capture.
    c: Matrix6x3<T>,
}

/// What an update did: the innovation `y` and its normalized square `yᵀ S⁻¹ y` (the NIS,
/// χ² with 3 degrees of freedom for a consistent filter).
///
/// # Examples
/// ```
/// use geosmc::estimation::Mekf;
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), 1e-3, 1e-4, 0.0, 0.0);
/// // A measurement 1σ off along x of S = P + R = 2e-6 I: NIS 1.
/// let q_m = geosmc::s3::exp(&Vector3::new(2e-6f64.sqrt(), 0.0, 0.0));
/// let inn = f.update(&q_m, &(Matrix3::identity() * 1e-6)).unwrap();
/// assert!((inn.nis - 1.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Innovation<T> {
    /// `y = log(q̂_c⁻¹ ⊗ q_m)` (rad).
    pub y: Vector3<T>,
    /// `yᵀ S⁻¹ y`.
    pub nis: T,
}

/// A MEKF of attitude and gyro bias (the module's equations). Nothing allocates; every
/// operation is a fixed number of small products.
///
/// # Examples
/// ```
/// use geosmc::estimation::Mekf;
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), 1e-2, 1e-3, 1e-5, 1e-8);
/// for _ in 0..100 {
///     f.propagate(&Vector3::new(0.0, 0.0, 0.1), 0.01);
/// }
/// // A perfect star tracker at the true attitude (0.1 rad about z) and a tiny R.
/// let truth = geosmc::s3::exp(&Vector3::new(0.0, 0.0, 0.1));
/// let inn = f.update(&truth, &(Matrix3::identity() * 1e-12)).unwrap();
/// assert!(inn.y.norm() < 1e-12);
/// assert!(f.sigma_attitude().max() < 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mekf<T: RealField + Copy> {
    q: Vector4<T>,
    b: Vector3<T>,
    p: Matrix6<T>,
    sigma_v: T,
    sigma_u: T,
    capture: Option<Capture<T>>,
}

impl<T: RealField + Copy> Mekf<T> {
    /// A filter at the estimate `(q̂₀, b̂₀)` with `P₀ = diag(σ_ϑ² I, σ_b² I)`, for a gyro of
    /// angle random walk `σ_v` and rate random walk `σ_u` (see
    /// [`Gyro`](crate::sensors::Gyro)). `q̂₀` is used as given (a unit quaternion).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.sigma_attitude(), Vector3::repeat(1e-2));
    /// ```
    #[must_use]
    pub fn new(
        q0: Vector4<T>,
        b0: Vector3<T>,
        attitude_sigma: T,
        bias_sigma: T,
        sigma_v: T,
        sigma_u: T,
    ) -> Self {
        let mut p = Matrix6::zeros();
        for i in 0..3 {
            p[(i, i)] = attitude_sigma * attitude_sigma;
            p[(i + 3, i + 3)] = bias_sigma * bias_sigma;
        }
        Self {
            q: q0,
            b: b0,
            p,
            sigma_v,
            sigma_u,
            capture: None,
        }
    }

    /// The attitude estimate `q̂`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.attitude(), Vector4::new(1.0, 0.0, 0.0, 0.0));
    /// ```
    #[must_use]
    pub fn attitude(&self) -> Vector4<T> {
        self.q
    }

    /// The bias estimate `b̂` (rad/s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.bias()[0], 1e-3);
    /// ```
    #[must_use]
    pub fn bias(&self) -> Vector3<T> {
        self.b
    }

    /// The error covariance `P` of `(δϑ, δb)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.covariance()[(3, 3)], 1e-6);
    /// ```
    #[must_use]
    pub fn covariance(&self) -> Matrix6<T> {
        self.p
    }

    /// The rate estimate `ω̂ = ω_m − b̂` for a gyro measurement `ω_m`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.rate(&Vector3::new(1e-3, 0.2, 0.0)), Vector3::new(0.0, 0.2, 0.0));
    /// ```
    #[must_use]
    pub fn rate(&self, omega_m: &Vector3<T>) -> Vector3<T> {
        omega_m - self.b
    }

    /// The 1σ attitude errors `√P_ii`, `i = 0, 1, 2` (rad).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.sigma_attitude()[2], 1e-2);
    /// ```
    #[must_use]
    pub fn sigma_attitude(&self) -> Vector3<T> {
        Vector3::new(self.p[(0, 0)], self.p[(1, 1)], self.p[(2, 2)]).map(|v| v.sqrt())
    }

    /// The 1σ bias errors `√P_ii`, `i = 3, 4, 5` (rad/s).
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// assert_eq!(f.sigma_bias()[1], 1e-3);
    /// ```
    #[must_use]
    pub fn sigma_bias(&self) -> Vector3<T> {
        Vector3::new(self.p[(3, 3)], self.p[(4, 4)], self.p[(5, 5)]).map(|v| v.sqrt())
    }

    /// Advances the estimate and its covariance over `dt` with the gyro's `ω_m` held (the
    /// module's `Φ` and `Q`; Markley & Crassidis 2014, ch. 6). A pending capture's
    /// cross-covariance is carried along, `C ← Φ C`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// f.propagate(&Vector3::new(1e-3, 0.0, 0.1), 0.01); // ω̂ = (0, 0, 0.1)
    /// let z = f.attitude();
    /// assert!((z[3] - (0.0005f64).sin()).abs() < 1e-15); // half of 1 mrad about z
    /// assert!(f.sigma_attitude()[0] > 1e-2); // the error grows
    /// ```
    pub fn propagate(&mut self, omega_m: &Vector3<T>, dt: T) {
        let w = omega_m - self.b;
        let omega = w.norm();
        if let Some(q) = renormalize(&qmul(&self.q, &increment(&w, omega, dt))) {
            self.q = q;
        }
        let (a, b) = blocks(&w, omega, dt);
        let (p11, p12, p22) = (
            block(&self.p, 0, 0),
            block(&self.p, 0, 3),
            block(&self.p, 3, 3),
        );
        // Φ P = [[A P₁₁ + B P₁₂ᵀ, A P₁₂ + B P₂₂], [P₁₂ᵀ, P₂₂]].
        let x = a * p11 + b * p12.transpose();
        let y = a * p12 + b * p22;
        let (v, u) = (self.sigma_v * self.sigma_v, self.sigma_u * self.sigma_u);
        let dt2 = dt * dt;
        let q11 = v * dt + u * dt2 * dt / convert(3.0);
        let q12 = -(u * dt2 / convert(2.0));
        let q22 = u * dt;
        for i in 0..3 {
            for j in i..3 {
                // (Φ P Φᵀ)₁₁ = X Aᵀ + Y Bᵀ, upper triangle.
                let mut s = x[(i, 0)] * a[(j, 0)] + x[(i, 1)] * a[(j, 1)] + x[(i, 2)] * a[(j, 2)];
                s += y[(i, 0)] * b[(j, 0)] + y[(i, 1)] * b[(j, 1)] + y[(i, 2)] * b[(j, 2)];
                if i == j {
                    s += q11;
                }
                self.p[(i, j)] = s;
                self.p[(j, i)] = s;
                let d = p22[(i, j)] + if i == j { q22 } else { T::zero() };
                self.p[(i + 3, j + 3)] = d;
                self.p[(j + 3, i + 3)] = d;
            }
            for j in 0..3 {
                let c = y[(i, j)] + if i == j { q12 } else { T::zero() };
                self.p[(i, j + 3)] = c;
                self.p[(j + 3, i)] = c;
            }
        }
        if let Some(cap) = &mut self.capture {
            // C ← Φ C: the attitude rows A C₁ + B C₂, the bias rows unchanged.
            let c1 = Matrix3::from_fn(|i, j| cap.c[(i, j)]);
            let c2 = Matrix3::from_fn(|i, j| cap.c[(i + 3, j)]);
            cap.c
                .fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(a * c1 + b * c2));
        }
    }

    /// Marks the time of an attitude measurement that [`update`](Self::update) will apply
    /// later (a latency): the filter keeps `q̂` and the covariances at this time. A capture
    /// not yet applied is replaced.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// f.capture(); // the exposure now ...
    /// f.propagate(&Vector3::new(1e-3, 0.0, 0.0), 0.01);
    /// let q_m = Vector4::new(1.0, 0.0, 0.0, 0.0); // ... measured at that time
    /// assert!(f.update(&q_m, &(Matrix3::identity() * 1e-10)).is_some());
    /// assert!(f.sigma_attitude()[0] < 1e-4);
    /// ```
    pub fn capture(&mut self) {
        self.capture = Some(Capture {
            q: self.q,
            s: block(&self.p, 0, 0),
            c: Matrix6x3::from_fn(|i, j| self.p[(i, j)]),
        });
    }

    /// Applies the attitude measurement `q_m` of error covariance `R` (body frame): taken at
    /// the last [`capture`](Self::capture) if one is pending, else now. Returns the
    /// innovation, or `None` (and changes nothing) when `H P Hᵀ + R` is not positive
    /// definite or an input is not finite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::estimation::Mekf;
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let mut f = Mekf::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(1e-3, 0.0, 0.0), 1e-2, 1e-3, 1e-5, 1e-8);
    /// let q_m = geosmc::s3::exp(&Vector3::new(1e-3, 0.0, 0.0));
    /// let inn = f.update(&q_m, &(Matrix3::identity() * 1e-8)).unwrap();
    /// assert!((inn.y[0] - 1e-3f64).abs() < 1e-15 && inn.nis > 0.0);
    /// assert!(f.update(&q_m, &(Matrix3::identity() * -1.0)).is_none()); // R = −I: refused
    /// ```
    pub fn update(&mut self, q_m: &Vector4<T>, r: &Matrix3<T>) -> Option<Innovation<T>> {
        let cap = self.capture.take().unwrap_or(Capture {
            q: self.q,
            s: block(&self.p, 0, 0),
            c: Matrix6x3::from_fn(|i, j| self.p[(i, j)]),
        });
        let mut d = qmul(&conj(&cap.q), q_m);
        if d[0] < T::zero() {
            d = -d;
        }
        let y = log(&d);
        let s = cap.s + r;
        let s_inv = inverse_pd(&s)?;
        let k = cap.c * s_inv;
        let x = k * y;
        if !(x.iter().all(|v| v.is_finite())) {
            return None;
        }
        // P − K Cᵀ − C Kᵀ + K S Kᵀ, upper triangle, mirrored.
        let ks = k * s;
        for i in 0..6 {
            for j in i..6 {
                let mut v = self.p[(i, j)];
                for m in 0..3 {
                    v += -(k[(i, m)] * cap.c[(j, m)]) - cap.c[(i, m)] * k[(j, m)]
                        + ks[(i, m)] * k[(j, m)];
                }
                self.p[(i, j)] = v;
                self.p[(j, i)] = v;
            }
        }
        let dtheta = Vector3::new(x[0], x[1], x[2]);
        if let Some(q) = renormalize(&qmul(&self.q, &exp(&dtheta))) {
            self.q = q;
        }
        self.b += Vector3::new(x[3], x[4], x[5]);
        let nis = y.dot(&(s_inv * y));
        Some(Innovation { y, nis })
    }
}

/// `Φ`'s blocks `A` and `B` for the rate `w` held over `dt` (the module's formulas), with
/// the series of `sin θ/ω`, `(1 − cos θ)/ω²` and `(θ − sin θ)/ω³` below `θ = 10⁻²`, where
/// the closed forms cancel (their first dropped terms are `θ⁶/7!` relative: below `f64`'s
/// rounding).
///
/// # Examples
/// ```
/// use geosmc::estimation::mekf::transition;
/// use nalgebra::{Matrix3, Vector3};
/// // At rest Φ = [[I, −I Δt], [0, I]].
/// let (a, b) = transition(&Vector3::<f64>::zeros(), 0.1);
/// assert_eq!((a, b), (Matrix3::identity(), Matrix3::identity() * -0.1));
/// // A is the rotation by −ω Δt: the series and the closed form agree at θ = 10⁻².
/// let (a1, _) = transition(&Vector3::new(0.0, 0.0, 0.0999999), 0.1);
/// let (a2, _) = transition(&Vector3::new(0.0, 0.0, 0.1000001), 0.1);
/// assert!((a1 - a2).norm() < 1e-6);
/// ```
#[must_use]
pub fn transition<T: RealField + Copy>(w: &Vector3<T>, dt: T) -> (Matrix3<T>, Matrix3<T>) {
    blocks(w, w.norm(), dt)
}

/// The rotation `exp(ω̂ Δt)` of a step, `[cos(θ/2), ω̂ sin(θ/2)/ω]`, by the series of
/// `cos(θ/2)` and `sin(θ/2)/ω` below `θ = 10⁻²` (first dropped terms `θ⁶/46080` and
/// `θ⁶/322560` relative), as [`blocks`]: a gyro step is that small (0.1 rad/s over 1 ms is
/// `θ = 10⁻⁴`), and the series spares the step its sine and cosine.
fn increment<T: RealField + Copy>(w: &Vector3<T>, omega: T, dt: T) -> Vector4<T> {
    let theta = omega * dt;
    let c = |a: f64| -> T { convert(a) };
    let (cos_half, sin_half) = if theta < c(1e-2) {
        let t2 = theta * theta;
        (
            T::one() - t2 / c(8.0) * (T::one() - t2 / c(48.0)),
            dt / c(2.0) * (T::one() - t2 / c(24.0) * (T::one() - t2 / c(80.0))),
        )
    } else {
        let h = theta / c(2.0);
        (h.cos(), h.sin() / omega)
    };
    Vector4::new(cos_half, w[0] * sin_half, w[1] * sin_half, w[2] * sin_half)
}

/// `Φ`'s blocks for the rate `w` of norm `omega` ([`transition`]), with `[ω̂×]² = ω̂ω̂ᵀ − ω² I`:
/// `A = (1 − s₂ω²) I − s₁ [ω̂×] + s₂ ω̂ω̂ᵀ` and `B = (s₃ω² − Δt) I + s₂ [ω̂×] − s₃ ω̂ω̂ᵀ`
/// (`s₁ = sin θ/ω`, `s₂ = (1 − cos θ)/ω²`, `s₃ = (θ − sin θ)/ω³`): six products for `ω̂ω̂ᵀ`
/// in place of a 3×3 product.
fn blocks<T: RealField + Copy>(w: &Vector3<T>, omega: T, dt: T) -> (Matrix3<T>, Matrix3<T>) {
    let theta = omega * dt;
    let (s1, s2, s3) = if theta < convert(1e-2) {
        let t2 = theta * theta;
        let c = |a: f64| -> T { convert(a) };
        (
            dt * (T::one() - t2 / c(6.0) * (T::one() - t2 / c(20.0))),
            dt * dt * (c(0.5) - t2 / c(24.0) * (T::one() - t2 / c(30.0))),
            dt * dt * dt * (T::one() / c(6.0) - t2 / c(120.0) * (T::one() - t2 / c(42.0))),
        )
    } else {
        let (s, co) = (theta.sin(), theta.cos());
        (
            s / omega,
            (T::one() - co) / (omega * omega),
            (theta - s) / (omega * omega * omega),
        )
    };
    let (x, y, z) = (w[0], w[1], w[2]);
    let (xx, yy, zz, xy, xz, yz) = (x * x, y * y, z * z, x * y, x * z, y * z);
    let o2 = xx + yy + zz;
    let (da, db) = (T::one() - s2 * o2, s3 * o2 - dt);
    // [ω̂×] = [[0, −z, y], [z, 0, −x], [−y, x, 0]].
    #[rustfmt::skip]
    let a = Matrix3::new(
        da + s2 * xx, s2 * xy + s1 * z, s2 * xz - s1 * y,
        s2 * xy - s1 * z, da + s2 * yy, s2 * yz + s1 * x,
        s2 * xz + s1 * y, s2 * yz - s1 * x, da + s2 * zz,
    );
    #[rustfmt::skip]
    let b = Matrix3::new(
        db - s3 * xx, -(s3 * xy) - s2 * z, s2 * y - s3 * xz,
        s2 * z - s3 * xy, db - s3 * yy, -(s3 * yz) - s2 * x,
        -(s3 * xz) - s2 * y, s2 * x - s3 * yz, db - s3 * zz,
    );
    (a, b)
}

/// The 3×3 block of `m` from row `r`, column `c` (written out: nalgebra's `into_owned` of a
/// view is a call through its iterator, 5 of them a fifth of a Cortex-M4F propagation).
fn block<T: RealField + Copy>(m: &Matrix6<T>, r: usize, c: usize) -> Matrix3<T> {
    Matrix3::from_fn(|i, j| m[(r + i, c + j)])
}

/// `q/‖q‖` for a product of unit quaternions (norm 1 to rounding, so no scaling against
/// overflow is needed), or `None` if it is not finite.
fn renormalize<T: RealField + Copy>(q: &Vector4<T>) -> Option<Vector4<T>> {
    let n2 = q.dot(q);
    (n2.is_finite() && n2 > T::zero()).then(|| q * (T::one() / n2.sqrt()))
}

/// The inverse of a symmetric positive-definite 3×3 matrix by its adjugate, or `None` if it
/// is not positive definite (its leading minors) or not finite.
fn inverse_pd<T: RealField + Copy>(s: &Matrix3<T>) -> Option<Matrix3<T>> {
    let m1 = s[(0, 0)];
    let m2 = s[(0, 0)] * s[(1, 1)] - s[(0, 1)] * s[(1, 0)];
    let c00 = s[(1, 1)] * s[(2, 2)] - s[(1, 2)] * s[(2, 1)];
    let c01 = s[(1, 2)] * s[(2, 0)] - s[(1, 0)] * s[(2, 2)];
    let c02 = s[(1, 0)] * s[(2, 1)] - s[(1, 1)] * s[(2, 0)];
    let det = s[(0, 0)] * c00 + s[(0, 1)] * c01 + s[(0, 2)] * c02;
    if !(m1 > T::zero() && m2 > T::zero() && det > T::zero() && det.is_finite()) {
        return None;
    }
    let c11 = s[(0, 0)] * s[(2, 2)] - s[(0, 2)] * s[(2, 0)];
    let c12 = s[(0, 1)] * s[(2, 0)] - s[(0, 0)] * s[(2, 1)];
    let c22 = m2;
    let inv = Matrix3::new(c00, c01, c02, c01, c11, c12, c02, c12, c22) / det;
    inv.iter().all(|v| v.is_finite()).then_some(inv)
}
