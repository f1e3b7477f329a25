//! # geosmc — geometric sliding-mode attitude control on S³
//!
//! A reference implementation of Espindola & Tang, "Geometric Tracking on S³ Based on
//! Sliding Mode Control". One concept per module, each function named after the equation
//! it implements (`eq:…` labels of the paper):
//!
//! | module | concept |
//! |---|---|
//! | [`s3`] | the maps J, L, Q, W, the Hamilton product, R(q), exp/log (eq:J, eq:L, eq:Q) |
//! | [`ts3`] | the Lie group TS³ and its sliding subgroup H (eq:GPct, eq:s, eq:SubG) |
//! | [`inertia`] | the validated inertia tensor M |
//! | [`lagrange`] | the 4-DOF Lagrangian model D, C, τ̄ (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau) |
//! | [`plant`] | the rigid body: Euler form (eq:KinQ, eq:DynB) and Lagrangian form |
//! | [`tracking`] | the intrinsic tracking error (eq:gErr … eq:Tff) |
//! | [`rk4`] | the fixed-step RK4 integrator over a small `System` trait |
//!
//! Conventions: Hamilton quaternions, scalar first; ω in the body frame; `R(q)` maps body to
//! inertial coordinates. The core is `no_std` without the default `std` feature, never
//! allocates, never panics, and is generic over the scalar (`f64` or `f32`).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod error;
pub mod inertia;
pub mod lagrange;
pub mod plant;
pub mod rk4;
pub mod s3;
pub mod tracking;
pub mod ts3;

#[cfg(feature = "python")]
mod python;

pub use error::ParamError;
pub use inertia::Inertia;
pub use lagrange::Lagrangian;
pub use plant::RigidBody;
pub use rk4::{Rk4, System};
pub use tracking::TrackingError;
pub use ts3::{Tangent, Ts3};
