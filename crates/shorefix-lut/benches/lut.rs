//! Lookup maps: 4K (3840 × 2160) map of the bundled `cliff200` camera —
//! CPU compute and EXR write timed separately — and sampling throughput.
//! Results in BENCHMARKS.md (the lookup-map and tide-layer sections: the
//! `lut_levels` group samples a two-layer map between its layers).
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use shorefix_core::LANES;
use shorefix_lut::*;

mod common;
use common::{camera_text, random_and_track};

fn bench(c: &mut Criterion) {
    let text = camera_text();
    let cam = shorefix_config::load_str(&text).expect("camera");
    let mut ch = Channels::for_camera(&cam);
    // The map itself, whatever benchmark filter runs (the write and sampling
    // benchmarks must not see an all-NaN map).
    generate_cpu(&cam, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let px = u64::from(ch.width) * u64::from(ch.height);

    let mut g = c.benchmark_group("lut_4k");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.throughput(Throughput::Elements(px));
    g.bench_function("cpu_compute", |b| {
        b.iter(|| generate_cpu(&cam, ch.as_mut_slices(), &mut |_| {}).expect("generates"))
    });
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("map.exr");
    for comp in [MapCompression::Zip, MapCompression::None] {
        g.bench_function(format!("exr_write_{comp}"), |b| {
            b.iter(|| write_exr(&path, &ch, &text, cam.frame_origin(), comp).expect("writes"))
        });
    }
    g.finish();

    write_exr(&path, &ch, &text, cam.frame_origin(), MapCompression::Zip).expect("writes");
    let mut g = c.benchmark_group("lut_open");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("open_4k_zip", |b| {
        b.iter(|| Lut::open(&path).expect("opens"))
    });
    g.finish();

    let lut = Lut::open(&path).expect("opens");
    let (random, track) = random_and_track();
    // Keep only points on the sea, so that the loops time real samples.
    let on_sea = |pts: Vec<(f64, f64)>| -> Vec<(f64, f64)> {
        let n = pts.len();
        let kept: Vec<_> = pts
            .into_iter()
            .filter(|&(u, v)| lut.sample(u, v).is_ok())
            .collect();
        eprintln!("{} of {n} points on the sea", kept.len());
        kept
    };
    let (random, track) = (on_sea(random), on_sea(track));
    let mut g = c.benchmark_group("lut_sample");
    for (name, pts) in [("random", &random), ("track", &track)] {
        g.throughput(Throughput::Elements(pts.len() as u64));
        g.bench_function(format!("sample_local_{name}"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(u, v) in pts.iter() {
                    if let Ok(x) = lut.sample_local(black_box(u), black_box(v)) {
                        acc += black_box(x).east_m;
                    }
                }
                acc
            })
        });
    }
    for (name, pts) in [("random", &random), ("track", &track)] {
        g.throughput(Throughput::Elements(pts.len() as u64));
        g.bench_function(format!("sample_with_f64_latlon_{name}"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(u, v) in pts.iter() {
                    if let Ok(x) = lut.sample(black_box(u), black_box(v)) {
                        acc += black_box(x).lat_deg;
                    }
                }
                acc
            })
        });
    }
    g.finish();

    // Tide layers: the same map and a second layer 0.5 m higher,
    // sampled between them (two bilinear lookups and a blend per sample).
    let h0 = cam.surface_height();
    let cam2 = camera_at_height(&cam, h0 + 0.5).expect("camera at level");
    let mut ch2 = Channels::for_camera(&cam2);
    generate_cpu(&cam2, ch2.as_mut_slices(), &mut |_| {}).expect("generates");
    let header2 = MapHeader {
        origin: cam2.frame_origin(),
        camera: cam2,
        ..lut.header().clone()
    };
    let level = |h: f64| MapLevel {
        level: h,
        level_h: h,
    };
    let layered = Lut::from_layers(vec![
        MapLayer {
            channels: ch.clone(),
            header: lut.header().clone(),
            level: Some(level(h0)),
        },
        MapLayer {
            channels: ch2,
            header: header2,
            level: Some(level(h0 + 0.5)),
        },
    ])
    .expect("layered map");
    let at = h0 + 0.2;
    let mut g = c.benchmark_group("lut_levels");
    for (name, pts) in [("random", &random), ("track", &track)] {
        g.throughput(Throughput::Elements(pts.len() as u64));
        g.bench_function(format!("sample_local_at_level_{name}"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(u, v) in pts.iter() {
                    if let Ok(x) = layered.sample_local_at_level(black_box(u), black_box(v), at) {
                        acc += black_box(x).east_m;
                    }
                }
                acc
            })
        });
    }
    g.throughput(Throughput::Elements(track.len() as u64));
    g.bench_function("sample_at_level_f64_latlon_track", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for &(u, v) in track.iter() {
                if let Ok(x) = layered.sample_at_level(black_box(u), black_box(v), at) {
                    acc += black_box(x).lat_deg;
                }
            }
            acc
        })
    });
    g.finish();
    drop(layered);

    // What the map costs per pixel: the f64 core on sea and on sky pixels.
    let sea: Vec<(f64, f64)> = (0..1024)
        .map(|k| {
            (
                f64::from(k % 64) * 59.0 + 3.0,
                1400.0 + f64::from(k / 64) * 40.0,
            )
        })
        .collect();
    let sky: Vec<(f64, f64)> = (0..1024)
        .map(|k| {
            (
                f64::from(k % 64) * 59.0 + 3.0,
                10.0 + f64::from(k / 64) * 20.0,
            )
        })
        .collect();
    let mut g = c.benchmark_group("core_locate_cliff200");
    g.throughput(Throughput::Elements(1024));
    for (name, pts) in [("sea", &sea), ("sky", &sky)] {
        g.bench_function(name, |b| {
            b.iter(|| {
                pts.iter()
                    .filter(|&&(u, v)| cam.locate(black_box(u), black_box(v)).is_ok())
                    .count()
            })
        });
    }
    g.finish();

    // The map's walk: whole rows with `locate_near` one row at a time, and
    // LANES rows side by side with `locate_lanes` (bit-identical answers)
    // and with `locate_lanes_local` (the map's: one height evaluation, no
    // geodetic position);
    // rows 1400.. are all sea, 10.. all sky.
    let w = cam.lens().width;
    let mut g = c.benchmark_group("core_walk_cliff200");
    g.sample_size(20);
    g.throughput(Throughput::Elements(u64::from(w) * LANES as u64));
    for (name, j0) in [("sea", 1400.0), ("sky", 10.0)] {
        g.bench_function(format!("rows_{name}"), |b| {
            b.iter(|| {
                let mut n = 0;
                for k in 0..LANES {
                    let mut hint = shorefix_core::ScanHint::default();
                    for i in 0..w {
                        let v = j0 + k as f64;
                        n += usize::from(cam.locate_near(f64::from(i), v, &mut hint).is_ok());
                    }
                }
                n
            })
        });
        g.bench_function(format!("lanes_{name}"), |b| {
            b.iter(|| {
                let mut n = 0;
                let mut hints = [shorefix_core::ScanHint::default(); LANES];
                let v: [f64; LANES] = std::array::from_fn(|k| j0 + k as f64);
                for i in 0..w {
                    let fixes = cam.locate_lanes([f64::from(i); LANES], black_box(v), &mut hints);
                    n += fixes.iter().filter(|f| f.is_ok()).count();
                }
                n
            })
        });
        g.bench_function(format!("lanes_local_{name}"), |b| {
            b.iter(|| {
                let mut n = 0;
                let mut hints = [shorefix_core::ScanHint::default(); LANES];
                let v: [f64; LANES] = std::array::from_fn(|k| j0 + k as f64);
                for i in 0..w {
                    let fixes =
                        cam.locate_lanes_local([f64::from(i); LANES], black_box(v), &mut hints);
                    n += fixes.iter().filter(|f| f.is_ok()).count();
                }
                n
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
