//! The crate's error: one line naming the CRS definition (as given) and what
//! is wrong, with PROJ's own reason where PROJ gave one.

use std::fmt;

/// What went wrong, each a one-line message (`Display`).
#[derive(Debug, Clone, PartialEq)]
pub enum GeoError {
    /// PROJ could not make a CRS of the definition (unknown code, bad PROJ
    /// string or WKT), or the CRS is of a kind this crate does not convert
    /// (geocentric, engineering, a bare vertical CRS), or has no inverse.
    Crs {
        /// The definition as given.
        definition: String,
        /// Why, with PROJ's reason where it gave one.
        reason: String,
    },
    /// The geoid model that turns the CRS's heights into ellipsoidal heights
    /// needs a grid file PROJ cannot find.
    MissingGrid {
        /// The definition as given.
        definition: String,
        /// The vertical CRS whose heights need the grid.
        vertical: String,
        /// The grid files (PROJ's names) that are missing.
        grids: Vec<String>,
        /// Where PROJ looked, in order.
        search_path: Vec<String>,
    },
    /// PROJ knows no geoid model from the CRS's vertical datum to
    /// ellipsoidal heights on its own geographic base without a horizontal
    /// datum shift (PROJ would only offer h = H, a "ballpark" height).
    NoGeoidModel {
        /// The definition as given.
        definition: String,
        /// The vertical CRS.
        vertical: String,
    },
    /// A point could not be converted: not finite, outside the projection's
    /// domain, outside the geoid grid.
    Point {
        /// The definition as given.
        definition: String,
        /// Why, with the point and PROJ's reason.
        reason: String,
    },
    /// The CRS's ellipsoid is not the one the caller works on.
    EllipsoidMismatch {
        /// The definition as given.
        definition: String,
        /// The CRS's ellipsoid name (PROJ's).
        crs_ellipsoid: String,
        /// Its semi-major axis a, metres.
        crs_a_m: f64,
        /// Its inverse flattening 1/f (0 for a sphere).
        crs_inv_f: f64,
        /// The caller's semi-major axis a, metres.
        expected_a_m: f64,
        /// The caller's inverse flattening 1/f.
        expected_inv_f: f64,
    },
    /// A CIRN/Argus angle out of its range (`tilt` outside [0, 180]°) or not
    /// finite.
    Angle {
        /// The angle's name (`azimuth`, `tilt`, `swing`, `convergence`, …).
        name: &'static str,
        /// Why.
        reason: String,
    },
}

impl fmt::Display for GeoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GeoError::Crs { definition, reason } => write!(f, "CRS {definition:?}: {reason}"),
            GeoError::MissingGrid {
                definition,
                vertical,
                grids,
                search_path,
            } => write!(
                f,
                "CRS {definition:?}: heights in {vertical} need {}, which PROJ cannot find; it \
                 looked in {} (put the file, from https://cdn.proj.org/ or `projsync --file \
                 NAME`, in one of these folders or in a folder named by PROJ_DATA)",
                match grids.as_slice() {
                    [one] => format!("the geoid grid {one}"),
                    more => format!(
                        "one of the geoid grids {} (in PROJ's order of preference)",
                        more.join(", ")
                    ),
                },
                if search_path.is_empty() {
                    "no folder".to_string()
                } else {
                    search_path.join(", ")
                }
            ),
            GeoError::NoGeoidModel {
                definition,
                vertical,
            } => write!(
                f,
                "CRS {definition:?}: PROJ knows no geoid model from {vertical} to ellipsoidal \
                 heights on this CRS's own geographic base without a horizontal datum shift"
            ),
            GeoError::Point { definition, reason } => write!(f, "CRS {definition:?}: {reason}"),
            GeoError::EllipsoidMismatch {
                definition,
                crs_ellipsoid,
                crs_a_m,
                crs_inv_f,
                expected_a_m,
                expected_inv_f,
            } => write!(
                f,
                "CRS {definition:?} is on the ellipsoid {crs_ellipsoid} (a = {crs_a_m} m, \
                 1/f = {crs_inv_f}), not the one expected (a = {expected_a_m} m, \
                 1/f = {expected_inv_f})"
            ),
            GeoError::Angle { name, reason } => write!(f, "{name}: {reason}"),
        }
    }
}

impl std::error::Error for GeoError {}
