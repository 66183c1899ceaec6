//! Ray–ellipsoid crossings against pymap3d's `lookAtSpheroid` (h = 0, k = 0)
//! and its `geodetic2enu` (tests/data/look_spheroid.csv).

mod support;

use shorefix_core::*;
use support::{assert_near, vectors};

/// Positions within 1 mm of the authority (pymap3d itself is
/// within 0.6 µm of a 50-digit solution on these rows, tests/data/README.md).
const POS_TOL_M: f64 = 1e-3;

#[test]
fn principal_ray_meets_wgs84_where_pymap3d_says() {
    let rows = vectors("look_spheroid.csv");
    let mut worst = 0.0f64;
    for r in &rows {
        let config = CameraConfig {
            ellipsoid: Ellipsoid::WGS84,
            lens: Lens {
                width: 1001,
                height: 801,
                fx: 1234.5,
                fy: 1230.25,
                cx: 500.0,
                cy: 400.0,
                skew: 0.0,
                distortion: Distortion::NONE,
            },
            pose: Pose {
                camera: Geodetic::new(r.f("lat0"), r.f("lon0"), r.f("h0")),
                attitude: Attitude::Explicit {
                    yaw_deg: r.f("az"),
                    pitch_deg: r.f("tilt") - 90.0,
                    roll_deg: 0.0,
                },
            },
            surface: SurfaceConfig {
                height_m: Some(0.0),
                ..SurfaceConfig::default()
            },
        };
        let cam = Camera::new(&config).expect("valid camera");
        let fix = cam
            .locate(500.0, 400.0)
            .unwrap_or_else(|e| panic!("{e} at {:?}", r.0));
        let e = Ellipsoid::WGS84;
        let got = e.to_ecef(Geodetic::new(fix.lat_deg, fix.lon_deg, fix.h_m));
        let want = e.to_ecef(Geodetic::new(r.f("lat"), r.f("lon"), 0.0));
        let err = (got - want).length();
        worst = worst.max(err);
        assert!(err <= POS_TOL_M, "{:?}: position off by {err:.3e} m", r.0);
        assert_near("h", fix.h_m, 0.0, 1e-6);
        assert_near("range", fix.range_m, r.f("srange"), POS_TOL_M);
        assert_near("east", fix.east_m, r.f("east"), POS_TOL_M);
        assert_near("north", fix.north_m, r.f("north"), POS_TOL_M);
    }
    eprintln!(
        "{} rows, worst position error vs pymap3d {worst:.3e} m",
        rows.len()
    );
}
