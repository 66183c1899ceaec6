//! Every invalid configuration is rejected with an error naming
//! its field; random garbage in any field never panics.

mod support;

use proptest::prelude::*;
use shorefix_core::*;

fn gdynia() -> CameraConfig {
    support::gdynia_config()
}

fn explicit() -> CameraConfig {
    let mut c = gdynia();
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: 63.0,
        pitch_deg: -1.2,
        roll_deg: 0.0,
    };
    c.surface.height_m = Some(31.4);
    c
}

#[track_caller]
fn rejects(c: CameraConfig, field: &str, kind: ConfigErrorKind) {
    match Camera::new(&c) {
        Ok(_) => panic!("accepted an invalid {field}"),
        Err(e) => {
            assert_eq!((e.field, e.kind), (field, kind), "{e}");
            assert!(
                e.to_string().starts_with(field),
                "message {e} does not name {field}"
            );
        }
    }
}

fn target(c: &mut CameraConfig) -> &mut Geodetic {
    match &mut c.pose.attitude {
        Attitude::TwoPoint { target, .. } => target,
        Attitude::Explicit { .. } => unreachable!(),
    }
}

#[test]
fn the_reference_cameras_are_valid() {
    Camera::new(&gdynia()).expect("two-point");
    Camera::new(&explicit()).expect("explicit");
}

#[test]
fn non_finite_numbers_name_their_field() {
    use ConfigErrorKind::NotFinite;
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut c = gdynia();
        c.lens.fx = bad;
        rejects(c, "camera.fx", NotFinite);
        let mut c = gdynia();
        c.lens.fy = bad;
        rejects(c, "camera.fy", NotFinite);
        let mut c = gdynia();
        c.lens.cx = bad;
        rejects(c, "camera.cx", NotFinite);
        let mut c = gdynia();
        c.lens.cy = bad;
        rejects(c, "camera.cy", NotFinite);
        let mut c = gdynia();
        c.lens.skew = bad;
        rejects(c, "camera.skew", NotFinite);
        let mut c = gdynia();
        c.lens.distortion.0[6] = bad;
        rejects(c, "camera.distortion", NotFinite);
        let mut c = gdynia();
        c.pose.camera.lat_deg = bad;
        rejects(c, "pose.camera.lat", NotFinite);
        let mut c = gdynia();
        c.pose.camera.lon_deg = bad;
        rejects(c, "pose.camera.lon", NotFinite);
        let mut c = gdynia();
        c.pose.camera.h_m = bad;
        rejects(c, "pose.camera.h", NotFinite);
        let mut c = gdynia();
        target(&mut c).lat_deg = bad;
        rejects(c, "pose.target.lat", NotFinite);
        let mut c = gdynia();
        target(&mut c).lon_deg = bad;
        rejects(c, "pose.target.lon", NotFinite);
        let mut c = gdynia();
        target(&mut c).h_m = bad;
        rejects(c, "pose.target.h", NotFinite);
        let mut c = gdynia();
        c.pose.attitude = Attitude::TwoPoint {
            target: Geodetic::new(54.5420, 18.5900, 31.4),
            roll_deg: bad,
        };
        rejects(c, "pose.roll", NotFinite);
        let mut c = explicit();
        c.pose.attitude = Attitude::Explicit {
            yaw_deg: bad,
            pitch_deg: -1.0,
            roll_deg: 0.0,
        };
        rejects(c, "pose.yaw", NotFinite);
        let mut c = explicit();
        c.pose.attitude = Attitude::Explicit {
            yaw_deg: 1.0,
            pitch_deg: bad,
            roll_deg: 0.0,
        };
        rejects(c, "pose.pitch", NotFinite);
        let mut c = gdynia();
        c.surface.height_m = Some(bad);
        rejects(c, "surface.height", NotFinite);
        let mut c = gdynia();
        c.surface.refraction = bad;
        rejects(c, "surface.refraction", NotFinite);
        assert_eq!(
            Ellipsoid::new(bad, 298.0).map_err(|e| e.field),
            Err("ellipsoid.a")
        );
        assert_eq!(
            Ellipsoid::new(6e6, bad).map_err(|e| e.field),
            Err("ellipsoid.inv_f")
        );
    }
}

#[test]
fn latitude_beyond_the_poles() {
    let kind = ConfigErrorKind::OutOfRange("in [-90, 90]");
    let mut c = gdynia();
    c.pose.camera.lat_deg = 90.0001;
    rejects(c, "pose.camera.lat", kind);
    let mut c = gdynia();
    target(&mut c).lat_deg = -91.0;
    rejects(c, "pose.target.lat", kind);
}

#[test]
fn focal_lengths_and_image_size() {
    for bad in [0.0, -2200.0] {
        let mut c = gdynia();
        c.lens.fx = bad;
        rejects(c, "camera.fx", ConfigErrorKind::NotPositive);
        let mut c = gdynia();
        c.lens.fy = bad;
        rejects(c, "camera.fy", ConfigErrorKind::NotPositive);
    }
    let mut c = gdynia();
    c.lens.width = 0;
    rejects(c, "camera.width", ConfigErrorKind::NotPositive);
    let mut c = gdynia();
    c.lens.height = 0;
    rejects(c, "camera.height", ConfigErrorKind::NotPositive);
}

#[test]
fn camera_at_or_below_the_surface() {
    for h in [31.4, 40.0] {
        let mut c = explicit();
        c.pose.camera.h_m = h;
        c.surface.height_m = Some(if h == 31.4 { 31.4 } else { 73.0 });
        rejects(c, "pose.camera.h", ConfigErrorKind::CameraNotAboveSurface);
    }
}

#[test]
fn two_point_geometry() {
    let mut c = gdynia();
    target(&mut c).h_m = 73.0;
    rejects(c, "pose.target.h", ConfigErrorKind::TargetNotBelowCamera);
    let mut c = gdynia();
    target(&mut c).h_m = 80.0;
    rejects(c, "pose.target.h", ConfigErrorKind::TargetNotBelowCamera);
    let mut c = gdynia();
    *target(&mut c) = c.pose.camera;
    rejects(c, "pose.target", ConfigErrorKind::TargetAtCamera);
    // Straight down: the target on the camera's own normal.
    let mut c = gdynia();
    *target(&mut c) = Geodetic::new(54.5330, 18.5630, 31.4);
    rejects(c, "pose.target", ConfigErrorKind::LooksStraightDown);
}

#[test]
fn refraction_range() {
    for k in [-0.01, 0.9001, 1.0, 1.5] {
        let mut c = gdynia();
        c.surface.refraction = k;
        rejects(
            c,
            "surface.refraction",
            ConfigErrorKind::OutOfRange("in [0, 0.9]"),
        );
    }
    let mut c = gdynia();
    c.surface.refraction = 0.13;
    Camera::new(&c).expect("k = 0.13 is valid");
    c.surface.model = SurfaceModel::Plane;
    rejects(
        c,
        "surface.refraction",
        ConfigErrorKind::RefractionNeedsEllipsoid,
    );
}

#[test]
fn ellipsoid_parameters() {
    assert_eq!(
        Ellipsoid::new(-1.0, 298.0).map_err(|e| (e.field, e.kind)),
        Err(("ellipsoid.a", ConfigErrorKind::NotPositive))
    );
    assert!(Ellipsoid::new(6e6, 1.0).is_err());
    assert!(Ellipsoid::new(6e6, 0.5).is_err());
    // A body smaller than 100 km or larger than 100 000 km is refused (an
    // axis of 2.5e-265 m once located a latitude of -148 degrees).
    for a in [2.468e-265, 1.0, 99_999.0, 1.000_001e8, 1e300] {
        assert_eq!(
            Ellipsoid::new(a, 298.0).map_err(|e| e.field),
            Err("ellipsoid.a"),
            "a = {a}"
        );
    }
    for a in [1e5, 6_378_137.0, 1e8] {
        assert!(Ellipsoid::new(a, 298.0).is_ok(), "a = {a}");
    }
}

#[test]
fn bad_pixels_and_points_are_errors_not_nan() {
    let cam = Camera::new(&gdynia()).expect("valid");
    assert_eq!(cam.locate(f64::NAN, 1.0), Err(LocateError::NotFinite));
    assert_eq!(cam.locate(1.0, f64::INFINITY), Err(LocateError::NotFinite));
    assert_eq!(cam.locate(960.0, 10.0), Err(LocateError::AboveHorizon));
    assert_eq!(
        cam.project(f64::NAN, 18.0, 0.0),
        Err(ProjectError::NotFinite)
    );
    assert_eq!(cam.project(91.0, 18.0, 0.0), Err(ProjectError::NotFinite));
    // A point behind the camera (to the south-west).
    assert_eq!(
        cam.project(54.52, 18.54, 31.4),
        Err(ProjectError::BehindCamera)
    );
    // A point in front but far to the side: outside the image, u and v given.
    match cam.project(54.5330, 18.6500, 31.4) {
        Err(ProjectError::OutsideImage { u, v }) => assert!(u.is_finite() && v.is_finite()),
        other => panic!("{other:?}"),
    }
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        any::<f64>(),
        -1e3f64..1e3,
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(0.0),
        -100.0f64..100.0,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn garbage_never_panics(
        lens in (any::<u32>(), any::<u32>(), proptest::array::uniform6(any_f64()), proptest::array::uniform8(any_f64())),
        cam_pos in proptest::array::uniform3(any_f64()),
        att in (any::<bool>(), proptest::array::uniform6(any_f64())),
        surf in (any::<bool>(), any::<bool>(), proptest::option::of(any_f64()), any_f64(), any_f64(), any_f64()),
        probes in proptest::array::uniform6(any_f64()),
    ) {
        let (w, h, [fx, fy, cx, cy, skew, _], k) = lens;
        let (two_point, a) = att;
        let (plane, geocentric, height, refraction, ea, einv) = surf;
        let attitude = if two_point {
            Attitude::TwoPoint { target: Geodetic::new(a[0], a[1], a[2]), roll_deg: a[3] }
        } else {
            Attitude::Explicit { yaw_deg: a[0], pitch_deg: a[4], roll_deg: a[5] }
        };
        let config = CameraConfig {
            ellipsoid: Ellipsoid::new(ea.abs() * 1e4 + 1.0, einv.abs() + 1.5).unwrap_or(Ellipsoid::WGS84),
            lens: Lens { width: w, height: h, fx, fy, cx, cy, skew, distortion: Distortion(k) },
            pose: Pose { camera: Geodetic::new(cam_pos[0], cam_pos[1], cam_pos[2]), attitude },
            surface: SurfaceConfig {
                model: if plane { SurfaceModel::Plane } else { SurfaceModel::Ellipsoid },
                height_m: height,
                normal: if geocentric { Normal::Geocentric } else { Normal::Geodetic },
                refraction,
            },
        };
        if let Ok(cam) = Camera::new(&config) {
            if let Ok(fix) = cam.locate(probes[0], probes[1]) {
                prop_assert!(fix.lat_deg.is_finite() && fix.lon_deg.is_finite() && fix.range_m.is_finite());
            }
            if let Ok(px) = cam.project(probes[2], probes[3], probes[4]) {
                prop_assert!(px.u.is_finite() && px.v.is_finite());
            }
        }
    }
}
