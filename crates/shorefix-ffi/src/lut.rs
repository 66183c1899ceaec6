//! Lookup maps (`docs/map.md`): open a map made by `shorefix lut`, sample
//! it at any sub-pixel, close it. A layered map (`shorefix lut
//! --water-levels`: one layer per water level) is sampled at the
//! current water level with `sf_lut_sample_at_level`. The std-enabled part of the ABI: built with
//! the `lut` feature (on by default) on hosts, never on bare metal
//! (`target_os = "none"`), where these functions do not exist.
//!
//! Unlike the camera, a map is allocated by the library (its seven channels
//! are tens of megabytes): `sf_lut_open` returns an opaque `SfLut *` that
//! `sf_lut_close` frees. An open map is only read by the other calls, so one
//! handle may be sampled from several threads at once.

use core::mem::MaybeUninit;
use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use shorefix_lut::{LevelSampleError, Lut, LutError, Sample, SampleError};

use crate::camera::{store_camera, SfCamera};
use crate::ptr::{check, check_mut, check_slice, tri, write_message};
use crate::status::SfStatus;
use crate::types::{SfGeodetic, SfPixel};

/// An open lookup map: opaque, made by `sf_lut_open`, freed by `sf_lut_close`.
pub struct SfLut {
    lut: Lut,
}

/// A map sampled at a sub-pixel (bilinear between the four pixel centres
/// around it; at a pixel centre, that pixel's stored values), with the f64
/// position rebuilt from the interpolated east/north on the map camera's
/// water surface (readers get f64 latitude/longitude back from east/north
/// and the map's origin, not from the f32 `lat`/`lon` channels).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfLutSample {
    /// Geodetic latitude, degrees (f64, from east/north).
    pub lat_deg: f64,
    /// Longitude, degrees in (−180, 180] (f64, from east/north).
    pub lon_deg: f64,
    /// Ellipsoidal height of the surface point, metres.
    pub h_m: f64,
    /// East of the frame origin (`sf_lut_frame_origin`), metres (interpolated).
    pub east_m: f64,
    /// North of the frame origin, metres (interpolated).
    pub north_m: f64,
    /// Slant range from the camera, metres (interpolated).
    pub range_m: f64,
    /// Ground extent of one pixel along the line of sight, metres (interpolated).
    pub footprint_along_m: f64,
    /// Ground extent of one pixel across the line of sight, metres (interpolated).
    pub footprint_cross_m: f64,
}

impl From<Sample> for SfLutSample {
    fn from(s: Sample) -> Self {
        SfLutSample {
            lat_deg: s.lat_deg,
            lon_deg: s.lon_deg,
            h_m: s.h_m,
            east_m: s.east_m,
            north_m: s.north_m,
            range_m: s.range_m,
            footprint_along_m: s.footprint_along_m,
            footprint_cross_m: s.footprint_cross_m,
        }
    }
}

/// The status of a map that does not open: one per kind of fault.
#[must_use]
pub fn lut_open_status(e: &LutError) -> SfStatus {
    match e {
        LutError::Io(_) => SfStatus::LutIo,
        LutError::Format(_) => SfStatus::LutFormat,
        LutError::Channels(_) => SfStatus::LutChannels,
        LutError::Size(_) => SfStatus::LutSize,
        LutError::Attribute(_) => SfStatus::LutAttribute,
        LutError::Compression(_) => SfStatus::LutCompression,
        LutError::Camera(_) => SfStatus::LutCamera,
    }
}

/// The status of a sub-pixel with no sample.
#[must_use]
pub const fn sample_status(e: SampleError) -> SfStatus {
    match e {
        SampleError::NotFinite => SfStatus::InvalidInput,
        SampleError::OutsideImage => SfStatus::OutsideImage,
        SampleError::NoIntersection => SfStatus::NoIntersection,
        SampleError::NoSurfacePoint => SfStatus::NoConvergence,
    }
}

/// The status of a sub-pixel and level with no sample: a NaN or infinite
/// level is `SF_STATUS_INVALID_INPUT` (as a NaN pixel is), a level outside
/// the layers `SF_STATUS_LEVEL_OUT_OF_RANGE`, else as [`sample_status`].
#[must_use]
pub const fn level_sample_status(e: LevelSampleError) -> SfStatus {
    match e {
        LevelSampleError::LevelNotFinite => SfStatus::InvalidInput,
        LevelSampleError::LevelOutOfRange { .. } => SfStatus::LevelOutOfRange,
        LevelSampleError::Sample(e) => sample_status(e),
    }
}

/// Opens and validates the lookup map at `path` (`docs/map.md`: one scanline
/// OpenEXR file, the seven FLOAT channels, the `shorefix.*` attributes, a
/// lossless compression, the embedded camera's size) and loads it for
/// sampling. A layered map (one part per water level, `shorefix lut
/// --water-levels`) is read whole: every layer is checked and loaded
/// (`sf_lut_level_count`, `sf_lut_levels`, `sf_lut_sample_at_level`).
///
/// `path` is a NUL-terminated UTF-8 file path. On `SF_STATUS_OK`, `*lut`
/// receives a new handle, to be freed with `sf_lut_close`; on any other
/// status `*lut` is untouched and nothing stays allocated. Decoding runs on
/// all cores: the first open starts rayon's global thread pool, whose
/// threads live until the process exits.
///
/// `message` (may be NULL) is a caller buffer of `message_len` bytes for the
/// failure's one-line explanation, naming the file and what is wrong (e.g.
/// `"map.exr: missing channel footprint_cross"`): on a lookup-map error
/// (`SF_STATUS_LUT_*`) it receives that text, cut to `message_len − 1` bytes
/// at a character boundary and NUL-terminated (256 bytes hold every message
/// but a long path's); on `SF_STATUS_OK` it receives the empty string; on a
/// call error (NULL, misaligned, bad length) it is untouched.
///
/// Returns `SF_STATUS_OK`; `SF_STATUS_LUT_IO` (missing or unreadable file),
/// `SF_STATUS_LUT_FORMAT` (not EXR, corrupt, truncated, deep, tiled), `SF_STATUS_LUT_CHANNELS`, `SF_STATUS_LUT_SIZE`,
/// `SF_STATUS_LUT_ATTRIBUTE`, `SF_STATUS_LUT_COMPRESSION` (lossy),
/// `SF_STATUS_LUT_CAMERA` (the embedded camera file does not load),
/// `SF_STATUS_LUT_PATH_NOT_UTF8`; `SF_STATUS_NULL_POINTER` (`path` or `lut`),
/// `SF_STATUS_MISALIGNED` (`lut`), `SF_STATUS_BAD_LENGTH` (`message_len`
/// larger than `PTRDIFF_MAX`).
///
/// Threads: may run in several threads at once (each open builds its own
/// handle); the first open anywhere starts rayon's global thread pool.
///
/// # Safety
///
/// `path` must be NULL or a NUL-terminated string; `message` must be NULL or
/// point to `message_len` writable bytes; `lut` must be NULL or point to a
/// writable `SfLut *`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_open(
    path: *const c_char,
    message: *mut c_char,
    message_len: usize,
    lut: *mut *mut SfLut,
) -> SfStatus {
    tri!(check_mut(lut));
    tri!(check(path));
    if !message.is_null() {
        tri!(check_slice(message.cast_const(), message_len));
    }
    // SAFETY: non-null and NUL-terminated per the contract.
    let bytes = unsafe { CStr::from_ptr(path) };
    let Ok(path) = bytes.to_str() else {
        let text = "the lookup map's path is not UTF-8";
        // SAFETY: forwarded contract.
        unsafe { write_message(message, message_len, text) };
        return SfStatus::LutPathNotUtf8;
    };
    // Nothing in the reader is meant to panic (the lut crate denies unwrap,
    // expect and panic); should the EXR decoder panic on a hostile file in a
    // build that unwinds, it is a corrupt file, not a crash of the caller.
    // (With `panic = "abort"`, as the shipped libraries are built, a panic
    // aborts instead: tests/lut.rs opens truncated and byte-flipped maps to
    // show the decoder returns errors.)
    let opened = catch_unwind(AssertUnwindSafe(|| Lut::open(path))).unwrap_or_else(|_| {
        Err(LutError::Format(format!(
            "{path}: the OpenEXR decoder panicked: the file is corrupt"
        )))
    });
    match opened {
        Ok(l) => {
            // SAFETY: forwarded contract.
            unsafe { write_message(message, message_len, "") };
            let handle = Box::into_raw(Box::new(SfLut { lut: l }));
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe { lut.write(handle) };
            SfStatus::Ok
        }
        Err(e) => {
            // SAFETY: forwarded contract.
            unsafe { write_message(message, message_len, &e.to_string()) };
            lut_open_status(&e)
        }
    }
}

/// Frees a map opened by `sf_lut_open`. NULL is allowed and does nothing.
///
/// Threads: no other thread may use `lut` during or after the call, and a
/// handle is closed once.
///
/// # Safety
///
/// `lut` must be NULL or a handle from `sf_lut_open` not yet closed, and no
/// other thread may use it during or after the call. Closing a handle twice,
/// or anything else, is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_close(lut: *mut SfLut) {
    if lut.is_null() || !lut.is_aligned() {
        return;
    }
    // SAFETY: a live handle from `Box::into_raw` in `sf_lut_open`, per the
    // contract; ownership returns here and the box is dropped.
    drop(unsafe { Box::from_raw(lut) });
}

/// The open map behind a handle.
///
/// # Safety
///
/// `lut` must be NULL or a live handle from `sf_lut_open`.
unsafe fn lut_ref<'a>(lut: *const SfLut) -> Result<&'a Lut, SfStatus> {
    check(lut)?;
    // SAFETY: a live handle per the contract; only read.
    Ok(unsafe { &(*lut).lut })
}

/// Samples the map at sub-pixel (u, v) (u right, v down, pixel centres at
/// integers; the map's pixel (i, j) holds the value of pixel centre (i, j)).
///
/// Bilinear between the four pixel centres around (u, v); in the outer
/// half-pixel border the nearest cell is extrapolated. At a pixel centre
/// only that pixel carries weight, so the sample is exactly its stored
/// east/north/range/footprints, and lat/lon are their f64 surface point
/// (within 1 mm of `sf_locate` out to 16 km). On a layered map this samples
/// the first (lowest) layer; `sf_lut_sample_at_level` takes the water level.
///
/// Returns `SF_STATUS_OK`; `SF_STATUS_NO_INTERSECTION` (a map pixel with
/// weight is NaN: at or above the horizon, or within a pixel of it);
/// `SF_STATUS_OUTSIDE_IMAGE` (u outside [−0.5, width − 0.5] or v outside
/// [−0.5, height − 0.5]; unlike `sf_project`, nothing is written);
/// `SF_STATUS_INVALID_INPUT` (u or v NaN/infinite); `SF_STATUS_NO_CONVERGENCE`
/// (the interpolated east/north has no surface point; not for a map made by
/// shorefix); `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED`. `*sample` is
/// written only on `SF_STATUS_OK`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` must be NULL or a live handle from `sf_lut_open`; `sample` must be
/// NULL or point to a writable `SfLutSample`. Anything else is undefined
/// behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_sample(
    lut: *const SfLut,
    u: f64,
    v: f64,
    sample: *mut SfLutSample,
) -> SfStatus {
    tri!(check_mut(sample));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    match l.sample(u, v) {
        Ok(s) => {
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe { sample.write(SfLutSample::from(s)) };
            SfStatus::Ok
        }
        Err(e) => sample_status(e),
    }
}

/// Samples `pixels_len` sub-pixels in one call: `samples[i]`, `statuses[i]`
/// for `pixels[i]`, exactly as `sf_lut_sample` would give them.
///
/// Returns `SF_STATUS_OK` when the call is well formed — then every
/// `statuses[i]` (i < `pixels_len`) is written, and `samples[i]` exactly
/// where `statuses[i] == SF_STATUS_OK`. Otherwise nothing is written and the
/// return is `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED` or
/// `SF_STATUS_BAD_LENGTH` (`pixels_len` = 0, `samples_len` or `statuses_len`
/// < `pixels_len`, or a slice larger than `PTRDIFF_MAX` bytes).
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `pixels` must point to `pixels_len` readable
/// `SfPixel`s, `samples` to `samples_len` writable `SfLutSample`s and
/// `statuses` to `statuses_len` writable `SfStatus`es; the arrays must not
/// overlap. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_sample_batch(
    lut: *const SfLut,
    pixels: *const SfPixel,
    pixels_len: usize,
    samples: *mut SfLutSample,
    samples_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
) -> SfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        sample_batch(
            lut,
            pixels,
            pixels_len,
            samples,
            samples_len,
            statuses,
            statuses_len,
            |l, u, v| l.sample(u, v).map_err(sample_status),
        )
    }
}

/// The batch loop of `sf_lut_sample_batch` and `sf_lut_sample_at_level_batch`:
/// the call's checks, then `one` per pixel.
///
/// # Safety
///
/// As for `sf_lut_sample_batch`.
#[allow(clippy::too_many_arguments)]
unsafe fn sample_batch(
    lut: *const SfLut,
    pixels: *const SfPixel,
    pixels_len: usize,
    samples: *mut SfLutSample,
    samples_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
    one: impl Fn(&Lut, f64, f64) -> Result<Sample, SfStatus>,
) -> SfStatus {
    tri!(check_slice(pixels, pixels_len));
    tri!(check_slice(samples.cast_const(), samples_len));
    tri!(check_slice(statuses.cast_const(), statuses_len));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    let n = pixels_len;
    if n == 0 || samples_len < n || statuses_len < n {
        return SfStatus::BadLength;
    }
    // SAFETY: non-null, aligned, at most isize::MAX bytes (checked), readable /
    // writable for n elements and not overlapping per the contract; outputs as
    // `MaybeUninit` so uninitialized caller memory is fine.
    let (pixels, samples, statuses) = unsafe {
        (
            core::slice::from_raw_parts(pixels, n),
            core::slice::from_raw_parts_mut(samples.cast::<MaybeUninit<SfLutSample>>(), n),
            core::slice::from_raw_parts_mut(statuses.cast::<MaybeUninit<SfStatus>>(), n),
        )
    };
    for ((p, out), s) in pixels
        .iter()
        .zip(samples.iter_mut())
        .zip(statuses.iter_mut())
    {
        let status = match one(l, p.u, p.v) {
            Ok(smp) => {
                out.write(SfLutSample::from(smp));
                SfStatus::Ok
            }
            Err(e) => e,
        };
        s.write(status);
    }
    SfStatus::Ok
}

/// The map's size in pixels (its camera's image size).
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER` or `SF_STATUS_MISALIGNED`;
/// `*width` and `*height` are written only on `SF_STATUS_OK`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `width` and `height` must be NULL or point
/// to a writable `uint32_t` each. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_dimensions(
    lut: *const SfLut,
    width: *mut u32,
    height: *mut u32,
) -> SfStatus {
    tri!(check_mut(width));
    tri!(check_mut(height));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe {
        width.write(l.width());
        height.write(l.height());
    }
    SfStatus::Ok
}

/// The origin of the frame the samples' `east_m`/`north_m` are in (the
/// map's `shorefix.origin`: the camera's nadir on the water).
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER` or `SF_STATUS_MISALIGNED`;
/// `*origin` is written only on `SF_STATUS_OK`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `origin` must be NULL or point to a writable
/// `SfGeodetic`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_frame_origin(
    lut: *const SfLut,
    origin: *mut SfGeodetic,
) -> SfStatus {
    tri!(check_mut(origin));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe { origin.write(SfGeodetic::from(l.header().origin)) };
    SfStatus::Ok
}

/// The camera the map was made from (its embedded camera file), built into
/// the caller's `*camera` as `sf_camera_init` would: `sf_locate` and
/// `sf_project` on it agree with the map at pixel centres.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER` or `SF_STATUS_MISALIGNED`;
/// `*camera` is written only on `SF_STATUS_OK`.
///
/// Threads: only reads the map (any number of threads at once, never during or
/// after its `sf_lut_close`) and writes `*camera`: no other thread may use that
/// camera during the call.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `camera` must be NULL or point to
/// `SF_CAMERA_SIZE` writable bytes that no other thread uses during the call.
/// Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_camera(lut: *const SfLut, camera: *mut SfCamera) -> SfStatus {
    tri!(check_mut(camera));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    // SAFETY: checked and writable per the contract.
    unsafe { store_camera(camera, *l.camera()) };
    SfStatus::Ok
}

/// The number of layers of the map: one per water level of a layered map
/// (`shorefix lut --water-levels`), 1 for a map of one surface height.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER` or `SF_STATUS_MISALIGNED`;
/// `*n` is written only on `SF_STATUS_OK`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `n` must be NULL or point to a writable
/// `size_t`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_level_count(lut: *const SfLut, n: *mut usize) -> SfStatus {
    tri!(check_mut(n));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe { n.write(l.levels().len()) };
    SfStatus::Ok
}

/// The layers' water levels, increasing, in metres in the map's own
/// convention (its `shorefix.level`: the height convention the levels were
/// given to `shorefix lut --water-levels` in, that of the camera file's
/// surface height), into `levels[0 .. n)` with n from `sf_lut_level_count`.
/// A map of one surface height has one level: its camera's ellipsoidal
/// surface height. These are the levels `sf_lut_sample_at_level` takes.
///
/// Returns `SF_STATUS_OK` (then `levels[0 .. n)` is written, the rest of the
/// buffer untouched); `SF_STATUS_BAD_LENGTH` (`levels_len` < n, or larger
/// than `PTRDIFF_MAX` bytes), `SF_STATUS_NULL_POINTER`,
/// `SF_STATUS_MISALIGNED`, with nothing written.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// `lut` as for `sf_lut_sample`; `levels` must be NULL or point to
/// `levels_len` writable `double`s. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_levels(
    lut: *const SfLut,
    levels: *mut f64,
    levels_len: usize,
) -> SfStatus {
    tri!(check_slice(levels.cast_const(), levels_len));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    let all = l.levels();
    if levels_len < all.len() {
        return SfStatus::BadLength;
    }
    // SAFETY: non-null, aligned, at most isize::MAX bytes (checked) and
    // writable for levels_len ≥ all.len() elements per the contract; as
    // `MaybeUninit` so uninitialized caller memory is fine.
    let out =
        unsafe { core::slice::from_raw_parts_mut(levels.cast::<MaybeUninit<f64>>(), all.len()) };
    for (o, m) in out.iter_mut().zip(&all) {
        o.write(m.level);
    }
    SfStatus::Ok
}

/// Samples a layered map at sub-pixel (u, v) and water level `level`
/// (metres, in the map's convention: see `sf_lut_levels`): bilinear in each
/// of the two layers around the level, then between them along the pixel's
/// ray (`shorefix_lut::Lut::sample_at_level`, exactly). At a layer's own
/// level only that layer is read, and the sample is what `sf_lut_sample`
/// would give on a map of that layer alone. `h_m` is the level's
/// ellipsoidal height; `east_m`/`north_m` are in the frame of
/// `sf_lut_frame_origin` (the layers share its east/north axes).
///
/// Returns `SF_STATUS_OK`; `SF_STATUS_LEVEL_OUT_OF_RANGE` (`level` outside
/// [lowest, highest] of `sf_lut_levels`: never extrapolated nor clamped);
/// `SF_STATUS_INVALID_INPUT` (u, v or `level` NaN/infinite);
/// `SF_STATUS_NO_INTERSECTION` (a map pixel with weight is NaN in a layer
/// with weight: at or above the horizon at that level, or within a pixel of
/// it); `SF_STATUS_OUTSIDE_IMAGE`, `SF_STATUS_NO_CONVERGENCE`,
/// `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED` as for `sf_lut_sample`.
/// The level is checked before the pixel. `*sample` is written only on
/// `SF_STATUS_OK`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// As for `sf_lut_sample`.
#[no_mangle]
pub unsafe extern "C" fn sf_lut_sample_at_level(
    lut: *const SfLut,
    u: f64,
    v: f64,
    level: f64,
    sample: *mut SfLutSample,
) -> SfStatus {
    tri!(check_mut(sample));
    // SAFETY: forwarded contract.
    let l = tri!(unsafe { lut_ref(lut) });
    match l.sample_at_level(u, v, level) {
        Ok(s) => {
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe { sample.write(SfLutSample::from(s)) };
            SfStatus::Ok
        }
        Err(e) => level_sample_status(e),
    }
}

/// `sf_lut_sample_at_level` for `pixels_len` sub-pixels at one water level
/// (a frame's): `samples[i]`, `statuses[i]` for `pixels[i]`, exactly as the
/// single call would give them (a level out of range or not finite gives
/// every pixel that status).
///
/// Returns as `sf_lut_sample_batch`: `SF_STATUS_OK` when the call is well
/// formed — then every `statuses[i]` (i < `pixels_len`) is written, and
/// `samples[i]` exactly where `statuses[i] == SF_STATUS_OK`; otherwise
/// nothing is written and the return is `SF_STATUS_NULL_POINTER`,
/// `SF_STATUS_MISALIGNED` or `SF_STATUS_BAD_LENGTH`.
///
/// Threads: only reads the map: one open `SfLut` may be used by any number of
/// threads at once, never during or after its `sf_lut_close`.
///
/// # Safety
///
/// As for `sf_lut_sample_batch`.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn sf_lut_sample_at_level_batch(
    lut: *const SfLut,
    pixels: *const SfPixel,
    pixels_len: usize,
    level: f64,
    samples: *mut SfLutSample,
    samples_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
) -> SfStatus {
    // SAFETY: forwarded contract.
    unsafe {
        sample_batch(
            lut,
            pixels,
            pixels_len,
            samples,
            samples_len,
            statuses,
            statuses_len,
            |l, u, v| l.sample_at_level(u, v, level).map_err(level_sample_status),
        )
    }
}
