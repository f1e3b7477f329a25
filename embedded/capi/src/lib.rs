//! # The geosmc C API
//!
//! `extern "C"` functions over plain `float` / `double` arrays for flight software written in
//! C: every controller of the registry (created from its gains or by its registry name with
//! the gains of Table 1), its torque (with or without the wheels' momentum) and reset; the
//! rigid-body step (RK4 + renormalization); a body on reaction wheels (the wheels' momentum,
//! the allocation of a commanded torque over the working wheels, the step of body and
//! wheels); the MEKF of attitude and gyro bias (propagate, capture, update, estimate); and
//! the constant-rate reference of the paper's §5. The header `include/geosmc.h` is
//! generated from this crate by cbindgen (`scripts/embedded.sh --header`).
//!
//! Conventions, for every function:
//! - One function per precision: `_f32` (`float`) and `_f64` (`double`).
//! - Arrays are the paper's: quaternions `[q0, q1, q2, q3]` (Hamilton, scalar first),
//!   body vectors `[x, y, z]`, matrices row-major (`inertia[9]`, `k_r[16]`).
//! - Objects live in storage the caller owns (a `Geosmc*` struct, on the stack or static);
//!   nothing is allocated, ever. An object is usable once its `_init` returned
//!   `GEOSMC_STATUS_OK`; before that every call on it returns `GEOSMC_STATUS_NOT_INITIALIZED`.
//! - Every function returns a [`GeosmcStatus`]; none panics. Constructors also fill an
//!   optional [`GeosmcError`] (pass `NULL` to skip) with the parameter's name and a message.
//! - Outputs are written only on success, and inputs are read before any output is
//!   written, so an output may alias an input (`q_out == q`).
#![cfg_attr(not(any(test, feature = "std")), no_std)]
#![deny(unsafe_op_in_unsafe_fn)]
#![warn(missing_docs)]

mod body;
mod controller;
mod ffi;
mod laws;
mod mekf;
mod reference;
mod status;
mod wheels;

pub use body::*;
pub use controller::*;
pub use laws::*;
pub use mekf::*;
pub use reference::*;
pub use status::*;
pub use wheels::*;

/// The firmware links this library into a C image: a panic (which the core never raises)
/// stops there. On the host the C test links the same `no_std` library.
#[cfg(not(any(test, feature = "std")))]
#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    loop {}
}
