//! Out-of-range angles, positions and refraction in a camera file are
//! refused with one line naming the key (`lon = 1e20` and `yaw = 1e300` were
//! accepted), and the reproduction's k = 0.9999 is refused.

use shorefix_config::load_str;

fn explicit(camera: &str, angles: &str, surface: &str) -> String {
    format!(
        r#"[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2200.0
cx = 959.5
cy = 539.5

[pose]
camera = {{ {camera} }}
{angles}

[surface]
{surface}
"#
    )
}

const CAM: &str = "lat = 54.5330, lon = 18.5630, h = 73.0";
const ANGLES: &str = "yaw = 63.0\npitch = -1.2";
const SURFACE: &str = "height = 31.4\nrefraction = 0.13";

#[track_caller]
fn refused(text: &str, want: &str) {
    let e = load_str(text).expect_err("accepted").0;
    assert_eq!(e, want);
}

#[test]
fn the_base_file_loads() {
    load_str(&explicit(CAM, ANGLES, SURFACE)).expect("valid");
    let edge = explicit(
        "lat = -90.0, lon = 360.0, h = 100000.0",
        "yaw = -360.0\npitch = 90.0\nroll = 360.0",
        "height = -10000.0\nrefraction = 0.9",
    );
    load_str(&edge).expect("the ranges' edges are valid");
}

#[test]
fn each_key_is_named() {
    let ang = "must be in [-360, 360]";
    let hgt = "must be in [-10000, 100000] metres";
    let cases = [
        (
            explicit("lat = 54.5330, lon = 1e20, h = 73.0", ANGLES, SURFACE),
            format!("pose.camera.lon: {ang}"),
        ),
        (
            explicit("lat = 54.5330, lon = 18.5630, h = 1e6", ANGLES, SURFACE),
            format!("pose.camera.h: {hgt}"),
        ),
        (
            explicit("lat = 91.0, lon = 18.5630, h = 73.0", ANGLES, SURFACE),
            "pose.camera.lat: must be in [-90, 90]".to_owned(),
        ),
        (
            explicit(CAM, "yaw = 1e300\npitch = -1.2", SURFACE),
            format!("pose.yaw: {ang}"),
        ),
        (
            explicit(CAM, "yaw = 63.0\npitch = -1.2\nroll = -1e9", SURFACE),
            format!("pose.roll: {ang}"),
        ),
        (
            explicit(CAM, ANGLES, "height = -2e4"),
            format!("surface.height: {hgt}"),
        ),
        (
            explicit(CAM, ANGLES, "height = 31.4\nrefraction = 0.9999"),
            "surface.refraction: must be in [0, 0.9]".to_owned(),
        ),
        (
            explicit(CAM, "target = { lat = 54.542, lon = -1e20, h = 31.4 }", ""),
            format!("pose.target.lon: {ang}"),
        ),
        (
            explicit(CAM, "target = { lat = 54.542, lon = 18.59, h = -1e5 }", ""),
            format!("pose.target.h: {hgt}"),
        ),
    ];
    for (text, want) in cases {
        refused(&text, &want);
    }
}
