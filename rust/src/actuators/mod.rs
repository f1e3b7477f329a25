//! The actuators between a controller's torque command and the body: reaction wheels
//! ([`wheels`]: the wheeled body), their allocation ([`allocation`]) and the actuator stage
//! the closed loop runs ([`drive`]).

pub mod allocation;
pub mod drive;
pub mod wheels;
