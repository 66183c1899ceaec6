//! Positions through a [`Crs`]: (x, y, z) ⇄ latitude, longitude,
//! ellipsoidal height on its geographic base, and the meridian convergence.

use crate::crs::{Crs, Horizontal};
use crate::{cirn_to_yaw_pitch_roll, Cirn, CrsPoint, GeoError, Geodetic, YawPitchRoll};

/// A grid point must come back from its latitude and longitude to within
/// this many CRS units (0.1 mm for metres) — else PROJ's inverse gave a
/// number for a point outside the projection's domain.
const ROUND_TRIP_UNITS: f64 = 1e-4;

/// A geodetic point must come back from its grid point to within this many
/// degrees of arc (about 1 mm).
const ROUND_TRIP_DEG: f64 = 1e-8;

/// The half-step along the meridian, degrees of latitude (about 55 m), that
/// sizes the grid step of [`Crs::convergence_deg`].
const CONVERGENCE_STEP_DEG: f64 = 5e-4;

/// A longitude difference in (−180, 180] degrees.
fn lon_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

impl Crs {
    /// PROJ's (x, y) → (lon, lat), checked to come back (the point is in
    /// the projection's domain) and to be a latitude.
    fn grid_to_lon_lat(&self, x: f64, y: f64) -> Result<(f64, f64), String> {
        let [lon, lat, _] = self.to_base.trans(&self.ctx, true, [x, y, 0.0])?;
        if !(-90.0..=90.0).contains(&lat) {
            return Err(format!("PROJ gives latitude {lat}"));
        }
        let [bx, by, _] = self.to_base.trans(&self.ctx, false, [lon, lat, 0.0])?;
        let miss = (bx - x).hypot(by - y);
        if !(miss <= ROUND_TRIP_UNITS) {
            return Err(format!(
                "PROJ's inverse does not come back to it (off by {miss:.3e} units)"
            ));
        }
        Ok((lon, lat))
    }

    /// PROJ's (lon, lat) → (x, y), checked to come back.
    fn lon_lat_to_grid(&self, lon: f64, lat: f64) -> Result<(f64, f64), String> {
        let [x, y, _] = self.to_base.trans(&self.ctx, false, [lon, lat, 0.0])?;
        let [blon, blat, _] = self.to_base.trans(&self.ctx, true, [x, y, 0.0])?;
        let miss = (blat - lat)
            .abs()
            .max(lon_diff(blon, lon).abs() * lat.to_radians().cos());
        if !(miss <= ROUND_TRIP_DEG) {
            return Err(format!(
                "PROJ's projection does not come back to it (off by {miss:.3e} degrees)"
            ));
        }
        Ok((x, y))
    }

    /// (x, y, z) in the CRS to latitude, longitude and ellipsoidal height
    /// on its geographic base: x, y un-projected by PROJ (no datum shift),
    /// z taken through the vertical CRS's geoid model (h = H + N) or, with
    /// no vertical CRS, as h itself.
    pub fn to_geodetic(&self, p: CrsPoint) -> Result<Geodetic, GeoError> {
        if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
            return Err(
                self.point_err(format!("({}, {}, {}) is not a finite point", p.x, p.y, p.z))
            );
        }
        let (lon, lat) = self.grid_to_lon_lat(p.x, p.y).map_err(|r| {
            self.point_err(format!(
                "({}, {}) is outside the projection's domain: {r}",
                p.x, p.y
            ))
        })?;
        let h = match &self.vertical {
            None => p.z,
            Some(v) => v.convert(
                &self.ctx,
                &self.definition,
                &self.search_path,
                (lon, lat),
                p.z,
                true,
            )?,
        };
        Ok(Geodetic {
            lat_deg: lat,
            lon_deg: lon,
            h_m: h,
        })
    }

    /// Latitude, longitude and ellipsoidal height on the CRS's geographic
    /// base to (x, y, z) in the CRS (the inverse of [`Crs::to_geodetic`]).
    pub fn from_geodetic(&self, g: Geodetic) -> Result<CrsPoint, GeoError> {
        if !(g.lat_deg.is_finite()
            && g.lon_deg.is_finite()
            && g.h_m.is_finite()
            && (-90.0..=90.0).contains(&g.lat_deg))
        {
            return Err(self.point_err(format!(
                "latitude {}, longitude {}, height {} is not a geodetic point",
                g.lat_deg, g.lon_deg, g.h_m
            )));
        }
        let (x, y) = self.lon_lat_to_grid(g.lon_deg, g.lat_deg).map_err(|r| {
            self.point_err(format!(
                "latitude {}, longitude {} is outside the projection's domain: {r}",
                g.lat_deg, g.lon_deg
            ))
        })?;
        let z = match &self.vertical {
            None => g.h_m,
            Some(v) => v.convert(
                &self.ctx,
                &self.definition,
                &self.search_path,
                (g.lon_deg, g.lat_deg),
                g.h_m,
                false,
            )?,
        };
        Ok(CrsPoint { x, y, z })
    }

    /// The meridian convergence γ at (lat, lon) degrees: the true azimuth of
    /// grid north (the CRS's +y axis), degrees clockwise from true north;
    /// positive east of the central meridian in the northern hemisphere for
    /// a transverse Mercator or conic projection. 0 for a geographic CRS.
    ///
    /// From PROJ's inverse at the two grid points (x, y ± d) around the
    /// point, d about 55 m: with Δφ, Δλ their latitude and longitude
    /// differences (radians), M = a(1 − e²)/W³ and N = a/W the meridian and
    /// prime-vertical radii (W² = 1 − e² sin²φ),
    /// tan γ = N cos φ Δλ / (M Δφ) — the azimuth of the grid line's
    /// tangent on the ellipsoid, for any projection and any units.
    pub fn convergence_deg(&self, lat_deg: f64, lon_deg: f64) -> Result<f64, GeoError> {
        if !(lat_deg.is_finite() && lon_deg.is_finite() && (-90.0..=90.0).contains(&lat_deg)) {
            return Err(self.point_err(format!(
                "latitude {lat_deg}, longitude {lon_deg} is not a geodetic point"
            )));
        }
        if self.horizontal == Horizontal::Geographic {
            return Ok(0.0);
        }
        let err = |r: String| {
            self.point_err(format!(
                "latitude {lat_deg}, longitude {lon_deg}: no meridian convergence: {r}"
            ))
        };
        let south = (lat_deg - CONVERGENCE_STEP_DEG).max(-90.0);
        let north = (lat_deg + CONVERGENCE_STEP_DEG).min(90.0);
        let (x, y) = self.lon_lat_to_grid(lon_deg, lat_deg).map_err(err)?;
        let (xs, ys) = self.lon_lat_to_grid(lon_deg, south).map_err(err)?;
        let (xn, yn) = self.lon_lat_to_grid(lon_deg, north).map_err(err)?;
        let d = (xn - xs).hypot(yn - ys) / 2.0;
        let (lon_p, lat_p) = self.grid_to_lon_lat(x, y + d).map_err(err)?;
        let (lon_m, lat_m) = self.grid_to_lon_lat(x, y - d).map_err(err)?;
        let d_lat = (lat_p - lat_m).to_radians();
        let d_lon = lon_diff(lon_p, lon_m).to_radians();
        let f = if self.ellipsoid.inv_f == 0.0 {
            0.0
        } else {
            1.0 / self.ellipsoid.inv_f
        };
        let e2 = f * (2.0 - f);
        let phi = lat_deg.to_radians();
        let w2 = 1.0 - e2 * phi.sin().powi(2);
        // N cos φ / M = cos φ W² / (1 − e²).
        let east = phi.cos() * w2 / (1.0 - e2) * d_lon;
        let gamma = east.atan2(d_lat).to_degrees();
        if gamma.is_finite() {
            Ok(gamma)
        } else {
            Err(err("no finite angle".to_string()))
        }
    }

    /// CIRN azimuth/tilt/swing of a camera at `camera` (in this CRS) to
    /// yaw/pitch/roll, with γ at the camera ([`cirn_to_yaw_pitch_roll`]).
    pub fn cirn_to_yaw_pitch_roll(
        &self,
        camera: CrsPoint,
        c: Cirn,
    ) -> Result<YawPitchRoll, GeoError> {
        let g = self.to_geodetic(camera)?;
        let gamma = self.convergence_deg(g.lat_deg, g.lon_deg)?;
        cirn_to_yaw_pitch_roll(c, gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::lon_diff;

    #[test]
    fn longitude_differences() {
        assert_eq!(lon_diff(179.0, -179.0), -2.0);
        assert_eq!(lon_diff(-179.0, 179.0), 2.0);
        assert_eq!(lon_diff(10.0, 10.0), 0.0);
    }
}
