//! Where the water is and what of it the camera sees: the surface's height
//! under a latitude/longitude, whether a water point is in view (not behind
//! the horizon nor hidden by nearer water), and the horizon row between
//! sampled columns. What a preview or an overlay needs to draw on the image.
//!
//! Units: degrees (geodetic latitude, longitude), metres (ellipsoidal
//! heights, horizontal distances in the camera's ENU frame), pixels (u right,
//! v down, the top-left pixel's centre at (0, 0)).

use crate::camera::{Camera, Pixel};
use crate::ellipsoid::Geodetic;
use crate::math::{cos, hypot, rad};
use crate::surface::Surface;

/// Newton steps for the plane's height under a latitude/longitude
/// ([`Camera::surface_height_at`]): the height enters the plane equation
/// almost linearly (only the curvature of the vertical, ~1e-7 per km, is
/// left), so four steps reach the rounding floor.
pub const PLANE_HEIGHT_STEPS: usize = 4;
/// The radius (metres) that turns a latitude/longitude difference into
/// metres for [`Camera::visible_pixel_at`]'s test: the earth's mean radius;
/// its 0.3 % error only scales a tolerance.
pub const TEST_RADIUS_M: f64 = 6.371e6;
/// A water point is in view when `locate` of its pixel lands within this
/// many metres of it, plus [`VISIBLE_PER_RANGE`] of the range: `project` and
/// `locate` agree to far less (1 mm), while a point hidden behind the horizon
/// or by nearer water comes back kilometres short.
pub const VISIBLE_TOL_M: f64 = 0.5;
/// The part of the range (m/m) added to [`VISIBLE_TOL_M`].
pub const VISIBLE_PER_RANGE: f64 = 1e-3;

impl Camera {
    /// The water's ellipsoidal height (metres) under geodetic (`lat_deg`,
    /// `lon_deg`): the surface height for the `ellipsoid` model; for the
    /// `plane` model the height at which the ellipsoid normal through that
    /// latitude/longitude meets the plane, by Newton on (P(h) − P_H)·n = 0
    /// (dP/dh the normal), [`PLANE_HEIGHT_STEPS`] steps from the surface
    /// height.
    #[must_use]
    pub fn surface_height_at(&self, lat_deg: f64, lon_deg: f64) -> f64 {
        match *self.surface() {
            Surface::Ellipsoid { height_m } => height_m,
            Surface::Plane { point, normal } => {
                let ell = self.ellipsoid();
                let mut h = self.surface_height();
                for _ in 0..PLANE_HEIGHT_STEPS {
                    let p = ell.to_ecef(Geodetic::new(lat_deg, lon_deg, h));
                    let up = ell.to_ecef(Geodetic::new(lat_deg, lon_deg, h + 1.0)) - p;
                    h -= (p - point).dot(normal) / up.dot(normal);
                }
                h
            }
        }
    }

    /// The pixel that sees the water point under (`lat_deg`, `lon_deg`)
    /// (at [`Camera::surface_height_at`]), or `None` when the camera does not
    /// see it: behind the camera, outside the image, or hidden — `locate` of
    /// the pixel finds nearer water (the point is beyond the horizon).
    #[must_use]
    pub fn visible_pixel(&self, lat_deg: f64, lon_deg: f64) -> Option<Pixel> {
        self.visible_pixel_at(lat_deg, lon_deg).map(|(px, _)| px)
    }

    /// [`Camera::visible_pixel`], and the horizontal distance (metres) of the
    /// water `locate` finds at that pixel from the frame's origin (the
    /// camera's nadir on the water): hypot(east, north) of the fix.
    ///
    /// Visible means: `project` gives a pixel inside the image and `locate`
    /// of that pixel lands within 0.5 m + 0.1 % of the range of the point
    /// ([`VISIBLE_TOL_M`], [`VISIBLE_PER_RANGE`]; the distance measured on a
    /// sphere of the earth's mean radius). A longitude is compared as given:
    /// pass it in (−180, 180].
    #[must_use]
    pub fn visible_pixel_at(&self, lat_deg: f64, lon_deg: f64) -> Option<(Pixel, f64)> {
        let h = self.surface_height_at(lat_deg, lon_deg);
        let px = self.project(lat_deg, lon_deg, h).ok()?;
        let fix = self.locate(px.u, px.v).ok()?;
        let d_north = rad(fix.lat_deg - lat_deg) * TEST_RADIUS_M;
        let d_east = rad(fix.lon_deg - lon_deg) * TEST_RADIUS_M * cos(rad(lat_deg));
        let near = hypot(d_north, d_east) < VISIBLE_TOL_M + VISIBLE_PER_RANGE * fix.range_m;
        near.then_some((px, hypot(fix.east_m, fix.north_m)))
    }

    /// The sea horizon's row (pixels) at integer column `u`, from `samples`:
    /// (column, [`Camera::horizon_row`] of that column) sorted by column, as
    /// sampled every few columns. Linear between the two samples around `u`
    /// when both have a horizon; the sample itself at a sampled column;
    /// otherwise (no sample on one side, or one side without a horizon)
    /// [`Camera::horizon_row`] of `u` with `steps` bisections.
    #[must_use]
    pub fn horizon_row_between(
        &self,
        samples: &[(u32, Option<f64>)],
        u: u32,
        steps: u32,
    ) -> Option<f64> {
        let i = samples.partition_point(|&(c, _)| c <= u);
        let sample = |j: usize| {
            let &(c, row) = samples.get(j)?;
            Some((f64::from(c), row?))
        };
        let right = sample(i);
        let left = i.checked_sub(1).and_then(sample);
        let x = f64::from(u);
        match (left, right) {
            (Some(a), Some(b)) => Some(a.1 + (b.1 - a.1) * (x - a.0) / (b.0 - a.0)),
            (Some(a), None) if a.0 == x => Some(a.1),
            _ => self.horizon_row(x, steps),
        }
    }
}
