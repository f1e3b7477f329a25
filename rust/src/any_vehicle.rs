//! Any vehicle of the core, chosen at run time ([`AnyVehicle`]), and the same at a SIMD width
//! for the batch engine ([`VehicleLanes`]): the plant alone (ideal torque) or with its reaction
//! wheels ([`WheelDrive`]), behind the one [`Vehicle`] interface the loop is written over.

use nalgebra::{RealField, SimdRealField, Vector3, Vector4};

use crate::actuators::drive::WheelDrive;
use crate::actuators::wheels::MAX_WHEELS;
use crate::plant::{LagrangeBody, Plant, RigidBody};
use crate::vehicle::{Vehicle, WheelSample};

/// Any vehicle of the core, chosen at run time: the loop is compiled once for all of them
/// (one `match` per call, as [`AnyController`](crate::AnyController) does for the laws).
/// Each variant computes exactly what it computes alone.
///
/// # Examples
/// ```
/// use geosmc::closed_loop::{run, Options, Recorder, Sample};
/// use geosmc::any_vehicle::AnyVehicle;
/// use geosmc::{AnyController, Inertia, Profile, Reference, RigidBody};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// struct Last(Option<Sample<f64>>);
/// impl Recorder<f64> for Last { fn record(&mut self, s: &Sample<f64>) { self.0 = Some(*s); } }
/// let m = Inertia::new(Matrix3::identity() * 6.0)?;
/// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
/// let (q0, options) = (Vector4::new(0.6, 0.8, 0.0, 0.0), Options::new(1e-2, 100)?);
/// let (mut a, mut b) = (Last(None), Last(None));
/// let mut law = AnyController::table1("gsmc", m).unwrap();
/// run(&AnyVehicle::Rigid(RigidBody::new(m)), &mut law, &r, &q0, &Vector3::zeros(), &options, &mut a).unwrap();
/// run(&RigidBody::new(m), &mut law, &r, &q0, &Vector3::zeros(), &options, &mut b).unwrap();
/// assert_eq!(a.0, b.0); // the same run, bit for bit
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyVehicle<T: RealField + Copy> {
    /// The rigid body in Euler's form, ideal torque.
    Rigid(RigidBody<T>),
    /// The rigid body in the Lagrangian form, ideal torque.
    Lagrange(LagrangeBody<T>),
    /// A body on reaction wheels.
    Wheels(WheelDrive<T>),
}

impl<T: RealField + Copy> Vehicle<T> for AnyVehicle<T> {
    type Extra = [T; MAX_WHEELS];
    type Drive = [T; MAX_WHEELS];

    fn start(&self) -> [T; MAX_WHEELS] {
        match self {
            Self::Wheels(d) => d.start(),
            _ => [T::zero(); MAX_WHEELS],
        }
    }

    fn momentum(&self, omega: &Vector3<T>, extra: &[T; MAX_WHEELS]) -> Option<Vector3<T>> {
        match self {
            Self::Wheels(d) => Outlined::momentum(d, omega, extra),
            _ => None,
        }
    }

    fn actuate(
        &self,
        tau_c: &Vector3<T>,
        omega: &Vector3<T>,
        extra: &[T; MAX_WHEELS],
        step: usize,
    ) -> (Vector3<T>, [T; MAX_WHEELS]) {
        match self {
            Self::Wheels(d) => Outlined::actuate(d, tau_c, omega, extra, step),
            _ => (*tau_c, [T::zero(); MAX_WHEELS]),
        }
    }

    fn advance(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        extra: &[T; MAX_WHEELS],
        tau: &Vector3<T>,
        drive: &[T; MAX_WHEELS],
        disturbance: &Vector3<T>,
        dt: T,
        step: usize,
    ) -> (Vector4<T>, Vector3<T>, [T; MAX_WHEELS]) {
        let ideal = |plant: &dyn Plant<T>| {
            let (q, omega) = plant.advance(q, omega, &(tau + disturbance), dt);
            (q, omega, *extra)
        };
        match self {
            Self::Rigid(p) => ideal(p),
            Self::Lagrange(p) => ideal(p),
            Self::Wheels(d) => {
                Outlined::advance(d, q, omega, extra, tau, drive, disturbance, dt, step)
            }
        }
    }

    fn finite(&self, extra: &[T; MAX_WHEELS]) -> u32 {
        match self {
            Self::Wheels(d) => d.finite(extra),
            _ => u32::MAX,
        }
    }

    fn wheels(&self, extra: &[T; MAX_WHEELS], drive: &[T; MAX_WHEELS]) -> Option<WheelSample<T>> {
        match self {
            Self::Wheels(d) => d.wheels(extra, drive),
            _ => None,
        }
    }
}

/// Any vehicle of the batch engine, in SIMD lanes: the rigid body or a body on reaction
/// wheels (the Lagrangian form runs only one run at a time). As [`AnyVehicle`] for one run,
/// the batched loop is compiled once for both (one `match` per call) rather than once per
/// vehicle, and each variant computes exactly what it computes alone, lane by lane. The wheel
/// stage is called through `S` ([`WheelCalls`]): its equations are not inlined into the loop.
///
/// # Examples
/// ```
/// use geosmc::actuators::{drive::WheelDrive, wheels::{WheeledBody, Wheels}};
/// use geosmc::vehicle::Vehicle;
/// use geosmc::any_vehicle::{Outlined, VehicleLanes};
/// use geosmc::{Inertia, RigidBody};
/// use nalgebra::{Matrix3, Vector3};
/// use simba::simd::AutoF64x2;
/// let m = Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
/// let drive = WheelDrive::new(WheeledBody::new(m, Wheels::pyramid(0.6, 0.01, 0.05, 600.0)?)?, &[0.0; 4])?;
/// let lanes = VehicleLanes::Wheels(WheelDrive::<AutoF64x2>::gather(&[drive, drive])?, Outlined);
/// let speeds = lanes.start();
/// assert!(lanes.momentum(&Vector3::zeros(), &speeds).is_some());
/// let rigid = VehicleLanes::<_, Outlined>::Rigid(RigidBody::new(Inertia::<AutoF64x2>::from_lanes(&[m, m]).unwrap()));
/// assert!(rigid.momentum(&Vector3::zeros(), &speeds).is_none());
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy)]
pub enum VehicleLanes<W: SimdRealField + Copy, S> {
    /// The rigid body in Euler's form, ideal torque.
    Rigid(RigidBody<W>),
    /// A body on reaction wheels, its stage called through `S`.
    Wheels(WheelDrive<W>, S),
}

impl<W: SimdRealField + Copy, S: WheelCalls<W>> Vehicle<W> for VehicleLanes<W, S>
where
    W::Element: RealField + Copy,
{
    type Extra = [W; MAX_WHEELS];
    type Drive = [W; MAX_WHEELS];

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn start(&self) -> [W; MAX_WHEELS] {
        match self {
            Self::Wheels(d, _) => d.start(),
            Self::Rigid(_) => [W::zero(); MAX_WHEELS],
        }
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn momentum(&self, omega: &Vector3<W>, extra: &[W; MAX_WHEELS]) -> Option<Vector3<W>> {
        match self {
            Self::Wheels(d, _) => S::momentum(d, omega, extra),
            Self::Rigid(_) => None,
        }
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn actuate(
        &self,
        tau_c: &Vector3<W>,
        omega: &Vector3<W>,
        extra: &[W; MAX_WHEELS],
        step: usize,
    ) -> (Vector3<W>, [W; MAX_WHEELS]) {
        match self {
            Self::Wheels(d, _) => S::actuate(d, tau_c, omega, extra, step),
            Self::Rigid(_) => (*tau_c, [W::zero(); MAX_WHEELS]),
        }
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn advance(
        &self,
        q: &Vector4<W>,
        omega: &Vector3<W>,
        extra: &[W; MAX_WHEELS],
        tau: &Vector3<W>,
        drive: &[W; MAX_WHEELS],
        disturbance: &Vector3<W>,
        dt: W,
        step: usize,
    ) -> (Vector4<W>, Vector3<W>, [W; MAX_WHEELS]) {
        match self {
            Self::Rigid(p) => {
                let (q, omega, ()) =
                    Vehicle::advance(p, q, omega, &(), tau, &(), disturbance, dt, step);
                (q, omega, *extra)
            }
            Self::Wheels(d, _) => S::advance(d, q, omega, extra, tau, drive, disturbance, dt, step),
        }
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn finite(&self, extra: &[W; MAX_WHEELS]) -> u32 {
        match self {
            Self::Wheels(d, _) => d.finite(extra),
            Self::Rigid(_) => u32::MAX,
        }
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn wheels(&self, extra: &[W; MAX_WHEELS], drive: &[W; MAX_WHEELS]) -> Option<WheelSample<W>> {
        match self {
            Self::Wheels(d, _) => d.wheels(extra, drive),
            Self::Rigid(_) => None,
        }
    }
}

/// How a loop over [`AnyVehicle`] or [`VehicleLanes`] calls the wheel stage: each call is one
/// function of its own, with the stage's equations inlined into it, so that the loop does not
/// grow by them (inlined, they made the batched ideal-torque loop 1.3× slower;
/// benches/README.md, "What the reaction wheels cost"). An implementation chooses what the
/// functions are compiled for: [`Outlined`] for the build's baseline, the batch engine's own for
/// the instruction set of its loop. Each computes exactly [`WheelDrive`]'s [`Vehicle`] calls.
///
/// # Examples
/// ```
/// use geosmc::actuators::{drive::WheelDrive, wheels::{WheeledBody, Wheels}};
/// use geosmc::vehicle::Vehicle;
/// use geosmc::any_vehicle::{Outlined, WheelCalls};
/// use geosmc::Inertia;
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
/// let d = WheelDrive::new(WheeledBody::new(m, Wheels::pyramid(0.6, 0.01, 0.05, 600.0)?)?, &[10.0; 4])?;
/// let (w, speeds) = (Vector3::new(0.1, 0.0, 0.0), d.start());
/// assert_eq!(<Outlined as WheelCalls<f64>>::momentum(&d, &w, &speeds), d.momentum(&w, &speeds));
/// let tau_c = Vector3::new(0.01, 0.0, -0.02);
/// assert_eq!(<Outlined as WheelCalls<f64>>::actuate(&d, &tau_c, &w, &speeds, 0), d.actuate(&tau_c, &w, &speeds, 0));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
pub trait WheelCalls<W: SimdRealField + Copy>: Copy
where
    W::Element: RealField + Copy,
{
    /// [`Vehicle::momentum`] of `d`.
    fn momentum(
        d: &WheelDrive<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
    ) -> Option<Vector3<W>>;
    /// [`Vehicle::actuate`] of `d`.
    fn actuate(
        d: &WheelDrive<W>,
        tau_c: &Vector3<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
        step: usize,
    ) -> (Vector3<W>, [W; MAX_WHEELS]);
    /// [`Vehicle::advance`] of `d`.
    #[allow(clippy::too_many_arguments)]
    fn advance(
        d: &WheelDrive<W>,
        q: &Vector4<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
        tau: &Vector3<W>,
        u: &[W; MAX_WHEELS],
        disturbance: &Vector3<W>,
        dt: W,
        step: usize,
    ) -> (Vector4<W>, Vector3<W>, [W; MAX_WHEELS]);
}

/// The wheel stage compiled for the build's baseline, one function per call.
///
/// # Examples
/// ```
/// use geosmc::actuators::{drive::WheelDrive, wheels::{WheeledBody, Wheels}};
/// use geosmc::vehicle::Vehicle;
/// use geosmc::any_vehicle::{Outlined, VehicleLanes};
/// use geosmc::Inertia;
/// use nalgebra::{Matrix3, Vector3};
/// let m = Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
/// let d = WheelDrive::new(WheeledBody::new(m, Wheels::pyramid(0.6, 0.01, 0.05, 600.0)?)?, &[10.0; 4])?;
/// let v = VehicleLanes::Wheels(d, Outlined); // the scalar as a width-1 batch
/// let w = Vector3::new(0.1, 0.0, 0.0);
/// assert_eq!(v.momentum(&w, &v.start()), d.momentum(&w, &d.start()));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct Outlined;

impl<W: SimdRealField + Copy> WheelCalls<W> for Outlined
where
    W::Element: RealField + Copy,
{
    #[inline(never)]
    fn momentum(
        d: &WheelDrive<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
    ) -> Option<Vector3<W>> {
        d.momentum(omega, speeds)
    }

    #[inline(never)]
    fn actuate(
        d: &WheelDrive<W>,
        tau_c: &Vector3<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
        step: usize,
    ) -> (Vector3<W>, [W; MAX_WHEELS]) {
        d.actuate(tau_c, omega, speeds, step)
    }

    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn advance(
        d: &WheelDrive<W>,
        q: &Vector4<W>,
        omega: &Vector3<W>,
        speeds: &[W; MAX_WHEELS],
        tau: &Vector3<W>,
        u: &[W; MAX_WHEELS],
        disturbance: &Vector3<W>,
        dt: W,
        step: usize,
    ) -> (Vector4<W>, Vector3<W>, [W; MAX_WHEELS]) {
        d.advance(q, omega, speeds, tau, u, disturbance, dt, step)
    }
}
