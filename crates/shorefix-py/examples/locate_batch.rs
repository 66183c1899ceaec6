//! The Rust side of the Python package's benchmark (BENCHMARKS.md, "Python
//! package"): `Camera::locate` over the points `bench/locate.py` makes, on
//! the rayon pool (as many threads as the Python side), best of `REPS`.
//!
//!     cargo run --release -p shorefix-py --example locate_batch -- CAMERA.toml [N] [REPS]
//!
//! Prints one line: `rust N POINTS SECONDS` (the best repetition) and the
//! thread count.

use std::time::Instant;

use rayon::prelude::*;
use shorefix_core::{Fix, LocateError};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: locate_batch CAMERA.toml [N] [REPS]")?;
    let n: usize = args.get(2).map_or(Ok(1_000_000), |s| s.parse())?;
    let reps: usize = args.get(3).map_or(Ok(5), |s| s.parse())?;
    let (camera, _) = shorefix_config::load(std::path::Path::new(path))?;
    let (w, h) = (
        f64::from(camera.lens().width),
        f64::from(camera.lens().height),
    );
    // The same points as bench/locate.py: a 1000-column grid over the frame.
    let cols = 1000usize;
    let rows = n.div_ceil(cols);
    let u: Vec<f64> = (0..n)
        .map(|k| (k % cols) as f64 * (w / cols as f64) + 0.25)
        .collect();
    let v: Vec<f64> = (0..n)
        .map(|k| (k / cols) as f64 * (h / rows as f64) + 0.125)
        .collect();
    let mut out: Vec<Result<Fix, LocateError>> = Vec::with_capacity(n);
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        u.par_iter()
            .zip(&v)
            .map(|(&u, &v)| camera.locate(u, v))
            .collect_into_vec(&mut out);
        best = best.min(t.elapsed().as_secs_f64());
    }
    let ok = out.iter().filter(|r| r.is_ok()).count();
    println!(
        "rust {n} points {best:.6} s ({} threads, {ok} on the water)",
        rayon::current_num_threads()
    );
    Ok(())
}
