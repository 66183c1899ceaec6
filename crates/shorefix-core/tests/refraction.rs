//! Refraction against the textbook dip of the sea horizon: for a camera h
//! metres above the water, the horizon lies θ ≈ √(2h(1 − k)/R) below the
//! horizontal and at distance ≈ √(2hR/(1 − k)) (the "effective earth radius"
//! R/(1 − k); e.g. Bomford, *Geodesy*). A sanity check of the arc model, not an
//! authority: the formulas are first-order.

use shorefix_core::*;

fn camera(h: f64, k: f64) -> Camera {
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 2001,
            height: 20001,
            fx: 100_000.0,
            fy: 100_000.0,
            cx: 1000.0,
            cy: 10_000.0,
            skew: 0.0,
            distortion: Distortion::NONE,
        },
        pose: Pose {
            camera: Geodetic::new(54.5, 18.6, h),
            attitude: Attitude::Explicit {
                yaw_deg: 30.0,
                pitch_deg: 0.0,
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            height_m: Some(0.0),
            refraction: k,
            ..SurfaceConfig::default()
        },
    })
    .expect("valid")
}

/// The first row (v) below the horizon at the centre column, by bisection.
fn horizon_row(cam: &Camera) -> f64 {
    let (mut sky, mut sea) = (10_000.0, 20_000.0);
    assert!(cam.locate(1000.0, sky).is_err() && cam.locate(1000.0, sea).is_ok());
    for _ in 0..60 {
        let mid = 0.5 * (sky + sea);
        if cam.locate(1000.0, mid).is_ok() {
            sea = mid;
        } else {
            sky = mid;
        }
    }
    sea
}

#[test]
fn horizon_dip_and_distance_follow_the_effective_radius() {
    let r = Ellipsoid::WGS84.gaussian_radius(54.5f64.to_radians());
    for &(h, k) in &[(50.0, 0.0), (50.0, 0.13), (200.0, 0.13), (200.0, 0.5)] {
        let cam = camera(h, k);
        let v = horizon_row(&cam);
        let dip = ((v - 10_000.0) / 100_000.0).atan();
        let expected = (2.0 * h * (1.0 - k) / r).sqrt();
        assert!(
            (dip / expected - 1.0).abs() < 0.01,
            "h {h} k {k}: dip {dip} vs {expected}"
        );
        let fix = cam.locate(1000.0, v + 1e-6).expect("sea");
        let dist = (2.0 * h * r / (1.0 - k)).sqrt();
        assert!(
            (fix.range_m / dist - 1.0).abs() < 0.02,
            "h {h} k {k}: horizon at {} m vs {dist} m",
            fix.range_m
        );
    }
}

#[test]
fn refraction_pulls_a_pixel_closer() {
    // A fixed pixel below the horizon sees a nearer point with k > 0.
    let near = camera(50.0, 0.13)
        .locate(1000.0, 12_000.0)
        .expect("sea")
        .range_m;
    let straight = camera(50.0, 0.0)
        .locate(1000.0, 12_000.0)
        .expect("sea")
        .range_m;
    assert!(near < straight, "{near} vs {straight}");
}
