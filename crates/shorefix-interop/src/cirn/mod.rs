//! The CIRN toolbox's calibration (Coastal Imaging Research Network; the
//! Argus stations): the intrinsics vector `[NU NV c0U c0V fx fy d1 d2 d3 t1
//! t2]` and the extrinsics `[x y z azimuth tilt swing]`.
//!
//! CIRN's lens (`distortUV.m`), with U, V and c0U, c0V in MATLAB's 1-based
//! pixels (U = 1 at the centre of the first column; `imageRectifier.m`
//! reads the image as `I(round(Vd), round(Ud))`):
//!
//! ```text
//! x = (U − c0U)/fx,  y = (V − c0V)/fy,  r² = x² + y²
//! fr = 1 + d1 r² + d2 r⁴ + d3 r⁶
//! dx = 2 t1 x y + t2 (r² + 2x²),  dy = t1 (r² + 2y²) + 2 t2 x y
//! Ud = (x fr + dx) fx + c0U,  Vd = (y fr + dy) fy + c0V
//! ```
//!
//! OpenCV's (shorefix's) is the same polynomial with k1 = d1, k2 = d2,
//! k3 = d3, p1 = t1, p2 = t2 (same order, same signs; k4..k6 = 0, no skew),
//! in 0-based pixels: u = U − 1, so cx = c0U − 1 and cy = c0V − 1.
//! A lens with skew or k4..k6 has no CIRN form and is refused.
//!
//! Files: MATLAB `.mat` (level 5, as `save` writes by default, compressed
//! or not), the variables `intrinsics` (1 × 11 or 11 × 1) and `extrinsics`
//! (1 × 6 or 6 × 1, optional), every other variable skipped; and a text
//! form ([`text`]). `.mat` files are read with the `matfile` crate and
//! written here (level 5, uncompressed, the doubles bit for bit).

mod level5;
mod mat;
mod mat_write;
pub mod text;

use std::path::Path;

use shorefix_core::{Distortion, Lens};

use crate::Error;

/// The names of the intrinsics vector's elements, in order.
pub const INTRINSICS_NAMES: [&str; 11] = [
    "NU", "NV", "c0U", "c0V", "fx", "fy", "d1", "d2", "d3", "t1", "t2",
];

/// The names of the extrinsics vector's elements, in order.
pub const EXTRINSICS_NAMES: [&str; 6] = ["x", "y", "z", "azimuth", "tilt", "swing"];

/// CIRN's intrinsics, as CIRN stores them (doubles, kept bit for bit).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CirnIntrinsics {
    /// NU, image width, pixels (a whole number).
    pub nu: f64,
    /// NV, image height, pixels (a whole number).
    pub nv: f64,
    /// c0U, principal point column, 1-based pixels (cx + 1).
    pub c0u: f64,
    /// c0V, principal point row, 1-based pixels (cy + 1).
    pub c0v: f64,
    /// fx, focal length along U, pixels.
    pub fx: f64,
    /// fy, focal length along V, pixels.
    pub fy: f64,
    /// d1, radial, the r² term (k1).
    pub d1: f64,
    /// d2, radial, the r⁴ term (k2).
    pub d2: f64,
    /// d3, radial, the r⁶ term (k3).
    pub d3: f64,
    /// t1, tangential (p1).
    pub t1: f64,
    /// t2, tangential (p2).
    pub t2: f64,
}

/// CIRN's extrinsics: the camera's position in the world frame (its unit)
/// and its azimuth, tilt and swing, radians (`CIRNangles2R.m`). Converting
/// them into a shorefix pose needs the world frame's CRS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CirnExtrinsics {
    /// Camera x in the world frame.
    pub x: f64,
    /// Camera y in the world frame.
    pub y: f64,
    /// Camera z in the world frame (up).
    pub z: f64,
    /// Azimuth, radians (`CIRNangles2R.m`).
    pub azimuth: f64,
    /// Tilt, radians.
    pub tilt: f64,
    /// Swing, radians.
    pub swing: f64,
}

/// A CIRN calibration: intrinsics (a valid lens: [`CirnIntrinsics::to_lens`]
/// succeeds) and, when given, extrinsics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CirnCalibration {
    /// The intrinsics vector.
    pub intrinsics: CirnIntrinsics,
    /// The extrinsics vector, when the file has one.
    pub extrinsics: Option<CirnExtrinsics>,
}

/// A shorefix camera-file key → the intrinsics element it comes from.
fn source(field: &str) -> &'static str {
    match field {
        "camera.width" => "intrinsics NU",
        "camera.height" => "intrinsics NV",
        "camera.fx" => "intrinsics fx",
        "camera.fy" => "intrinsics fy",
        "camera.cx" => "intrinsics c0U",
        "camera.cy" => "intrinsics c0V",
        "camera.skew" => "skew",
        _ => "intrinsics d1 d2 d3 t1 t2",
    }
}

/// NU or NV as a u32 (past u32 the lens check's range message applies).
fn side(x: f64, name: &str) -> Result<u32, Error> {
    if !(x >= 0.0) || x.fract() != 0.0 {
        return Err(Error(format!(
            "intrinsics {name}: `{x:?}` is not a whole number of pixels"
        )));
    }
    Ok(if x > f64::from(u32::MAX) {
        u32::MAX
    } else {
        x as u32
    })
}

impl CirnIntrinsics {
    /// From the 11 numbers in CIRN's order; an error names the count.
    pub fn from_slice(v: &[f64]) -> Result<Self, Error> {
        let &[nu, nv, c0u, c0v, fx, fy, d1, d2, d3, t1, t2] = v else {
            return Err(Error(format!(
                "intrinsics: {} numbers, expected 11 ({})",
                v.len(),
                INTRINSICS_NAMES.join(" ")
            )));
        };
        Ok(Self {
            nu,
            nv,
            c0u,
            c0v,
            fx,
            fy,
            d1,
            d2,
            d3,
            t1,
            t2,
        })
    }

    /// The 11 numbers in CIRN's order.
    #[must_use]
    pub fn to_array(&self) -> [f64; 11] {
        let s = self;
        [
            s.nu, s.nv, s.c0u, s.c0v, s.fx, s.fy, s.d1, s.d2, s.d3, s.t1, s.t2,
        ]
    }

    /// shorefix's lens: cx = c0U − 1, cy = c0V − 1, distortion
    /// [d1, d2, t1, t2, d3], no skew; checked by [`Lens::validate`].
    pub fn to_lens(&self) -> Result<Lens, Error> {
        let lens = Lens {
            width: side(self.nu, "NU")?,
            height: side(self.nv, "NV")?,
            fx: self.fx,
            fy: self.fy,
            cx: self.c0u - 1.0,
            cy: self.c0v - 1.0,
            skew: 0.0,
            distortion: Distortion([self.d1, self.d2, self.t1, self.t2, self.d3, 0.0, 0.0, 0.0]),
        };
        crate::validate_lens(&lens, &source)?;
        Ok(lens)
    }

    /// CIRN's intrinsics of a shorefix lens: c0U = cx + 1, c0V = cy + 1.
    /// Refused: an invalid lens, skew (CIRN's lens has none) and the
    /// rational terms k4..k6 (CIRN's has none).
    pub fn from_lens(lens: &Lens) -> Result<Self, Error> {
        crate::validate_lens(lens, &|f| match f {
            "camera.width" => "NU",
            "camera.height" => "NV",
            _ => "lens",
        })?;
        if lens.skew != 0.0 {
            return Err(Error(format!(
                "camera.skew = {:?}: CIRN's intrinsics have no skew",
                lens.skew
            )));
        }
        let [k1, k2, p1, p2, k3, k4, k5, k6] = lens.distortion.0;
        if [k4, k5, k6].iter().any(|&k| k != 0.0) {
            return Err(Error(format!(
                "camera.distortion: k4 k5 k6 = {k4:?} {k5:?} {k6:?}: CIRN's lens has no rational terms (d1 d2 d3 t1 t2 only)"
            )));
        }
        Ok(Self {
            nu: f64::from(lens.width),
            nv: f64::from(lens.height),
            c0u: lens.cx + 1.0,
            c0v: lens.cy + 1.0,
            fx: lens.fx,
            fy: lens.fy,
            d1: k1,
            d2: k2,
            d3: k3,
            t1: p1,
            t2: p2,
        })
    }
}

impl CirnExtrinsics {
    /// From the 6 numbers in CIRN's order, finite; an error names the count.
    pub fn from_slice(v: &[f64]) -> Result<Self, Error> {
        let &[x, y, z, azimuth, tilt, swing] = v else {
            return Err(Error(format!(
                "extrinsics: {} numbers, expected 6 ({})",
                v.len(),
                EXTRINSICS_NAMES.join(" ")
            )));
        };
        if let Some((name, value)) = EXTRINSICS_NAMES.iter().zip(v).find(|(_, x)| !x.is_finite()) {
            return Err(Error(format!(
                "extrinsics {name}: must be a finite number, got {value:?}"
            )));
        }
        Ok(Self {
            x,
            y,
            z,
            azimuth,
            tilt,
            swing,
        })
    }

    /// The 6 numbers in CIRN's order.
    #[must_use]
    pub fn to_array(&self) -> [f64; 6] {
        [self.x, self.y, self.z, self.azimuth, self.tilt, self.swing]
    }
}

impl CirnCalibration {
    /// Checks the intrinsics (a valid lens) and returns the calibration.
    pub(crate) fn checked(
        intrinsics: CirnIntrinsics,
        extrinsics: Option<CirnExtrinsics>,
    ) -> Result<Self, Error> {
        intrinsics.to_lens()?;
        Ok(Self {
            intrinsics,
            extrinsics,
        })
    }
}

/// The first bytes of a MATLAB level 5 (and 7.3) `.mat` file's header.
const MAT_MAGIC: &[u8] = b"MATLAB ";

/// Reads a CIRN calibration: a `.mat` file (told by its header, `MATLAB
/// 5.0 MAT-file`) or the text form. Errors start with the path.
pub fn read(path: &Path) -> Result<CirnCalibration, Error> {
    let bytes = shorefix_io::read_capped(path, crate::CALIBRATION_FILE_CAP, "calibration")?;
    let parsed = if bytes.starts_with(MAT_MAGIC) {
        mat::parse(&bytes)
    } else {
        std::str::from_utf8(&bytes)
            .map_err(|_| Error("neither a MATLAB .mat file nor text (not UTF-8)".into()))
            .and_then(text::parse)
    };
    parsed.map_err(|e| e.in_file(path))
}

/// Parses a `.mat` file's bytes.
pub fn parse_mat(bytes: &[u8]) -> Result<CirnCalibration, Error> {
    mat::parse(bytes)
}

/// Writes the text form atomically (`shorefix_io::write_file`); the
/// intrinsics are checked first.
pub fn write_text(path: &Path, calibration: &CirnCalibration) -> Result<(), Error> {
    let t = text::to_string(calibration).map_err(|e| e.in_file(path))?;
    shorefix_io::write_file(path, t.as_bytes())?;
    Ok(())
}

/// A `.mat` file's bytes (MATLAB level 5, uncompressed): `intrinsics`
/// (1 × 11) and, when present, `extrinsics` (1 × 6), as doubles kept bit
/// for bit; the intrinsics are checked first.
pub fn to_mat(calibration: &CirnCalibration) -> Result<Vec<u8>, Error> {
    mat_write::to_bytes(calibration)
}

/// Writes a `.mat` file atomically (`shorefix_io::write_file`); the
/// intrinsics are checked first.
pub fn write_mat(path: &Path, calibration: &CirnCalibration) -> Result<(), Error> {
    let bytes = to_mat(calibration).map_err(|e| e.in_file(path))?;
    shorefix_io::write_file(path, &bytes)?;
    Ok(())
}
