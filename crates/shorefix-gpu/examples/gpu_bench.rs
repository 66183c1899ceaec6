//! Times a full-frame GPU lookup map and reports its memory (results in
//! `docs/performance-history.md`, "GPU generator").
//!
//! ```text
//! cargo run --release -p shorefix-gpu --example gpu_bench -- [4k|8k] [CAMERA.toml] [REPEATS]
//! /usr/bin/time -v target/release/examples/gpu_bench 8k     # peak RSS
//! ```
//!
//! The camera (default `examples/cameras/cliff200.toml`, a 3840 × 2160 lens)
//! is rescaled to the requested frame (intrinsics scaled, pixel centres kept).
//! The seven channels are allocated once, before timing; the generator writes
//! straight into them. Printed: adapter, frame, time per map (first run and
//! best of the repeats), pixels per second, valid fraction, the channels'
//! bytes and, on Linux, the process's peak RSS (VmHWM) against them.

use std::path::PathBuf;
use std::time::Instant;

use shorefix_core::Camera;
use shorefix_gpu::GpuGenerator;

fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let size = args.next().unwrap_or_else(|| "4k".to_string());
    let (width, height) = match size.as_str() {
        "4k" => (3840u32, 2160u32),
        "8k" => (7680, 4320),
        other => return Err(format!("frame size {other}: expected 4k or 8k").into()),
    };
    let camera_path = args.next().map(PathBuf::from).unwrap_or_else(|| {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/cameras/cliff200.toml")
    });
    let repeats: usize = args.next().map_or(Ok(3), |s| s.parse())?;

    let text = std::fs::read_to_string(&camera_path)?;
    let mut config = shorefix_config::parse(&text)?;
    let k = f64::from(width) / f64::from(config.lens.width);
    let l = &mut config.lens;
    l.fx *= k;
    l.fy *= k;
    l.skew *= k;
    l.cx = (l.cx + 0.5) * k - 0.5;
    l.cy = (l.cy + 0.5) * f64::from(height) / f64::from(l.height) - 0.5;
    l.width = width;
    l.height = height;
    let camera = Camera::new(&config)?;

    let t0 = Instant::now();
    let gpu = GpuGenerator::new()?;
    let init_s = t0.elapsed().as_secs_f64();
    let plan = gpu.plan(width, height);
    println!("adapter: {}", gpu.describe());
    println!(
        "frame: {width}x{height} ({}), camera {}, tiles of {}x{} ({:.1} MiB), device init {init_s:.2} s",
        size,
        camera_path.file_name().map_or("?".into(), |n| n.to_string_lossy()),
        plan.cols,
        plan.rows,
        plan.tile_bytes() as f64 / f64::from(1 << 20),
    );

    let n = width as usize * height as usize;
    let mut planes: Vec<Vec<f32>> = (0..7).map(|_| vec![0.0f32; n]).collect();
    let channel_bytes = (7 * n * 4) as u64;
    let mut times = Vec::new();
    for _ in 0..repeats.max(1) {
        let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
            unreachable!("seven planes")
        };
        let t = Instant::now();
        gpu.generate(&camera, [a, b, c, d, e, f, g], &mut |_| {})?;
        times.push(t.elapsed().as_secs_f64());
    }
    let best = times.iter().copied().fold(f64::INFINITY, f64::min);
    let valid = planes[2].iter().filter(|x| x.is_finite()).count();
    println!(
        "map: first {:.3} s, best of {} {:.3} s, {:.1} Mpixel/s, valid {:.1} %",
        times[0],
        times.len(),
        best,
        n as f64 / best / 1e6,
        100.0 * valid as f64 / n as f64
    );
    match peak_rss_bytes() {
        Some(rss) => println!(
            "memory: channels {:.1} MiB, peak RSS {:.1} MiB = {:.3} x channels",
            channel_bytes as f64 / f64::from(1 << 20),
            rss as f64 / f64::from(1 << 20),
            rss as f64 / channel_bytes as f64
        ),
        None => println!(
            "memory: channels {:.1} MiB (peak RSS: use /usr/bin/time -v)",
            channel_bytes as f64 / f64::from(1 << 20)
        ),
    }
    Ok(())
}
