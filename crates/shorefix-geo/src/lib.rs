//! # shorefix-geo
//!
//! Documentation: `docs/crs.md`.
//!
//! Coordinates as surveyors give them, through PROJ: a position (x, y, z) in
//! any CRS PROJ knows — an EPSG code (`EPSG:32119`), a compound CRS
//! (`EPSG:32119+5703`, `EPSG:32634+5773`), a PROJ string, WKT — to and from
//! geodetic latitude, longitude (degrees) and ellipsoidal height h (metres)
//! on the CRS's **own geographic base** (NAD83 for EPSG:32119, WGS 84 for
//! EPSG:32634): a projected CRS is only un-projected, with no datum shift.
//!
//! - **(x, y)** are in the CRS's own units with the east axis first
//!   (easting, northing; longitude, latitude in degrees for a geographic
//!   CRS), whatever axis order the CRS's definition declares.
//! - **z**: the height in the CRS's vertical part — a compound CRS's
//!   vertical CRS (EGM96 height, NAVD88 height…), converted to h through
//!   PROJ's geoid grid (h = H + N); or, for a CRS without one, the vertical
//!   CRS named separately ([`Crs::with_vertical`]); else z is already h.
//! - The geoid model is the best one PROJ knows (for the CRS's area of use,
//!   at each point the first whose area contains it) that changes heights
//!   only (`vgridshift`): never one that shifts latitude and longitude, and
//!   never PROJ's "ballpark" h = H. A grid PROJ cannot find is an error
//!   naming the file and the folders searched ([`GeoError::MissingGrid`]).
//! - The meridian convergence γ ([`Crs::convergence_deg`]) is the true
//!   azimuth of grid north (clockwise from true north), positive east of
//!   the central meridian in the northern hemisphere; CIRN's
//!   azimuth/tilt/swing become yaw/pitch/roll as yaw = azimuth + γ,
//!   pitch = tilt − 90°, roll = −swing ([`attitude`]).
//!
//! PROJ is searched for `proj.db` and grids in its default search path
//! (PROJ_DATA when set, else PROJ's user folder and the data folder it was
//! built with), then `/usr/share/proj` and `/usr/local/share/proj` where
//! they exist (Debian's `proj-data` grids), unless the caller gives the
//! folders ([`CrsOptions::search_path`]).
//!
//! Verified against pyproj (`tests/data/gen_crs_vectors.py`,
//! `tests/data/crs_*.csv`) to 1e-9° and 1 mm, the convergence against
//! geodesic azimuths toward grid north.
//!
//! ## Linking PROJ
//!
//! The C API comes from `proj-sys` 0.27 with its `nobuild` feature: only
//! its pre-generated bindings (PROJ 9.6's header), its build script off.
//! Without `nobuild`, proj-sys accepts a system PROJ only from 9.6.2 on and
//! otherwise builds PROJ 9.6.2 from its bundled C++ source with CMake
//! (SQLite and libtiff needed) — Debian 12 ships 9.1.1, so every clean
//! build, and each of the CI's four builds (debug, release, docs, the MSRV
//! check), would compile PROJ. That source build was not timed here (the
//! minutes it takes are the point); with `nobuild`, this crate's first
//! build, proj-sys and its build dependencies included, took 24 s on two
//! cores. This crate's `build.rs` instead asks pkg-config for `proj`
//! at least 9.1 (Debian: `libproj-dev`; Homebrew: `proj`) and links it; a
//! missing or older PROJ is a build error saying what to install. Only
//! functions PROJ 9.1's `proj.h` and `proj_experimental.h` declare are
//! called (`proj_create_compound_crs`, `proj_crs_promote_to_3D` and
//! `proj_crs_demote_to_2D` from the latter), through the 9.6 bindings,
//! whose types and enumerations those functions share with 9.1. The
//! high-level `proj` crate was not used: it does not expose PROJ's list of
//! candidate operations (`proj_create_operations`) and the grids each uses,
//! which the geoid-model search needs.

pub mod attitude;
mod crs;
mod error;
mod pj;
mod points;
mod vertical;

use std::path::Path;

pub use attitude::{cirn_to_yaw_pitch_roll, yaw_pitch_roll_to_cirn, Cirn, YawPitchRoll};
pub use crs::Crs;
pub use error::GeoError;

/// An ellipsoid as PROJ gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Ellipsoid {
    /// PROJ's name ("GRS 1980", "WGS 84").
    pub name: String,
    /// Semi-major axis a, metres.
    pub a_m: f64,
    /// Inverse flattening 1/f; 0 for a sphere.
    pub inv_f: f64,
}

/// Geodetic coordinates on the CRS's own geographic base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Latitude, degrees, north positive.
    pub lat_deg: f64,
    /// Longitude, degrees, east positive.
    pub lon_deg: f64,
    /// Ellipsoidal height, metres.
    pub h_m: f64,
}

/// A position in the CRS: east-first (x, y) in the CRS's units, z in its
/// vertical part (see the crate's documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrsPoint {
    /// Easting (or longitude, degrees).
    pub x: f64,
    /// Northing (or latitude, degrees).
    pub y: f64,
    /// Height: in the vertical CRS, or ellipsoidal, metres.
    pub z: f64,
}

/// Options of [`Crs::with_options`].
#[derive(Debug, Clone, Default)]
pub struct CrsOptions {
    /// A vertical CRS for the heights of a CRS that has none
    /// (`"EPSG:5773"`, EGM96 height); None: z is ellipsoidal.
    pub vertical: Option<String>,
    /// The folders PROJ searches for `proj.db` and grids, in order; None:
    /// the default (see the crate's documentation).
    pub search_path: Option<Vec<String>>,
}
/// The search path used when the caller gives none: PROJ's own (PROJ_DATA
/// when set, else its user folder, `~/.local/share/proj` on Linux, and the
/// data folder it was built with), then `/usr/share/proj` and
/// `/usr/local/share/proj` where they exist and are not listed yet.
#[must_use]
pub fn default_search_path() -> Vec<String> {
    let mut path = pj::default_search_path();
    for extra in ["/usr/share/proj", "/usr/local/share/proj"] {
        if Path::new(extra).is_dir() && !path.iter().any(|p| p == extra) {
            path.push(extra.to_string());
        }
    }
    path
}

/// The version of the PROJ library linked ("9.1.1").
#[must_use]
pub fn proj_version() -> String {
    pj::version()
}
