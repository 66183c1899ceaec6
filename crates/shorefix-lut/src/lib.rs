//! # shorefix-lut
//!
//! Documentation: `docs/map.md` (the file), `docs/accuracy.md` (the sampler's bounds).
//!
//! Full-frame lookup maps (`docs/map.md`): every pixel centre of a camera located
//! once, written as OpenEXR, read back and sampled by trackers at frame rate.
//!
//! * [`Channels`] — the seven f32 planes of a map, in file order
//!   ([`Channel::ALL`]): `lat`, `lon`, `east`, `north`, `range`,
//!   `footprint_along`, `footprint_cross`; row-major, LUT pixel (i, j) at index
//!   `j · width + i` holds the value for pixel centre (u, v) = (i, j). A pixel
//!   whose ray reaches no water (or whose distortion inverse does not
//!   converge) holds NaN in every channel.
//! * [`generate_cpu`] — the CPU generator: the f64 core at every pixel
//!   centre, rows spread over all cores with rayon, four rows walked side by
//!   side with [`shorefix_core::Camera::locate_lanes_local`] (the distortion
//!   inverse started from the previous pixels' answers, the crossing to
//!   `locate`'s height tolerance with one height evaluation, pixels off the
//!   common path by [`shorefix_core::Camera::locate_near`]; so the f32
//!   channels equal `locate`'s to within one f32 step, nearly all bit for
//!   bit). `lat` and `lon` come from east/north through a checked fit of
//!   the surface over the box the image covers, found by a survey of every
//!   32nd pixel before the walk: the f32 nearest to the fit wherever that
//!   rounding is unambiguous within the fit's margin, else the f32 of
//!   [`shorefix_core::Camera::surface_point`] (no per-pixel arctangents).
//!   It is also the reference the GPU generator is tested against; any
//!   backend fills the same buffers through [`Channels::as_mut_slices`].
//! * [`write_cpu_exr`] — the CPU generator and the writer in one pass: each
//!   thread computes a block of scanlines and compresses it while it is in
//!   its cache, the calling thread writes the blocks in order; no barrier
//!   between computing and writing and the map never whole in memory (what
//!   `shorefix lut --backend cpu` runs).
//! * [`write_exr`] — one scanline OpenEXR file, FLOAT channels, exactly
//!   width × height, lossless compression only ([`MapCompression`]), written
//!   atomically (temporary file in the same directory, fsync, rename): a
//!   failed write never leaves a truncated map where a good one was. Pixels
//!   are streamed from the channel buffers into exr's per-block encoder, so no
//!   second full copy of the map is made. ZIP/ZIPS blocks are OpenEXR's
//!   standard ZIP blocks (its predictor, then one zlib stream) made here:
//!   zlib level 1 (exr's own encoder uses level 4 and is ~4× slower), one
//!   deflate segment per run of row segments (one row of one channel in one
//!   half of the predictor's output) that are deflated — where at least one
//!   byte in eight repeats the byte two before: latitude, longitude, the
//!   sky's NaN — or stored: the precise channels' noise-like rows, which
//!   level 1 shrank by at most 18 % at most of the deflate time; the 4K map of
//!   `cliff200` is 112 MB instead of 98 MB all deflated. exr writes the
//!   header, offset table and chunks, and any OpenEXR reader inflates them.
//! * [`read_exr`] / [`Lut::open`] — validate and load a map: the header
//!   checked against [`MAX_MAP_SIDE`], [`MAX_MAP_LEVELS`],
//!   [`MAX_MAP_DECODED_BYTES`] and the file's length before anything is
//!   allocated for the pixels, then the pixel checksum (`shorefix.checksum`)
//!   and a sparse check of 9 × 9 pixels against the embedded camera
//!   (`docs/map.md`); [`Lut::from_bytes`] the same from memory; [`Lut::sample`]
//!   interpolates it at any sub-pixel (u, v), the f64 position from a
//!   polynomial fit of [`shorefix_core::Camera::surface_point`] over the
//!   map's east/north box that is checked to 0.1 mm when the map is opened
//!   ([`Lut::surface_fit_error_m`]; `surface_point` itself where it is not);
//!   on x86-64 CPUs with AVX2 and FMA the sampler runs a build for them
//!   (runtime check; intrinsics, four-wide): the portable code with fused
//!   multiply–adds bit for bit, so last-bit differences only from a build
//!   without them.
//!
//! ## Uncertainty channels
//!
//! A map may also carry `sigma_along` and `sigma_cross` ([`SigmaChannel`];
//! FLOAT, metres, 1σ): [`generate_uncertainty_cpu`] fills
//! [`Channels::sigma`] from [`shorefix_core::Camera::locate_with_uncertainty`]
//! at every pixel centre (on the CPU, after whatever backend made the seven
//! channels; NaN where `range` is NaN), [`write_exr`] writes them when present
//! (the channel list stays sorted by name), and [`read_exr`] accepts a map
//! with exactly the seven channels or the seven and both σ channels (a lone
//! σ channel or any other name is a [`LutError::Channels`]), returning the σ
//! planes in [`Channels::sigma`] ([`Lut::stored_sigma`] after
//! [`Lut::open`]). Layered maps ([`write_exr_levels`]) have no σ channels.
//!
//! ## Layered maps: one layer per water level
//!
//! [`write_exr_levels`] writes one multi-part OpenEXR file, one part per
//! water level ([`MapLevel`]), each part the seven channels of the camera
//! with its surface at that level ([`camera_at_height`]). Parts are
//! generated and written one at a time into one set of buffers, so the peak
//! memory while writing is one level's map (28 bytes per pixel) whatever the
//! number of levels; the write is atomic like [`write_exr`]. Each part
//! carries the attributes below plus `shorefix.level` and `shorefix.level_h`.
//! [`read_exr_layers`] reads single- and multi-part maps ([`read_exr`] only
//! single-part ones); [`Lut::open`] takes both, and
//! [`Lut::sample_at_level`] / [`Lut::sample_local_at_level`] take the current
//! water level (in the convention of `shorefix.level`) and interpolate
//! bilinearly in the two layers around it, then linearly in the level. A
//! level outside the layers is [`LevelSampleError::LevelOutOfRange`] (status
//! `level_out_of_range`; never clamped), and a pixel with water in only one
//! of the two layers is [`SampleError::NoIntersection`].
//!
//! Between the two layers the sample follows the pixel's ray (a per-pixel
//! quadratic fit of the ray's height against its range through the two
//! layers; see [`Lut::sample_local_at_level`]): plain linear interpolation in
//! the level missed by up to 1.08 % of the footprint next to the horizon.
//! Measured over every valid pixel of the bundled cameras at full size
//! (Gdynia 1920 × 1080, the 200 m cliff 3840 × 2160), layers 0.5 m apart
//! sampled at ¼, ½ and ¾ of the way against maps made directly at those
//! levels (`SHOREFIX_TIDE_SCALE=1 cargo test --release -p shorefix-lut
//! --test levels`): worst horizontal error 3.3 mm (Gdynia) and 27.8 mm
//! (cliff), 0.0056 % and 0.0087 % of the pixel's along-line-of-sight
//! footprint, 0.033 % and 0.11 % of its smaller footprint.
//!
//! ## Header attributes
//!
//! | attribute | OpenEXR type | content |
//! |---|---|---|
//! | `shorefix.format` | `int` | the map format version, [`MAP_FORMAT`] = 2 (absent in maps of format 1) |
//! | `shorefix.version` | `string` | the shorefix version that wrote the map ([`shorefix_core::VERSION`]) |
//! | `shorefix.camera` | `string` | the camera file's TOML text (UTF-8 bytes), for people; opening a map of format 2 does not read it |
//! | `shorefix.resolved` | `string` | the resolved camera ([`ResolvedCamera`]): every number the map's camera is built from, datums resolved, each f64 bit-exact; opening reads no geoid grid, PROJ data or working directory |
//! | `shorefix.origin` | `v3d` (three little-endian f64) | the ENU frame origin: latitude (degrees), longitude (degrees), ellipsoidal height (metres) — the camera's nadir on the water surface, [`shorefix_core::Camera::frame_origin`] |
//! | `shorefix.checksum` | `string` | `crc32c:` and 8 lower-case hex digits: the CRC-32C of the part's decoded samples, row by row, channel by channel in file order, little-endian (`docs/map.md`; [`ATTR_CHECKSUM`]) |
//! | `shorefix.level` | `double` | layered maps only: the part's water level (metres) in the convention the levels were given in |
//! | `shorefix.level_h` | `double` | layered maps only: the same level as an ellipsoidal height (metres), the surface height the part was made with |
//!
//! OpenEXR's `v3d` (`Imath::V3d`) holds exactly three doubles; `exrheader`
//! prints it as `(lat lon h)` and the Python `OpenEXR` package returns it as a
//! 3-vector. The exr crate has no named variant for it, so it is written as
//! an attribute of type name `v3d` with its 24 bytes.
//!
//! ## Precision
//!
//! `lat`/`lon` in f32 are a convenience (an f32 longitude quantises to
//! ≤ 1.7 m). The precise channels are `east`/`north`: an f32 holds them to
//! half an ulp, ≤ 0.49 mm per axis below 16 384 m from the origin, ≤ 0.98 mm
//! below 32 768 m, ≤ 1.95 mm below 65 536 m. [`Lut::sample`] rebuilds f64
//! latitude/longitude from them through the camera embedded in the header
//! (built from `shorefix.resolved`;
//! [`shorefix_core::Camera::surface_point`]), so at a pixel centre the
//! sampled position is the stored east/north's exact surface point: within
//! 1 mm of [`shorefix_core::Camera::locate`] out to 16 km, and within the f32
//! quantisation above beyond. Outside Rust: `docs/map.md`, "Positions in
//! f64 outside Rust" (the same steps in Python, run by
//! `tests/map_positions.py`).
//!
//! ## Example
//!
//! ```
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! use shorefix_lut::{generate_cpu, write_exr, Channels, Lut, MapCompression};
//! let toml = r#"
//! [camera]
//! width = 64
//! height = 48
//! fx = 60.0
//! fy = 60.0
//! cx = 31.5
//! cy = 23.5
//! [pose]
//! camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
//! target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
//! "#;
//! let camera = shorefix_config::load_str(toml)?;
//! let mut channels = Channels::for_camera(&camera);
//! generate_cpu(&camera, channels.as_mut_slices(), &mut |_rows_done| {})?;
//! let dir = tempfile::tempdir()?;
//! let path = dir.path().join("map.exr");
//! write_exr(&path, &channels, toml, camera.frame_origin(), MapCompression::Zip)?;
//! let lut = Lut::open(&path)?;
//! let s = lut.sample(31.5, 40.25)?; // between pixel centres
//! let fix = camera.locate(31.5, 40.25)?;
//! // Bilinear between centres: a small fraction of the pixel's own footprint.
//! let err = (s.east_m - fix.east_m).hypot(s.north_m - fix.north_m);
//! assert!(err < 0.05 * fix.footprint_along_m, "{err} m");
//! # Ok(()) }
//! ```
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod channels;
mod compression;
mod error;
mod exr_io;
mod generate;
mod integrity;
mod limits;
mod read;
mod resolved;
mod sampler;
mod surface_fit;

pub use channels::{Channel, Channels, MapStats, SigmaChannel, MAX_MAP_PIXELS};
pub use compression::MapCompression;
pub use error::LutError;
pub use exr_io::{
    camera_at_height, write_cpu_exr, write_exr, write_exr_camera, write_exr_codec,
    write_exr_levels, write_exr_with_progress, MapHeader, MapLayer, MapLevel, ZipCodec,
    ATTR_CAMERA, ATTR_LEVEL, ATTR_LEVEL_H, ATTR_ORIGIN, ATTR_VERSION,
};
pub use generate::{generate_cpu, generate_uncertainty_cpu, locate_pixel};
pub use integrity::ATTR_CHECKSUM;
pub use limits::{MAX_MAP_DECODED_BYTES, MAX_MAP_LEVELS, MAX_MAP_SIDE};
pub use read::{read_exr, read_exr_layers, read_exr_layers_from_bytes};
pub use resolved::{ResolvedCamera, ATTR_FORMAT, ATTR_RESOLVED, MAP_FORMAT, MAX_RESOLVED_BYTES};
pub use sampler::{LevelSampleError, LocalSample, Lut, Sample, SampleError};

/// Whether the unit tests comparing the AVX2 + FMA builds with the portable
/// code can run here. Without those instructions it says "skipped" and
/// returns false, except under `CI=true`, where it fails: the test machines
/// have them, and a comparison silently not made would pass.
#[cfg(all(test, target_arch = "x86_64"))]
pub(crate) fn avx2_fma_or_skip(test: &str) -> bool {
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        return true;
    }
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "{test}: this CPU has no AVX2 + FMA under CI=true"
    );
    eprintln!("{test}: skipped (this CPU has no AVX2 + FMA)");
    false
}

/// Uniform numbers in [0, 1) from a xorshift generator seeded with `seed`,
/// for the unit tests.
#[cfg(test)]
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
