//! An explicit pose without `surface.height`: refused with one line naming
//! the key, or, with a geoid in `[datum]`, the sea at the geoid's level 0 and
//! one note on stderr saying so.

use assert_cmd::Command;

fn camera(datum: &str) -> String {
    format!(
        "{datum}\n[camera]\nwidth = 1920\nheight = 1080\nfx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n\
         [pose]\ncamera = {{ lat = 54.5330, lon = 18.5630, h = 73.0 }}\nyaw = 63.0\npitch = -1.2\n"
    )
}

fn locate(text: &str) -> std::process::Output {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("cam.toml");
    std::fs::write(&path, text).expect("write");
    Command::cargo_bin("shorefix")
        .expect("binary")
        .arg("locate")
        .arg(&path)
        .args(["960", "700"])
        .output()
        .expect("runs")
}

#[test]
fn without_a_sea_height_locate_fails_with_one_line_naming_surface_height() {
    let run = locate(&camera(""));
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains(
            "surface.height: missing: an explicit pose (yaw/pitch) needs the sea's height"
        ),
        "{err}"
    );
}

#[test]
fn with_the_geoid_given_the_sea_is_at_its_level_0_and_a_note_says_so_once() {
    let run = locate(&camera("[datum]\ngeoid_undulation = 29.08"));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    assert_eq!(
        err,
        "shorefix: note: surface.level not given: the sea at 0 m above the geoid (N = 29.0800 m)\n"
    );
    // The fix is on water 29.08 m above the ellipsoid (h = H + N, H = 0).
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(out.contains("29.08"), "{out}");
}
