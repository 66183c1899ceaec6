//! # shorefix-geoid
//!
//! Documentation: `docs/camera-file.md` (`[datum] geoid_grid`), `docs/accuracy.md`.
//!
//! The geoid undulation N at a site (metres, the geoid's height above the
//! ellipsoid; `shorefix_core::datum`) from a PROJ vertical grid, interpolated
//! the way PROJ's `vgridshift` does: bilinear between the four surrounding
//! grid nodes, longitudes wrapped for a global grid.
//!
//! Formats:
//! - NOAA/PROJ **GTX** (`egm96_15.gtx` from Debian's `proj-data`): a 40-byte
//!   big-endian header — lower-left node latitude, longitude, latitude step,
//!   longitude step (degrees, f64), rows, columns (i32) — then rows × columns
//!   f32 big-endian values, the southern row first. Nodes are grid points. The
//!   value −88.8888 marks no data.
//! - **GeoTIFF** grids as PROJ reads them: one band of 32-bit floats, north up,
//!   geographic degrees, `ModelTiepointTag` + `ModelPixelScaleTag`, the
//!   raster type from the GeoKey directory (`PixelIsArea`, GDAL's default:
//!   nodes at pixel centres, or `PixelIsPoint`), `GDAL_NODATA` honoured.
//!   Scale/offset metadata and multi-band grids are not supported (an error).
//!
//! Verified against PROJ itself (`cct` / pyproj with `+proj=vgridshift
//! +multiplier=1`) at sites worldwide (`tests/data/geoid_egm96.csv`) and on a
//! GeoTIFF cut of the same grid (`tests/data/geoid_egm96_baltic.csv`), to 1 mm.

use std::fmt;
use std::path::{Path, PathBuf};

/// A grid that could not be read or used: one line naming the file.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoidError(pub String);

impl fmt::Display for GeoidError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for GeoidError {}

/// Reads a whole grid file, at most [`shorefix_io::GEOID_GRID_CAP`] bytes
/// (a larger file is refused before it is read).
fn read_grid(path: &Path) -> Result<Vec<u8>, GeoidError> {
    shorefix_io::read_capped(path, shorefix_io::GEOID_GRID_CAP, "geoid grid")
        .map_err(|e| GeoidError(e.0))
}

/// GTX's no-data marker.
const NODATA: f32 = -88.8888;
/// Tolerance of "this grid spans the whole globe in longitude", degrees.
const GLOBAL_TOL_DEG: f64 = 1e-6;

/// A vertical-offset grid in memory.
#[derive(Debug, Clone)]
pub struct Grid {
    path: PathBuf,
    lat0: f64,
    lon0: f64,
    dlat: f64,
    dlon: f64,
    rows: usize,
    cols: usize,
    /// Row-major, southern row first.
    values: Vec<f32>,
    global: bool,
    nodata: f32,
}

impl Grid {
    /// Reads a GTX (`.gtx`) or GeoTIFF (`.tif`, `.tiff`) grid. Errors name the
    /// file and what is wrong.
    pub fn open(path: &Path) -> Result<Self, GeoidError> {
        let bad = |what: &str| GeoidError(format!("{}: {what}", path.display()));
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("gtx") => Self::open_gtx(path),
            Some("tif" | "tiff") => Self::open_geotiff(path),
            _ => Err(bad("geoid grids are GTX (.gtx) or GeoTIFF (.tif)")),
        }
    }

    fn open_gtx(path: &Path) -> Result<Self, GeoidError> {
        let bad = |what: &str| GeoidError(format!("{}: {what}", path.display()));
        let bytes = read_grid(path)?;
        let f64_at = |i: usize| -> Result<f64, GeoidError> {
            let b = bytes.get(i..i + 8).ok_or_else(|| bad("truncated header"))?;
            let mut a = [0u8; 8];
            a.copy_from_slice(b);
            Ok(f64::from_be_bytes(a))
        };
        let i32_at = |i: usize| -> Result<i32, GeoidError> {
            let b = bytes.get(i..i + 4).ok_or_else(|| bad("truncated header"))?;
            let mut a = [0u8; 4];
            a.copy_from_slice(b);
            Ok(i32::from_be_bytes(a))
        };
        let (mut lat0, mut lon0, dlat, dlon) = (f64_at(0)?, f64_at(8)?, f64_at(16)?, f64_at(24)?);
        let (rows, cols) = (i32_at(32)?, i32_at(36)?);
        if !(dlat > 0.0
            && dlon > 0.0
            && lat0.is_finite()
            && lon0.is_finite()
            && rows >= 2
            && cols >= 2)
        {
            return Err(bad("invalid GTX header"));
        }
        let (rows, cols) = (rows as usize, cols as usize);
        let expected = rows
            .checked_mul(cols)
            .and_then(|n| n.checked_mul(4))
            .and_then(|n| n.checked_add(40));
        let Some(expected) = expected else {
            return Err(bad(&format!(
                "invalid GTX header: {rows} x {cols} nodes is more than a file holds"
            )));
        };
        if bytes.len() != expected {
            return Err(bad(&format!(
                "size {} bytes, header says {expected}",
                bytes.len()
            )));
        }
        let values: Vec<f32> = bytes
            .get(40..)
            .unwrap_or_default()
            .chunks_exact(4)
            .map(|c| f32::from_be_bytes([c[0], c[1], c[2], c[3]]))
            .collect();
        if lon0 >= 180.0 {
            lon0 -= 360.0;
        }
        if lat0 < -90.0 - GLOBAL_TOL_DEG {
            lat0 = -90.0;
        }
        Ok(Self::from_parts(
            path, lat0, lon0, dlat, dlon, rows, cols, values, NODATA,
        ))
    }

    #[allow(clippy::too_many_arguments)]
    fn from_parts(
        path: &Path,
        lat0: f64,
        lon0: f64,
        dlat: f64,
        dlon: f64,
        rows: usize,
        cols: usize,
        values: Vec<f32>,
        nodata: f32,
    ) -> Self {
        let global = cols as f64 * dlon > 360.0 - GLOBAL_TOL_DEG;
        Self {
            path: path.to_path_buf(),
            lat0,
            lon0,
            dlat,
            dlon,
            rows,
            cols,
            values,
            global,
            nodata,
        }
    }

    fn open_geotiff(path: &Path) -> Result<Self, GeoidError> {
        use tiff::decoder::{Decoder, DecodingResult};
        use tiff::tags::Tag;
        let bad = |what: String| GeoidError(format!("{}: {what}", path.display()));
        let bytes = read_grid(path)?;
        let mut dec = Decoder::new(std::io::Cursor::new(bytes))
            .map_err(|e| bad(format!("not a TIFF: {e}")))?;
        let (cols, rows) = dec.dimensions().map_err(|e| bad(e.to_string()))?;
        let (cols, rows) = (cols as usize, rows as usize);
        let f64s = |dec: &mut Decoder<_>, tag: u16, name: &str| -> Result<Vec<f64>, GeoidError> {
            dec.get_tag_f64_vec(Tag::Unknown(tag))
                .map_err(|_| bad(format!("missing GeoTIFF {name}")))
        };
        let scale = f64s(&mut dec, 33550, "ModelPixelScaleTag")?;
        let tie = f64s(&mut dec, 33922, "ModelTiepointTag")?;
        let (&[sx, sy, ..], &[ti, tj, _, tx, ty, ..]) = (scale.as_slice(), tie.as_slice()) else {
            return Err(bad("malformed ModelPixelScaleTag/ModelTiepointTag".into()));
        };
        // GeoKey directory: [version, rev, minor, count, (key, loc, n, value)…];
        // GTRasterTypeGeoKey 1025: 1 = PixelIsArea (default), 2 = PixelIsPoint.
        let keys = dec.get_tag_u32_vec(Tag::Unknown(34735)).unwrap_or_default();
        let is_point = keys
            .chunks_exact(4)
            .skip(1)
            .any(|k| k[0] == 1025 && k[1] == 0 && k[3] == 2);
        let half = if is_point { 0.0 } else { 0.5 };
        let nodata = dec
            .get_tag_ascii_string(Tag::Unknown(42113))
            .ok()
            .and_then(|s| s.trim_matches(char::from(0)).trim().parse::<f32>().ok())
            .unwrap_or(f32::NAN);
        if dec.get_tag_u32(Tag::SamplesPerPixel).unwrap_or(1) != 1 {
            return Err(bad("only single-band grids are supported".into()));
        }
        let north_up = match dec.read_image().map_err(|e| bad(e.to_string()))? {
            DecodingResult::F32(v) => v,
            _ => return Err(bad("only 32-bit float grids are supported".into())),
        };
        if !(sx > 0.0 && sy > 0.0 && rows >= 2 && cols >= 2 && north_up.len() == rows * cols) {
            return Err(bad("invalid grid geometry".into()));
        }
        // Southern row first, like GTX.
        let values: Vec<f32> = north_up
            .chunks_exact(cols)
            .rev()
            .flatten()
            .copied()
            .collect();
        let lon0 = tx + (half - ti) * sx;
        let lat0 = ty - ((rows - 1) as f64 + half - tj) * sy;
        Ok(Self::from_parts(
            path, lat0, lon0, sy, sx, rows, cols, values, nodata,
        ))
    }

    /// Finds a grid by file name the way PROJ does: the name as given (absolute
    /// or relative to `base`), then `$PROJ_DATA`, `$PROJ_LIB`, and the usual
    /// install folders.
    pub fn find(name: &str, base: Option<&Path>) -> Result<Self, GeoidError> {
        let p = Path::new(name);
        let mut candidates = Vec::new();
        if p.is_absolute() {
            candidates.push(p.to_path_buf());
        } else {
            if let Some(b) = base {
                candidates.push(b.join(p));
            }
            candidates.push(p.to_path_buf());
            for var in ["PROJ_DATA", "PROJ_LIB"] {
                if let Some(dirs) = std::env::var_os(var) {
                    candidates.extend(std::env::split_paths(&dirs).map(|d| d.join(p)));
                }
            }
            for dir in ["/usr/share/proj", "/usr/local/share/proj"] {
                candidates.push(Path::new(dir).join(p));
            }
        }
        match candidates.iter().find(|c| c.is_file()) {
            Some(found) => Self::open(found),
            None => Err(GeoidError(format!(
                "{name}: geoid grid not found (looked beside the camera file, in PROJ_DATA and /usr/share/proj; Debian's proj-data ships egm96_15.gtx)"
            ))),
        }
    }

    /// The file this grid was read from.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn node(&self, row: usize, col: usize) -> Option<f64> {
        let v = *self.values.get(row * self.cols + col)?;
        (v != self.nodata && v.is_finite()).then_some(f64::from(v))
    }

    /// N (metres) at geodetic latitude/longitude (degrees), bilinear between the
    /// four nodes around it, as PROJ's `vgridshift`. Errors outside the grid or
    /// next to a no-data node.
    pub fn undulation(&self, lat_deg: f64, lon_deg: f64) -> Result<f64, GeoidError> {
        let outside = || {
            GeoidError(format!(
                "{}: ({lat_deg}, {lon_deg}) is outside the grid or on no-data nodes",
                self.path.display()
            ))
        };
        if !(lat_deg.is_finite() && lon_deg.is_finite()) {
            return Err(outside());
        }
        let y = (lat_deg - self.lat0) / self.dlat;
        let mut lon = lon_deg - self.lon0;
        if self.global {
            lon = lon.rem_euclid(360.0);
        }
        let x = lon / self.dlon;
        let last_row = (self.rows - 1) as f64;
        let last_col = if self.global {
            self.cols as f64
        } else {
            (self.cols - 1) as f64
        };
        if !(y >= -1e-9 && y <= last_row + 1e-9 && x >= -1e-9 && x <= last_col + 1e-9) {
            return Err(outside());
        }
        let y = y.clamp(0.0, last_row);
        let x = x.clamp(0.0, last_col);
        // The cell's lower-left node; at the last row/column use the cell below/left.
        let j = (y.floor() as usize).min(self.rows - 2);
        let i = (x.floor() as usize).min(if self.global {
            self.cols - 1
        } else {
            self.cols - 2
        });
        let (fy, fx) = (y - j as f64, x - i as f64);
        let i1 = if self.global {
            (i + 1) % self.cols
        } else {
            i + 1
        };
        let v00 = self.node(j, i).ok_or_else(outside)?;
        let v10 = self.node(j, i1).ok_or_else(outside)?;
        let v01 = self.node(j + 1, i).ok_or_else(outside)?;
        let v11 = self.node(j + 1, i1).ok_or_else(outside)?;
        Ok((1.0 - fx) * (1.0 - fy) * v00
            + fx * (1.0 - fy) * v10
            + (1.0 - fx) * fy * v01
            + fx * fy * v11)
    }
}
