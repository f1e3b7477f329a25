//! The Rust integration tests: one test binary (one link of the crate) with a module per
//! concept, run by `cargo test`. `common` holds the shared strategies and helpers.

mod common;

mod alloc;
mod batch;
mod closed_loop;
mod contract;
mod f32;
mod fuzz;
mod group_axioms;
mod internals;
mod lagrange_props;
mod mekf;
mod plant;
mod s3_props;
mod so3_props;
mod standard_laws;
mod tracking;
mod ts3_props;
mod wheel_lanes;
mod wheel_loop;
mod wheels;
