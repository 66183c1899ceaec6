//! Property tests of locate and its inverse, project: over random valid cameras and random
//! pixels, project(locate(px)) = px within 1e-6 px and
//! locate(project(P)) = P within 1 mm; the crossing is on the surface (1 µm).

use proptest::prelude::*;
use proptest::strategy::ValueTree;
use shorefix_core::*;

/// Required round-trip accuracy in pixels.
const PX_TOL: f64 = 1e-6;
/// The f64 floor of a round trip through degrees: lat/lon/h → ECEF carries a
/// point to a few ulp of 6.4e6 m (ulp 0.93 nm), which a long lens a few metres
/// away sees as more than 1e-6 px.
const POINT_FLOOR_M: f64 = 5e-9;
const POS_TOL_M: f64 = 1e-3;
const HEIGHT_TOL_M: f64 = 1e-6;

fn arb_camera() -> impl Strategy<Value = CameraConfig> {
    let lens = (
        (320u32..4000, 240u32..3000),
        // fx as a multiple of the image's larger side: fields of view up to ~64°
        // half-diagonal, inside the lens's monotonic region for these k1, k2.
        0.8f64..4.0,
        0.97f64..1.03,
        (
            -0.12f64..0.1,
            -0.02f64..0.04,
            -0.002f64..0.002,
            -0.002f64..0.002,
        ),
        -2.0f64..2.0,
    );
    let pose = (
        (-80.0f64..80.0, -180.0f64..180.0),
        (2.0f64..2000.0, -40.0f64..40.0),
        (0.0f64..360.0, -50.0f64..-0.5, -15.0f64..15.0),
        any::<bool>(),
        (50.0f64..5000.0, 0.0f64..360.0),
    );
    let surface = (0.0f64..0.3, 0u8..3);
    (lens, pose, surface).prop_map(|(l, p, s)| {
        let ((w, h), f_rel, aspect, (k1, k2, p1, p2), skew) = l;
        let fx = f_rel * f64::from(w.max(h));
        let ((lat, lon), (above, water), (yaw, pitch, roll), two_point, (dist, az)) = p;
        let (k, model) = s;
        let camera = Geodetic::new(lat, lon, water + above);
        // Keep the camera above the paper's plane at the target: its drop d²/2R and
        // its geocentric tilt (≤ 0.0034 rad) stay below the camera's height.
        let dist = dist.min((above * 6.3e6).sqrt()).min(100.0 * above);
        let attitude = if two_point {
            // A target `dist` metres away along azimuth `az`, on the water.
            let enu = Enu::new(
                &Ellipsoid::WGS84,
                Geodetic::new(lat, lon, water),
                Normal::Geodetic,
            );
            let t = Ellipsoid::WGS84.to_geodetic(enu.to_ecef(DVec3::new(
                dist * az.to_radians().sin(),
                dist * az.to_radians().cos(),
                0.0,
            )));
            Attitude::TwoPoint {
                target: Geodetic::new(t.lat_deg, t.lon_deg, water),
                roll_deg: roll,
            }
        } else {
            Attitude::Explicit {
                yaw_deg: yaw,
                pitch_deg: pitch,
                roll_deg: roll,
            }
        };
        let (model, normal, k) = match model {
            0 => (SurfaceModel::Ellipsoid, Normal::Geodetic, k),
            1 => (SurfaceModel::Ellipsoid, Normal::Geocentric, 0.0),
            _ => (SurfaceModel::Plane, Normal::Geocentric, 0.0),
        };
        CameraConfig {
            ellipsoid: Ellipsoid::WGS84,
            lens: Lens {
                width: w,
                height: h,
                fx,
                fy: fx * aspect,
                cx: f64::from(w) / 2.0 - 0.5 + 3.3,
                cy: f64::from(h) / 2.0 - 0.5 - 2.1,
                skew,
                distortion: Distortion([k1, k2, p1, p2, 0.0, 0.0, 0.0, 0.0]),
            },
            pose: Pose { camera, attitude },
            surface: SurfaceConfig {
                model,
                height_m: Some(water),
                normal,
                refraction: k,
            },
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn locate_project_round_trip(config in arb_camera(), fu in 0.0f64..1.0, fv in 0.0f64..1.0) {
        let cam = Camera::new(&config).expect("generated cameras are valid");
        let u = fu * f64::from(config.lens.width - 1);
        let v = fv * f64::from(config.lens.height - 1);
        let fix = match cam.locate(u, v) {
            Ok(f) => f,
            Err(LocateError::AboveHorizon) => return Ok(()),
            Err(e) => panic!("locate({u}, {v}) failed: {e} for {config:?}"),
        };
        if config.surface.model == SurfaceModel::Ellipsoid {
            prop_assert!((fix.h_m - cam.surface_height()).abs() <= HEIGHT_TOL_M, "h {} vs {}", fix.h_m, cam.surface_height());
        }
        // project(locate(px)) = px
        let px = cam.project(fix.lat_deg, fix.lon_deg, fix.h_m).expect("a located point projects");
        let px_tol = PX_TOL.max(POINT_FLOOR_M / fix.range_m * config.lens.fx.max(config.lens.fy));
        prop_assert!((px.u - u).abs() <= px_tol && (px.v - v).abs() <= px_tol,
            "({u}, {v}) -> {fix:?} -> ({}, {})", px.u, px.v);
        // locate(project(P)) = P
        let again = cam.locate(px.u, px.v).expect("visible");
        let e = cam.ellipsoid();
        let d = (e.to_ecef(Geodetic::new(again.lat_deg, again.lon_deg, again.h_m))
            - e.to_ecef(Geodetic::new(fix.lat_deg, fix.lon_deg, fix.h_m))).length();
        prop_assert!(d <= POS_TOL_M, "moved {d} m");
        prop_assert!(fix.range_m > 0.0 && fix.footprint_along_m > 0.0 && fix.footprint_cross_m > 0.0);
        // east/north → the same surface point (the lookup-map reader's path).
        let back = cam.surface_point(fix.east_m, fix.north_m).expect("surface point");
        let d = (e.to_ecef(back) - e.to_ecef(Geodetic::new(fix.lat_deg, fix.lon_deg, fix.h_m))).length();
        prop_assert!(d <= POS_TOL_M, "surface_point off by {d} m");
    }

    #[test]
    fn crossing_lies_on_the_ray(config in arb_camera(), fu in 0.0f64..1.0, fv in 0.0f64..1.0) {
        let cam = Camera::new(&config).expect("valid");
        let u = fu * f64::from(config.lens.width - 1);
        let v = fv * f64::from(config.lens.height - 1);
        if config.surface.refraction != 0.0 {
            return Ok(());
        }
        if let Ok(fix) = cam.locate(u, v) {
            let (path, _, _) = cam.ray(u, v).expect("ray");
            let p = cam.ellipsoid().to_ecef(Geodetic::new(fix.lat_deg, fix.lon_deg, fix.h_m));
            let rel = p - path.origin;
            let off = (rel - path.dir * rel.dot(path.dir)).length();
            prop_assert!(off <= 1e-6, "{off} m off the ray");
        }
    }
}

/// Footprint against central finite differences of locate.
#[test]
fn footprint_matches_finite_differences() {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut checked = 0;
    for _ in 0..200 {
        let config = arb_camera().new_tree(&mut runner).expect("tree").current();
        let cam = Camera::new(&config).expect("valid");
        let (u, v) = (
            f64::from(config.lens.width) * 0.37,
            f64::from(config.lens.height) * 0.71,
        );
        let Ok(fix) = cam.locate(u, v) else { continue };
        let h = 1e-2;
        // A located point is on the surface to HEIGHT_TOL (1e-7 m): noise of
        // up to 2e-7 m / (2h) m per pixel in the difference quotient.
        let noise = 2e-7 / (2.0 * h);
        let en = |u: f64, v: f64| cam.locate(u, v).map(|f| (f.east_m, f.north_m));
        let (Ok(a), Ok(b), Ok(c), Ok(d)) = (en(u + h, v), en(u - h, v), en(u, v + h), en(u, v - h))
        else {
            continue;
        };
        let ju = ((a.0 - b.0) / (2.0 * h), (a.1 - b.1) / (2.0 * h));
        let jv = ((c.0 - d.0) / (2.0 * h), (c.1 - d.1) / (2.0 * h));
        let dist = fix.east_m.hypot(fix.north_m);
        let (ae, an) = (fix.east_m / dist, fix.north_m / dist);
        let along = (ju.0 * ae + ju.1 * an).abs() + (jv.0 * ae + jv.1 * an).abs();
        let cross = (-ju.0 * an + ju.1 * ae).abs() + (-jv.0 * an + jv.1 * ae).abs();
        assert!(
            (along - fix.footprint_along_m).abs() <= 1e-4 * along + noise,
            "along {along} vs {}",
            fix.footprint_along_m
        );
        assert!(
            (cross - fix.footprint_cross_m).abs() <= 1e-4 * cross + noise,
            "cross {cross} vs {}",
            fix.footprint_cross_m
        );
        checked += 1;
    }
    assert!(
        checked >= 100,
        "only {checked} of 200 cameras gave a sea pixel"
    );
}
