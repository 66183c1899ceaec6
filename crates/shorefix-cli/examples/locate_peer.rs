//! The fastest fair peer of `shorefix locate --input`: the same points file
//! parsed into memory first (not timed), then `Camera::locate` of every
//! point on every core (rayon, as the command line does), its results
//! summed so that nothing is optimised away and nothing written.
//!
//! `cargo run --release -p shorefix-cli --example locate_peer -- CAMERA.toml POINTS.txt`
//!
//! POINTS.txt: one `u v` pair a line. Prints the points, the seconds of the
//! locate loop and its rate; compare with
//! `time shorefix locate CAMERA.toml --input POINTS.txt > /dev/null`.

use std::time::Instant;

use rayon::prelude::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        eprintln!("usage: locate_peer CAMERA.toml POINTS.txt");
        std::process::exit(1);
    }
    let (camera, _) = shorefix_config::load(std::path::Path::new(&args[1])).unwrap_or_else(|e| {
        eprintln!("{}", e.0);
        std::process::exit(1)
    });
    let text = std::fs::read_to_string(&args[2]).unwrap_or_else(|e| {
        eprintln!("{}: {e}", args[2]);
        std::process::exit(1)
    });
    let points: Vec<(f64, f64)> = text
        .lines()
        .filter_map(|l| {
            let mut it = l.split_ascii_whitespace().map(|x| x.parse::<f64>());
            match (it.next(), it.next()) {
                (Some(Ok(u)), Some(Ok(v))) => Some((u, v)),
                _ => None,
            }
        })
        .collect();
    drop(text);
    let start = Instant::now();
    let (ok, sum) = points
        .par_chunks(4096)
        .map(|c| {
            c.iter().fold((0u64, 0.0f64), |(n, s), &(u, v)| {
                match camera.locate(u, v) {
                    Ok(f) => (n + 1, s + f.lat_deg + f.range_m + f.footprint_along_m),
                    Err(_) => (n, s),
                }
            })
        })
        .reduce(|| (0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    let secs = start.elapsed().as_secs_f64();
    println!(
        "{} points ({ok} ok, checksum {sum:.6e}), locate on {} threads: {secs:.3} s, {:.2} M points/s",
        points.len(),
        rayon::current_num_threads(),
        points.len() as f64 / secs / 1e6
    );
}
