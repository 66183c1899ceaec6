//! Pointer checks shared by every export (the pattern of rustls-ffi's
//! `try_ref_from_ptr!`): NULL first, then the alignment of the pointee type.

use crate::status::SfStatus;

/// `SF_STATUS_NULL_POINTER` for NULL, `SF_STATUS_MISALIGNED` for a pointer not
/// aligned for `T`.
#[inline]
pub(crate) fn check<T>(p: *const T) -> Result<(), SfStatus> {
    if p.is_null() {
        Err(SfStatus::NullPointer)
    } else if !p.is_aligned() {
        Err(SfStatus::Misaligned)
    } else {
        Ok(())
    }
}

/// As [`check`], for an out-pointer.
#[inline]
pub(crate) fn check_mut<T>(p: *mut T) -> Result<(), SfStatus> {
    check(p.cast_const())
}

/// Checks a slice of `n` elements: the pointer as [`check`], and that the
/// slice's byte size fits `isize` (the limit of `core::slice::from_raw_parts`).
#[inline]
pub(crate) fn check_slice<T>(p: *const T, n: usize) -> Result<(), SfStatus> {
    check(p)?;
    let max = isize::MAX as usize / core::mem::size_of::<T>().max(1);
    if n > max {
        return Err(SfStatus::BadLength);
    }
    Ok(())
}

/// Returns early with the status of an `Err`.
macro_rules! tri {
    ($e:expr) => {
        match $e {
            Ok(v) => v,
            Err(status) => return status,
        }
    };
}
pub(crate) use tri;
