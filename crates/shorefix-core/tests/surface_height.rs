//! The sea's height is never guessed for an explicit pose: without
//! `surface.height` it is an error naming that key (0 m ellipsoidal is up to
//! tens of metres off the real sea: 30 m at Gdynia). A two-point pose still
//! takes the target's height.

mod support;

use shorefix_core::*;

fn explicit(height_m: Option<f64>) -> CameraConfig {
    let mut c = support::gdynia_config();
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: 63.0,
        pitch_deg: -1.2,
        roll_deg: 0.0,
    };
    c.surface.height_m = height_m;
    c
}

#[test]
fn an_explicit_pose_without_a_surface_height_is_an_error_naming_surface_height() {
    let e = Camera::new(&explicit(None)).expect_err("an explicit pose needs surface.height");
    assert_eq!(e.field, "surface.height", "{e}");
    let text = e.to_string();
    assert!(text.starts_with("surface.height: missing"), "{text}");
    assert!(!text.contains('\n'), "{text}");
}

#[test]
fn an_explicit_pose_with_a_surface_height_is_valid_at_that_height() {
    for h in [0.0, 31.4, -5.0] {
        let cam = Camera::new(&explicit(Some(h))).expect("valid");
        assert_eq!(cam.surface_height(), h);
    }
}

#[test]
fn a_two_point_pose_without_a_surface_height_takes_the_targets() {
    let c = support::gdynia_config();
    assert_eq!(c.surface.height_m, None);
    let cam = Camera::new(&c).expect("valid");
    assert_eq!(cam.surface_height(), 31.4);
}

#[test]
fn the_error_kind_says_the_explicit_pose_needs_the_height() {
    let e = Camera::new(&explicit(None)).expect_err("rejected");
    assert_eq!(e.kind, ConfigErrorKind::ExplicitPoseNeedsSurfaceHeight);
}
