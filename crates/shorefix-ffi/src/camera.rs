//! The caller-owned camera object and the pixel ⇄ geodetic calls.

use core::mem::{align_of, size_of, MaybeUninit};

use shorefix_core::{Camera, ProjectError, Sigmas};

use crate::ptr::{check, check_mut, check_slice, tri};
use crate::status::{config_status, locate_status, project_status, SfStatus};
use crate::types::{SfCameraConfig, SfFix, SfGeodetic, SfPixel, SfSigmas, SfUncertainty};

/// Size of `SfCamera` in bytes: `sizeof(SfCamera)`.
pub const SF_CAMERA_SIZE: usize = 1024;
/// Alignment of `SfCamera` in bytes: `_Alignof(SfCamera)`.
pub const SF_CAMERA_ALIGN: usize = 8;
/// `SF_CAMERA_SIZE` in 64-bit words.
pub const SF_CAMERA_WORDS: usize = 128;

/// A validated camera, in memory the caller owns (stack, static or heap):
/// `SF_CAMERA_SIZE` bytes aligned to `SF_CAMERA_ALIGN`. Its contents are
/// private; fill it with `sf_camera_init`.
///
/// It holds no pointers and nothing to free: an initialized camera may be
/// copied byte for byte, and shared between threads for the read-only calls
/// (`sf_locate`, `sf_project`, their batches). Zero-filled memory is detected
/// as "not initialized" (`SF_STATUS_CAMERA_NOT_INITIALIZED`).
#[repr(C)]
pub struct SfCamera {
    /// Opaque storage; do not touch.
    pub opaque: [u64; SF_CAMERA_WORDS],
}

/// The tag at the start of an initialized `SfCamera`: "SFCAM" and the
/// layout version (bump it when `Stored` changes).
const MAGIC: u64 = 0x5346_4341_4d00_0001;

/// What an initialized `SfCamera` holds.
#[repr(C)]
struct Stored {
    magic: u64,
    camera: Camera,
}

// The storage must hold `Stored`: a core change that grows the camera past the
// headroom fails the build here instead of overrunning the caller's memory.
// (`Stored` is 712 bytes with shorefix-core 0.1, on x86_64 and on thumbv7em
// alike; the rest of the 1024 is headroom so the core can grow without an ABI
// break.)
const _: () = assert!(size_of::<Stored>() <= size_of::<SfCamera>());
const _: () = assert!(align_of::<Stored>() <= align_of::<SfCamera>());
const _: () = assert!(size_of::<SfCamera>() == SF_CAMERA_SIZE);
const _: () = assert!(align_of::<SfCamera>() == SF_CAMERA_ALIGN);
const _: () = assert!(SF_CAMERA_WORDS * 8 == SF_CAMERA_SIZE);

/// The camera inside an initialized `SfCamera`.
///
/// # Safety
///
/// `camera` must be NULL or point to `SF_CAMERA_SIZE` readable bytes that stay
/// unchanged for `'a`.
unsafe fn camera_ref<'a>(camera: *const SfCamera) -> Result<&'a Camera, SfStatus> {
    check(camera)?;
    let stored = camera.cast::<Stored>();
    // SAFETY: non-null, aligned (8 ≥ align_of::<Stored>(), asserted above) and
    // readable per the contract; any u64 bit pattern is valid.
    let magic = unsafe { core::ptr::addr_of!((*stored).magic).read() };
    if magic != MAGIC {
        return Err(SfStatus::CameraNotInitialized);
    }
    // SAFETY: the tag is written only by `sf_camera_init` together with a
    // valid `Camera` (or the memory is a byte copy of such an object).
    Ok(unsafe { &(*stored).camera })
}

/// Validates `*config` and builds the camera into `*camera`.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED`
/// (`camera` not `SF_CAMERA_ALIGN`-aligned, or `config` not 8-aligned), or the
/// invalid-description status (4200–4299) of the first faulty field; its field
/// name is `sf_status_field(status)`. `*camera` is written only on
/// `SF_STATUS_OK`: after a failure it is as it was (a camera that was valid
/// stays valid).
///
/// Threads: writes `*camera`: no other thread may use that camera during the
/// call; calls on different cameras may run at once (no global state).
///
/// # Safety
///
/// `camera` must be NULL or point to `SF_CAMERA_SIZE` writable bytes;
/// `config` must be NULL or point to a readable `SfCameraConfig`; they must
/// not overlap, and no other thread may use `*camera` during the call.
/// Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_camera_init(
    camera: *mut SfCamera,
    config: *const SfCameraConfig,
) -> SfStatus {
    tri!(check_mut(camera));
    tri!(check(config));
    // SAFETY: non-null, aligned, readable per the contract; every field is a
    // u32 or f64, so any bytes are a valid `SfCameraConfig`.
    let config = unsafe { config.read() };
    let core = tri!(config.to_core());
    let built = tri!(Camera::new(&core).map_err(|e| config_status(&e)));
    // SAFETY: checked and writable per the contract.
    unsafe { store_camera(camera, built) };
    SfStatus::Ok
}

/// Writes a validated camera, with its tag, into `*camera`.
///
/// # Safety
///
/// `camera` must be non-null, `SF_CAMERA_ALIGN`-aligned and point to
/// `SF_CAMERA_SIZE` writable bytes.
pub(crate) unsafe fn store_camera(camera: *mut SfCamera, built: Camera) {
    // SAFETY: non-null, aligned and `SF_CAMERA_SIZE` ≥ size_of::<Stored>()
    // writable bytes per the contract; `write` does not read the old contents.
    unsafe {
        camera.cast::<Stored>().write(Stored {
            magic: MAGIC,
            camera: built,
        })
    };
}

/// Pixel (u, v) → the point on the water it sees.
///
/// `u`, `v` in pixels (u right, v down, top-left pixel centre (0, 0)); pixels
/// outside the image are allowed. Returns `SF_STATUS_OK`,
/// `SF_STATUS_ABOVE_HORIZON` (the ray misses the water),
/// `SF_STATUS_NO_CONVERGENCE` (lens inverse or crossing failed),
/// `SF_STATUS_INVALID_INPUT` (u or v NaN/infinite), `SF_STATUS_NULL_POINTER`,
/// `SF_STATUS_MISALIGNED` or `SF_STATUS_CAMERA_NOT_INITIALIZED`. `*fix` is
/// written only on `SF_STATUS_OK`.
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` must be NULL or point to `SF_CAMERA_SIZE` readable bytes (an
/// `SfCamera`, initialized or not); `fix` must be NULL or point to a writable
/// `SfFix`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_locate(
    camera: *const SfCamera,
    u: f64,
    v: f64,
    fix: *mut SfFix,
) -> SfStatus {
    tri!(check_mut(fix));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    match cam.locate(u, v) {
        Ok(f) => {
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe { fix.write(SfFix::from(f)) };
            SfStatus::Ok
        }
        Err(e) => locate_status(e),
    }
}

/// Locates `pixels_len` pixels in one call: `fixes[i]`, `statuses[i]` for
/// `pixels[i]`, exactly as `sf_locate` would give them.
///
/// Returns `SF_STATUS_OK` when the call is well formed — then every
/// `statuses[i]` (i < `pixels_len`) is written, and `fixes[i]` is written
/// exactly where `statuses[i] == SF_STATUS_OK` (elsewhere it is left as it
/// was). Otherwise nothing is written and the return is
/// `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED`,
/// `SF_STATUS_CAMERA_NOT_INITIALIZED`, or `SF_STATUS_BAD_LENGTH`
/// (`pixels_len` = 0, `fixes_len` or `statuses_len` < `pixels_len`, or a
/// slice larger than `PTRDIFF_MAX` bytes).
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `pixels` must point to `pixels_len` readable
/// `SfPixel`s, `fixes` to `fixes_len` writable `SfFix`es and `statuses` to
/// `statuses_len` writable `SfStatus`es (lengths in elements); the three
/// arrays and `*camera` must not overlap. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_locate_batch(
    camera: *const SfCamera,
    pixels: *const SfPixel,
    pixels_len: usize,
    fixes: *mut SfFix,
    fixes_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
) -> SfStatus {
    tri!(check_slice(pixels, pixels_len));
    tri!(check_slice(fixes.cast_const(), fixes_len));
    tri!(check_slice(statuses.cast_const(), statuses_len));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    if pixels_len == 0 || fixes_len < pixels_len || statuses_len < pixels_len {
        return SfStatus::BadLength;
    }
    let n = pixels_len;
    // SAFETY: non-null, aligned, at most isize::MAX bytes (checked), readable /
    // writable for n elements and not overlapping per the contract. The outputs
    // are viewed as `MaybeUninit` so that uninitialized caller memory is fine.
    let (pixels, fixes, statuses) = unsafe {
        (
            core::slice::from_raw_parts(pixels, n),
            core::slice::from_raw_parts_mut(fixes.cast::<MaybeUninit<SfFix>>(), n),
            core::slice::from_raw_parts_mut(statuses.cast::<MaybeUninit<SfStatus>>(), n),
        )
    };
    for ((p, f), s) in pixels.iter().zip(fixes.iter_mut()).zip(statuses.iter_mut()) {
        let status = match cam.locate(p.u, p.v) {
            Ok(fix) => {
                f.write(SfFix::from(fix));
                SfStatus::Ok
            }
            Err(e) => locate_status(e),
        };
        s.write(status);
    }
    SfStatus::Ok
}

/// The validated core σ of `*sigmas` (the `uncertainty.sigma_*` statuses).
///
/// # Safety
///
/// `sigmas` must be NULL or point to a readable `SfSigmas`.
unsafe fn read_sigmas(sigmas: *const SfSigmas) -> Result<Sigmas, SfStatus> {
    check(sigmas)?;
    // SAFETY: non-null, aligned (checked), readable per the contract; every
    // field is an f64, so any bytes are a valid `SfSigmas`.
    let s = unsafe { sigmas.read() }.to_core();
    s.validate().map_err(|e| config_status(&e))?;
    Ok(s)
}

/// `sf_locate` and the fix's 1σ error ellipse on the water for the input σ:
/// first-order propagation of the pixel, attitude, camera-height
/// and water-level σ (`shorefix_core::uncertainty` documents the model; it
/// costs one `sf_locate` plus two surface crossings per non-zero σ).
///
/// Returns `SF_STATUS_OK`, the pixel statuses of `sf_locate`
/// (`SF_STATUS_ABOVE_HORIZON`, `SF_STATUS_NO_CONVERGENCE` — also when a
/// perturbed ray misses the water, i.e. right at the horizon —,
/// `SF_STATUS_INVALID_INPUT`), an `SF_STATUS_UNCERTAINTY_SIGMA_*` status for a
/// σ that is not finite or negative (`sf_status_field` names it, e.g.
/// `uncertainty.sigma_px`), `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED`
/// or `SF_STATUS_CAMERA_NOT_INITIALIZED`. `*fix` and `*uncertainty` are
/// written only on `SF_STATUS_OK`, and then both.
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `sigmas` must be NULL or point to a readable
/// `SfSigmas`; `fix` and `uncertainty` must be NULL or point to a writable
/// `SfFix` and `SfUncertainty`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_locate_with_uncertainty(
    camera: *const SfCamera,
    u: f64,
    v: f64,
    sigmas: *const SfSigmas,
    fix: *mut SfFix,
    uncertainty: *mut SfUncertainty,
) -> SfStatus {
    tri!(check_mut(fix));
    tri!(check_mut(uncertainty));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    // SAFETY: forwarded contract.
    let sigmas = tri!(unsafe { read_sigmas(sigmas) });
    match cam.locate_with_uncertainty(u, v, &sigmas) {
        Ok((f, unc)) => {
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe {
                fix.write(SfFix::from(f));
                uncertainty.write(SfUncertainty::from(unc));
            }
            SfStatus::Ok
        }
        Err(e) => locate_status(e),
    }
}

/// `sf_locate_with_uncertainty` for `pixels_len` pixels with the same σ:
/// `fixes[i]`, `uncertainties[i]`, `statuses[i]` for `pixels[i]`, exactly as
/// the single call would give them.
///
/// Returns `SF_STATUS_OK` when the call is well formed — then every
/// `statuses[i]` (i < `pixels_len`) is written, and `fixes[i]` and
/// `uncertainties[i]` exactly where `statuses[i] == SF_STATUS_OK`. Otherwise
/// nothing is written and the return is `SF_STATUS_NULL_POINTER`,
/// `SF_STATUS_MISALIGNED`, `SF_STATUS_CAMERA_NOT_INITIALIZED`, an
/// `SF_STATUS_UNCERTAINTY_SIGMA_*` status, or `SF_STATUS_BAD_LENGTH`
/// (`pixels_len` = 0, an output shorter than `pixels_len`, or a slice larger
/// than `PTRDIFF_MAX` bytes).
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `sigmas` as for `sf_locate_with_uncertainty`;
/// `pixels` must point to `pixels_len` readable `SfPixel`s, `fixes` to
/// `fixes_len` writable `SfFix`es, `uncertainties` to `uncertainties_len`
/// writable `SfUncertainty`s and `statuses` to `statuses_len` writable
/// `SfStatus`es; the arrays, `*sigmas` and `*camera` must not overlap.
/// Anything else is undefined behaviour.
#[no_mangle]
#[allow(clippy::too_many_arguments)] // one pointer and one length per slice
pub unsafe extern "C" fn sf_locate_with_uncertainty_batch(
    camera: *const SfCamera,
    sigmas: *const SfSigmas,
    pixels: *const SfPixel,
    pixels_len: usize,
    fixes: *mut SfFix,
    fixes_len: usize,
    uncertainties: *mut SfUncertainty,
    uncertainties_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
) -> SfStatus {
    tri!(check_slice(pixels, pixels_len));
    tri!(check_slice(fixes.cast_const(), fixes_len));
    tri!(check_slice(uncertainties.cast_const(), uncertainties_len));
    tri!(check_slice(statuses.cast_const(), statuses_len));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    // SAFETY: forwarded contract.
    let sigmas = tri!(unsafe { read_sigmas(sigmas) });
    let n = pixels_len;
    if n == 0 || fixes_len < n || uncertainties_len < n || statuses_len < n {
        return SfStatus::BadLength;
    }
    // SAFETY: as in `sf_locate_batch`.
    let (pixels, fixes, uncertainties, statuses) = unsafe {
        (
            core::slice::from_raw_parts(pixels, n),
            core::slice::from_raw_parts_mut(fixes.cast::<MaybeUninit<SfFix>>(), n),
            core::slice::from_raw_parts_mut(uncertainties.cast::<MaybeUninit<SfUncertainty>>(), n),
            core::slice::from_raw_parts_mut(statuses.cast::<MaybeUninit<SfStatus>>(), n),
        )
    };
    for (((p, f), e), s) in pixels
        .iter()
        .zip(fixes.iter_mut())
        .zip(uncertainties.iter_mut())
        .zip(statuses.iter_mut())
    {
        let status = match cam.locate_with_uncertainty(p.u, p.v, &sigmas) {
            Ok((fix, unc)) => {
                f.write(SfFix::from(fix));
                e.write(SfUncertainty::from(unc));
                SfStatus::Ok
            }
            Err(err) => locate_status(err),
        };
        s.write(status);
    }
    SfStatus::Ok
}

/// The pixel of one point, and its status (`OutsideImage` keeps the pixel).
fn project_one(cam: &Camera, g: SfGeodetic) -> (SfStatus, Option<SfPixel>) {
    match cam.project(g.lat_deg, g.lon_deg, g.h_m) {
        Ok(px) => (SfStatus::Ok, Some(SfPixel::from(px))),
        Err(ProjectError::OutsideImage { u, v }) => {
            (SfStatus::OutsideImage, Some(SfPixel { u, v }))
        }
        Err(e) => (project_status(e), None),
    }
}

/// Geodetic point (degrees, degrees, metres of ellipsoidal height) → pixel,
/// distortion and refraction included: the inverse of `sf_locate`. The point need not
/// be on the water; no check is made that the earth hides it.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_OUTSIDE_IMAGE` (outside
/// [−0.5, width − 0.5] × [−0.5, height − 0.5]), `SF_STATUS_BEHIND_CAMERA`,
/// `SF_STATUS_NO_CONVERGENCE` (no refracted ray reaches the point),
/// `SF_STATUS_INVALID_INPUT` (a NaN/infinite number or |lat| > 90),
/// `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED` or
/// `SF_STATUS_CAMERA_NOT_INITIALIZED`. `*pixel` is written on `SF_STATUS_OK`
/// **and on `SF_STATUS_OUTSIDE_IMAGE`** (u, v are still given), never
/// otherwise.
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `pixel` must be NULL or point to a writable
/// `SfPixel`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_project(
    camera: *const SfCamera,
    lat_deg: f64,
    lon_deg: f64,
    h_m: f64,
    pixel: *mut SfPixel,
) -> SfStatus {
    tri!(check_mut(pixel));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    let (status, px) = project_one(
        cam,
        SfGeodetic {
            lat_deg,
            lon_deg,
            h_m,
        },
    );
    if let Some(px) = px {
        // SAFETY: non-null, aligned (checked), writable per the contract.
        unsafe { pixel.write(px) };
    }
    status
}

/// Projects `points_len` points in one call: `pixels[i]`, `statuses[i]` for
/// `points[i]`, exactly as `sf_project` would give them.
///
/// Returns `SF_STATUS_OK` when the call is well formed — then every
/// `statuses[i]` (i < `points_len`) is written, and `pixels[i]` is written
/// exactly where `statuses[i]` is `SF_STATUS_OK` or `SF_STATUS_OUTSIDE_IMAGE`.
/// Otherwise nothing is written and the return is `SF_STATUS_NULL_POINTER`,
/// `SF_STATUS_MISALIGNED`, `SF_STATUS_CAMERA_NOT_INITIALIZED` or
/// `SF_STATUS_BAD_LENGTH` (`points_len` = 0, `pixels_len` or `statuses_len`
/// < `points_len`, or a slice larger than `PTRDIFF_MAX` bytes).
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `points` must point to `points_len` readable
/// `SfGeodetic`s, `pixels` to `pixels_len` writable `SfPixel`s, `statuses` to
/// `statuses_len` writable `SfStatus`es; the arrays and `*camera` must not
/// overlap. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_project_batch(
    camera: *const SfCamera,
    points: *const SfGeodetic,
    points_len: usize,
    pixels: *mut SfPixel,
    pixels_len: usize,
    statuses: *mut SfStatus,
    statuses_len: usize,
) -> SfStatus {
    tri!(check_slice(points, points_len));
    tri!(check_slice(pixels.cast_const(), pixels_len));
    tri!(check_slice(statuses.cast_const(), statuses_len));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    if points_len == 0 || pixels_len < points_len || statuses_len < points_len {
        return SfStatus::BadLength;
    }
    let n = points_len;
    // SAFETY: as in `sf_locate_batch`.
    let (points, pixels, statuses) = unsafe {
        (
            core::slice::from_raw_parts(points, n),
            core::slice::from_raw_parts_mut(pixels.cast::<MaybeUninit<SfPixel>>(), n),
            core::slice::from_raw_parts_mut(statuses.cast::<MaybeUninit<SfStatus>>(), n),
        )
    };
    for ((g, p), s) in points
        .iter()
        .zip(pixels.iter_mut())
        .zip(statuses.iter_mut())
    {
        let (status, px) = project_one(cam, *g);
        if let Some(px) = px {
            p.write(px);
        }
        s.write(status);
    }
    SfStatus::Ok
}

/// The origin of the frame the fixes' `east_m`/`north_m` are in: the camera's
/// nadir at the water's height (latitude, longitude in degrees, height in
/// metres); the ENU axes there use the description's `surface.normal`.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED` or
/// `SF_STATUS_CAMERA_NOT_INITIALIZED`; `*origin` is written only on `SF_STATUS_OK`.
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `origin` must be NULL or point to a writable
/// `SfGeodetic`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_camera_frame_origin(
    camera: *const SfCamera,
    origin: *mut SfGeodetic,
) -> SfStatus {
    tri!(check_mut(origin));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe { origin.write(SfGeodetic::from(cam.frame_origin())) };
    SfStatus::Ok
}

/// The point on the water with the given east/north (metres) in the frame of
/// `sf_camera_frame_origin`: the inverse of a fix's (`east_m`, `north_m`),
/// how a lookup-map reader rebuilds full-precision latitude/longitude.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_INVALID_INPUT` (NaN/infinite input),
/// `SF_STATUS_NO_CONVERGENCE` (no crossing found, e.g. beyond a quarter of
/// the earth), `SF_STATUS_NULL_POINTER`, `SF_STATUS_MISALIGNED` or
/// `SF_STATUS_CAMERA_NOT_INITIALIZED`; `*point` is written only on `SF_STATUS_OK`.
///
/// Threads: only reads `*camera`, keeps no state (no cache, lock or thread-
/// local): one initialized camera may be used by any number of threads at once;
/// not while another thread runs `sf_camera_init`, `sf_camera_from_toml` or
/// `sf_lut_camera` on it.
///
/// # Safety
///
/// `camera` as for `sf_locate`; `point` must be NULL or point to a writable
/// `SfGeodetic`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_camera_surface_point(
    camera: *const SfCamera,
    east_m: f64,
    north_m: f64,
    point: *mut SfGeodetic,
) -> SfStatus {
    tri!(check_mut(point));
    // SAFETY: forwarded contract.
    let cam = tri!(unsafe { camera_ref(camera) });
    if !(east_m.is_finite() && north_m.is_finite()) {
        return SfStatus::InvalidInput;
    }
    match cam.surface_point(east_m, north_m) {
        Some(g) => {
            // SAFETY: non-null, aligned (checked), writable per the contract.
            unsafe { point.write(SfGeodetic::from(g)) };
            SfStatus::Ok
        }
        None => SfStatus::NoConvergence,
    }
}

/// `SF_CAMERA_SIZE`, from the library: compare with `sizeof(SfCamera)` to
/// catch a header that does not match the linked library.
///
/// Threads: safe from any thread at any time (a constant).
#[no_mangle]
pub extern "C" fn sf_camera_size() -> usize {
    SF_CAMERA_SIZE
}
