//! # shorefix-ffi: the C ABI of shorefix
//!
//! Documentation for C users: `docs/c-abi.md` (ownership, statuses, threads, linking).
//!
//! Every capability of [`shorefix_core`] through a stable C ABI: build a
//! camera from plain `#[repr(C)]` structs into memory the caller owns, then
//! locate pixels (pixel → latitude/longitude on the water), project points
//! (latitude/longitude/height → pixel) one at a time or in batches, and convert
//! between geodetic and ECEF coordinates; with the 1σ error ellipse of a fix
//! (`sf_locate_with_uncertainty`) and its sensitivity to the water
//! level (`SfFix.d_east_d_level`). On hosts, the `lut` feature (on
//! by default) adds the lookup-map sampler (`sf_lut_open`, `sf_lut_sample`,
//! `sf_lut_close`) and the `camera-file` feature (on by default) a camera from
//! the camera file's text (`sf_camera_from_toml`). The header is `include/shorefix.h`, generated
//! from this crate by cbindgen (`cbindgen.toml`). `no_std` and
//! allocation-free on bare-metal targets (`target_os = "none"`), where the
//! `lut` part does not exist.
//!
//! ## Naming and calling conventions (stated once, here)
//!
//! - Every exported function is `sf_<noun>[_<verb>]` (`sf_camera_init`,
//!   `sf_locate_batch`); every type is `Sf<Name>` (`SfCamera`, `SfFix`);
//!   enum constants are `SF_<ENUM>_<VARIANT>` (`SF_STATUS_ABOVE_HORIZON`,
//!   `SF_POSE_KIND_TWO_POINT`); plain constants are `SF_<NAME>`.
//! - **Status, not values, is returned.** Every function that can fail returns
//!   an `SfStatus` (a `uint32_t` in C). Results come back through out-pointers
//!   named after what they receive (`fix`, `pixel`, `ecef`), always the last
//!   parameters. An out-pointer is written **only on success** — and for
//!   `SF_STATUS_OUTSIDE_IMAGE`, where the pixel is still given; the function
//!   docs say so per function. On any other status the caller's memory is
//!   untouched.
//! - Status codes start at 4000 ([`SfStatus::Ok`] = 4000), so a status can be
//!   confused neither with 0/false nor with an errno value; test with
//!   `== SF_STATUS_OK`.
//! - **Slices** are a pointer and an element count: a slice `foo` becomes
//!   `foo` and `foo_len` (counted in elements, not bytes). Output slices carry
//!   their own `_len` so that a buffer that is too short is detected
//!   (`SF_STATUS_BAD_LENGTH`) instead of overrun.
//! - **Pointers** are checked for NULL (`SF_STATUS_NULL_POINTER`) and for the
//!   alignment of their type (`SF_STATUS_MISALIGNED`) before anything is read
//!   or written. What cannot be checked — that a pointer points to live memory
//!   of the stated size, and that inputs and outputs do not overlap — is each
//!   function's `# Safety` contract.
//! - **Units** are in the names: `_deg` degrees, `_m` metres, pixels for
//!   `u`, `v`, `fx`, `cx`. The conventions are README.md's
//!   ("Conventions in brief") and `shorefix_core`'s crate docs: WGS84 by default, ECEF with Z on the
//!   rotation axis and X in the 0° meridian, ENU east-north-up, pixel (u right,
//!   v down, centre of the top-left pixel at (0, 0)), OpenCV camera frame and
//!   distortion order `k1 k2 p1 p2 k3 k4 k5 k6`.
//! - **The camera object is the caller's memory** (`SfCamera`: `SF_CAMERA_SIZE`
//!   bytes, `SF_CAMERA_ALIGN`-aligned, stack, static or heap). Nothing is
//!   allocated and nothing needs freeing — except a lookup map: `sf_lut_open`
//!   allocates an opaque `SfLut` (tens of megabytes of channels) and returns
//!   its handle, which `sf_lut_close` frees (NULL-safe). An initialized
//!   camera holds no pointers: it may be copied with `memcpy` and shared
//!   read-only between threads (`sf_locate` and friends only read it).
//! - **No panic crosses the boundary.** The code paths are checked by clippy
//!   (`unwrap_used`, `expect_used`, `panic`, `indexing_slicing` are denied
//!   here and in the core); the shipped libraries are built with
//!   `panic = "abort"` (see `scripts/test-ffi.sh`), and Rust ≥ 1.81 aborts
//!   rather than unwind out of an `extern "C"` function in any build. On bare
//!   metal the `panic-handler` feature supplies a `#[panic_handler]` (it spins)
//!   for programs that have none.
//!
//! ## Building
//!
//! Host (static and shared): `cargo build -p shorefix-ffi --release`
//! (`libshorefix_ffi.a`, `libshorefix_ffi.so` with the SONAME
//! `libshorefix.so.<major>`; `--no-default-features` leaves the `lut` and
//! `camera-file` parts out). Installed as `libshorefix.{a,so}` with a
//! pkg-config file and a CMake package by the `CMakeLists.txt` at the
//! repository root (`docs/c-abi.md`, "Installing"). Cortex-M4F:
//! `cargo rustc -p shorefix-ffi --release --target thumbv7em-none-eabihf
//! --lib --crate-type staticlib --features panic-handler`.
#![cfg_attr(target_os = "none", no_std)]
#![deny(missing_docs)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::undocumented_unsafe_blocks
)]

mod camera;
mod geodesy;
#[cfg(all(feature = "lut", not(target_os = "none")))]
mod lut;
mod ptr;
mod status;
#[cfg(all(feature = "camera-file", not(target_os = "none")))]
mod toml;
mod types;
mod version;

pub use camera::*;
pub use geodesy::*;
#[cfg(all(feature = "lut", not(target_os = "none")))]
pub use lut::*;
pub use status::*;
#[cfg(all(feature = "camera-file", not(target_os = "none")))]
pub use toml::*;
pub use types::*;
pub use version::*;

/// The bare-metal panic handler (feature `panic-handler`): spins forever.
///
/// No code path of the library panics (see the crate docs); this exists only
/// so that a static library for a `target_os = "none"` target links into a
/// program that brings no handler of its own. Programs with their own
/// handler (`panic-halt`, `panic-probe`) leave the feature off.
#[cfg(all(target_os = "none", feature = "panic-handler"))]
#[panic_handler]
fn on_panic(_info: &core::panic::PanicInfo<'_>) -> ! {
    loop {
        core::hint::spin_loop();
    }
}
