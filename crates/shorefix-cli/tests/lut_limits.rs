//! `shorefix lut --water-levels` is bounded: more levels than a map may have
//! (64; opening holds 20 bytes per pixel per level) is a one-line error
//! naming the option, and nothing is written.

use assert_cmd::Command;

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/).
const TOML: &str = include_str!("../../../tests/data/cameras/gdynia-64x36.toml");

fn levels(n: usize) -> String {
    (0..n)
        .map(|k| format!("{:.1}", k as f64 * 0.1))
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn more_water_levels_than_a_map_may_have_is_a_one_line_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, TOML).expect("camera file");
    let map = dir.path().join("map.exr");
    for n in [65, 1000] {
        let out = Command::cargo_bin("shorefix")
            .expect("binary")
            .args(["lut"])
            .arg(&cam)
            .arg("-o")
            .arg(&map)
            .args(["--backend", "cpu", "--water-levels", &levels(n)])
            .output()
            .expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{n} levels: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.contains(&format!("--water-levels: {n} levels, at most 64")),
            "{stderr}"
        );
        assert!(!map.exists(), "{n} levels: a map was written");
    }
    // 64 is allowed and every layer opens.
    let out = Command::cargo_bin("shorefix")
        .expect("binary")
        .args(["lut"])
        .arg(&cam)
        .arg("-o")
        .arg(&map)
        .args(["--backend", "cpu", "--water-levels", &levels(64)])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lut = shorefix_lut::Lut::open(&map).expect("opens");
    assert_eq!(lut.levels().len(), 64);
}
