//! The MEKF of attitude and gyro bias (Lefferts, Markley & Shuster 1982; Markley & Crassidis
//! 2014, ch. 6): the estimator a flight loop runs between its sensors and its controller.
//! Per gyro sample, `propagate` with the reading; at a star-tracker exposure, `capture` (if
//! the measurement will arrive later) and, when it arrives, `update` with it; hand
//! `estimate` and `rate` to the controller. The equations are `rust/src/estimation/mekf.rs`.

use geosmc::estimation::Mekf;
use geosmc::s3::unit;
use nalgebra::Vector3;

use crate::controller::{Real, arg};
use crate::ffi::{Slot, matrix3, slot, slot_of, status, vector, write};
use crate::status::{GeosmcError, GeosmcStatus, Refusal, report};

/// Storage for a MEKF in single precision; initialize with `geosmc_mekf_init_f32`.
#[repr(C)]
pub struct GeosmcMekfF32 {
    tag: u32,
    storage: [u64; 40],
}
slot_of!(GeosmcMekfF32, Mekf<f32>, 0x6d6b_0432);

/// Storage for a MEKF in double precision; initialize with `geosmc_mekf_init_f64`.
#[repr(C)]
pub struct GeosmcMekfF64 {
    tag: u32,
    storage: [u64; 80],
}
slot_of!(GeosmcMekfF64, Mekf<f64>, 0x6d6b_0864);

fn finite<T: Real>(v: &[T]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn sigma<T: Real>(x: T, name: &'static str) -> Result<T, Refusal> {
    Ok(geosmc::error::sigma(x, name)?)
}

/// # Safety
/// `out`, `err` `NULL` or caller-owned; `q0` `NULL` or 4 values, `bias0` `NULL` or 3.
#[allow(clippy::too_many_arguments)]
unsafe fn init<T: Real, H: Slot<Mekf<T>>>(
    out: *mut H,
    q0: *const T,
    bias0: *const T,
    sigmas: [T; 4],
    err: *mut GeosmcError,
) -> GeosmcStatus {
    let made = (|| -> Result<(), Refusal> {
        // SAFETY: the function's contract, for every pointer below.
        let out = arg(unsafe { slot(out) }, "out")?;
        let q0 = arg(unsafe { vector::<T, 4>(q0) }, "q0")?;
        let b0 = arg(unsafe { vector::<T, 3>(bias0) }, "bias0")?;
        let q0 = unit(&q0, "q0")?;
        if !finite(b0.as_slice()) {
            return Err(Refusal::Arg(
                GeosmcStatus::NotFinite,
                "bias0",
                "must be finite",
            ));
        }
        let [a, b, v, u] = sigmas;
        let (a, b) = (sigma(a, "attitude_sigma")?, sigma(b, "bias_sigma")?);
        let (v, u) = (
            sigma(v, "angle_random_walk")?,
            sigma(u, "rate_random_walk")?,
        );
        out.put(Mekf::new(q0, b0, a, b, v, u));
        Ok(())
    })();
    report(err, made)
}

/// # Safety
/// `m` `NULL` or initialized; `omega_gyro` `NULL` or 3 values.
unsafe fn propagate<T: Real, H: Slot<Mekf<T>>>(
    m: *mut H,
    omega_gyro: *const T,
    dt: T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let f = unsafe { slot(m) }?.get()?;
    let w = unsafe { vector::<T, 3>(omega_gyro) }?;
    if !finite(w.as_slice()) {
        return Err(GeosmcStatus::NotFinite);
    }
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(GeosmcStatus::NotPositive);
    }
    let mut next = *f;
    next.propagate(&w, dt);
    if !finite(next.covariance().as_slice()) || !finite(next.attitude().as_slice()) {
        return Err(GeosmcStatus::StateNotFinite);
    }
    *f = next;
    Ok(())
}

/// # Safety
/// `m` `NULL` or initialized; `q_meas` `NULL` or 4 values, `r` `NULL` or 9; `nis` `NULL` or 1.
unsafe fn update<T: Real, H: Slot<Mekf<T>>>(
    m: *mut H,
    q_meas: *const T,
    r: *const T,
    nis: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let f = unsafe { slot(m) }?.get()?;
    let (q, r) = unsafe { (vector::<T, 4>(q_meas)?, matrix3(r)?) };
    if !(finite(q.as_slice()) && finite(r.as_slice())) {
        return Err(GeosmcStatus::NotFinite);
    }
    let q = unit(&q, "q_meas").map_err(|e| GeosmcStatus::from(e.rule))?;
    if (r - r.transpose()).iter().any(|x| *x != T::zero()) {
        return Err(GeosmcStatus::NotSymmetric);
    }
    if nalgebra::linalg::Cholesky::new(r).is_none() {
        return Err(GeosmcStatus::NotPositiveDefinite);
    }
    let mut next = *f;
    let innovation = next
        .update(&q, &r)
        .ok_or(GeosmcStatus::NotPositiveDefinite)?;
    if !finite(next.covariance().as_slice()) {
        return Err(GeosmcStatus::StateNotFinite);
    }
    *f = next;
    if !nis.is_null() {
        // SAFETY: `nis` points to one writable value (the function's contract).
        unsafe { nis.write(innovation.nis) };
    }
    Ok(())
}

/// # Safety
/// `m` `NULL` or initialized; outputs `NULL` or of 4, 3 and 6 values.
unsafe fn estimate<T: Real, H: Slot<Mekf<T>>>(
    m: *mut H,
    q_out: *mut T,
    bias_out: *mut T,
    sigma_out: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let f = unsafe { slot(m) }?.get()?;
    let (a, b) = (f.sigma_attitude(), f.sigma_bias());
    let sigma = nalgebra::Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2]);
    unsafe {
        write(q_out, &f.attitude())?;
        write(bias_out, &f.bias())?;
        if sigma_out.is_null() {
            return Ok(());
        }
        write(sigma_out, &sigma)
    }
}

/// # Safety
/// `m` `NULL` or initialized; `omega_gyro`, `omega_out` `NULL` or of 3 values.
unsafe fn rate<T: Real, H: Slot<Mekf<T>>>(
    m: *mut H,
    omega_gyro: *const T,
    omega_out: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let f = unsafe { slot(m) }?.get()?;
    let w = unsafe { vector::<T, 3>(omega_gyro) }?;
    if !finite(w.as_slice()) {
        return Err(GeosmcStatus::NotFinite);
    }
    unsafe { write(omega_out, &f.rate(&w)) }
}

/// # Safety
/// `boresight` `NULL` or 3 values, `r_out` `NULL` or 9.
unsafe fn covariance<T: Real>(
    cross: T,
    about: T,
    boresight: *const T,
    r_out: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let b: Vector3<T> = unsafe { vector::<T, 3>(boresight) }?;
    let r = geosmc::sensors::star_tracker::covariance(cross, about, &b)
        .map_err(|e| GeosmcStatus::from(e.rule))?;
    if r_out.is_null() {
        return Err(GeosmcStatus::NullPointer);
    }
    for i in 0..3 {
        for j in 0..3 {
            // SAFETY: `r_out` points to 9 writable values (the function's contract).
            unsafe { r_out.add(3 * i + j).write(r[(i, j)]) };
        }
    }
    Ok(())
}

/// A MEKF at the estimate `q0[4]` (a nonzero quaternion, normalized here) and gyro bias
/// `bias0[3]` (rad/s), with `P₀ = diag(attitude_sigma² I, bias_sigma² I)` (rad, rad/s), for a
/// gyro of angle random walk `angle_random_walk` (rad/s^½) and rate random walk
/// `rate_random_walk` (rad/s^{3/2}); all σ ≥ 0.
///
/// # Safety
/// `out`, `err` `NULL` or caller-owned; `q0` `NULL` or 4 floats, `bias0` `NULL` or 3.
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn geosmc_mekf_init_f32(
    out: *mut GeosmcMekfF32,
    q0: *const f32,
    bias0: *const f32,
    attitude_sigma: f32,
    bias_sigma: f32,
    angle_random_walk: f32,
    rate_random_walk: f32,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    let sigmas = [
        attitude_sigma,
        bias_sigma,
        angle_random_walk,
        rate_random_walk,
    ];
    // SAFETY: forwarded contract.
    unsafe { init(out, q0, bias0, sigmas, err) }
}

/// As [`geosmc_mekf_init_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_init_f32`].
#[unsafe(no_mangle)]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn geosmc_mekf_init_f64(
    out: *mut GeosmcMekfF64,
    q0: *const f64,
    bias0: *const f64,
    attitude_sigma: f64,
    bias_sigma: f64,
    angle_random_walk: f64,
    rate_random_walk: f64,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    let sigmas = [
        attitude_sigma,
        bias_sigma,
        angle_random_walk,
        rate_random_walk,
    ];
    // SAFETY: forwarded contract.
    unsafe { init(out, q0, bias0, sigmas, err) }
}

/// Advances the estimate and its covariance over `dt` (s, > 0) with the gyro reading
/// `omega_gyro[3]` (rad/s) held: `q̂ ← q̂ ⊗ exp((ω_m − b̂) dt)`, `P ← Φ P Φᵀ + Q`. A state that
/// would become non-finite is refused and the filter left as it was.
///
/// # Safety
/// `m` `NULL` or an initialized handle nobody else uses during the call; `omega_gyro`
/// `NULL` or 3 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_propagate_f32(
    m: *mut GeosmcMekfF32,
    omega_gyro: *const f32,
    dt: f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { propagate(m, omega_gyro, dt) })
}

/// As [`geosmc_mekf_propagate_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_propagate_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_propagate_f64(
    m: *mut GeosmcMekfF64,
    omega_gyro: *const f64,
    dt: f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { propagate(m, omega_gyro, dt) })
}

/// Marks the exposure time of a star-tracker measurement that will arrive later: the next
/// `geosmc_mekf_update_*` applies its measurement at this time, exactly (the filter carries
/// the cross-covariance). Call it after the propagation to that time.
///
/// # Safety
/// `m` `NULL` or an initialized handle nobody else uses during the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_capture_f32(m: *mut GeosmcMekfF32) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(
        unsafe { slot(m) }
            .and_then(|s| s.get())
            .map(|f| f.capture()),
    )
}

/// As [`geosmc_mekf_capture_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_capture_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_capture_f64(m: *mut GeosmcMekfF64) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(
        unsafe { slot(m) }
            .and_then(|s| s.get())
            .map(|f| f.capture()),
    )
}

/// Applies a star-tracker measurement `q_meas[4]` (`q ⊗ exp(v)`, `v ~ N(0, R)` in the body
/// frame) with covariance `r[9]` (row-major, symmetric; see
/// `geosmc_star_tracker_covariance_*`; positive definite), taken at the last
/// `geosmc_mekf_capture_*` or, with none pending, now. Joseph form, then the reset. Writes
/// the normalized innovation squared to `nis` unless it is `NULL`. Refuses (and changes
/// nothing, the pending capture included) an `r` that is not symmetric positive definite.
///
/// # Safety
/// `m` `NULL` or an initialized handle nobody else uses during the call; `q_meas` `NULL` or
/// 4 floats, `r` `NULL` or 9, `nis` `NULL` or 1.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_update_f32(
    m: *mut GeosmcMekfF32,
    q_meas: *const f32,
    r: *const f32,
    nis: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { update(m, q_meas, r, nis) })
}

/// As [`geosmc_mekf_update_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_update_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_update_f64(
    m: *mut GeosmcMekfF64,
    q_meas: *const f64,
    r: *const f64,
    nis: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { update(m, q_meas, r, nis) })
}

/// The attitude estimate `q_out[4]`, the bias estimate `bias_out[3]` (rad/s) and, unless
/// `sigma_out` is `NULL`, the filter's 1σ `sigma_out[6]`: attitude (rad) then bias (rad/s).
///
/// # Safety
/// `m` `NULL` or an initialized handle; `q_out` `NULL` or 4 floats, `bias_out` `NULL` or
/// 3, `sigma_out` `NULL` or 6.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_estimate_f32(
    m: *mut GeosmcMekfF32,
    q_out: *mut f32,
    bias_out: *mut f32,
    sigma_out: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { estimate(m, q_out, bias_out, sigma_out) })
}

/// As [`geosmc_mekf_estimate_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_estimate_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_estimate_f64(
    m: *mut GeosmcMekfF64,
    q_out: *mut f64,
    bias_out: *mut f64,
    sigma_out: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { estimate(m, q_out, bias_out, sigma_out) })
}

/// The rate estimate `omega_out[3] = omega_gyro − b̂` (rad/s) for a gyro reading
/// `omega_gyro[3]`: what the controller is given with `geosmc_mekf_estimate_*`'s attitude.
///
/// # Safety
/// `m` `NULL` or an initialized handle; arrays `NULL` or of 3 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_rate_f32(
    m: *mut GeosmcMekfF32,
    omega_gyro: *const f32,
    omega_out: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { rate(m, omega_gyro, omega_out) })
}

/// As [`geosmc_mekf_rate_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_mekf_rate_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_mekf_rate_f64(
    m: *mut GeosmcMekfF64,
    omega_gyro: *const f64,
    omega_out: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { rate(m, omega_gyro, omega_out) })
}

/// A star tracker's error covariance in the body frame, `r_out[9]` (row-major):
/// `σ_c² I + (σ_b² − σ_c²) b̂ b̂ᵀ` for 1σ errors `cross_boresight` and `about_boresight`
/// (rad, ≥ 0) and the boresight `boresight[3]` (nonzero; normalized here).
///
/// # Safety
/// `boresight` `NULL` or 3 floats, `r_out` `NULL` or 9.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_star_tracker_covariance_f32(
    cross_boresight: f32,
    about_boresight: f32,
    boresight: *const f32,
    r_out: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { covariance(cross_boresight, about_boresight, boresight, r_out) })
}

/// As [`geosmc_star_tracker_covariance_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_star_tracker_covariance_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_star_tracker_covariance_f64(
    cross_boresight: f64,
    about_boresight: f64,
    boresight: *const f64,
    r_out: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { covariance(cross_boresight, about_boresight, boresight, r_out) })
}
