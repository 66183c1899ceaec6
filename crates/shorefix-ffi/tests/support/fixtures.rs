//! Lookup-map fixtures for the `sf_lut_*` tests: one good map, one layered
//! map (three water levels) and one broken file per `sf_lut_open` fault.
//! Shared by `tests/lut.rs` and `examples/lut_fixtures.rs` (which writes them
//! for `examples/c/status_test.c` and `examples/c/lut_example.c`).

use std::path::{Path, PathBuf};

use exr::prelude::*;
// exr's prelude has its own `Result`.
use shorefix_lut::{
    generate_cpu, write_exr, write_exr_levels, Channels, MapCompression, MapLevel, ATTR_CAMERA,
    ATTR_ORIGIN, ATTR_VERSION,
};
use std::result::Result;

/// A Gdynia-like camera shrunk to 192 × 108 with non-round intrinsics,
/// distortion, roll and refraction; the horizon crosses the frame, so the map
/// has sky (NaN) and sea.
pub const SMALL: &str = r#"
[camera]
width = 192
height = 108
fx = 220.13
fy = 219.71
cx = 95.37
cy = 53.91
distortion = [-0.12, 0.03, 0.0004, -0.0002, 0.0]

[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
roll = 0.7

[surface]
refraction = 0.13
"#;

/// The seven channels of a lookup map.
const SEVEN: [&str; 7] = [
    "lat",
    "lon",
    "east",
    "north",
    "range",
    "footprint_along",
    "footprint_cross",
];

fn io<T, E: std::fmt::Display>(r: Result<T, E>, what: &str) -> Result<T, String> {
    r.map_err(|e| format!("{what}: {e}"))
}

/// Writes an EXR with arbitrary channels and the shorefix attributes, as a
/// foreign tool might.
fn foreign(path: &Path, w: usize, h: usize, names: &[&str], c: Compression) -> Result<(), String> {
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = names
        .iter()
        .map(|n| AnyChannel::new(*n, FlatSamples::F32(vec![1.0; w * h])))
        .collect();
    let mut attrs = LayerAttributes::default();
    attrs.other.insert(
        Text::from(ATTR_VERSION),
        AttributeValue::Text(Text::from("0.1.0")),
    );
    attrs.other.insert(
        Text::from(ATTR_CAMERA),
        AttributeValue::Text(Text::from(SMALL)),
    );
    let o = io(shorefix_config::load_str(SMALL), "camera")?.frame_origin();
    let mut bytes = SmallVec::new();
    for x in [o.lat_deg, o.lon_deg, o.h_m] {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    attrs.other.insert(
        Text::from(ATTR_ORIGIN),
        AttributeValue::Custom {
            kind: Text::from("v3d"),
            bytes,
        },
    );
    let enc = Encoding {
        compression: c,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new((w, h), attrs, enc, AnyChannels::sort(list));
    io(
        Image::from_layer(layer).write().to_file(path),
        &path.display().to_string(),
    )
}

/// Replaces the first occurrence of `from` in the file by `to` (same length).
fn patch(path: &Path, from: &[u8], to: &[u8]) -> Result<(), String> {
    let mut b = io(std::fs::read(path), "read")?;
    let pos = b
        .windows(from.len())
        .position(|w| w == from)
        .ok_or_else(|| format!("{}: pattern not found", path.display()))?;
    b.splice(pos..pos + to.len(), to.iter().copied());
    io(std::fs::write(path, b), "write")
}

/// The fixtures written by [`write_all`]: file name, and the `LutError`
/// variant (= `SF_STATUS_LUT_*`) opening it gives.
pub const BROKEN: [(&str, &str); 8] = [
    ("missing.exr", "Io"),
    ("text.exr", "Format"),
    ("truncated.exr", "Format"),
    ("channels.exr", "Channels"),
    ("size.exr", "Size"),
    ("attribute.exr", "Attribute"),
    ("compression.exr", "Compression"),
    ("camera.exr", "Camera"),
];

/// The water levels of `levels.exr`: (`shorefix.level`, `shorefix.level_h`).
/// The levels are in a chart-datum-like convention 31.4 m below the
/// ellipsoid, so that `level` and `level_h` differ and a reader that
/// confuses them fails; the middle layer is the camera file's own surface.
pub const LEVELS: [(f64, f64); 3] = [(-0.5, 30.9), (0.0, 31.4), (0.5, 31.9)];

/// The file name of the layered map [`write_all`] writes.
pub const LAYERED: &str = "levels.exr";

/// Writes the layered map of [`SMALL`] at [`LEVELS`] (ZIP) to `path`, as
/// `shorefix lut --water-levels` does.
pub fn write_levels(path: &Path) -> Result<(), String> {
    let camera = io(shorefix_config::load_str(SMALL), "camera")?;
    let levels: Vec<MapLevel> = LEVELS
        .iter()
        .map(|&(level, level_h)| MapLevel { level, level_h })
        .collect();
    io(
        write_exr_levels(
            path,
            &camera,
            SMALL,
            &levels,
            MapCompression::Zip,
            &mut |_, cam, ch| generate_cpu(cam, ch.as_mut_slices(), &mut |_| {}),
            &mut |_| {},
        ),
        LAYERED,
    )
}

/// Writes `good.exr` (the map of [`SMALL`], ZIP), [`LAYERED`]
/// ([`write_levels`]) and the broken files of [`BROKEN`] (all but
/// `missing.exr`) into `dir`; returns the good map's path.
pub fn write_all(dir: &Path) -> Result<PathBuf, String> {
    write_levels(&dir.join(LAYERED))?;
    let camera = io(shorefix_config::load_str(SMALL), "camera")?;
    let mut ch = Channels::for_camera(&camera);
    io(
        generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}),
        "generate",
    )?;
    let good = dir.join("good.exr");
    let origin = camera.frame_origin();
    io(
        write_exr(&good, &ch, SMALL, origin, MapCompression::Zip),
        "good",
    )?;
    let bytes = io(std::fs::read(&good), "read")?;
    io(
        std::fs::write(dir.join("text.exr"), "not an image\n"),
        "text",
    )?;
    let cut = bytes.get(..bytes.len() * 2 / 3).unwrap_or_default();
    io(std::fs::write(dir.join("truncated.exr"), cut), "truncated")?;
    let z = Compression::ZIP16;
    foreign(&dir.join("channels.exr"), 192, 108, &SEVEN[..6], z)?;
    foreign(&dir.join("size.exr"), 190, 108, &SEVEN, z)?;
    foreign(
        &dir.join("compression.exr"),
        192,
        108,
        &SEVEN,
        Compression::PXR24,
    )?;
    // "shorefix.origin" renamed in place: the attribute is missing.
    let attr = dir.join("attribute.exr");
    io(
        write_exr(&attr, &ch, SMALL, origin, MapCompression::None),
        "attribute",
    )?;
    patch(&attr, b"shorefix.origin", b"shorefix.origix")?;
    // A camera text that does not load (fx < 0), same length.
    let cam = dir.join("camera.exr");
    foreign(&cam, 192, 108, &SEVEN, Compression::Uncompressed)?;
    patch(&cam, b"fx = 220.13", b"fx = -1.000")?;
    Ok(good)
}
