//! Error values: small `Copy` types with `Display` and `core::error::Error`.

use core::fmt;

/// What is wrong with a configuration value; see [`ConfigError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConfigErrorKind {
    /// The number is NaN or infinite.
    NotFinite,
    /// The number must be strictly positive.
    NotPositive,
    /// The value is outside its documented range (the message says which).
    OutOfRange(&'static str),
    /// The camera's projection centre is at or below the water surface.
    CameraNotAboveSurface,
    /// A two-point pose's target is not below the camera (target.h ≥ camera.h).
    TargetNotBelowCamera,
    /// A two-point pose's target coincides with the camera.
    TargetAtCamera,
    /// A two-point pose looks straight down the up normal (|z × k| < 1e-8):
    /// no roll reference is left.
    LooksStraightDown,
    /// Refraction is modelled on the `ellipsoid` surface only.
    RefractionNeedsEllipsoid,
    /// The refraction coefficient is above 0.95 − f for the ellipsoid's
    /// flattening f (a custom ellipsoid flatter than 1/20): the ray would
    /// bend nearly as much as the sea ([`crate::camera::REFRACTION_MAX`]).
    RefractionAboveFlatteningBound,
    /// An explicit pose (yaw/pitch) without the sea's height: no default is
    /// taken, since 0 m ellipsoidal is the geoid's undulation (tens of metres)
    /// away from the sea (`surface.height`).
    ExplicitPoseNeedsSurfaceHeight,
}

/// An invalid camera configuration, naming the offending field with the
/// camera file's dotted key (`camera.fx`, `pose.target.h`, `surface.refraction`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigError {
    /// Dotted camera-file key of the offending field.
    pub field: &'static str,
    /// What is wrong with it.
    pub kind: ConfigErrorKind,
}

impl ConfigError {
    pub(crate) const fn new(field: &'static str, kind: ConfigErrorKind) -> Self {
        Self { field, kind }
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.field)?;
        match self.kind {
            ConfigErrorKind::NotFinite => f.write_str("must be a finite number"),
            ConfigErrorKind::NotPositive => f.write_str("must be greater than 0"),
            ConfigErrorKind::OutOfRange(range) => write!(f, "must be {range}"),
            ConfigErrorKind::CameraNotAboveSurface => {
                f.write_str("the camera must be above the water surface")
            }
            ConfigErrorKind::TargetNotBelowCamera => {
                f.write_str("the target must be below the camera (target.h < camera.h)")
            }
            ConfigErrorKind::TargetAtCamera => f.write_str("the target coincides with the camera"),
            ConfigErrorKind::LooksStraightDown => f.write_str(
                "the optical axis is along the up normal (|z x k| < 1e-8): no roll reference; use an explicit pose",
            ),
            ConfigErrorKind::RefractionNeedsEllipsoid => {
                f.write_str("refraction is modelled on the \"ellipsoid\" surface only; set it to 0 for \"plane\"")
            }
            ConfigErrorKind::RefractionAboveFlatteningBound => {
                f.write_str("must be at most 0.95 - f for the ellipsoid's flattening f")
            }
            ConfigErrorKind::ExplicitPoseNeedsSurfaceHeight => f.write_str(
                "missing: an explicit pose (yaw/pitch) needs the sea's height: give surface.height (ellipsoidal) or surface.level (above a datum)",
            ),
        }
    }
}

impl core::error::Error for ConfigError {}

/// Why [`crate::Camera::locate`] gave no position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LocateError {
    /// u or v is NaN or infinite.
    NotFinite,
    /// The ray does not reach the water surface (at or above the horizon).
    AboveHorizon,
    /// The distortion inverse or the surface crossing did not converge.
    NoConvergence,
}

/// Why [`crate::Camera::project`] gave no pixel, or only a pixel outside the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ProjectError {
    /// lat, lon or h is NaN or infinite, or |lat| > 90.
    NotFinite,
    /// The point is behind the camera (z_cam ≤ 0) or at its projection centre.
    BehindCamera,
    /// The point projects outside [−0.5, width − 0.5] × [−0.5, height − 0.5];
    /// the pixel is still given.
    OutsideImage {
        /// Column of the projection (pixels).
        u: f64,
        /// Row of the projection (pixels).
        v: f64,
    },
    /// No refracted ray from the camera reaches the point.
    NoConvergence,
}

impl LocateError {
    /// The status word the command line and the C ABI report.
    #[must_use]
    pub const fn status(&self) -> &'static str {
        match self {
            LocateError::NotFinite => "invalid_input",
            LocateError::AboveHorizon => "above_horizon",
            LocateError::NoConvergence => "no_convergence",
        }
    }
}

impl ProjectError {
    /// The status word the command line and the C ABI report.
    #[must_use]
    pub const fn status(&self) -> &'static str {
        match self {
            ProjectError::NotFinite => "invalid_input",
            ProjectError::BehindCamera => "behind_camera",
            ProjectError::OutsideImage { .. } => "outside_image",
            ProjectError::NoConvergence => "no_convergence",
        }
    }
}

impl fmt::Display for LocateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.status())
    }
}
impl fmt::Display for ProjectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.status())
    }
}
impl core::error::Error for LocateError {}
impl core::error::Error for ProjectError {}
