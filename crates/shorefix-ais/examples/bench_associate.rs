//! The association's speed: one hour of 30 AIS ships seen 5 times a second
//! (the seeded scenario at 5 frames a second, no clutter, no ships without
//! AIS; each ship still missed in 5–20 % of the frames), decoded from NMEA
//! and associated on one thread.
//!
//!     cargo run --release -p shorefix-ais --example bench_associate [-- SEED]
//!
//! Prints the detections, the time of decoding the NMEA, of associating
//! (tracks, projection with covariance, assignment, fixes and the
//! along/across distances) and the detections associated per second, best
//! of three runs.

#[path = "../tests/support/mod.rs"]
mod support;

use std::time::Instant;

use shorefix_ais::scenario::{generate, ScenarioConfig};
use shorefix_ais::{associate, gate_for, read_nmea, Predictor, Tracks, GATE_PROBABILITY};
use shorefix_core::Sigmas;

fn main() {
    let seed = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let camera = support::gdynia();
    let cfg = ScenarioConfig {
        seed,
        duration_s: 3600.0,
        ships: 30,
        ships_without_ais: 0,
        frame_rate_hz: 5.0,
        clutter_per_frame: 0.0,
        ..ScenarioConfig::default()
    };
    let t = Instant::now();
    let s = generate(&camera, &cfg);
    let log = support::nmea_log(&s);
    println!(
        "scenario: {} ships, {} NMEA lines ({:.1} MB), {} detections, made in {:.2} s",
        s.ships.len(),
        log.lines().count(),
        log.len() as f64 / 1e6,
        s.detections.len(),
        t.elapsed().as_secs_f64()
    );
    let sig = Sigmas {
        yaw_deg: 0.02,
        pitch_deg: 0.02,
        roll_deg: 0.02,
        ..Sigmas::default()
    };
    let p = Predictor::new(&camera, &sig, 10.0, 2.0).expect("valid σ");
    let gate = gate_for(GATE_PROBABILITY);
    let (mut best_decode, mut best_assoc) = (f64::INFINITY, f64::INFINITY);
    let mut matched = 0;
    for _ in 0..3 {
        let t = Instant::now();
        let data = read_nmea(&log);
        best_decode = best_decode.min(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let tracks = Tracks::new(*camera.ellipsoid(), &data);
        let out = associate(&p, &tracks, &s.detections, gate);
        best_assoc = best_assoc.min(t.elapsed().as_secs_f64());
        matched = out.iter().filter(|a| a.ship.is_some()).count();
    }
    let n = s.detections.len() as f64;
    println!("decode NMEA: {best_decode:.3} s");
    println!(
        "associate: {best_assoc:.3} s for {} detections ({matched} matched): {:.0} detections/s",
        s.detections.len(),
        n / best_assoc
    );
}
