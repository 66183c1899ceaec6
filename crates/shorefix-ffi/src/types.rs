//! The plain `#[repr(C)]` camera description (the camera file as
//! structs), its defaults, and the result structs.
//!
//! Every field of an input struct is a `double` or a `uint32_t`, so any bit
//! pattern is a valid value: the library validates, C never has to get an
//! enum discriminant right for memory safety. Choices (`pose.kind`,
//! `surface.model`, `surface.normal`) are `uint32_t` holding one of the
//! `SF_*` enum constants below.

use shorefix_core::{
    Attitude, CameraConfig, Distortion, Ellipsoid, Fix, Geodetic, Lens, Normal, Pixel, Pose,
    Sigmas, SurfaceConfig, SurfaceModel, Uncertainty,
};

use crate::ptr::{check_mut, tri};
use crate::status::{config_status, SfStatus};

/// WGS84 semi-major axis a, metres.
pub const SF_WGS84_A_M: f64 = 6_378_137.0;
/// WGS84 inverse flattening 1/f.
pub const SF_WGS84_INV_F: f64 = 298.257_223_563;
/// GRS80 semi-major axis a, metres.
pub const SF_GRS80_A_M: f64 = 6_378_137.0;
/// GRS80 inverse flattening 1/f.
pub const SF_GRS80_INV_F: f64 = 298.257_222_101;

/// How the camera is pointed: the value of `SfPose.kind`.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SfPoseKind {
    /// The paper's method: the optical axis through `SfPose.target` on the
    /// water, then `SfPose.roll_deg`. The default.
    TwoPoint = 1,
    /// `SfPose.yaw_deg`, `SfPose.pitch_deg`, `SfPose.roll_deg` in the
    /// camera's own geodetic ENU.
    Explicit = 2,
}

/// The water surface model: the value of `SfSurface.model`.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SfSurfaceModel {
    /// The surface of constant ellipsoidal height (the earth's curvature is in).
    /// The default.
    Ellipsoid = 1,
    /// The paper's topocentric horizon plane through the target (eqs. 8–10).
    Plane = 2,
}

/// Which "up" the plane, the two-point pose and the result's ENU frame use:
/// the value of `SfSurface.normal`.
#[repr(u32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SfNormal {
    /// The ellipsoid normal (geodetic latitude). The default.
    Geodetic = 1,
    /// The paper's radial normal from the geocentric latitude ψ (eqs. 3–5, 7).
    Geocentric = 2,
}

/// A reference ellipsoid: semi-major axis and inverse flattening.
/// WGS84 is `{SF_WGS84_A_M, SF_WGS84_INV_F}`, GRS80 `{SF_GRS80_A_M, SF_GRS80_INV_F}`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfEllipsoid {
    /// Semi-major axis a, metres; finite and > 0.
    pub a_m: f64,
    /// Inverse flattening 1/f; finite and > 1.
    pub inv_f: f64,
}

/// A geodetic position: latitude and longitude in degrees, ellipsoidal
/// height in metres.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfGeodetic {
    /// Geodetic latitude, degrees, north positive, in [−90, 90].
    pub lat_deg: f64,
    /// Longitude, degrees, east positive (outputs: in (−180, 180]).
    pub lon_deg: f64,
    /// Ellipsoidal height, metres (not above mean sea level: at Gdynia the sea
    /// is about 31 m above WGS84).
    pub h_m: f64,
}

/// An earth-centred, earth-fixed position, metres: Z on the rotation axis,
/// X in the 0° meridian, Y at 90° E.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfEcef {
    /// X, metres.
    pub x_m: f64,
    /// Y, metres.
    pub y_m: f64,
    /// Z, metres.
    pub z_m: f64,
}

/// The lens: pinhole intrinsics in pixels and OpenCV's distortion:
/// u = fx·x_d + skew·y_d + cx, v = fy·y_d + cy.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfLens {
    /// Image width, pixels (> 0; no default: 0).
    pub width: u32,
    /// Image height, pixels (> 0; no default: 0).
    pub height: u32,
    /// Focal length along u, pixels (> 0; no default: 0).
    pub fx: f64,
    /// Focal length along v, pixels (> 0; no default: 0).
    pub fy: f64,
    /// Principal point u, pixels (no default: NaN).
    pub cx: f64,
    /// Principal point v, pixels (no default: NaN).
    pub cy: f64,
    /// Skew, pixels, acting on the distorted coordinates (default 0).
    pub skew: f64,
    /// OpenCV distortion in OpenCV's order `k1, k2, p1, p2, k3, k4, k5, k6`;
    /// fewer coefficients are zero-padded (default all 0). Coefficients from
    /// `cv2.calibrateCamera` paste in unchanged.
    pub distortion: [f64; 8],
}

/// Projection centre and attitude (explicit angles or two reference
/// points), both forms in one struct: `kind` says which fields are read.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfPose {
    /// One of `SfPoseKind` (`SF_POSE_KIND_TWO_POINT`, the default, or
    /// `SF_POSE_KIND_EXPLICIT`).
    pub kind: u32,
    /// P_C, the camera's projection centre (no default: NaN).
    pub camera: SfGeodetic,
    /// Two-point only: P_H, the point on the water the optical axis is aimed
    /// at (no default: NaN). Its height must be below the camera's.
    pub target: SfGeodetic,
    /// Explicit only: azimuth of the optical axis, degrees clockwise from true
    /// north (no default: NaN).
    pub yaw_deg: f64,
    /// Explicit only: elevation of the optical axis above the local horizontal,
    /// degrees, negative looking down, in [−90, 90] (no default: NaN).
    pub pitch_deg: f64,
    /// Both kinds: rotation about the optical axis, degrees; positive turns the
    /// camera's x axis downward (default 0).
    pub roll_deg: f64,
}

/// The water surface (the camera file's `[surface]`).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfSurface {
    /// One of `SfSurfaceModel` (default `SF_SURFACE_MODEL_ELLIPSOID`).
    pub model: u32,
    /// One of `SfNormal` (default `SF_NORMAL_GEODETIC`).
    pub normal: u32,
    /// 1: `height_m` is the water's height; 0 (default): the target's height
    /// for a two-point pose; an explicit pose needs 1 (else
    /// `SF_STATUS_SURFACE_HEIGHT_MISSING`).
    pub height_given: u32,
    /// Ellipsoidal height of the water, metres (read when `height_given` = 1).
    pub height_m: f64,
    /// Terrestrial refraction coefficient k, in [0, 0.9] and at most
    /// 0.95 − f for the ellipsoid's flattening f, ellipsoid model only
    /// (default 0; 0.13 is the standard value).
    pub refraction: f64,
}

/// Everything that describes a camera: the camera file as a struct.
///
/// Fill it with `sf_camera_config_default`, then set at least `lens.width`,
/// `lens.height`, `lens.fx`, `lens.fy`, `lens.cx`, `lens.cy`,
/// `pose.camera` and `pose.target` (or `pose.kind = SF_POSE_KIND_EXPLICIT`
/// with `pose.yaw_deg` and `pose.pitch_deg`). A field left at its "no default"
/// value makes `sf_camera_init` fail with the status naming it.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfCameraConfig {
    /// The reference ellipsoid (default WGS84).
    pub ellipsoid: SfEllipsoid,
    /// Intrinsics and distortion.
    pub lens: SfLens,
    /// Projection centre and attitude.
    pub pose: SfPose,
    /// The water surface.
    pub surface: SfSurface,
}

/// A located pixel: position, range and footprint.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfFix {
    /// Geodetic latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees in (−180, 180].
    pub lon_deg: f64,
    /// Ellipsoidal height, metres (the surface's; for `plane`, the plane
    /// point's own height).
    pub h_m: f64,
    /// Straight-line distance from the projection centre, metres (also with
    /// refraction).
    pub range_m: f64,
    /// East of the frame origin (the camera's nadir at the surface height) in
    /// its ENU, metres.
    pub east_m: f64,
    /// North of the frame origin, metres.
    pub north_m: f64,
    /// The pixel's ground extent along the line of sight, metres.
    pub footprint_along_m: f64,
    /// The pixel's ground extent across the line of sight, metres.
    pub footprint_cross_m: f64,
    /// ∂east/∂level: how far the fix moves east per metre the water rises,
    /// m/m (the water-level sensitivity: analytic, the ray's tangent at the
    /// crossing over its component along the surface normal; see
    /// `shorefix_core::Camera::locate`).
    pub d_east_d_level: f64,
    /// ∂north/∂level: how far the fix moves north per metre the water
    /// rises, m/m.
    pub d_north_d_level: f64,
}

/// The 1σ of the inputs of `sf_locate_with_uncertainty` (the camera file's
/// `[uncertainty]` table): each finite and ≥ 0, taken as independent; 0
/// leaves that input out. All zero gives a zero ellipse.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SfSigmas {
    /// σ of the pixel, in u and in v independently, pixels.
    pub px: f64,
    /// σ of the yaw (the explicit angles of the camera's attitude: yaw
    /// clockwise from north, pitch up, roll turning x down), degrees.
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

/// A fix's 1σ error ellipse on the water (first-order propagation of
/// `SfSigmas`; `shorefix_core::uncertainty` documents the model).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfUncertainty {
    /// 1σ along the line of sight (the footprint's axis a: from the camera's
    /// nadir toward the point), metres.
    pub sigma_along_m: f64,
    /// 1σ across the line of sight, metres.
    pub sigma_cross_m: f64,
    /// Covariance of (east, north) in the frame of `sf_camera_frame_origin`,
    /// m²: `{{σ_ee, σ_en}, {σ_ne, σ_nn}}` (symmetric).
    pub covariance_en: [[f64; 2]; 2],
}

/// A pixel position: u right, v down, the centre of the top-left pixel at (0, 0).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SfPixel {
    /// Column, pixels.
    pub u: f64,
    /// Row, pixels.
    pub v: f64,
}

/// "No default" for a position: NaN everywhere, so `sf_camera_init` names it.
const UNSET: SfGeodetic = SfGeodetic {
    lat_deg: f64::NAN,
    lon_deg: f64::NAN,
    h_m: f64::NAN,
};

/// The documented defaults of `sf_camera_config_default`.
const DEFAULT_CONFIG: SfCameraConfig = SfCameraConfig {
    ellipsoid: SfEllipsoid {
        a_m: SF_WGS84_A_M,
        inv_f: SF_WGS84_INV_F,
    },
    lens: SfLens {
        width: 0,
        height: 0,
        fx: 0.0,
        fy: 0.0,
        cx: f64::NAN,
        cy: f64::NAN,
        skew: 0.0,
        distortion: [0.0; 8],
    },
    pose: SfPose {
        kind: SfPoseKind::TwoPoint as u32,
        camera: UNSET,
        target: UNSET,
        yaw_deg: f64::NAN,
        pitch_deg: f64::NAN,
        roll_deg: 0.0,
    },
    surface: SfSurface {
        model: SfSurfaceModel::Ellipsoid as u32,
        normal: SfNormal::Geodetic as u32,
        height_given: 0,
        height_m: 0.0,
        refraction: 0.0,
    },
};

impl Default for SfCameraConfig {
    /// The documented defaults of `sf_camera_config_default`.
    fn default() -> Self {
        DEFAULT_CONFIG
    }
}

impl SfCameraConfig {
    /// The core's description, after the checks only the ABI needs (the
    /// `uint32_t` choices); the core's own validation comes in `Camera::new`.
    pub fn to_core(&self) -> Result<CameraConfig, SfStatus> {
        let p = &self.pose;
        let attitude = match p.kind {
            k if k == SfPoseKind::TwoPoint as u32 => Attitude::TwoPoint {
                target: p.target.to_core(),
                roll_deg: p.roll_deg,
            },
            k if k == SfPoseKind::Explicit as u32 => Attitude::Explicit {
                yaw_deg: p.yaw_deg,
                pitch_deg: p.pitch_deg,
                roll_deg: p.roll_deg,
            },
            _ => return Err(SfStatus::PoseKindInvalid),
        };
        let s = &self.surface;
        let model = match s.model {
            m if m == SfSurfaceModel::Ellipsoid as u32 => SurfaceModel::Ellipsoid,
            m if m == SfSurfaceModel::Plane as u32 => SurfaceModel::Plane,
            _ => return Err(SfStatus::SurfaceModelInvalid),
        };
        let normal = match s.normal {
            n if n == SfNormal::Geodetic as u32 => Normal::Geodetic,
            n if n == SfNormal::Geocentric as u32 => Normal::Geocentric,
            _ => return Err(SfStatus::SurfaceNormalInvalid),
        };
        let height_m = match s.height_given {
            0 => None,
            1 => Some(s.height_m),
            _ => return Err(SfStatus::SurfaceHeightGivenInvalid),
        };
        let ellipsoid = self.ellipsoid.to_core()?;
        let l = &self.lens;
        Ok(CameraConfig {
            ellipsoid,
            lens: Lens {
                width: l.width,
                height: l.height,
                fx: l.fx,
                fy: l.fy,
                cx: l.cx,
                cy: l.cy,
                skew: l.skew,
                distortion: Distortion(l.distortion),
            },
            pose: Pose {
                camera: p.camera.to_core(),
                attitude,
            },
            surface: SurfaceConfig {
                model,
                height_m,
                normal,
                refraction: s.refraction,
            },
        })
    }
}

impl SfEllipsoid {
    /// The validated core ellipsoid (`ellipsoid.a`, `ellipsoid.inv_f` statuses).
    pub fn to_core(&self) -> Result<Ellipsoid, SfStatus> {
        Ellipsoid::new(self.a_m, self.inv_f).map_err(|e| config_status(&e))
    }
}

impl SfGeodetic {
    /// As the core's [`Geodetic`].
    #[must_use]
    pub const fn to_core(self) -> Geodetic {
        Geodetic::new(self.lat_deg, self.lon_deg, self.h_m)
    }
}

impl From<Geodetic> for SfGeodetic {
    fn from(g: Geodetic) -> Self {
        SfGeodetic {
            lat_deg: g.lat_deg,
            lon_deg: g.lon_deg,
            h_m: g.h_m,
        }
    }
}

impl From<Fix> for SfFix {
    fn from(f: Fix) -> Self {
        SfFix {
            lat_deg: f.lat_deg,
            lon_deg: f.lon_deg,
            h_m: f.h_m,
            range_m: f.range_m,
            east_m: f.east_m,
            north_m: f.north_m,
            footprint_along_m: f.footprint_along_m,
            footprint_cross_m: f.footprint_cross_m,
            d_east_d_level: f.d_east_d_level,
            d_north_d_level: f.d_north_d_level,
        }
    }
}

impl SfSigmas {
    /// As the core's [`Sigmas`] (not yet validated: [`Sigmas::validate`]).
    #[must_use]
    pub const fn to_core(self) -> Sigmas {
        Sigmas {
            px: self.px,
            yaw_deg: self.yaw_deg,
            pitch_deg: self.pitch_deg,
            roll_deg: self.roll_deg,
            camera_h_m: self.camera_h_m,
            water_m: self.water_m,
        }
    }
}

impl From<Uncertainty> for SfUncertainty {
    fn from(u: Uncertainty) -> Self {
        SfUncertainty {
            sigma_along_m: u.sigma_along_m,
            sigma_cross_m: u.sigma_cross_m,
            covariance_en: u.covariance_en,
        }
    }
}

impl From<Pixel> for SfPixel {
    fn from(p: Pixel) -> Self {
        SfPixel { u: p.u, v: p.v }
    }
}

/// Fills `*config` with the documented defaults:
///
/// | field | default |
/// |---|---|
/// | `ellipsoid` | WGS84 (`SF_WGS84_A_M`, `SF_WGS84_INV_F`) |
/// | `lens.width`, `lens.height`, `lens.fx`, `lens.fy` | 0 — must be set |
/// | `lens.cx`, `lens.cy` | NaN — must be set |
/// | `lens.skew`, `lens.distortion[0..8]` | 0 |
/// | `pose.kind` | `SF_POSE_KIND_TWO_POINT` |
/// | `pose.camera`, `pose.target` | NaN — must be set |
/// | `pose.yaw_deg`, `pose.pitch_deg` | NaN — must be set for an explicit pose |
/// | `pose.roll_deg` | 0 |
/// | `surface.model` | `SF_SURFACE_MODEL_ELLIPSOID` |
/// | `surface.normal` | `SF_NORMAL_GEODETIC` |
/// | `surface.height_given`, `surface.height_m` | 0, 0 (the target's height; must be set for an explicit pose) |
/// | `surface.refraction` | 0 |
///
/// A field left at "must be set" makes `sf_camera_init` return the status that
/// names it. Returns `SF_STATUS_OK`, or `SF_STATUS_NULL_POINTER` /
/// `SF_STATUS_MISALIGNED` (and then writes nothing).
///
/// Threads: safe from any number of threads at once (writes only `*config`; no
/// global state).
///
/// # Safety
///
/// `config` must be NULL or point to writable memory for one `SfCameraConfig`;
/// anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_camera_config_default(config: *mut SfCameraConfig) -> SfStatus {
    tri!(check_mut(config));
    // SAFETY: non-null and aligned (checked); writable for one struct by the
    // caller's contract. `write` does not read the old (maybe uninitialized) value.
    unsafe { config.write(DEFAULT_CONFIG) };
    SfStatus::Ok
}
