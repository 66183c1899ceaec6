//! The int8 status of each point: one code per status word of the command
//! line (`docs/conventions.md`, "Statuses"), numbered as the C ABI's
//! `SF_STATUS_*` less 4000.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use shorefix_core::{LocateError, ProjectError};
use shorefix_lut::{LevelSampleError, SampleError};

/// A position or a pixel was found.
pub const OK: i8 = 0;
/// `locate`: the ray does not reach the water.
pub const ABOVE_HORIZON: i8 = 1;
/// `project`: the point is behind the camera.
pub const BEHIND_CAMERA: i8 = 2;
/// `project`: outside the image (u, v still given); `Lut.sample`: (u, v)
/// outside the map.
pub const OUTSIDE_IMAGE: i8 = 3;
/// The distortion inverse, the crossing or the refracted ray did not converge.
pub const NO_CONVERGENCE: i8 = 4;
/// An input is NaN or infinite, or a latitude is outside [−90, 90].
pub const INVALID_INPUT: i8 = 5;
/// `Lut.sample`: a map pixel with weight in the interpolation has no water.
pub const NO_INTERSECTION: i8 = 6;
/// `Lut.sample_at_level`: the level is outside the map's layers.
pub const LEVEL_OUT_OF_RANGE: i8 = 7;

/// Every status word and its code, in code order.
pub const ALL: [(&str, i8); 8] = [
    ("ok", OK),
    ("above_horizon", ABOVE_HORIZON),
    ("behind_camera", BEHIND_CAMERA),
    ("outside_image", OUTSIDE_IMAGE),
    ("no_convergence", NO_CONVERGENCE),
    ("invalid_input", INVALID_INPUT),
    ("no_intersection", NO_INTERSECTION),
    ("level_out_of_range", LEVEL_OUT_OF_RANGE),
];

/// The code of a `locate` failure.
pub fn of_locate(e: LocateError) -> i8 {
    match e {
        LocateError::NotFinite => INVALID_INPUT,
        LocateError::AboveHorizon => ABOVE_HORIZON,
        LocateError::NoConvergence => NO_CONVERGENCE,
    }
}

/// The code of a `project` failure.
pub fn of_project(e: ProjectError) -> i8 {
    match e {
        ProjectError::NotFinite => INVALID_INPUT,
        ProjectError::BehindCamera => BEHIND_CAMERA,
        ProjectError::OutsideImage { .. } => OUTSIDE_IMAGE,
        ProjectError::NoConvergence => NO_CONVERGENCE,
    }
}

/// The code of a map sample's failure (as the C ABI's `sf_lut_sample`).
pub fn of_sample(e: SampleError) -> i8 {
    match e {
        SampleError::NotFinite => INVALID_INPUT,
        SampleError::OutsideImage => OUTSIDE_IMAGE,
        SampleError::NoIntersection => NO_INTERSECTION,
        SampleError::NoSurfacePoint => NO_CONVERGENCE,
    }
}

/// The code of a layered map sample's failure.
pub fn of_level(e: LevelSampleError) -> i8 {
    match e {
        LevelSampleError::LevelNotFinite => INVALID_INPUT,
        LevelSampleError::LevelOutOfRange { .. } => LEVEL_OUT_OF_RANGE,
        LevelSampleError::Sample(e) => of_sample(e),
    }
}

/// The status word of an int8 status code (`0` → `"ok"`), as the command
/// line prints it; `ValueError` for a code that is none.
#[pyfunction]
pub fn status_name(code: i64) -> PyResult<&'static str> {
    ALL.iter()
        .find(|(_, c)| i64::from(*c) == code)
        .map(|(name, _)| *name)
        .ok_or_else(|| PyValueError::new_err(format!("code: no status has code {code} (0 to 7)")))
}
