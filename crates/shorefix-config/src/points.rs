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
//! CRS: `u,v,x,y,z` or `u,v,x,y,z,sigma_px`) may come first. The header may
//! also give the heights as the camera file's `[datum]` does ([`Heights`]):
//! `u,v,lat,lon,orthometric[,sigma_px]` (H above the geoid, h = H + N) or
//! `u,v,lat,lon,level,datum[,sigma_px]` (a level L above the datum named in
//! each row — `geoid`, `ellipsoid` or a name of `[datum] vertical` —,
//! h = L + Z_D + N). A point without σ gets 1 px; the parameters' σ are scaled by the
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

/// The camera file's vertical references for heights above a datum: N
/// (metres, the geoid above the ellipsoid at the camera) and each named
/// datum's zero above the geoid (`[datum] vertical`, metres).
#[derive(Debug, Clone, Default)]
pub struct Heights {
    /// N, when the camera file's `[datum]` gives one.
    pub n_m: Option<f64>,
    /// Z_D of each named datum.
    pub vertical: std::collections::BTreeMap<String, f64>,
}

impl Heights {
    /// The ellipsoidal height of `value` metres above `datum`: `ellipsoid`
    /// (h itself), `geoid` (h = H + N) or a named datum (h = L + Z_D + N).
    pub fn ellipsoidal(&self, value: f64, datum: &str) -> Result<f64, String> {
        let offset = match datum {
            "ellipsoid" => return Ok(value),
            "geoid" => 0.0,
            name => *self.vertical.get(name).ok_or_else(|| {
                let mut known = vec!["ellipsoid", "geoid"];
                known.extend(self.vertical.keys().map(String::as_str));
                format!("unknown datum {name:?} (known: {})", known.join(", "))
            })?,
        };
        let n = self.n_m.ok_or_else(|| {
            "needs the geoid undulation: set datum.geoid_undulation or datum.geoid_grid in the camera file"
                .to_owned()
        })?;
        Ok(value + offset + n)
    }
}

/// The control rows' form, as the header says.
#[derive(Clone, Copy, PartialEq)]
enum Form {
    Ellipsoidal,
    Orthometric,
    Level,
    Grid,
}

/// The header's form: its columns before `sigma_px`.
fn header_form(fields: &[&str]) -> Option<(Form, bool)> {
    let lower: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
    let mut names: Vec<&str> = lower.iter().map(String::as_str).collect();
    let sigma = names.last() == Some(&"sigma_px");
    if sigma {
        names.pop();
    }
    let form = match names[..] {
        ["u", "v", "lat", "lon", "h"] => Form::Ellipsoidal,
        ["u", "v", "lat", "lon", "orthometric"] => Form::Orthometric,
        ["u", "v", "lat", "lon", "level", "datum"] => Form::Level,
        ["u", "v", "x", "y", "z"] => Form::Grid,
        _ => return None,
    };
    Some((form, sigma))
}

/// Parses points-file text (see the module docs); errors name the row and
/// the column.
pub fn parse_points(text: &str) -> Result<Points, FileError> {
    parse_points_in(text, None, None)
}

/// Parses points-file text whose control rows are `u,v,x,y,z[,sigma_px]`
/// when `to_geodetic` is given (see the module docs): each (x, y, z)
/// becomes its geodetic point through it. A header of another form is an
/// error saying which columns are expected. `heights` are the camera
/// file's vertical references, for the `orthometric` and `level,datum`
/// headers.
pub fn parse_points_in(
    text: &str,
    mut to_geodetic: Option<ToGeodetic<'_>>,
    heights: Option<&Heights>,
) -> Result<Points, FileError> {
    let mut columns: Vec<&str> = if to_geodetic.is_some() {
        CRS_COLUMNS.to_vec()
    } else {
        COLUMNS.to_vec()
    };
    let (c3, c4, c5) = (columns[2], columns[3], columns[4]);
    let mut form = if to_geodetic.is_some() {
        Form::Grid
    } else {
        Form::Ellipsoidal
    };
    let no_heights = Heights::default();
    let heights = heights.unwrap_or(&no_heights);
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
                let given = header_form(&fields);
                let ok = match given {
                    Some((Form::Grid, _)) => to_geodetic.is_some(),
                    Some(_) => to_geodetic.is_none(),
                    None => false,
                };
                if !ok {
                    let other = if to_geodetic.is_some() {
                        " (x, y, z in the CRS of --crs)"
                    } else {
                        ", or h as orthometric or as level,datum (x, y, z columns need --crs)"
                    };
                    return Err(FileError(format!(
                        "row {row}: the header must be u,v,{c3},{c4},{c5} or u,v,{c3},{c4},{c5},sigma_px{other}, got {line:?}"
                    )));
                }
                if let Some((f, _)) = given {
                    form = f;
                    match f {
                        Form::Orthometric => columns[4] = "orthometric",
                        Form::Level => {
                            columns = vec!["u", "v", "lat", "lon", "level", "datum", "sigma_px"]
                        }
                        _ => {}
                    }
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
        let base = if form == Form::Level { 6 } else { 5 };
        if !(fields.len() == base || fields.len() == base + 1) {
            let what = if form == Form::Level {
                "u,v,lat,lon,level,datum".to_owned()
            } else {
                format!("u,v,{},{},{}", columns[2], columns[3], columns[4])
            };
            return Err(FileError(format!(
                "row {row}: expected {what}[,sigma_px] or u,v,horizon[,sigma_px], got {} columns",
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
                let h = match form {
                    Form::Orthometric => heights.ellipsoidal(c, "geoid").map_err(|e| {
                        FileError(format!("row {row}, column 5 (orthometric): {e}"))
                    })?,
                    Form::Level => heights
                        .ellipsoidal(c, fields[5])
                        .map_err(|e| FileError(format!("row {row}, column 6 (datum): {e}")))?,
                    _ => c,
                };
                Geodetic::new(a, b, h)
            }
        };
        pts.control.push(ControlPoint {
            u,
            v,
            point,
            sigma_px: sigma(base)?,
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
