//! What the closed loop advances: the plant together with its actuator stage.
//!
//! A [`Vehicle`] turns the controller's commanded body torque `τ_c` into what acts on the body
//! over a step, and advances the whole state by one step. Every [`Plant`] is a vehicle with
//! ideal torque actuation (the paper's loop: the command is the body torque); a plant with
//! reaction wheels ([`WheelDrive`](crate::actuators::drive::WheelDrive)) allocates the command
//! over its wheels, applies their limits and failures, and integrates the wheel speeds with the
//! body. The loop is written once over this trait, so a new actuator is one more
//! implementation, not one more loop; [`AnyVehicle`](crate::any_vehicle::AnyVehicle) holds
//! any of them, so that a caller who chooses at run time (the Python bindings) compiles the
//! loop once for all of them.

use nalgebra::{RealField, SimdRealField, Vector3, Vector4};

use crate::actuators::wheels::MAX_WHEELS;
use crate::plant::{LagrangeBody, Plant, RigidBody};

/// The wheels' part of a recorded sample: each wheel's speed relative to the hub `Ωᵢ`
/// (rad/s) and its motor torque `uᵢ` over the step (N m), 0 past the last wheel.
///
/// # Examples
/// ```
/// let w = geosmc::vehicle::WheelSample { speed: [1.0, 2.0, 0.0, 0.0], torque: [0.0; 4] };
/// assert_eq!(w.speed[1], 2.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelSample<T: SimdRealField + Copy> {
    /// The wheel speeds `Ω` (rad/s).
    pub speed: [T; MAX_WHEELS],
    /// The motor torques `u` held over the step (N m).
    pub torque: [T; MAX_WHEELS],
}

impl<W: SimdRealField + Copy> WheelSample<W>
where
    W::Element: RealField + Copy,
{
    /// Lane `lane` of the samples of `L` runs.
    #[must_use]
    pub(crate) fn lane(&self, lane: usize) -> WheelSample<W::Element> {
        WheelSample {
            speed: self.speed.map(|s| s.extract(lane)),
            torque: self.torque.map(|u| u.extract(lane)),
        }
    }
}

/// A plant and its actuators, as the closed loop steps them.
///
/// # Examples
/// ```
/// use geosmc::{vehicle::Vehicle, Inertia, RigidBody};
/// use nalgebra::{Matrix3, Vector3};
/// let body = RigidBody::new(Inertia::new(Matrix3::<f64>::identity())?);
/// // Ideal actuation: the command is the body torque, and there is no wheel momentum.
/// let (tau, ()) = body.actuate(&Vector3::x(), &Vector3::zeros(), &(), 0);
/// assert_eq!(tau, Vector3::x());
/// assert!(body.momentum(&Vector3::zeros(), &()).is_none());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait Vehicle<W: SimdRealField + Copy> {
    /// The state besides `(q, ω)`: the wheel speeds, or nothing.
    type Extra: Copy;
    /// What the actuators hold over a step besides the body torque: the motor torques, or
    /// nothing.
    type Drive: Copy;

    /// The initial value of [`Vehicle::Extra`].
    fn start(&self) -> Self::Extra;

    /// The momentum of the actuators that the controller sees, `Σ h_s,i ĝᵢ` (body frame,
    /// N m s), or `None` without wheels (the laws are then unchanged, bit for bit).
    fn momentum(&self, omega: &Vector3<W>, extra: &Self::Extra) -> Option<Vector3<W>>;

    /// The commanded body torque `τ_c` at step `step` turned into the body torque the
    /// actuators deliver (what the record calls `tau`) and their drive.
    fn actuate(
        &self,
        tau_c: &Vector3<W>,
        omega: &Vector3<W>,
        extra: &Self::Extra,
        step: usize,
    ) -> (Vector3<W>, Self::Drive);

    /// Step `step` (from `t_step` to `t_step+1`, of length `dt`) under the delivered torque
    /// `tau`, the drive and the external `disturbance`.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        &self,
        q: &Vector4<W>,
        omega: &Vector3<W>,
        extra: &Self::Extra,
        tau: &Vector3<W>,
        drive: &Self::Drive,
        disturbance: &Vector3<W>,
        dt: W,
        step: usize,
    ) -> (Vector4<W>, Vector3<W>, Self::Extra);

    /// The lanes (bit `i`: lane `i`) whose `extra` is finite.
    fn finite(&self, extra: &Self::Extra) -> u32;

    /// The wheels' part of a recorded sample, if there are wheels.
    fn wheels(&self, extra: &Self::Extra, drive: &Self::Drive) -> Option<WheelSample<W>>;
}

/// A plant driven by ideal body torques: the command is the torque on the body, and the
/// disturbance adds to it (`plant.advance(q, ω, τ + d, dt)`, the arithmetic of the paper's
/// loop). Written once here for every plant (Rust has no negative reasoning that would let
/// one blanket implementation over [`Plant`] sit beside the wheels').
macro_rules! ideal_torque {
    ($( impl<$($g:ident),*> for $ty:ty where $w:ident: $bound:path ;)+) => {$(
        impl<$($g),*> Vehicle<$w> for $ty
        where
            $w: $bound + Copy,
            $w::Element: RealField + Copy,
        {
            type Extra = ();
            type Drive = ();

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn start(&self) {}

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn momentum(&self, _omega: &Vector3<$w>, _extra: &()) -> Option<Vector3<$w>> {
                None
            }

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn actuate(
                &self,
                tau_c: &Vector3<$w>,
                _omega: &Vector3<$w>,
                _extra: &(),
                _step: usize,
            ) -> (Vector3<$w>, ()) {
                (*tau_c, ())
            }

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn advance(
                &self,
                q: &Vector4<$w>,
                omega: &Vector3<$w>,
                _extra: &(),
                tau: &Vector3<$w>,
                _drive: &(),
                disturbance: &Vector3<$w>,
                dt: $w,
                _step: usize,
            ) -> (Vector4<$w>, Vector3<$w>, ()) {
                let (q, omega) = Plant::advance(self, q, omega, &(tau + disturbance), dt);
                (q, omega, ())
            }

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn finite(&self, _extra: &()) -> u32 {
                u32::MAX
            }

            #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
            fn wheels(&self, _extra: &(), _drive: &()) -> Option<WheelSample<$w>> {
                None
            }
        }
    )+};
}

ideal_torque! {
    impl<W> for RigidBody<W> where W: SimdRealField;
    impl<T> for LagrangeBody<T> where T: RealField;
    impl<T> for dyn Plant<T> where T: SimdRealField;
    impl<T> for dyn Plant<T> + Send + Sync where T: SimdRealField;
}
