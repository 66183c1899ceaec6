//! Writes a synthetic points file for `shorefix calibrate` of any size, for
//! benchmarks (docs/performance-history.md, "Calibration at scale"):
//!
//!     cargo run --release -p shorefix-cli --example synth_points -- \
//!         examples/cameras/gdynia.toml 1000000 > points.csv
//!
//! The points are what a known "true" camera sees — the file's pose turned by
//! yaw +0.35°, pitch −0.12°, roll +0.5° (explicit, at the file's surface
//! height) — so a calibration from the file's pose should find it. Control
//! points: sea pixels on a jittered grid below the horizon, located by the
//! true camera, every third raised 6–12 m (beacons), projected back by it
//! (`Camera::project`, so pixel and position agree to its rounding), then
//! 0.3 px of seeded Gaussian noise on the pixel. The grid keeps them at least
//! half a grid step apart, so no two coincide. Horizon points: one per 8
//! columns, on the true camera's horizon (bisection on `locate`) with the same
//! noise across it. Heights ellipsoidal; SplitMix64 seeded by the optional
//! third argument (default 1).

use std::io::{BufWriter, Write as _};
use std::path::Path;

use shorefix_core::calibrate::explicit_angles;
use shorefix_core::{Attitude, Camera, Geodetic};

/// (yaw, pitch, roll) of the true camera minus the file's pose, degrees.
const TRUE_OFFSETS: [f64; 3] = [0.35, -0.12, 0.5];
/// Pixel noise, pixels (1σ in u and in v).
const NOISE_PX: f64 = 0.3;
/// Grid jitter, as a fraction of the grid step either way.
const JITTER: f64 = 0.25;
/// Rows left out below the highest horizon pixel, pixels.
const HORIZON_MARGIN_PX: f64 = 10.0;

/// SplitMix64 with Box–Muller normals.
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, camera, count, rest @ ..] = args.as_slice() else {
        return Err("usage: synth_points CAMERA.toml COUNT [SEED]".into());
    };
    let n: usize = count.parse().map_err(|e| format!("COUNT: {e}"))?;
    let seed: u64 = match rest.first() {
        Some(s) => s.parse().map_err(|e| format!("SEED: {e}"))?,
        None => 1,
    };
    let (start, _) = shorefix_config::load(Path::new(camera))?;
    let a = explicit_angles(&start);
    let mut c = *start.config();
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: a.yaw_deg + TRUE_OFFSETS[0],
        pitch_deg: a.pitch_deg + TRUE_OFFSETS[1],
        roll_deg: a.roll_deg + TRUE_OFFSETS[2],
    };
    c.surface.height_m = Some(start.surface_height());
    let truth = Camera::new(&c)?;
    let (w, h) = (f64::from(c.lens.width), f64::from(c.lens.height));

    let mut rng = Rng(seed);
    let mut out = BufWriter::new(std::io::stdout().lock());
    writeln!(
        out,
        "# {n} synthetic control points for {camera} (crates/shorefix-cli/examples/synth_points.rs, seed {seed}):\n\
         # the pose turned by yaw {:+}, pitch {:+}, roll {:+} degrees, {NOISE_PX} px of pixel noise.\n\
         u,v,lat,lon,h",
        TRUE_OFFSETS[0], TRUE_OFFSETS[1], TRUE_OFFSETS[2]
    )?;
    let mut horizon = Vec::new();
    let mut u = 4.0;
    while u < w - 4.0 {
        if let Some(v) = truth.horizon_row(u, 60) {
            horizon.push((u, v));
        }
        u += 8.0;
    }
    let top = horizon.iter().map(|&(_, v)| v).fold(0.0, f64::max) + HORIZON_MARGIN_PX;
    if !(top < h - 1.0) {
        return Err("the camera sees no sea below its horizon".into());
    }
    // A square grid of 1.2 n cells over the sea rows (some pixels near its
    // edges see no water), filled row by row up to n.
    let step = ((h - top) * w / (1.2 * n as f64)).sqrt();
    let mut written = 0;
    let mut row = 0.0;
    'grid: while written < n {
        let v0 = top + (row + 0.5) * step;
        if v0 >= h - 0.5 {
            return Err(format!("only {written} sea pixels on the grid; ask for fewer").into());
        }
        let mut col = 0.0;
        while (col + 0.5) * step < w - 0.5 {
            let u = (col + 0.5 + JITTER * (2.0 * rng.uniform() - 1.0)) * step;
            let v = v0 + JITTER * (2.0 * rng.uniform() - 1.0) * step;
            col += 1.0;
            let Ok(f) = truth.locate(u, v) else {
                continue;
            };
            let raise = if written % 3 == 1 {
                6.0 + 6.0 * rng.uniform()
            } else {
                0.0
            };
            let g = Geodetic::new(f.lat_deg, f.lon_deg, f.h_m + raise);
            let Ok(px) = truth.project(g.lat_deg, g.lon_deg, g.h_m) else {
                continue;
            };
            let (mu, mv) = (
                px.u + NOISE_PX * rng.normal(),
                px.v + NOISE_PX * rng.normal(),
            );
            writeln!(
                out,
                "{mu:.4},{mv:.4},{:.10},{:.10},{:.4}",
                g.lat_deg, g.lon_deg, g.h_m
            )?;
            written += 1;
            if written == n {
                break 'grid;
            }
        }
        row += 1.0;
    }
    for (u, v) in horizon {
        writeln!(out, "{u:.4},{:.4},horizon", v + NOISE_PX * rng.normal())?;
    }
    out.flush()?;
    Ok(())
}
