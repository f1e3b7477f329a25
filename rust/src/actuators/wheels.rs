//! Balanced reaction wheels on a rigid hub: Schaub & Junkins, *Analytical Mechanics of Space
//! Systems*, §4.5 (the form of Basilisk's `reactionWheelStateEffector` for balanced wheels).
//!
//! Notation: `M` is the inertia of the whole spacecraft about its centre of mass, wheels
//! included (each wheel as a rigid body, its spin inertia `J_s,i` about its axis `ĝᵢ`
//! included); `Ωᵢ` is wheel `i`'s speed relative to the hub; `uᵢ` the motor torque on wheel
//! `i` (the hub feels `−uᵢ ĝᵢ`); `L` an external torque. The system's angular momentum in the
//! body frame is `H = M ω + Σ J_s,i Ωᵢ ĝᵢ = [I_RW] ω + Σ h_s,i ĝᵢ`, with
//! `[I_RW] = M − Σ J_s,i ĝᵢ ĝᵢᵀ` and the wheel momenta `h_s,i = J_s,i (ĝᵢᵀ ω + Ωᵢ)`.
//!
//! The construction and its checks are scalar (`RealField`); the equations are written over
//! SIMD lanes (`SimdRealField`), so that `L` wheeled bodies, one per lane, step side by side
//! (the batch engine), each lane computing what its scalar body computes, bit for bit. The
//! wheel count, which wheels are seized and whether there is friction are the same in every
//! lane; the wheels' parameters and the body's inertia may differ.

use nalgebra::{Matrix3, RealField, SVector, SimdRealField, Vector3, Vector4, convert};

use super::friction::Friction;
use crate::error::{ParamError, Rule, finite_all, positive};
use crate::fixed::{cross, dot, mat_vec};
use crate::inertia::Inertia;
use crate::lanes::{gather, gather_matrix};
use crate::plant::{kinematics, renormalize_q};
use crate::precision::{Cast, kept, round};
use crate::rk4::{Rk4, System};
use crate::s3::rotation;

/// The most wheels a body carries (a four-wheel pyramid is the usual redundant set).
///
/// # Examples
/// ```
/// assert_eq!(geosmc::actuators::wheels::MAX_WHEELS, 4);
/// ```
pub const MAX_WHEELS: usize = 4;

/// One wheel: its spin axis in the body frame (normalized by [`Wheels::new`]), its spin
/// inertia `J_s` (kg m²), its motor torque limit (N m) and its speed limit (rad/s).
///
/// # Examples
/// ```
/// use geosmc::actuators::wheels::Wheel;
/// let w = Wheel { axis: nalgebra::Vector3::x(), spin_inertia: 0.01, max_torque: 0.1, max_speed: 600.0 };
/// assert_eq!(w.spin_inertia, 0.01);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheel<T: SimdRealField + Copy> {
    /// The spin axis `ĝ` (body frame).
    pub axis: Vector3<T>,
    /// The spin inertia `J_s` about `ĝ` (kg m²).
    pub spin_inertia: T,
    /// The motor torque limit `u_max` (N m).
    pub max_torque: T,
    /// The speed limit `Ω_max` (rad/s).
    pub max_speed: T,
}

/// Up to [`MAX_WHEELS`] wheels (fixed storage, no allocation); zero wheels is the rigid
/// body.
///
/// # Examples
/// ```
/// use geosmc::actuators::wheels::Wheels;
/// let w = Wheels::<f64>::pyramid(0.5, 0.01, 0.1, 600.0)?;
/// assert_eq!(w.len(), 4);
/// assert!((w.wheel(0).unwrap().axis.norm() - 1.0).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wheels<T: SimdRealField + Copy> {
    wheels: [Wheel<T>; MAX_WHEELS],
    count: usize,
    friction: [Friction<T>; MAX_WHEELS],
    /// Whether any wheel has friction (the equations skip it otherwise).
    rubs: bool,
}

impl<T: RealField + Copy> Wheels<T> {
    /// No wheels: the body alone.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::actuators::wheels::Wheels::<f64>::none().len(), 0);
    /// ```
    #[must_use]
    pub fn none() -> Self {
        let idle = Wheel {
            axis: Vector3::zeros(),
            spin_inertia: T::zero(),
            max_torque: T::zero(),
            max_speed: T::zero(),
        };
        Self {
            wheels: [idle; MAX_WHEELS],
            count: 0,
            friction: [Friction::none(); MAX_WHEELS],
            rubs: false,
        }
    }

    /// The wheels of `list`, each axis normalized.
    ///
    /// # Errors
    /// At most [`MAX_WHEELS`] wheels (`axes`); each axis finite and nonzero (`axes`); each
    /// spin inertia, torque limit and speed limit finite and positive.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{Wheel, Wheels};
    /// use nalgebra::Vector3;
    /// let w = Wheel { axis: Vector3::new(0.0, 0.0, 2.0), spin_inertia: 0.01, max_torque: 0.1, max_speed: 600.0 };
    /// assert_eq!(Wheels::new(&[w])?.wheel(0).unwrap().axis, Vector3::z());
    /// let flat = Wheel { axis: Vector3::zeros(), ..w };
    /// assert_eq!(Wheels::new(&[flat]).unwrap_err().to_string(), "axes: must be a nonzero vector");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(list: &[Wheel<T>]) -> Result<Self, ParamError> {
        if list.len() > MAX_WHEELS {
            return Err(ParamError::new(
                "axes",
                Rule::TooMany {
                    max: MAX_WHEELS as u32,
                },
            ));
        }
        let mut out = Self::none();
        for (slot, w) in out.wheels.iter_mut().zip(list) {
            let axis = finite_all(&w.axis, "axes")?;
            let axis = axis
                .try_normalize(T::zero())
                .ok_or(ParamError::new("axes", Rule::ZeroVector))?;
            *slot = Wheel {
                axis,
                spin_inertia: positive(w.spin_inertia, "spin_inertia")?,
                max_torque: positive(w.max_torque, "max_torque")?,
                max_speed: positive(w.max_speed, "max_speed")?,
            };
        }
        out.count = list.len();
        Ok(out)
    }

    /// Three wheels along the body axes x, y, z, alike.
    ///
    /// # Errors
    /// As [`Wheels::new`].
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::Wheels;
    /// assert_eq!(Wheels::<f64>::orthogonal(0.01, 0.1, 600.0)?.wheel(2).unwrap().axis, nalgebra::Vector3::z());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn orthogonal(spin_inertia: T, max_torque: T, max_speed: T) -> Result<Self, ParamError> {
        let wheel = |axis| Wheel {
            axis,
            spin_inertia,
            max_torque,
            max_speed,
        };
        Self::new(&[
            wheel(Vector3::x()),
            wheel(Vector3::y()),
            wheel(Vector3::z()),
        ])
    }

    /// Four wheels in a pyramid about the body z axis: wheel `i`'s axis has azimuth
    /// `45° + i·90°` in the x–y plane and elevation `cant` (rad) above it,
    /// `ĝᵢ = (cos cant cos αᵢ, cos cant sin αᵢ, sin cant)`, so that any three span 3-D when
    /// `0 < cant < 90°`.
    ///
    /// # Errors
    /// `cant` finite; the rest as [`Wheels::new`].
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::Wheels;
    /// let w = Wheels::<f64>::pyramid(0.6154797087, 0.01, 0.1, 600.0)?; // the 3-axis-equal cant
    /// let z: f64 = (0..4).map(|i| w.wheel(i).unwrap().axis.z).sum();
    /// assert!((z - 4.0 / 3f64.sqrt()).abs() < 1e-9);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn pyramid(
        cant: T,
        spin_inertia: T,
        max_torque: T,
        max_speed: T,
    ) -> Result<Self, ParamError> {
        let cant = crate::error::finite(cant, "cant")?;
        let quarter: T = convert(core::f64::consts::FRAC_PI_2);
        let eighth: T = convert(core::f64::consts::FRAC_PI_4);
        let wheel = |i: u8| {
            let azimuth = eighth + quarter * convert::<f64, T>(f64::from(i));
            Wheel {
                axis: Vector3::new(
                    cant.cos() * azimuth.cos(),
                    cant.cos() * azimuth.sin(),
                    cant.sin(),
                ),
                spin_inertia,
                max_torque,
                max_speed,
            }
        };
        Self::new(&[wheel(0), wheel(1), wheel(2), wheel(3)])
    }

    /// The same wheels with bearing friction, one [`Friction`] per wheel.
    ///
    /// # Errors
    /// One per wheel (`friction`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::{friction::Friction, wheels::Wheels};
    /// let w = Wheels::<f64>::orthogonal(0.01, 0.1, 600.0)?;
    /// let f = Friction::new(1e-3, 1e-6)?;
    /// assert_eq!(w.with_friction(&[f; 3])?.friction(2), Some(&f));
    /// assert_eq!(w.with_friction(&[f; 2]).unwrap_err().param, "friction");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn with_friction(mut self, friction: &[Friction<T>]) -> Result<Self, ParamError> {
        if friction.len() != self.count {
            let rule = Rule::NotOnePerLane { lanes: self.count };
            return Err(ParamError::new("friction", rule));
        }
        self.friction[..self.count].copy_from_slice(friction);
        self.rubs = friction.iter().any(|f| !f.is_none());
        Ok(self)
    }
}

impl<T: SimdRealField + Copy> Wheels<T> {
    /// The wheels `f(0), …, f(L − 1)` side by side, lane `i` holding `f(i)`'s parameters;
    /// the count and whether there is friction are `f(0)`'s (the caller checks that every
    /// lane has the same).
    pub(crate) fn gather<'a>(f: impl Fn(usize) -> &'a Wheels<T::Element>) -> Self
    where
        T::Element: RealField + Copy,
    {
        let first = f(0);
        Self {
            wheels: core::array::from_fn(|j| Wheel {
                axis: gather_matrix(|i| f(i).wheels[j].axis),
                spin_inertia: gather(|i| f(i).wheels[j].spin_inertia),
                max_torque: gather(|i| f(i).wheels[j].max_torque),
                max_speed: gather(|i| f(i).wheels[j].max_speed),
            }),
            count: first.count,
            friction: core::array::from_fn(|j| Friction::gather(|i| f(i).friction[j])),
            rubs: first.rubs,
        }
    }

    /// Whether any wheel has friction (the same in every lane of a batch).
    pub(crate) fn rubs(&self) -> bool {
        self.rubs
    }

    /// Wheel `i`'s friction, if there is a wheel `i`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::Wheels;
    /// assert!(Wheels::<f64>::orthogonal(0.01, 0.1, 600.0)?.friction(0).unwrap().is_none());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn friction(&self, i: usize) -> Option<&Friction<T>> {
        self.friction[..self.count].get(i)
    }

    /// The torques about the wheels' axes at speeds `speeds`: the motors' `u` plus the
    /// bearing friction.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn axial_torques(&self, speeds: &[T; MAX_WHEELS], u: &[T; MAX_WHEELS]) -> [T; MAX_WHEELS] {
        if !self.rubs {
            return *u;
        }
        let mut out = *u;
        for ((o, f), &s) in out.iter_mut().zip(&self.friction).zip(speeds) {
            *o += f.torque(s);
        }
        out
    }

    /// The number of wheels.
    ///
    /// # Examples
    /// ```
    /// assert_eq!(geosmc::actuators::wheels::Wheels::<f64>::none().len(), 0);
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are no wheels.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::actuators::wheels::Wheels::<f32>::none().is_empty());
    /// ```
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Wheel `i`, if there is one.
    ///
    /// # Examples
    /// ```
    /// assert!(geosmc::actuators::wheels::Wheels::<f64>::none().wheel(0).is_none());
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn wheel(&self, i: usize) -> Option<&Wheel<T>> {
        self.wheels[..self.count].get(i)
    }

    /// The present wheels.
    pub(crate) fn iter(&self) -> impl Iterator<Item = &Wheel<T>> {
        self.wheels[..self.count].iter()
    }

    /// `Σ J_s,i Ωᵢ ĝᵢ`, the wheels' momentum relative to the hub (body frame).
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn relative_momentum(&self, speeds: &[T; MAX_WHEELS]) -> Vector3<T> {
        let mut h = Vector3::zeros();
        for (w, &s) in self.iter().zip(speeds) {
            h += w.axis * (w.spin_inertia * s);
        }
        h
    }

    /// The wheel momenta `h_s,i = J_s,i (ĝᵢᵀ ω + Ωᵢ)` (0 past the last wheel): what
    /// Basilisk's `mrpFeedback` reads as the wheels' state.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::Wheels;
    /// use nalgebra::Vector3;
    /// let w = Wheels::<f64>::orthogonal(0.01, 0.1, 600.0)?;
    /// let h = w.momenta(&Vector3::new(1.0, 0.0, 0.0), &[100.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(h, [0.01 * 101.0, 0.0, 0.0, 0.0]);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn momenta(&self, omega: &Vector3<T>, speeds: &[T; MAX_WHEELS]) -> [T; MAX_WHEELS] {
        let mut h = [T::zero(); MAX_WHEELS];
        for ((out, w), &s) in h.iter_mut().zip(self.iter()).zip(speeds) {
            *out = w.spin_inertia * (dot(&w.axis, omega) + s);
        }
        h
    }
}

/// A hub with its wheels: the spacecraft of inertia `M` (wheels included) and the wheels.
///
/// # Examples
/// ```
/// use geosmc::actuators::wheels::{WheeledBody, Wheels};
/// use geosmc::Inertia;
/// use nalgebra::Matrix3;
/// let m = Inertia::new(Matrix3::from_diagonal(&nalgebra::Vector3::new(3.0, 4.0, 5.0)))?;
/// let body = WheeledBody::new(m, Wheels::pyramid(0.5, 0.01, 0.1, 600.0)?)?;
/// assert_eq!(body.wheels().len(), 4);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheeledBody<T: SimdRealField + Copy> {
    inertia: Inertia<T>,
    /// `[I_RW]⁻¹` with the seized wheels of each set (bit `i`: wheel `i`) counted in the hub.
    hub_inverse: [Matrix3<T>; 1 << MAX_WHEELS],
    wheels: Wheels<T>,
    /// The integrator (renormalizes `q` after each step by default).
    pub rk4: Rk4,
}

impl<T: RealField + Copy> WheeledBody<T> {
    /// The body of total inertia `inertia` carrying `wheels`.
    ///
    /// # Errors
    /// `[I_RW] = M − Σ J_s,i ĝᵢ ĝᵢᵀ` must be positive definite (`spin_inertia`,
    /// [`Rule::ExceedsBody`]): a wheel's spin inertia is part of `M`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use geosmc::Inertia;
    /// let m = Inertia::new(nalgebra::Matrix3::<f64>::identity() * 0.01)?;
    /// let e = WheeledBody::new(m, Wheels::orthogonal(0.02, 0.1, 600.0)?).unwrap_err();
    /// assert_eq!(e.param, "spin_inertia");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(inertia: Inertia<T>, wheels: Wheels<T>) -> Result<Self, ParamError> {
        let exceeds = || ParamError::new("spin_inertia", Rule::ExceedsBody);
        let mut hub_inverse = [*inertia.inverse(); 1 << MAX_WHEELS];
        for (seized, inverse) in hub_inverse.iter_mut().enumerate() {
            if wheels.is_empty() {
                break;
            }
            let mut hub = *inertia.matrix();
            for (_, w) in wheels
                .iter()
                .enumerate()
                .filter(|(i, _)| seized >> i & 1 == 0)
            {
                hub -= w.axis * w.axis.transpose() * w.spin_inertia;
            }
            *inverse = hub.cholesky().ok_or_else(exceeds)?.inverse();
            if !inverse.iter().all(|v| v.is_finite()) {
                return Err(exceeds());
            }
        }
        Ok(Self {
            inertia,
            hub_inverse,
            wheels,
            rk4: Rk4::default(),
        })
    }
}

impl<T: SimdRealField + Copy> WheeledBody<T>
where
    T::Element: RealField + Copy,
{
    /// The bodies `f(0), …, f(L − 1)` side by side, lane `i` holding `f(i)`'s inertia, hub
    /// inverses and wheels (built by [`WheeledBody::new`], so nothing is checked or
    /// factorized here); the wheel count, friction flag and integrator are `f(0)`'s (the
    /// caller checks that every lane has the same). `None` beyond
    /// [`MAX_LANES`](crate::lanes::MAX_LANES) lanes.
    pub(crate) fn gather<'a>(f: impl Fn(usize) -> &'a WheeledBody<T::Element>) -> Option<Self> {
        let last = T::LANES.checked_sub(1)?;
        let inertias: [Inertia<T::Element>; crate::lanes::MAX_LANES] =
            core::array::from_fn(|i| f(i.min(last)).inertia);
        Some(Self {
            inertia: Inertia::from_lanes(inertias.get(..T::LANES)?)?,
            hub_inverse: core::array::from_fn(|k| gather_matrix(|i| f(i).hub_inverse[k])),
            wheels: Wheels::gather(|i| &f(i).wheels),
            rk4: f(0).rk4,
        })
    }

    /// The wheels.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// assert!(WheeledBody::new(m, Wheels::none())?.wheels().is_empty());
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn wheels(&self) -> &Wheels<T> {
        &self.wheels
    }

    /// The inertia `M` of the whole body, wheels included.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// let m = geosmc::Inertia::new(nalgebra::Matrix3::<f64>::identity())?;
    /// assert_eq!(WheeledBody::new(m, Wheels::none())?.inertia(), &m);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn inertia(&self) -> &Inertia<T> {
        &self.inertia
    }

    /// The equations of motion of a hub with balanced wheels (Schaub & Junkins §4.5):
    /// `[I_RW] ω̇ = −ω × (M ω + Σ J_s,i Ωᵢ ĝᵢ) − Σ uᵢ ĝᵢ + L` and
    /// `J_s,i Ω̇ᵢ = uᵢ − J_s,i ĝᵢᵀ ω̇`, with `uᵢ` the motor torque plus the bearing
    /// friction at `Ωᵢ` ([`Friction::torque`]) when the wheels have friction. Derived here from Euler's law for the whole
    /// spacecraft, `Ḣ + ω × H = L` with `H = M ω + Σ J_s,i Ωᵢ ĝᵢ`, and each wheel's own
    /// `J_s,i (ĝᵢᵀ ω̇ + Ω̇ᵢ) = uᵢ`, which eliminates `Ω̇` from the first. Returns `(ω̇, Ω̇)`. With no wheels this is eq:DynB,
    /// computed as [`crate::plant::euler_dynamics`] computes it.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use geosmc::{plant::euler_dynamics, Inertia};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(3.0, 4.0, 5.0)))?;
    /// let (w, tau) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(0.01, 0.0, -0.02));
    /// let (w_dot, _) = WheeledBody::new(m, Wheels::none())?.rates(&w, &[0.0; 4], &[0.0; 4], &tau);
    /// assert_eq!(w_dot, euler_dynamics(&m, &w, &tau)); // no wheels: the rigid body, bit for bit
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn rates(
        &self,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        u: &[T; MAX_WHEELS],
        torque: &Vector3<T>,
    ) -> (Vector3<T>, [T; MAX_WHEELS]) {
        self.rates_seized(omega, speeds, u, torque, 0)
    }

    /// [`WheeledBody::rates`] with the wheels of `seized` (bit `i`: wheel `i`) locked to the
    /// hub: their speed stays 0 (`Ω̇ᵢ = 0`, whatever torque the bearing then carries, which is
    /// internal), and they turn with the hub as part of its inertia (`[I_RW]` keeps their
    /// `J_s,i ĝᵢĝᵢᵀ`). Their motor torques are ignored.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = geosmc::Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let (_, s_dot) = body.rates_seized(&Vector3::x(), &[0.0; 4], &[0.05; 4], &Vector3::zeros(), 0b010);
    /// assert_eq!(s_dot[1], 0.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn rates_seized(
        &self,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        u: &[T; MAX_WHEELS],
        torque: &Vector3<T>,
        seized: u32,
    ) -> (Vector3<T>, [T; MAX_WHEELS]) {
        let mut h = mat_vec(self.inertia.matrix(), omega);
        let mut applied = *torque;
        let u = &self.wheels.axial_torques(speeds, u);
        let free = |i: usize| seized >> i & 1 == 0;
        if !self.wheels.is_empty() {
            h += self.wheels.relative_momentum(speeds);
            for (i, (w, &ui)) in self.wheels.iter().zip(u).enumerate() {
                if free(i) {
                    applied -= w.axis * ui;
                }
            }
        }
        let hub_inverse = &self.hub_inverse[seized as usize % (1 << MAX_WHEELS)];
        let omega_dot = mat_vec(hub_inverse, &(cross(&h, omega) + applied));
        let mut speed_dot = [T::zero(); MAX_WHEELS];
        for (i, ((out, w), &ui)) in speed_dot
            .iter_mut()
            .zip(self.wheels.iter())
            .zip(u)
            .enumerate()
        {
            if free(i) {
                *out = ui / w.spin_inertia - dot(&w.axis, &omega_dot);
            }
        }
        (omega_dot, speed_dot)
    }

    /// Wheel `wheel` seizes: its speed relative to the hub drops to 0 at once, and its
    /// momentum `J_s Ωᵢ ĝᵢ` goes to the whole body (`M ω⁺ = M ω + J_s,i Ωᵢ ĝᵢ`), so the
    /// system's angular momentum is unchanged (the energy is not: the seizure is inelastic).
    /// Returns the new `(ω, Ω)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = geosmc::Inertia::new(Matrix3::<f64>::identity() * 2.0)?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let (w, s) = body.seize(&Vector3::zeros(), &[100.0, 0.0, 0.0, 0.0], 0);
    /// assert_eq!((w, s[0]), (Vector3::new(0.5, 0.0, 0.0), 0.0)); // 1 N m s over 2 kg m²
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// assert_eq!(body.momentum(&q, &w, &s), body.momentum(&q, &Vector3::zeros(), &[100.0, 0.0, 0.0, 0.0]));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn seize(
        &self,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        wheel: usize,
    ) -> (Vector3<T>, [T; MAX_WHEELS]) {
        let mut out = *speeds;
        let Some(w) = self.wheels.wheel(wheel) else {
            return (*omega, out);
        };
        let kick = mat_vec(
            self.inertia.inverse(),
            &(w.axis * (w.spin_inertia * speeds[wheel])),
        );
        out[wheel] = T::zero();
        (omega + kick, out)
    }

    /// One RK4 step of length `dt` of `(q, ω, Ω)` under held motor torques `u` and external
    /// torque `torque`; `q` renormalized after the step (as [`crate::RigidBody`] does).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use geosmc::{Inertia, RigidBody};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = Inertia::new(Matrix3::from_diagonal(&Vector3::new(3.0, 4.0, 5.0)))?;
    /// let (q, w, tau) = (Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::new(0.1, -0.2, 0.3), Vector3::x());
    /// let (q1, w1, _) = WheeledBody::new(m, Wheels::none())?.step(&q, &w, &[0.0; 4], &[0.0; 4], &tau, 1e-3);
    /// assert_eq!((q1, w1), RigidBody::new(m).step(&q, &w, &tau, 1e-3)); // bit for bit
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn step(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        u: &[T; MAX_WHEELS],
        torque: &Vector3<T>,
        dt: T,
    ) -> (Vector4<T>, Vector3<T>, [T; MAX_WHEELS]) {
        self.step_seized(q, omega, speeds, u, torque, dt, 0)
    }

    /// [`WheeledBody::step`] with the wheels of `seized` locked to the hub
    /// ([`WheeledBody::rates_seized`]).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = geosmc::Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let q = Vector4::new(1.0, 0.0, 0.0, 0.0);
    /// let (_, _, s) = body.step_seized(&q, &Vector3::x(), &[0.0; 4], &[0.05; 4], &Vector3::zeros(), 1e-3, 0b001);
    /// assert_eq!(s[0], 0.0);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[allow(clippy::too_many_arguments)]
    #[must_use]
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    pub fn step_seized(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
        u: &[T; MAX_WHEELS],
        torque: &Vector3<T>,
        dt: T,
        seized: u32,
    ) -> (Vector4<T>, Vector3<T>, [T; MAX_WHEELS]) {
        let system = Held {
            body: self,
            u,
            torque,
            seized,
        };
        // From an array: nalgebra's `zeros()` and `fixed_rows_mut` are generic code the
        // compiler can leave out of line in the lanes (`fixed.rs`).
        let mut a = [T::zero(); STATE];
        a[..4].copy_from_slice(q.as_slice());
        a[4..7].copy_from_slice(omega.as_slice());
        a[7..].copy_from_slice(speeds);
        let x = SVector::<T, STATE>::from(a);
        let y = self.rk4.step(&system, T::zero(), &x, dt);
        let mut out = [T::zero(); MAX_WHEELS];
        for (i, o) in out.iter_mut().enumerate().take(self.wheels.len()) {
            *o = y[7 + i];
        }
        (
            y.fixed_rows::<4>(0).into(),
            y.fixed_rows::<3>(4).into(),
            out,
        )
    }

    /// The system's angular momentum in the inertial frame, `R(q) (M ω + Σ J_s,i Ωᵢ ĝᵢ)`:
    /// constant without an external torque, whatever the motor torques.
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use nalgebra::{Matrix3, Vector3, Vector4};
    /// let m = geosmc::Inertia::new(Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// let h = body.momentum(&Vector4::new(1.0, 0.0, 0.0, 0.0), &Vector3::zeros(), &[100.0, 0.0, 0.0, 0.0]);
    /// assert_eq!(h, Vector3::new(1.0, 0.0, 0.0));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn momentum(
        &self,
        q: &Vector4<T>,
        omega: &Vector3<T>,
        speeds: &[T; MAX_WHEELS],
    ) -> Vector3<T> {
        let h = mat_vec(self.inertia.matrix(), omega) + self.wheels.relative_momentum(speeds);
        mat_vec(&rotation(q), &h)
    }

    /// The kinetic energy `½ ωᵀ [I_RW] ω + ½ Σ J_s,i (ĝᵢᵀ ω + Ωᵢ)²`, whose rate is the motor
    /// work `Σ uᵢ Ωᵢ` plus `ωᵀ L` (plus the friction's, `Σ u_f,i Ωᵢ ≤ 0`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::actuators::wheels::{WheeledBody, Wheels};
    /// use nalgebra::{Matrix3, Vector3};
    /// let m = geosmc::Inertia::new(Matrix3::<f64>::identity())?;
    /// let body = WheeledBody::new(m, Wheels::orthogonal(0.01, 0.1, 600.0)?)?;
    /// assert!((body.energy(&Vector3::zeros(), &[100.0, 0.0, 0.0, 0.0]) - 50.0).abs() < 1e-12);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn energy(&self, omega: &Vector3<T>, speeds: &[T; MAX_WHEELS]) -> T {
        let half: T = convert(0.5);
        let mut hub = *self.inertia.matrix();
        let mut wheels = T::zero();
        for (w, &s) in self.wheels.iter().zip(speeds) {
            hub -= w.axis * w.axis.transpose() * w.spin_inertia;
            let spin = dot(&w.axis, omega) + s;
            wheels += w.spin_inertia * spin * spin;
        }
        half * (dot(omega, &mat_vec(&hub, omega)) + wheels)
    }
}

/// The state `(q, ω, Ω)`: 4 + 3 + [`MAX_WHEELS`].
const STATE: usize = 7 + MAX_WHEELS;

/// The body under held torques, as an ODE for RK4.
struct Held<'a, T: SimdRealField + Copy> {
    body: &'a WheeledBody<T>,
    u: &'a [T; MAX_WHEELS],
    torque: &'a Vector3<T>,
    seized: u32,
}

impl<T: SimdRealField + Copy> System<T, STATE> for Held<'_, T>
where
    T::Element: RealField + Copy,
{
    // Inlined into the wheel stage's step, so that it is compiled for the stage's
    // instruction set: out of line it ran at the baseline's, 44 % of an AVX2 wheel lane-step
    // (benches/README.md, "The ideal loop by stage").
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn rhs(&self, _t: T, x: &SVector<T, STATE>) -> SVector<T, STATE> {
        let q = Vector4::new(x[0], x[1], x[2], x[3]);
        let omega = Vector3::new(x[4], x[5], x[6]);
        let mut speeds = [T::zero(); MAX_WHEELS];
        for (i, s) in speeds.iter_mut().enumerate() {
            *s = x[7 + i];
        }
        let (omega_dot, speed_dot) =
            self.body
                .rates_seized(&omega, &speeds, self.u, self.torque, self.seized);
        let mut a = [T::zero(); STATE];
        a[..4].copy_from_slice(kinematics(&q, &omega).as_slice());
        a[4..7].copy_from_slice(omega_dot.as_slice());
        a[7..].copy_from_slice(&speed_dot);
        SVector::<T, STATE>::from(a)
    }

    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn renormalize(&self, x: &mut SVector<T, STATE>) {
        renormalize_q(x);
    }
}

impl<T: RealField + Copy> Cast for Wheels<T> {
    type In<U: RealField + Copy> = Wheels<U>;

    /// Every wheel's axis, inertia and limits and its friction rounded (the axes are not
    /// normalized again).
    fn cast<U: RealField + Copy>(&self) -> Wheels<U> {
        Wheels {
            wheels: self.wheels.map(|w| Wheel {
                axis: w.axis.map(round),
                spin_inertia: round(w.spin_inertia),
                max_torque: round(w.max_torque),
                max_speed: round(w.max_speed),
            }),
            count: self.count,
            friction: self.friction.map(|f| f.cast()),
            rubs: self.rubs,
        }
    }

    /// The axes, inertias, limits and friction, each named, must keep their meaning in `U`.
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        for (w, f) in self.wheels.iter().zip(&self.friction).take(self.count) {
            kept::<T, U>("axes", w.axis.as_slice())?;
            kept::<T, U>("spin_inertia", &[w.spin_inertia])?;
            kept::<T, U>("max_torque", &[w.max_torque])?;
            kept::<T, U>("max_speed", &[w.max_speed])?;
            f.check::<U>()?;
        }
        Ok(())
    }
}

impl<T: RealField + Copy> Cast for WheeledBody<T> {
    type In<U: RealField + Copy> = WheeledBody<U>;

    /// The inertia, the hub inverses and the wheels rounded (not recomputed, as
    /// [`Inertia`]'s cast).
    fn cast<U: RealField + Copy>(&self) -> WheeledBody<U> {
        WheeledBody {
            inertia: self.inertia.cast(),
            hub_inverse: self.hub_inverse.map(|m| m.map(round)),
            wheels: self.wheels.cast(),
            rk4: self.rk4,
        }
    }

    /// The inertia (`inertia`), the wheels and the hub inverses (`spin_inertia`) must keep
    /// their meaning in `U`.
    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        self.inertia.check_cast::<U>("inertia")?;
        self.wheels.check::<U>()?;
        for m in &self.hub_inverse {
            kept::<T, U>("spin_inertia", m.as_slice())?;
        }
        Ok(())
    }
}
