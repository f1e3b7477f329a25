//! Proportional-derivative feedback on an attitude error, with the exact tracking
//! feed-forward ([`feed_forward`]): the shape the quaternion PD law and Lee's SO(3) law share.
//!
//! `τ = −k e(q_e) − K ω_e + FF`
//!
//! with a scalar attitude gain `k > 0`, a rate gain `K` (3×3 SPD) and an attitude error
//! `e(q_e)` ([`AttitudeError`]): `q⃗_e` for the quaternion PD law, `e_R = ½(R_eᵀ − R_e)^∨` for
//! Lee's. With `M̂ = M` the feed-forward leaves the error dynamics
//! `M ω̇_e = −k e(q_e) − K ω_e` (the module documentation of [`feed_forward`]), so the two laws
//! differ only in `e`, and their equilibria are its zeros: `q_e = ±1̄` for `q⃗_e`, every
//! `q0,e = 0` besides for `e_R = 2 q0,e q⃗_e`.

use core::fmt::Debug;
use core::marker::PhantomData;

use geosmc_derive::Law;
use nalgebra::{Matrix3, RealField, SimdRealField, Vector3, Vector4};

use super::feedforward::feed_forward;
use super::{Command, Controller, Desired, Diagnostics, matched};
use crate::error::{ParamError, positive};
use crate::fixed::{add, mat_vec, neg, scale, sub};
use crate::inertia::{Inertia, check_gain};
use crate::tracking::TrackingError;

/// The attitude error of a [`Feedback`] law, with the law's names: everything that tells the
/// quaternion PD law and Lee's law apart.
///
/// # Examples
/// ```
/// use geosmc::controllers::feedback::AttitudeError;
/// use geosmc::controllers::{geometric_so3::So3, quaternion_pd::Quaternion};
/// assert_eq!((Quaternion::ATTITUDE_GAIN, So3::ATTITUDE_GAIN), ("k_p", "k_R"));
/// assert_eq!((Quaternion::MATCHED, So3::MATCHED), (2.0, 1.0)); // k_p = 2λK, k_R = λK
/// ```
pub trait AttitudeError: Copy + Debug + PartialEq + 'static {
    /// The law's name in the registry (`"quaternion_pd"`).
    const NAME: &'static str;
    /// Its class name in Python.
    const CLASS: &'static str;
    /// Its label for plots and tables.
    const LABEL: &'static str;
    /// What the law is and computes, with its source.
    const SUMMARY: &'static str;
    /// The API name of the attitude gain `k` (`"k_p"`, `"k_R"`).
    const ATTITUDE_GAIN: &'static str;
    /// Its documentation.
    const ATTITUDE_GAIN_DOC: &'static str;
    /// The API name of the rate gain `K` (`"k_d"`, `"k_Omega"`).
    const RATE_GAIN: &'static str;
    /// Its documentation.
    const RATE_GAIN_DOC: &'static str;
    /// Table 1's matched attitude gain as a multiple of `λK` ([`matched::attitude_gain`]).
    const MATCHED: f64;

    /// The error `e(q_e)` of a tracking error.
    fn error<T: SimdRealField + Copy>(e: &TrackingError<T>) -> Vector3<T>;
}

/// A PD law on the attitude error `E` (the module documentation): the model `M̂`, the
/// attitude gain `k` and the rate gain `K`.
///
/// # Examples
/// ```
/// use geosmc::controllers::{GeometricSo3, QuaternionPd};
/// use geosmc::{Controller, Desired, Inertia};
/// use nalgebra::{Matrix3, Vector3, Vector4};
/// let m = Inertia::new(Matrix3::<f64>::identity() * 6.0)?;
/// let (mut pd, mut lee) = (QuaternionPd::new(m, 1.0, Matrix3::identity())?, GeometricSo3::new(m, 1.0, Matrix3::identity())?);
/// let d = Desired::new(Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros(), 0.0);
/// let q = Vector4::new(0.8, 0.6, 0.0, 0.0); // q⃗_e = [0.6, 0, 0], e_R = 2 q0,e q⃗_e = [0.96, 0, 0]
/// assert!((pd.command(&q, &Vector3::zeros(), &d).tau[0] + 0.6).abs() < 1e-15);
/// assert!((lee.command(&q, &Vector3::zeros(), &d).tau[0] + 0.96).abs() < 1e-15);
/// # Ok::<(), geosmc::ParamError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Law)]
#[law(name = E::NAME, class = E::CLASS, label = E::LABEL, summary = E::SUMMARY)]
pub struct Feedback<T: SimdRealField + Copy, E: AttitudeError> {
    /// The controller's model `M̂`.
    #[law(model)]
    inertia: Inertia<T>,
    /// The attitude gain `k > 0`.
    #[law(param = E::ATTITUDE_GAIN, doc = E::ATTITUDE_GAIN_DOC, rule = positive)]
    attitude_gain: T,
    /// The rate gain `K`, symmetric positive definite.
    #[law(param = E::RATE_GAIN, doc = E::RATE_GAIN_DOC, rule = check_gain)]
    rate_gain: Matrix3<T>,
    error: PhantomData<E>,
}

impl<T: RealField + Copy, E: AttitudeError> Feedback<T, E> {
    /// The law with model `M̂`, the attitude gain `k` and the rate gain `K`.
    ///
    /// # Errors
    /// `k` not finite or not positive; `K` not finite, symmetric or positive definite (each
    /// named as the law names it).
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::{GeometricSo3, QuaternionPd};
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::<f64>::identity())?;
    /// assert_eq!(QuaternionPd::new(m, 0.0, Matrix3::identity()).unwrap_err().param, "k_p");
    /// assert_eq!(GeometricSo3::new(m, 1.0, -Matrix3::identity()).unwrap_err().param, "k_Omega");
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    pub fn new(
        inertia: Inertia<T>,
        attitude_gain: T,
        rate_gain: Matrix3<T>,
    ) -> Result<Self, ParamError> {
        Ok(Self {
            inertia,
            attitude_gain: positive(attitude_gain, E::ATTITUDE_GAIN)?,
            rate_gain: check_gain(rate_gain, E::RATE_GAIN)?,
            error: PhantomData,
        })
    }

    /// Matched to Table 1's GSMC ([`matched`]): `k = E::MATCHED · λK`, `K = K I3 + λ M̂`.
    ///
    /// # Examples
    /// ```
    /// use geosmc::controllers::{GeometricSo3, QuaternionPd};
    /// use geosmc::Inertia;
    /// use nalgebra::Matrix3;
    /// let m = Inertia::new(Matrix3::identity() * 10.0)?;
    /// let (pd, lee) = (QuaternionPd::<f64>::table1(m), GeometricSo3::<f64>::table1(m));
    /// assert!((pd.attitude_gain() - 0.6).abs() < 1e-15); // 2 λ K
    /// assert!((lee.attitude_gain() - 0.3).abs() < 1e-15); // λ K
    /// assert_eq!(*pd.rate_gain(), Matrix3::identity() * 4.0); // K + λ M̂
    /// # Ok::<(), geosmc::ParamError>(())
    /// ```
    #[must_use]
    pub fn table1(inertia: Inertia<T>) -> Self {
        Self {
            attitude_gain: matched::attitude_gain(E::MATCHED),
            rate_gain: matched::rate_gain(&inertia),
            inertia,
            error: PhantomData,
        }
    }
}

impl<T: SimdRealField + Copy, E: AttitudeError> Controller<T> for Feedback<T, E> {
    /// `τ = −k e(q_e) − K ω_e + FF`.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn command(&mut self, q: &Vector4<T>, omega: &Vector3<T>, d: &Desired<T>) -> Command<T> {
        let e = TrackingError::new(q, omega, &d.q_d, &d.omega_d);
        // −k e − K ω_e + FF
        let feedback = sub(
            &scale(&neg(&E::error(&e)), self.attitude_gain),
            &mat_vec(&self.rate_gain, &e.omega_e),
        );
        let tau = add(
            &feedback,
            &feed_forward(&self.inertia, omega, &e, &d.omega_d_dot),
        );
        Command {
            tau,
            diagnostics: Some(Diagnostics::default()),
            error: Some(e),
        }
    }

    /// The law has neither a sliding variable nor a sign.
    #[cfg_attr(any(target_arch = "x86_64", target_arch = "aarch64"), inline(always))]
    fn diagnostics(&self, _q: &Vector4<T>, _omega: &Vector3<T>, _d: &Desired<T>) -> Diagnostics<T> {
        Diagnostics::default()
    }

    /// No internal state.
    fn reset(&mut self) {}
}
