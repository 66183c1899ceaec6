//! Maps with the uncertainty channels (`sigma_along`, `sigma_cross`):
//! round trip in every compression, σ equal to the core's at pixel centres,
//! seven-channel maps unchanged, and a lone σ channel refused by name.

use shorefix_core::Sigmas;
use shorefix_lut::*;

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/), with a σ table.
fn toml() -> String {
    format!(
        "{}[uncertainty]\nsigma_px = 0.5\nsigma_yaw = 0.02\nsigma_pitch = 0.01\nsigma_roll = 0.02\nsigma_camera_h = 0.3\nsigma_water = 0.1\n",
        include_str!("../../../tests/data/cameras/gdynia-64x36.toml")
    )
}

fn map() -> (shorefix_core::Camera, Sigmas, Channels) {
    let camera = shorefix_config::load_str(&toml()).expect("camera");
    let sigmas = shorefix_config::uncertainty(&toml())
        .expect("table")
        .expect("present");
    let mut ch = Channels::for_camera(&camera);
    generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    generate_uncertainty_cpu(&camera, &sigmas, &mut ch).expect("sigma");
    (camera, sigmas, ch)
}

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn sigma_at_pixel_centres_is_the_core_rounded_to_f32_with_the_same_mask() {
    let (camera, sigmas, ch) = map();
    let along = ch.sigma(SigmaChannel::Along).expect("along");
    let cross = ch.sigma(SigmaChannel::Cross).expect("cross");
    let range = ch.channel(Channel::Range);
    let (mut valid, mut invalid) = (0, 0);
    for j in 0..36u32 {
        for i in 0..64u32 {
            let k = (j * 64 + i) as usize;
            match camera.locate_with_uncertainty(f64::from(i), f64::from(j), &sigmas) {
                Ok((_, u)) => {
                    valid += 1;
                    assert_eq!(along[k].to_bits(), (u.sigma_along_m as f32).to_bits());
                    assert_eq!(cross[k].to_bits(), (u.sigma_cross_m as f32).to_bits());
                    assert!(along[k] > 0.0 && cross[k] > 0.0);
                    assert!(!range[k].is_nan());
                }
                Err(_) => {
                    invalid += 1;
                    assert!(along[k].is_nan() && cross[k].is_nan() && range[k].is_nan());
                }
            }
        }
    }
    assert!(valid > 0 && invalid > 0, "{valid} valid, {invalid} not");
}

#[test]
fn nine_channel_maps_round_trip_bit_exact_in_every_compression() {
    let (camera, _, ch) = map();
    let dir = tempfile::tempdir().expect("tempdir");
    for c in [
        MapCompression::Zip,
        MapCompression::Zips,
        MapCompression::Piz,
        MapCompression::Rle,
        MapCompression::None,
    ] {
        let path = dir.path().join(format!("{c}.exr"));
        write_exr(&path, &ch, &toml(), camera.frame_origin(), c).expect("writes");
        let (back, header) = read_exr(&path).expect("reads");
        assert_eq!(header.compression, c);
        for (a, b) in ch.data.iter().zip(&back.data) {
            assert_eq!(bits(a), bits(b), "{c}");
        }
        let (s, t) = (
            ch.sigma.as_ref().expect("written"),
            back.sigma.as_ref().expect("read back"),
        );
        for (a, b) in s.iter().zip(t) {
            assert_eq!(bits(a), bits(b), "{c}");
        }
        let lut = Lut::open(&path).expect("opens");
        assert!(lut.has_uncertainty());
        for (i, j) in [(0, 0), (31, 30), (63, 35), (10, 20)] {
            let k = (j * 64 + i) as usize;
            assert_eq!(
                lut.stored_sigma(SigmaChannel::Along, i, j)
                    .map(f32::to_bits),
                Some(s[0][k].to_bits())
            );
            assert_eq!(
                lut.stored_sigma(SigmaChannel::Cross, i, j)
                    .map(f32::to_bits),
                Some(s[1][k].to_bits())
            );
        }
        assert_eq!(lut.stored_sigma(SigmaChannel::Along, 64, 0), None);
    }
}

#[test]
fn seven_channel_maps_still_read_without_sigma() {
    let (camera, _, mut ch) = map();
    ch.sigma = None;
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("seven.exr");
    write_exr(
        &path,
        &ch,
        &toml(),
        camera.frame_origin(),
        MapCompression::Zip,
    )
    .expect("writes");
    let (back, _) = read_exr(&path).expect("reads");
    assert_eq!(back.sigma, None);
    for (a, b) in ch.data.iter().zip(&back.data) {
        assert_eq!(bits(a), bits(b));
    }
    let lut = Lut::open(&path).expect("opens");
    assert!(!lut.has_uncertainty());
    assert_eq!(lut.stored_sigma(SigmaChannel::Along, 0, 0), None);
}

#[test]
fn a_map_with_only_one_sigma_channel_is_refused_by_name() {
    use exr::prelude::*;
    let (camera, _, ch) = map();
    let dir = tempfile::tempdir().expect("tempdir");
    // A well-formed map re-written by a generic EXR tool with sigma_cross
    // dropped: every other channel and attribute as shorefix wrote them.
    let good = dir.path().join("good.exr");
    write_exr(
        &good,
        &ch,
        &toml(),
        camera.frame_origin(),
        MapCompression::None,
    )
    .expect("writes");
    let mut image = read_all_flat_layers_from_file(&good).expect("reads");
    let layer = &mut image.layer_data[0];
    layer
        .channel_data
        .list
        .retain(|c| c.name.to_string() != "sigma_cross");
    let bad = dir.path().join("bad.exr");
    image.write().to_file(&bad).expect("writes");
    let e = read_exr(&bad).expect_err("refused");
    let m = e.to_string();
    assert!(m.contains("sigma_along without sigma_cross"), "{m}");
    // A stranger channel beside the nine is still an unexpected channel.
    let mut image = read_all_flat_layers_from_file(&good).expect("reads");
    let mut extra = image.layer_data[0].channel_data.list[0].clone();
    extra.name = Text::from("sigma_up");
    image.layer_data[0].channel_data.list.push(extra);
    image.layer_data[0]
        .channel_data
        .list
        .sort_by(|a, b| a.name.cmp(&b.name));
    let odd = dir.path().join("odd.exr");
    image.write().to_file(&odd).expect("writes");
    let m = read_exr(&odd).expect_err("refused").to_string();
    assert!(m.contains("unexpected channel \"sigma_up\""), "{m}");
}

#[test]
fn sigma_needs_buffers_of_the_camera_size_and_layered_maps_refuse_it() {
    let (camera, sigmas, _) = map();
    let mut small = Channels::new(10, 10).expect("buffers");
    assert!(generate_uncertainty_cpu(&camera, &sigmas, &mut small).is_err());
    assert!(small.sigma.is_none());
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("levels.exr");
    let h = camera.surface_height();
    let levels = [
        MapLevel {
            level: h,
            level_h: h,
        },
        MapLevel {
            level: h + 1.0,
            level_h: h + 1.0,
        },
    ];
    let e = write_exr_levels(
        &path,
        &camera,
        &toml(),
        &levels,
        MapCompression::Zip,
        &mut |_, cam, ch| {
            generate_cpu(cam, ch.as_mut_slices(), &mut |_| {})?;
            generate_uncertainty_cpu(cam, &sigmas, ch)
        },
        &mut |_| {},
    )
    .expect_err("refused");
    assert!(e.to_string().contains("uncertainty"), "{e}");
    assert!(!path.exists());
}
