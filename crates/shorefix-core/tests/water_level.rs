//! Water-level sensitivity: ∂(east, north)/∂level from `locate`
//! against a central finite difference of locate with the surface raised and
//! lowered, within 1 %.

use shorefix_core::*;

fn camera(model: SurfaceModel, k: f64, height: f64, explicit: bool) -> Camera {
    let attitude = if explicit {
        Attitude::Explicit {
            yaw_deg: 215.0,
            pitch_deg: -4.5,
            roll_deg: 0.3,
        }
    } else {
        Attitude::TwoPoint {
            target: Geodetic::new(54.5420, 18.5900, 31.4),
            roll_deg: 0.0,
        }
    };
    let normal = if model == SurfaceModel::Plane {
        Normal::Geocentric
    } else {
        Normal::Geodetic
    };
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2200.0,
            fy: 2203.0,
            cx: 961.0,
            cy: 538.0,
            skew: 0.0,
            distortion: Distortion([-0.12, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude,
        },
        surface: SurfaceConfig {
            model,
            height_m: Some(height),
            normal,
            refraction: k,
        },
    })
    .expect("valid")
}

#[test]
fn sensitivity_matches_a_central_difference() {
    let delta = 0.01;
    let mut checked = 0;
    for (model, k, explicit) in [
        (SurfaceModel::Ellipsoid, 0.0, false),
        (SurfaceModel::Ellipsoid, 0.13, false),
        (SurfaceModel::Ellipsoid, 0.13, true),
        (SurfaceModel::Plane, 0.0, false),
    ] {
        let h = 31.4;
        let (mid, lo, hi) = (
            camera(model, k, h, explicit),
            camera(model, k, h - delta, explicit),
            camera(model, k, h + delta, explicit),
        );
        for v in [560.5, 700.0, 900.25, 1079.0] {
            for u in [0.0, 512.5, 960.0, 1919.0] {
                let (Ok(f), Ok(a), Ok(b)) = (mid.locate(u, v), lo.locate(u, v), hi.locate(u, v))
                else {
                    continue;
                };
                let de = (b.east_m - a.east_m) / (2.0 * delta);
                let dn = (b.north_m - a.north_m) / (2.0 * delta);
                let scale = de.hypot(dn);
                let err = (f.d_east_d_level - de).hypot(f.d_north_d_level - dn);
                assert!(
                    err <= 0.01 * scale,
                    "{model:?} k {k} ({u}, {v}): analytic ({}, {}) vs difference ({de}, {dn})",
                    f.d_east_d_level,
                    f.d_north_d_level
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 40, "only {checked} pixels checked");
}

#[test]
fn one_metre_of_tide_far_out_costs_hundreds_of_metres() {
    // README: from 50 m up, a 1 m level error moves a fix 10 km out by ~230 m.
    let cam = Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 2001,
            height: 2001,
            fx: 20_000.0,
            fy: 20_000.0,
            cx: 1000.0,
            cy: 1000.0,
            skew: 0.0,
            distortion: Distortion::NONE,
        },
        pose: Pose {
            camera: Geodetic::new(54.5, 18.6, 50.0),
            attitude: Attitude::Explicit {
                yaw_deg: 0.0,
                pitch_deg: -0.2,
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            height_m: Some(0.0),
            ..SurfaceConfig::default()
        },
    })
    .expect("valid");
    // The row whose ray meets the water 10 km out.
    let (mut near, mut far) = (2000.0, 1000.0);
    for _ in 0..60 {
        let mid = 0.5 * (near + far);
        match cam.locate(1000.0, mid) {
            Ok(f) if f.north_m < 10_000.0 => near = mid,
            _ => far = mid,
        }
    }
    let f = cam.locate(1000.0, near).expect("sea");
    let per_metre = f.d_east_d_level.hypot(f.d_north_d_level);
    assert!(
        (200.0..260.0).contains(&per_metre),
        "{per_metre} m per m at {} m",
        f.north_m
    );
}
