//! A `shorefix lut` killed while it writes leaves no temporary: SIGINT,
//! SIGTERM and SIGHUP remove it at once (exit status 128 + the signal);
//! after SIGKILL the next run in that folder removes it; a live run's
//! temporary is never removed by another run.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Stdio};
use std::time::{Duration, Instant};

/// A 1280 × 720 camera: a map that takes seconds to make in a debug build,
/// so each run is killed while it writes.
const BIG: &str = "[camera]\nwidth = 1280\nheight = 720\nfx = 1466.7\nfy = 1466.7\ncx = 639.5\ncy = 359.5\n\
distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]\n\
[pose]\ncamera = { lat = 54.5330, lon = 18.5630, h = 73.0 }\ntarget = { lat = 54.5420, lon = 18.5900, h = 31.4 }\n";
/// A map made in well under a second.
/// The Gdynia test camera, 64 × 36 (tests/data/cameras/).
const SMALL: &str = include_str!("../../../tests/data/cameras/gdynia-64x36.toml");

fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path().to_path_buf();
    std::fs::write(d.join("big.toml"), BIG).expect("camera");
    std::fs::write(d.join("small.toml"), SMALL).expect("camera");
    (dir, d)
}

/// `shorefix lut CAMERA -o OUT --backend cpu` in the background, with the
/// signals this test sends at their default dispositions (a test runner
/// started in the background may pass SIGINT on ignored).
/// A run that is killed when the test ends, passed or failed.
struct Run(Child);

impl Drop for Run {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn spawn_lut(camera: &Path, out: &Path) -> Run {
    let mut c = std::process::Command::new(assert_cmd::cargo::cargo_bin("shorefix"));
    c.args(["lut", "--backend", "cpu", "-o"])
        .arg(out)
        .arg(camera)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    // SAFETY: signal() is async-signal-safe; nothing else runs between fork
    // and exec.
    unsafe {
        c.pre_exec(|| {
            for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
                libc::signal(sig, libc::SIG_DFL);
            }
            Ok(())
        });
    }
    Run(c.spawn().expect("spawns"))
}

/// The hidden temporaries in `dir` (names starting with `.`).
fn temporaries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read_dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    v.sort();
    v
}

/// Waits until `child` has a temporary in `dir` that is not in `before`.
fn wait_for_temporary(run: &mut Run, dir: &Path, before: &[String]) -> String {
    let child = &mut run.0;
    let start = Instant::now();
    loop {
        if let Some(t) = temporaries(dir).into_iter().find(|t| !before.contains(t)) {
            return t;
        }
        if let Ok(Some(st)) = child.try_wait() {
            panic!("lut ended ({st}) before a temporary was seen");
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no temporary appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn kill(run: &Run, sig: i32) {
    // SAFETY: kill() on our own child's pid.
    let r = unsafe { libc::kill(run.0.id() as libc::pid_t, sig) };
    assert_eq!(r, 0, "kill");
}

#[test]
fn sigint_sigterm_and_sighup_remove_the_temporary() {
    let (_dir, d) = setup();
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        let mut child = spawn_lut(&d.join("big.toml"), &d.join("map.exr"));
        wait_for_temporary(&mut child, &d, &[]);
        kill(&child, sig);
        let st = child.0.wait().expect("waits");
        assert_eq!(st.code(), Some(128 + sig), "signal {sig}: {st}");
        assert_eq!(temporaries(&d), Vec::<String>::new(), "signal {sig}");
        assert!(!d.join("map.exr").exists());
    }
}

#[test]
fn after_sigkill_the_next_run_removes_the_stale_temporary_but_not_a_live_one() {
    let (_dir, d) = setup();
    // A run killed outright: its temporary stays behind.
    let mut dead = spawn_lut(&d.join("big.toml"), &d.join("dead.exr"));
    let stale = wait_for_temporary(&mut dead, &d, &[]);
    kill(&dead, libc::SIGKILL);
    dead.0.wait().expect("waits");
    assert_eq!(temporaries(&d), std::slice::from_ref(&stale));

    // A live run writing into the same folder.
    let mut live = spawn_lut(&d.join("big.toml"), &d.join("live.exr"));
    let live_tmp = wait_for_temporary(&mut live, &d, std::slice::from_ref(&stale));

    // The next run removes the dead run's temporary, not the live one's.
    let st = std::process::Command::new(assert_cmd::cargo::cargo_bin("shorefix"))
        .args(["lut", "--backend", "cpu", "-o"])
        .arg(d.join("small.exr"))
        .arg(d.join("small.toml"))
        .output()
        .expect("runs");
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let left = temporaries(&d);
    assert!(
        !left.contains(&stale),
        "the stale temporary is still there: {left:?}"
    );
    assert!(
        left.contains(&live_tmp),
        "the live run's temporary was removed: {left:?}"
    );
    assert!(
        live.0.try_wait().expect("try_wait").is_none(),
        "the live run ended"
    );
    kill(&live, libc::SIGTERM);
    live.0.wait().expect("waits");
    assert_eq!(temporaries(&d), Vec::<String>::new());
    assert!(d.join("small.exr").is_file());
}
