//! Layered maps: one part per water level, written one level at a
//! time, read back, and sampled between layers — compared over every valid
//! pixel with a map made directly at the intermediate level.

use std::path::Path;

use shorefix_core::Camera;
use shorefix_lut::*;

mod support;
use support::scaled;

fn generate(cam: &Camera) -> Channels {
    let mut ch = Channels::for_camera(cam);
    generate_cpu(cam, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    ch
}

/// Ellipsoidal levels (level = level_h).
fn ellipsoidal(levels: &[f64]) -> Vec<MapLevel> {
    levels
        .iter()
        .map(|&h| MapLevel {
            level: h,
            level_h: h,
        })
        .collect()
}

fn write_layered(
    path: &Path,
    toml: &str,
    levels: &[MapLevel],
    compression: MapCompression,
) -> Result<(), LutError> {
    let camera = shorefix_config::load_str(toml).expect("camera");
    let mut written = Vec::new();
    write_exr_levels(
        path,
        &camera,
        toml,
        levels,
        compression,
        &mut |_, cam, ch| generate_cpu(cam, ch.as_mut_slices(), &mut |_| {}),
        &mut |k| written.push(k),
    )?;
    assert_eq!(written, (0..levels.len()).collect::<Vec<_>>());
    Ok(())
}

/// Worst horizontal error / along-track footprint (and / the smaller
/// footprint) of the layered map at `level` against a direct map at that
/// level, over every pixel valid in the direct map; also the number of
/// pixels compared and of direct-valid pixels the layered map refuses.
struct Agreement {
    /// Along-line-of-sight error component / footprint_along.
    worst_los: f64,
    /// Across-line-of-sight error component / footprint_cross.
    worst_cross: f64,
    worst_along: f64,
    worst_min: f64,
    worst_m: f64,
    compared: usize,
    refused: usize,
}

fn agreement(lut: &Lut, base: &Camera, level_h: f64, level: f64) -> Agreement {
    let direct_cam = camera_at_height(base, level_h).expect("camera at level");
    let direct = generate(&direct_cam);
    let mut a = Agreement {
        worst_los: 0.0,
        worst_cross: 0.0,
        worst_along: 0.0,
        worst_min: 0.0,
        worst_m: 0.0,
        compared: 0,
        refused: 0,
    };
    for j in 0..direct.height {
        for i in 0..direct.width {
            let px = direct.pixel(i, j).expect("inside");
            let got = lut.sample_at_level(f64::from(i), f64::from(j), level);
            if px[2].is_nan() {
                // The layered map must not invent water where there is none.
                assert!(
                    got.is_err(),
                    "({i}, {j}) at {level}: no water directly, layered gives {got:?}"
                );
                continue;
            }
            let s = match got {
                Ok(s) => s,
                Err(LevelSampleError::Sample(SampleError::NoIntersection)) => {
                    a.refused += 1;
                    continue;
                }
                Err(e) => panic!("({i}, {j}) at {level}: {e}"),
            };
            let (e, n) = (f64::from(px[2]), f64::from(px[3]));
            let (de, dn) = (s.east_m - e, s.north_m - n);
            let err = de.hypot(dn);
            let along = f64::from(px[5]);
            // The line of sight's horizontal direction: from the nadir (the
            // frame origin) to the point.
            let r = e.hypot(n);
            let (le, ln) = (e / r, n / r);
            a.worst_los = a.worst_los.max((de * le + dn * ln).abs() / along);
            a.worst_cross = a
                .worst_cross
                .max((-de * ln + dn * le).abs() / f64::from(px[6]));
            let min = along.min(f64::from(px[6]));
            a.worst_along = a.worst_along.max(err / along);
            a.worst_min = a.worst_min.max(err / min);
            a.worst_m = a.worst_m.max(err);
            a.compared += 1;
            assert!(
                (s.h_m - level_h).abs() < 1e-6,
                "({i}, {j}): h {} at level_h {level_h}",
                s.h_m
            );
        }
    }
    a
}

/// The interpolation bound of layered maps: layers 0.5 m apart, sampled at a
/// quarter, half and three quarters of the way, within 1 % of the pixel's
/// footprint along the line of sight over every valid pixel.
///
/// `SHOREFIX_TIDE_SCALE` overrides the divisor of the camera's intrinsics
/// (1 = the bundled camera at full size; run that in release).
fn check_bound(name: &str, scale: f64) {
    let scale = std::env::var("SHOREFIX_TIDE_SCALE")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(scale);
    let toml = scaled(name, scale);
    let base = shorefix_config::load_str(&toml).expect("camera");
    let h0 = base.surface_height();
    let levels = ellipsoidal(&[h0 - 1.0, h0 - 0.5, h0, h0 + 0.5, h0 + 1.0]);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tide.exr");
    write_layered(&path, &toml, &levels, MapCompression::Zip).expect("writes");
    let lut = Lut::open(&path).expect("opens");
    assert_eq!(lut.levels(), levels);
    let (mut worst_along, mut worst_min, mut worst_m) = (0.0f64, 0.0f64, 0.0f64);
    let (mut worst_los, mut worst_cross) = (0.0f64, 0.0f64);
    let (mut compared, mut refused) = (0, 0);
    for pair in levels.windows(2) {
        for t in [0.25, 0.5, 0.75] {
            let h = pair[0].level_h + t * (pair[1].level_h - pair[0].level_h);
            let a = agreement(&lut, &base, h, h);
            worst_along = worst_along.max(a.worst_along);
            worst_los = worst_los.max(a.worst_los);
            worst_cross = worst_cross.max(a.worst_cross);
            worst_min = worst_min.max(a.worst_min);
            worst_m = worst_m.max(a.worst_m);
            compared += a.compared;
            refused += a.refused;
        }
    }
    eprintln!(
        "{name} /{scale} ({}x{}): layers 0.5 m apart, {compared} pixel samples compared, {refused} refused next to the horizon; worst error {worst_m:.4} m = {:.4} % of footprint_along, {:.4} % of the smaller footprint; component along the line of sight {:.4} % of footprint_along, across {:.4} % of footprint_cross",
        lut.width(),
        lut.height(),
        100.0 * worst_along,
        100.0 * worst_min,
        100.0 * worst_los,
        100.0 * worst_cross
    );
    assert!(compared > 1000, "{name}: only {compared} pixels compared");
    // The horizon row is the only place layers may disagree on validity.
    assert!(
        refused * 50 < compared,
        "{name}: {refused} refused of {compared}"
    );
    // The error is along the line of sight, where the footprint is
    // footprint_along; each component stays under 1 % of the footprint in
    // its own direction, and the whole error under 1 % of footprint_along.
    // Stricter than the issue asks, and what catches plain linear
    // interpolation in the level: next to the horizon that misses by 29 % of
    // the cliff camera's smaller (cross) footprint at this size.
    assert!(
        worst_min < 0.01,
        "{name}: worst error {:.4} % of the smaller footprint",
        100.0 * worst_min
    );
    assert!(
        worst_along < 0.01 && worst_los < 0.01 && worst_cross < 0.01,
        "{name}: worst error {:.4} % of footprint_along ({:.4} % along, {:.4} % across)",
        100.0 * worst_along,
        100.0 * worst_los,
        100.0 * worst_cross
    );
}

#[test]
fn gdynia_layers_half_a_metre_apart_interpolate_within_1_percent_of_the_footprint() {
    check_bound("gdynia.toml", 8.0);
}

#[test]
fn cliff200_layers_half_a_metre_apart_interpolate_within_1_percent_of_the_footprint() {
    check_bound("cliff200.toml", 16.0);
}

#[test]
fn every_part_carries_its_level_and_round_trips_bit_for_bit() {
    let toml = scaled("gdynia.toml", 24.0);
    let base = shorefix_config::load_str(&toml).expect("camera");
    // Levels above a chart datum 0.7 m below the geoid, N = 31.2 m: the
    // convention is the caller's, level_h is what the layers are made with.
    let levels: Vec<MapLevel> = [-0.4, 0.1, 0.6]
        .iter()
        .map(|&l| MapLevel {
            level: l,
            level_h: l - 0.7 + 31.2,
        })
        .collect();
    let dir = tempfile::tempdir().expect("tempdir");
    for compression in MapCompression::ALL {
        let path = dir.path().join(format!("tide-{compression}.exr"));
        write_layered(&path, &toml, &levels, compression).expect("writes");
        let layers = read_exr_layers(&path).expect("reads");
        assert_eq!(layers.len(), 3, "{compression}");
        for (layer, level) in layers.iter().zip(&levels) {
            assert_eq!(layer.level, Some(*level), "{compression}");
            assert_eq!(layer.header.compression, compression);
            assert_eq!(layer.header.camera_toml, toml);
            let cam = camera_at_height(&base, level.level_h).expect("camera");
            assert_eq!(layer.header.origin, cam.frame_origin());
            assert_eq!(layer.header.camera.surface_height(), level.level_h);
            let want = generate(&cam);
            for (a, b) in layer.channels.data.iter().zip(&want.data) {
                assert!(
                    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()),
                    "{compression}: level {} differs",
                    level.level
                );
            }
        }
        // A layered map is not a single-part map.
        let e = read_exr(&path).expect_err("several parts");
        assert!(matches!(e, LutError::Format(_)), "{e}");
        assert!(e.to_string().contains("3 parts"), "{e}");
    }
}

#[test]
fn sampling_at_a_layer_level_is_that_layer_and_h_follows_the_level() {
    let toml = scaled("gdynia.toml", 24.0);
    let base = shorefix_config::load_str(&toml).expect("camera");
    let h0 = base.surface_height();
    let levels = ellipsoidal(&[h0, h0 + 0.5]);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tide.exr");
    write_layered(&path, &toml, &levels, MapCompression::Zip).expect("writes");
    let lut = Lut::open(&path).expect("opens");
    let (u, v) = (40.0, 40.0);
    for (k, l) in levels.iter().enumerate() {
        let cam = camera_at_height(&base, l.level_h).expect("camera");
        let s = lut.sample_at_level(u, v, l.level).expect("sample");
        let fix = cam.locate(u, v).expect("water");
        assert_eq!(s.east_m, f64::from(fix.east_m as f32), "layer {k}");
        assert_eq!(s.north_m, f64::from(fix.north_m as f32), "layer {k}");
        assert!((s.h_m - l.level_h).abs() < 1e-6);
        let d = (s.lat_deg - fix.lat_deg).abs() + (s.lon_deg - fix.lon_deg).abs();
        assert!(d < 1e-7, "layer {k}: {d}°");
    }
    // Between the layers the point moves toward the camera as the water
    // rises (a fixed ray meets higher water sooner).
    let lo = lut.sample_at_level(u, v, h0).expect("lo");
    let mid = lut.sample_at_level(u, v, h0 + 0.25).expect("mid");
    let hi = lut.sample_at_level(u, v, h0 + 0.5).expect("hi");
    assert!(hi.range_m < mid.range_m && mid.range_m < lo.range_m);
    assert!((mid.h_m - (h0 + 0.25)).abs() < 1e-6);
    // The local fast path is the same interpolation.
    let local = lut.sample_local_at_level(u, v, h0 + 0.25).expect("local");
    assert_eq!(local.east_m, mid.east_m);
    assert_eq!(local.north_m, mid.north_m);
}

#[test]
fn a_level_outside_the_layers_is_an_error_with_its_own_status() {
    let toml = scaled("cliff200.toml", 32.0);
    let base = shorefix_config::load_str(&toml).expect("camera");
    let h0 = base.surface_height();
    let levels = ellipsoidal(&[h0, h0 + 0.5, h0 + 1.0]);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tide.exr");
    write_layered(&path, &toml, &levels, MapCompression::Zip).expect("writes");
    let lut = Lut::open(&path).expect("opens");
    let (u, v) = (60.0, 60.0);
    assert!(lut.sample_at_level(u, v, h0).is_ok());
    assert!(lut.sample_at_level(u, v, h0 + 1.0).is_ok());
    for level in [h0 - 1e-6, h0 + 1.0 + 1e-6, h0 - 3.0, h0 + 50.0] {
        let e = lut.sample_at_level(u, v, level).expect_err("outside");
        assert_eq!(
            e,
            LevelSampleError::LevelOutOfRange {
                level,
                lowest: h0,
                highest: h0 + 1.0
            }
        );
        assert_eq!(e.status(), "level_out_of_range");
        assert!(e.to_string().contains("outside the map's layers"), "{e}");
        let e = lut.sample_local_at_level(u, v, level).expect_err("outside");
        assert_eq!(e.status(), "level_out_of_range");
    }
    for level in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let e = lut.sample_at_level(u, v, level).expect_err("not finite");
        assert_eq!(e, LevelSampleError::LevelNotFinite);
    }
    // The sub-pixel errors come through unchanged.
    let e = lut
        .sample_at_level(-3.0, v, h0 + 0.2)
        .expect_err("outside image");
    assert_eq!(e, LevelSampleError::Sample(SampleError::OutsideImage));
    assert_eq!(e.status(), "outside_image");
}

#[test]
fn a_pixel_with_water_in_only_one_bracketing_layer_has_no_intersection() {
    // Layers far apart, so the horizon moves by rows between them: raising
    // the water from 48.2 m to 198.2 m under the 248 m cliff camera lifts
    // the horizon (its dip shrinks from 0.45° to 0.23°).
    let toml = scaled("cliff200.toml", 16.0);
    let base = shorefix_config::load_str(&toml).expect("camera");
    let h0 = base.surface_height();
    let levels = ellipsoidal(&[h0, h0 + 150.0]);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tide.exr");
    write_layered(&path, &toml, &levels, MapCompression::Zip).expect("writes");
    let lut = Lut::open(&path).expect("opens");
    let mut found = 0;
    for j in 0..lut.height() {
        for i in 0..lut.width() {
            let (u, v) = (f64::from(i), f64::from(j));
            let a = lut.sample_at_level(u, v, h0);
            let b = lut.sample_at_level(u, v, h0 + 150.0);
            if a.is_ok() != b.is_ok() {
                found += 1;
                let e = lut.sample_at_level(u, v, h0 + 75.0).expect_err("one-sided");
                assert_eq!(e, LevelSampleError::Sample(SampleError::NoIntersection));
                assert_eq!(e.status(), "no_intersection");
            }
        }
    }
    assert!(found > 0, "no pixel changes validity between the layers");
}

#[test]
fn single_part_maps_open_as_one_layer_at_their_surface_height() {
    let toml = scaled("gdynia.toml", 24.0);
    let cam = shorefix_config::load_str(&toml).expect("camera");
    let ch = generate(&cam);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("map.exr");
    write_exr(&path, &ch, &toml, cam.frame_origin(), MapCompression::Zip).expect("writes");
    let lut = Lut::open(&path).expect("opens");
    let h = cam.surface_height();
    assert_eq!(
        lut.levels(),
        vec![MapLevel {
            level: h,
            level_h: h
        }]
    );
    let s = lut.sample(40.0, 40.0).expect("sample");
    let l = lut.sample_at_level(40.0, 40.0, h).expect("at its level");
    assert_eq!(s, l);
    let e = lut
        .sample_at_level(40.0, 40.0, h + 0.1)
        .expect_err("one layer");
    assert_eq!(e.status(), "level_out_of_range");
}

#[test]
fn levels_that_do_not_increase_or_are_not_finite_are_refused_and_nothing_is_written() {
    let toml = scaled("gdynia.toml", 24.0);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("tide.exr");
    for bad in [
        vec![31.4, 31.4],
        vec![31.9, 31.4],
        vec![31.4, f64::NAN],
        vec![f64::INFINITY],
    ] {
        let e = write_layered(&path, &toml, &ellipsoidal(&bad), MapCompression::Zip)
            .expect_err("refused");
        assert!(matches!(e, LutError::Attribute(_)), "{bad:?}: {e}");
        assert!(!path.exists(), "{bad:?}: a file was written");
    }
    let e = write_layered(&path, &toml, &[], MapCompression::Zip).expect_err("empty");
    assert!(e.to_string().contains("at least one level"), "{e}");
    // At or above the camera (73 m): the camera cannot be built.
    let e = write_layered(
        &path,
        &toml,
        &ellipsoidal(&[31.4, 73.0]),
        MapCompression::Zip,
    )
    .expect_err("above the camera");
    assert!(matches!(e, LutError::Camera(_)), "{e}");
    assert!(!path.exists());
    // A failing generator aborts the write and leaves no file behind.
    let camera = shorefix_config::load_str(&toml).expect("camera");
    let e = write_exr_levels(
        &path,
        &camera,
        &toml,
        &ellipsoidal(&[31.4, 31.9]),
        MapCompression::Zip,
        &mut |k, _, _| {
            if k == 1 {
                Err(LutError::Io("generator failed (simulated)".into()))
            } else {
                Ok(())
            }
        },
        &mut |_| {},
    )
    .expect_err("generator failure");
    assert!(e.to_string().contains("simulated"), "{e}");
    assert!(!path.exists());
    assert_eq!(std::fs::read_dir(dir.path()).expect("dir").count(), 0);
}
