//! Writes and opens maps for measuring their memory (peak RSS under
//! `/usr/bin/time -v`; `docs/map.md`, "Limits"):
//!
//! ```text
//! map_memory write CAMERA.toml OUT.exr COMPRESSION   # what `shorefix lut --backend cpu` runs
//! map_memory levels CAMERA.toml OUT.exr N            # N layers 0.1 m apart from the surface up
//! map_memory open MAP.exr                            # Lut::open
//! ```
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use shorefix_lut::{generate_cpu, write_cpu_exr, write_exr_levels, Lut, MapCompression, MapLevel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize| args.get(k).map(String::as_str).ok_or("missing argument");
    match arg(0)? {
        "write" => {
            let text = std::fs::read_to_string(arg(1)?)?;
            let camera = shorefix_config::load_str(&text)?;
            let c: MapCompression = arg(3)?.parse()?;
            let s = write_cpu_exr(Path::new(arg(2)?), &camera, &text, c, &mut |_| {})?;
            println!("{} pixels, {} valid", s.pixels, s.valid);
        }
        "levels" => {
            let text = std::fs::read_to_string(arg(1)?)?;
            let camera = shorefix_config::load_str(&text)?;
            let n: usize = arg(3)?.parse()?;
            let h0 = camera.surface_height();
            let levels: Vec<MapLevel> = (0..n)
                .map(|k| MapLevel {
                    level: h0 + 0.1 * k as f64,
                    level_h: h0 + 0.1 * k as f64,
                })
                .collect();
            write_exr_levels(
                Path::new(arg(2)?),
                &camera,
                &text,
                &levels,
                MapCompression::Zip,
                &mut |_, cam, ch| generate_cpu(cam, ch.as_mut_slices(), &mut |_| {}),
                &mut |_| {},
            )?;
        }
        "open" => {
            let lut = Lut::open(arg(1)?)?;
            println!(
                "{}x{} pixels, {} levels",
                lut.width(),
                lut.height(),
                lut.levels().len()
            );
        }
        other => return Err(format!("unknown command {other:?}").into()),
    }
    Ok(())
}
