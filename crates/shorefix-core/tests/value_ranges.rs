//! The camera description's value ranges: every angle and position out of
//! its documented range is refused with the camera-file key named, and the
//! edges of each range are accepted.

mod support;

use shorefix_core::pose::{ANGLE_MAX_DEG, HEIGHT_MAX_M, HEIGHT_MIN_M};
use shorefix_core::*;

const ANGLE: ConfigErrorKind = ConfigErrorKind::OutOfRange("in [-360, 360]");
const HEIGHT: ConfigErrorKind = ConfigErrorKind::OutOfRange("in [-10000, 100000] metres");
const LAT: ConfigErrorKind = ConfigErrorKind::OutOfRange("in [-90, 90]");

fn two_point() -> CameraConfig {
    support::gdynia_config()
}

fn explicit() -> CameraConfig {
    let mut c = two_point();
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: 63.0,
        pitch_deg: -1.2,
        roll_deg: 0.0,
    };
    c.surface.height_m = Some(31.4);
    c
}

fn target(c: &mut CameraConfig) -> &mut Geodetic {
    match &mut c.pose.attitude {
        Attitude::TwoPoint { target, .. } => target,
        Attitude::Explicit { .. } => unreachable!("two-point pose"),
    }
}

fn angles(c: &mut CameraConfig) -> (&mut f64, &mut f64, &mut f64) {
    match &mut c.pose.attitude {
        Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        } => (yaw_deg, pitch_deg, roll_deg),
        Attitude::TwoPoint { .. } => unreachable!("explicit pose"),
    }
}

#[track_caller]
fn rejects(c: &CameraConfig, field: &str, kind: ConfigErrorKind) {
    match Camera::new(c) {
        Ok(_) => panic!("accepted an out-of-range {field}"),
        Err(e) => {
            assert_eq!((e.field, e.kind), (field, kind), "{e}");
            assert!(
                e.to_string().starts_with(&format!("{field}: must be ")),
                "{e}"
            );
        }
    }
}

type Edit = fn(&mut CameraConfig, f64);

/// A key, a configuration to edit, the edit, values refused, the error,
/// values accepted.
type Case = (
    &'static str,
    CameraConfig,
    Edit,
    Vec<f64>,
    ConfigErrorKind,
    Vec<f64>,
);

fn cases() -> Vec<Case> {
    let angle_bad = vec![1e20, -1e300, 360.000001, -361.0];
    let angle_ok = vec![-ANGLE_MAX_DEG, -180.0, 359.9, ANGLE_MAX_DEG];
    vec![
        (
            "pose.camera.lat",
            explicit(),
            |c, x| c.pose.camera.lat_deg = x,
            vec![90.1, -1e20],
            LAT,
            vec![54.0],
        ),
        (
            "pose.camera.lon",
            explicit(),
            |c, x| c.pose.camera.lon_deg = x,
            angle_bad.clone(),
            ANGLE,
            angle_ok.clone(),
        ),
        (
            "pose.camera.h",
            explicit(),
            |c, x| c.pose.camera.h_m = x,
            vec![1e20, HEIGHT_MAX_M + 1.0],
            HEIGHT,
            vec![HEIGHT_MAX_M, 31.41],
        ),
        (
            "pose.yaw",
            explicit(),
            |c, x| *angles(c).0 = x,
            angle_bad.clone(),
            ANGLE,
            angle_ok.clone(),
        ),
        (
            "pose.pitch",
            explicit(),
            |c, x| *angles(c).1 = x,
            vec![90.5, -1e300],
            LAT,
            vec![-90.0, 20.0],
        ),
        (
            "pose.roll",
            explicit(),
            |c, x| *angles(c).2 = x,
            angle_bad.clone(),
            ANGLE,
            angle_ok.clone(),
        ),
        (
            "pose.roll",
            two_point(),
            |c, x| match &mut c.pose.attitude {
                Attitude::TwoPoint { roll_deg, .. } => *roll_deg = x,
                Attitude::Explicit { .. } => unreachable!("two-point pose"),
            },
            angle_bad.clone(),
            ANGLE,
            angle_ok.clone(),
        ),
        (
            "pose.target.lat",
            two_point(),
            |c, x| target(c).lat_deg = x,
            vec![-90.01],
            LAT,
            vec![54.6],
        ),
        (
            "pose.target.lon",
            two_point(),
            |c, x| target(c).lon_deg = x,
            vec![1e20, -400.0],
            ANGLE,
            vec![18.6 - 360.0],
        ),
        (
            "pose.target.h",
            two_point(),
            |c, x| target(c).h_m = x,
            vec![-1e20, HEIGHT_MIN_M - 0.5],
            HEIGHT,
            vec![HEIGHT_MIN_M, 0.0],
        ),
        (
            "surface.height",
            explicit(),
            |c, x| c.surface.height_m = Some(x),
            vec![-1e6, HEIGHT_MIN_M - 1.0],
            HEIGHT,
            vec![HEIGHT_MIN_M, 70.0],
        ),
    ]
}

#[test]
fn every_angle_and_position_is_range_checked_naming_its_key() {
    for (key, base, edit, bad, kind, good) in cases() {
        Camera::new(&base).expect("the base configuration is valid");
        for x in bad {
            let mut c = base;
            edit(&mut c, x);
            rejects(&c, key, kind);
        }
        for x in good {
            let mut c = base;
            edit(&mut c, x);
            if let Err(e) = Camera::new(&c) {
                panic!("{key} = {x} refused: {e}");
            }
        }
    }
}

/// The one-line errors say the key and the range.
#[test]
fn the_messages_name_the_range() {
    let mut c = explicit();
    c.pose.camera.lon_deg = 1e20;
    let e = Camera::new(&c).expect_err("lon = 1e20");
    assert_eq!(e.to_string(), "pose.camera.lon: must be in [-360, 360]");
    let mut c = explicit();
    *angles(&mut c).0 = 1e300;
    let e = Camera::new(&c).expect_err("yaw = 1e300");
    assert_eq!(e.to_string(), "pose.yaw: must be in [-360, 360]");
    let mut c = explicit();
    c.pose.camera.h_m = 2e5;
    let e = Camera::new(&c).expect_err("h = 2e5");
    assert_eq!(
        e.to_string(),
        "pose.camera.h: must be in [-10000, 100000] metres"
    );
}
