//! `--crs C [--vertical V]` of `locate` and `project`: positions as
//! (x, y, z) in a CRS PROJ knows, through `shorefix-geo` (`docs/crs.md`).
//!
//! A PROJ object may be used by one thread at a time, so the streaming
//! pieces, which run in parallel, each take one from a [`Pool`] for the
//! whole piece and give it back after: at most one is made per rayon
//! thread, and none per point.

use std::sync::Mutex;

use shorefix_core::Camera;
use shorefix_geo::{Crs, CrsPoint, GeoError, Geodetic};

use crate::CliError;

/// The options that put positions in a CRS.
#[derive(clap::Args, Debug, Clone)]
pub struct CrsArgs {
    /// Positions as x, y, z in this CRS (an EPSG code, a compound such as
    /// EPSG:32634+5773, a PROJ string with +type=crs, WKT or PROJJSON) on
    /// the camera file's ellipsoid; z is its height, ellipsoidal for a CRS
    /// without a vertical part unless --vertical names one.
    #[arg(long, value_name = "CRS")]
    pub crs: Option<String>,
    /// The vertical CRS of z for a horizontal-only --crs (EPSG:5773: EGM96
    /// height).
    #[arg(long, value_name = "CRS", requires = "crs")]
    pub vertical: Option<String>,
}

/// The CRS of `--crs`, a PROJ object per thread that uses it.
pub struct Pool {
    definition: String,
    vertical: Option<String>,
    geographic: bool,
    free: Mutex<Vec<Crs>>,
}

impl Pool {
    /// The CRS of the options, None without `--crs`; checked to be on the
    /// camera's ellipsoid. Errors name the option at fault: `--vertical`
    /// for what concerns its vertical CRS (its geoid grid included), else
    /// `--crs`.
    pub fn new(args: &CrsArgs, camera: &Camera) -> Result<Option<Pool>, CliError> {
        let Some(definition) = &args.crs else {
            return Ok(None);
        };
        let crs = open(definition, args.vertical.as_deref())?;
        let ell = camera.ellipsoid();
        crs.check_ellipsoid(ell.a(), ell.inv_f()).map_err(|e| {
            CliError(format!(
                "--crs: {e}: the camera file's [ellipsoid] must be the CRS's"
            ))
        })?;
        Ok(Some(Pool {
            definition: definition.clone(),
            vertical: args.vertical.clone(),
            geographic: crs.is_geographic(),
            free: Mutex::new(vec![crs]),
        }))
    }

    /// Decimals of x and y in a table: 9 for degrees (0.1 mm), 3 for
    /// metres or feet (1 mm).
    #[must_use]
    pub fn xy_decimals(&self) -> usize {
        if self.geographic {
            9
        } else {
            3
        }
    }

    /// A PROJ object for one thread's piece of points: a free one, or a new
    /// one (made as the first was, so an error is unlikely; it is one line).
    pub fn take(&self) -> Result<Crs, String> {
        let free = self.free.lock().ok().and_then(|mut f| f.pop());
        match free {
            Some(crs) => Ok(crs),
            None => Crs::with_vertical(&self.definition, self.vertical.as_deref())
                .map_err(|e| format!("--crs: {e}")),
        }
    }

    /// Gives a PROJ object back for the next piece.
    pub fn give_back(&self, crs: Crs) {
        if let Ok(mut free) = self.free.lock() {
            free.push(crs);
        }
    }
}

/// The CRS of `--crs C [--vertical V]`; the error names the option at
/// fault: `--vertical` for what concerns its vertical CRS (its geoid grid
/// included), else `--crs`.
pub fn open(definition: &str, vertical: Option<&str>) -> Result<Crs, CliError> {
    Crs::with_vertical(definition, vertical).map_err(|e| {
        let option = match (&e, vertical) {
            (GeoError::MissingGrid { .. } | GeoError::NoGeoidModel { .. }, Some(_)) => "--vertical",
            (GeoError::Crs { reason, .. }, Some(_))
                if reason.contains("vertical CRS") || reason.contains("vertical part") =>
            {
                "--vertical"
            }
            _ => "--crs",
        };
        CliError(format!("{option}: {e}"))
    })
}

/// (x, y, z) in `crs` to latitude, longitude (degrees) and ellipsoidal
/// height (metres) on its base, which is the camera file's ellipsoid.
pub fn to_geodetic(crs: &Crs, x: f64, y: f64, z: f64) -> Result<[f64; 3], String> {
    crs.to_geodetic(CrsPoint { x, y, z })
        .map(|g| [g.lat_deg, g.lon_deg, g.h_m])
        .map_err(|e| e.to_string())
}

/// Latitude, longitude (degrees) and ellipsoidal height (metres) to
/// (x, y, z) in `crs`.
pub fn from_geodetic(crs: &Crs, lat_deg: f64, lon_deg: f64, h_m: f64) -> Result<[f64; 3], String> {
    crs.from_geodetic(Geodetic {
        lat_deg,
        lon_deg,
        h_m,
    })
    .map(|p| [p.x, p.y, p.z])
    .map_err(|e| e.to_string())
}
