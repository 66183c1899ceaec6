//! Image and map size bounds as a user meets them: `camera.width` and
//! `camera.height` are at most 65 536 pixels (a camera file asking for a
//! billion made `shorefix lut` abort on a 3 TB allocation and `preview` run
//! for minutes), and a lookup map has at most 16384 × 16384 pixels. Each is
//! one line on stderr naming `camera.width` (or `camera.height`), exit
//! status 1, and no output file.

use assert_cmd::Command;

fn camera(width: u64, height: u64, extra: &str) -> String {
    format!(
        "[camera]\nwidth = {width}\nheight = {height}\nfx = 2000.0\nfy = 2000.0\ncx = 999.5\ncy = 499.5\n\
         distortion = [-0.1, 0.02]\n\
         [pose]\ncamera = {{ lat = 54.5330, lon = 18.5630, h = 73.0 }}\n\
         target = {{ lat = 54.5420, lon = 18.5900, h = 31.4 }}\n{extra}"
    )
}

/// Runs `shorefix ARGS` with the camera file `toml` as `CAMERA` and an output
/// path `OUT` in a temporary directory; checks exit status 1, one line on
/// stderr, no output file; returns that line.
fn refused(toml: &str, args: &[&str]) -> String {
    let dir = tempfile::tempdir().expect("tempdir");
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, toml).expect("camera file");
    let out = dir.path().join("out");
    let args: Vec<String> = args
        .iter()
        .map(|a| match *a {
            "CAMERA" => cam.to_string_lossy().into_owned(),
            "OUT" => out.to_string_lossy().into_owned(),
            a => a.to_owned(),
        })
        .collect();
    let run = Command::cargo_bin("shorefix")
        .expect("binary")
        .args(&args)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(1), "{args:?}: {stderr}");
    // `lut` says which backend it chose before it starts; the error is the
    // one other line.
    let lines: Vec<&str> = stderr
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.ends_with(" — using the CPU"))
        .collect();
    assert_eq!(lines.len(), 1, "{args:?}: one line: {stderr}");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(names, ["cam.toml"], "{args:?}: nothing written");
    lines[0].to_owned()
}

#[test]
fn a_billion_pixels_wide_is_a_config_error() {
    let wide = camera(1_000_000_000, 1080, "");
    for args in [
        &["locate", "CAMERA", "960", "540"][..],
        &["lut", "CAMERA", "-o", "OUT", "--backend", "cpu"],
        &["preview", "CAMERA", "-o", "OUT"],
    ] {
        let line = refused(&wide, args);
        assert!(
            line.contains("camera.width") && line.contains("at most 65536"),
            "{args:?}: {line}"
        );
    }
    let tall = camera(1920, 70_000, "");
    let line = refused(&tall, &["preview", "CAMERA", "-o", "OUT"]);
    assert!(line.contains("camera.height"), "{line}");
}

#[test]
fn a_map_past_16384_squared_is_refused_before_it_is_made() {
    // A valid camera (each side at most 65 536) whose map would have
    // 4.3 billion pixels: 120 GB of channels.
    let huge = camera(65_536, 65_536, "[uncertainty]\nsigma_px = 0.5\n");
    for args in [
        &["lut", "CAMERA", "-o", "OUT", "--backend", "cpu"][..],
        &[
            "lut",
            "CAMERA",
            "-o",
            "OUT",
            "--backend",
            "cpu",
            "--compression",
            "none",
        ],
        &[
            "lut",
            "CAMERA",
            "-o",
            "OUT",
            "--backend",
            "cpu",
            "--uncertainty",
        ],
        &[
            "lut",
            "CAMERA",
            "-o",
            "OUT",
            "--backend",
            "cpu",
            "--water-levels",
            "31.0,31.4",
        ],
        &["preview", "CAMERA", "-o", "OUT"],
    ] {
        let line = refused(&huge, args);
        assert!(
            line.contains("camera.width") && line.contains("65536 x 65536"),
            "{args:?}: {line}"
        );
    }
}
