//! The camera file's `[crs]` table: points given as (x, y, z) in a CRS PROJ
//! knows, and CIRN azimuth/tilt/swing attitudes against its grid north,
//! converted once, when the file is read, through `shorefix-geo`
//! (`docs/crs.md`). Reading them needs this crate's `crs` feature (it links
//! the system PROJ); without it a `[crs]` table is an error saying so.

use serde::Deserialize;
use shorefix_core::{Ellipsoid, Geodetic};

use crate::{err, FileError};

/// `[crs]` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
// Read only with the `crs` feature; the keys are known either way.
#[cfg_attr(not(feature = "crs"), allow(dead_code))]
pub(crate) struct CrsT {
    definition: String,
    vertical: Option<String>,
}

/// The site's CRS, made from `[crs]` and checked against the file's
/// ellipsoid.
pub(crate) struct Site {
    #[cfg(feature = "crs")]
    crs: shorefix_geo::Crs,
}

#[cfg(feature = "crs")]
impl Site {
    /// The CRS of `[crs]`; its geographic base must be on `ellipsoid` (the
    /// file's `[ellipsoid]`, WGS 84 by default).
    pub(crate) fn new(t: &CrsT, ellipsoid: &Ellipsoid) -> Result<Site, FileError> {
        let crs = shorefix_geo::Crs::with_vertical(&t.definition, t.vertical.as_deref())
            .map_err(|e| err("crs.definition", e))?;
        crs.check_ellipsoid(ellipsoid.a(), ellipsoid.inv_f())
            .map_err(|e| err("crs.definition", format!("{e}: set [ellipsoid] to match")))?;
        Ok(Site { crs })
    }

    /// (x, y, z) in the CRS to the geodetic point (z through the CRS's
    /// vertical part, ellipsoidal without one).
    pub(crate) fn geodetic(
        &self,
        x: f64,
        y: f64,
        z: f64,
        field: &str,
    ) -> Result<Geodetic, FileError> {
        let g = self
            .crs
            .to_geodetic(shorefix_geo::CrsPoint { x, y, z })
            .map_err(|e| err(field, e))?;
        Ok(Geodetic::new(g.lat_deg, g.lon_deg, g.h_m))
    }

    /// CIRN azimuth/tilt/swing (degrees) of a camera at `camera` to yaw,
    /// pitch, roll (degrees), with the meridian convergence at the camera.
    pub(crate) fn yaw_pitch_roll(
        &self,
        camera: Geodetic,
        azimuth_deg: f64,
        tilt_deg: f64,
        swing_deg: f64,
    ) -> Result<[f64; 3], FileError> {
        let gamma = self
            .crs
            .convergence_deg(camera.lat_deg, camera.lon_deg)
            .map_err(|e| err("pose.camera", e))?;
        let a = shorefix_geo::cirn_to_yaw_pitch_roll(
            shorefix_geo::Cirn {
                azimuth_deg,
                tilt_deg,
                swing_deg,
            },
            gamma,
        )
        .map_err(|e| match e {
            shorefix_geo::GeoError::Angle { name, reason } => err(&format!("pose.{name}"), reason),
            other => err("pose.azimuth", other),
        })?;
        Ok([a.yaw_deg, a.pitch_deg, a.roll_deg])
    }
}

#[cfg(not(feature = "crs"))]
impl Site {
    /// Without the `crs` feature: an error naming it.
    pub(crate) fn new(_: &CrsT, _: &Ellipsoid) -> Result<Site, FileError> {
        Err(err(
            "crs",
            "this build of shorefix does not read [crs] (shorefix-config's `crs` feature, \
             which links PROJ); give lat, lon and h instead",
        ))
    }

    /// Never called: there is no `Site` without the feature.
    pub(crate) fn geodetic(
        &self,
        _: f64,
        _: f64,
        _: f64,
        field: &str,
    ) -> Result<Geodetic, FileError> {
        Err(err(field, "no CRS support in this build"))
    }

    /// Never called: there is no `Site` without the feature.
    pub(crate) fn yaw_pitch_roll(
        &self,
        _: Geodetic,
        _: f64,
        _: f64,
        _: f64,
    ) -> Result<[f64; 3], FileError> {
        Err(err("pose.azimuth", "no CRS support in this build"))
    }
}
