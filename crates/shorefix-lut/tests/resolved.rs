//! A map records its resolved camera (`shorefix.resolved`): opening one
//! made from a camera file with a `[datum]` reads no geoid grid, neither
//! PROJ's data nor a grid in the working directory; a record that is
//! malformed or disagrees with the pixels is a one-line error; a map of the
//! previous format (no record) opens from its camera text as before.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::*;
use shorefix_lut::{write_cpu_exr, Channel, Channels, Lut, MapCompression, ATTR_RESOLVED};

/// Set in the child process: the map to open and sample.
const CHILD_ENV: &str = "SHOREFIX_RESOLVED_CHILD_MAP";

/// The datum example camera at a tenth of its size (relative
/// `datum.geoid_grid = "egm96_15.gtx"`).
fn datum_text() -> String {
    support::scaled("gdynia-datum.toml", 10.0)
}

/// The camera of `text` with the real grid (PROJ's data), or `None` when
/// the grid is not installed (then the test is skipped, or fails under
/// CI=true).
fn camera_with_grid(text: &str) -> Option<shorefix_core::Camera> {
    match shorefix_config::load_str(text) {
        Ok(c) => Some(c),
        Err(e) if e.to_string().contains("not found") => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "PROJ's egm96_15.gtx is needed (Debian's proj-data): {e}"
            );
            println!("skipped: {e}");
            None
        }
        Err(e) => panic!("camera: {e}"),
    }
}

/// One line per sampled pixel: the f64 bits of the sample, or its error.
fn samples(lut: &Lut) -> String {
    let (w, h) = (f64::from(lut.width()), f64::from(lut.height()));
    let mut out = String::new();
    for j in 0..=12 {
        for i in 0..=12 {
            let (u, v) = (
                i as f64 * (w - 1.0) / 12.0,
                j as f64 * (h - 1.0) / 12.0 + 0.37,
            );
            match lut.sample(u, v) {
                Ok(s) => out.push_str(&format!(
                    "{u} {v} {:x} {:x} {:x} {:x} {:x}\n",
                    s.lat_deg.to_bits(),
                    s.lon_deg.to_bits(),
                    s.h_m.to_bits(),
                    s.east_m.to_bits(),
                    s.north_m.to_bits()
                )),
                Err(e) => out.push_str(&format!("{u} {v} {e:?}\n")),
            }
        }
    }
    out
}

/// A GTX grid covering the globe with N = 5 m everywhere (the real N at
/// Gdynia is about 29 m).
fn bogus_gtx() -> Vec<u8> {
    let mut b = Vec::new();
    for x in [-90.0f64, -180.0, 90.0, 90.0] {
        b.extend_from_slice(&x.to_be_bytes());
    }
    for n in [3i32, 5] {
        b.extend_from_slice(&n.to_be_bytes());
    }
    for _ in 0..15 {
        b.extend_from_slice(&5.0f32.to_be_bytes());
    }
    b
}

/// Opens `map` in a child process whose working directory holds a bogus
/// `egm96_15.gtx` and whose PROJ_DATA and PROJ_LIB name an empty folder;
/// returns its samples (or `err <message>`).
fn open_without_grid(dir: &Path, map: &Path) -> String {
    let cwd = dir.join("cwd");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&cwd).expect("cwd");
    std::fs::create_dir_all(&empty).expect("empty");
    std::fs::write(cwd.join("egm96_15.gtx"), bogus_gtx()).expect("grid");
    let out = Command::new(std::env::current_exe().expect("test binary"))
        .args(["child", "--exact", "--nocapture", "--test-threads=1"])
        .current_dir(&cwd)
        .env(CHILD_ENV, map)
        .env("PROJ_DATA", &empty)
        .env("PROJ_LIB", &empty)
        .output()
        .expect("child runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "child failed: {stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let start = stdout.find("<<<").expect("start") + 4;
    let end = stdout.find(">>>").expect("end");
    stdout[start..end].to_owned()
}

/// The child: opens the map named by [`CHILD_ENV`] and prints its samples
/// between `<<<` and `>>>` (nothing when run as a plain test).
#[test]
fn child() {
    let Some(map) = std::env::var_os(CHILD_ENV) else {
        return;
    };
    let body = match Lut::open(Path::new(&map)) {
        Ok(lut) => samples(&lut),
        Err(e) => format!("err {e}\n"),
    };
    println!("<<<\n{body}>>>");
}

fn write_map(dir: &Path, name: &str, text: &str, camera: &shorefix_core::Camera) -> PathBuf {
    let path = dir.join(name);
    write_cpu_exr(&path, camera, text, MapCompression::Zip, &mut |_| {}).expect("writes");
    path
}

#[test]
fn a_datum_map_opens_without_its_geoid_grid_with_the_same_samples() {
    let text = datum_text();
    let Some(camera) = camera_with_grid(&text) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let map = write_map(dir.path(), "datum.exr", &text, &camera);
    let lut = Lut::open(&map).expect("opens");
    // The map's camera is the camera made with the real grid, bit for bit.
    assert_eq!(lut.camera(), &camera);
    let with_grid = samples(&lut);
    assert!(with_grid.lines().filter(|l| !l.contains("Err")).count() > 50);
    assert!(!with_grid.contains("err"), "{with_grid}");
    let without = open_without_grid(dir.path(), &map);
    assert_eq!(without, with_grid, "samples differ without the grid");
}

/// Replaces the first `from` in `bytes` by `to` (the same length).
fn patch(bytes: &mut [u8], from: &[u8], to: &[u8]) {
    assert_eq!(from.len(), to.len());
    let at = bytes
        .windows(from.len())
        .position(|w| w == from)
        .unwrap_or_else(|| panic!("{:?} not in the file", String::from_utf8_lossy(from)));
    bytes[at..at + to.len()].copy_from_slice(to);
}

#[test]
fn a_resolved_camera_that_is_malformed_or_disagrees_with_the_pixels_is_a_one_line_error() {
    let text = datum_text();
    let Some(camera) = camera_with_grid(&text) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let map = write_map(dir.path(), "datum.exr", &text, &camera);
    let good = std::fs::read(&map).expect("read");
    let fx = format!("intrinsics {:?}", camera.lens().fx);
    let cases: Vec<(Vec<u8>, Vec<u8>, &str)> = vec![
        // fx 220 → 320: loads, but the pixels are another camera's.
        (
            fx.clone().into_bytes(),
            fx.replacen("intrinsics 2", "intrinsics 3", 1).into_bytes(),
            "disagrees with the map's camera",
        ),
        (
            fx.clone().into_bytes(),
            fx.replacen("intrinsics 2", "intrinsics x", 1).into_bytes(),
            "shorefix.resolved: line 4: intrinsics",
        ),
        (
            b"shorefix.resolved 1".to_vec(),
            b"shorefix.resolved 9".to_vec(),
            "record version 9",
        ),
        (
            b"\nsurface ellipsoid".to_vec(),
            b"\nsurface ellipsoiq".to_vec(),
            "surface: model \"ellipsoiq\"",
        ),
        (
            b"shorefix.format\0int\0\x04\0\0\0\x02".to_vec(),
            b"shorefix.format\0int\0\x04\0\0\0\x03".to_vec(),
            "shorefix.format is 3: this reader opens map formats 1 to 2",
        ),
        (
            b"shorefix.resolved\0string".to_vec(),
            b"shorefix.resolvex\0string".to_vec(),
            "shorefix.resolved is missing (map format 2)",
        ),
    ];
    for (from, to, want) in cases {
        let mut bytes = good.clone();
        patch(&mut bytes, &from, &to);
        let e = Lut::from_bytes(&bytes)
            .err()
            .unwrap_or_else(|| panic!("{want}: opens"))
            .to_string();
        assert!(e.contains(want) && !e.contains('\n'), "{want}: {e}");
    }
}

#[test]
fn an_oversized_resolved_camera_is_refused_before_it_is_parsed() {
    let text = datum_text();
    let Some(camera) = camera_with_grid(&text) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let map = write_map(dir.path(), "datum.exr", &text, &camera);
    let good = std::fs::read(&map).expect("read");
    // The attribute's size field and text grown by 20 000 bytes; the header
    // check refuses it before anything else is read.
    let name = format!("{ATTR_RESOLVED}\0string\0");
    let at = good
        .windows(name.len())
        .position(|w| w == name.as_bytes())
        .expect("attribute")
        + name.len();
    let len = i32::from_le_bytes(good[at..at + 4].try_into().expect("4")) as usize;
    let mut bytes = good[..at].to_vec();
    bytes.extend_from_slice(&((len + 20_000) as i32).to_le_bytes());
    bytes.extend_from_slice(&good[at + 4..at + 4 + len]);
    bytes.extend(std::iter::repeat_n(b'#', 20_000));
    bytes.extend_from_slice(&good[at + 4 + len..]);
    let Err(e) = Lut::from_bytes(&bytes) else {
        panic!("an oversized record opens");
    };
    let e = e.to_string();
    assert!(
        e.contains("shorefix.resolved is 20") && e.contains("at most 16384") && !e.contains('\n'),
        "{e}"
    );
}

/// A map in the layout the writer had before `shorefix.resolved`: the
/// channels, `shorefix.version`, `shorefix.camera`, `shorefix.origin` and
/// `shorefix.checksum`, and nothing else of shorefix's.
fn write_format1(path: &Path, text: &str, camera: &shorefix_core::Camera, ch: &Channels) {
    let (w, h) = (ch.width as usize, ch.height as usize);
    let mut names: Vec<Channel> = Channel::ALL.to_vec();
    names.sort_by_key(|c| c.name());
    let mut raw = Vec::new();
    for y in 0..h {
        for c in &names {
            for x in &ch.channel(*c)[y * w..(y + 1) * w] {
                raw.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    let mut attributes = LayerAttributes::default();
    let mut put = |k: &str, v: AttributeValue| {
        attributes.other.insert(Text::from(k), v);
    };
    put(
        "shorefix.version",
        AttributeValue::Text(Text::from("0.1.0")),
    );
    put(
        "shorefix.camera",
        AttributeValue::Text(Text::from_slice_unchecked(text.as_bytes())),
    );
    let o = camera.frame_origin();
    let v3d: SmallVec<[u8; 16]> = [o.lat_deg, o.lon_deg, o.h_m]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    put(
        "shorefix.origin",
        AttributeValue::Custom {
            kind: Text::from("v3d"),
            bytes: v3d,
        },
    );
    put(
        "shorefix.checksum",
        AttributeValue::Text(Text::from(
            format!("crc32c:{:08x}", crc32c::crc32c(&raw)).as_str(),
        )),
    );
    let px = |p: Vec2<usize>| {
        let i = p.y() * w + p.x();
        let g = |c: Channel| ch.channel(c)[i];
        (
            g(Channel::Lat),
            g(Channel::Lon),
            g(Channel::East),
            g(Channel::North),
            g(Channel::Range),
            g(Channel::FootprintAlong),
            g(Channel::FootprintCross),
        )
    };
    let channels = SpecificChannels::build()
        .with_channel("lat")
        .with_channel("lon")
        .with_channel("east")
        .with_channel("north")
        .with_channel("range")
        .with_channel("footprint_along")
        .with_channel("footprint_cross")
        .with_pixel_fn(px);
    let layer = Layer::new((w, h), attributes, Encoding::SMALL_LOSSLESS, channels);
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .expect("writes the old layout");
}

#[test]
fn a_map_of_the_previous_format_opens_from_its_camera_text() {
    let text = datum_text();
    let Some(camera) = camera_with_grid(&text) else {
        return;
    };
    let dir = tempfile::tempdir().expect("tempdir");
    let mut ch = Channels::for_camera(&camera);
    shorefix_lut::generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let old = dir.path().join("old.exr");
    write_format1(&old, &text, &camera, &ch);
    let lut = Lut::open(&old).expect("an old map opens");
    assert_eq!(lut.header().format, 1);
    assert!(lut.header().resolved.is_none());
    assert_eq!(lut.camera(), &camera);
    let new = write_map(dir.path(), "new.exr", &text, &camera);
    assert_eq!(samples(&lut), samples(&Lut::open(&new).expect("opens")));
    // Its camera comes from the text, so it still needs the grid: with a
    // wrong one in the working directory (N = 5 m, not 29 m) the camera is
    // another, refused in one line.
    let without = open_without_grid(dir.path(), &old);
    assert!(
        without.starts_with("err ")
            && without.contains("shorefix.origin")
            && without.contains("is not the frame origin")
            && without.lines().count() == 1,
        "{without}"
    );
}
