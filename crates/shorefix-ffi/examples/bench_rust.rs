//! The Rust side of the C ABI benchmark: `Camera::locate` over the same
//! camera and pixel grid as `examples/c/bench.c` (which calls
//! `sf_locate_batch`), so the two ns/pixel figures differ only by the cost of
//! the ABI. `cargo run --release -p shorefix-ffi --example bench_rust [-- REPS]`.
#![allow(clippy::print_stdout)]

use std::hint::black_box;
use std::time::Instant;

#[path = "scenario/mod.rs"]
mod scenario;

use shorefix_core::{Camera, Fix, LocateError};

const NU: usize = 192;
const NV: usize = 108;

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|r| r.parse().ok())
        .filter(|r| (1..=1000).contains(r))
        .unwrap_or(15);
    let config = scenario::config();
    let Ok(cam) = Camera::new(&config) else {
        eprintln!("bench_rust: invalid camera");
        std::process::exit(1);
    };
    let px: Vec<(f64, f64)> = (0..NV)
        .flat_map(|j| (0..NU).map(move |i| (10.0 * i as f64 + 0.25, 10.0 * j as f64 + 0.75)))
        .collect();
    let n = px.len();
    let mut out: Vec<Result<Fix, LocateError>> = vec![Err(LocateError::NotFinite); n];
    let mut t = Vec::with_capacity(reps);
    for r in 0..=reps {
        let t0 = Instant::now();
        for (p, o) in black_box(&px).iter().zip(out.iter_mut()) {
            *o = cam.locate(p.0, p.1);
        }
        black_box(&out);
        let dt = t0.elapsed().as_nanos() as f64 / n as f64;
        if r > 0 {
            t.push(dt); // r = 0: warm-up
        }
    }
    t.sort_by(f64::total_cmp);
    let ok = out.iter().filter(|o| o.is_ok()).count();
    println!(
        "rust_api Camera::locate: min {:.1} ns/pixel, median {:.1} ns/pixel ({n} pixels, {ok} on the water, x {reps})",
        t.first().copied().unwrap_or(f64::NAN),
        t.get(reps / 2).copied().unwrap_or(f64::NAN)
    );
}
