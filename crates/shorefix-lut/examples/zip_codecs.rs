//! ZIP block codecs measured against each other (BENCHMARKS.md, "ZIP
//! blocks: library against hand code"): the map of each camera is made
//! once, then written with each codec back to back, best of `RUNS` write
//! times, and the file size.
//!
//! ```text
//! cargo run --release -p shorefix-lut --example zip_codecs -- CAMERA.toml [CAMERA.toml …]
//! ```
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;
use std::time::Instant;

use shorefix_lut::{generate_cpu, write_exr_codec, Channels, Lut, MapCompression, ZipCodec};

/// Writes of each codec; the best counts.
const RUNS: usize = 5;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = tempfile::tempdir()?;
    for file in std::env::args().skip(1) {
        let (camera, text) = shorefix_config::load(Path::new(&file))?;
        let mut ch = Channels::for_camera(&camera);
        generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {})?;
        for codec in [ZipCodec::Hand, ZipCodec::Libdeflate, ZipCodec::Exr] {
            let path = dir.path().join("map.exr");
            let mut best = f64::INFINITY;
            for _ in 0..RUNS {
                let t = Instant::now();
                write_exr_codec(
                    &path,
                    &ch,
                    &camera,
                    &text,
                    MapCompression::Zip,
                    codec,
                    &mut |_| {},
                )?;
                best = best.min(t.elapsed().as_secs_f64());
            }
            let size = std::fs::metadata(&path)?.len();
            // Every codec's map opens: its pixel checksum (the same
            // samples) and the sparse check pass.
            Lut::open(&path)?;
            println!(
                "{file}\t{codec:?}\tbest of {RUNS}: {best:.3} s\t{size} bytes ({:.1} MB)",
                size as f64 / 1e6
            );
        }
    }
    Ok(())
}
