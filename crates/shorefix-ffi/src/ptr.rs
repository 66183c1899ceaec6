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

#[cfg(all(any(feature = "lut", feature = "camera-file"), not(target_os = "none")))]
/// Copies `text` into the caller's `message` buffer: at most
/// `message_len − 1` bytes, cut at a UTF-8 character boundary, then a NUL.
///
/// # Safety
///
/// `message` must be NULL or point to `message_len` writable bytes.
pub(crate) unsafe fn write_message(
    message: *mut core::ffi::c_char,
    message_len: usize,
    text: &str,
) {
    if message.is_null() || message_len == 0 {
        return;
    }
    let mut n = text.len().min(message_len - 1);
    while !text.is_char_boundary(n) {
        n -= 1;
    }
    let bytes = text.as_bytes().get(..n).unwrap_or_default();
    // SAFETY: `message` is non-null and writable for `message_len` > n bytes
    // per the contract; `text` is a different allocation (Rust-owned).
    unsafe {
        core::ptr::copy_nonoverlapping(bytes.as_ptr(), message.cast::<u8>(), n);
        message.add(n).write(0);
    }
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
