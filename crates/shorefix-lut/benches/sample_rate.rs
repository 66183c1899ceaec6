//! Sampling rate of `Lut::sample` and `Lut::sample_local` on the 4K map of
//! the bundled `cliff200` camera, best of alternating rounds, each printed
//! beside a clock probe: a loop of one dependent integer addition per cycle
//! (on x86-64), so that a rate can be read as samples per thousand cycles on
//! a machine whose speed changes from minute to minute (BENCHMARKS.md,
//! "Lookup maps, sixth round"). Each sample's whole result is kept
//! (`black_box`), as a tracker that uses it would.
//!
//! `cargo bench -p shorefix-lut --bench sample_rate`
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use shorefix_lut::{generate_cpu, Channels, Lut};

mod common;

/// Dependent additions per second, G/s: the core's clock when nothing else
/// holds it back (x86-64; `None` elsewhere).
fn probe() -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    {
        let n: u64 = 400_000_000;
        let t = Instant::now();
        let mut x: u64 = 0;
        for _ in 0..n {
            // SAFETY: one register addition, no memory, no flags read.
            unsafe { std::arch::asm!("add {0}, 1", inout(reg) x, options(nomem, nostack)) };
        }
        black_box(x);
        Some(n as f64 / t.elapsed().as_secs_f64() / 1e9)
    }
    #[cfg(not(target_arch = "x86_64"))]
    None
}

/// Samples per second over `pts`, `reps` times: the f64 position and the
/// local sample.
fn rates(lut: &Lut, pts: &[(f64, f64)], reps: usize) -> (f64, f64) {
    let n = (pts.len() * reps) as f64;
    let t = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for &(u, v) in pts {
            if let Ok(x) = lut.sample(black_box(u), black_box(v)) {
                acc += black_box(x).lat_deg;
            }
        }
    }
    let f64_rate = n / t.elapsed().as_secs_f64();
    let t = Instant::now();
    for _ in 0..reps {
        for &(u, v) in pts {
            if let Ok(x) = lut.sample_local(black_box(u), black_box(v)) {
                acc += black_box(x).east_m;
            }
        }
    }
    black_box(acc);
    (f64_rate, n / t.elapsed().as_secs_f64())
}

fn main() {
    let text = common::camera_text();
    let cam = shorefix_config::load_str(&text).expect("camera");
    let mut ch = Channels::for_camera(&cam);
    generate_cpu(&cam, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let lut = Lut::new(ch, &text).expect("opens");
    let (random, track) = common::random_and_track();
    for (name, pts) in [("track", &track), ("random", &random)] {
        let pts: Vec<_> = pts
            .iter()
            .copied()
            .filter(|&(u, v)| lut.sample(u, v).is_ok())
            .collect();
        let (mut best_f64, mut best_local) = (0.0f64, 0.0f64);
        for round in 0..5 {
            let before = probe();
            let (f, l) = rates(&lut, &pts, 1000);
            let after = probe();
            best_f64 = best_f64.max(f);
            best_local = best_local.max(l);
            let clock = match (before, after) {
                (Some(a), Some(b)) => format!("probe {a:.2} → {b:.2} G/s"),
                _ => "no probe".to_owned(),
            };
            println!(
                "{name} round {round}: sample {:.1} M/s, sample_local {:.1} M/s ({clock})",
                f / 1e6,
                l / 1e6
            );
        }
        println!(
            "{name} ({} points): best sample {:.1} M/s, best sample_local {:.1} M/s",
            pts.len(),
            best_f64 / 1e6,
            best_local / 1e6
        );
    }
}
