//! The command line as a user runs it.

use assert_cmd::Command;
use serde_json::Value;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

fn json_lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8_lossy(out)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON object per line"))
        .collect()
}

#[test]
fn locate_json_has_the_spec_fields_in_input_order() {
    let out = shorefix()
        .args([
            "locate",
            "examples/cameras/gdynia.toml",
            "960",
            "700",
            "960",
            "10",
            "100.5",
            "1000",
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out.stdout);
    assert_eq!(lines.len(), 3);
    let keys: Vec<&str> = lines[0]
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "u",
            "v",
            "status",
            "lat",
            "lon",
            "h",
            "range",
            "east",
            "north",
            "footprint_along",
            "footprint_cross",
            "d_east_d_level",
            "d_north_d_level"
        ]
    );
    assert_eq!(lines[0]["status"], "ok");
    assert_eq!(lines[0]["u"], 960.0);
    assert_eq!(lines[1]["status"], "above_horizon");
    assert_eq!(lines[1].as_object().expect("object").len(), 3);
    assert_eq!(lines[2]["v"], 1000.0);
}

#[test]
fn locate_and_project_agree_through_the_cli() {
    let out = shorefix()
        .args([
            "locate",
            "examples/cameras/cliff200.toml",
            "1234.5",
            "1800.25",
            "--json",
        ])
        .output()
        .expect("runs");
    let fix = &json_lines(&out.stdout)[0];
    assert_eq!(fix["status"], "ok");
    let (lat, lon, h) = (
        fix["lat"].to_string(),
        fix["lon"].to_string(),
        fix["h"].to_string(),
    );
    let out = shorefix()
        .args([
            "project",
            "examples/cameras/cliff200.toml",
            &lat,
            &lon,
            &h,
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let px = &json_lines(&out.stdout)[0];
    let keys: Vec<&str> = px
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys, ["lat", "lon", "h", "status", "u", "v"]);
    assert!((px["u"].as_f64().expect("u") - 1234.5).abs() < 1e-6);
    assert!((px["v"].as_f64().expect("v") - 1800.25).abs() < 1e-6);
}

#[test]
fn negative_numbers_are_positional_values() {
    // Southern, western: behind the Gdynia camera, but a valid point.
    let out = shorefix()
        .args([
            "project",
            "examples/cameras/gdynia.toml",
            "-33.9",
            "-18.4",
            "-5",
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let l = &json_lines(&out.stdout)[0];
    assert_eq!(l["lat"], -33.9);
    assert_eq!(l["h"], -5.0);
    assert_eq!(l["status"], "behind_camera");
    let out = shorefix()
        .args([
            "locate",
            "examples/cameras/gdynia.toml",
            "-0.5",
            "-0.25",
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(out.status.success());
}

#[test]
fn outside_image_still_gives_the_pixel() {
    let out = shorefix()
        .args([
            "project",
            "examples/cameras/gdynia.toml",
            "54.5330",
            "18.6500",
            "--json",
        ])
        .output()
        .expect("runs");
    let l = &json_lines(&out.stdout)[0];
    assert_eq!(l["status"], "outside_image");
    assert!(l["u"].is_f64() && l["v"].is_f64());
}

#[test]
fn the_papers_exact_mode_runs() {
    let out = shorefix()
        .args([
            "locate",
            "examples/cameras/paper.toml",
            "959.5",
            "539.5",
            "--json",
        ])
        .output()
        .expect("runs");
    let l = &json_lines(&out.stdout)[0];
    assert!((l["lat"].as_f64().expect("lat") - 54.5420).abs() < 1e-9);
    assert!((l["lon"].as_f64().expect("lon") - 18.5900).abs() < 1e-9);
}

#[test]
fn human_output_is_a_table() {
    let out = shorefix()
        .args(["locate", "examples/cameras/gdynia.toml", "960", "700"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.lines().next().expect("header").contains("lat"));
    assert!(text.contains("ok"));
}

/// Bad input: exit 1, one line on stderr naming what is wrong, no panic.
#[track_caller]
fn fails_with(args: &[&str], needle: &str) {
    let out = shorefix().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    assert!(
        err.contains(needle),
        "{args:?}: {err} does not name {needle}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn bad_input_is_one_clear_line() {
    let dir = std::env::temp_dir().join(format!("shorefix-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let good =
        std::fs::read_to_string(root().join("examples/cameras/gdynia.toml")).expect("camera");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).expect("write");
        p.to_string_lossy().into_owned()
    };
    let unknown = write(
        "unknown.toml",
        &good.replace("[pose]", "[pose]\nazimuth = 3.0"),
    );
    fails_with(&["locate", &unknown, "1", "2"], "azimuth");
    let float_width = write("w.toml", &good.replace("width = 1920", "width = 1920.5"));
    fails_with(&["locate", &float_width, "1", "2"], "camera.width");
    let neg_fx = write("fx.toml", &good.replace("fx = 2200.0", "fx = -2200.0"));
    fails_with(&["locate", &neg_fx, "1", "2"], "camera.fx");
    let high_target = write("t.toml", &good.replace("h = 31.4 }", "h = 80.0 }"));
    fails_with(&["locate", &high_target, "1", "2"], "pose.target.h");
    let syntax = write("syntax.toml", "[camera\nwidth = 3");
    fails_with(&["locate", &syntax, "1", "2"], "line");
    fails_with(
        &["locate", "examples/cameras/missing.toml", "1", "2"],
        "missing.toml",
    );
    fails_with(
        &["locate", "examples/cameras/gdynia.toml", "1", "2", "3"],
        "pairs",
    );
    fails_with(
        &["locate", "examples/cameras/gdynia.toml", "1", "abc"],
        "abc",
    );
    fails_with(
        &["locate", "examples/cameras/gdynia.toml", "nan", "2"],
        "finite",
    );
    fails_with(
        &["project", "examples/cameras/gdynia.toml", "95", "18"],
        "LAT",
    );
    fails_with(&["project", "examples/cameras/gdynia.toml", "54"], "LON");
    fails_with(&["frobnicate"], "frobnicate");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn help_and_version_exit_zero() {
    shorefix().arg("--help").assert().success();
    shorefix().arg("--version").assert().success();
    shorefix().args(["locate", "--help"]).assert().success();
}
