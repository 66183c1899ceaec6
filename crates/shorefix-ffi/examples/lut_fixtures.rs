//! Writes the lookup-map fixtures of `examples/c/status_test.c` and
//! `examples/c/lut_example.c` into a folder: `good.exr` (a 192 × 108 map made by shorefix-lut), `levels.exr` (the same
//! camera at three water levels, a layered map) and one broken file per
//! `sf_lut_open` fault (`tests/support/fixtures.rs`).
//!
//! `cargo run -p shorefix-ffi --example lut_fixtures -- DIR`
#![allow(clippy::print_stdout)]

#[path = "../tests/support/fixtures.rs"]
mod fixtures;

fn main() {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: lut_fixtures DIR");
        std::process::exit(2);
    };
    let dir = std::path::PathBuf::from(dir);
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("lut_fixtures: {}: {e}", dir.display());
        std::process::exit(1);
    }
    match fixtures::write_all(&dir) {
        Ok(good) => println!(
            "lut_fixtures: {}, {} ({} levels) and {} broken files",
            good.display(),
            dir.join(fixtures::LAYERED).display(),
            fixtures::LEVELS.len(),
            fixtures::BROKEN.len() - 1
        ),
        Err(e) => {
            eprintln!("lut_fixtures: {e}");
            std::process::exit(1);
        }
    }
}
