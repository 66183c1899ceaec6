//! Helpers of the integration tests: the reference files and the Python of
//! `target/venv-gen`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `tests/data/NAME`.
pub fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// The rows of a committed CSV (header skipped), split at commas.
pub fn csv(name: &str) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(data(name)).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(String::from).collect())
        .collect()
}

/// A number of a CSV cell.
pub fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

/// The venv's Python with cv2 and SciPy (`target/venv-gen`, made as the generators'
/// docs say, and by scripts/test), or `None` after printing "skipped";
/// under CI=true a missing venv fails the test.
pub fn venv_python(test: &str) -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let python = root.join("target/venv-gen/bin/python");
    let works = python.is_file()
        && std::process::Command::new(&python)
            .args(["-c", "import cv2, numpy, scipy.io"])
            .status()
            .is_ok_and(|s| s.success());
    if works {
        return Some(python);
    }
    let msg = format!(
        "{test}: skipped: no target/venv-gen with opencv-python-headless and scipy (python3 -m venv target/venv-gen && target/venv-gen/bin/pip install 'opencv-python-headless<5' numpy scipy)"
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}; CI=true needs it");
    }
    eprintln!("{msg}");
    println!("skipped");
    None
}
