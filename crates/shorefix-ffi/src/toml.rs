//! A camera from the camera file's text (`docs/camera-file.md`), as the
//! command line reads it: `sf_camera_from_toml`. Host builds only (the
//! `camera-file` feature, on by default; never on bare metal), since the
//! TOML parser needs std and allocates.

use core::ffi::c_char;

use shorefix_core::Camera;

use crate::camera::{store_camera, SfCamera};
use crate::ptr::{check_mut, check_slice, tri, write_message};
use crate::status::{config_status, SfStatus};

/// The largest camera-file text accepted, in bytes (the command line's cap on
/// a camera file).
const TEXT_CAP: usize = shorefix_io::CAMERA_FILE_CAP as usize;

/// What a camera-file text gives: the camera, or the status and its one line.
fn load(bytes: &[u8]) -> Result<Camera, (SfStatus, String)> {
    let file = |m: String| (SfStatus::CameraFile, m);
    if bytes.len() > TEXT_CAP {
        return Err(file(format!(
            "the camera file is larger than {TEXT_CAP} bytes ({} bytes)",
            bytes.len()
        )));
    }
    let text = core::str::from_utf8(bytes).map_err(|e| {
        file(format!(
            "the camera file is not UTF-8 (byte {})",
            e.valid_up_to()
        ))
    })?;
    let config = shorefix_config::parse(text).map_err(|e| file(e.0))?;
    // The `[uncertainty]` table is checked as the command line checks it
    // (the σ themselves are not part of an SfCamera).
    shorefix_config::uncertainty(text).map_err(|e| file(e.0))?;
    Camera::new(&config).map_err(|e| (config_status(&e), e.to_string()))
}

/// Builds the camera described by a camera file's text (TOML, every key as in
/// `docs/camera-file.md`; `[datum]` heights converted as the command line
/// converts them) into `*camera`.
///
/// `text` is `text_len` bytes of UTF-8 (no NUL needed; at most 1 MiB). A
/// relative `datum.geoid_grid` is looked for in the working directory, then
/// in `PROJ_DATA` and `/usr/share/proj`; the `[uncertainty]` table is
/// checked but its σ are not part of the camera.
///
/// `message` (may be NULL) is a caller buffer of `message_len` bytes for the
/// failure's one line, naming the key (`"camera.fx: must be greater than 0"`,
/// `"camera: missing field `cx` (line 2)"`): it receives that text, cut to
/// `message_len − 1` bytes at a character boundary and NUL-terminated (256
/// bytes hold every message but one quoting a long value), on
/// `SF_STATUS_CAMERA_FILE` and on a description status; on `SF_STATUS_OK` it
/// receives the empty string; on a call error (NULL, misaligned, bad length)
/// it is untouched.
///
/// Returns `SF_STATUS_OK`; `SF_STATUS_CAMERA_FILE` (the text does not parse:
/// not UTF-8, not TOML, an unknown or missing key, a wrong type, more than
/// 1 MiB); the field's own status (4200–4299, `sf_status_field` gives its
/// key) for a value that parses but is invalid; `SF_STATUS_NULL_POINTER`
/// (`text` or `camera`), `SF_STATUS_MISALIGNED` (`camera`),
/// `SF_STATUS_BAD_LENGTH` (`text_len` 0, or `text_len` or `message_len`
/// larger than `PTRDIFF_MAX`). `*camera` is written only on `SF_STATUS_OK`.
///
/// Threads: writes `*camera`, so no other thread may use that camera during
/// the call; calls on different cameras may run at once (the call keeps no
/// state: it only reads a geoid grid file when the text names one).
///
/// # Safety
///
/// `text` must be NULL or point to `text_len` readable bytes; `message` must
/// be NULL or point to `message_len` writable bytes; `camera` must be NULL or
/// point to `SF_CAMERA_SIZE` writable bytes; none may overlap. Anything else
/// is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_camera_from_toml(
    text: *const c_char,
    text_len: usize,
    message: *mut c_char,
    message_len: usize,
    camera: *mut SfCamera,
) -> SfStatus {
    tri!(check_mut(camera));
    tri!(check_slice(text, text_len));
    if text_len == 0 {
        return SfStatus::BadLength;
    }
    if !message.is_null() {
        tri!(check_slice(message.cast_const(), message_len));
    }
    // SAFETY: non-null, `text_len` (≤ isize::MAX, checked) readable bytes per
    // the contract; u8 has alignment 1.
    let bytes = unsafe { core::slice::from_raw_parts(text.cast::<u8>(), text_len) };
    match load(bytes) {
        Ok(built) => {
            // SAFETY: forwarded contract.
            unsafe { write_message(message, message_len, "") };
            // SAFETY: checked (non-null, aligned) and writable per the contract.
            unsafe { store_camera(camera, built) };
            SfStatus::Ok
        }
        Err((status, line)) => {
            // SAFETY: forwarded contract.
            unsafe { write_message(message, message_len, &line) };
            status
        }
    }
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;

    #[test]
    fn the_cap_is_the_command_lines() {
        assert_eq!(TEXT_CAP, 1 << 20);
        let big = vec![b' '; TEXT_CAP + 1];
        let Err((s, m)) = load(&big) else {
            unreachable!("a text over the cap loaded")
        };
        assert_eq!(s, SfStatus::CameraFile);
        assert!(m.contains("larger than"), "{m}");
    }
}
