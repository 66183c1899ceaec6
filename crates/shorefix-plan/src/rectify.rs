//! Cells to pixels: each cell's water point projected into every camera,
//! sampled bilinearly, merged with weights that fall to 0 at each frame's
//! edge.
//!
//! ## Per cell, per camera
//!
//! 1. The cell's water point P: its centre's latitude/longitude and, with
//!    `--z`, the height that z has in the CRS's vertical (h = H + N); without
//!    it, the camera's own water surface under that latitude/longitude
//!    ([`Camera::surface_height_at`]: the plane or the ellipsoid).
//! 2. P → (u, v) by [`Camera::project`] (the inverse with the lens's
//!    distortion and refraction). The camera takes no part when P is behind
//!    it, when (u, v) is outside its frame (u in [−½, W − ½), v in
//!    [−½, H − ½)), or when P is beyond its sea horizon ([`beyond_horizon`]).
//! 3. The frame sampled bilinearly at (u, v) ([`Frame::bilinear`]).
//!
//! ## Merging
//!
//! A camera's weight at (u, v) is w = s(min(d / F, 1)), d the distance in
//! pixels from (u, v) to the nearest edge of its frame, F = a tenth of the
//! frame's smaller side ([`FEATHER`]) and s(t) = 3t² − 2t³ (smoothstep: 0 at
//! the edge, 1 from F inwards, with no step in value or slope). A cell's
//! value is Σ wₖ Iₖ / Σ wₖ over the cameras that see it, rounded to the
//! nearest sample value; its alpha is the depth's maximum where Σ wₖ > 0,
//! else 0 (and its samples 0). This is CIRN's idea of seam blending — each
//! camera fades out towards the edge of its frame, where its lens is worst
//! and the next camera takes over — with a weight that is continuous, so a
//! uniform scene gives a uniform plan view and a seam has no step.

use shorefix_core::{Camera, Geodetic};

use crate::frame::{Format, Frame};
use crate::grid::Grid;

/// The feather F as a part of a frame's smaller side.
pub const FEATHER: f64 = 0.1;

/// One camera and its frame.
#[derive(Clone, Debug)]
pub struct View {
    /// The camera.
    pub camera: Camera,
    /// Its frame, of the camera's width and height.
    pub frame: Frame,
}

impl View {
    /// A view; `Err` when the frame's size is not the camera's.
    pub fn new(camera: Camera, frame: Frame) -> Result<Self, String> {
        let lens = camera.lens();
        if (frame.width, frame.height) != (lens.width as usize, lens.height as usize) {
            return Err(format!(
                "the frame is {} x {} pixels, its camera {} x {}",
                frame.width, frame.height, lens.width, lens.height
            ));
        }
        Ok(Self { camera, frame })
    }
}

/// A cell's water point: latitude, longitude (degrees) and, when `--z`
/// gave it, its ellipsoidal height (metres); `None`: each camera's surface.
pub type CellPoint = (f64, f64, Option<f64>);

/// The merged plan view: one band per channel and the alpha band, each
/// `grid.cols × grid.rows` samples, row by row from the north.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The frames' channels and depth.
    pub format: Format,
    /// The colour bands.
    pub bands: Vec<Vec<u16>>,
    /// The alpha band: the depth's maximum where a camera sees the cell.
    pub alpha: Vec<u16>,
}

/// Whether the water point (`lat_deg`, `lon_deg`, `h_m`) is beyond the sea
/// horizon of `camera`. The line of sight is taken as a straight chord over
/// a sphere of curvature 1/R − κ (R the Gaussian radius at the point,
/// κ = k/R refraction's curvature, [`Camera::kappa`]: the ray bends down as
/// much as the earth under a straight ray is flattened), the camera at its
/// height above the point's water h_C − h, the point at the horizontal
/// distance s from the camera (across the camera's up). The point is beyond
/// the horizon when that chord passes below the sphere before reaching it:
/// with s_h = √(2 r (h_C − h)) the horizon's distance (r the sphere's
/// radius), when s > s_h (to second order).
#[must_use]
pub fn beyond_horizon(camera: &Camera, lat_deg: f64, lon_deg: f64, h_m: f64) -> bool {
    let ell = camera.ellipsoid();
    let c = camera.centre();
    let p = ell.to_ecef(Geodetic::new(lat_deg, lon_deg, h_m));
    let height = ell.to_geodetic(c).h_m - h_m;
    let curvature = 1.0 / ell.gaussian_radius(lat_deg.to_radians()) - camera.kappa();
    if !(curvature > 0.0 && height > 0.0) {
        return false;
    }
    let r = 1.0 / curvature;
    let d = p - c;
    let up = camera.up();
    let s = (d - up * d.dot(up)).length();
    // In the plane of the sphere's centre, the camera and the point.
    let theta = s / r;
    let (cx, cy) = (r + height, 0.0);
    let (px, py) = (r * theta.cos(), r * theta.sin());
    let (dx, dy) = (px - cx, py - cy);
    let t = -(cx * dx + cy * dy) / (dx * dx + dy * dy);
    if !(t > 0.0 && t < 1.0) {
        return false;
    }
    (cx + t * dx).hypot(cy + t * dy) < r - 1e-6
}

/// The pixel of `camera` that sees the cell's water point and its merging
/// weight, or `None` when the camera does not see it.
fn look(view: &View, (lat, lon, h): CellPoint) -> Option<(f64, f64, f64)> {
    let cam = &view.camera;
    let h = h.unwrap_or_else(|| cam.surface_height_at(lat, lon));
    let px = cam.project(lat, lon, h).ok()?;
    let (w, hh) = (view.frame.width as f64, view.frame.height as f64);
    let d = (px.u + 0.5)
        .min(w - 0.5 - px.u)
        .min(px.v + 0.5)
        .min(hh - 0.5 - px.v);
    if !(d > 0.0) {
        return None;
    }
    if beyond_horizon(cam, lat, lon, h) {
        return None;
    }
    let t = (d / (FEATHER * w.min(hh))).min(1.0);
    Some((px.u, px.v, t * t * (3.0 - 2.0 * t)))
}

/// Merges the views into one row of cells (`points` that row's cells).
fn merge_row(views: &[View], points: &[CellPoint], format: Format, out: &mut [Vec<u16>]) {
    let ch = format.channels;
    let max = format.max_value();
    let mut sum = vec![0.0f64; ch];
    for (i, &p) in points.iter().enumerate() {
        sum.iter_mut().for_each(|s| *s = 0.0);
        let mut weight = 0.0;
        for view in views {
            if let Some((u, v, w)) = look(view, p) {
                for (c, s) in sum.iter_mut().enumerate() {
                    *s += w * f64::from(view.frame.bilinear(u, v, c));
                }
                weight += w;
            }
        }
        if weight > 0.0 {
            for (c, s) in sum.iter().enumerate() {
                out[c][i] = (s / weight).round().clamp(0.0, f64::from(max)) as u16;
            }
            out[ch][i] = max as u16;
        }
    }
}

/// The plan view of `views` on `grid`, `points` the cells' water points
/// row by row from the north ([`Grid::centre`] through the CRS). `Err` when
/// there is no view, the views' frames differ in channels or depth, or
/// `points` is not one per cell. Rows are spread over `threads` threads.
pub fn rectify(
    grid: &Grid,
    points: &[CellPoint],
    views: &[View],
    threads: usize,
) -> Result<Plan, String> {
    let first = views.first().ok_or("no camera to rectify")?;
    let format = first.frame.format;
    if let Some(v) = views.iter().find(|v| v.frame.format != format) {
        return Err(format!(
            "frames of a plan view must share channels and depth: {} and {}",
            format.describe(),
            v.frame.format.describe()
        ));
    }
    if points.len() != grid.cells() {
        return Err(format!(
            "{} water points for {} cells",
            points.len(),
            grid.cells()
        ));
    }
    let (cols, rows, ch) = (grid.cols, grid.rows, format.channels);
    // Per row: ch colour rows and the alpha row.
    let mut out: Vec<Vec<Vec<u16>>> = (0..rows).map(|_| vec![vec![0; cols]; ch + 1]).collect();
    let per = rows.div_ceil(threads.max(1)).max(1);
    std::thread::scope(|s| {
        for (k, chunk) in out.chunks_mut(per).enumerate() {
            s.spawn(move || {
                for (r, row) in chunk.iter_mut().enumerate() {
                    let j = k * per + r;
                    merge_row(views, &points[j * cols..(j + 1) * cols], format, row);
                }
            });
        }
    });
    let mut bands = vec![Vec::with_capacity(grid.cells()); ch + 1];
    for row in out {
        for (b, r) in bands.iter_mut().zip(row) {
            b.extend(r);
        }
    }
    let alpha = bands.pop().unwrap_or_default();
    Ok(Plan {
        format,
        bands,
        alpha,
    })
}
