//! Reference trajectories `(q_d(t), ω_d(t), ω̇_d(t))` with `q̇_d = ½ J(q_d) ω_d` (§4.1).

use nalgebra::{RealField, SVector, Vector3, Vector4, convert};

use crate::controllers::Desired;
use crate::error::{ParamError, Rule, finite, finite_all};
use crate::plant::kinematics;
use crate::precision::{Cast, round};
use crate::rk4::{Rk4, System};
use crate::s3::{exp, identity, normalize, qmul, unit};

/// A desired body rate `ω_d(t)`: constant, or a sinusoid about a constant.
///
/// # Examples
/// ```
/// use geosmc::Profile;
/// use nalgebra::Vector3;
/// let p = Profile::constant(Vector3::new(0.0, 0.0, 0.1))?; // the paper's §5
/// assert_eq!(p.rate(3.0), (Vector3::new(0.0, 0.0, 0.1), Vector3::zeros()));
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile<T: RealField + Copy> {
    kind: Kind<T>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind<T: RealField + Copy> {
    Constant(Vector3<T>),
    Sinusoid {
        offset: Vector3<T>,
        amplitude: Vector3<T>,
        frequency: T,
    },
}

impl<T: RealField + Copy> Cast for Profile<T> {
    type In<U: RealField + Copy> = Profile<U>;

    fn cast<U: RealField + Copy>(&self) -> Profile<U> {
        let kind = match self.kind {
            Kind::Constant(w) => Kind::Constant(w.map(round)),
            Kind::Sinusoid {
                offset,
                amplitude,
                frequency,
            } => Kind::Sinusoid {
                offset: offset.map(round),
                amplitude: amplitude.map(round),
                frequency: round(frequency),
            },
        };
        Profile { kind }
    }

    fn check<U: RealField + Copy>(&self) -> Result<(), ParamError> {
        use crate::precision::kept;
        match self.kind {
            Kind::Constant(w) => kept::<T, U>("omega_d", w.as_slice()),
            Kind::Sinusoid {
                offset,
                amplitude,
                frequency,
            } => {
                kept::<T, U>("omega_d", offset.as_slice())?;
                kept::<T, U>("omega_d_amplitude", amplitude.as_slice())?;
                kept::<T, U>("omega_d_frequency", &[frequency])
            }
        }
    }
}

impl<T: RealField + Copy> Profile<T> {
    /// A constant `ω_d` (rad/s); then `q_d(t) = q_d(0) ⊗ exp(t ω_d)` in closed form.
    ///
    /// # Errors
    /// `omega_d` must be finite.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Profile;
    /// use nalgebra::Vector3;
    /// assert!(Profile::constant(Vector3::new(0.0, 0.0, 0.1)).is_ok());
    /// assert_eq!(Profile::constant(Vector3::new(f64::NAN, 0.0, 0.0)).unwrap_err().param, "omega_d");
    /// ```
    pub fn constant(omega_d: Vector3<T>) -> Result<Self, ParamError> {
        Ok(Self {
            kind: Kind::Constant(finite_all(&omega_d, "omega_d")?),
        })
    }

    /// `ω_d(t) = offset + amplitude ⊙ sin(frequency t)` componentwise (rad/s, rad/s);
    /// `q_d(t)` is integrated with the plant's RK4. A zero amplitude is the constant
    /// profile.
    ///
    /// # Errors
    /// `omega_d`, `omega_d_amplitude` and `omega_d_frequency` must be finite, and a nonzero
    /// amplitude needs a nonzero frequency (at frequency 0 it would have no effect at all:
    /// [`Rule::OnlyWith`], naming `omega_d_amplitude`).
    ///
    /// # Examples
    /// ```
    /// use geosmc::Profile;
    /// use nalgebra::Vector3;
    /// let p = Profile::sinusoid(Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0), 2.0)?;
    /// let (w, w_dot) = p.rate(0.0);
    /// assert_eq!((w[0], w_dot[0]), (0.0, 0.2));
    /// let e = Profile::sinusoid(Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0), 0.0).unwrap_err();
    /// assert_eq!(e.to_string(), "omega_d_amplitude: applies only with a nonzero omega_d_frequency");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn sinusoid(
        offset: Vector3<T>,
        amplitude: Vector3<T>,
        frequency: T,
    ) -> Result<Self, ParamError> {
        let offset = finite_all(&offset, "omega_d")?;
        let amplitude = finite_all(&amplitude, "omega_d_amplitude")?;
        let frequency = finite(frequency, "omega_d_frequency")?;
        if amplitude == Vector3::zeros() {
            return Self::constant(offset);
        }
        if frequency == T::zero() {
            let rule = Rule::OnlyWith("a nonzero omega_d_frequency");
            return Err(ParamError::new("omega_d_amplitude", rule));
        }
        Ok(Self {
            kind: Kind::Sinusoid {
                offset,
                amplitude,
                frequency,
            },
        })
    }

    /// `(ω_d(t), ω̇_d(t))`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Profile;
    /// use nalgebra::Vector3;
    /// let p = Profile::sinusoid(Vector3::new(0.0, 0.0, 0.1), Vector3::new(0.0, 0.0, 0.05), 1.0)?;
    /// let (w, _) = p.rate(core::f64::consts::FRAC_PI_2);
    /// assert!((w[2] - 0.15).abs() < 1e-15);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn rate(&self, t: T) -> (Vector3<T>, Vector3<T>) {
        match self.kind {
            Kind::Constant(w) => (w, Vector3::zeros()),
            Kind::Sinusoid {
                offset,
                amplitude,
                frequency,
            } => {
                let (s, c) = (frequency * t).sin_cos();
                (offset + amplitude * s, amplitude * (c * frequency))
            }
        }
    }

    /// The constant rate, if the profile is constant.
    ///
    /// # Examples
    /// ```
    /// use geosmc::Profile;
    /// use nalgebra::Vector3;
    /// let w = Vector3::new(0.0, 0.0, 0.1);
    /// assert_eq!(Profile::constant(w)?.constant_rate(), Some(w));
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn constant_rate(&self) -> Option<Vector3<T>> {
        match self.kind {
            Kind::Constant(w) => Some(w),
            Kind::Sinusoid { .. } => None,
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
///
/// # Examples
/// ```
/// use geosmc::{Profile, Reference};
/// use nalgebra::{Vector3, Vector4};
/// let w = Vector3::new(0.0, 0.0, core::f64::consts::PI); // half a turn per second about z
/// let mut r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(w)?)?;
/// r.advance(1.0);
/// assert!((r.desired().q_d - Vector4::new(0.0, 0.0, 0.0, 1.0)).norm() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T: RealField + Copy> {
    q_d0: Vector4<T>,
    profile: Profile<T>,
    q_d: Vector4<T>,
    t: T,
    /// The increment `exp(ω_d Δt)` of a constant rate, the `Δt` it is for, and the steps
    /// taken with it since `q_d` was last evaluated in closed form.
    delta: Vector4<T>,
    delta_t: T,
    since_anchor: u32,
}

/// A constant-rate reference is advanced by the increment `exp(ω_d Δt)` (one product instead
/// of a sine and a cosine) and re-evaluated in closed form every `anchor_every` steps, so
/// the rounding of the products cannot accumulate: 1000 steps in f64 (≤ ~1e-13), and
/// `ANCHOR_EVERY_SINGLE` in a precision as coarse as f32, where 1000 products drifted by
/// 2.3e-5 against 2.4e-6 at 100 (tests/f32.rs).
const ANCHOR_EVERY: u32 = 1000;
const ANCHOR_EVERY_SINGLE: u32 = 100;

fn anchor_every<T: RealField + Copy>() -> u32 {
    if T::default_epsilon() > convert(1e-10) {
        ANCHOR_EVERY_SINGLE
    } else {
        ANCHOR_EVERY
    }
}

/// The largest `|ω_d · residual|²` (rad²) that [`exp_small`] takes: 0.05 rad, where its
/// truncation error `φ⁴/384` is 1.6e-8.
const SMALL_ANGLE_SQ: f64 = 0.0025;

/// `exp(θ)` on S³ ([`s3::exp`](crate::s3::exp), eq:KinQ integrated at a constant rate) for a
/// small rotation vector, `φ = |θ|`, by the Taylor series of `(cos φ/2, sin(φ/2) θ/φ)` to
/// second order: `(1 − φ²/8, θ/2 (1 − φ²/24))`. Not `s3::exp` itself: that evaluates a cosine
/// at every angle, which is the cost the residual step avoids.
fn exp_small<T: RealField + Copy>(theta: &Vector3<T>) -> Vector4<T> {
    let phi_sq = theta.norm_squared();
    let v = theta * (convert::<f64, T>(0.5) * (T::one() - phi_sq / convert(24.0)));
    Vector4::new(T::one() - phi_sq / convert(8.0), v[0], v[1], v[2])
}

impl<T: RealField + Copy> Reference<T> {
    /// The trajectory from `q_d0` with the rate profile `profile`.
    ///
    /// # Errors
    /// `q_d0` must be a finite, nonzero quaternion; it is normalized unless unit to
    /// round-off (see [`unit()`]).
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let p = Profile::constant(Vector3::zeros())?;
    /// assert!(Reference::new(Vector4::new(2.0, 0.0, 0.0, 0.0), p).is_ok());
    /// assert_eq!(Reference::new(Vector4::zeros(), p).unwrap_err().param, "q_d0");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(q_d0: Vector4<T>, profile: Profile<T>) -> Result<Self, ParamError> {
        let q_d0 = unit(&q_d0, "q_d0")?;
        Ok(Self {
            q_d0,
            profile,
            q_d: q_d0,
            t: T::zero(),
            delta: identity(),
            delta_t: T::zero(),
            since_anchor: ANCHOR_EVERY,
        })
    }

    /// `q_d(0)`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let q = Vector4::new(0.5, 0.5, -0.5, 0.5);
    /// assert_eq!(Reference::new(q, Profile::constant(Vector3::zeros())?)?.q_d0(), q);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn q_d0(&self) -> Vector4<T> {
        self.q_d0
    }

    /// The rate profile.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let p = Profile::constant(Vector3::new(0.0, 0.0, 0.1))?;
    /// assert_eq!(*Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), p)?.profile(), p);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn profile(&self) -> &Profile<T> {
        &self.profile
    }

    /// The desired motion at the current time.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let w = Vector3::new(0.0, 0.0, 0.1);
    /// let r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(w)?)?;
    /// assert_eq!(r.desired().omega_d, w);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn desired(&self) -> Desired<T> {
        let (omega_d, omega_d_dot) = self.profile.rate(self.t);
        Desired::new(self.q_d, omega_d, omega_d_dot, self.t)
    }

    /// The current time.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let mut r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::zeros())?)?;
    /// r.advance(0.25);
    /// assert_eq!(r.time(), 0.25);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn time(&self) -> T {
        self.t
    }

    /// Advances from the current time to `t1` (the caller passes `t1 = (k+1) dt`, so time
    /// does not accumulate round-off). A constant rate has `q_d(t) = q_d(0) ⊗ exp(t ω_d)` in
    /// closed form, and so `q_d(t + Δt) = q_d(t) ⊗ exp(Δt ω_d)`: steps of one length use that
    /// increment, with the closed form every 1000 steps (100 in f32; `anchor_every`). A
    /// time-varying rate takes
    /// one RK4 step of eq:KinQ.
    ///
    /// "One length" is within 1e-9 relative. A step that differs from the last by no more than
    /// the rounding of `t` and `t1` to `T` (2 ε |t| each) is the same step on a rounded time
    /// grid: it takes the increment and then `exp` of the residual by its Taylor series
    /// (`exp_small`, residual angle ≤ 0.05 rad). In f32, `(k+1) dt − k dt` at `t = 70 s`
    /// differs from `dt` by up to 0.8 %, so without this every f32 step fell back to the
    /// closed form, a sine and a cosine (about 1,000 of the 3,200 instructions of an f32
    /// closed-loop step on the Cortex-M4F, measured); with the stale increment instead, the
    /// residuals added up to 7e-4 rad in 1000 steps. In f64 the residuals of a fixed `dt` are
    /// below 1e-9 relative, so f64 runs take the same path as before, bit for bit.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let p = Profile::sinusoid(Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0), 1.0)?;
    /// let mut r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), p)?;
    /// for k in 1..=1000 { r.advance(k as f64 * 1e-3); }
    /// // ∫₀¹ 0.1 sin t dt = 0.1 (1 − cos 1) about x.
    /// let angle = 0.1 * (1.0 - 1f64.cos());
    /// assert!((r.desired().q_d[1] - (angle / 2.0).sin()).abs() < 1e-12);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn advance(&mut self, t1: T) {
        self.q_d = match self.profile.kind {
            Kind::Constant(w) => {
                let dt = t1 - self.t;
                // The part of `dt` that is the rounding of `t` and `t1` to `T`, not a new
                // step length (see above); it is exact, `t1 − t` being exact.
                let residual = dt - self.delta_t;
                let exact = residual.abs() <= self.delta_t * convert::<f64, T>(1e-9);
                let rounded = !exact && {
                    let rounding = (self.t.abs() + t1.abs()) * T::default_epsilon();
                    residual.abs() <= rounding * convert(2.0)
                        && (w * residual).norm_squared() <= convert(SMALL_ANGLE_SQ)
                };
                if (exact || rounded) && self.since_anchor < anchor_every::<T>() {
                    self.since_anchor += 1;
                    let mut q = qmul(&self.q_d, &self.delta);
                    if !exact {
                        q = qmul(&q, &exp_small(&(w * residual)));
                    }
                    q / q.norm()
                } else {
                    self.since_anchor = 0;
                    self.delta_t = dt;
                    self.delta = exp(&(w * dt));
                    qmul(&self.q_d0, &exp(&(w * t1)))
                }
            }
            Kind::Sinusoid { .. } => {
                Rk4::default().step(&self.profile, self.t, &self.q_d, t1 - self.t)
            }
        };
        self.t = t1;
    }

    /// Back to `t = 0`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::{Profile, Reference};
    /// use nalgebra::{Vector3, Vector4};
    /// let mut r = Reference::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Profile::constant(Vector3::z())?)?;
    /// let start = r.desired();
    /// r.advance(1.0);
    /// r.reset();
    /// assert_eq!(r.desired(), start);
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn reset(&mut self) {
        self.q_d = self.q_d0;
        self.t = T::zero();
        self.since_anchor = ANCHOR_EVERY;
    }
}
