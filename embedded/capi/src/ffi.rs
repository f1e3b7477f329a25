//! Reading C arrays and keeping core objects in caller-owned opaque storage.

use nalgebra::{Matrix3, Matrix4, RealField, SMatrix, SVector};

use crate::status::GeosmcStatus;

/// Copies `N` values from a C array; `NULL` is [`GeosmcStatus::NullPointer`].
///
/// # Safety
/// `p` is `NULL` or points to `N` readable values.
pub(crate) unsafe fn array<T: Copy + Default, const N: usize>(
    p: *const T,
) -> Result<[T; N], GeosmcStatus> {
    if p.is_null() {
        return Err(GeosmcStatus::NullPointer);
    }
    let mut out = [T::default(); N];
    // SAFETY: `p` points to `N` values (the function's contract); `out` does not overlap it.
    unsafe { core::ptr::copy_nonoverlapping(p, out.as_mut_ptr(), N) };
    Ok(out)
}

/// A vector from a C array of `N` values.
///
/// # Safety
/// As [`array`].
pub(crate) unsafe fn vector<T: RealField + Copy + Default, const N: usize>(
    p: *const T,
) -> Result<SVector<T, N>, GeosmcStatus> {
    // SAFETY: forwarded contract.
    Ok(SVector::from(unsafe { array::<T, N>(p) }?))
}

/// A 3×3 matrix from a row-major C array of 9 values.
///
/// # Safety
/// As [`array`].
pub(crate) unsafe fn matrix3<T: RealField + Copy + Default>(
    p: *const T,
) -> Result<Matrix3<T>, GeosmcStatus> {
    // SAFETY: forwarded contract.
    let a = unsafe { array::<T, 9>(p) }?;
    Ok(SMatrix::from_fn(|i, j| a[3 * i + j]))
}

/// A 4×4 matrix from a row-major C array of 16 values.
///
/// # Safety
/// As [`array`].
pub(crate) unsafe fn matrix4<T: RealField + Copy + Default>(
    p: *const T,
) -> Result<Matrix4<T>, GeosmcStatus> {
    // SAFETY: forwarded contract.
    let a = unsafe { array::<T, 16>(p) }?;
    Ok(SMatrix::from_fn(|i, j| a[4 * i + j]))
}

/// Writes `v` to a C array; `NULL` is [`GeosmcStatus::NullPointer`].
///
/// # Safety
/// `p` is `NULL` or points to `N` writable values.
pub(crate) unsafe fn write<T: RealField + Copy, const N: usize>(
    p: *mut T,
    v: &SVector<T, N>,
) -> Result<(), GeosmcStatus> {
    if p.is_null() {
        return Err(GeosmcStatus::NullPointer);
    }
    // SAFETY: `p` points to `N` writable values (the function's contract); `v` is ours.
    unsafe { core::ptr::copy_nonoverlapping(v.as_ptr(), p, N) };
    Ok(())
}

/// Caller-owned storage for a core value `V`: a tag word set by [`Slot::put`] and enough
/// 8-byte words for `V` (checked at compile time where each handle is declared).
pub(crate) trait Slot<V: Copy>: Sized {
    /// The tag of an initialized slot of this kind.
    const TAG: u32;
    /// The tag word.
    fn tag(&mut self) -> &mut u32;
    /// The storage, as a pointer to `V`.
    fn storage(&mut self) -> *mut V;

    /// Stores `v` and marks the slot initialized.
    fn put(&mut self, v: V) {
        // SAFETY: the storage is large and aligned enough for `V` (the handle's compile-time
        // check), and `V: Copy` has no destructor to skip.
        unsafe { self.storage().write(v) };
        *self.tag() = Self::TAG;
    }

    /// The stored value, if the slot was initialized.
    fn get(&mut self) -> Result<&mut V, GeosmcStatus> {
        if *self.tag() != Self::TAG {
            return Err(GeosmcStatus::NotInitialized);
        }
        // SAFETY: the tag is only set by `put`, which wrote a valid `V` there.
        Ok(unsafe { &mut *self.storage() })
    }
}

/// The slot behind a C pointer; `NULL` is [`GeosmcStatus::NullPointer`].
///
/// # Safety
/// `p` is `NULL` or points to a handle the caller owns and nobody else uses during the call.
pub(crate) unsafe fn slot<'a, H>(p: *mut H) -> Result<&'a mut H, GeosmcStatus> {
    // SAFETY: the function's contract.
    unsafe { p.as_mut() }.ok_or(GeosmcStatus::NullPointer)
}

/// Makes `$name` (a `#[repr(C)]` struct `{ tag: u32, storage: [u64; N] }`, written out where
/// it is declared so that cbindgen sees it) the slot of a `$value`, with the compile-time check
/// that the value fits. The struct is not generated here: cbindgen does not expand macros.
macro_rules! slot_of {
    ($name:ident, $value:ty, $tag:literal) => {
        const _: () = {
            let handle = core::mem::size_of::<$name>();
            assert!(core::mem::size_of::<$value>() + 8 <= handle);
            assert!(core::mem::align_of::<$value>() <= core::mem::align_of::<u64>());
        };

        impl $crate::ffi::Slot<$value> for $name {
            const TAG: u32 = $tag;
            fn tag(&mut self) -> &mut u32 {
                &mut self.tag
            }
            fn storage(&mut self) -> *mut $value {
                self.storage.as_mut_ptr().cast()
            }
        }
    };
}
pub(crate) use slot_of;

/// `Ok` or the status of `r`.
pub(crate) fn status(r: Result<(), GeosmcStatus>) -> GeosmcStatus {
    match r {
        Ok(()) => GeosmcStatus::Ok,
        Err(s) => s,
    }
}
