//! The `[uncertainty]` table and the camera-file writer.

use shorefix_config::{load_str, parse, to_toml, uncertainty};
use shorefix_core::{Attitude, Sigmas};

fn gdynia() -> String {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/cameras/gdynia.toml"
    );
    std::fs::read_to_string(path).expect("example camera")
}

#[test]
fn the_table_is_optional_and_read_with_defaults() {
    assert_eq!(uncertainty(&gdynia()).expect("parses"), None);
    let text = format!(
        "{}\n[uncertainty]\nsigma_px = 0.5\nsigma_pitch = 0.01\n",
        gdynia()
    );
    assert!(load_str(&text).is_ok(), "the table is a known key");
    let s = uncertainty(&text).expect("parses").expect("present");
    assert_eq!(
        s,
        Sigmas {
            px: 0.5,
            pitch_deg: 0.01,
            ..Sigmas::default()
        }
    );
}

#[test]
fn unknown_and_negative_keys_are_errors_naming_the_key() {
    let text = format!("{}\n[uncertainty]\nsigma_hieght = 0.5\n", gdynia());
    let e = load_str(&text).expect_err("rejected").0;
    assert!(e.contains("sigma_hieght"), "{e}");
    let text = format!("{}\n[uncertainty]\nsigma_roll = -0.5\n", gdynia());
    let e = uncertainty(&text).expect_err("rejected").0;
    assert!(e.starts_with("uncertainty.sigma_roll"), "{e}");
}

#[test]
fn written_files_parse_back_to_the_same_configuration() {
    let mut c = parse(&gdynia()).expect("parses");
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: 63.123_456_789_012_3,
        pitch_deg: -1.234_567_890_123,
        roll_deg: 0.1 + 0.2,
    };
    c.surface.height_m = Some(31.4);
    c.lens.fx = 2_201.000_000_000_1;
    let sig = Sigmas {
        px: 0.43,
        yaw_deg: 0.004,
        pitch_deg: 0.003,
        roll_deg: 0.0125,
        camera_h_m: 0.0,
        water_m: 0.1,
    };
    let text = to_toml(&c, Some(&sig), "calibrated by a test\nsecond line");
    assert!(
        text.starts_with("# calibrated by a test\n# second line\n"),
        "{text}"
    );
    assert_eq!(parse(&text).expect("parses back"), c, "{text}");
    assert_eq!(uncertainty(&text).expect("parses"), Some(sig));
    assert!(load_str(&text).is_ok());
    // Without the table, none is written.
    assert_eq!(uncertainty(&to_toml(&c, None, "")).expect("parses"), None);
}
