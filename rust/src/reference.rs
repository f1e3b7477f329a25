//! Reference trajectories `(q_d(t), ω_d(t), ω̇_d(t))` with `q̇_d = ½ J(q_d) ω_d` (§4.1).

use nalgebra::{convert, RealField, SVector, Vector3, Vector4};

use crate::controller::Desired;
use crate::plant::kinematics;
use crate::rk4::{Rk4, System};
use crate::s3::{exp, identity, normalize, qmul};

/// A desired body rate `ω_d(t)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile<T: RealField + Copy> {
    /// Constant `ω_d` (the paper's §5: `[0, 0, 0.1]` rad/s); then
    /// `q_d(t) = q_d(0) ⊗ exp(t ω_d)` in closed form.
    Constant(Vector3<T>),
    /// `ω_d(t) = offset + amplitude ⊙ sin(frequency t)` componentwise (rad/s, rad/s);
    /// `q_d(t)` is integrated with the plant's RK4.
    Sinusoid {
        /// The constant part (rad/s).
        offset: Vector3<T>,
        /// The amplitude of each component (rad/s).
        amplitude: Vector3<T>,
        /// The angular frequency (rad/s).
        frequency: T,
    },
}

impl<T: RealField + Copy> Profile<T> {
    /// `(ω_d(t), ω̇_d(t))`.
    #[must_use]
    pub fn rate(&self, t: T) -> (Vector3<T>, Vector3<T>) {
        match *self {
            Self::Constant(w) => (w, Vector3::zeros()),
            Self::Sinusoid {
                offset,
                amplitude,
                frequency,
            } => {
                let (s, c) = (frequency * t).sin_cos();
                (offset + amplitude * s, amplitude * (c * frequency))
            }
        }
    }
}

impl<T: RealField + Copy> System<T, 4> for Profile<T> {
    /// eq:KinQ for the reference: `q̇_d = ½ J(q_d) ω_d(t)`.
    fn rhs(&self, t: T, x: &SVector<T, 4>) -> SVector<T, 4> {
        kinematics(x, &self.rate(t).0)
    }

    fn renormalize(&self, x: &mut SVector<T, 4>) {
        if let Some(u) = normalize(x) {
            *x = u;
        }
    }
}

/// A reference trajectory from `q_d(0)`, advanced in lockstep with the plant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T: RealField + Copy> {
    /// `q_d(0)`.
    pub q_d0: Vector4<T>,
    /// The rate profile.
    pub profile: Profile<T>,
    q_d: Vector4<T>,
    t: T,
    /// The increment `exp(ω_d Δt)` of a constant rate, the `Δt` it is for, and the steps
    /// taken with it since `q_d` was last evaluated in closed form.
    delta: Vector4<T>,
    delta_t: T,
    since_anchor: u32,
}

/// A constant-rate reference is advanced by the increment `exp(ω_d Δt)` (one product instead
/// of a sine and a cosine) and re-evaluated in closed form every this many steps, so the
/// rounding of the products cannot accumulate beyond ~1e-13.
const ANCHOR_EVERY: u32 = 1000;

impl<T: RealField + Copy> Reference<T> {
    /// The trajectory from the unit quaternion `q_d0` with the rate profile `profile`.
    #[must_use]
    pub fn new(q_d0: Vector4<T>, profile: Profile<T>) -> Self {
        Self {
            q_d0,
            profile,
            q_d: q_d0,
            t: T::zero(),
            delta: identity(),
            delta_t: T::zero(),
            since_anchor: ANCHOR_EVERY,
        }
    }

    /// The desired motion at the current time.
    #[must_use]
    pub fn desired(&self) -> Desired<T> {
        let (omega_d, omega_d_dot) = self.profile.rate(self.t);
        Desired {
            q_d: self.q_d,
            omega_d,
            omega_d_dot,
        }
    }

    /// The current time.
    #[must_use]
    pub fn time(&self) -> T {
        self.t
    }

    /// Advances from the current time to `t1` (the caller passes `t1 = (k+1) dt`, so time
    /// does not accumulate round-off). A constant rate has `q_d(t) = q_d(0) ⊗ exp(t ω_d)` in
    /// closed form, and so `q_d(t + Δt) = q_d(t) ⊗ exp(Δt ω_d)`: steps of one length use that
    /// increment, with the closed form every [`ANCHOR_EVERY`] steps. A time-varying rate takes
    /// one RK4 step of eq:KinQ.
    pub fn advance(&mut self, t1: T) {
        self.q_d = match self.profile {
            Profile::Constant(w) => {
                let dt = t1 - self.t;
                let same = (dt - self.delta_t).abs() <= self.delta_t * convert::<f64, T>(1e-9);
                if same && self.since_anchor < ANCHOR_EVERY {
                    self.since_anchor += 1;
                    let q = qmul(&self.q_d, &self.delta);
                    q / q.norm()
                } else {
                    self.since_anchor = 0;
                    self.delta_t = dt;
                    self.delta = exp(&(w * dt));
                    qmul(&self.q_d0, &exp(&(w * t1)))
                }
            }
            Profile::Sinusoid { .. } => {
                Rk4::default().step(&self.profile, self.t, &self.q_d, t1 - self.t)
            }
        };
        self.t = t1;
    }

    /// Back to `t = 0`.
    pub fn reset(&mut self) {
        self.q_d = self.q_d0;
        self.t = T::zero();
        self.since_anchor = ANCHOR_EVERY;
    }
}
