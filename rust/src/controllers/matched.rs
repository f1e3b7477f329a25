//! The fair-comparison rule: every law's default gains give the same small-angle error
//! dynamics as the GSMC with Table 1's gains (matched linearization).
//!
//! **Derivation.** About `q_e = 1̄`, `ω_e = 0`, `ω_d = 0`, with `M̂ = M`, write
//! `q_e ≈ [1, θ/2]` for the small rotation vector θ. The GSMC's `s ≈ [0, (θ̇ + λθ)/2]`
//! (eq:s1; `q0,e² − 1` is second order), `D(1̄) = diag(m0, M)` (eq:Dq) and the C-term is second
//! order, so `τ_c = 2 Jᵀ(1̄) τ̄_c ≈ −λMθ̇ − K(θ̇ + λθ)` with `K` the vector block of `K_r`, and
//! the error model `M θ̈ = τ_c` is
//!
//! `M θ̈ + (K + λM) θ̇ + λK θ = 0`.
//!
//! Every other law's feedback linearizes with its own attitude coordinate: `q⃗_e ≈ θ/2`
//! (quaternion PD, hybrid), `e_R = 2 q0,e q⃗_e ≈ θ` (SO(3)), `σ = q⃗_e/(1 + q0,e) ≈ θ/4` (MRP),
//! and the rate error `ω_e = θ̇`. Matching the two coefficients gives
//!
//! | law | attitude gain | rate gain |
//! |---|---|---|
//! | quaternion PD, hybrid | `k_p = 2λK` | `k_d = K + λM̂` |
//! | geometric SO(3) | `k_R = λK` | `k_Ω = K + λM̂` |
//! | MRP feedback | `K = 4λK` | `P = K + λM̂` |
//!
//! With Table 1 (`λ = 0.1`, `K_r = 3 I4`, so `K = 3`): `k_p = 0.6`, `k_R = 0.3`, `K = 1.2` and
//! a rate gain `3 I3 + 0.1 M̂`. The comparison then measures only what the laws do
//! differently away from the linearization: large angles, unwinding, robustness, noise,
//! limits. (The Euclidean baseline keeps the paper's own Table 1 gains.)

use nalgebra::{Matrix3, RealField, convert};

use crate::inertia::Inertia;

/// Table 1's `λ` of the GSMC.
///
/// # Examples
/// ```
/// assert_eq!(geosmc::controllers::matched::LAMBDA, 0.1);
/// ```
pub const LAMBDA: f64 = 0.1;

/// Table 1's `K`, the vector block of `K_r = 3 I4`.
///
/// # Examples
/// ```
/// assert_eq!(geosmc::controllers::matched::K, 3.0);
/// ```
pub const K: f64 = 3.0;

/// `λ K = 0.1 × 3`, written as the decimal it is (`0.1 * 3.0` rounds to 0.30000000000000004
/// in binary), so that the matched gains are 0.6, 0.3 and 1.2 exactly as printed.
///
/// # Examples
/// ```
/// use geosmc::controllers::matched::{K, LAMBDA, LAMBDA_K};
/// assert!((LAMBDA_K - LAMBDA * K).abs() <= f64::EPSILON);
/// ```
pub const LAMBDA_K: f64 = 0.3;

/// The matched rate gain `K I3 + λ M̂` (all four laws).
///
/// # Examples
/// ```
/// use geosmc::{controllers::matched, Inertia};
/// use nalgebra::Matrix3;
/// let m = Inertia::new(Matrix3::<f64>::identity() * 5.0)?;
/// assert_eq!(matched::rate_gain(&m), Matrix3::identity() * 3.5);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[must_use]
pub fn rate_gain<T: RealField + Copy>(m_hat: &Inertia<T>) -> Matrix3<T> {
    Matrix3::identity() * convert::<f64, T>(K) + m_hat.matrix() * convert::<f64, T>(LAMBDA)
}

/// The matched attitude gain of a law whose attitude coordinate is `θ / scale` near the
/// reference: `scale λ K` (scale 2 for `q⃗_e`, 1 for `e_R`, 4 for σ).
///
/// # Examples
/// ```
/// use geosmc::controllers::matched::attitude_gain;
/// assert_eq!(attitude_gain::<f64>(2.0), 0.6); // quaternion PD
/// assert_eq!(attitude_gain::<f64>(4.0), 1.2); // MRP
/// ```
#[must_use]
pub fn attitude_gain<T: RealField + Copy>(scale: f64) -> T {
    convert(scale * LAMBDA_K)
}
