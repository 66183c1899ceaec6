//! An explicit pose (yaw/pitch) has no target whose height could stand for
//! the sea's: without `surface.height` or `surface.level` the file is refused
//! with one line naming `surface.height` (the sea at 0 m ellipsoidal was 30 m
//! under the real sea at Gdynia), unless `[datum]` gives the geoid, whose
//! level 0 is then the sea, said once in a note.

use std::path::Path;

use shorefix_config::{load_str, parse_file};
use shorefix_core::{Camera, HeightRef};

const MISSING: &str = "surface.height: missing: an explicit pose (yaw/pitch) needs the sea's height: give surface.height (ellipsoidal) or surface.level (above a datum)";

fn explicit(datum: &str, surface: &str) -> String {
    format!(
        r#"{datum}
[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2200.0
cx = 959.5
cy = 539.5

[pose]
camera = {{ lat = 54.5330, lon = 18.5630, h = 73.0 }}
yaw = 63.0
pitch = -1.2

[surface]
refraction = 0.13
{surface}
"#
    )
}

#[test]
fn an_explicit_pose_without_a_surface_height_is_refused_naming_surface_height() {
    let e = load_str(&explicit("", "")).expect_err("accepted").0;
    assert_eq!(e, MISSING);
    // Without a [surface] table at all, the same.
    let bare = explicit("", "").replace("[surface]\nrefraction = 0.13\n", "");
    assert_eq!(load_str(&bare).expect_err("accepted").0, MISSING);
    // A [datum] table without the geoid does not define a sea either.
    let e = load_str(&explicit("[datum]\nvertical = { CD = -0.5 }", ""))
        .expect_err("accepted")
        .0;
    assert_eq!(e, MISSING);
}

#[test]
fn a_given_height_or_level_is_taken_without_a_note() {
    let parsed = parse_file(&explicit("", "height = 31.4"), None).expect("valid");
    assert_eq!(parsed.config.surface.height_m, Some(31.4));
    assert_eq!(parsed.surface_note, None);
    let n = "[datum]\ngeoid_undulation = 29.08\nvertical = { CD = -0.5 }";
    let parsed = parse_file(&explicit(n, "level = 0.9\ndatum = \"CD\""), None).expect("valid");
    assert_eq!(parsed.config.surface.height_m, Some(0.9 - 0.5 + 29.08));
    assert_eq!(parsed.surface_note, None);
}

#[test]
fn with_the_geoid_given_the_sea_is_its_level_0_and_a_note_says_so() {
    let parsed =
        parse_file(&explicit("[datum]\ngeoid_undulation = 29.08", ""), None).expect("valid");
    // h = H + N with H = 0.
    assert_eq!(parsed.config.surface.height_m, Some(29.08));
    assert_eq!(parsed.surface_reference, HeightRef::Orthometric);
    let note = parsed.surface_note.expect("a note");
    assert!(
        note.starts_with("surface.level not given: the sea at 0 m above the geoid (N = 29.08"),
        "{note}"
    );
    assert!(!note.contains('\n'), "{note}");
    let cam = Camera::new(&parsed.config).expect("valid");
    assert_eq!(cam.surface_height(), 29.08);
}

#[test]
fn with_a_geoid_grid_the_sea_is_the_grids_n_at_the_camera() {
    if !Path::new("/usr/share/proj/egm96_15.gtx").exists()
        && std::env::var_os("PROJ_DATA").is_none()
    {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "egm96_15.gtx (Debian's proj-data) is missing under CI=true"
        );
        eprintln!("skipped: PROJ's egm96_15.gtx is not installed (apt-get install proj-data)");
        return;
    }
    let text = explicit("[datum]\ngeoid_grid = \"egm96_15.gtx\"", "");
    let parsed = parse_file(&text, None).expect("valid");
    let grid = shorefix_geoid::Grid::find("egm96_15.gtx", None).expect("grid");
    let n = grid.undulation(54.5330, 18.5630).expect("N");
    assert_eq!(parsed.config.surface.height_m, Some(n));
    assert!(parsed
        .surface_note
        .expect("a note")
        .contains("above the geoid"));
}

#[test]
fn a_two_point_pose_still_takes_the_targets_height_without_a_note() {
    let text = explicit("", "").replace(
        "yaw = 63.0\npitch = -1.2",
        "target = { lat = 54.5420, lon = 18.5900, h = 31.4 }",
    );
    let parsed = parse_file(&text, None).expect("valid");
    assert_eq!(parsed.config.surface.height_m, None);
    assert_eq!(parsed.surface_note, None);
    assert_eq!(
        Camera::new(&parsed.config).expect("valid").surface_height(),
        31.4
    );
}
