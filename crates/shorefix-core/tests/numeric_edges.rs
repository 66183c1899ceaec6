//! Numerical edges: refraction close to the sea's own curvature, ECEF points
//! far out and at the centre, and the round trip's bound as a function of
//! the camera's height above the water.

mod support;

use shorefix_core::camera::{REFRACTION_MAX, ROUND_TRIP_FLOOR_M};
use shorefix_core::ellipsoid::ECEF_MAX_M;
use shorefix_core::*;

/// An explicit-pose 1920 × 1080 camera `dh` metres above water at 31.4 m.
fn camera(
    ell: Ellipsoid,
    lat: f64,
    yaw: f64,
    dh: f64,
    pitch: f64,
    k: f64,
) -> Result<Camera, ConfigError> {
    Camera::new(&CameraConfig {
        ellipsoid: ell,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2200.0,
            fy: 2203.0,
            cx: 959.5,
            cy: 539.5,
            skew: 0.0,
            distortion: Distortion::NONE,
        },
        pose: Pose {
            camera: Geodetic::new(lat, 18.563, 31.4 + dh),
            attitude: Attitude::Explicit {
                yaw_deg: yaw,
                pitch_deg: pitch,
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            height_m: Some(31.4),
            refraction: k,
            ..SurfaceConfig::default()
        },
    })
}

#[track_caller]
fn refused_k(r: Result<Camera, ConfigError>, kind: ConfigErrorKind) {
    let e = r.expect_err("accepted");
    assert_eq!((e.field, e.kind), ("surface.refraction", kind), "{e}");
    assert!(
        e.to_string().starts_with("surface.refraction: must be"),
        "{e}"
    );
}

/// The reproduction's camera (k = 0.9999: `no_convergence` and
/// `above_horizon` between water pixels, e.g. (1676, 588)) and k = 0.999
/// (holes 1000 km out) are refused, naming the key.
#[test]
fn refraction_where_holes_appeared_is_refused() {
    for k in [0.999, 0.9999, 0.9001] {
        refused_k(
            camera(Ellipsoid::WGS84, 54.533, 63.0, 41.6, -1.2, k),
            ConfigErrorKind::OutOfRange("in [0, 0.9]"),
        );
    }
    // A custom ellipsoid flatter than the earth: holes at k = 0.9 with
    // f = 0.1 (the ray bent as much as the sea east-west at the equator).
    let flat = Ellipsoid::new(6_378_137.0, 10.0).expect("valid ellipsoid");
    refused_k(
        camera(flat, 0.0, 90.0, 50.0, -1.0, 0.9),
        ConfigErrorKind::RefractionAboveFlatteningBound,
    );
    camera(flat, 0.0, 90.0, 50.0, -1.0, 0.84).expect("k = 0.84 with f = 0.1");
    camera(Ellipsoid::WGS84, 0.0, 90.0, 50.0, -1.0, REFRACTION_MAX).expect("k = 0.9");
}

/// Every pixel of every 32nd column, row by row, by `locate` and by the
/// map walk's `locate_lanes_local`: no pixel without water below one with
/// water, both agree on which pixels see water, and the water pixels
/// round-trip. Returns the number of water pixels.
fn scan_column_holes(cam: &Camera) -> usize {
    let (w, h) = (1920, 1080);
    let mut water = 0;
    for u in (0..w).step_by(32) {
        let u = f64::from(u);
        let mut hints = [ScanHint::default(); LANES];
        let mut seen_water = false;
        for v0 in (0..h).step_by(LANES) {
            let vs: [f64; LANES] = core::array::from_fn(|j| f64::from(v0) + j as f64);
            let lanes = cam.locate_lanes_local([u; LANES], vs, &mut hints);
            for (v, lane) in vs.into_iter().zip(lanes) {
                let r = cam.locate(u, v);
                assert_eq!(r.is_ok(), lane.is_ok(), "({u}, {v}): {r:?} vs {lane:?}");
                match r {
                    Ok(fix) => {
                        seen_water = true;
                        water += 1;
                        let px = cam
                            .project(fix.lat_deg, fix.lon_deg, fix.h_m)
                            .expect("projects");
                        let err = (px.u - u).hypot(px.v - v);
                        assert!(err <= cam.round_trip_tol_px(), "({u}, {v}): {err} px");
                    }
                    Err(e) => assert!(!seen_water, "hole at ({u}, {v}): {e}"),
                }
            }
        }
    }
    water
}

/// At the largest k allowed, cameras 5 m to 500 m up, pitched from well below
/// to above the horizon, at the equator looking east (where the ray comes
/// closest to the sea's curvature) and at 54.5° N: no hole.
#[test]
fn dense_scan_at_the_largest_refraction_has_no_hole() {
    let r = 6.371e6;
    for (lat, yaw) in [(0.0, 90.0), (54.533, 63.0)] {
        for dh in [5.0, 50.0, 500.0] {
            let dip = (2.0 * dh * (1.0 - REFRACTION_MAX) / r).sqrt().to_degrees();
            for pitch in [-10.0, -dip, -dip + 0.3, 3.0] {
                let cam =
                    camera(Ellipsoid::WGS84, lat, yaw, dh, pitch, REFRACTION_MAX).expect("valid");
                let water = scan_column_holes(&cam);
                assert!(
                    water > 1000,
                    "lat {lat} dh {dh} pitch {pitch}: {water} water pixels"
                );
            }
        }
    }
    // The flattest custom ellipsoid's largest k.
    let flat = Ellipsoid::new(6_378_137.0, 10.0).expect("valid ellipsoid");
    let cam = camera(flat, 0.0, 90.0, 50.0, -0.2, 0.84).expect("valid");
    assert!(scan_column_holes(&cam) > 1000);
}

/// The geodetic latitude of ECEF `p` by bisection on the meridian-plane
/// condition that p − foot(φ) is along the normal at φ:
/// ρ sin φ − z cos φ − e² N(φ) sin φ cos φ = 0, and h from that φ. A
/// reference computed differently from the core's Bowring iteration.
fn bisection_reference(e: &Ellipsoid, p: DVec3) -> (f64, f64) {
    let (a, e2) = (e.a(), e.e2());
    let rho = p.x.hypot(p.y);
    let g = |phi: f64| {
        let (s, c) = phi.sin_cos();
        let n = a / (1.0 - e2 * s * s).sqrt();
        rho * s - p.z * c - e2 * n * s * c
    };
    let (mut lo, mut hi) = (-std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let phi = 0.5 * (lo + hi);
    let (s, c) = phi.sin_cos();
    (
        phi.to_degrees(),
        rho * c + p.z * s - a * (1.0 - e2 * s * s).sqrt(),
    )
}

#[test]
fn ecef_far_out_is_right_up_to_the_bound_and_refused_beyond() {
    let e = Ellipsoid::WGS84;
    for r in [1e7, 1e9, 1e11, ECEF_MAX_M] {
        for (x, y, z) in [(0.6, 0.48, 0.64), (-0.3, 0.1, -0.948), (1.0, 0.0, 0.0)] {
            let p = DVec3::new(x, y, z) * r;
            let got = e.try_to_geodetic(p).expect("within the bound");
            let (lat, h) = bisection_reference(&e, p);
            // 1e-13 degrees is 0.1 mm per 1e6 m of distance.
            support::assert_near("lat", got.lat_deg, lat, 1e-13);
            support::assert_near("h", got.h_m, h, 4e-16 * r);
            let back = e.to_ecef(got);
            support::assert_near("|back - p|", (back - p).length(), 0.0, 1e-15 * r);
        }
    }
    for p in [
        DVec3::new(1e155, 5e154, 3e154),
        DVec3::new(1.0001e12, 0.0, 0.0),
        DVec3::new(0.0, 0.0, -2e12),
        DVec3::new(f64::MAX, 0.0, 0.0),
        DVec3::new(f64::NAN, 0.0, 0.0),
        DVec3::new(0.0, f64::INFINITY, 0.0),
        DVec3::new(0.0, 0.0, f64::NEG_INFINITY),
    ] {
        assert_eq!(e.try_to_geodetic(p), None, "{p}");
        assert_eq!(e.try_bowring_1976(p), None, "{p}");
    }
}

#[test]
fn ecef_at_and_near_the_centre_is_finite_and_right() {
    let e = Ellipsoid::WGS84;
    for p in [
        DVec3::ZERO,
        DVec3::new(1e-200, 1e-200, 1e-200),
        DVec3::new(5e-324, 0.0, -5e-324),
        DVec3::new(1e-160, 0.0, 1e-160),
        DVec3::new(-1e-101, 3e-101, 0.0),
        DVec3::new(1e-90, 1e-90, 1e-90),
        DVec3::new(0.0, 0.0, -1e-3),
    ] {
        let g = e.try_to_geodetic(p).expect("finite input");
        assert!(
            g.lat_deg.is_finite() && g.lon_deg.is_finite() && g.h_m.is_finite(),
            "{p} -> {g:?}"
        );
        // The centre is b below either pole; the forward conversion's cos 90°
        // (6e-17) leaves a few picometres.
        let back = e.to_ecef(g);
        support::assert_near("|back - p| (m)", (back - p).length(), 0.0, 1e-8);
        let b = e.try_bowring_1976(p);
        assert!(b.is_none_or(|g| g.h_m.is_finite()), "{p} -> {b:?}");
    }
}

/// project(locate(px)) returns to px within `round_trip_tol_px`, checked at
/// heights 1 cm to 1000 m over a 25 × 15 pixel grid of three cameras; and
/// the bound is not loose: the f64 floor is seen within a factor 20 of it at
/// 1 cm.
#[test]
fn round_trip_bound_holds_at_every_height() {
    let strong = Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]);
    let poses = [
        (54.533, 18.563, 63.0, -20.0, Distortion::NONE, 0.13),
        (-33.9, 151.2, 200.0, -60.0, strong, 0.0),
        (78.0, -15.0, 10.0, -89.0, Distortion::NONE, 0.13),
    ];
    for (lat, lon, yaw, pitch, distortion, k) in poses {
        for dh in [0.01, 0.1, 1.0, 10.0, 100.0, 1000.0] {
            let cam = Camera::new(&CameraConfig {
                ellipsoid: Ellipsoid::WGS84,
                lens: Lens {
                    width: 1920,
                    height: 1080,
                    fx: 2200.0,
                    fy: 2203.0,
                    cx: 959.5,
                    cy: 539.5,
                    skew: 0.0,
                    distortion,
                },
                pose: Pose {
                    camera: Geodetic::new(lat, lon, 31.4 + dh),
                    attitude: Attitude::Explicit {
                        yaw_deg: yaw,
                        pitch_deg: pitch,
                        roll_deg: 3.0,
                    },
                },
                surface: SurfaceConfig {
                    height_m: Some(31.4),
                    refraction: k,
                    ..SurfaceConfig::default()
                },
            })
            .expect("valid");
            let tol = cam.round_trip_tol_px();
            let want = (2203.0 * ROUND_TRIP_FLOOR_M / dh).max(1e-6);
            assert!((tol / want - 1.0).abs() < 1e-9, "{tol} vs {want}");
            let mut worst = 0.0f64;
            for iu in 0..25 {
                for iv in 0..15 {
                    let (u, v) = (f64::from(iu) * 1919.0 / 24.0, f64::from(iv) * 1079.0 / 14.0);
                    let fix = cam.locate(u, v).expect("looking down: water");
                    let px = cam
                        .project(fix.lat_deg, fix.lon_deg, fix.h_m)
                        .expect("projects");
                    worst = worst.max((px.u - u).hypot(px.v - v));
                }
            }
            assert!(
                worst <= tol,
                "lat {lat} dh {dh}: {worst:.3e} px > {tol:.3e}"
            );
            if dh == 0.01 {
                assert!(
                    worst > tol / 20.0,
                    "lat {lat}: {worst:.3e} px, bound {tol:.3e}"
                );
            }
        }
    }
}
