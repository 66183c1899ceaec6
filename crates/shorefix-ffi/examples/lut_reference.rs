//! The Rust sampler's answers for `examples/c/lut_example.c`: the same map,
//! the same sub-pixels, the same line format, from `shorefix_lut::Lut`
//! directly (not the ABI), so `scripts/test-ffi.sh` compares the whole C
//! path with the sampler (with `compare`).
//!
//! `cargo run -p shorefix-ffi --example lut_reference -- MAP.exr`
#![allow(clippy::print_stdout)]

use shorefix_lut::{LevelSampleError, Lut, Sample, SampleError};

/// The C ABI's status words (sf_status_str).
fn word(e: SampleError) -> &'static str {
    match e {
        SampleError::NotFinite => "invalid_input",
        SampleError::OutsideImage => "outside_image",
        SampleError::NoIntersection => "no_intersection",
        SampleError::NoSurfacePoint => "no_convergence",
    }
}

fn print(prefix: &str, u: f64, v: f64, r: Result<Sample, &str>) {
    match r {
        Ok(s) => println!(
            "{prefix}sample {u:?} {v:?} ok {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
            s.lat_deg,
            s.lon_deg,
            s.h_m,
            s.east_m,
            s.north_m,
            s.range_m,
            s.footprint_along_m,
            s.footprint_cross_m
        ),
        Err(w) => println!("{prefix}sample {u:?} {v:?} {w}"),
    }
}

fn line(lut: &Lut, u: f64, v: f64) {
    print("", u, v, lut.sample(u, v).map_err(word));
}

fn level_line(lut: &Lut, u: f64, v: f64, level: f64) {
    let r = lut.sample_at_level(u, v, level).map_err(|e| match e {
        LevelSampleError::LevelNotFinite => "invalid_input",
        LevelSampleError::LevelOutOfRange { .. } => "level_out_of_range",
        LevelSampleError::Sample(e) => word(e),
    });
    print(&format!("level {level:?} "), u, v, r);
}

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: lut_reference MAP.exr");
        std::process::exit(2);
    };
    let lut = match Lut::open(&path) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("lut_reference: {e}");
            std::process::exit(1);
        }
    };
    let (w, h) = (lut.width(), lut.height());
    println!("dimensions {w} {h}");
    let o = lut.header().origin;
    println!("origin {:?} {:?} {:?}", o.lat_deg, o.lon_deg, o.h_m);
    for b in 0..12u32 {
        for a in 0..16u32 {
            let u = f64::from((a * (w - 1)) / 15);
            let v = f64::from((b * (h - 1)) / 11);
            line(&lut, u, v);
            line(&lut, u + 0.375, v + 0.625);
        }
    }
    let (wf, hf) = (f64::from(w), f64::from(h));
    for (u, v) in [
        (-0.5, -0.5),
        (wf - 0.5, hf - 0.5),
        (-0.5000001, 10.0),
        (10.0, hf - 0.4999),
    ] {
        line(&lut, u, v);
    }
    let row = f64::from((8 * (h - 1)) / 11);
    let ok = (0..16u32)
        .filter(|a| lut.sample(f64::from((a * (w - 1)) / 15), row).is_ok())
        .count();
    println!("batch sample 16 ok {ok}");

    // Water levels: each layer's own level, a quarter and half way
    // between neighbours, and just outside the layers; on every third pixel
    // of the grid above (a map of one height has one level).
    let levels: Vec<f64> = lut.levels().iter().map(|l| l.level).collect();
    println!(
        "levels {} {}",
        levels.len(),
        levels
            .iter()
            .map(|l| format!("{l:?}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let mut at = levels.clone();
    for p in levels.windows(2) {
        if let [a, b] = p {
            at.push(a + 0.25 * (b - a));
            at.push(a + 0.5 * (b - a));
        }
    }
    if let (Some(lo), Some(hi)) = (levels.first(), levels.last()) {
        at.push(lo - 0.25);
        at.push(hi + 0.25);
    }
    for &level in &at {
        for b in 0..12u32 {
            for a in (0..16u32).filter(|a| (a + b) % 3 == 0) {
                let u = f64::from((a * (w - 1)) / 15);
                let v = f64::from((b * (h - 1)) / 11);
                level_line(&lut, u, v, level);
                level_line(&lut, u + 0.375, v + 0.625, level);
            }
        }
    }
    if let [a, b, ..] = levels[..] {
        let mid = a + 0.5 * (b - a);
        let ok = (0..16u32)
            .filter(|a| {
                lut.sample_at_level(f64::from((a * (w - 1)) / 15), row, mid)
                    .is_ok()
            })
            .count();
        println!("batch level sample 16 ok {ok}");
    }
}
