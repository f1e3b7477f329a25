//! Farrenkopf's steady state of the single-axis attitude estimator (Farrenkopf, "Analytic
//! Steady-State Accuracy Solutions for Two Common Spacecraft Attitude Estimators",
//! J. Guidance and Control 1(4), 1978; Markley & Crassidis 2014, ch. 6): one angle measured
//! every `Δt` with noise `σ_n`, propagated with a gyro of angle random walk `σ_v` and rate
//! random walk `σ_u`, through the Kalman filter of angle and bias.
//!
//! The filter's model is `Φ = [[1, −Δt], [0, 1]]`, `Q = [[σ_v²Δt + σ_u²Δt³/3, −σ_u²Δt²/2],
//! [−σ_u²Δt²/2, σ_u²Δt]]`, `H = [1 0]`, `R = σ_n²`. With `S_u = σ_u Δt^{3/2}/σ_n` and
//! `S_v = σ_v Δt^{1/2}/σ_n`, its Riccati equation reduces to a palindromic quartic in
//! `ξ = (P⁻₁₁ + σ_n²)^{1/2}/σ_n`, whose root above 1 is
//!
//! ```text
//! γ = ½ [S_u + (16 + 4 S_v² + S_u²/3)^{1/2}],   ξ = ½ [γ + (γ² − 4)^{1/2}]
//! ```
//!
//! and then, before (⁻) and after (⁺) each measurement,
//!
//! ```text
//! P⁻_θ = σ_n² (ξ² − 1)                 P⁺_θ = σ_n² (1 − 1/ξ²)
//! P⁻_b = σ_n² [S_u (ξ − 1/ξ) + S_u²/2] / Δt²     P⁺_b = σ_n² [S_u (ξ − 1/ξ) − S_u²/2] / Δt².
//! ```
//!
//! The 3-axis MEKF at rest is three such filters, one per axis of the star tracker's error.

/// The steady-state 1σ errors of Farrenkopf's estimator.
///
/// # Examples
/// ```
/// let s = geosmc::estimation::farrenkopf::steady_state(1e-5, 1e-8, 2e-5, 0.1);
/// assert!(s.attitude_after < s.attitude_before && s.bias_after < s.bias_before);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SteadyState {
    /// The angle's σ just before a measurement (rad).
    pub attitude_before: f64,
    /// The angle's σ just after a measurement (rad).
    pub attitude_after: f64,
    /// The bias's σ just before a measurement (rad/s).
    pub bias_before: f64,
    /// The bias's σ just after a measurement (rad/s).
    pub bias_after: f64,
}

/// Farrenkopf's steady state for gyro noise `σ_v`, `σ_u`, measurement noise `σ_n > 0` and
/// measurement interval `Δt > 0` (the module's formulas).
///
/// # Examples
/// ```
/// use geosmc::estimation::farrenkopf::steady_state;
/// // Without gyro noise the angle is known exactly in the limit and so is the bias.
/// let s = steady_state(0.0, 0.0, 1e-4, 0.1);
/// assert!(s.attitude_after < 1e-12 && s.bias_after == 0.0);
/// // With an angle random walk, the error grows between measurements.
/// let g = steady_state(1e-5, 0.0, 1e-4, 0.1);
/// assert!(g.attitude_before > g.attitude_after && g.attitude_after < 1e-4);
/// ```
#[must_use]
pub fn steady_state(sigma_v: f64, sigma_u: f64, sigma_n: f64, dt: f64) -> SteadyState {
    let s_u = sigma_u * dt * libm::sqrt(dt) / sigma_n;
    let s_v = sigma_v * libm::sqrt(dt) / sigma_n;
    let gamma = 0.5 * (s_u + libm::sqrt(16.0 + 4.0 * s_v * s_v + s_u * s_u / 3.0));
    let xi = 0.5 * (gamma + libm::sqrt(gamma * gamma - 4.0));
    let r = sigma_n * sigma_n;
    let walk = s_u * (xi - 1.0 / xi);
    let bias = |sign: f64| libm::sqrt((r * (walk + sign * s_u * s_u / 2.0)).max(0.0)) / dt;
    SteadyState {
        attitude_before: libm::sqrt(r * (xi * xi - 1.0)),
        attitude_after: libm::sqrt((r * (1.0 - 1.0 / (xi * xi))).max(0.0)),
        bias_before: bias(1.0),
        bias_after: bias(-1.0),
    }
}
