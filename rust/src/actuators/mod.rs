//! The actuators between a controller's torque command and the body: reaction wheels
//! ([`wheels`]: the wheeled body), their bearing friction ([`friction`]), their allocation
//! ([`allocation`]) and the actuator stage the closed loop runs ([`drive`]).

pub mod allocation;
pub mod drive;
pub mod friction;
pub mod wheels;
