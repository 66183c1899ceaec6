//! Every input is read under a size cap (`docs/files.md`): an endless
//! stream (`/dev/zero`) or an oversized file is one error line naming the
//! file and the cap, never the end of the machine's memory. The runs are
//! made under `ulimit -v` so that a reader without a cap fails here rather
//! than exhausting the machine.

use std::path::{Path, PathBuf};

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/).
const TOML: &str = include_str!("../../../tests/data/cameras/gdynia-64x36.toml");

/// Address space the runs get, KiB (1.5 GiB: far above what a run needs,
/// below the 2 GiB geoid grid of the last test).
const ADDRESS_SPACE_KIB: u64 = 1536 * 1024;

struct Run {
    code: Option<i32>,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" \"$@\""
        ))
        .arg(assert_cmd::cargo::cargo_bin("shorefix"))
        .args(args)
        .output()
        .expect("runs");
    Run {
        code: out.status.code(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn one_line_error(r: &Run, needles: &[&str]) {
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "stderr lacks {n:?}: {}", r.stderr);
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path().to_path_buf();
    std::fs::write(d.join("cam.toml"), TOML).expect("camera");
    (dir, d)
}

/// A sparse file of `len` bytes (nothing written, nothing stored).
fn sparse(p: &Path, len: u64) {
    std::fs::File::create(p)
        .expect("create")
        .set_len(len)
        .expect("set_len");
}

#[test]
fn an_endless_camera_file_is_refused_at_its_cap() {
    let r = run(&["locate", "/dev/zero", "1", "2"]);
    one_line_error(&r, &["/dev/zero", "camera file", "1 MiB"]);
    let r = run(&["project", "/dev/zero", "54.5", "18.6"]);
    one_line_error(&r, &["/dev/zero", "1 MiB"]);
}

#[test]
fn a_camera_file_over_its_cap_is_refused_even_when_valid() {
    let (_dir, d) = setup();
    let big = d.join("big.toml");
    let mut text = String::from(TOML);
    let pad = "# padding padding padding padding padding padding padding padding\n";
    while text.len() <= 1 << 20 {
        text.push_str(pad);
    }
    std::fs::write(&big, text).expect("big");
    let r = run(&["locate", s(&big), "30", "30"]);
    one_line_error(&r, &["big.toml", "camera file", "1 MiB"]);
}

#[test]
fn an_endless_points_file_is_refused_at_its_cap() {
    let (_dir, d) = setup();
    let out = d.join("out.toml");
    let r = run(&[
        "calibrate",
        s(&d.join("cam.toml")),
        "/dev/zero",
        "-o",
        s(&out),
    ]);
    one_line_error(&r, &["/dev/zero", "points file", "64 MiB"]);
    let r = run(&[
        "preview",
        s(&d.join("cam.toml")),
        "--points",
        "/dev/zero",
        "-o",
        s(&d.join("p.png")),
    ]);
    one_line_error(&r, &["/dev/zero", "points file", "64 MiB"]);
    assert!(!out.exists());
}

#[test]
fn a_frame_over_its_cap_is_refused_before_it_is_read() {
    let (_dir, d) = setup();
    let frame = d.join("frame.png");
    sparse(&frame, (1 << 30) + 1);
    let r = run(&[
        "preview",
        s(&d.join("cam.toml")),
        "--frame",
        s(&frame),
        "-o",
        s(&d.join("p.png")),
    ]);
    one_line_error(&r, &["--frame", "frame.png", "1 GiB"]);
}

#[test]
fn a_geoid_grid_over_its_cap_is_refused_before_it_is_read() {
    let (_dir, d) = setup();
    sparse(&d.join("big.gtx"), (2 << 30) + 1);
    let cam = d.join("datum.toml");
    std::fs::write(&cam, format!("{TOML}[datum]\ngeoid_grid = \"big.gtx\"\n")).expect("camera");
    let r = run(&["locate", s(&cam), "30", "30"]);
    one_line_error(&r, &["big.gtx", "geoid grid", "2 GiB"]);
}
