//! Camera attitude: explicit yaw/pitch/roll, or the paper's two reference
//! points (SPEC §1 "attitude"; paper eqs. 15–17 with the SPEC's errata).
//!
//! The result is the camera → ECEF rotation: its columns are the OpenCV camera
//! axes x (right), y (down), z (forward) as ECEF unit vectors, so
//! r_ecef = R · r_cam. The paper's (e1, e2, e3) are (−x, −y, z).

use glam::{DMat3, DVec3};

use crate::ellipsoid::{Ellipsoid, Geodetic};
use crate::error::{ConfigError, ConfigErrorKind};
use crate::frame::{enu_rotation, Normal};
use crate::math::{rad, sin_cos};

/// |z × k| below which a two-point pose has no roll reference (SPEC §2).
pub const STRAIGHT_DOWN_TOL: f64 = 1e-8;

/// How the camera is pointed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Attitude {
    /// Angles in the camera's own geodetic ENU, degrees.
    Explicit {
        /// Azimuth of the optical axis, clockwise from true north.
        yaw_deg: f64,
        /// Elevation of the optical axis above the local horizontal (negative: down).
        pitch_deg: f64,
        /// Rotation about the optical axis; positive turns the camera x axis down.
        roll_deg: f64,
    },
    /// The paper's method: the optical axis through the target P_H on the water.
    TwoPoint {
        /// P_H, the point the optical axis is aimed at.
        target: Geodetic,
        /// Extra roll about the optical axis, degrees, as for `Explicit`.
        roll_deg: f64,
    },
}

/// Camera position (its projection centre P_C) and attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// P_C, the projection centre.
    pub camera: Geodetic,
    /// How it is pointed.
    pub attitude: Attitude,
}

/// Rotate the (x, y) pair about z by roll ρ: x′ = cos ρ x + sin ρ y,
/// y′ = −sin ρ x + cos ρ y (SPEC §1; positive ρ turns x toward y, i.e. down).
fn roll(x: DVec3, y: DVec3, z: DVec3, roll_deg: f64) -> DMat3 {
    let (s, c) = sin_cos(rad(roll_deg));
    DMat3::from_cols(c * x + s * y, -s * x + c * y, z)
}

/// Explicit attitude in ENU components (SPEC §1): f = (sin y cos p, cos y cos p, sin p),
/// r₀ = (cos y, −sin y, 0), d₀ = f × r₀, then roll.
pub fn explicit_enu(yaw_deg: f64, pitch_deg: f64, roll_deg: f64) -> DMat3 {
    let (sy, cy) = sin_cos(rad(yaw_deg));
    let (sp, cp) = sin_cos(rad(pitch_deg));
    let f = DVec3::new(sy * cp, cy * cp, sp);
    let r0 = DVec3::new(cy, -sy, 0.0);
    let d0 = f.cross(r0);
    roll(r0, d0, f, roll_deg)
}

impl Pose {
    /// Checks the pose's numbers (finite, |lat| ≤ 90) and the two-point
    /// conditions (target below and apart from the camera).
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_geodetic(
            self.camera,
            "pose.camera.lat",
            "pose.camera.lon",
            "pose.camera.h",
        )?;
        match self.attitude {
            Attitude::Explicit {
                yaw_deg,
                pitch_deg,
                roll_deg,
            } => {
                finite("pose.yaw", yaw_deg)?;
                finite("pose.pitch", pitch_deg)?;
                finite("pose.roll", roll_deg)?;
                if !(-90.0..=90.0).contains(&pitch_deg) {
                    return Err(ConfigError::new(
                        "pose.pitch",
                        ConfigErrorKind::OutOfRange("in [-90, 90]"),
                    ));
                }
            }
            Attitude::TwoPoint { target, roll_deg } => {
                check_geodetic(
                    target,
                    "pose.target.lat",
                    "pose.target.lon",
                    "pose.target.h",
                )?;
                finite("pose.roll", roll_deg)?;
                if target == self.camera {
                    return Err(ConfigError::new(
                        "pose.target",
                        ConfigErrorKind::TargetAtCamera,
                    ));
                }
                if target.h_m >= self.camera.h_m {
                    return Err(ConfigError::new(
                        "pose.target.h",
                        ConfigErrorKind::TargetNotBelowCamera,
                    ));
                }
            }
        }
        Ok(())
    }

    /// The camera → ECEF rotation (columns x, y, z of the camera in ECEF).
    ///
    /// Two-point (paper eqs. 15–17, SPEC §1): z = unit(P_H − P_C),
    /// x = unit(z × k), y = z × x with k the up normal at P_H (`normal`
    /// chooses geodetic or the paper's geocentric), then the optional roll.
    /// The paper's e1 = unit(k × n) = −x and e2 = e3 × e1 = −y. Its eq. 18 also
    /// subtracts P_C from the direction: an erratum, directions are only rotated.
    pub fn rotation(&self, ellipsoid: &Ellipsoid, normal: Normal) -> Result<DMat3, ConfigError> {
        self.validate()?;
        match self.attitude {
            Attitude::Explicit {
                yaw_deg,
                pitch_deg,
                roll_deg,
            } => {
                let enu = enu_rotation(rad(self.camera.lat_deg), rad(self.camera.lon_deg));
                Ok(enu * explicit_enu(yaw_deg, pitch_deg, roll_deg))
            }
            Attitude::TwoPoint { target, roll_deg } => {
                let pc = ellipsoid.to_ecef(self.camera);
                let ph = ellipsoid.to_ecef(target);
                let n = ph - pc;
                let len = n.length();
                if !(len > 1e-9) {
                    return Err(ConfigError::new(
                        "pose.target",
                        ConfigErrorKind::TargetAtCamera,
                    ));
                }
                let z = n / len;
                let k = up_at(ellipsoid, target, normal);
                let zk = z.cross(k);
                let zk_len = zk.length();
                if zk_len < STRAIGHT_DOWN_TOL {
                    return Err(ConfigError::new(
                        "pose.target",
                        ConfigErrorKind::LooksStraightDown,
                    ));
                }
                let x = zk / zk_len;
                let y = z.cross(x);
                Ok(roll(x, y, z, roll_deg))
            }
        }
    }
}

/// The up normal at a geodetic point: the ellipsoid normal, or the paper's
/// radial normal from ψ of the point's ECEF position (eqs. 5, 7).
pub fn up_at(ellipsoid: &Ellipsoid, at: Geodetic, normal: Normal) -> DVec3 {
    let theta = match normal {
        Normal::Geodetic => rad(at.lat_deg),
        Normal::Geocentric => Ellipsoid::geocentric_latitude(ellipsoid.to_ecef(at)),
    };
    enu_rotation(theta, rad(at.lon_deg)).z_axis
}

fn finite(field: &'static str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::new(field, ConfigErrorKind::NotFinite))
    }
}

/// Finite numbers and |lat| ≤ 90, naming the field.
pub(crate) fn check_geodetic(
    g: Geodetic,
    lat: &'static str,
    lon: &'static str,
    h: &'static str,
) -> Result<(), ConfigError> {
    finite(lat, g.lat_deg)?;
    finite(lon, g.lon_deg)?;
    finite(h, g.h_m)?;
    if !(-90.0..=90.0).contains(&g.lat_deg) {
        return Err(ConfigError::new(
            lat,
            ConfigErrorKind::OutOfRange("in [-90, 90]"),
        ));
    }
    Ok(())
}
