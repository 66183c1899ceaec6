//! Writes a seeded scenario for the Gdynia-like camera
//! (examples/cameras/gdynia.toml without its distortion; the camera file
//! is written too) into a folder: `camera.toml`, `ais.nmea` (NMEA encoded by
//! the test support's encoder), `detections.csv` and `truth.csv` (each
//! detection's MMSI, empty for clutter and ships without AIS).
//!
//!     cargo run -p shorefix-ais --example scenario -- DIR [SEED] [SECONDS]
//!     shorefix ais DIR/camera.toml --ais DIR/ais.nmea --detections DIR/detections.csv -o DIR/matches.csv

#[path = "../tests/support/mod.rs"]
mod support;

use shorefix_ais::scenario::{generate, ScenarioConfig};

const CAMERA: &str = "\
# examples/cameras/gdynia.toml without its distortion, for the AIS scenario.
[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2200.0
cx = 959.5
cy = 539.5

[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
roll = 0.0

[surface]
refraction = 0.13
";

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: scenario DIR [SEED] [SECONDS]";
    let dir = std::path::PathBuf::from(args.first().ok_or(usage)?);
    let seed = args
        .get(1)
        .map_or(Ok(1), |s| s.parse().map_err(|_| usage))?;
    let duration_s = args
        .get(2)
        .map_or(Ok(600.0), |s| s.parse().map_err(|_| usage))?;
    let camera = support::gdynia();
    let cfg = ScenarioConfig {
        seed,
        duration_s,
        ..ScenarioConfig::default()
    };
    let s = generate(&camera, &cfg);
    let mut det = String::from("time,u,v\n");
    let mut truth = String::from("time,u,v,mmsi\n");
    for (d, t) in s.detections.iter().zip(&s.truth) {
        det += &format!("{},{},{}\n", d.time_s, d.u, d.v);
        truth += &format!(
            "{},{},{},{}\n",
            d.time_s,
            d.u,
            d.v,
            t.map(|m| m.to_string()).unwrap_or_default()
        );
    }
    let write = |name: &str, text: &str| {
        std::fs::write(dir.join(name), text)
            .map_err(|e| format!("{}: {e}", dir.join(name).display()))
    };
    write("camera.toml", CAMERA)?;
    write("ais.nmea", &support::nmea_log(&s))?;
    write("detections.csv", &det)?;
    write("truth.csv", &truth)?;
    eprintln!(
        "{} ships, {} transmissions, {} detections",
        s.ships.len(),
        s.transmissions.len(),
        s.detections.len()
    );
    Ok(())
}
