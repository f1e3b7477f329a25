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
//! | [`so3`] | SO(3): hat, vee, R(q) and back, Lee's attitude error |
//! | [`inertia`] | the validated inertia tensor M |
//! | [`lagrange`] | the 4-DOF Lagrangian model D, C, τ̄ (eq:EL-model, eq:Dq, eq:Cqqp, eq:bTau) |
//! | [`plant`] | the rigid body: Euler form (eq:KinQ, eq:DynB) and Lagrangian form |
//! | [`tracking`] | the intrinsic tracking error (eq:gErr … eq:Tff) |
//! | [`rk4`] | the fixed-step RK4 integrator over a small `System` trait |
//! | [`controllers`] | the controller interface and the registry of laws: the GSMC (eq:s1, eq:CtrlS1), the Euclidean baseline (eq:s0, a reconstruction), quaternion PD, hybrid quaternion, geometric SO(3), MRP feedback; the shared feed-forward, sign rule and matched gains |
//! | [`reference`](mod@reference) | desired trajectories `q_d(t)`, `ω_d(t)` |
//! | [`noise`] | what the controller sees: the paper's measurement noise, or the flight stage, seeded |
//! | [`sensors`] | flight sensors: a star tracker, a gyro with Farrenkopf's noise |
//! | [`estimation`] | the MEKF of attitude and gyro bias, Farrenkopf's steady state, the loop's flight stage |
//! | [`actuators`] | reaction wheels: the wheel set, allocation and limits, friction, failures (Schaub & Junkins §4.5) |
//! | [`vehicle`] | what the loop advances: the plant with its actuator stage (ideal torque, or the wheels) |
//! | [`closed_loop`] | the sampled-data closed loop |
//! | [`monte_carlo`] | per-run parameters and metrics for batch studies |
//! | [`lanes`] | SIMD lanes: masks, selects and per-lane access for the batch engine |
//! | [`precision`] | the same values in another floating-point precision (rounded to nearest) |
//! | [`fixed`] | small fixed-size products written out, so that SIMD code inlines them |
//! | [`error`] | the one error type: a named parameter and the rule it broke |
//!
//! Beside the core (other crates of the workspace): `geosmc_batch` (rust/batch), the batch
//! engine that runs these loops in SIMD lanes with the lane width and instruction set chosen at
//! run time, on a rayon pool; `geosmc_python` (rust/python), the Python extension
//! `geosmc._core`; and the C API (embedded/capi).
//!
//! # Example: the paper's Table 1 run
//! ```
//! use geosmc::{closed_loop::run, AnyController, Inertia, Options, Profile, Recorder, Reference, RigidBody, Sample};
//! use nalgebra::{Matrix3, Vector3, Vector4};
//!
//! /// Keeps the last `‖q_e − 1̄‖`.
//! struct Last(f64);
//! impl Recorder<f64> for Last {
//!     fn record(&mut self, s: &Sample<f64>) { self.0 = s.q_err; }
//! }
//!
//! // eq:M, and the controller of Table 1 built from its registry name.
//! let m = Inertia::new(Matrix3::new(3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484))?;
//! let mut gsmc = AnyController::table1("gsmc", m).unwrap();
//! let u = Vector3::new(1.0, 2.0, 3.0).normalize();
//! let reference = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::new(0.0, 0.0, 0.1))?)?;
//! let options = Options::from_duration(100.0, 1e-3)?.with_record_every(1000)?;
//! let mut last = Last(f64::NAN);
//! run(&RigidBody::new(m), &mut gsmc, &reference, &Vector4::new(0.0, u[0], u[1], u[2]),
//!     &Vector3::zeros(), &options, &mut last).expect("a finite run");
//! assert!(last.0 < 1e-3); // thm1, §5: converged by 100 s
//! # Ok::<(), geosmc::ParamError>(())
//! ```
//!
//! Conventions: Hamilton quaternions, scalar first; ω in the body frame; `R(q)` maps body to
//! inertial coordinates. The core is `no_std` without the default `std` feature, never
//! allocates, never panics, and is generic over the scalar (`f64` or `f32`).
#![cfg_attr(not(feature = "std"), no_std)]
// No `unsafe` in the core (the batch engine's crate calls the functions it compiles for the
// instruction sets it detects).
#![forbid(unsafe_code)]
#![warn(missing_docs)]
#![warn(clippy::missing_errors_doc)]

pub mod actuators;
pub mod any_vehicle;
pub mod closed_loop;
pub mod controllers;
pub mod error;
pub mod estimation;
pub mod fixed;
pub mod inertia;
pub mod lagrange;
pub mod lanes;
pub mod monte_carlo;
pub mod noise;
pub mod plant;
pub mod precision;
pub mod reference;
pub mod rk4;
pub mod s3;
pub mod sensors;
pub mod so3;
pub mod tracking;
pub mod ts3;
pub mod vehicle;

pub use closed_loop::{Options, Recorder, Sample, SimulationError};
pub use controllers::sign::SignMode;
pub use controllers::{
    AnyController, Command, ControlLaw, Controller, Desired, Diagnostics, EuclideanSmc, Gsmc,
    LawVisitor, Value,
};
pub use error::{ParamError, Rule};
pub use inertia::Inertia;
pub use lagrange::Lagrangian;
pub use noise::{Noise, NoiseLevel};
pub use plant::{LagrangeBody, Plant, RigidBody};
pub use reference::{Profile, Reference};
pub use rk4::{Rk4, System};
pub use tracking::TrackingError;
pub use ts3::{Ts3, Ts3Element};
