//! Per-pixel uncertainty: first-order propagation of the input σ into a 1σ
//! error ellipse on the sea surface.
//!
//! ## Model
//!
//! The located point's horizontal position x = (east, north) (metres, in
//! [`Camera::frame`]) is a function of seven inputs q:
//!
//! | input | σ ([`Sigmas`]) | perturbation |
//! |---|---|---|
//! | u, v | `px` each, independent | the pixel |
//! | yaw, pitch, roll | `yaw_deg`, `pitch_deg`, `roll_deg` | the explicit angles of the camera's attitude (yaw clockwise from north, pitch up, roll turning x down) ([`explicit_angles`]), rebuilt with [`explicit_enu`] |
//! | camera height | `camera_h_m` | P_C moved along its geodetic up, attitude held |
//! | water level | `water_m` | `ellipsoid`: the surface height; `plane`: P_H moved along its geodetic up, normal held |
//!
//! taken as independent (Σ_q diagonal). With J = ∂x/∂q, the position's
//! covariance is Σ_x = J Σ_q Jᵀ (2 × 2, east/north), and the 1σ along and
//! across the line of sight are σ_along = √(aᵀ Σ_x a), σ_cross = √(cᵀ Σ_x c),
//! with the footprint's axes: a the horizontal unit vector from the camera's
//! nadir toward the point, c = (−a_n, a_e) perpendicular to it.
//!
//! Calibration gives correlated angle σ ([`crate::calibrate::Calibration::covariance`]);
//! taking them as independent here is the usual conservative simplification.
//!
//! ## Why central differences
//!
//! `locate` is smooth in every input wherever the ray reaches the water, and
//! its surface crossing is solved to far below its 0.1 µm height tolerance
//! (Newton, quadratic convergence), so a central difference with the steps of
//! [`STEP_PX`], [`STEP_DEG`], [`STEP_M`] has a truncation error of
//! (step / d)²/6 relative, d the pixel's distance from the horizon in the
//! same units (< 1e-3 for pixels one or more pixels below it), and a rounding
//! error below 1e-4 relative. `tests/uncertainty.rs` checks the result
//! against a Monte Carlo of 10 000 perturbed cameras. An input with σ = 0 is
//! skipped. Cost: one `locate` plus two crossings per input with σ > 0.

use glam::{DMat3, DVec3};

use crate::calibrate::explicit_angles;
use crate::camera::{Camera, Fix};
use crate::error::{ConfigError, ConfigErrorKind, LocateError};
use crate::frame::{enu_rotation, Normal};
use crate::math::{abs, hypot, rad, sqrt};
use crate::pose::{explicit_enu, up_at};
use crate::surface::{Path, Surface};

/// Central-difference step for u and v, pixels.
pub const STEP_PX: f64 = 0.05;
/// Central-difference step for yaw, pitch and roll, degrees (≈ 0.04 px at
/// fx = 2200).
pub const STEP_DEG: f64 = 1e-3;
/// Central-difference step for the camera height and the water level, metres.
pub const STEP_M: f64 = 0.01;

/// The 1σ of the inputs of [`Camera::locate_with_uncertainty`]; the camera
/// file's `[uncertainty]` table.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sigmas {
    /// σ of the pixel, in u and in v independently, pixels.
    pub px: f64,
    /// σ of the yaw, degrees.
    pub yaw_deg: f64,
    /// σ of the pitch, degrees.
    pub pitch_deg: f64,
    /// σ of the roll, degrees.
    pub roll_deg: f64,
    /// σ of the camera's ellipsoidal height, metres.
    pub camera_h_m: f64,
    /// σ of the water level (the surface height), metres.
    pub water_m: f64,
}

impl Sigmas {
    /// Every σ finite and ≥ 0; the error names the camera-file key
    /// (`uncertainty.sigma_px`, …).
    pub fn validate(&self) -> Result<(), ConfigError> {
        for (field, s) in [
            ("uncertainty.sigma_px", self.px),
            ("uncertainty.sigma_yaw", self.yaw_deg),
            ("uncertainty.sigma_pitch", self.pitch_deg),
            ("uncertainty.sigma_roll", self.roll_deg),
            ("uncertainty.sigma_camera_h", self.camera_h_m),
            ("uncertainty.sigma_water", self.water_m),
        ] {
            if !s.is_finite() {
                return Err(ConfigError::new(field, ConfigErrorKind::NotFinite));
            }
            if s < 0.0 {
                return Err(ConfigError::new(field, ConfigErrorKind::OutOfRange(">= 0")));
            }
        }
        Ok(())
    }
}

/// A fix's 1σ error ellipse on the surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uncertainty {
    /// 1σ along the line of sight (the footprint's axis a), metres.
    pub sigma_along_m: f64,
    /// 1σ across the line of sight (axis c), metres.
    pub sigma_cross_m: f64,
    /// The covariance of (east, north) in [`Camera::frame`], m²:
    /// `[[σ_ee, σ_en], [σ_en, σ_nn]]`.
    pub covariance_en: [[f64; 2]; 2],
}

/// A perturbation of the seven inputs (pixels, degrees, metres).
#[derive(Clone, Copy, Default)]
struct Delta {
    u: f64,
    v: f64,
    yaw: f64,
    pitch: f64,
    roll: f64,
    cam_h: f64,
    water: f64,
}

/// One input: its σ, its difference step, and the perturbation of size h.
type Input = (f64, f64, fn(f64) -> Delta);

/// What the perturbed locates share.
struct Base {
    /// Geodetic ENU → ECEF at the camera.
    enu: DMat3,
    yaw: f64,
    pitch: f64,
    roll: f64,
    /// Geodetic up at P_H for the plane model.
    plane_up: DVec3,
}

impl Camera {
    /// [`Camera::locate`] and the fix's 1σ error ellipse for the input σ (see
    /// [`crate::uncertainty`]). The σ are used as given (call
    /// [`Sigmas::validate`] on user input); an all-zero `sigmas` gives zeros.
    pub fn locate_with_uncertainty(
        &self,
        u: f64,
        v: f64,
        sigmas: &Sigmas,
    ) -> Result<(Fix, Uncertainty), LocateError> {
        let fix = self.locate(u, v)?;
        let c = self.config().pose.camera;
        let angles = explicit_angles(self);
        let plane_up = match *self.surface() {
            Surface::Plane { point, .. } => up_at(
                self.ellipsoid(),
                self.ellipsoid().to_geodetic(point),
                Normal::Geodetic,
            ),
            Surface::Ellipsoid { .. } => DVec3::ZERO,
        };
        let base = Base {
            enu: enu_rotation(rad(c.lat_deg), rad(c.lon_deg)),
            yaw: angles.yaw_deg,
            pitch: angles.pitch_deg,
            roll: angles.roll_deg,
            plane_up,
        };
        let inputs: [Input; 7] = [
            (sigmas.px, STEP_PX, |h| Delta {
                u: h,
                ..Delta::default()
            }),
            (sigmas.px, STEP_PX, |h| Delta {
                v: h,
                ..Delta::default()
            }),
            (sigmas.yaw_deg, STEP_DEG, |h| Delta {
                yaw: h,
                ..Delta::default()
            }),
            (sigmas.pitch_deg, STEP_DEG, |h| Delta {
                pitch: h,
                ..Delta::default()
            }),
            (sigmas.roll_deg, STEP_DEG, |h| Delta {
                roll: h,
                ..Delta::default()
            }),
            (sigmas.camera_h_m, STEP_M, |h| Delta {
                cam_h: h,
                ..Delta::default()
            }),
            (sigmas.water_m, STEP_M, |h| Delta {
                water: h,
                ..Delta::default()
            }),
        ];
        let (east, north) = (self.frame().east(), self.frame().north());
        let mut cov = [[0.0; 2]; 2];
        for (sigma, step, delta) in inputs {
            if sigma == 0.0 {
                continue;
            }
            let plus = self.perturbed_point(&base, u, v, delta(step))?;
            let minus = self.perturbed_point(&base, u, v, delta(-step))?;
            let dp = (plus - minus) / (2.0 * step);
            let j = [dp.dot(east), dp.dot(north)];
            let s2 = sigma * sigma;
            for (row, ja) in cov.iter_mut().zip(j) {
                for (e, jb) in row.iter_mut().zip(j) {
                    *e += ja * jb * s2;
                }
            }
        }
        let dist = hypot(fix.east_m, fix.north_m);
        // a: from the nadir toward the point; at the nadir itself, north
        // (as `locate`'s footprint does).
        let (ae, an) = if dist > 0.0 {
            (fix.east_m / dist, fix.north_m / dist)
        } else {
            (0.0, 1.0)
        };
        let quad = |x: f64, y: f64| {
            let [[ee, en], [ne, nn]] = cov;
            x * x * ee + x * y * (en + ne) + y * y * nn
        };
        let unc = Uncertainty {
            sigma_along_m: sqrt(abs(quad(ae, an))),
            sigma_cross_m: sqrt(abs(quad(-an, ae))),
            covariance_en: cov,
        };
        if !(unc.sigma_along_m.is_finite() && unc.sigma_cross_m.is_finite()) {
            return Err(LocateError::NoConvergence);
        }
        Ok((fix, unc))
    }

    /// The ECEF water point of pixel (u, v) with the inputs moved by `d`.
    fn perturbed_point(&self, base: &Base, u: f64, v: f64, d: Delta) -> Result<DVec3, LocateError> {
        let (u, v) = (u + d.u, v + d.v);
        let und = self.undistort(u, v).ok_or(LocateError::NoConvergence)?;
        let rotation = if d.yaw == 0.0 && d.pitch == 0.0 && d.roll == 0.0 {
            self.rotation()
        } else {
            base.enu * explicit_enu(base.yaw + d.yaw, base.pitch + d.pitch, base.roll + d.roll)
        };
        let dir = (rotation * DVec3::new(und.x, und.y, 1.0)).normalize();
        let centre = self.centre() + self.up() * d.cam_h;
        let path = Path::refracted(centre, dir, self.up(), self.kappa());
        let surface = match *self.surface() {
            Surface::Ellipsoid { height_m } => Surface::Ellipsoid {
                height_m: height_m + d.water,
            },
            Surface::Plane { point, normal } => Surface::Plane {
                point: point + base.plane_up * d.water,
                normal,
            },
        };
        Ok(surface.cross(self.ellipsoid(), &path)?.point)
    }
}
