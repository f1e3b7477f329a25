//! The desired trajectory of the paper's §5: `q_d(0)` and a constant body rate `ω_d`.

use geosmc::{Profile, Reference};

use crate::controller::{Real, arg};
use crate::ffi::{Slot, slot, slot_of, status, vector, write};
use crate::status::{GeosmcError, GeosmcStatus, report};

/// Storage for a reference in single precision; initialize with
/// `geosmc_reference_init_f32`.
#[repr(C)]
pub struct GeosmcReferenceF32 {
    tag: u32,
    storage: [u64; 16],
}
slot_of!(GeosmcReferenceF32, Reference<f32>, 0x7266_0432);

/// Storage for a reference in double precision; initialize with
/// `geosmc_reference_init_f64`.
#[repr(C)]
pub struct GeosmcReferenceF64 {
    tag: u32,
    storage: [u64; 28],
}
slot_of!(GeosmcReferenceF64, Reference<f64>, 0x7266_0864);

/// # Safety
/// `out`, `err` `NULL` or caller-owned; `q_d0` `NULL` or 4 values, `omega_d` 3.
unsafe fn init<T: Real, H: Slot<Reference<T>>>(
    out: *mut H,
    q_d0: *const T,
    omega_d: *const T,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    let made = (|| -> Result<(), crate::status::Refusal> {
        // SAFETY: the function's contract.
        let (out, q_d0, omega_d) = unsafe {
            (
                arg(slot(out), "out")?,
                arg(vector::<T, 4>(q_d0), "q_d0")?,
                arg(vector::<T, 3>(omega_d), "omega_d")?,
            )
        };
        out.put(Reference::new(q_d0, Profile::constant(omega_d)?)?);
        Ok(())
    })();
    report(err, made)
}

/// # Safety
/// `r` `NULL` or initialized; outputs `NULL` or of 4, 3, 3 and 1 values.
unsafe fn desired<T: Real, H: Slot<Reference<T>>>(
    r: *mut H,
    q_d: *mut T,
    omega_d: *mut T,
    omega_d_dot: *mut T,
) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract, for every pointer below.
    let d = unsafe { slot(r) }?.get()?.desired();
    unsafe {
        write(q_d, &d.q_d)?;
        write(omega_d, &d.omega_d)?;
        write(omega_d_dot, &d.omega_d_dot)
    }
}

/// # Safety
/// `r` `NULL` or initialized.
unsafe fn advance<T: Real, H: Slot<Reference<T>>>(r: *mut H, t1: T) -> Result<(), GeosmcStatus> {
    // SAFETY: the function's contract.
    let r = unsafe { slot(r) }?.get()?;
    if !t1.is_finite() {
        return Err(GeosmcStatus::NotFinite);
    }
    r.advance(t1);
    Ok(())
}

/// The reference `q_d(t) = q_d0 ⊗ exp(ω_d t)` from `q_d0[4]` (normalized) with the constant
/// body rate `omega_d[3]` (rad/s), at `t = 0`.
///
/// # Safety
/// `out`, `err` `NULL` or caller-owned; `q_d0` `NULL` or 4 floats, `omega_d` 3.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_init_f32(
    out: *mut GeosmcReferenceF32,
    q_d0: *const f32,
    omega_d: *const f32,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    unsafe { init(out, q_d0, omega_d, err) }
}

/// As [`geosmc_reference_init_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_reference_init_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_init_f64(
    out: *mut GeosmcReferenceF64,
    q_d0: *const f64,
    omega_d: *const f64,
    err: *mut GeosmcError,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    unsafe { init(out, q_d0, omega_d, err) }
}

/// The desired `q_d[4]`, `omega_d[3]` and `omega_d_dot[3]` at the reference's current time.
///
/// # Safety
/// `r` `NULL` or initialized; outputs `NULL` or of the sizes named.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_desired_f32(
    r: *mut GeosmcReferenceF32,
    q_d: *mut f32,
    omega_d: *mut f32,
    omega_d_dot: *mut f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { desired(r, q_d, omega_d, omega_d_dot) })
}

/// As [`geosmc_reference_desired_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_reference_desired_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_desired_f64(
    r: *mut GeosmcReferenceF64,
    q_d: *mut f64,
    omega_d: *mut f64,
    omega_d_dot: *mut f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { desired(r, q_d, omega_d, omega_d_dot) })
}

/// Moves the reference to time `t1` (s). The closed loop calls it with `t1 = (k + 1) dt`
/// after step `k`, as `geosmc.simulate` does.
///
/// # Safety
/// `r` `NULL` or initialized.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_advance_f32(
    r: *mut GeosmcReferenceF32,
    t1: f32,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { advance(r, t1) })
}

/// As [`geosmc_reference_advance_f32`], in double precision.
///
/// # Safety
/// As [`geosmc_reference_advance_f32`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn geosmc_reference_advance_f64(
    r: *mut GeosmcReferenceF64,
    t1: f64,
) -> GeosmcStatus {
    // SAFETY: forwarded contract.
    status(unsafe { advance(r, t1) })
}
