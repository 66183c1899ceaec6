//! CIRN/Argus attitudes (azimuth, tilt, swing against a CRS's grid north)
//! and the project's yaw, pitch, roll (`docs/conventions.md`, "Attitude").
//!
//! CIRN's rotation (`CIRNangles2R`, a Z-X-Z rotation by azimuth a, tilt t,
//! swing s) takes world components (x grid east, y grid north, z up) to
//! CIRN's camera axes: Zc out of the lens, Yc toward the top of the image,
//! Xc toward the image's left. Its rows, in world components, are
//!
//! ```text
//! Xc = (−cos a cos s − sin a cos t sin s,  sin a cos s − cos a cos t sin s,  −sin s sin t)
//! Yc = (−cos a sin s + sin a cos t cos s,  sin a sin s + cos a cos t cos s,   cos s sin t)
//! Zc = ( sin a sin t,                      cos a sin t,                      −cos t)
//! ```
//!
//! OpenCV's axes are x = −Xc (right), y = −Yc (down), z = Zc (forward).
//! The project's axes from yaw y, pitch p, roll ρ in east-north-up are
//! f = (sin y cos p, cos y cos p, sin p), r₀ = (cos y, −sin y, 0),
//! d₀ = f × r₀ = (sin p sin y, sin p cos y, −cos p), x = cos ρ r₀ + sin ρ d₀.
//!
//! - z = f against Zc: the grid azimuth of the optical axis is a and its
//!   elevation p has sin p = −cos t, cos p = sin t, so **p = t − 90°**
//!   (t in [0°, 180°]).
//! - x against −Xc with y = a, p = t − 90° (d₀ = (−cos t sin a, −cos t cos a,
//!   −sin t)): −Xc = (cos a cos s + sin a cos t sin s, −sin a cos s + cos a
//!   cos t sin s, sin s sin t) equals cos ρ r₀ + sin ρ d₀ for cos ρ = cos s,
//!   sin ρ = −sin s, so **ρ = −s**. The same holds at t = 0 (nadir), where
//!   r₀ still comes from y.
//! - Grid north, at the camera, points at the true azimuth γ (the meridian
//!   convergence, [`crate::Crs::convergence_deg`]); a conformal projection
//!   keeps angles, so a grid azimuth a is the true azimuth **y = a + γ**,
//!   and pitch and roll, measured against the vertical, do not change.

use crate::GeoError;

/// A CIRN/Argus attitude, degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cirn {
    /// The optical axis' azimuth, clockwise from the CRS's grid north.
    pub azimuth_deg: f64,
    /// 0 looking straight down (nadir), 90 level, 180 straight up.
    pub tilt_deg: f64,
    /// The turn about the optical axis, positive counter-clockwise as seen
    /// from behind the camera.
    pub swing_deg: f64,
}

/// The project's attitude (`docs/conventions.md`), degrees: yaw clockwise
/// from true north, pitch up from level, roll turning x downward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YawPitchRoll {
    /// Clockwise from true north, in [0, 360).
    pub yaw_deg: f64,
    /// Up from the local horizontal, in [−90, 90].
    pub pitch_deg: f64,
    /// Positive turns the camera's x axis downward.
    pub roll_deg: f64,
}

fn finite(name: &'static str, v: f64) -> Result<(), GeoError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(GeoError::Angle {
            name,
            reason: format!("not a finite number: {v}"),
        })
    }
}

/// An angle in [0, 360) degrees.
fn wrap360(deg: f64) -> f64 {
    let w = deg.rem_euclid(360.0);
    // rem_euclid of a tiny negative number rounds to 360.0 itself.
    if w >= 360.0 {
        0.0
    } else {
        w
    }
}

/// An angle in (−180, 180] degrees.
fn wrap180(deg: f64) -> f64 {
    let w = wrap360(deg);
    if w > 180.0 {
        w - 360.0
    } else {
        w
    }
}

/// CIRN azimuth/tilt/swing to yaw/pitch/roll: yaw = azimuth + γ (wrapped to
/// [0, 360)), pitch = tilt − 90°, roll = −swing (wrapped to (−180, 180]);
/// `convergence_deg` is γ at the camera ([`crate::Crs::convergence_deg`]).
/// The tilt must be in [0, 180]°.
pub fn cirn_to_yaw_pitch_roll(c: Cirn, convergence_deg: f64) -> Result<YawPitchRoll, GeoError> {
    finite("azimuth", c.azimuth_deg)?;
    finite("tilt", c.tilt_deg)?;
    finite("swing", c.swing_deg)?;
    finite("convergence", convergence_deg)?;
    if !(0.0..=180.0).contains(&c.tilt_deg) {
        return Err(GeoError::Angle {
            name: "tilt",
            reason: format!(
                "must be in [0, 180] degrees (0 nadir, 90 level), not {}",
                c.tilt_deg
            ),
        });
    }
    Ok(YawPitchRoll {
        yaw_deg: wrap360(c.azimuth_deg + convergence_deg),
        pitch_deg: c.tilt_deg - 90.0,
        roll_deg: wrap180(-c.swing_deg),
    })
}

/// The inverse of [`cirn_to_yaw_pitch_roll`]: azimuth = yaw − γ (in
/// [0, 360)), tilt = pitch + 90°, swing = −roll (in (−180, 180]). The pitch
/// must be in [−90, 90]°.
pub fn yaw_pitch_roll_to_cirn(a: YawPitchRoll, convergence_deg: f64) -> Result<Cirn, GeoError> {
    finite("yaw", a.yaw_deg)?;
    finite("pitch", a.pitch_deg)?;
    finite("roll", a.roll_deg)?;
    finite("convergence", convergence_deg)?;
    if !(-90.0..=90.0).contains(&a.pitch_deg) {
        return Err(GeoError::Angle {
            name: "pitch",
            reason: format!("must be in [-90, 90] degrees, not {}", a.pitch_deg),
        });
    }
    Ok(Cirn {
        azimuth_deg: wrap360(a.yaw_deg - convergence_deg),
        tilt_deg: a.pitch_deg + 90.0,
        swing_deg: wrap180(-a.roll_deg),
    })
}
