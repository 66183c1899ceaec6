//! The fuzzers' saved inputs (`tests/data/fuzz/TARGET/*`, see
//! `scripts/fuzz.sh`) replayed through the fuzz targets' own checks
//! (`fuzz/src/checks.rs`) on the stable build: each must be refused or pass
//! its target's properties, without a panic.

#[allow(dead_code)] // only the three entry points are called here
#[path = "../../../fuzz/src/checks.rs"]
mod checks;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

fn replay(target: &str, check: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/fuzz")
        .join(target);
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.is_file() && p.extension().is_none_or(|x| x != "md"))
        .collect();
    entries.sort();
    let mut failed = Vec::new();
    for path in &entries {
        let bytes = std::fs::read(path).expect("readable");
        if catch_unwind(AssertUnwindSafe(|| check(&bytes))).is_err() {
            failed.push(path.display().to_string());
        }
    }
    assert!(failed.is_empty(), "{target}: failing inputs {failed:?}");
    entries.len()
}

#[test]
fn camera_inputs() {
    assert!(replay("camera", checks::camera) > 0);
}

#[test]
fn points_inputs() {
    assert!(replay("points", checks::points) > 0);
}

#[test]
fn lut_open_inputs() {
    // The 1 180-byte header declaring 100 000 × 100 000 pixels among them:
    // refused before any allocation.
    assert!(replay("lut_open", checks::lut_open) > 0);
}
