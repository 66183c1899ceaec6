//! # shorefix-interop
//!
//! Camera calibrations in the formats users have, converted exactly to and
//! from shorefix's lens ([`shorefix_core::Lens`], the `[camera]` table of
//! the camera file, `docs/camera-file.md`): the user's guide is
//! `docs/interop.md`.
//!
//! - [`opencv`]: OpenCV's `cv::FileStorage` files, YAML and XML
//!   (`camera_matrix`, `distortion_coefficients`, `image_width`,
//!   `image_height`, and `rvec`/`tvec` when there).
//! - [`cirn`]: the CIRN toolbox's (Coastal Imaging Research Network, Argus
//!   stations) intrinsics vector `[NU NV c0U c0V fx fy d1 d2 d3 t1 t2]` and
//!   extrinsics `[x y z azimuth tilt swing]`, from MATLAB `.mat` files and
//!   from a plain text form.
//!
//! ## Pixels and numbers
//!
//! shorefix's pixels are OpenCV's: (0, 0) is the centre of the top-left
//! pixel, u = fx x_d + skew y_d + cx, v = fy y_d + cy for the distorted
//! normalised coordinates (x_d, y_d) (`docs/conventions.md`), so an OpenCV
//! calibration converts number for number. CIRN's pixels are MATLAB's
//! (1-based: U = 1 at the centre of the first column), so cx = c0U − 1 and
//! cy = c0V − 1; that shift is exact in f64 for every c0U in [0.5, 2⁵³], and
//! cx + 1 is exact when cx is a multiple of the spacing of doubles at
//! cx + 1, which ordinary values are (`docs/interop.md`, "Round trips").
//!
//! Numbers are read with Rust's correctly rounded decimal parser and written
//! in the shortest form that reads back to the same f64, so a file imported,
//! exported and imported again gives the same numbers bit for bit.
//!
//! ## Parsers
//!
//! Maintained parsers where one fits: `yaml-rust2` for OpenCV's YAML once
//! its first line is set aside (OpenCV 4 writes `%YAML:1.0`, which is no
//! YAML directive; `yaml-rust2` and `serde_yaml` both refuse it there, see
//! `opencv/yaml.rs`), `roxmltree` for the XML, `matfile` for `.mat` files.
//! The writers are hand-written: a fixed layout of a few lines, which no
//! YAML or XML crate would write in OpenCV's dialect (`%YAML:1.0`,
//! `!!opencv-matrix`, `type_id`), and `matfile` cannot write at all (the
//! `.mat` writer, `cirn/mat_write.rs`, is a fixed level 5 layout).
//!
//! ## Errors
//!
//! Every error ([`Error`]) is one line naming what is wrong: the key or
//! variable, the shape or the value, and for files the path first. A lens
//! is checked by [`shorefix_core::Lens::validate`], the camera file's own
//! check, whose message names the camera-file key beside the format's
//! (`camera_matrix[0][0] (camera.fx): must be greater than 0`).

pub mod cirn;
mod number;
pub mod opencv;

use std::fmt;

pub use cirn::{CirnCalibration, CirnExtrinsics, CirnIntrinsics};
pub use opencv::{OpenCvCalibration, OpenCvFormat, OpenCvPose};

/// The most bytes a calibration file may have (64 MiB): OpenCV's
/// calibration output may carry every view's image points.
pub const CALIBRATION_FILE_CAP: u64 = 64 * 1024 * 1024;

/// A calibration that could not be read, converted or written: one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error(pub String);

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Error {}

impl Error {
    /// `what: message`.
    pub(crate) fn new(what: &str, message: impl fmt::Display) -> Self {
        Self(format!("{what}: {message}"))
    }

    /// The same error with the file's path in front.
    #[must_use]
    pub(crate) fn in_file(self, path: &std::path::Path) -> Self {
        Self(format!("{}: {}", path.display(), self.0))
    }
}

impl From<shorefix_io::Error> for Error {
    fn from(e: shorefix_io::Error) -> Self {
        Self(e.0)
    }
}

/// Text from a file as an error shows it: on one line (control characters
/// escaped, `\n` for a newline) and at most 40 characters (then `…`).
pub(crate) fn shown(text: &str) -> String {
    let mut s = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == 40 {
            s.push('…');
            break;
        }
        if c.is_control() {
            s.extend(c.escape_default());
        } else {
            s.push(c);
        }
    }
    s
}

/// A lens checked by [`shorefix_core::Lens::validate`], its error naming
/// the format's source of the field (`names` maps a camera-file key such as
/// `camera.fx` to the format's name for it) beside the key.
pub(crate) fn validate_lens(
    lens: &shorefix_core::Lens,
    names: &dyn Fn(&str) -> &'static str,
) -> Result<(), Error> {
    lens.validate().map_err(|e| {
        let full = e.to_string();
        let message = full
            .strip_prefix(e.field)
            .and_then(|m| m.strip_prefix(": "))
            .unwrap_or(&full);
        Error(format!("{} ({}): {message}", names(e.field), e.field))
    })
}
