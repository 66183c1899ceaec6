//! The points file of `shorefix calibrate` and `shorefix preview` (CSV):
//! control points and sea-horizon points.
//!
//! UTF-8, one point per line (LF or CRLF), fields separated by commas
//! (spaces around them are ignored); a byte order mark at the start is
//! skipped, and so are blank lines and lines starting with `#`.
//!
//! | row | meaning |
//! |---|---|
//! | `u,v,lat,lon,h` | a control point: pixel (u right, v down, top-left pixel centre (0, 0)) and its geodetic position (degrees; h ellipsoidal metres) |
//! | `u,v,lat,lon,h,sigma_px` | the same with the pixel's 1σ (pixels, > 0) |
//! | `u,v,horizon` | a pixel on the visible sea horizon |
//! | `u,v,horizon,sigma_px` | the same with its 1σ across the horizon |
//!
//! With a CRS ([`parse_points_in`], `shorefix calibrate --crs`) the control
//! rows are `u,v,x,y,z[,sigma_px]` instead: (x, y, z) in the CRS, converted
//! by the caller's function.
//!
//! An optional header line `u,v,lat,lon,h` or `u,v,lat,lon,h,sigma_px` (with a
//! CRS: `u,v,x,y,z` or `u,v,x,y,z,sigma_px`) may come first. A point without σ gets 1 px; the parameters' σ are scaled by the
//! a-posteriori variance factor, so only the ratios of the σ matter. A bad
//! line is an error naming its line number ("row", 1-based, counting every
//! line of the file) and the column (1-based, with its name).

use shorefix_core::calibrate::{ControlPoint, HorizonPoint};
use shorefix_core::Geodetic;

use crate::FileError;

/// The points of a points file, with the line each came from.
#[derive(Debug, Default)]
pub struct Points {
    /// Control points, in file order.
    pub control: Vec<ControlPoint>,
    /// Line numbers (1-based) of the control points.
    pub control_rows: Vec<usize>,
    /// Horizon points, in file order.
    pub horizon: Vec<HorizonPoint>,
    /// Line numbers (1-based) of the horizon points.
    pub horizon_rows: Vec<usize>,
}

const COLUMNS: [&str; 6] = ["u", "v", "lat", "lon", "h", "sigma_px"];
const CRS_COLUMNS: [&str; 6] = ["u", "v", "x", "y", "z", "sigma_px"];

/// A function from (x, y, z) in a CRS to the geodetic point, its error one
/// line.
pub type ToGeodetic<'a> = &'a mut dyn FnMut(f64, f64, f64) -> Result<Geodetic, String>;

/// Parses points-file text (see the module docs); errors name the row and
/// the column.
pub fn parse_points(text: &str) -> Result<Points, FileError> {
    parse_points_in(text, None)
}

/// Parses points-file text whose control rows are `u,v,x,y,z[,sigma_px]`
/// when `to_geodetic` is given (see the module docs): each (x, y, z)
/// becomes its geodetic point through it. A header of the other form is
/// an error saying which columns are expected.
pub fn parse_points_in(
    text: &str,
    mut to_geodetic: Option<ToGeodetic<'_>>,
) -> Result<Points, FileError> {
    let columns = if to_geodetic.is_some() {
        CRS_COLUMNS
    } else {
        COLUMNS
    };
    let [_, _, c3, c4, c5, _] = columns;
    let mut pts = Points::default();
    let mut first = true;
    // A UTF-8 byte order mark (Excel's "CSV UTF-8" writes one) is no part of
    // the first field; a U+FEFF anywhere else still is.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    for (i, line) in text.lines().enumerate() {
        let row = i + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if first {
            first = false;
            if fields.first().is_some_and(|f| f.eq_ignore_ascii_case("u")) {
                let ok = (fields.len() == 5 || fields.len() == 6)
                    && fields
                        .iter()
                        .zip(columns)
                        .all(|(f, c)| f.eq_ignore_ascii_case(c));
                if !ok {
                    let other = if to_geodetic.is_some() {
                        " (x, y, z in the CRS of --crs)"
                    } else {
                        " (x, y, z columns need --crs)"
                    };
                    return Err(FileError(format!(
                        "row {row}: the header must be u,v,{c3},{c4},{c5} or u,v,{c3},{c4},{c5},sigma_px{other}, got {line:?}"
                    )));
                }
                continue;
            }
        }
        let num = |col: usize| -> Result<f64, FileError> {
            let name = columns.get(col).copied().unwrap_or("?");
            let text = fields.get(col).copied().unwrap_or("");
            match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(FileError(format!(
                    "row {row}, column {} ({name}): not a finite number: {text:?}",
                    col + 1
                ))),
            }
        };
        let sigma = |col: usize| -> Result<Option<f64>, FileError> {
            if fields.len() <= col {
                return Ok(None);
            }
            let s = num(col)?;
            if s <= 0.0 {
                return Err(FileError(format!(
                    "row {row}, column {} (sigma_px): must be greater than 0, got {s}",
                    col + 1
                )));
            }
            Ok(Some(s))
        };
        let is_horizon = fields
            .get(2)
            .is_some_and(|f| f.eq_ignore_ascii_case("horizon"));
        if is_horizon {
            if !(fields.len() == 3 || fields.len() == 4) {
                return Err(FileError(format!(
                    "row {row}: a horizon row is u,v,horizon[,sigma_px], got {} columns",
                    fields.len()
                )));
            }
            pts.horizon.push(HorizonPoint {
                u: num(0)?,
                v: num(1)?,
                sigma_px: sigma(3)?,
            });
            pts.horizon_rows.push(row);
            continue;
        }
        if !(fields.len() == 5 || fields.len() == 6) {
            return Err(FileError(format!(
                "row {row}: expected u,v,{c3},{c4},{c5}[,sigma_px] or u,v,horizon[,sigma_px], got {} columns",
                fields.len()
            )));
        }
        let (u, v, a, b, c) = (num(0)?, num(1)?, num(2)?, num(3)?, num(4)?);
        let point = match to_geodetic.as_mut() {
            Some(f) => f(a, b, c).map_err(|e| FileError(format!("row {row}: x, y, z: {e}")))?,
            None => {
                if !(-90.0..=90.0).contains(&a) {
                    return Err(FileError(format!(
                        "row {row}, column 3 (lat): must be in [-90, 90], got {a}"
                    )));
                }
                Geodetic::new(a, b, c)
            }
        };
        pts.control.push(ControlPoint {
            u,
            v,
            point,
            sigma_px: sigma(5)?,
        });
        pts.control_rows.push(row);
    }
    Ok(pts)
}

/// The `[uncertainty]` table of a calibrated camera file: `sigma_px` = s₀ ×
/// the RMS of the points' σ (`default_sigma_px` for a point without one),
/// the attitude's σ (and the camera height's, if freed) from the
/// calibration, `sigma_water` and an unfreed `sigma_camera_h` from the
/// input's table (`kept`). What `shorefix calibrate` and the Python
/// package write.
#[must_use]
pub fn calibrated_sigmas(
    cal: &shorefix_core::calibrate::Calibration,
    pts: &Points,
    default_sigma_px: f64,
    kept: shorefix_core::Sigmas,
) -> shorefix_core::Sigmas {
    let (sum, n) = pts
        .control
        .iter()
        .map(|p| p.sigma_px)
        .chain(pts.horizon.iter().map(|p| p.sigma_px))
        .map(|s| s.unwrap_or(default_sigma_px))
        .fold((0.0, 0usize), |(sum, n), s| (sum + s * s, n + 1));
    shorefix_core::Sigmas {
        px: cal.sigma0 * (sum / n as f64).sqrt(),
        yaw_deg: cal.sigma.yaw_deg,
        pitch_deg: cal.sigma.pitch_deg,
        roll_deg: cal.sigma.roll_deg,
        camera_h_m: cal.sigma.camera_h_m.unwrap_or(kept.camera_h_m),
        water_m: kept.water_m,
    }
}
