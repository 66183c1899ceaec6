//! OpenCV's `cv::FileStorage` calibration files, YAML and XML.
//!
//! The keys read are those `cv::calibrateCamera` users save, as OpenCV's
//! own calibration sample names them:
//!
//! | key | shape | becomes |
//! |---|---|---|
//! | `camera_matrix` | 3 × 3 K = ((fx, skew, cx), (0, fy, cy), (0, 0, 1)) | `fx`, `fy`, `cx`, `cy`, `skew` (pixels) |
//! | `distortion_coefficients` | 1 × N or N × 1, N = 4, 5, 8, 12 or 14 | `distortion` = k1 k2 p1 p2 k3 k4 k5 k6 |
//! | `image_width`, `image_height` | integers | `width`, `height` (pixels) |
//! | `rvec`, `tvec` | 3 × 1 or 1 × 3, both or neither | [`OpenCvPose`] |
//!
//! Other keys are skipped. OpenCV's pixel convention is shorefix's, so the
//! numbers are taken as they are. Of the 12- and 14-term models, the thin
//! prism terms s1 … s4 and the tilt τx, τy are not modelled by shorefix:
//! zeros are accepted, anything else refused by name. K's bottom row must be
//! (0, 0, 1) and K₁₀ (row 1, column 0) 0. K₀₁ is the skew, acting on the
//! distorted coordinates as K does; OpenCV's own `projectPoints` and
//! `undistortPoints` read only fx, fy, cx and cy and ignore it.
//!
//! Written files have `image_width`, `image_height`, `camera_matrix` (`dt:
//! d`), `distortion_coefficients` as 1 × 5 (1 × 8 when any of k4, k5, k6 is
//! other than +0) and `rvec`/`tvec` as 3 × 1 when there is a pose: what
//! `cv2.FileStorage` reads (a test reads them back with it).

mod convert;
mod xml;
mod yaml;

use std::path::Path;

use shorefix_core::Lens;

use crate::Error;

/// A camera's pose as OpenCV's `solvePnP` gives it: a point X in the world
/// frame is X_cam = R(rvec) X + tvec in the camera frame (x right, y down,
/// z forward). Converting it into a shorefix pose needs the world frame's
/// CRS, which the file does not say.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenCvPose {
    /// Rodrigues rotation vector, world → camera: its direction is the axis,
    /// its length the angle in radians.
    pub rvec: [f64; 3],
    /// Translation, world → camera, in the world frame's unit (the camera
    /// centre is −Rᵀ tvec).
    pub tvec: [f64; 3],
}

/// An OpenCV calibration: the lens (a valid one: [`Lens::validate`]) and,
/// when the file has `rvec` and `tvec`, the pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OpenCvCalibration {
    /// Image size, K and the distortion, as shorefix's `[camera]` table.
    pub lens: Lens,
    /// `rvec`/`tvec`, when the file gives them.
    pub pose: Option<OpenCvPose>,
}

/// The two text encodings of `cv::FileStorage` that shorefix reads and writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OpenCvFormat {
    /// `%YAML:1.0` with `!!opencv-matrix` nodes.
    Yaml,
    /// `<opencv_storage>` with `type_id="opencv-matrix"` elements.
    Xml,
}

impl OpenCvFormat {
    /// The format OpenCV would pick for a file name: `.yml` or `.yaml` is
    /// YAML, `.xml` XML (any letter case); `None` otherwise.
    #[must_use]
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "yml" | "yaml" => Some(Self::Yaml),
            "xml" => Some(Self::Xml),
            _ => None,
        }
    }

    /// The format of a file's text, from its start: `%YAML` is YAML, `<` XML.
    pub fn detect(text: &str) -> Result<Self, Error> {
        let t = text.trim_start_matches('\u{feff}').trim_start();
        if t.starts_with("%YAML") {
            Ok(Self::Yaml)
        } else if t.starts_with('<') {
            Ok(Self::Xml)
        } else {
            Err(Error(
                "not an OpenCV FileStorage file: it starts with neither %YAML nor an XML tag"
                    .into(),
            ))
        }
    }
}

/// A top-level scalar or matrix of a FileStorage file, as either encoding
/// gives it (numbers still text).
#[derive(Debug)]
pub(crate) enum Node {
    /// A scalar's text (a string without its quotes).
    Scalar(String),
    /// A matrix: its `rows`, `cols`, `dt` and `data` (elements' text); a
    /// missing part is `None`.
    Matrix {
        rows: Option<String>,
        cols: Option<String>,
        dt: Option<String>,
        data: Option<Vec<String>>,
    },
    /// Anything else: a sequence, or a mapping that is not a matrix.
    Other,
}

/// The top-level keys of a file, in order.
pub(crate) type Nodes = Vec<(String, Node)>;

/// Parses a FileStorage file's text (YAML or XML, told by its start).
pub fn parse(text: &str) -> Result<OpenCvCalibration, Error> {
    let nodes = match OpenCvFormat::detect(text)? {
        OpenCvFormat::Yaml => yaml::parse(text)?,
        OpenCvFormat::Xml => xml::parse(text)?,
    };
    convert::calibration(&nodes)
}

/// Reads a FileStorage file (at most [`crate::CALIBRATION_FILE_CAP`]
/// bytes); errors start with the path.
pub fn read(path: &Path) -> Result<OpenCvCalibration, Error> {
    let text = shorefix_io::read_text_capped(path, crate::CALIBRATION_FILE_CAP, "calibration")?;
    parse(&text).map_err(|e| e.in_file(path))
}

/// The file's text in `format`; the lens is checked first.
pub fn to_string(calibration: &OpenCvCalibration, format: OpenCvFormat) -> Result<String, Error> {
    let matrices = convert::matrices(calibration)?;
    let (w, h) = (calibration.lens.width, calibration.lens.height);
    Ok(match format {
        OpenCvFormat::Yaml => yaml::write(w, h, &matrices),
        OpenCvFormat::Xml => xml::write(w, h, &matrices),
    })
}

/// Writes the file atomically (`shorefix_io::write_file`: a complete file
/// or none); errors start with the path.
pub fn write(
    path: &Path,
    calibration: &OpenCvCalibration,
    format: OpenCvFormat,
) -> Result<(), Error> {
    let text = to_string(calibration, format).map_err(|e| e.in_file(path))?;
    shorefix_io::write_file(path, text.as_bytes())?;
    Ok(())
}
