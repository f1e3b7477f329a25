//! Reaction wheels as the closed loop's actuator stage: the commanded body torque is allocated
//! over the healthy wheels ([`Allocation`]), each motor torque is clipped to its limit, a wheel
//! at its speed limit gets no torque that would spin it faster, and the wheeled body advances
//! with the wheel speeds in its state ([`WheeledBody::step`]).
//!
//! The limits are those of Basilisk's `reactionWheelStateEffector`: `|uᵢ| ≤ u_max,i`, and
//! `uᵢ = 0` when `|Ωᵢ| ≥ Ω_max,i` and `uᵢ Ωᵢ > 0`. Both are applied once per sample, at the
//! sample's speeds (the motor torque is held over the step). A wheel fails from a step on, in
//! one of two ways ([`Fault`]): unpowered (its motor torque is zero and it coasts, at
//! constant momentum `h_s,i` without friction), or seized (its bearing locks: its speed drops
//! to zero at once, its momentum going to the body, and it turns with the hub from then on).
//! Either way the allocation uses the others.
//!
//! The stage runs at any SIMD width: a [`WheelDrive`] of lanes ([`WheelDrive::gather`], from
//! one scalar drive per lane) is `L` drives side by side, each lane computing what its
//! scalar drive computes, bit for bit. The limits become lane masks and selects; the
//! failures are per step, the same in every lane, so the healthy and seized wheels stay bit
//! masks of wheels.

use core::fmt;

use nalgebra::{RealField, SimdBool, SimdRealField, Vector3, Vector4};

use super::allocation::Allocation;
use super::wheels::{MAX_WHEELS, WheeledBody};
use crate::error::{ParamError, Rule, finite};
use crate::fixed::{add, scale, sub};
use crate::lanes::{self, clamp, field, gather};
use crate::precision::{Cast, kept, round};
use crate::vehicle::{Vehicle, WheelSample};

/// One allocation per set of healthy wheels (bit `i` of the index: wheel `i` works).
const SETS: usize = 1 << MAX_WHEELS;

/// How a wheel fails.
///
/// # Examples
/// ```
/// use geosmc::actuators::drive::Fault;
/// assert_eq!(Fault::from_name("stuck"), Some(Fault::Seized));
/// assert_eq!(Fault::Unpowered.name(), "unpowered");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// No motor torque; the wheel spins on (slowed only by its friction).
    Unpowered,
    /// The bearing locks: the wheel stops relative to the hub at once and stays stopped.
    Seized,
}

impl Fault {
    /// The names, in the API's spelling (`"stuck"` is [`Fault::Seized`]).
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::actuators::drive::Fault::NAMES, ["unpowered", "stuck"]);
    /// ```
    pub const NAMES: &'static [&'static str] = &["unpowered", "stuck"];

    /// The fault named `name`.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::actuators::drive::Fault::from_name("broken").is_none());
    /// ```
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "unpowered" => Some(Self::Unpowered),
            "stuck" => Some(Self::Seized),
            _ => None,
        }
    }

    /// Its name.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::actuators::drive::Fault::Seized.name(), "stuck");
    /// ```
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Unpowered => "unpowered",
            Self::Seized => "stuck",
        }
    }
}

/// A wheeled body, its wheels' initial speeds, their failures and the allocation; or, at a
/// SIMD width, `L` of them side by side that fail alike ([`WheelDrive::gather`]).
///
/// # Examples
/// ```
/// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
/// use geosmc::vehicle::Vehicle;
/// use geosmc::Inertia;
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
/// let body = WheeledBody::new(m, Wheels::pyramid(0.5, 0.01, 0.05, 600.0)?)?;
/// let drive = WheelDrive::new(body, &[0.0; 4])?;
/// // A command within the motors' limits is delivered exactly.
/// let tau_c = Vector3::new(0.01, 0.0, -0.02);
/// let (tau, u) = drive.actuate(&tau_c, &Vector3::zeros(), &[0.0; 4], 0);
/// assert!((tau - tau_c).norm() < 1e-15 && u.iter().all(|u| u.abs() <= 0.05));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy)]
pub struct WheelDrive<T: SimdRealField + Copy> {
    body: WheeledBody<T>,
    speeds: [T; MAX_WHEELS],
    /// The step from which wheel `i` has failed (`usize::MAX`: never), and how.
    fails_at: [usize; MAX_WHEELS],
    faults: [Fault; MAX_WHEELS],
    allocations: [Allocation<T>; SETS],
}

// Written out rather than derived: the allocations hold lane masks (`T::SimdBool`), which a
// derive would not bound.
impl<T: SimdRealField + Copy + fmt::Debug> fmt::Debug for WheelDrive<T>
where
    T::SimdBool: fmt::Debug,
{
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("WheelDrive")
            .field("body", &self.body)
            .field("speeds", &self.speeds)
            .field("fails_at", &self.fails_at)
            .field("faults", &self.faults)
            .field("allocations", &self.allocations)
            .finish()
    }
}

impl<T: SimdRealField + Copy + PartialEq> PartialEq for WheelDrive<T>
where
    T::SimdBool: PartialEq,
{
    fn eq(&self, other: &Self) -> bool {
        self.body == other.body
            && self.speeds == other.speeds
            && self.fails_at == other.fails_at
            && self.faults == other.faults
            && self.allocations == other.allocations
    }
}

impl<T: RealField + Copy> WheelDrive<T> {
    /// `body` with its wheels at the initial speeds `speeds` (rad/s, one per wheel), none
    /// failing.
    ///
    /// # Errors
    /// `speed0` must hold one finite speed per wheel.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// assert_eq!(WheelDrive::new(body, &[0.0; 2]).unwrap_err().param, "speed0");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(body: WheeledBody<T>, speeds: &[T]) -> Result<Self, ParamError> {
        let n = body.wheels().len();
        if speeds.len() != n {
            let rule = Rule::NotOnePerLane { lanes: n };
            return Err(ParamError::new("speed0", rule));
        }
        let mut start = [T::zero(); MAX_WHEELS];
        for (s, &v) in start.iter_mut().zip(speeds) {
            *s = finite(v, "speed0")?;
        }
        let mut allocations = [Allocation::new(body.wheels(), 0); SETS];
        for (set, a) in allocations.iter_mut().enumerate() {
            *a = Allocation::new(body.wheels(), set as u32);
        }
        Ok(Self {
            body,
            speeds: start,
            fails_at: [usize::MAX; MAX_WHEELS],
            faults: [Fault::Unpowered; MAX_WHEELS],
            allocations,
        })
    }

    /// The same drive with wheel `wheel` failing at step `step` as `fault` says (a wheel fails
    /// once: the earliest failure given is kept).
    ///
    /// # Errors
    /// `wheel` must name one of the wheels ([`Rule::NoSuchWheel`]).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity() * 6.0)?;
    /// let body = WheeledBody::new(m, Wheels::pyramid(0.5, 0.01, 0.1, 600.0)?)?;
    /// let drive = WheelDrive::new(body, &[0.0; 4])?.with_failure(2, 1000, Fault::Unpowered)?;
    /// assert_eq!(drive.healthy(999), 0b1111);
    /// assert_eq!(drive.healthy(1000), 0b1011);
    /// assert!(drive.with_failure(4, 0, Fault::Seized).is_err());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_failure(
        mut self,
        wheel: usize,
        step: usize,
        fault: Fault,
    ) -> Result<Self, ParamError> {
        let n = self.body.wheels().len();
        if wheel >= n {
            let rule = Rule::NoSuchWheel { count: n as u32 };
            return Err(ParamError::new("failures", rule));
        }
        if step < self.fails_at[wheel] {
            self.fails_at[wheel] = step;
            self.faults[wheel] = fault;
        }
        Ok(self)
    }

    /// The first step at which the working wheels no longer span 3-D, if any: from then on
    /// the loop delivers only the part of each command they can.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity() * 6.0)?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let drive = WheelDrive::new(body, &[0.0; 3])?;
    /// assert_eq!(drive.underactuated_from(), None);
    /// assert_eq!(drive.with_failure(0, 500, Fault::Seized)?.underactuated_from(), Some(500));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn underactuated_from(&self) -> Option<usize> {
        let starts = core::iter::once(0).chain(self.fails_at.iter().copied());
        starts
            .filter(|&k| k != usize::MAX && !self.allocations[self.healthy(k) as usize].spans())
            .min()
    }
}

impl<T: SimdRealField + Copy> WheelDrive<T>
where
    T::Element: RealField + Copy,
{
    /// `L` drives side by side, lane `i` holding `lanes[i]` (one drive per lane of `T`): the
    /// batch engine's wheels, built only from drives checked by [`WheelDrive::new`] (nothing
    /// is validated or factorized at width `L`). The wheels' parameters, the initial speeds
    /// and the body's inertia (with its hub inverses and allocations) may differ between
    /// lanes; what the stage branches on per step may not.
    ///
    /// # Errors
    /// One drive per lane (`lanes`, [`Rule::NotOnePerLane`], at most
    /// [`MAX_LANES`](crate::lanes::MAX_LANES)), and in every lane the same wheel count
    /// (`axes`), the same failures, each at the same step and of the same kind
    /// (`failures`), friction in all lanes or none (`friction`), and the same integrator
    /// setting (`rk4`); each of those [`Rule::OnlyWith`] the same in every lane.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// use geosmc::vehicle::Vehicle;
    /// use nalgebra::{Matrix3, SimdValue, Vector3};
    /// use simba::simd::AutoF64x2;
    /// let drive = |m: f64, s0: f64| -> Result<WheelDrive<f64>, geosmc::ParamError> {
    ///     let m = geosmc::Inertia::new(Matrix3::identity() * m)?;
    ///     WheelDrive::new(WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?, &[s0; 3])
    /// };
    /// let (a, b) = (drive(6.0, 10.0)?, drive(8.0, -20.0)?);
    /// let both = WheelDrive::<AutoF64x2>::gather(&[a, b])?;
    /// assert_eq!(both.start()[0].extract(1), -20.0);
    /// // Lane 1 allocates and limits as drive b does.
    /// let tau_c = Vector3::new(0.3, 0.0, 0.01);
    /// let (tau, _) = both.actuate(&tau_c.map(AutoF64x2::splat), &Vector3::zeros(), &both.start(), 0);
    /// assert_eq!(tau.map(|t| t.extract(1)), b.actuate(&tau_c, &Vector3::zeros(), &b.start(), 0).0);
    /// // The failures are shared by the lanes.
    /// let late = b.with_failure(0, 10, Fault::Seized)?;
    /// assert_eq!(WheelDrive::<AutoF64x2>::gather(&[a, late]).unwrap_err().param, "failures");
    /// assert_eq!(WheelDrive::<AutoF64x2>::gather(&[a]).unwrap_err().param, "lanes");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn gather(lanes: &[WheelDrive<T::Element>]) -> Result<Self, ParamError> {
        let n = T::LANES;
        let wrong_size = ParamError::new("lanes", Rule::NotOnePerLane { lanes: n });
        // One entry per lane, at most `MAX_LANES` (what the packers below index).
        if field::<T, _, _>(lanes, |_| ()).is_none() {
            return Err(wrong_size);
        }
        let first = lanes.first().ok_or(wrong_size)?;
        let differs = |param: &'static str, what: &'static str| {
            Err(ParamError::new(param, Rule::OnlyWith(what)))
        };
        for d in lanes {
            let wheels = d.body.wheels();
            if wheels.len() != first.body.wheels().len() {
                return differs("axes", "the same number of wheels in every lane");
            }
            if d.fails_at != first.fails_at || d.faults != first.faults {
                return differs("failures", "the same failures in every lane");
            }
            if wheels.rubs() != first.body.wheels().rubs() {
                return differs("friction", "friction in every lane or in none");
            }
            if d.body.rk4 != first.body.rk4 {
                return differs("rk4", "the same integrator in every lane");
            }
        }
        let at = |i: usize| lanes.get(i).unwrap_or(first);
        Ok(Self {
            body: WheeledBody::gather(|i| &at(i).body).ok_or(wrong_size)?,
            speeds: core::array::from_fn(|j| gather(|i| at(i).speeds[j])),
            fails_at: first.fails_at,
            faults: first.faults,
            allocations: core::array::from_fn(|k| Allocation::gather(|i| at(i).allocations[k])),
        })
    }

    /// The wheels seized at step `step` (bit `i`: wheel `i`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::drive::{Fault, WheelDrive};
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let drive = WheelDrive::new(body, &[0.0; 3])?.with_failure(1, 5, Fault::Seized)?;
    /// assert_eq!((drive.seized(4), drive.seized(5)), (0, 0b010));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn seized(&self, step: usize) -> u32 {
        let n = self.body.wheels().len();
        (0..n)
            .filter(|&i| self.faults[i] == Fault::Seized && step >= self.fails_at[i])
            .fold(0, |set, i| set | 1 << i)
    }

    /// The wheeled body.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// assert_eq!(WheelDrive::new(body, &[0.0; 3])?.body().wheels().len(), 3);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn body(&self) -> &WheeledBody<T> {
        &self.body
    }

    /// The wheels working at step `step` (bit `i`: wheel `i`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{drive::{Fault, WheelDrive}, wheels::{WheeledBody, Wheels}};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let drive = WheelDrive::new(body, &[0.0; 3])?.with_failure(0, 10, Fault::Unpowered)?;
    /// assert_eq!((drive.healthy(9), drive.healthy(10)), (0b111, 0b110));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn healthy(&self, step: usize) -> u32 {
        let n = self.body.wheels().len();
        (0..n)
            .filter(|&i| step < self.fails_at[i])
            .fold(0, |set, i| set | 1 << i)
    }
}

impl<T: SimdRealField + Copy> Vehicle<T> for WheelDrive<T>
where
    T::Element: RealField + Copy,
{
    type Extra = [T; MAX_WHEELS];
    type Drive = [T; MAX_WHEELS];

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn start(&self) -> [T; MAX_WHEELS] {
        self.speeds
    }

    /// `Σ h_s,i ĝᵢ` with `h_s,i = J_s,i (ĝᵢᵀ ω + Ωᵢ)`, over every wheel (a failed one still
    /// spins).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn momentum(&self, omega: &Vector3<T>, speeds: &[T; MAX_WHEELS]) -> Option<Vector3<T>> {
        let wheels = self.body.wheels();
        let h = wheels.momenta(omega, speeds);
        let mut total = Vector3::from([T::zero(); 3]);
        for (i, hi) in h.iter().enumerate().take(wheels.len()) {
            if let Some(w) = wheels.wheel(i) {
                total = add(&total, &scale(&w.axis, *hi)); // += ĝᵢ h_s,i
            }
        }
        Some(total)
    }

    /// The allocation of the healthy wheels, each torque clipped to `±u_max`, zero where it
    /// would spin a wheel at its speed limit faster (`uᵢ = 0` when `|Ωᵢ| ≥ Ω_max,i` and
    /// `uᵢ Ωᵢ > 0`, Basilisk's `reactionWheelStateEffector`; a select per lane); the
    /// delivered torque `−Σ uᵢ ĝᵢ`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn actuate(
        &self,
        tau_c: &Vector3<T>,
        _omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        step: usize,
    ) -> (Vector3<T>, [T; MAX_WHEELS]) {
        let healthy = self.healthy(step);
        let mut u = self.allocations[healthy as usize].motor_torques(tau_c);
        let mut delivered = Vector3::from([T::zero(); 3]);
        for (i, ui) in u.iter_mut().enumerate() {
            let w = match self.body.wheels().wheel(i) {
                Some(w) if healthy >> i & 1 == 1 => w,
                _ => {
                    *ui = T::zero();
                    continue;
                }
            };
            *ui = clamp(*ui, -w.max_torque, w.max_torque);
            let s = speeds[i];
            let full = s.simd_abs().simd_ge(w.max_speed) & (*ui * s).simd_gt(T::zero());
            *ui = T::zero().select(full, *ui);
            delivered = sub(&delivered, &scale(&w.axis, *ui)); // −= ĝᵢ uᵢ
        }
        (delivered, u)
    }

    /// The wheeled body's step, the seized wheels locked; a wheel that seizes at this step
    /// first stops ([`WheeledBody::seize`]).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn advance(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        _tau: &Vector3<T>,
        u: &[T; MAX_WHEELS],
        disturbance: &Vector3<T>,
        dt: T,
        step: usize,
    ) -> (Vector4<T>, Vector3<T>, [T; MAX_WHEELS]) {
        let seized = self.seized(step);
        let (mut omega, mut speeds) = (*omega, *speeds);
        for i in 0..MAX_WHEELS {
            if seized >> i & 1 == 1 && self.fails_at[i] == step {
                (omega, speeds) = self.body.seize(&omega, &speeds, i);
            }
        }
        self.body
            .step_seized(q, &omega, &speeds, u, disturbance, dt, seized)
    }

    /// The lanes whose wheel speeds are all finite.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn finite(&self, speeds: &[T; MAX_WHEELS]) -> u32 {
        lanes::finite(&Vector4::from(*speeds)).bitmask() as u32
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn wheels(&self, speeds: &[T; MAX_WHEELS], u: &[T; MAX_WHEELS]) -> Option<WheelSample<T>> {
        Some(WheelSample {
            speed: *speeds,
            torque: *u,
        })
    }
}

impl<T: RealField + Copy> Cast for WheelDrive<T> {
    type In<U: RealField + Copy> = WheelDrive<U>;

    /// The body, the initial speeds and the allocations rounded; the failures kept. A study
    /// in `f32` is the `f64` one rounded, as [`crate::monte_carlo::Study`]'s cast says.
    fn cast<U: RealField + Copy>(&self) -> WheelDrive<U> {
        WheelDrive {
            body: self.body.cast(),
            speeds: self.speeds.map(round),
            fails_at: self.fails_at,
            faults: self.faults,
            allocations: self.allocations.map(|a| a.cast()),
        }
    }

    /// The body, its wheels and the initial speeds (`speed0`) must keep their meaning in `U`.
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        self.body.check::<U>()?;
        for s in &self.speeds {
            kept::<T, U>("speed0", &[*s])?;
        }
        Ok(())
    }
}
