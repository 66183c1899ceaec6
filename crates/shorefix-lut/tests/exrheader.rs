//! OpenEXR's own `exrheader` (Debian's `openexr`) reads our maps: channels,
//! FLOAT types, compression and the shorefix attributes.
//!
//! Without `exrheader` on PATH the test says so and passes, unless
//! `SHOREFIX_REQUIRE_EXRHEADER=1` (set by `scripts/test-lut.sh`, which
//! installs it) makes its absence a failure.

use std::process::Command;

use shorefix_lut::*;

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/), after a comment
/// with an em dash (the map embeds the camera text: UTF-8 is checked).
fn toml() -> String {
    format!(
        "# Gdynia — shrunk\n{}",
        include_str!("../../../tests/data/cameras/gdynia-64x36.toml")
    )
}

#[test]
fn exrheader_reads_channels_types_compression_and_attributes() {
    let probe = Command::new("exrheader").arg("--help").output();
    if probe.is_err() {
        assert!(
            std::env::var_os("SHOREFIX_REQUIRE_EXRHEADER").is_none()
                && std::env::var("CI").as_deref() != Ok("true"),
            "exrheader not found under CI=true (apt-get install openexr)"
        );
        eprintln!("exrheader not installed: skipped (scripts/test-lut.sh installs it)");
        return;
    }
    let camera = shorefix_config::load_str(&toml()).expect("camera");
    let mut ch = Channels::for_camera(&camera);
    generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let dir = tempfile::tempdir().expect("tempdir");
    for (c, shown) in [
        (MapCompression::Zip, "zip, multi-scanline blocks"),
        (MapCompression::Zips, "zip, individual scanlines"),
        (MapCompression::Piz, "piz"),
        (MapCompression::Rle, "run-length encoding"),
        (MapCompression::None, "none"),
    ] {
        let path = dir.path().join(format!("{c}.exr"));
        write_exr(&path, &ch, &toml(), camera.frame_origin(), c).expect("writes");
        let out = Command::new("exrheader").arg(&path).output().expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        for name in [
            "east",
            "footprint_along",
            "footprint_cross",
            "lat",
            "lon",
            "north",
            "range",
        ] {
            let line = format!("    {name}, 32-bit floating-point, sampling 1 1");
            assert!(
                text.contains(&line),
                "{c}: no FLOAT channel {name}:\n{text}"
            );
        }
        assert_eq!(text.matches("32-bit floating-point").count(), 7, "{text}");
        assert!(
            text.contains(&format!("compression (type compression): {shown}")),
            "{c}:\n{text}"
        );
        assert!(
            text.contains("dataWindow (type box2i): (0 0) - (63 35)"),
            "{text}"
        );
        assert!(
            text.contains("shorefix.version (type string): \"0.1.0\""),
            "{text}"
        );
        assert!(
            text.contains("shorefix.camera (type string): \"# Gdynia — shrunk"),
            "{text}"
        );
        assert!(text.contains("fx = 73.4"), "{text}");
        assert!(text.contains("shorefix.origin (type v3d)"), "{text}");
        assert!(
            text.contains("type (type string): \"scanlineimage\""),
            "{text}"
        );
    }
}

/// A map with the uncertainty channels (`shorefix lut --uncertainty`): nine
/// FLOAT channels, listed in name order.
#[test]
fn exrheader_lists_nine_float_channels_with_uncertainty() {
    if Command::new("exrheader").arg("--help").output().is_err() {
        assert!(
            std::env::var_os("SHOREFIX_REQUIRE_EXRHEADER").is_none()
                && std::env::var("CI").as_deref() != Ok("true"),
            "exrheader not found under CI=true (apt-get install openexr)"
        );
        eprintln!("exrheader not installed: skipped (scripts/test-lut.sh installs it)");
        return;
    }
    let camera = shorefix_config::load_str(&toml()).expect("camera");
    let sigmas = shorefix_core::Sigmas {
        px: 0.5,
        yaw_deg: 0.02,
        pitch_deg: 0.01,
        roll_deg: 0.02,
        camera_h_m: 0.3,
        water_m: 0.1,
    };
    let mut ch = Channels::for_camera(&camera);
    generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    generate_uncertainty_cpu(&camera, &sigmas, &mut ch).expect("sigma");
    let dir = tempfile::tempdir().expect("tempdir");
    for c in [
        MapCompression::Zip,
        MapCompression::Piz,
        MapCompression::None,
    ] {
        let path = dir.path().join(format!("{c}.exr"));
        write_exr(&path, &ch, &toml(), camera.frame_origin(), c).expect("writes");
        let out = Command::new("exrheader").arg(&path).output().expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        let names = [
            "east",
            "footprint_along",
            "footprint_cross",
            "lat",
            "lon",
            "north",
            "range",
            "sigma_along",
            "sigma_cross",
        ];
        let mut at = Vec::new();
        for name in names {
            let line = format!("    {name}, 32-bit floating-point, sampling 1 1");
            at.push(
                text.find(&line)
                    .unwrap_or_else(|| panic!("{c}: no FLOAT channel {name}:\n{text}")),
            );
        }
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{c}: order:\n{text}");
        assert_eq!(text.matches("32-bit floating-point").count(), 9, "{text}");
    }
}
