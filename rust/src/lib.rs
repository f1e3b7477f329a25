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
//! | [`controller`] | the controller interface |
//! | [`gsmc`] | the geometric sliding-mode controller (eq:s1, eq:CtrlS1) |
//! | [`euclidean_smc`] | the Euclidean baseline (eq:s0), a reconstruction |
//! | [`reference`] | desired trajectories `q_d(t)`, `ω_d(t)` |
//! | [`noise`] | the paper's measurement noise, seeded |
//! | [`closed_loop`] | the sampled-data closed loop |
//! | [`monte_carlo`] | per-run parameters and metrics for batch studies |
//! | `parallel` | the parallel map over runs (feature `parallel`, rayon) |
//!
//! Conventions: Hamilton quaternions, scalar first; ω in the body frame; `R(q)` maps body to
//! inertial coordinates. The core is `no_std` without the default `std` feature, never
//! allocates, never panics, and is generic over the scalar (`f64` or `f32`).
#![cfg_attr(not(feature = "std"), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod closed_loop;
pub mod controller;
pub mod error;
pub mod euclidean_smc;
pub mod gsmc;
pub mod inertia;
pub mod lagrange;
pub mod monte_carlo;
pub mod noise;
#[cfg(feature = "parallel")]
pub mod parallel;
pub mod plant;
pub mod reference;
pub mod rk4;
pub mod s3;
pub mod tracking;
pub mod ts3;

#[cfg(feature = "python")]
mod python;

pub use closed_loop::{Options, Recorder, Sample, SimulationError};
pub use controller::{Command, Controller, Desired};
pub use error::ParamError;
pub use euclidean_smc::EuclideanSmc;
pub use gsmc::{Gsmc, SignMode};
pub use inertia::Inertia;
pub use lagrange::Lagrangian;
pub use noise::{Noise, NoiseLevel};
pub use plant::{LagrangeBody, Plant, RigidBody};
pub use reference::{Profile, Reference};
pub use rk4::{Rk4, System};
pub use tracking::TrackingError;
pub use ts3::{Tangent, Ts3};
