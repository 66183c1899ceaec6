//! Camera attitude: explicit yaw/pitch/roll, or the paper's two reference
//! points (paper eqs. 15–17, read with the errata listed in [`crate::bibliography`]).
//!
//! The result is the camera → ECEF rotation: its columns are the OpenCV camera
//! axes x (right), y (down), z (forward) as ECEF unit vectors, so
//! r_ecef = R · r_cam. The paper's (e1, e2, e3) are (−x, −y, z).

use glam::{DMat3, DVec3};

use crate::ellipsoid::{Ellipsoid, Geodetic};
use crate::error::{ConfigError, ConfigErrorKind};
use crate::frame::{enu_rotation, Normal};
use crate::math::{rad, sin_cos};

/// |z × k| below which a two-point pose has no roll reference (such a pose is an
/// invalid configuration).
pub const STRAIGHT_DOWN_TOL: f64 = 1e-8;

/// Longitudes (`pose.camera.lon`, `pose.target.lon`), yaw and roll are
/// accepted in [−360, 360] degrees: east or west of Greenwich and 0…360
/// alike, and a calibration step across ±180° or 0°/360° stays valid.
pub const ANGLE_MAX_DEG: f64 = 360.0;
/// The lowest ellipsoidal height accepted for the camera, the target and
/// the water (`pose.camera.h`, `pose.target.h`, `surface.height`), metres:
/// −10 km, the bottom of the range over which ECEF → geodetic is checked
/// against GeographicLib (−10 km to 1000 km). Sea level is within ±110 m
/// of the ellipsoid.
pub const HEIGHT_MIN_M: f64 = -10_000.0;
/// The highest ellipsoidal height accepted for them, metres: 100 km, a
/// camera at the edge of space.
pub const HEIGHT_MAX_M: f64 = 100_000.0;
/// The range texts of the errors, matching the constants above.
const ANGLE_RANGE: &str = "in [-360, 360]";
const HEIGHT_RANGE: &str = "in [-10000, 100000] metres";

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
/// y′ = −sin ρ x + cos ρ y (positive ρ turns x toward y, i.e. down).
fn roll(x: DVec3, y: DVec3, z: DVec3, roll_deg: f64) -> DMat3 {
    let (s, c) = sin_cos(rad(roll_deg));
    DMat3::from_cols(c * x + s * y, -s * x + c * y, z)
}

/// Explicit attitude in ENU components (yaw clockwise from north, pitch up):
/// f = (sin y cos p, cos y cos p, sin p),
/// r₀ = (cos y, −sin y, 0), d₀ = f × r₀, then roll.
#[must_use]
pub fn explicit_enu(yaw_deg: f64, pitch_deg: f64, roll_deg: f64) -> DMat3 {
    let (sy, cy) = sin_cos(rad(yaw_deg));
    let (sp, cp) = sin_cos(rad(pitch_deg));
    let f = DVec3::new(sy * cp, cy * cp, sp);
    let r0 = DVec3::new(cy, -sy, 0.0);
    let d0 = f.cross(r0);
    roll(r0, d0, f, roll_deg)
}

impl Pose {
    /// Checks the pose's numbers and the two-point conditions (target below
    /// and apart from the camera). Every number must be finite; latitudes
    /// and pitch in [−90, 90] degrees, longitudes, yaw and roll in
    /// [−[`ANGLE_MAX_DEG`], [`ANGLE_MAX_DEG`]], heights in
    /// [[`HEIGHT_MIN_M`], [`HEIGHT_MAX_M`]] metres; each error names its key
    /// (`pose.camera.lon`, `pose.yaw`, …).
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
                angle("pose.yaw", yaw_deg)?;
                finite("pose.pitch", pitch_deg)?;
                angle("pose.roll", roll_deg)?;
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
                angle("pose.roll", roll_deg)?;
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
    /// Two-point (paper eqs. 15–17): z = unit(P_H − P_C),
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
#[must_use]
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

/// A finite angle in [−[`ANGLE_MAX_DEG`], [`ANGLE_MAX_DEG`]] degrees, naming the field.
fn angle(field: &'static str, v: f64) -> Result<(), ConfigError> {
    finite(field, v)?;
    if !(-ANGLE_MAX_DEG..=ANGLE_MAX_DEG).contains(&v) {
        return Err(ConfigError::new(
            field,
            ConfigErrorKind::OutOfRange(ANGLE_RANGE),
        ));
    }
    Ok(())
}

/// A finite ellipsoidal height in [[`HEIGHT_MIN_M`], [`HEIGHT_MAX_M`]]
/// metres, naming the field.
pub(crate) fn height(field: &'static str, v: f64) -> Result<(), ConfigError> {
    finite(field, v)?;
    if !(HEIGHT_MIN_M..=HEIGHT_MAX_M).contains(&v) {
        return Err(ConfigError::new(
            field,
            ConfigErrorKind::OutOfRange(HEIGHT_RANGE),
        ));
    }
    Ok(())
}

/// Finite numbers, |lat| ≤ 90, |lon| ≤ [`ANGLE_MAX_DEG`] and h in
/// [[`HEIGHT_MIN_M`], [`HEIGHT_MAX_M`]], naming the field.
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
    angle(lon, g.lon_deg)?;
    height(h, g.h_m)
}
