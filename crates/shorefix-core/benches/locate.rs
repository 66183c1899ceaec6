//! Core throughput: `locate` (distortion + ellipsoid surface, with and without
//! refraction), `project`, and ECEF → geodetic. Results in BENCHMARKS.md.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use shorefix_core::*;

fn gdynia(k: f64) -> Camera {
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2200.0,
            fy: 2200.0,
            cx: 959.5,
            cy: 539.5,
            skew: 0.0,
            distortion: Distortion([-0.12, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude: Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 31.4),
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            refraction: k,
            ..SurfaceConfig::default()
        },
    })
    .expect("valid")
}

/// 1024 sea pixels spread below the horizon (v ≥ 560).
fn pixels() -> Vec<(f64, f64)> {
    (0..1024)
        .map(|i| {
            (
                f64::from(i % 32) * 59.0 + 10.3,
                560.0 + f64::from(i / 32) * 16.0 + 0.7,
            )
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let px = pixels();
    let mut g = c.benchmark_group("core");
    g.throughput(Throughput::Elements(px.len() as u64));
    for (name, k) in [
        ("locate_distortion_ellipsoid", 0.0),
        ("locate_distortion_ellipsoid_refraction", 0.13),
    ] {
        let cam = gdynia(k);
        assert!(px.iter().all(|&(u, v)| cam.locate(u, v).is_ok()));
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(u, v) in &px {
                    if let Ok(f) = cam.locate(black_box(u), black_box(v)) {
                        acc += f.east_m;
                    }
                }
                acc
            })
        });
    }
    let cam = gdynia(0.13);
    let pts: Vec<Geodetic> = px
        .iter()
        .map(|&(u, v)| {
            cam.locate(u, v)
                .map(|f| Geodetic::new(f.lat_deg, f.lon_deg, f.h_m))
                .expect("sea")
        })
        .collect();
    g.bench_function("project_refraction", |b| {
        b.iter(|| {
            pts.iter()
                .map(|p| {
                    cam.project(black_box(p.lat_deg), p.lon_deg, p.h_m)
                        .map(|x| x.u)
                        .unwrap_or(0.0)
                })
                .sum::<f64>()
        })
    });
    let e = Ellipsoid::WGS84;
    let ecef: Vec<DVec3> = pts
        .iter()
        .map(|p| {
            e.to_ecef(Geodetic::new(
                p.lat_deg,
                p.lon_deg,
                f64::from(p.h_m as i32 % 7) * 1000.0,
            ))
        })
        .collect();
    g.bench_function("ecef_to_geodetic", |b| {
        b.iter(|| {
            ecef.iter()
                .map(|&p| e.to_geodetic(black_box(p)).lat_deg)
                .sum::<f64>()
        })
    });
    g.bench_function("bowring_1976", |b| {
        b.iter(|| {
            ecef.iter()
                .map(|&p| e.bowring_1976(black_box(p)).lat_deg)
                .sum::<f64>()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
