//! The rigid body (eq:KinQ, eq:DynB): one RK4 step under a held torque, `q` renormalized.

use geosmc::{Plant, RigidBody};

use crate::controller::{Real, arg, inertia};
use crate::ffi::{Slot, slot, slot_of, status, vector, write};
use crate::status::{GeosmcError, GeosmcStatus, report};

/// Storage for a rigid body in single precision; initialize with
/// `geosmc_rigid_body_init_f32`.
#[repr(C)]
pub struct GeosmcRigidBodyF32 {
    tag: u32,
    storage: [u64; 12],
}
slot_of!(GeosmcRigidBodyF32, RigidBody<f32>, 0x7262_0432);

/// Storage for a rigid body in double precision; initialize with
/// `geosmc_rigid_body_init_f64`.
#[repr(C)]
pub struct GeosmcRigidBodyF64 {
    tag: u32,
    storage: [u64; 24],
}
slot_of!(GeosmcRigidBodyF64, RigidBody<f64>, 0x7262_0864);

/// # Safety
/// `out`, `err` `NULL` or caller-owned; `m` `NULL` or 9 values.
unsafe fn init<T: Real, H: Slot<RigidBody<T>>>(
    out: *mut H,
    m: *const T,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    let made = (|| -> Result<(), crate::status::Refusal> {
        // SAFETY: the function's contract.
        let (out, m) = unsafe { (arg(slot(out), "out")?, inertia(m)?) };
        out.put(RigidBody::new(m));
        Ok(())
    })();
    report(err, made)
}

/// eq:KinQ, eq:DynB — one step.
///
/// # Safety
/// `body` `NULL` or initialized; arrays `NULL` or of 4 (quaternions) or 3 values.
#[allow(clippy::too_many_arguments)]
unsafe fn step<T: Real, H: Slot<RigidBody<T>>>(
    body: *mut H,
    q: *const T,
    omega: *const T,
    tau: *const T,
    dt: T,
    q_out: *mut T,
    omega_out: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract, for every pointer below.
    let body = unsafe { slot(body) }?.get()?;
    let (q, omega, tau) = unsafe {
        (
            vector::<T, 4>(q)?,
            vector::<T, 3>(omega)?,
            vector::<T, 3>(tau)?,
        )
    };
    let finite = |v: &[T]| v.iter().all(|x| x.is_finite());
    if !(finite(q.as_slice()) && finite(omega.as_slice()) && finite(tau.as_slice())) {
        return Err(GeosmcStatus::NotFinite);
    }
    if !(dt.is_finite() && dt > T::zero()) {
        return Err(GeosmcStatus::NotPositive);
    }
    if q.norm_squared() == T::zero() {
        return Err(GeosmcStatus::ZeroQuaternion);
    }
    let (q1, omega1) = body.advance(&q, &omega, &tau, dt);
    if !(finite(q1.as_slice()) && finite(omega1.as_slice())) {
        return Err(GeosmcStatus::StateNotFinite);
    }
    unsafe {
        write(q_out, &q1)?;
        write(omega_out, &omega1)
    }
}

/// A rigid body of inertia `inertia[9]` (row-major; symmetric, positive definite, a rigid
/// body's: each principal moment at most the sum of the other two).
///
/// # Safety
/// `out`, `err` `NULL` or caller-owned; `inertia` `NULL` or 9 floats.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_rigid_body_init_f32(
    out: *mut GeosmcRigidBodyF32,
    inertia: *const f32,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    unsafe { init(out, inertia, err) }
}

/// As [`geosmc_rigid_body_init_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_rigid_body_init_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_rigid_body_init_f64(
    out: *mut GeosmcRigidBodyF64,
    inertia: *const f64,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    unsafe { init(out, inertia, err) }
}

/// eq:KinQ, eq:DynB — advances `(q[4], omega[3])` by one RK4 step of `dt` (s) under the body
/// torque `tau[3]` held over the step, renormalizing `q`, into `(q_out, omega_out)` (which
/// may be `q` and `omega`). `GEOSMC_STATUS_STATE_NOT_FINITE` if the step overflows.
///
/// # Safety
/// `body` `NULL` or initialized; arrays `NULL` or of the sizes named.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_rigid_body_step_f32(
    body: *mut GeosmcRigidBodyF32,
    q: *const f32,
    omega: *const f32,
    tau: *const f32,
    dt: f32,
    q_out: *mut f32,
    omega_out: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { step(body, q, omega, tau, dt, q_out, omega_out) })
}

/// As [`geosmc_rigid_body_step_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_rigid_body_step_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_rigid_body_step_f64(
    body: *mut GeosmcRigidBodyF64,
    q: *const f64,
    omega: *const f64,
    tau: *const f64,
    dt: f64,
    q_out: *mut f64,
    omega_out: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { step(body, q, omega, tau, dt, q_out, omega_out) })
}
