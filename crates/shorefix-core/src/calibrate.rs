//! Calibration: the camera's attitude — and, on request, its height, its
//! position, its focal length and k1 — from control points and sea-horizon
//! points, by Levenberg–Marquardt on the reprojection error.
//!
//! `no_std`, no allocation: the inputs are slices, the normal equations are
//! fixed 8 × 8 arrays ([`MAX_PARAMS`]), the per-point residuals go into a
//! slice the caller provides, and so does the working memory of the
//! coincidence check ([`PointKey`], one per point).
//!
//! ## Cost
//!
//! Linear in the number of points n for each Levenberg–Marquardt iteration
//! (2·(parameters) + 1 cameras evaluated at every point), plus
//! O(n log n) once for the coincidence check ([`check_coincident`]: the
//! points sorted by grid cell, each compared only with the points of its own
//! and the neighbouring cells) and O(n) for the collinearity check.
//!
//! ## Observations
//!
//! - A **control point** is a pixel (u, v) whose geodetic position (lat, lon, h)
//!   is known (a buoy, a beacon, a pier head). Its two residuals are
//!   [`Camera::project`] of the position minus the measured pixel, in pixels.
//!   It need not lie on the water.
//! - A **horizon point** is a pixel on the visible sea horizon. Its ray must
//!   graze the sea: its elevation above the camera's geodetic horizontal must
//!   be −dip(α), the dip of the horizon in its azimuth α (see
//!   [`horizon_dip`]). Its one residual is the first-order pixel distance from
//!   the measured pixel to the predicted horizon curve: the elevation error
//!   divided by |∇_{u,v} elevation|. Horizon points fix pitch and roll even
//!   with no control point at sea; yaw needs at least one control point.
//!
//! ## Parameters (in this order; the unused ones are left out)
//!
//! | # | parameter | unit | free when |
//! |---|---|---|---|
//! | 0 | yaw | degrees | always |
//! | 1 | pitch | degrees | always |
//! | 2 | roll | degrees | always |
//! | · | east offset of the camera | metres, in the start camera's ENU | [`Free::position`] |
//! | · | north offset of the camera | metres | [`Free::position`] |
//! | · | camera height h | metres (ellipsoidal) | [`Free::height`] or [`Free::position`] |
//! | · | fx (fy scaled with it, fy/fx kept) | pixels | [`Free::focal`] |
//! | · | k1 | — | [`Free::k1`] |
//!
//! The explicit attitude is the camera file's (yaw clockwise from north, pitch up,
//! roll turning x down, in the camera's own geodetic ENU). The start is the
//! configuration's pose: a two-point pose is converted to the equal explicit
//! angles ([`explicit_angles`]).
//!
//! ## The solution
//!
//! Weighted least squares: each residual is divided by its point's σ (pixels;
//! [`Options::default_sigma_px`] where a point gives none). The Jacobian is by
//! central differences with the steps of [`step_of`]: `project` and the dip are
//! closed forms, smooth in every parameter, so the difference quotient's
//! truncation error is O(step²) (≈ 1e-10 relative) and its rounding error
//! about 1e-11 px / step. Marquardt's damping scales with diag(JᵀJ), so the
//! mixed units (degrees, metres, pixels) need no hand tuning.
//!
//! The covariance of the parameters is C = (JᵀWJ)⁻¹ at the solution. With
//! [`CovarianceScale::APosteriori`] (the default) it is multiplied by the
//! a-posteriori variance factor s₀² = χ² / (m − n) (m residuals, n
//! parameters): the σ then follow the scatter the points actually show, and
//! the points' σ only weight them relative to each other. With
//! [`CovarianceScale::Given`] the points' σ are taken as true and C is used
//! as it is. Either way s₀ is reported ([`Calibration::sigma0`]).
//!
//! The result's camera has an explicit pose and an explicit surface height
//! (the start camera's), so it locates exactly as the calibration saw it.
//! With `model = "plane"` the plane then passes through the camera's nadir
//! (an explicit pose has no P_H).

use core::fmt;

use glam::DVec3;

use crate::camera::{Camera, CameraConfig, SurfaceConfig};
use crate::ellipsoid::{Ellipsoid, Geodetic};
use crate::error::{ConfigError, ProjectError};
use crate::frame::enu_rotation;
use crate::math::{abs, asin, atan2, cos, deg, hypot, rad, sin_cos, sqrt};
use crate::pose::{Attitude, Pose};

/// The most parameters a calibration solves (3 angles, 3 position, focal, k1).
pub const MAX_PARAMS: usize = 8;
/// Levenberg–Marquardt iterations allowed by default.
pub const DEFAULT_MAX_ITERATIONS: usize = 100;
/// Converged when every component of the Gauss–Newton step is below this
/// fraction of that parameter's own scale 1/√(JᵀWJ)ₖₖ (≈ its σ for σ₀ = 1):
/// further steps move nothing a user can see. The numeric Jacobian's noise
/// floor for this step is measured at 2–4e-7, 25× below.
pub const STEP_TOL: f64 = 1e-5;
/// When no damped step lowers χ² any more and the Gauss–Newton step is below
/// this (in the same units), the solution is at the rounding floor of χ².
const STALL_TOL: f64 = 1e-3;
/// A parameter whose pivot in the Cholesky factor of the unit-diagonal normal
/// matrix falls below this is taken as undetermined: the other parameters
/// explain all but 1e-10 of its effect on the residuals (its σ would be
/// inflated 10⁵ times). Exactly degenerate geometry gives ~1e-14.
pub const DEGENERATE_PIVOT: f64 = 1e-10;
/// Two control points within this distance (metres, ECEF) are the same point.
pub const COINCIDENT_M: f64 = 1e-3;
/// Two horizon points within this distance (pixels) are the same point.
pub const COINCIDENT_PX: f64 = 1e-3;
/// Control points whose largest distance from the line through the two
/// farthest of them is below this fraction of their spread are collinear.
pub const COLLINEAR_TOL: f64 = 1e-6;
/// Largest damping factor λ tried before giving up.
const LAMBDA_MAX: f64 = 1e16;
/// Side of the coincidence check's grid cells, in tolerances: at 2, two points
/// closer than the tolerance differ by under half a cell along every axis, so
/// they fall in the same or neighbouring cells with the rounding of the cell
/// index (≈ 1e-6 cell for ECEF metres) far inside the margin.
const CELL_PER_TOL: f64 = 2.0;
/// Cell indices are clamped to ±2⁵², where floats are still exact integers one
/// apart: points farther out than 2⁵² cells (9·10¹² m from the earth's centre,
/// 9·10⁹ px) share the boundary cell of that axis — still compared with each
/// other, only no longer spread over cells.
const CELL_LIMIT: f64 = 4_503_599_627_370_496.0;

/// A pixel whose geodetic position is known.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlPoint {
    /// Measured column, pixels.
    pub u: f64,
    /// Measured row, pixels.
    pub v: f64,
    /// The point's position (degrees, ellipsoidal metres). Need not be on the water.
    pub point: Geodetic,
    /// 1σ of the measured pixel in u and in v, pixels; `None`:
    /// [`Options::default_sigma_px`].
    pub sigma_px: Option<f64>,
}

/// A pixel on the visible sea horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HorizonPoint {
    /// Column, pixels.
    pub u: f64,
    /// Row, pixels.
    pub v: f64,
    /// 1σ of the pixel across the horizon, pixels; `None`:
    /// [`Options::default_sigma_px`].
    pub sigma_px: Option<f64>,
}

/// Which parameters besides yaw, pitch and roll are solved for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Free {
    /// The camera's ellipsoidal height.
    pub height: bool,
    /// The camera's full position (east, north and height; implies `height`).
    pub position: bool,
    /// The focal length: fx, with fy scaled by the same factor.
    pub focal: bool,
    /// The first radial distortion coefficient k1.
    pub k1: bool,
}

/// What the parameters' covariance is scaled by; see the module docs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CovarianceScale {
    /// (JᵀWJ)⁻¹ · s₀², s₀² = χ²/(m − n): σ from the residuals' own scatter.
    /// Needs m > n.
    #[default]
    APosteriori,
    /// (JᵀWJ)⁻¹: the points' σ are taken as true.
    Given,
}

/// How to calibrate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The parameters freed besides the attitude.
    pub free: Free,
    /// How the covariance is scaled.
    pub covariance: CovarianceScale,
    /// σ of a point that gives none, pixels (> 0).
    pub default_sigma_px: f64,
    /// Levenberg–Marquardt iterations allowed.
    pub max_iterations: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            free: Free::default(),
            covariance: CovarianceScale::APosteriori,
            default_sigma_px: 1.0,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

/// One point's residual at the solution: predicted − measured.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Residual {
    /// Predicted − measured column, pixels. For a horizon point, the vector
    /// from the measured pixel to the nearest point of the predicted horizon.
    pub du_px: f64,
    /// Predicted − measured row, pixels.
    pub dv_px: f64,
    /// |(du, dv)|, pixels.
    pub px: f64,
    /// The same residual on the sea surface: the horizontal distance (metres)
    /// between the water points that the measured and the predicted pixel see.
    /// `None` for horizon points and where either pixel is above the horizon.
    pub metres: Option<f64>,
}

/// Working memory of the coincidence check, one per point: [`calibrate`] and
/// [`check_coincident`] take a slice of these from the caller (no allocation
/// in the core) and leave it in an unspecified order. `PointKey::default()`
/// fills a new one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointKey {
    /// The point's grid cell, [`CELL_PER_TOL`] tolerances a side.
    cell: [i64; 3],
    /// The point's index in its slice.
    index: usize,
    /// Its position: ECEF metres for a control point, (u, v, 0) pixels for a
    /// horizon point.
    pos: DVec3,
}

/// 1σ of the solved parameters, in their units; `None` where not solved.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ParameterSigmas {
    /// Yaw, degrees.
    pub yaw_deg: f64,
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// Roll, degrees.
    pub roll_deg: f64,
    /// East position, metres.
    pub east_m: Option<f64>,
    /// North position, metres.
    pub north_m: Option<f64>,
    /// Camera height, metres.
    pub camera_h_m: Option<f64>,
    /// fx, pixels (fy's σ is fy/fx times it).
    pub fx_px: Option<f64>,
    /// k1.
    pub k1: Option<f64>,
}

/// A calibration's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// The calibrated configuration: explicit pose, the freed parameters set,
    /// the surface height explicit.
    pub config: CameraConfig,
    /// Yaw, degrees in [0, 360).
    pub yaw_deg: f64,
    /// Pitch, degrees.
    pub pitch_deg: f64,
    /// Roll, degrees in (−180, 180].
    pub roll_deg: f64,
    /// The parameters' 1σ (scaled as [`Options::covariance`] says).
    pub sigma: ParameterSigmas,
    /// √(Σ px² / points), pixels, unweighted, over all points.
    pub rms_px: f64,
    /// s₀ = √(χ²/(m − n)), the a-posteriori σ of unit weight (NaN when m = n).
    pub sigma0: f64,
    /// m: residual equations (2 per control point, 1 per horizon point).
    pub equations: usize,
    /// n: parameters solved.
    pub parameters: usize,
    /// Levenberg–Marquardt iterations used.
    pub iterations: usize,
    /// The parameters' covariance in the table's order (n × n used), scaled
    /// like `sigma`.
    pub covariance: [[f64; MAX_PARAMS]; MAX_PARAMS],
}

impl Calibration {
    /// The calibrated camera.
    pub fn camera(&self) -> Result<Camera, ConfigError> {
        Camera::new(&self.config)
    }
}

/// Why a calibration failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CalibrateError {
    /// The start configuration is invalid.
    Config(ConfigError),
    /// Fewer residual equations than the problem needs: `needed` (n, or
    /// n + 1 for [`CovarianceScale::APosteriori`]), `given` (m).
    TooFewPoints {
        /// Equations needed.
        needed: usize,
        /// Equations given.
        given: usize,
    },
    /// No control point: horizon points fix pitch and roll, never yaw.
    NoControlPoint,
    /// A point has a non-finite number, |lat| > 90, or σ ≤ 0. Indices count
    /// the control points first, then the horizon points.
    InvalidPoint {
        /// The point's index.
        index: usize,
    },
    /// Two points coincide (control points within [`COINCIDENT_M`], horizon
    /// points within [`COINCIDENT_PX`]). The pair reported is the first in
    /// the order of a pairwise loop: control points before horizon points,
    /// the smallest `first` that has a partner, then its partner with the
    /// smallest index.
    CoincidentPoints {
        /// The first one's index.
        first: usize,
        /// The second one's index.
        second: usize,
    },
    /// The camera's position is free, there is no horizon point, and every
    /// control point lies on one line: the pose can turn about that line.
    CollinearPoints,
    /// The geometry leaves a parameter undetermined (e.g. every control point on
    /// one line of sight and no horizon point: roll is free).
    Degenerate {
        /// The parameter that the others make undetermined.
        parameter: &'static str,
    },
    /// A point has no image in the start camera (a control point behind it, a
    /// horizon pixel the lens cannot undistort).
    PointNotVisible {
        /// The point's index.
        index: usize,
    },
    /// The residuals slice is not one entry per point.
    ResidualsLength {
        /// Control points + horizon points.
        needed: usize,
    },
    /// The scratch slice ([`PointKey`]) is shorter than one entry per point.
    ScratchLength {
        /// Control points + horizon points.
        needed: usize,
    },
    /// The default σ is not a positive finite number.
    InvalidOptions,
    /// No convergence within [`Options::max_iterations`], or no step lowers χ².
    NoConvergence,
}

impl fmt::Display for CalibrateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            CalibrateError::Config(e) => write!(f, "{e}"),
            CalibrateError::TooFewPoints { needed, given } => write!(
                f,
                "too few points: the free parameters need {needed} residual equations (2 per control point, 1 per horizon point), got {given}"
            ),
            CalibrateError::NoControlPoint => f.write_str(
                "no control point: horizon points fix pitch and roll, yaw needs at least one control point",
            ),
            CalibrateError::InvalidPoint { index } => write!(
                f,
                "point {index}: numbers must be finite, |lat| <= 90 and sigma > 0"
            ),
            CalibrateError::CoincidentPoints { first, second } => {
                write!(f, "points {first} and {second} coincide")
            }
            CalibrateError::CollinearPoints => f.write_str(
                "degenerate geometry: all control points lie on one line and the position is free; add a point off the line or horizon points",
            ),
            CalibrateError::Degenerate { parameter } => write!(
                f,
                "degenerate geometry: the points do not determine {parameter} (points on one line of sight, or too close together)"
            ),
            CalibrateError::PointNotVisible { index } => write!(
                f,
                "point {index} is not visible from the start pose (behind the camera or outside the lens model)"
            ),
            CalibrateError::ResidualsLength { needed } => {
                write!(f, "the residuals slice must have {needed} entries")
            }
            CalibrateError::ScratchLength { needed } => {
                write!(f, "the scratch slice must have at least {needed} entries")
            }
            CalibrateError::InvalidOptions => {
                f.write_str("the default sigma must be a positive finite number")
            }
            CalibrateError::NoConvergence => f.write_str("the calibration did not converge"),
        }
    }
}

impl core::error::Error for CalibrateError {}

impl From<ConfigError> for CalibrateError {
    fn from(e: ConfigError) -> Self {
        CalibrateError::Config(e)
    }
}

/// Explicit angles (degrees).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExplicitAngles {
    /// Azimuth of the optical axis, clockwise from north, [0, 360).
    pub yaw_deg: f64,
    /// Elevation of the optical axis, [−90, 90].
    pub pitch_deg: f64,
    /// Roll about the optical axis, (−180, 180].
    pub roll_deg: f64,
}

/// The camera's attitude as explicit angles (yaw, pitch, roll), whatever pose made it.
///
/// With R_enu = Eᵀ R (E: the geodetic ENU → ECEF rotation at the camera, R:
/// camera → ECEF), f = R_enu z = (sin y cos p, cos y cos p, sin p) gives
/// pitch = asin f_u and yaw = atan2(f_e, f_n); with r₀ = (cos y, −sin y, 0) and
/// d₀ = f × r₀, x = cos ρ r₀ + sin ρ d₀ gives roll = atan2(x·d₀, x·r₀).
/// [`crate::pose::explicit_enu`] of the result rebuilds R_enu (to rounding, away from
/// pitch = ±90°, where yaw and roll merge).
#[must_use]
pub fn explicit_angles(camera: &Camera) -> ExplicitAngles {
    let c = camera.config().pose.camera;
    let e = enu_rotation(rad(c.lat_deg), rad(c.lon_deg));
    let r = e.transpose() * camera.rotation();
    let f = r.z_axis;
    let pitch = asin(f.z.clamp(-1.0, 1.0));
    let mut yaw = deg(atan2(f.x, f.y));
    if yaw < 0.0 {
        yaw += 360.0;
    }
    let (sy, cy) = sin_cos(rad(yaw));
    let r0 = DVec3::new(cy, -sy, 0.0);
    let d0 = f.cross(r0);
    let x = r.x_axis;
    ExplicitAngles {
        yaw_deg: yaw,
        pitch_deg: deg(pitch),
        roll_deg: deg(atan2(x.dot(d0), x.dot(r0))),
    }
}

/// Radii of curvature (metres) at latitude `lat` (radians): meridian
/// M = a(1 − e²)/W³ and prime vertical N = a/W, W = √(1 − e² sin² φ).
fn radii(ell: &Ellipsoid, lat: f64) -> (f64, f64) {
    let (s, _) = sin_cos(lat);
    let w = sqrt(1.0 - ell.e2() * s * s);
    (ell.a() * (1.0 - ell.e2()) / (w * w * w), ell.a() / w)
}

/// The dip of the sea horizon below the camera's geodetic horizontal, radians,
/// in the azimuth whose horizontal unit vector has north component `cos_az`
/// and east component `sin_az`.
///
/// In the vertical plane of that azimuth the sea (ellipsoidal height H_s) is
/// the osculating circle of the normal section at the camera's nadir, radius
/// ρ = 1/(cos²α/(M + H_s) + sin²α/(N + H_s)) (Euler; the radii of a parallel
/// surface grow by H_s), and the ray is the circle of curvature κ = k/R of
/// refraction. The grazing ray is tangent to the sea; with H the camera's height
/// above it, the triangle (earth's centre of curvature, camera, ray's centre)
/// gives exactly 1 − cos dip = H (1 − κρ − κH/2)/(ρ + H) (κ = 0: the
/// textbook cos dip = ρ/(ρ + H)). Computed as 2 asin √((1 − cos)/2) to keep
/// the small angle's digits. Checked against `locate`'s own horizon by
/// `tests/calibrate.rs`: within 8e-5 px at Gdynia for k = 0, 0.13, 0.5. `None` if the ray cannot reach
/// the sea (κ(ρ + H/2) ≥ 1).
#[must_use]
pub fn horizon_dip(camera: &Camera, cos_az: f64, sin_az: f64) -> Option<f64> {
    let c = camera.config().pose.camera;
    let hs = camera.surface_height();
    let (m, n) = radii(camera.ellipsoid(), rad(c.lat_deg));
    let rho = 1.0 / (cos_az * cos_az / (m + hs) + sin_az * sin_az / (n + hs));
    let h = c.h_m - hs;
    let k = camera.kappa();
    let one_minus_cos = h * (1.0 - k * rho - 0.5 * k * h) / (rho + h);
    if !(one_minus_cos > 0.0 && h > 0.0) {
        return None;
    }
    Some(2.0 * asin(sqrt(0.5 * one_minus_cos)))
}

/// A horizon pixel's residual: (du, dv), the first-order vector from pixel
/// (u, v) to the nearest point of `camera`'s predicted sea horizon, pixels.
///
/// e = elevation(u, v) + dip(α) (radians; > 0: the pixel is above the
/// predicted horizon), ∇e = ((up·∂d/∂u), (up·∂d/∂v)) / cos(elevation) from
/// [`Camera::ray`]'s derivatives (the dip's slow change with azimuth left
/// out), and (du, dv) = −e ∇e/|∇e|². `None` where the lens cannot undistort
/// the pixel or the ray cannot reach the sea.
#[must_use]
pub fn horizon_residual(camera: &Camera, u: f64, v: f64) -> Option<(f64, f64)> {
    horizon_terms(camera, u, v).map(|(_, du, dv)| (du, dv))
}

/// (e/|∇e|, du, dv) for [`horizon_residual`]: the signed distance (pixels,
/// > 0 above the predicted horizon) and the vector to the horizon.
fn horizon_terms(camera: &Camera, u: f64, v: f64) -> Option<(f64, f64, f64)> {
    let (path, d_u, d_v) = camera.ray(u, v).ok()?;
    let c = camera.config().pose.camera;
    let e = enu_rotation(rad(c.lat_deg), rad(c.lon_deg));
    let (east, north, up) = (e.x_axis, e.y_axis, e.z_axis);
    let d = path.dir;
    let s = up.dot(d).clamp(-1.0, 1.0);
    let elevation = asin(s);
    let (de, dn) = (d.dot(east), d.dot(north));
    let horiz = hypot(de, dn);
    if !(horiz > 0.0) {
        return None;
    }
    let dip = horizon_dip(camera, dn / horiz, de / horiz)?;
    let err = elevation + dip;
    let cos_el = sqrt(1.0 - s * s);
    let (gu, gv) = (up.dot(d_u) / cos_el, up.dot(d_v) / cos_el);
    let g2 = gu * gu + gv * gv;
    if !(g2 > 0.0) {
        return None;
    }
    Some((err / sqrt(g2), -err * gu / g2, -err * gv / g2))
}

/// Where each parameter sits in the parameter vector.
#[derive(Clone, Copy, Debug)]
struct Layout {
    n: usize,
    east: Option<usize>,
    north: Option<usize>,
    height: Option<usize>,
    fx: Option<usize>,
    k1: Option<usize>,
}

impl Layout {
    fn new(free: Free) -> Self {
        let mut n = 3;
        let mut next = || {
            n += 1;
            Some(n - 1)
        };
        let (east, north) = if free.position {
            (next(), next())
        } else {
            (None, None)
        };
        let height = if free.position || free.height {
            next()
        } else {
            None
        };
        let fx = if free.focal { next() } else { None };
        let k1 = if free.k1 { next() } else { None };
        Self {
            n,
            east,
            north,
            height,
            fx,
            k1,
        }
    }

    fn name(&self, i: usize) -> &'static str {
        match i {
            0 => "yaw",
            1 => "pitch",
            2 => "roll",
            _ if Some(i) == self.east => "east",
            _ if Some(i) == self.north => "north",
            _ if Some(i) == self.height => "camera height",
            _ if Some(i) == self.fx => "focal length",
            _ => "k1",
        }
    }
}

/// Difference step of parameter `name` for the numeric Jacobian, in its unit:
/// angles 1e-5°, positions 1e-3 m, fx 1e-3 px, k1 1e-6 (each moves a pixel
/// by ~1e-3 px: far above the ~1e-11 px rounding of `project`, far below
/// where its curvature matters).
#[must_use]
pub fn step_of(name: &str) -> f64 {
    match name {
        "yaw" | "pitch" | "roll" => 1e-5,
        "k1" => 1e-6,
        _ => 1e-3,
    }
}

/// A parameter vector; entries at and past the layout's n are unused (0).
type Vector = [f64; MAX_PARAMS];
/// A parameter matrix; only the leading n × n block is used.
type Matrix = [[f64; MAX_PARAMS]; MAX_PARAMS];

// The linear algebra below indexes its fixed MAX_PARAMS arrays with loop
// counters below n, and n is first clamped to MAX_PARAMS (it never exceeds
// it: `Layout::new` gives at most 3 + 5): every index is in bounds by
// construction, so `clippy::indexing_slicing` is allowed on those functions.

/// Cholesky A = L Lᵀ of the leading n × n block; `Err(j)` when pivot j is not
/// above `tol` times A_jj (A not positive definite to that tolerance).
#[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
fn cholesky(a: &Matrix, n: usize, tol: f64) -> Result<Matrix, usize> {
    let n = n.min(MAX_PARAMS);
    let mut l = [[0.0; MAX_PARAMS]; MAX_PARAMS];
    for j in 0..n {
        let mut s = a[j][j];
        for x in &l[j][..j] {
            s -= x * x;
        }
        if !(s > tol * a[j][j]) {
            return Err(j);
        }
        let d = sqrt(s);
        l[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for (x, y) in l[i][..j].iter().zip(&l[j][..j]) {
                s -= x * y;
            }
            l[i][j] = s / d;
        }
    }
    Ok(l)
}

/// Solves L Lᵀ x = b (n × n).
#[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
fn cholesky_solve(l: &Matrix, n: usize, b: &Vector) -> Vector {
    let n = n.min(MAX_PARAMS);
    let mut y = [0.0; MAX_PARAMS];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * y[k];
        }
        y[i] = s / l[i][i];
    }
    let mut x = [0.0; MAX_PARAMS];
    for i in (0..n).rev() {
        let mut s = y[i];
        for k in i + 1..n {
            s -= l[k][i] * x[k];
        }
        x[i] = s / l[i][i];
    }
    x
}

/// D A D with D = diag(1/√A_kk) (unit diagonal), and D's diagonal; `None`
/// if a diagonal entry is not positive (a parameter that moves no residual).
#[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
fn unit_diagonal(a: &Matrix, n: usize) -> Option<(Matrix, Vector)> {
    let n = n.min(MAX_PARAMS);
    let mut d = [0.0; MAX_PARAMS];
    for k in 0..n {
        let akk = a[k][k];
        if !(akk > 0.0 && akk.is_finite()) {
            return None;
        }
        d[k] = 1.0 / sqrt(akk);
    }
    let mut s = [[0.0; MAX_PARAMS]; MAX_PARAMS];
    for i in 0..n {
        for j in 0..n {
            s[i][j] = a[i][j] * d[i] * d[j];
        }
    }
    Some((s, d))
}

/// What stays fixed while the parameters move.
struct Problem<'a> {
    /// The start configuration, its surface height explicit.
    start: CameraConfig,
    layout: Layout,
    /// Start camera position and its radii (for east/north offsets).
    origin: Geodetic,
    m_radius: f64,
    n_radius: f64,
    fy_over_fx: f64,
    points: &'a [ControlPoint],
    horizon: &'a [HorizonPoint],
    default_sigma: f64,
}

/// Where Levenberg–Marquardt stopped: the parameters, the normal matrix
/// JᵀWJ and χ² there, and the iterations used.
struct Fit {
    p: Vector,
    a: Matrix,
    chi2: f64,
    iterations: usize,
}

/// The undamped system of one iteration, on the unit-diagonal scale
/// ([`unit_diagonal`]).
struct GaussNewton {
    /// D A D.
    scaled: Matrix,
    /// D's diagonal: 1/√A_kk.
    scale: Vector,
    /// −D g.
    gs: Vector,
    /// The Gauss–Newton step in units of each parameter's own scale.
    step: Vector,
}

impl<'a> Problem<'a> {
    /// The problem of calibrating `config` (valid: `start_cam` is its camera)
    /// from `points` and `horizon` with the `layout`'s parameters. The
    /// surface height is made explicit (the start camera's), so every trial
    /// camera, with its explicit pose, keeps the start's sea.
    fn new(
        config: &CameraConfig,
        start_cam: &Camera,
        layout: Layout,
        points: &'a [ControlPoint],
        horizon: &'a [HorizonPoint],
        default_sigma: f64,
    ) -> Self {
        let origin = config.pose.camera;
        let (m_radius, n_radius) = radii(start_cam.ellipsoid(), rad(origin.lat_deg));
        let mut start = *config;
        start.surface = SurfaceConfig {
            height_m: Some(start_cam.surface_height()),
            ..config.surface
        };
        Self {
            start,
            layout,
            origin,
            m_radius,
            n_radius,
            fy_over_fx: config.lens.fy / config.lens.fx,
            points,
            horizon,
            default_sigma,
        }
    }

    /// The start's parameter vector: the start camera's explicit angles
    /// ([`explicit_angles`]), and where freed its height, fx and k1 (east and
    /// north offsets start at 0).
    #[allow(clippy::indexing_slicing)] // layout indices < n ≤ MAX_PARAMS (`Layout::new`)
    fn start_parameters(&self, start_cam: &Camera) -> Vector {
        let l = &self.layout;
        let angles = explicit_angles(start_cam);
        let mut p = [0.0; MAX_PARAMS];
        p[0] = angles.yaw_deg;
        p[1] = angles.pitch_deg;
        p[2] = angles.roll_deg;
        if let Some(i) = l.height {
            p[i] = self.origin.h_m;
        }
        if let Some(i) = l.fx {
            p[i] = self.start.lens.fx;
        }
        if let Some(i) = l.k1 {
            p[i] = self.start.lens.distortion.0[0];
        }
        p
    }

    /// The configuration for parameter vector p.
    #[allow(clippy::indexing_slicing)] // layout indices < n ≤ MAX_PARAMS (`Layout::new`)
    fn config(&self, p: &Vector) -> CameraConfig {
        let mut c = self.start;
        let l = &self.layout;
        let o = self.origin;
        let mut cam = o;
        if let (Some(ie), Some(inn)) = (l.east, l.north) {
            // Offsets along the start camera's east and north, as arcs on the
            // meridian (radius M + h) and the prime vertical (N + h).
            let h = o.h_m;
            cam.lat_deg = o.lat_deg + deg(p[inn] / (self.m_radius + h));
            cam.lon_deg = o.lon_deg + deg(p[ie] / ((self.n_radius + h) * cos(rad(o.lat_deg))));
        }
        if let Some(ih) = l.height {
            cam.h_m = p[ih];
        }
        c.pose = Pose {
            camera: cam,
            attitude: Attitude::Explicit {
                yaw_deg: p[0],
                pitch_deg: p[1],
                roll_deg: p[2],
            },
        };
        if let Some(i) = l.fx {
            c.lens.fx = p[i];
            c.lens.fy = p[i] * self.fy_over_fx;
        }
        if let Some(i) = l.k1 {
            c.lens.distortion.0[0] = p[i];
        }
        c
    }

    fn camera(&self, p: &Vector) -> Option<Camera> {
        Camera::new(&self.config(p)).ok()
    }

    fn sigma(&self, s: Option<f64>) -> f64 {
        s.unwrap_or(self.default_sigma)
    }

    /// Fails with [`CalibrateError::PointNotVisible`] for the first point
    /// (control points first) that has no image in the camera of `p`.
    fn check_visible(&self, p: &Vector) -> Result<(), CalibrateError> {
        let cam = self.camera(p).ok_or(CalibrateError::NoConvergence)?;
        match (0..self.count()).find(|&i| self.weighted(&cam, i).is_none()) {
            Some(index) => Err(CalibrateError::PointNotVisible { index }),
            None => Ok(()),
        }
    }

    /// Weighted residuals of point i (control points first): two for a control
    /// point, one (and a zero) for a horizon point. `None`: no image.
    fn weighted(&self, cam: &Camera, i: usize) -> Option<[f64; 2]> {
        if self.points.get(i).is_some() {
            let (du, dv, s) = self.raw(cam, i)?;
            return Some([du / s, dv / s]);
        }
        // One equation: the signed distance across the horizon.
        let hp = self.horizon.get(i - self.points.len())?;
        let (signed, _, _) = horizon_terms(cam, hp.u, hp.v)?;
        Some([signed / self.sigma(hp.sigma_px), 0.0])
    }

    /// (du, dv, σ) of point i, pixels.
    fn raw(&self, cam: &Camera, i: usize) -> Option<(f64, f64, f64)> {
        if let Some(cp) = self.points.get(i) {
            let g = cp.point;
            let (u, v) = match cam.project(g.lat_deg, g.lon_deg, g.h_m) {
                Ok(px) => (px.u, px.v),
                Err(ProjectError::OutsideImage { u, v }) => (u, v),
                Err(_) => return None,
            };
            return Some((u - cp.u, v - cp.v, self.sigma(cp.sigma_px)));
        }
        let hp = self.horizon.get(i - self.points.len())?;
        let (du, dv) = horizon_residual(cam, hp.u, hp.v)?;
        Some((du, dv, self.sigma(hp.sigma_px)))
    }

    fn count(&self) -> usize {
        self.points.len() + self.horizon.len()
    }

    /// χ² = Σ weighted residual², or `None` when a point has no image.
    fn chi2(&self, p: &Vector) -> Option<f64> {
        let cam = self.camera(p)?;
        let mut sum = 0.0;
        for i in 0..self.count() {
            let [a, b] = self.weighted(&cam, i)?;
            sum += a * a + b * b;
        }
        sum.is_finite().then_some(sum)
    }

    /// Normal equations A = JᵀWJ and g = JᵀWr at p, by central differences.
    #[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
    fn normal_equations(&self, p: &Vector) -> Option<(Matrix, Vector, f64)> {
        let n = self.layout.n.min(MAX_PARAMS);
        let base = self.camera(p)?;
        let mut plus = [base; MAX_PARAMS];
        let mut minus = [base; MAX_PARAMS];
        let mut steps = [0.0; MAX_PARAMS];
        for k in 0..n {
            let h = step_of(self.layout.name(k));
            steps[k] = h;
            let mut q = *p;
            q[k] = p[k] + h;
            plus[k] = self.camera(&q)?;
            q[k] = p[k] - h;
            minus[k] = self.camera(&q)?;
        }
        let mut a = [[0.0; MAX_PARAMS]; MAX_PARAMS];
        let mut g = [0.0; MAX_PARAMS];
        let mut chi2 = 0.0;
        for i in 0..self.count() {
            let r = self.weighted(&base, i)?;
            chi2 += r[0] * r[0] + r[1] * r[1];
            let mut j = [[0.0; MAX_PARAMS]; 2];
            for k in 0..n {
                let rp = self.weighted(&plus[k], i)?;
                let rm = self.weighted(&minus[k], i)?;
                let h2 = 2.0 * steps[k];
                for (row, (a_, b_)) in j.iter_mut().zip(rp.iter().zip(rm.iter())) {
                    row[k] = (a_ - b_) / h2;
                }
            }
            for (row, ri) in j.iter().zip(r.iter()) {
                for k in 0..n {
                    g[k] += row[k] * ri;
                    for l in 0..n {
                        a[k][l] += row[k] * row[l];
                    }
                }
            }
        }
        Some((a, g, chi2))
    }

    /// The undamped (Gauss–Newton) system at normal matrix `a` and gradient
    /// `g`, on the unit-diagonal scale: [`CalibrateError::Degenerate`] when
    /// a pivot falls below [`DEGENERATE_PIVOT`] (the rank check).
    #[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
    fn gauss_newton(&self, a: &Matrix, g: &Vector) -> Result<GaussNewton, CalibrateError> {
        let n = self.layout.n.min(MAX_PARAMS);
        let (scaled, scale, l) = self.unit_factor(a)?;
        let mut gs = [0.0; MAX_PARAMS];
        for k in 0..n {
            gs[k] = -g[k] * scale[k];
        }
        let step = cholesky_solve(&l, n, &gs);
        Ok(GaussNewton {
            scaled,
            scale,
            gs,
            step,
        })
    }

    /// D A D ([`unit_diagonal`]), D's diagonal and the Cholesky factor of
    /// D A D to [`DEGENERATE_PIVOT`]; [`CalibrateError::Degenerate`] naming
    /// the parameter whose pivot is lost (the first one for a zero diagonal).
    fn unit_factor(&self, a: &Matrix) -> Result<(Matrix, Vector, Matrix), CalibrateError> {
        let n = self.layout.n;
        let (scaled, scale) = unit_diagonal(a, n).ok_or(CalibrateError::Degenerate {
            parameter: self.layout.name(0),
        })?;
        let l = cholesky(&scaled, n, DEGENERATE_PIVOT).map_err(|j| CalibrateError::Degenerate {
            parameter: self.layout.name(j),
        })?;
        Ok((scaled, scale, l))
    }

    /// Marquardt's damped steps from `p` (damping λ·diag on the unit-diagonal
    /// system, λ from `*lambda` raised tenfold up to [`LAMBDA_MAX`]) until one
    /// lowers χ² below `chi2`: its parameters, with `*lambda` lowered tenfold
    /// (at least 1e-12); `None` if none does.
    #[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
    fn damped_step(
        &self,
        p: &Vector,
        gn: &GaussNewton,
        chi2: f64,
        lambda: &mut f64,
    ) -> Option<Vector> {
        let n = self.layout.n.min(MAX_PARAMS);
        while *lambda <= LAMBDA_MAX {
            let mut damped = gn.scaled;
            for (k, row) in damped.iter_mut().enumerate().take(n) {
                row[k] = gn.scaled[k][k] * (1.0 + *lambda);
            }
            let Ok(ld) = cholesky(&damped, n, 0.0) else {
                *lambda *= 10.0;
                continue;
            };
            let step = cholesky_solve(&ld, n, &gn.gs);
            let mut q = *p;
            for k in 0..n {
                q[k] = p[k] + step[k] * gn.scale[k];
            }
            match self.chi2(&q) {
                Some(c) if c < chi2 => {
                    *lambda = (*lambda * 0.1).max(1e-12);
                    return Some(q);
                }
                _ => *lambda *= 10.0,
            }
        }
        None
    }

    /// Levenberg–Marquardt from `p`: converged when the Gauss–Newton step is
    /// below [`STEP_TOL`] in every parameter, or when no damped step lowers
    /// χ² and it is below [`STALL_TOL`]; [`CalibrateError::NoConvergence`]
    /// when stuck or after `max_iterations`.
    fn levenberg_marquardt(
        &self,
        mut p: Vector,
        max_iterations: usize,
    ) -> Result<Fit, CalibrateError> {
        let n = self.layout.n.min(MAX_PARAMS);
        let (mut a, mut g, mut chi2) = self
            .normal_equations(&p)
            .ok_or(CalibrateError::NoConvergence)?;
        let mut lambda = 1e-3;
        let mut iterations = 0;
        while iterations < max_iterations {
            iterations += 1;
            // Rank and convergence from the undamped (Gauss–Newton) system.
            let gn = self.gauss_newton(&a, &g)?;
            let below = |tol: f64| gn.step.iter().take(n).all(|s| abs(*s) < tol);
            if below(STEP_TOL) {
                return Ok(Fit {
                    p,
                    a,
                    chi2,
                    iterations,
                });
            }
            match self.damped_step(&p, &gn, chi2, &mut lambda) {
                Some(q) => p = q,
                // No damped step lowers χ²: at the minimum to rounding if the
                // Gauss–Newton step is already tiny, otherwise stuck.
                None if below(STALL_TOL) => {
                    return Ok(Fit {
                        p,
                        a,
                        chi2,
                        iterations,
                    })
                }
                None => return Err(CalibrateError::NoConvergence),
            }
            (a, g, chi2) = self
                .normal_equations(&p)
                .ok_or(CalibrateError::NoConvergence)?;
        }
        Err(CalibrateError::NoConvergence)
    }

    /// The parameters' covariance (JᵀWJ)⁻¹ at the fit, via the unit-diagonal
    /// factor, C = D (LLᵀ)⁻¹ D, scaled by s₀² = χ²/(m − n) for
    /// [`CovarianceScale::APosteriori`]; and s₀² (NaN when m = n).
    #[allow(clippy::indexing_slicing)] // indices < n ≤ MAX_PARAMS, see above
    fn covariance(
        &self,
        fit: &Fit,
        m: usize,
        scale_by: CovarianceScale,
    ) -> Result<(Matrix, f64), CalibrateError> {
        let n = self.layout.n.min(MAX_PARAMS);
        let (_, scale, l) = self.unit_factor(&fit.a)?;
        let dof = m - n;
        let s02 = if dof > 0 {
            fit.chi2 / dof as f64
        } else {
            f64::NAN
        };
        let factor = match scale_by {
            CovarianceScale::APosteriori => s02,
            CovarianceScale::Given => 1.0,
        };
        let mut cov = [[0.0; MAX_PARAMS]; MAX_PARAMS];
        for j in 0..n {
            let mut e = [0.0; MAX_PARAMS];
            e[j] = 1.0;
            let col = cholesky_solve(&l, n, &e);
            for i in 0..n {
                cov[i][j] = col[i] * scale[i] * scale[j] * factor;
            }
        }
        Ok((cov, s02))
    }

    /// Writes each point's residual in camera `cam` into `residuals` (one
    /// per point, control points first; the metres only for control points
    /// whose pixels both see water); returns Σ px².
    fn write_residuals(
        &self,
        cam: &Camera,
        residuals: &mut [Residual],
    ) -> Result<f64, CalibrateError> {
        let mut sum2 = 0.0;
        for (i, out) in residuals.iter_mut().enumerate() {
            let (du, dv, _) = self.raw(cam, i).ok_or(CalibrateError::NoConvergence)?;
            let px = hypot(du, dv);
            sum2 += px * px;
            let metres = self.points.get(i).and_then(|cp| {
                let a = cam.locate(cp.u, cp.v).ok()?;
                let b = cam.locate(cp.u + du, cp.v + dv).ok()?;
                Some(hypot(a.east_m - b.east_m, a.north_m - b.north_m))
            });
            *out = Residual {
                du_px: du,
                dv_px: dv,
                px,
                metres,
            };
        }
        Ok(sum2)
    }

    /// The result: the fit's configuration with the explicit angles of its
    /// camera `cam`, the σ from `cov`, the RMS from Σ px² `sum2`.
    #[allow(clippy::indexing_slicing)] // layout indices < n ≤ MAX_PARAMS (`Layout::new`)
    fn calibration(
        &self,
        cam: &Camera,
        fit: &Fit,
        (cov, s02): (Matrix, f64),
        sum2: f64,
        m: usize,
    ) -> Calibration {
        let layout = &self.layout;
        let sd = |i: Option<usize>| i.map(|i| sqrt(cov[i][i]));
        let angles = explicit_angles(cam);
        let config = self.config(&fit.p);
        Calibration {
            config: CameraConfig {
                pose: Pose {
                    camera: config.pose.camera,
                    attitude: Attitude::Explicit {
                        yaw_deg: angles.yaw_deg,
                        pitch_deg: angles.pitch_deg,
                        roll_deg: angles.roll_deg,
                    },
                },
                ..config
            },
            yaw_deg: angles.yaw_deg,
            pitch_deg: angles.pitch_deg,
            roll_deg: angles.roll_deg,
            sigma: ParameterSigmas {
                yaw_deg: sqrt(cov[0][0]),
                pitch_deg: sqrt(cov[1][1]),
                roll_deg: sqrt(cov[2][2]),
                east_m: sd(layout.east),
                north_m: sd(layout.north),
                camera_h_m: sd(layout.height),
                fx_px: sd(layout.fx),
                k1: sd(layout.k1),
            },
            rms_px: sqrt(sum2 / self.count() as f64),
            sigma0: sqrt(s02),
            equations: m,
            parameters: layout.n,
            iterations: fit.iterations,
            covariance: cov,
        }
    }
}

/// Calibrates the camera of `config` from control `points` and `horizon`
/// points; writes one [`Residual`] per point (control points, then horizon
/// points) into `residuals`. `scratch` is working memory for the coincidence
/// check, at least one [`PointKey`] per point (its contents on return are
/// unspecified).
///
/// Checks, in this order, each with its own error: the options, the start
/// configuration, the residual and scratch slices' lengths, each point's numbers, at least
/// one control point, enough equations (m ≥ n, or m ≥ n + 1 a posteriori),
/// coincident points, collinear control points when the position is free and
/// no horizon point is given, every point visible from the start; then at the
/// solution the normal matrix's rank ([`DEGENERATE_PIVOT`]).
pub fn calibrate(
    config: &CameraConfig,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
    options: &Options,
    residuals: &mut [Residual],
    scratch: &mut [PointKey],
) -> Result<Calibration, CalibrateError> {
    if !(options.default_sigma_px.is_finite() && options.default_sigma_px > 0.0) {
        return Err(CalibrateError::InvalidOptions);
    }
    let start_cam = Camera::new(config)?;
    let total = points.len() + horizon.len();
    if residuals.len() != total {
        return Err(CalibrateError::ResidualsLength { needed: total });
    }
    if scratch.len() < total {
        return Err(CalibrateError::ScratchLength { needed: total });
    }
    check_points(points, horizon)?;
    let layout = Layout::new(options.free);
    let m = check_equations(&layout, points, horizon, options.covariance)?;
    let ell = *start_cam.ellipsoid();
    check_coincident(&ell, points, horizon, scratch)?;
    check_collinear(&ell, points, horizon, options.free)?;

    let problem = Problem::new(
        config,
        &start_cam,
        layout,
        points,
        horizon,
        options.default_sigma_px,
    );
    let p0 = problem.start_parameters(&start_cam);
    problem.check_visible(&p0)?;
    let fit = problem.levenberg_marquardt(p0, options.max_iterations)?;
    let cov = problem.covariance(&fit, m, options.covariance)?;
    let cam = problem
        .camera(&fit.p)
        .ok_or(CalibrateError::NoConvergence)?;
    let sum2 = problem.write_residuals(&cam, residuals)?;
    Ok(problem.calibration(&cam, &fit, cov, sum2, m))
}

/// Fails with [`CalibrateError::InvalidPoint`] for the first point (control
/// points first) with a non-finite number, |lat| > 90 or a σ not a positive
/// finite number, and with [`CalibrateError::NoControlPoint`] when there is
/// no control point.
fn check_points(points: &[ControlPoint], horizon: &[HorizonPoint]) -> Result<(), CalibrateError> {
    let sigma_ok = |s: Option<f64>| s.is_none_or(|s| s.is_finite() && s > 0.0);
    for (i, cp) in points.iter().enumerate() {
        let g = cp.point;
        let finite = [cp.u, cp.v, g.lat_deg, g.lon_deg, g.h_m]
            .iter()
            .all(|x| x.is_finite());
        if !(finite && abs(g.lat_deg) <= 90.0 && sigma_ok(cp.sigma_px)) {
            return Err(CalibrateError::InvalidPoint { index: i });
        }
    }
    for (i, hp) in horizon.iter().enumerate() {
        if !(hp.u.is_finite() && hp.v.is_finite() && sigma_ok(hp.sigma_px)) {
            return Err(CalibrateError::InvalidPoint {
                index: points.len() + i,
            });
        }
    }
    if points.is_empty() {
        return Err(CalibrateError::NoControlPoint);
    }
    Ok(())
}

/// m, the residual equations (2 per control point, 1 per horizon point);
/// [`CalibrateError::TooFewPoints`] below the layout's n (n + 1 for
/// [`CovarianceScale::APosteriori`], which needs a degree of freedom).
fn check_equations(
    layout: &Layout,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
    covariance: CovarianceScale,
) -> Result<usize, CalibrateError> {
    let m = 2 * points.len() + horizon.len();
    let needed = match covariance {
        CovarianceScale::APosteriori => layout.n + 1,
        CovarianceScale::Given => layout.n,
    };
    if m < needed {
        return Err(CalibrateError::TooFewPoints { needed, given: m });
    }
    Ok(m)
}

/// Fails with [`CalibrateError::CoincidentPoints`] if two control points lie
/// within [`COINCIDENT_M`] of each other (ECEF metres, on `ell`) or two
/// horizon points within [`COINCIDENT_PX`] (pixels), reporting the pair a
/// pairwise loop would meet first (see the variant); indices count the control
/// points first, then the horizon points. `scratch` needs an entry per point
/// ([`CalibrateError::ScratchLength`] otherwise).
///
/// O(n log n) for n points and no allocation: the points are sorted by their
/// cell in a grid of `CELL_PER_TOL` tolerances a side; two points within
/// the tolerance lie in the same or neighbouring cells, so each point is
/// compared only with those of the cells around it. Points at least the
/// tolerance apart number at most ⌊162/π⌋ = 51 in a cell (their disjoint
/// balls of diameter one tolerance fit in a cube of 3 tolerances a side),
/// which bounds the comparisons however the points cluster.
pub fn check_coincident(
    ell: &Ellipsoid,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
    scratch: &mut [PointKey],
) -> Result<(), CalibrateError> {
    let needed = points.len() + horizon.len();
    if scratch.len() < needed {
        return Err(CalibrateError::ScratchLength { needed });
    }
    let ecef = |i: usize| points.get(i).map_or(DVec3::NAN, |cp| ell.to_ecef(cp.point));
    let pair = first_pair(points.len(), ecef, COINCIDENT_M, scratch, |a, b| {
        (a - b).length()
    });
    if let Some((first, second)) = pair {
        return Err(CalibrateError::CoincidentPoints { first, second });
    }
    let pixel = |i: usize| {
        horizon
            .get(i)
            .map_or(DVec3::NAN, |hp| DVec3::new(hp.u, hp.v, 0.0))
    };
    let pair = first_pair(horizon.len(), pixel, COINCIDENT_PX, scratch, |a, b| {
        hypot(a.x - b.x, a.y - b.y)
    });
    if let Some((i, j)) = pair {
        let base = points.len();
        return Err(CalibrateError::CoincidentPoints {
            first: base + i,
            second: base + j,
        });
    }
    Ok(())
}

/// The first (i, j), i < j, of the n positions `pos` with
/// `distance(pos(i), pos(j)) < tol` in the order of a pairwise loop over i
/// then j: the smallest i that has a partner (all its partners then have a
/// larger index, or a smaller one would have had a partner first) and its
/// smallest partner. `keys` holds at least n entries.
///
/// One pass over the runs of equal cells in sorted order. The nine columns
/// around a cell, (x + dx, y + dy, z − 1 ..= z + 1), are runs of the sorted
/// keys found by pointers that only move forward (translating the cell keeps
/// the lexicographic order). Within a cell the points are taken in index
/// order, each compared with all 27 cells, until the first that has a
/// partner or whose index is no smaller than the best found: so per cell at
/// most the points without a partner — at most 51 (see [`check_coincident`])
/// — and one with, each at most the whole neighbourhood, however the points
/// cluster.
fn first_pair(
    n: usize,
    pos: impl Fn(usize) -> DVec3,
    tol: f64,
    keys: &mut [PointKey],
    distance: impl Fn(DVec3, DVec3) -> f64,
) -> Option<(usize, usize)> {
    let keys = keys.get_mut(..n)?;
    let side = CELL_PER_TOL * tol;
    for (index, key) in keys.iter_mut().enumerate() {
        let p = pos(index);
        *key = PointKey {
            cell: cell_of(p, side),
            index,
            pos: p,
        };
    }
    keys.sort_unstable_by_key(|k| (k.cell, k.index));
    let keys = &*keys;
    let mut best: Option<(usize, usize)> = None;
    let mut lo = [0usize; 9];
    let mut hi = [0usize; 9];
    let mut start = 0;
    while let Some(first) = keys.get(start) {
        let c = first.cell;
        let len = keys
            .get(start..)
            .unwrap_or(&[])
            .iter()
            .take_while(|k| k.cell == c)
            .count();
        let cell = keys.get(start..start + len).unwrap_or(&[]);
        start += len;
        let mut columns: [&[PointKey]; 9] = [&[]; 9];
        for (t, ((l, h), col)) in lo.iter_mut().zip(&mut hi).zip(&mut columns).enumerate() {
            // t = 0..9 ↦ (dx, dy) = (t / 3 − 1, t % 3 − 1); cells are within
            // ±2⁵², so ±1 cannot overflow.
            let (dx, dy) = ((t / 3) as i64 - 1, (t % 3) as i64 - 1);
            let below = [c[0] + dx, c[1] + dy, c[2] - 1];
            let above = [c[0] + dx, c[1] + dy, c[2] + 1];
            while keys.get(*l).is_some_and(|k| k.cell < below) {
                *l += 1;
            }
            *h = (*h).max(*l);
            while keys.get(*h).is_some_and(|k| k.cell <= above) {
                *h += 1;
            }
            *col = keys.get(*l..*h).unwrap_or(&[]);
        }
        for p in cell {
            if best.is_some_and(|(i, _)| p.index >= i) {
                break;
            }
            let partner = columns
                .iter()
                .flat_map(|col| col.iter())
                .filter(|q| q.index != p.index && distance(p.pos, q.pos) < tol)
                .map(|q| q.index)
                .min();
            if let Some(j) = partner {
                best = Some((p.index, j));
                break;
            }
        }
    }
    best
}

/// The grid cell of `p`, cells `side` a side: each coordinate's quotient
/// truncated toward zero (the cells either side of zero merge into one two
/// cells wide, which only adds comparisons), clamped to ±[`CELL_LIMIT`].
fn cell_of(p: DVec3, side: f64) -> [i64; 3] {
    // Exact: the clamped quotient is an integer-valued float below 2⁵³ or is
    // truncated to one; NaN (no such point) casts to 0.
    #[allow(clippy::cast_possible_truncation)]
    let c = |x: f64| (x / side).clamp(-CELL_LIMIT, CELL_LIMIT) as i64;
    [c(p.x), c(p.y), c(p.z)]
}

/// Fails with [`CalibrateError::CollinearPoints`] when the position is free,
/// there is no horizon point, and every control point lies within
/// [`COLLINEAR_TOL`] × their spread of one line.
///
/// The line is found in two passes, O(n): a the point farthest from the first
/// point, b the point farthest from a; the line is a–b and the spread |a − b|
/// (at least half the largest distance between two points, and that largest
/// distance itself for points on or near a line, where a and b are its ends).
fn check_collinear(
    ell: &Ellipsoid,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
    free: Free,
) -> Result<(), CalibrateError> {
    if !(free.position && horizon.is_empty()) {
        return Ok(());
    }
    let ecef = |cp: &ControlPoint| ell.to_ecef(cp.point);
    let farthest = |from: DVec3| {
        points.iter().map(ecef).fold((0.0, from), |best, q| {
            let d = (q - from).length();
            if d > best.0 {
                (d, q)
            } else {
                best
            }
        })
    };
    let Some(first) = points.first() else {
        return Ok(());
    };
    let (_, p0) = farthest(ecef(first));
    let (spread, p1) = farthest(p0);
    let dir = (p1 - p0) / spread;
    let off_line = points
        .iter()
        .map(|cp| {
            let w = ecef(cp) - p0;
            (w - dir * w.dot(dir)).length()
        })
        .fold(0.0, f64::max);
    if off_line <= COLLINEAR_TOL * spread {
        return Err(CalibrateError::CollinearPoints);
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::indexing_slicing)] // test code may panic
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_and_flags_rank() {
        let mut a = [[0.0; MAX_PARAMS]; MAX_PARAMS];
        a[0] = [4.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        a[1] = [2.0, 3.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let l = cholesky(&a, 2, 1e-12).expect("positive definite");
        let x = cholesky_solve(&l, 2, &[2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((4.0 * x[0] + 2.0 * x[1] - 2.0).abs() < 1e-14);
        assert!((2.0 * x[0] + 3.0 * x[1] - 1.0).abs() < 1e-14);
        a[1] = [2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(cholesky(&a, 2, 1e-12).err(), Some(1));
    }
}
