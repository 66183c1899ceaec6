//! The validated camera: `locate` (pixel → geodetic) and `project`
//! (geodetic → pixel, its inverse).

use glam::{DMat3, DVec3};

use crate::ellipsoid::{Ellipsoid, Geodetic};
use crate::error::{ConfigError, ConfigErrorKind, LocateError, ProjectError};
use crate::frame::{Enu, Normal};
pub use crate::lens::ScanHint;
use crate::lens::{Branch, Lens, Undistorted};
use crate::math::{abs, rad, sqrt};
use crate::pipeline::{
    arc_point, fix_terms, footprint, lat_lon_deg, ray_derivatives, ray_direction, V3,
};
use crate::pose::{up_at, Attitude, Pose};
use crate::surface::{Path, Surface, SurfaceModel};

/// Newton steps for [`Camera::surface_point`]; two or three suffice.
const SURFACE_POINT_MAX_ITER: usize = 20;

/// The largest terrestrial refraction coefficient k accepted
/// (`surface.refraction`).
///
/// The crossing treats the ray's arc (curvature k/R, R the Gaussian radius
/// at the camera) as bending less than the sea: its distance to the surface
/// must be convex along the ray. The sea's least curvature is 1/N, N the
/// prime-vertical radius, and R/N = √((1 − e²)/(1 − e² sin² φ)) ≥ 1 − f
/// (at the equator, looking east or west). So k must stay below 1 − f =
/// 0.99665 on WGS84: measured over dense pixel grids (cameras 5 m to 500 m
/// above the water, pitches through the horizon, latitudes 0°, 54.5°, 85°,
/// yaw 0° and 90°), the water had no holes and locate ∘ project round-tripped
/// to 1e-6 px up to k = 0.996 at the equator looking east and up to
/// k = 0.998 at 54.5° N, and had holes (`no_convergence` between water
/// pixels, crossings 1000 km out) from k = 0.997 and k = 0.999. Physically
/// k is about 0.13, up to 0.3–0.5 in strong inversions; at 0.9, 1 − k (how
/// much less the ray bends than the earth) is still 30 times the 0.0034 that
/// the sea's curvature varies by.
pub const REFRACTION_MAX: f64 = 0.9;
/// How far below 1 − f (f the ellipsoid's flattening) k must stay, for a
/// custom ellipsoid flatter than 1/20 (WGS84 is held by [`REFRACTION_MAX`]
/// alone): measured, k = 0.85 is exact and k = 0.9 has holes with f = 0.1.
pub const REFRACTION_FLATTENING_MARGIN: f64 = 0.05;

/// The position error of a point carried through f64 degrees and ECEF,
/// metres, on which [`Camera::round_trip_tol_px`] is built: lat/lon/h →
/// ECEF rounds a point to a few ulp of 6.4e6 m (0.93 nm), and the camera
/// centre is rounded alike. A camera Δh metres above the water sees such an
/// error from at most Δh away, as up to f·ε/Δh pixels. Measured over 49 × 28
/// pixel grids of four cameras (1 cm to 1000 m above the water, k = 0 and
/// 0.13, latitudes 78° N to 34° S, three lenses): at most 3.9e-9 m · f/Δh;
/// the budget is five times that.
pub const ROUND_TRIP_FLOOR_M: f64 = 2e-8;
/// The round trip's bound where the f64 floor is below it, pixels.
pub const ROUND_TRIP_PX: f64 = 1e-6;

/// The `[surface]` table of the camera file.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SurfaceConfig {
    /// `ellipsoid` (default) or the paper's `plane`.
    pub model: SurfaceModel,
    /// Ellipsoidal height of the water, metres; `None`: the target's height for a
    /// two-point pose, an error for an explicit pose
    /// ([`ConfigErrorKind::ExplicitPoseNeedsSurfaceHeight`]).
    pub height_m: Option<f64>,
    /// Up normal of the plane, the two-point pose and the result's ENU frame.
    pub normal: Normal,
    /// Terrestrial refraction coefficient k, 0 ≤ k ≤ [`REFRACTION_MAX`] = 0.9
    /// and k ≤ 1 − f − [`REFRACTION_FLATTENING_MARGIN`] (ellipsoid model).
    pub refraction: f64,
}

/// Everything that describes a camera (what a camera file holds), before validation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraConfig {
    /// The reference ellipsoid.
    pub ellipsoid: Ellipsoid,
    /// Intrinsics and distortion.
    pub lens: Lens,
    /// Projection centre and attitude.
    pub pose: Pose,
    /// The water surface.
    pub surface: SurfaceConfig,
}

/// A located pixel: position, range and footprint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix {
    /// Geodetic latitude, degrees.
    pub lat_deg: f64,
    /// Longitude, degrees in (−180, 180].
    pub lon_deg: f64,
    /// Ellipsoidal height, metres (the surface height; for `plane`, the plane
    /// point's own height).
    pub h_m: f64,
    /// Straight-line distance |P − P_C|, metres (also with refraction).
    pub range_m: f64,
    /// East of the frame origin (camera nadir at the surface height), metres.
    pub east_m: f64,
    /// North of the frame origin, metres.
    pub north_m: f64,
    /// |J_u·a| + |J_v·a|: the pixel's extent along the line of sight, metres.
    pub footprint_along_m: f64,
    /// |J_u·c| + |J_v·c|: the pixel's extent across the line of sight, metres.
    pub footprint_cross_m: f64,
    /// ∂east/∂level: how far the fix moves east per metre the water rises, m/m
    /// (see [`Camera::locate`]).
    pub d_east_d_level: f64,
    /// ∂north/∂level, m/m.
    pub d_north_d_level: f64,
}

/// A projected point: pixel coordinates (u right, v down, top-left centre (0, 0)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pixel {
    /// Column, pixels.
    pub u: f64,
    /// Row, pixels.
    pub v: f64,
}

/// A validated camera. Everything that does not depend on the pixel is
/// computed once here; `locate` and `project` allocate nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    config: CameraConfig,
    ellipsoid: Ellipsoid,
    lens: Lens,
    /// The part of the undistorted plane the lens is inverted on.
    branch: Branch,
    /// Camera → ECEF rotation (columns: camera x, y, z in ECEF).
    rotation: DMat3,
    /// P_C, ECEF metres.
    centre: DVec3,
    /// Geodetic up at the camera (the refraction plane's reference).
    up: DVec3,
    /// Refraction curvature κ = k / R, 1/metres.
    kappa: f64,
    surface: Surface,
    surface_height: f64,
    /// ENU frame at (camera lat, camera lon, surface height).
    frame: Enu,
}

impl Camera {
    /// Validates `config` (every invalid value is an error naming its
    /// camera-file key) and precomputes.
    pub fn new(config: &CameraConfig) -> Result<Self, ConfigError> {
        let ell = Ellipsoid::new(config.ellipsoid.a(), config.ellipsoid.inv_f())?;
        config.lens.validate()?;
        config.pose.validate()?;
        let sc = config.surface;
        let k = sc.refraction;
        if !k.is_finite() {
            return Err(ConfigError::new(
                "surface.refraction",
                ConfigErrorKind::NotFinite,
            ));
        }
        if !(0.0..=REFRACTION_MAX).contains(&k) {
            return Err(ConfigError::new(
                "surface.refraction",
                ConfigErrorKind::OutOfRange("in [0, 0.9]"),
            ));
        }
        if k > 1.0 - ell.f() - REFRACTION_FLATTENING_MARGIN {
            return Err(ConfigError::new(
                "surface.refraction",
                ConfigErrorKind::RefractionAboveFlatteningBound,
            ));
        }
        if k != 0.0 && sc.model == SurfaceModel::Plane {
            return Err(ConfigError::new(
                "surface.refraction",
                ConfigErrorKind::RefractionNeedsEllipsoid,
            ));
        }
        let cam = config.pose.camera;
        // No default for an explicit pose: 0 m ellipsoidal is the geoid's
        // undulation away from the sea (30 m under it at Gdynia: a fix 435 m
        // out moved to 764 m).
        let height = match (sc.height_m, config.pose.attitude) {
            (Some(h), _) => h,
            (None, Attitude::TwoPoint { target, .. }) => target.h_m,
            (None, Attitude::Explicit { .. }) => {
                return Err(ConfigError::new(
                    "surface.height",
                    ConfigErrorKind::ExplicitPoseNeedsSurfaceHeight,
                ))
            }
        };
        crate::pose::height("surface.height", height)?;
        if cam.h_m <= height {
            return Err(ConfigError::new(
                "pose.camera.h",
                ConfigErrorKind::CameraNotAboveSurface,
            ));
        }
        let rotation = config.pose.rotation(&ell, sc.normal)?;
        let centre = ell.to_ecef(cam);
        let frame = Enu::new(
            &ell,
            Geodetic::new(cam.lat_deg, cam.lon_deg, height),
            sc.normal,
        );
        let surface = match sc.model {
            SurfaceModel::Ellipsoid => Surface::Ellipsoid { height_m: height },
            SurfaceModel::Plane => {
                // P_H: the target at the surface height; with an explicit pose,
                // the camera's nadir at that height.
                let ph = match config.pose.attitude {
                    Attitude::TwoPoint { target, .. } => {
                        Geodetic::new(target.lat_deg, target.lon_deg, height)
                    }
                    Attitude::Explicit { .. } => Geodetic::new(cam.lat_deg, cam.lon_deg, height),
                };
                let normal = up_at(&ell, ph, sc.normal);
                let point = ell.to_ecef(ph);
                if !((centre - point).dot(normal) > 0.0) {
                    return Err(ConfigError::new(
                        "pose.camera.h",
                        ConfigErrorKind::CameraNotAboveSurface,
                    ));
                }
                Surface::Plane { point, normal }
            }
        };
        let kappa = k / ell.gaussian_radius(rad(cam.lat_deg));
        Ok(Self {
            config: *config,
            ellipsoid: ell,
            lens: config.lens,
            branch: config.lens.distortion.branch(),
            rotation,
            centre,
            up: up_at(&ell, cam, Normal::Geodetic),
            kappa,
            surface,
            surface_height: height,
            frame,
        })
    }

    /// The configuration this camera was built from.
    #[must_use]
    pub fn config(&self) -> &CameraConfig {
        &self.config
    }
    /// The lens.
    #[must_use]
    pub fn lens(&self) -> &Lens {
        &self.lens
    }
    /// The part of the undistorted plane the lens is inverted on, found once
    /// here ([`crate::lens::Distortion::branch`]).
    #[must_use]
    pub fn branch(&self) -> &Branch {
        &self.branch
    }
    /// Pixel → undistorted normalised coordinates on [`Camera::branch`]
    /// ([`Lens::undistort_within`]).
    #[must_use]
    pub fn undistort(&self, u: f64, v: f64) -> Option<Undistorted> {
        self.lens.undistort_within(u, v, &self.branch)
    }
    /// The ellipsoid.
    #[must_use]
    pub fn ellipsoid(&self) -> &Ellipsoid {
        &self.ellipsoid
    }
    /// Camera → ECEF rotation: columns are the camera's x, y, z axes in ECEF.
    #[must_use]
    pub fn rotation(&self) -> DMat3 {
        self.rotation
    }
    /// P_C, ECEF metres.
    #[must_use]
    pub fn centre(&self) -> DVec3 {
        self.centre
    }
    /// The resolved surface.
    #[must_use]
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// The water's ellipsoidal height, metres.
    #[must_use]
    pub fn surface_height(&self) -> f64 {
        self.surface_height
    }
    /// The result frame: ENU at (camera lat, camera lon, surface height).
    #[must_use]
    pub fn frame(&self) -> &Enu {
        &self.frame
    }
    /// Its origin as geodetic coordinates.
    #[must_use]
    pub fn frame_origin(&self) -> Geodetic {
        let c = self.config.pose.camera;
        Geodetic::new(c.lat_deg, c.lon_deg, self.surface_height)
    }
    /// Refraction curvature κ = k/R, 1/metres (R: Gaussian radius at the camera).
    #[must_use]
    pub fn kappa(&self) -> f64 {
        self.kappa
    }
    /// Geodetic up at the camera (unit, ECEF): the reference of the refraction
    /// plane span(d, up).
    #[must_use]
    pub fn up(&self) -> DVec3 {
        self.up
    }

    /// How closely `project(locate(px))` returns to px, pixels (per axis
    /// and together): max(1e-6 px, f · [`ROUND_TRIP_FLOOR_M`] / Δh) with
    /// f = max(fx, fy) in pixels and Δh the camera's height above the water
    /// in metres. So 1e-6 px from Δh = 44 m up for f = 2200 px, 4.4e-6 px at
    /// 10 m, 4.4e-3 px at 1 cm: the floor is the f64 rounding of a point
    /// given in degrees, not the crossing (tested from 1 cm to 1000 m).
    #[must_use]
    pub fn round_trip_tol_px(&self) -> f64 {
        let dh = self.config.pose.camera.h_m - self.surface_height;
        let f = self.lens.fx.max(self.lens.fy);
        ROUND_TRIP_PX.max(f * ROUND_TRIP_FLOOR_M / dh)
    }

    /// The surface point with the given east/north (metres) in [`Camera::frame`]:
    /// the inverse of a fix's (east, north), how a lookup-map reader rebuilds f64
    /// lat/lon from the map's east/north channels.
    ///
    /// Along the frame's up line through (east, north, 0): for `ellipsoid`, Newton
    /// on the up coordinate U for h(P(U)) = height (dh/dU = ∇h·up), started from
    /// the sphere's −(e² + n²)/(2R); for `plane`, the line–plane intersection.
    /// `None` for non-finite input or when no crossing is found (|e|, |n| beyond
    /// a quarter of the earth).
    #[must_use]
    pub fn surface_point(&self, east_m: f64, north_m: f64) -> Option<Geodetic> {
        if !(east_m.is_finite() && north_m.is_finite()) {
            return None;
        }
        let f = &self.frame;
        let base = f.to_ecef(DVec3::new(east_m, north_m, 0.0));
        let up = f.up();
        let p = match self.surface {
            Surface::Plane { point, normal } => {
                let denom = up.dot(normal);
                if !(abs(denom) > 1e-12) {
                    return None;
                }
                base + up * ((point - base).dot(normal) / denom)
            }
            Surface::Ellipsoid { height_m } => {
                let r = self
                    .ellipsoid
                    .gaussian_radius(rad(self.config.pose.camera.lat_deg));
                let mut u = -(east_m * east_m + north_m * north_m) / (2.0 * r);
                let mut found = None;
                for _ in 0..SURFACE_POINT_MAX_ITER {
                    let p = base + up * u;
                    let rev = self.ellipsoid.reverse(p);
                    let g = rev.h - height_m;
                    if abs(g) <= crate::surface::HEIGHT_TOL_M {
                        found = Some(p);
                        break;
                    }
                    let slope = rev.normal.dot(up);
                    if !(slope > 1e-6) {
                        return None;
                    }
                    u -= g / slope;
                }
                found?
            }
        };
        let g = self.ellipsoid.to_geodetic(p);
        g.lat_deg.is_finite().then_some(g)
    }

    /// The ray of pixel (u, v) (distortion inverse, then camera → ECEF), and
    /// ∂d/∂u, ∂d/∂v of its unit ECEF direction.
    pub fn ray(&self, u: f64, v: f64) -> Result<(Path, DVec3, DVec3), LocateError> {
        self.ray_near(u, v, &mut ScanHint::default())
    }

    /// [`Camera::ray`], with the distortion inverse started from the
    /// prediction of `hint` ([`Lens::undistort_scan_within`]) and `hint` moved on to
    /// (u, v).
    pub fn ray_near(
        &self,
        u: f64,
        v: f64,
        hint: &mut ScanHint,
    ) -> Result<(Path, DVec3, DVec3), LocateError> {
        if !(u.is_finite() && v.is_finite()) {
            return Err(LocateError::NotFinite);
        }
        let und = self
            .lens
            .undistort_scan_within(u, v, &self.branch, hint)
            .ok_or(LocateError::NoConvergence)?;
        let (d, inv_len) = ray_direction(self.rotation, und.x, und.y);
        let (du, dv) = ray_derivatives(self.rotation, d, inv_len, und.jacobian);
        let path = Path::refracted(self.centre, d.into(), self.up, self.kappa);
        Ok((path, du.into(), dv.into()))
    }

    /// The sea horizon's row at column u, pixels: where [`Camera::locate`]
    /// starts to find water, by `steps` bisections of the column from
    /// v = −0.5 (the top edge) to v = height − 0.5 (the bottom edge), each
    /// halving the bracket. `None` when the whole column is sea or the whole
    /// column is sky.
    #[must_use]
    pub fn horizon_row(&self, u: f64, steps: u32) -> Option<f64> {
        let (mut sky, mut sea) = (-0.5, f64::from(self.lens.height) - 0.5);
        if self.locate(u, sky).is_ok() || self.locate(u, sea).is_err() {
            return None;
        }
        for _ in 0..steps {
            let mid = 0.5 * (sky + sea);
            if self.locate(u, mid).is_ok() {
                sea = mid;
            } else {
                sky = mid;
            }
        }
        Some(sea)
    }

    /// Pixel (u, v) → position on the water.
    ///
    /// Footprint (the ground size of the pixel along and across the line of
    /// sight) and water-level sensitivity are analytic:
    /// the implicit derivative of the crossing h(P(s, d)) = H.
    pub fn locate(&self, u: f64, v: f64) -> Result<Fix, LocateError> {
        self.locate_near(u, v, &mut ScanHint::default())
    }

    /// [`Camera::locate`] for pixels visited in order, a map row for one:
    /// the distortion inverse starts from the answer predicted from the
    /// previous pixels ([`Lens::undistort_scan_within`]: mostly one evaluation of
    /// the lens model instead of 3–8), and `hint`
    /// moves to (u, v). The answer meets the same tolerances as `locate`'s
    /// and differs from it only below them (the undistortion by ≲ 1e-9 px);
    /// start each row with `ScanHint::default()`.
    pub fn locate_near(&self, u: f64, v: f64, hint: &mut ScanHint) -> Result<Fix, LocateError> {
        let (path, du, dv) = self.ray_near(u, v, hint)?;
        let hit = self.surface.cross(&self.ellipsoid, &path)?;
        let c = path.coeffs(hit.s);
        let ray = path.ray();
        let (_, tangent) = arc_point(&ray, &c);
        let (p, normal) = (V3::from(hit.point), V3::from(hit.normal));
        let t = fix_terms(
            &ray,
            &self.frame,
            &c,
            p,
            tangent,
            normal,
            du.into(),
            dv.into(),
        );
        // a: horizontal unit vector from the nadir toward the point; at the
        // nadir itself take north.
        let (ae, an) = if t.dist > 0.0 {
            (t.enu.x / t.dist, t.enu.y / t.dist)
        } else {
            (0.0, 1.0)
        };
        let (along, cross) = footprint(t.ju, t.jv, ae, an);
        let r = hit.reverse;
        let (lat_deg, lon_deg) = lat_lon_deg(r.sin_lat, r.cos_lat, p.x, p.y);
        let fix = Fix {
            lat_deg,
            lon_deg,
            h_m: r.h,
            range_m: t.range,
            east_m: t.enu.x,
            north_m: t.enu.y,
            footprint_along_m: along,
            footprint_cross_m: cross,
            d_east_d_level: t.d_level.0,
            d_north_d_level: t.d_level.1,
        };
        if !(fix.footprint_along_m.is_finite()
            && fix.footprint_cross_m.is_finite()
            && fix.lat_deg.is_finite())
        {
            return Err(LocateError::NoConvergence);
        }
        Ok(fix)
    }

    /// Geodetic point (degrees, metres) → pixel, distortion and refraction
    /// included: the inverse of [`Camera::locate`].
    ///
    /// With refraction the ray to P is the arc of curvature κ through P_C and
    /// P in the vertical plane of the camera's up: its start direction is the
    /// chord ĉ turned up by δ, sin δ = κ|P − P_C|/2 (a circle's tangent–chord
    /// angle), toward m̂ = unit(up − ĉ(up·ĉ)). The point need not be on the
    /// water, and no check is made that the earth hides it. A point whose
    /// undistorted radius is past the lens's fold ([`Camera::branch`]) is
    /// outside the image, with the pixel the forward model gives: that pixel
    /// belongs to a point on the branch, which is what `locate` finds there.
    pub fn project(&self, lat_deg: f64, lon_deg: f64, h_m: f64) -> Result<Pixel, ProjectError> {
        if !(lat_deg.is_finite() && lon_deg.is_finite() && h_m.is_finite()) || abs(lat_deg) > 90.0 {
            return Err(ProjectError::NotFinite);
        }
        let p = self.ellipsoid.to_ecef(Geodetic::new(lat_deg, lon_deg, h_m));
        let chord = p - self.centre;
        let len = chord.length();
        if !(len > 0.0) {
            return Err(ProjectError::BehindCamera);
        }
        let c = chord / len;
        let mut d = c;
        if self.kappa > 0.0 && matches!(self.surface, Surface::Ellipsoid { .. }) {
            let m = self.up - c * self.up.dot(c);
            let m_len = m.length();
            if m_len >= 1e-12 {
                let sin_delta = 0.5 * self.kappa * len;
                if sin_delta >= 1.0 {
                    return Err(ProjectError::NoConvergence);
                }
                let cos_delta = sqrt(1.0 - sin_delta * sin_delta);
                d = c * cos_delta + (m / m_len) * sin_delta;
            }
        }
        let xc = self.rotation.transpose() * d;
        if !(xc.z > 0.0) {
            return Err(ProjectError::BehindCamera);
        }
        let (x, y) = (xc.x / xc.z, xc.y / xc.z);
        let (u, v) = self.lens.project(x, y).ok_or(ProjectError::NoConvergence)?;
        if !(u.is_finite() && v.is_finite()) {
            return Err(ProjectError::NoConvergence);
        }
        if !self.branch.contains(x, y) {
            return Err(ProjectError::OutsideImage { u, v });
        }
        if !self.lens.contains(u, v) {
            return Err(ProjectError::OutsideImage { u, v });
        }
        Ok(Pixel { u, v })
    }
}
