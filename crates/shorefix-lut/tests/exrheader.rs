//! OpenEXR's own `exrheader` (Debian's `openexr`) reads our maps: channels,
//! FLOAT types, compression and the shorefix attributes.
//!
//! Without `exrheader` on PATH the test says so and passes, unless
//! `SHOREFIX_REQUIRE_EXRHEADER=1` (set by `scripts/test-lut.sh`, which
//! installs it) makes its absence a failure.

use std::process::Command;

use shorefix_lut::*;

const TOML: &str = "# Gdynia — shrunk (the em dash checks UTF-8 camera text)\n\
[camera]\nwidth = 64\nheight = 36\nfx = 73.4\nfy = 73.1\ncx = 31.7\ncy = 17.6\n\
[pose]\ncamera = { lat = 54.5330, lon = 18.5630, h = 73.0 }\ntarget = { lat = 54.5420, lon = 18.5900, h = 31.4 }\n";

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
    let camera = shorefix_config::load_str(TOML).expect("camera");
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
        write_exr(&path, &ch, TOML, camera.frame_origin(), c).expect("writes");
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
    let camera = shorefix_config::load_str(TOML).expect("camera");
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
        write_exr(&path, &ch, TOML, camera.frame_origin(), c).expect("writes");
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
