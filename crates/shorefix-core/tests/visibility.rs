//! `Camera::surface_height_at`, `visible_pixel(_at)` and
//! `horizon_row_between`: the water under a latitude/longitude, what of it
//! the camera sees, and the horizon between sampled columns.

mod support;

use shorefix_core::*;

fn gdynia() -> Camera {
    Camera::new(&support::gdynia_config()).expect("valid")
}

/// The paper's plane (geocentric normal) through the target P_H.
fn plane() -> Camera {
    let mut c = support::gdynia_config();
    c.surface.model = SurfaceModel::Plane;
    c.surface.normal = Normal::Geocentric;
    Camera::new(&c).expect("valid")
}

/// The plane's height under (lat, lon) by bisection on the plane equation
/// (P(h) − P_H)·n = 0 over ±1 km around the surface height.
fn plane_height_by_bisection(cam: &Camera, lat: f64, lon: f64) -> f64 {
    let Surface::Plane { point, normal } = *cam.surface() else {
        panic!("a plane camera")
    };
    let side = |h: f64| (cam.ellipsoid().to_ecef(Geodetic::new(lat, lon, h)) - point).dot(normal);
    let (mut lo, mut hi) = (cam.surface_height() - 1e3, cam.surface_height() + 1e3);
    assert!(side(lo) < 0.0 && side(hi) > 0.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if side(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_ellipsoid_surface_is_at_its_height_everywhere() {
    let cam = gdynia();
    for (lat, lon) in [(54.5420, 18.5900), (54.6, 18.7), (-10.0, 170.0)] {
        assert_eq!(cam.surface_height_at(lat, lon), 31.4);
    }
}

#[test]
fn the_plane_height_is_where_the_vertical_meets_the_plane() {
    let cam = plane();
    // At P_H the plane is at the target's height.
    support::assert_near(
        "h at P_H",
        cam.surface_height_at(54.5420, 18.5900),
        31.4,
        1e-6,
    );
    // 1 km to 20 km out the plane rises above the curved ellipsoid.
    for (lat, lon) in [(54.545, 18.60), (54.60, 18.70), (54.70, 18.90)] {
        let h = cam.surface_height_at(lat, lon);
        let want = plane_height_by_bisection(&cam, lat, lon);
        support::assert_near("plane h", h, want, 1e-6);
        assert!(h > 31.4, "{h}");
    }
}

#[test]
fn a_located_water_point_is_visible_at_its_own_pixel() {
    for cam in [gdynia(), plane()] {
        for (u, v) in [
            (959.5, 539.5),
            (100.0, 900.0),
            (1800.0, 620.0),
            (960.0, 1070.0),
        ] {
            let fix = cam.locate(u, v).expect("water");
            let (px, dist) = cam
                .visible_pixel_at(fix.lat_deg, fix.lon_deg)
                .expect("visible");
            support::assert_near("u", px.u, u, 1e-6);
            support::assert_near("v", px.v, v, 1e-6);
            let again = cam.locate(px.u, px.v).expect("water");
            assert_eq!(dist, again.east_m.hypot(again.north_m));
            assert_eq!(cam.visible_pixel(fix.lat_deg, fix.lon_deg), Some(px));
        }
    }
}

#[test]
fn water_beyond_the_horizon_or_behind_the_camera_is_not_visible() {
    let cam = gdynia();
    // The target's direction, 41.6 m up: the horizon is ~23 km out.
    let t = cam.locate(959.5, 539.5).expect("target");
    let d = t.east_m.hypot(t.north_m);
    for (k, what) in [(100e3, "100 km out"), (-1e3, "1 km behind")] {
        let g = cam
            .surface_point(t.east_m / d * k, t.north_m / d * k)
            .expect("a point");
        assert_eq!(cam.visible_pixel(g.lat_deg, g.lon_deg), None, "{what}");
    }
    // Outside the image: 90° to the side, 1 km out.
    let g = cam
        .surface_point(t.north_m / d * 1e3, -t.east_m / d * 1e3)
        .expect("a point");
    assert_eq!(cam.visible_pixel(g.lat_deg, g.lon_deg), None, "to the side");
}

#[test]
fn the_horizon_between_samples_is_linear_and_falls_back_to_bisection() {
    let cam = gdynia();
    let samples: Vec<(u32, Option<f64>)> = (0..1920)
        .step_by(4)
        .map(|u| (u, cam.horizon_row(f64::from(u), 40)))
        .collect();
    assert!(samples.iter().all(|s| s.1.is_some()));
    let row = |u: u32| cam.horizon_row(f64::from(u), 40).expect("a horizon");
    // On a sample: the sample.
    assert_eq!(cam.horizon_row_between(&samples, 8, 40), Some(row(8)));
    // Between 8 and 12: a quarter and three quarters of the way.
    for (u, t) in [(9, 0.25), (11, 0.75)] {
        let want = row(8) + t * (row(12) - row(8));
        let got = cam.horizon_row_between(&samples, u, 40).expect("a row");
        support::assert_near("interpolated row", got, want, 1e-12);
    }
    // Past the last sample (1916), and with no samples: the column's own.
    assert_eq!(cam.horizon_row_between(&samples, 1919, 40), Some(row(1919)));
    assert_eq!(cam.horizon_row_between(&[], 500, 40), Some(row(500)));
    // A sample without a horizon on one side: the column's own.
    let mut holes = samples.clone();
    holes[3].1 = None; // column 12
    assert_eq!(cam.horizon_row_between(&holes, 9, 40), Some(row(9)));
}
