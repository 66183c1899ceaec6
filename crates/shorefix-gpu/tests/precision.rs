//! GPU kernel against the f64 core (`Camera::locate`) over EVERY pixel.
//!
//! Requirement: east/north and range within
//! max(1 cm, 1 % of that pixel's along-range footprint) of the core, and the
//! same valid/NaN mask except within one pixel of the horizon (any pixel whose
//! 3 × 3 neighbourhood in the core's mask is not uniform). Also checked:
//! footprint_along/cross within 1 % (+ 1 mm), lat/lon within the same metric
//! tolerance plus one f32 ULP of the channel (a map's lat/lon are f32).
//!
//! Frames are small (480 × 270), either the whole camera downscaled or a
//! full-resolution crop around the horizon (which keeps the real per-pixel
//! footprint, hence the real tolerance). Without an adapter every test prints
//! "skipped" and passes, except under `CI=true`, where a missing adapter
//! fails (the test command installs lavapipe); on lavapipe they all run.
//!
//! `cargo test -p shorefix-gpu --test precision -- --nocapture` prints the
//! worst case per camera.

mod support;
use support::gpu;

use std::path::Path;

use shorefix_core::{Camera, CameraConfig};
use shorefix_gpu::{GpuError, TilePlan};

fn example(name: &str) -> CameraConfig {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/cameras")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("example camera");
    shorefix_config::parse(&text).expect("valid example camera")
}

fn parse(text: &str) -> CameraConfig {
    shorefix_config::parse(text).expect("valid test camera")
}

/// The whole frame at 1/`k` of the resolution (pixel centres stay centres).
fn downscale(mut c: CameraConfig, k: f64) -> CameraConfig {
    let l = &mut c.lens;
    l.width = (f64::from(l.width) / k).round() as u32;
    l.height = (f64::from(l.height) / k).round() as u32;
    l.fx /= k;
    l.fy /= k;
    l.skew /= k;
    l.cx = (l.cx + 0.5) / k - 0.5;
    l.cy = (l.cy + 0.5) / k - 0.5;
    c
}

/// A `w` × `h` window of the full-resolution frame starting at pixel (u0, v0).
fn crop(mut c: CameraConfig, u0: f64, v0: f64, w: u32, h: u32) -> CameraConfig {
    let l = &mut c.lens;
    l.cx -= u0;
    l.cy -= v0;
    l.width = w;
    l.height = h;
    c
}

#[derive(Default, Debug)]
struct Stats {
    pixels: usize,
    valid_both: usize,
    mask_mismatch_near_horizon: usize,
    worst_en_m: f64,
    worst_en_pct_fp: f64,
    worst_en_ratio: f64,
    worst_range_ratio: f64,
    worst_fp_ratio: f64,
    worst_latlon_ratio: f64,
}

/// f32 ULP of `x`.
fn ulp32(x: f64) -> f64 {
    let f = x.abs() as f32;
    f64::from(f32::from_bits(f.to_bits() + 1) - f)
}

fn check(name: &str, config: CameraConfig) {
    let Some(gpu) = gpu() else {
        eprintln!("{name}: skipped (no GPU adapter)");
        return;
    };
    let camera = Camera::new(&config).expect("valid camera");
    let (w, h) = (camera.lens().width as usize, camera.lens().height as usize);
    let n = w * h;
    let mut planes = vec![vec![0.0f32; n]; 7];
    {
        let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
            unreachable!("seven planes")
        };
        let mut last = 0;
        gpu.generate(&camera, [a, b, c, d, e, f, g], &mut |rows| {
            assert!(
                rows > last && rows as usize <= h,
                "progress {rows} after {last}"
            );
            last = rows;
        })
        .expect("GPU generation");
        assert_eq!(last as usize, h, "progress ends at the height");
    }

    // The f64 reference, rows split over the cores.
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut cpu: Vec<Option<shorefix_core::Fix>> = vec![None; n];
    std::thread::scope(|s| {
        let rows_per = h.div_ceil(threads);
        for (chunk_i, chunk) in cpu.chunks_mut(rows_per * w).enumerate() {
            let camera = &camera;
            s.spawn(move || {
                for (k, slot) in chunk.iter_mut().enumerate() {
                    let idx = chunk_i * rows_per * w + k;
                    let (u, v) = ((idx % w) as f64, (idx / w) as f64);
                    *slot = camera.locate(u, v).ok();
                }
            });
        }
    });

    let valid = |i: usize, j: usize| cpu[j * w + i].is_some();
    let near_boundary = |i: usize, j: usize| {
        let me = valid(i, j);
        (j.saturating_sub(1)..=(j + 1).min(h - 1))
            .any(|jj| (i.saturating_sub(1)..=(i + 1).min(w - 1)).any(|ii| valid(ii, jj) != me))
    };

    let mut st = Stats {
        pixels: n,
        ..Stats::default()
    };
    let mut failures = Vec::new();
    for j in 0..h {
        for i in 0..w {
            let k = j * w + i;
            let g: [f64; 7] = std::array::from_fn(|ch| f64::from(planes[ch][k]));
            let g_valid = g.iter().all(|x| x.is_finite());
            let g_nan = g.iter().all(|x| x.is_nan());
            assert!(
                g_valid || g_nan,
                "{name} ({i}, {j}): mixed NaN channels {g:?}"
            );
            match (&cpu[k], g_valid) {
                (None, false) => {}
                (Some(_), false) | (None, true) => {
                    if near_boundary(i, j) {
                        st.mask_mismatch_near_horizon += 1;
                    } else {
                        failures.push(format!(
                            "({i}, {j}): mask differs (cpu {}, gpu {})",
                            cpu[k].is_some(),
                            g_valid
                        ));
                    }
                }
                (Some(f), true) => {
                    st.valid_both += 1;
                    let tol = (0.01 * f.footprint_along_m).max(0.01);
                    let en = (g[2] - f.east_m).hypot(g[3] - f.north_m);
                    let dr = (g[4] - f.range_m).abs();
                    let dfa =
                        (g[5] - f.footprint_along_m).abs() / (0.01 * f.footprint_along_m + 1e-3);
                    let dfc =
                        (g[6] - f.footprint_cross_m).abs() / (0.01 * f.footprint_cross_m + 1e-3);
                    // lat/lon: the metric tolerance in degrees, plus the f32
                    // quantisation of the channel.
                    let m_per_deg = 111_132.0;
                    let coslat = f.lat_deg.to_radians().cos().max(1e-6);
                    let dlat = (g[0] - f.lat_deg).abs();
                    let dlon = ((g[1] - f.lon_deg + 540.0).rem_euclid(360.0) - 180.0).abs();
                    let lat_ratio = dlat / (tol / m_per_deg + ulp32(f.lat_deg));
                    let lon_ratio = dlon / (tol / (m_per_deg * coslat) + ulp32(f.lon_deg));
                    st.worst_en_m = st.worst_en_m.max(en);
                    st.worst_en_pct_fp = st.worst_en_pct_fp.max(100.0 * en / f.footprint_along_m);
                    st.worst_en_ratio = st.worst_en_ratio.max(en / tol);
                    st.worst_range_ratio = st.worst_range_ratio.max(dr / tol);
                    st.worst_fp_ratio = st.worst_fp_ratio.max(dfa.max(dfc));
                    st.worst_latlon_ratio = st.worst_latlon_ratio.max(lat_ratio.max(lon_ratio));
                    if en > tol
                        || dr > tol
                        || dfa > 1.0
                        || dfc > 1.0
                        || lat_ratio > 1.0
                        || lon_ratio > 1.0
                    {
                        failures.push(format!(
                            "({i}, {j}): gpu {g:?} cpu {f:?} tol {tol:.4} m: en {en:.4} range {dr:.4} \
                             fp {dfa:.3}/{dfc:.3} lat {lat_ratio:.3} lon {lon_ratio:.3}"
                        ));
                    }
                }
            }
        }
    }
    println!(
        "{name}: {w}x{h}, valid {} of {}, mask differs near horizon {}, worst east/north {:.2e} m = {:.4} % of footprint \
         (err/tol {:.3}), range err/tol {:.3}, footprint err/tol {:.3}, lat/lon err/tol {:.3}",
        st.valid_both,
        st.pixels,
        st.mask_mismatch_near_horizon,
        st.worst_en_m,
        st.worst_en_pct_fp,
        st.worst_en_ratio,
        st.worst_range_ratio,
        st.worst_fp_ratio,
        st.worst_latlon_ratio,
    );
    assert!(
        st.valid_both > n / 10,
        "{name}: too few valid pixels to test: {st:?}"
    );
    assert!(
        failures.is_empty(),
        "{name}: {} pixels out of tolerance, first: {:#?}",
        failures.len(),
        &failures[..failures.len().min(8)]
    );
}

#[test]
fn gdynia_downscaled() {
    check("gdynia 1/4", downscale(example("gdynia.toml"), 4.0));
}

#[test]
fn gdynia_full_resolution_at_the_horizon() {
    // Rows 380..650 of 1080: the horizon (~40 px above the centre) and the
    // sea out to the target; columns around the centre.
    check(
        "gdynia crop",
        crop(example("gdynia.toml"), 720.0, 380.0, 480, 270),
    );
}

#[test]
fn paper_plane_geocentric() {
    check("paper 1/4", downscale(example("paper.toml"), 4.0));
}

#[test]
fn cliff200_downscaled() {
    check("cliff200 1/8", downscale(example("cliff200.toml"), 8.0));
}

#[test]
fn cliff200_full_resolution_at_the_horizon() {
    check(
        "cliff200 crop",
        crop(example("cliff200.toml"), 1680.0, 820.0, 480, 270),
    );
}

#[test]
fn cliff_strong_distortion() {
    // A 200 m cliff (250 m camera over water at 50 m) with a strong
    // wide-angle lens: radial, tangential and rational terms, skew, fx ≠ fy.
    let c = parse(
        r#"
        [camera]
        width = 480
        height = 270
        fx = 301.37
        fy = 299.81
        cx = 243.7
        cy = 131.2
        skew = 0.41
        distortion = [-0.31, 0.11, 0.0012, -0.0009, -0.018, 0.02, 0.004, 0.001]
        [pose]
        camera = { lat = 43.2961, lon = 5.3699, h = 250.0 }
        yaw = 181.3
        pitch = -9.5
        roll = -1.2
        [surface]
        height = 50.0
        refraction = 0.13
        "#,
    );
    check("cliff strong distortion", c);
}

#[test]
fn antimeridian_grs80() {
    // Longitude 179.99, looking east across ±180°, southern hemisphere.
    let c = parse(include_str!(
        "../../../tests/data/cameras/antimeridian-grs80.toml"
    ));
    check("antimeridian", c);
}

#[test]
fn latitude_70_geocentric_frame() {
    // 70° N, strong refraction, the paper's geocentric normal for the frame
    // and pose (the surface is still the ellipsoid of constant height).
    let c = parse(include_str!(
        "../../../tests/data/cameras/lat70-geocentric.toml"
    ));
    check("lat 70", c);
}

#[test]
fn looking_down_past_the_nadir() {
    // Pitch −70° with a 60° vertical field: the nadir (vertical ray, no
    // bending plane) is in view, and the footprint's "along" falls back to
    // north there.
    let c = parse(
        r#"
        [camera]
        width = 480
        height = 270
        fx = 240.0
        fy = 240.0
        cx = 239.5
        cy = 134.5
        [pose]
        camera = { lat = 54.40, lon = 18.70, h = 60.0 }
        yaw = 300.0
        pitch = -70.0
        roll = 0.0
        [surface]
        height = 31.0
        refraction = 0.13
        "#,
    );
    check("nadir", c);
}

#[test]
fn plane_geodetic_explicit_pose() {
    let c = parse(
        r#"
        [camera]
        width = 480
        height = 270
        fx = 700.0
        fy = 702.5
        cx = 241.0
        cy = 133.0
        distortion = [-0.1, 0.02, 0.0, 0.0, 0.0]
        [pose]
        camera = { lat = 38.7, lon = -9.41, h = 95.0 }
        yaw = 250.0
        pitch = -3.0
        [surface]
        model = "plane"
        height = 2.0
        "#,
    );
    check("plane geodetic", c);
}

#[test]
fn wrong_output_length_is_an_error() {
    let Some(gpu) = gpu() else {
        eprintln!("output length: skipped (no GPU adapter)");
        return;
    };
    let camera = Camera::new(&downscale(example("gdynia.toml"), 8.0)).expect("camera");
    let n = (camera.lens().width * camera.lens().height) as usize;
    let mut ok = vec![vec![0.0f32; n]; 6];
    let mut short = vec![0.0f32; n - 1];
    let [a, b, c, d, e, f] = ok.as_mut_slice() else {
        unreachable!()
    };
    let err = gpu
        .generate(&camera, [a, b, c, d, e, f, &mut short], &mut |_| {})
        .expect_err("short slice");
    assert_eq!(
        err,
        GpuError::OutputLength {
            channel: "footprint_cross",
            expected: n,
            actual: n - 1
        }
    );
}

/// Column tiles and odd-sized row tiles (not multiples of the 8 × 8
/// workgroup) give bit-for-bit the map of the default plan.
#[test]
fn any_tiling_gives_the_same_map() {
    let Some(gpu) = gpu() else {
        eprintln!("tiling: skipped (no GPU adapter)");
        return;
    };
    let camera = Camera::new(&downscale(example("cliff200.toml"), 8.0)).expect("camera");
    let (w, h) = (camera.lens().width, camera.lens().height);
    let n = (w * h) as usize;
    let run = |plan: TilePlan| {
        let mut planes = vec![vec![0.0f32; n]; 7];
        let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
            unreachable!()
        };
        let mut calls = 0u32;
        gpu.generate_tiled(&camera, plan, [a, b, c, d, e, f, g], &mut |_| calls += 1)
            .expect("generation");
        assert_eq!(calls, h.div_ceil(plan.rows), "progress once per tile row");
        planes
    };
    let reference = run(gpu.plan(w, h));
    let small = run(TilePlan { cols: 100, rows: 7 });
    for ch in 0..7 {
        let same = reference[ch]
            .iter()
            .zip(&small[ch])
            .all(|(a, b)| a.to_bits() == b.to_bits());
        assert!(same, "channel {ch} differs between tilings");
    }
    let too_big = TilePlan {
        cols: w,
        rows: u32::MAX,
    };
    let mut planes = vec![vec![0.0f32; n]; 7];
    let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
        unreachable!()
    };
    assert!(matches!(
        gpu.generate_tiled(&camera, too_big, [a, b, c, d, e, f, g], &mut |_| {}),
        Err(GpuError::Plan(_))
    ));
}
