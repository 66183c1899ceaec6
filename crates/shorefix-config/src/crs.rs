//! The camera file's CRS keys: `crs` and `vertical` at the top level and in
//! `[pose]` (where they override the top-level ones). Points given as
//! (x, y, z) in a CRS PROJ knows, and CIRN azimuth/tilt/swing attitudes
//! against its grid north, are converted once, when the file is read,
//! through `shorefix-geo` (`docs/crs.md`). Reading them needs this crate's
//! `crs` feature (it links the system PROJ); without it the keys are an
//! error saying so.

use shorefix_core::{Ellipsoid, Geodetic};

use crate::{err, FileError};

/// The CRS keys as written: `crs`, `vertical` at the top level and in
/// `[pose]`.
pub(crate) struct Keys<'a> {
    pub(crate) crs: Option<&'a str>,
    pub(crate) vertical: Option<&'a str>,
    pub(crate) pose_crs: Option<&'a str>,
    pub(crate) pose_vertical: Option<&'a str>,
}

/// One CRS to make: its definition, the vertical CRS of z, and the keys
/// they came from (for errors).
#[cfg_attr(not(feature = "crs"), allow(dead_code))]
struct Choice<'a> {
    definition: &'a str,
    crs_key: &'static str,
    vertical: Option<(&'a str, &'static str)>,
}

#[cfg_attr(not(feature = "crs"), allow(dead_code))]
impl<'a> Keys<'a> {
    /// The file's own CRS (top-level `crs`, `vertical`), if any.
    fn file(&self) -> Result<Option<Choice<'a>>, FileError> {
        match (self.crs, self.vertical) {
            (None, Some(_)) => Err(err(
                "vertical",
                "the vertical datum of z for a horizontal-only crs: give crs too",
            )),
            (c, v) => Ok(c.map(|definition| Choice {
                definition,
                crs_key: "crs",
                vertical: v.map(|v| (v, "vertical")),
            })),
        }
    }

    /// The CRS of the pose's points and of its azimuth's grid north:
    /// `pose.crs` (with `pose.vertical`) when given; else the top-level
    /// `crs`, with `pose.vertical` or else the top-level `vertical`.
    fn pose(&self) -> Result<Option<Choice<'a>>, FileError> {
        match (self.pose_crs, self.pose_vertical) {
            (Some(definition), v) => Ok(Some(Choice {
                definition,
                crs_key: "pose.crs",
                vertical: v.map(|v| (v, "pose.vertical")),
            })),
            (None, Some(v)) => {
                let definition = self.crs.ok_or_else(|| {
                    err(
                        "pose.vertical",
                        "the vertical datum of z for a horizontal-only crs: give crs or pose.crs too",
                    )
                })?;
                Ok(Some(Choice {
                    definition,
                    crs_key: "crs",
                    vertical: Some((v, "pose.vertical")),
                }))
            }
            (None, None) => self.file(),
        }
    }
}

#[cfg_attr(feature = "crs", allow(dead_code))]
impl Keys<'_> {
    /// The first key given, if any.
    fn first(&self) -> Option<&'static str> {
        [
            (self.crs, "crs"),
            (self.vertical, "vertical"),
            (self.pose_crs, "pose.crs"),
            (self.pose_vertical, "pose.vertical"),
        ]
        .into_iter()
        .find_map(|(v, k)| v.map(|_| k))
    }
}

/// The CRS of the pose's points, made from the keys and checked against the
/// file's ellipsoid.
pub(crate) struct Site {
    #[cfg(feature = "crs")]
    crs: shorefix_geo::Crs,
}

#[cfg(feature = "crs")]
impl Site {
    /// The pose's CRS (see [`Keys`]), None when the file names none. The
    /// top-level CRS is made and checked even when `[pose]` overrides it.
    /// Each must be on `ellipsoid` (the file's `[ellipsoid]`, WGS 84 by
    /// default).
    pub(crate) fn new(keys: &Keys<'_>, ellipsoid: &Ellipsoid) -> Result<Option<Site>, FileError> {
        let pose = keys.pose()?;
        let file = keys.file()?;
        if let (Some(f), Some(p)) = (&file, &pose) {
            if f.crs_key != p.crs_key || f.vertical != p.vertical {
                make(f, ellipsoid)?;
            }
        }
        pose.map(|c| make(&c, ellipsoid).map(|crs| Site { crs }))
            .transpose()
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

    /// The geodetic point to (x, y, z) in the CRS.
    pub(crate) fn grid(&self, g: Geodetic, field: &str) -> Result<[f64; 3], FileError> {
        let p = self
            .crs
            .from_geodetic(shorefix_geo::Geodetic {
                lat_deg: g.lat_deg,
                lon_deg: g.lon_deg,
                h_m: g.h_m,
            })
            .map_err(|e| err(field, e))?;
        Ok([p.x, p.y, p.z])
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

    /// The inverse of [`Site::yaw_pitch_roll`]: yaw, pitch, roll (degrees)
    /// of a camera at `camera` to CIRN azimuth = yaw − γ, tilt = pitch + 90°,
    /// swing = −roll (degrees), γ the meridian convergence at the camera.
    pub(crate) fn cirn(
        &self,
        camera: Geodetic,
        yaw_deg: f64,
        pitch_deg: f64,
        roll_deg: f64,
    ) -> Result<[f64; 3], FileError> {
        let gamma = self
            .crs
            .convergence_deg(camera.lat_deg, camera.lon_deg)
            .map_err(|e| err("pose.camera", e))?;
        let c = shorefix_geo::yaw_pitch_roll_to_cirn(
            shorefix_geo::YawPitchRoll {
                yaw_deg,
                pitch_deg,
                roll_deg,
            },
            gamma,
        )
        .map_err(|e| match e {
            shorefix_geo::GeoError::Angle { name, reason } => err(&format!("pose.{name}"), reason),
            other => err("pose.yaw", other),
        })?;
        Ok([c.azimuth_deg, c.tilt_deg, c.swing_deg])
    }
}

/// The CRS of a choice, its errors named by the key at fault: the vertical
/// key for what concerns a vertical CRS given apart (not a vertical CRS, on
/// a compound or 3-D CRS, its geoid grid missing), else the CRS key.
#[cfg(feature = "crs")]
fn make(c: &Choice<'_>, ellipsoid: &Ellipsoid) -> Result<shorefix_geo::Crs, FileError> {
    use shorefix_geo::GeoError;
    let key_of = |e: &GeoError| match (e, c.vertical) {
        (GeoError::MissingGrid { .. } | GeoError::NoGeoidModel { .. }, Some((_, key))) => key,
        (GeoError::Crs { reason, .. }, Some((_, key)))
            if reason.contains("vertical CRS") || reason.contains("vertical part") =>
        {
            key
        }
        _ => c.crs_key,
    };
    let crs = shorefix_geo::Crs::with_vertical(c.definition, c.vertical.map(|(v, _)| v))
        .map_err(|e| err(key_of(&e), e))?;
    crs.check_ellipsoid(ellipsoid.a(), ellipsoid.inv_f())
        .map_err(|e| err(c.crs_key, format!("{e}: set [ellipsoid] to match")))?;
    Ok(crs)
}

#[cfg(not(feature = "crs"))]
impl Site {
    /// Without the `crs` feature: None when no CRS key is given, else an
    /// error naming the first one and the feature.
    pub(crate) fn new(keys: &Keys<'_>, _: &Ellipsoid) -> Result<Option<Site>, FileError> {
        match keys.first() {
            None => Ok(None),
            Some(key) => Err(err(
                key,
                "this build of shorefix does not read CRSs (shorefix-config's `crs` feature, \
                 which links PROJ); give lat, lon and h instead",
            )),
        }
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
    pub(crate) fn grid(&self, _: Geodetic, field: &str) -> Result<[f64; 3], FileError> {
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

    /// Never called: there is no `Site` without the feature.
    pub(crate) fn cirn(&self, _: Geodetic, _: f64, _: f64, _: f64) -> Result<[f64; 3], FileError> {
        Err(err("pose.azimuth", "no CRS support in this build"))
    }
}
