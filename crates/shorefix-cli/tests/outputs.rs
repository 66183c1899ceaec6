//! Where `-o` writes: FIFOs and character devices written into (never
//! replaced), symlinks followed to the file they name, folders and sockets
//! refused, an output that is one of the inputs refused, temporaries that
//! cannot be steered by a planted symlink. None of this touches the
//! machine's `/dev/null`; `/dev/full` is only written to, and checked to be
//! a character device afterwards.

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;

use assert_cmd::Command;

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/).
const TOML: &str = include_str!("../../../tests/data/cameras/gdynia-64x36.toml");

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = Command::cargo_bin("shorefix")
        .expect("binary")
        .args(args)
        .output()
        .expect("runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A folder with the small camera (`cam.toml`), the Gdynia camera
/// (`gdynia.toml`) and its points (`points.csv`).
fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path().to_path_buf();
    std::fs::write(d.join("cam.toml"), TOML).expect("camera");
    std::fs::copy(
        root().join("examples/cameras/gdynia.toml"),
        d.join("gdynia.toml"),
    )
    .expect("gdynia");
    std::fs::copy(
        root().join("examples/points/gdynia.csv"),
        d.join("points.csv"),
    )
    .expect("points");
    (dir, d)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// stderr less `lut`'s line saying which backend runs.
fn errors(r: &Run) -> Vec<&str> {
    r.stderr
        .lines()
        .filter(|l| !l.ends_with(" — using the CPU"))
        .collect()
}

fn one_line_error(r: &Run, needles: &[&str]) {
    assert_eq!(r.code, Some(1), "stdout {} stderr {}", r.stdout, r.stderr);
    assert_eq!(errors(r).len(), 1, "{}", r.stderr);
    for n in needles {
        assert!(r.stderr.contains(n), "stderr lacks {n:?}: {}", r.stderr);
    }
}

/// The three writing commands, each writing to `out`.
fn writers<'a>(d: &'a Path, out: &'a str) -> Vec<Vec<String>> {
    let p = |n: &str| d.join(n).to_string_lossy().into_owned();
    vec![
        vec![
            "calibrate".into(),
            p("gdynia.toml"),
            p("points.csv"),
            "-o".into(),
            out.into(),
        ],
        vec!["preview".into(), p("cam.toml"), "-o".into(), out.into()],
        vec![
            "lut".into(),
            p("cam.toml"),
            "--backend".into(),
            "cpu".into(),
            "-o".into(),
            out.into(),
        ],
    ]
}

fn mkfifo(p: &Path) {
    let st = std::process::Command::new("mkfifo")
        .arg(p)
        .status()
        .expect("mkfifo");
    assert!(st.success(), "mkfifo");
}

#[test]
fn a_fifo_output_is_written_into_not_replaced() {
    let (_dir, d) = setup();
    let fifo = d.join("out.fifo");
    for (args, magic) in writers(&d, s(&fifo)).iter().zip([
        &b"# Calibrated"[..],
        &b"\x89PNG"[..],
        &[0x76, 0x2f, 0x31, 0x01][..],
    ]) {
        mkfifo(&fifo);
        let (tx, rx) = std::sync::mpsc::channel();
        let path = fifo.clone();
        // The reader: opens the FIFO (blocks until the writer does) and reads
        // to the end. Left behind (not joined) if the writer never comes.
        std::thread::spawn(move || {
            let r = std::fs::read(&path);
            let _ = tx.send(r);
        });
        let r = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let kind = std::fs::symlink_metadata(&fifo)
            .expect("still there")
            .file_type();
        assert!(
            kind.is_fifo(),
            "{}: the FIFO was replaced ({kind:?}); {}",
            args[0],
            r.stderr
        );
        assert_eq!(r.code, Some(0), "{}: {}", args[0], r.stderr);
        let got = rx
            .recv_timeout(Duration::from_secs(60))
            .expect("the reader got the bytes")
            .expect("read");
        assert!(
            got.starts_with(magic),
            "{}: {:?}",
            args[0],
            &got[..got.len().min(16)]
        );
        assert_eq!(
            names(&d),
            ["cam.toml", "gdynia.toml", "out.fifo", "points.csv"]
        );
        std::fs::remove_file(&fifo).expect("rm fifo");
    }
}

#[test]
fn a_full_device_is_one_error_line_and_stays_a_character_device() {
    let full = Path::new("/dev/full");
    let is_char = || {
        std::fs::symlink_metadata(full)
            .map(|m| m.file_type().is_char_device())
            .unwrap_or(false)
    };
    if !is_char() {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "/dev/full is not a character device"
        );
        eprintln!("skipped: /dev/full is not a character device here");
        return;
    }
    let (_dir, d) = setup();
    for args in writers(&d, "/dev/full") {
        let r = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(is_char(), "{}: /dev/full was replaced", args[0]);
        one_line_error(&r, &["/dev/full", "No space left on device"]);
    }
    assert_eq!(names(&d), ["cam.toml", "gdynia.toml", "points.csv"]);
}

#[test]
fn a_symlinked_output_replaces_the_file_it_names_and_stays_a_link() {
    let (_dir, d) = setup();
    std::fs::create_dir(d.join("maps")).expect("maps");
    let link = d.join("out");
    for args in writers(&d, s(&link)) {
        std::fs::write(d.join("maps/real"), "old").expect("real");
        std::os::unix::fs::symlink("maps/real", &link).expect("symlink");
        let r = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert_eq!(r.code, Some(0), "{}: {}", args[0], r.stderr);
        let meta = std::fs::symlink_metadata(&link).expect("link");
        assert!(
            meta.file_type().is_symlink(),
            "{}: the link was replaced",
            args[0]
        );
        let real = std::fs::read(d.join("maps/real")).expect("real");
        assert_ne!(real, b"old", "{}: the linked file was not written", args[0]);
        // The temporary was made beside the file, and nothing is left over.
        assert_eq!(names(&d.join("maps")), ["real"]);
        assert_eq!(
            names(&d),
            ["cam.toml", "gdynia.toml", "maps", "out", "points.csv"]
        );
        std::fs::remove_file(&link).expect("rm link");
    }
}

#[test]
fn a_dangling_symlink_a_folder_and_a_socket_are_refused() {
    let (_dir, d) = setup();
    let dangling = d.join("dangling");
    std::os::unix::fs::symlink("nowhere.toml", &dangling).expect("symlink");
    let sock = d.join("sock");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).expect("bind");
    std::fs::create_dir(d.join("folder")).expect("folder");
    for (out, needle) in [
        (dangling.clone(), "does not exist"),
        (sock.clone(), "socket"),
        (d.join("folder"), "folder"),
    ] {
        for args in writers(&d, s(&out)) {
            let r = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
            one_line_error(&r, &[s(&out), needle]);
        }
    }
    assert!(std::fs::symlink_metadata(&dangling)
        .expect("link")
        .file_type()
        .is_symlink());
    assert!(std::fs::symlink_metadata(&sock)
        .expect("socket")
        .file_type()
        .is_socket());
    assert_eq!(
        names(&d),
        [
            "cam.toml",
            "dangling",
            "folder",
            "gdynia.toml",
            "points.csv",
            "sock"
        ]
    );
    assert!(names(&d.join("folder")).is_empty());
}

#[test]
fn an_output_that_is_an_input_is_refused_naming_both() {
    let (_dir, d) = setup();
    let p = |n: &str| d.join(n).to_string_lossy().into_owned();
    std::fs::hard_link(d.join("points.csv"), d.join("survey.csv")).expect("hard link");
    std::os::unix::fs::symlink("cam.toml", d.join("cam-link.toml")).expect("symlink");
    let frame = d.join("frame.png");
    image::RgbImage::new(64, 36).save(&frame).expect("frame");
    let before: Vec<(String, Vec<u8>)> = names(&d)
        .into_iter()
        .filter(|n| n != "cam-link.toml")
        .map(|n| (n.clone(), std::fs::read(d.join(&n)).expect("read")))
        .collect();
    let cases: Vec<(Vec<String>, &str, &str)> = vec![
        (
            vec![
                "lut".into(),
                p("cam.toml"),
                "--backend".into(),
                "cpu".into(),
                "-o".into(),
                p("cam.toml"),
            ],
            "cam.toml",
            "camera file",
        ),
        (
            vec![
                "lut".into(),
                p("cam.toml"),
                "--backend".into(),
                "cpu".into(),
                "-o".into(),
                p("cam-link.toml"),
            ],
            "cam-link.toml",
            "camera file",
        ),
        (
            vec!["preview".into(), p("cam.toml"), "-o".into(), p("cam.toml")],
            "cam.toml",
            "camera file",
        ),
        (
            vec![
                "preview".into(),
                p("cam.toml"),
                "--frame".into(),
                p("frame.png"),
                "-o".into(),
                p("frame.png"),
            ],
            "frame.png",
            "--frame",
        ),
        (
            vec![
                "preview".into(),
                p("gdynia.toml"),
                "--points".into(),
                p("points.csv"),
                "-o".into(),
                p("survey.csv"),
            ],
            "survey.csv",
            "points.csv",
        ),
        (
            vec![
                "calibrate".into(),
                p("gdynia.toml"),
                p("points.csv"),
                "-o".into(),
                p("points.csv"),
            ],
            "points.csv",
            "points file",
        ),
        (
            vec![
                "calibrate".into(),
                p("gdynia.toml"),
                p("points.csv"),
                "-o".into(),
                p("survey.csv"),
            ],
            "survey.csv",
            "points file",
        ),
    ];
    for (args, out, which) in cases {
        let r = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
        one_line_error(&r, &[out, which, "same file"]);
    }
    for (n, bytes) in before {
        assert_eq!(
            std::fs::read(d.join(&n)).expect("read"),
            bytes,
            "{n} was changed"
        );
    }
    // Calibrating a camera file in place stays allowed.
    let r = run(&[
        "calibrate",
        &p("gdynia.toml"),
        &p("points.csv"),
        "-o",
        &p("gdynia.toml"),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let text = std::fs::read_to_string(d.join("gdynia.toml")).expect("read");
    assert!(
        text.starts_with("# Calibrated by `shorefix calibrate`"),
        "{text}"
    );
}

#[test]
fn planted_symlinks_at_pid_named_temporaries_are_not_followed() {
    // What the review did: symlinks at `.out.toml.tmp<PID>` for the next
    // process ids, pointing at a file the run must not touch.
    let (_dir, d) = setup();
    let victim = d.join("VICTIM");
    std::fs::write(&victim, "precious").expect("victim");
    let last: u32 = std::fs::read_to_string("/proc/sys/kernel/ns_last_pid")
        .ok()
        .and_then(|t| t.trim().parse().ok())
        .unwrap_or(0);
    if last == 0 {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "no ns_last_pid");
        eprintln!("skipped: /proc/sys/kernel/ns_last_pid is not readable");
        return;
    }
    for pid in last + 1..last + 400 {
        for n in ["out.toml", "out.png"] {
            let _ = std::os::unix::fs::symlink(&victim, d.join(format!(".{n}.tmp{pid}")));
        }
    }
    let out_toml = d.join("out.toml");
    let out_png = d.join("out.png");
    let r = run(&[
        "calibrate",
        s(&d.join("gdynia.toml")),
        s(&d.join("points.csv")),
        "-o",
        s(&out_toml),
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let r = run(&["preview", s(&d.join("cam.toml")), "-o", s(&out_png)]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(
        std::fs::read_to_string(&victim).expect("victim"),
        "precious"
    );
    assert!(std::fs::symlink_metadata(&out_toml).expect("out").is_file());
    assert!(std::fs::symlink_metadata(&out_png).expect("out").is_file());
}

/// Runs `args` with stdout on `/dev/full`.
fn to_full(args: &[&str]) -> Run {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let out = std::process::Command::new(assert_cmd::cargo::cargo_bin("shorefix"))
        .args(args)
        .stdout(Stdio::from(full))
        .output()
        .expect("runs");
    Run {
        code: out.status.code(),
        stdout: String::new(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs `args` with stdout a pipe whose reading end is already closed.
fn to_closed_pipe(args: &[&str]) -> Run {
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("shorefix"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns");
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("waits");
    Run {
        code: out.status.code(),
        stdout: String::new(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn stdout_on_a_full_device_is_one_error_line_not_a_panic() {
    let (_dir, d) = setup();
    let cam = d.join("cam.toml");
    let png = d.join("p.png");
    let map = d.join("m.exr");
    let cases: Vec<Vec<&str>> = vec![
        vec!["--help"],
        vec!["--version"],
        vec!["lut", "--help"],
        vec!["lut", s(&cam), "--backend", "cpu", "-o", s(&map)],
        vec!["preview", s(&cam), "-o", s(&png)],
        vec!["locate", s(&cam), "30", "30"],
        vec!["project", s(&cam), "54.54", "18.59"],
    ];
    for args in cases {
        let r = to_full(&args);
        assert_eq!(r.code, Some(1), "{args:?}: {}", r.stderr);
        assert_eq!(errors(&r).len(), 1, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("stdout") && r.stderr.contains("No space left"),
            "{args:?}: {}",
            r.stderr
        );
        assert!(!r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
    }
}

#[test]
fn stdout_on_a_closed_pipe_ends_quietly() {
    let (_dir, d) = setup();
    let cam = d.join("cam.toml");
    let png = d.join("p.png");
    let map = d.join("m.exr");
    let cases: Vec<Vec<&str>> = vec![
        vec!["--help"],
        vec!["--version"],
        vec!["lut", s(&cam), "--backend", "cpu", "-o", s(&map)],
        vec!["preview", s(&cam), "-o", s(&png)],
        vec!["locate", s(&cam), "30", "30"],
    ];
    for args in cases {
        let r = to_closed_pipe(&args);
        assert_eq!(r.code, Some(0), "{args:?}: {}", r.stderr);
        assert!(!r.stderr.contains("panicked"), "{args:?}: {}", r.stderr);
    }
    assert!(map.is_file() && png.is_file());
}

#[test]
fn an_output_to_stdout_gets_the_bytes_alone_and_the_report_goes_to_stderr() {
    let (_dir, d) = setup();
    let p = |n: &str| d.join(n).to_string_lossy().into_owned();
    let bytes = |args: &[&str]| {
        let out = Command::cargo_bin("shorefix")
            .expect("binary")
            .args(args)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert_eq!(out.status.code(), Some(0), "{args:?}: {err}");
        (out.stdout, err)
    };
    let (png, err) = bytes(&["preview", &p("cam.toml"), "-o", "/dev/stdout"]);
    assert!(
        png.ends_with(b"IEND\xaeB`\x82"),
        "trailing bytes after the PNG"
    );
    assert!(err.contains("wrote /dev/stdout (64x36)"), "{err}");
    let (toml, err) = bytes(&[
        "calibrate",
        &p("gdynia.toml"),
        &p("points.csv"),
        "-o",
        "/dev/stdout",
    ]);
    let text = String::from_utf8(toml).expect("utf-8");
    shorefix_config::load_str(&text).expect("stdout is the camera file alone");
    assert!(err.contains("wrote /dev/stdout"), "{err}");
    let (exr, err) = bytes(&[
        "lut",
        &p("cam.toml"),
        "--backend",
        "cpu",
        "-o",
        "/dev/stdout",
    ]);
    assert!(exr.starts_with(&[0x76, 0x2f, 0x31, 0x01]));
    assert!(
        !String::from_utf8_lossy(&exr).contains("pixels"),
        "the summary is in the map"
    );
    assert!(err.contains("/dev/stdout: 64x36 = 2304 pixels"), "{err}");
}
