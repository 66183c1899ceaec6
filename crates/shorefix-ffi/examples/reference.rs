//! The Rust core's answers for the scenario of `examples/c/example.c`
//! and `examples/firmware`, printed in their line format, so that
//! `scripts/test-ffi.sh` can compare the C program (static and shared
//! library) and the Cortex-M firmware against the core (with `compare`).
//!
//! This uses `shorefix_core` directly — not the ABI — so the comparison is of
//! the whole C path (structs, defaults, status mapping) against the core.
//!
//! `cargo run -p shorefix-ffi --example reference [-- --firmware]`; with
//! `--firmware` only the `locate` and `project` lines (what the firmware prints).
#![allow(clippy::print_stdout)]

use shorefix_core::{Attitude, Camera, ConfigError, Ellipsoid, Geodetic, ProjectError, Sigmas};

#[path = "scenario/mod.rs"]
mod scenario;
use scenario::config;

/// Pixels located (u, v).
const PIXELS: [(f64, f64); 8] = [
    (961.25, 538.75),
    (100.5, 1000.25),
    (1800.75, 700.5),
    (960.0, 620.0),
    (0.0, 1079.0),
    (1919.0, 1079.0),
    (480.5, 560.25),
    (960.0, 10.0),
];

/// The input σ of the `uncertainty` lines (non-round, so a swapped pair cannot
/// pass). Keep in sync with `SIGMAS` in `examples/c/example.c` and
/// `examples/firmware/src/main.rs`.
const SIGMAS: Sigmas = Sigmas {
    px: 0.5,
    yaw_deg: 0.011,
    pitch_deg: 0.023,
    roll_deg: 0.037,
    camera_h_m: 0.13,
    water_m: 0.29,
};

/// Points projected (lat, lon, h): ok, ok, ok, behind, outside, no convergence.
const POINTS: [(f64, f64, f64); 6] = [
    (54.5420, 18.5900, 31.4),
    (54.5400, 18.5800, 31.4),
    (54.5500, 18.6100, 31.4),
    (54.5250, 18.5400, 31.4),
    (54.5330, 18.6000, 31.4),
    (54.5420, 18.5900, 1.0e8),
];

fn main() {
    let firmware = std::env::args().any(|a| a == "--firmware");
    let Ok(cam) = Camera::new(&config()) else {
        eprintln!("reference: the scenario camera is invalid");
        std::process::exit(1);
    };
    if !firmware {
        println!("version {}", shorefix_core::VERSION);
        println!("camera ok");
    }
    let mut ok = 0;
    for (u, v) in PIXELS {
        match cam.locate(u, v) {
            Ok(f) => {
                ok += 1;
                println!(
                    "locate {u:?} {v:?} ok {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                    f.lat_deg,
                    f.lon_deg,
                    f.h_m,
                    f.range_m,
                    f.east_m,
                    f.north_m,
                    f.footprint_along_m,
                    f.footprint_cross_m,
                    f.d_east_d_level,
                    f.d_north_d_level
                );
            }
            Err(e) => println!("locate {u:?} {v:?} {}", e.status()),
        }
    }
    if !firmware {
        println!("batch locate {} ok {ok}", PIXELS.len());
    }
    let mut ok = 0;
    for (u, v) in PIXELS {
        match cam.locate_with_uncertainty(u, v, &SIGMAS) {
            Ok((_, e)) => {
                ok += 1;
                let [[ee, en], [ne, nn]] = e.covariance_en;
                println!(
                    "uncertainty {u:?} {v:?} ok {:?} {:?} {ee:?} {en:?} {ne:?} {nn:?}",
                    e.sigma_along_m, e.sigma_cross_m
                );
            }
            Err(e) => println!("uncertainty {u:?} {v:?} {}", e.status()),
        }
    }
    if !firmware {
        println!("batch uncertainty {} ok {ok}", PIXELS.len());
    }
    for (lat, lon, h) in POINTS {
        match cam.project(lat, lon, h) {
            Ok(p) => println!("project {lat:?} {lon:?} {h:?} ok {:?} {:?}", p.u, p.v),
            Err(ProjectError::OutsideImage { u, v }) => {
                println!("project {lat:?} {lon:?} {h:?} outside_image {u:?} {v:?}")
            }
            Err(e) => println!("project {lat:?} {lon:?} {h:?} {}", e.status()),
        }
    }
    if firmware {
        return;
    }
    let ell = Ellipsoid::WGS84;
    let g = Geodetic::new(54.5330, 18.5630, 73.0);
    let p = ell.to_ecef(g);
    println!(
        "ecef {:?} {:?} {:?} {:?} {:?} {:?}",
        g.lat_deg, g.lon_deg, g.h_m, p.x, p.y, p.z
    );
    let back = ell.to_geodetic(p);
    println!(
        "geodetic {:?} {:?} {:?}",
        back.lat_deg, back.lon_deg, back.h_m
    );
    let bow = ell.bowring_1976(p);
    println!("bowring {:?} {:?} {:?}", bow.lat_deg, bow.lon_deg, bow.h_m);
    // The description errors the C program shows (fx = 0; target above camera).
    for c in [
        {
            let mut c = config();
            c.lens.fx = 0.0;
            c
        },
        {
            let mut c = config();
            c.pose.attitude = Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 80.0),
                roll_deg: 0.0,
            };
            c
        },
    ] {
        let e: ConfigError = match Camera::new(&c) {
            Err(e) => e,
            Ok(_) => {
                eprintln!("reference: an invalid camera was accepted");
                std::process::exit(1);
            }
        };
        println!("invalid {} | {e}", e.field);
    }
}
