//! # shorefix-core
//!
//! Documentation: `docs/conventions.md` (frames, signs, units), `docs/accuracy.md`.
//!
//! A fixed shore camera's pixel → latitude/longitude on the sea surface, and
//! back. `no_std`, f64, no allocation. Implements the method of
//! two reference points of Naus & Szulc (2014, [`bibliography`]) with its
//! errata, a real lens (OpenCV's distortion model), the curved sea surface and
//! terrestrial refraction.
//!
//! ## Conventions (stated once, here)
//!
//! | thing | convention |
//! |---|---|
//! | units | degrees and metres at every public interface ([`Geodetic`]), radians inside |
//! | ellipsoid | WGS84 default; GRS80; any (a, 1/f) ([`Ellipsoid`]) |
//! | ECEF | Z on the rotation axis, X in the 0° meridian, Y at 90° E (the paper's 𝔗^G) |
//! | ENU | east, north, up; up = ellipsoid normal unless [`Normal::Geocentric`] (paper eqs. 3–5, 7). [`Enu::rotation`] maps ENU → ECEF, columns east, north, up |
//! | pixel | u right, v down, centre of the top-left pixel (0, 0) (OpenCV) |
//! | camera frame | OpenCV: x right, y down, z forward. The paper's (e1, e2, e3) = (−x, −y, z) |
//! | rotation | [`Camera::rotation`] maps camera → ECEF: r_ecef = R r_cam, columns x, y, z |
//! | intrinsics | u = fx x_d + skew y_d + cx, v = fy y_d + cy |
//! | distortion | OpenCV order k1 k2 p1 p2 k3 k4 k5 k6 ([`Distortion`]) |
//! | attitude | yaw clockwise from north, pitch up from horizontal, roll turns x down ([`Attitude`]) |
//!
//! ## Example
//!
//! ```
//! use shorefix_core::*;
//! let config = CameraConfig {
//!     ellipsoid: Ellipsoid::WGS84,
//!     lens: Lens { width: 1920, height: 1080, fx: 2200.0, fy: 2200.0, cx: 959.5, cy: 539.5,
//!                  skew: 0.0, distortion: Distortion::NONE },
//!     pose: Pose {
//!         camera: Geodetic::new(54.5330, 18.5630, 73.0),
//!         attitude: Attitude::TwoPoint { target: Geodetic::new(54.5420, 18.5900, 31.4), roll_deg: 0.0 },
//!     },
//!     surface: SurfaceConfig::default(),
//! };
//! let camera = Camera::new(&config).unwrap();
//! let fix = camera.locate(959.5, 539.5).unwrap(); // the principal point sees the target
//! assert!((fix.lat_deg - 54.5420).abs() < 1e-9 && (fix.lon_deg - 18.5900).abs() < 1e-9);
//! let px = camera.project(fix.lat_deg, fix.lon_deg, fix.h_m).unwrap();
//! assert!((px.u - 959.5).abs() < 1e-6 && (px.v - 539.5).abs() < 1e-6);
//! ```
#![cfg_attr(not(test), no_std)]
#![deny(missing_docs)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

pub mod bibliography;
pub mod calibrate;
pub mod camera;
pub mod datum;
pub mod ellipsoid;
pub mod error;
pub mod frame;
pub mod lanes;
pub mod lens;
pub mod math;
pub(crate) mod pipeline;
pub mod pose;
pub mod surface;
pub mod uncertainty;
pub mod visibility;

pub use camera::{Camera, CameraConfig, Fix, Pixel, ScanHint, SurfaceConfig};
pub use datum::HeightRef;
pub use ellipsoid::{Ellipsoid, Geodetic};
pub use error::{ConfigError, ConfigErrorKind, LocateError, ProjectError};
pub use frame::{Enu, Normal};
pub use glam::{DMat3, DVec3};
pub use lanes::{Lanes, LocalFix, LANES};
pub use lens::{Distortion, Lens};
pub use pose::{Attitude, Pose};
pub use surface::{Path, Surface, SurfaceModel};
pub use uncertainty::{Sigmas, Uncertainty};

/// The crate version, for file headers and `sf_version`.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
