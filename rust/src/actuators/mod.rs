//! The actuators between a controller's torque command and the body: reaction wheels
//! ([`wheels`]). The closed loop still applies an ideal body torque; the wheel model is the
//! plant of the issue "Reaction wheels", checked on its own first (`tests/rust/wheels.rs`).

pub mod wheels;
