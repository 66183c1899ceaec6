//! The bundled example cameras are consistent with each other: the two
//! Gdynia files describe one camera and one sea, once in ellipsoidal heights
//! (`gdynia.toml`) and once in orthometric heights and a tide level above a
//! chart datum (`gdynia-datum.toml`, N from PROJ's EGM96 grid).

use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/cameras")
        .join(name)
}

#[test]
fn the_two_gdynia_cameras_put_the_camera_and_the_sea_in_one_place() {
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
    let (plain, _) = shorefix_config::load(&example("gdynia.toml")).expect("gdynia.toml");
    let (datum, _) =
        shorefix_config::load(&example("gdynia-datum.toml")).expect("gdynia-datum.toml");
    let sea = (plain.surface_height() - datum.surface_height()).abs();
    assert!(sea < 0.002, "the sea differs by {sea} m");
    let centre = (plain.centre() - datum.centre()).length();
    assert!(centre < 0.002, "the camera differs by {centre} m");
    // The same pixel falls on the same water, to the millimetre.
    let (a, b) = (
        plain.locate(960.0, 700.0).expect("fix"),
        datum.locate(960.0, 700.0).expect("fix"),
    );
    let moved = ((a.east_m - b.east_m).powi(2) + (a.north_m - b.north_m).powi(2)).sqrt();
    assert!(
        moved < 0.002,
        "a fix 445 m out moves {moved} m between the files"
    );
}

/// The core's tests build the Gdynia camera as a Rust value (they cannot read
/// TOML); it is the example file's camera, without its refraction, so the
/// two stay one fixture.
#[path = "../../shorefix-core/tests/support/mod.rs"]
mod core_support;

#[test]
fn the_core_tests_gdynia_camera_is_the_example_file() {
    let text = std::fs::read_to_string(example("gdynia.toml")).expect("gdynia.toml");
    let mut parsed = shorefix_config::parse(&text).expect("gdynia.toml parses");
    assert_eq!(parsed.surface.refraction, 0.13);
    parsed.surface.refraction = 0.0;
    assert_eq!(parsed, core_support::gdynia_config());
}
