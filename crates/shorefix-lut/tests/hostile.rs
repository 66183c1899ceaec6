//! Maps made to hurt their reader: headers that declare more pixels, parts
//! or channels than the file holds, and valid maps cut short. Each must be a
//! one-line error from `Lut::open`, and none may try a large allocation:
//! the opens run in a child process (this test binary again) under
//! `ulimit -v` of 2 GiB, where an allocation the 24 GB machine would grant
//! fails and aborts the child, failing the test.

use std::path::{Path, PathBuf};
use std::process::Command;

use shorefix_lut::*;

/// The child's list of maps to open (one path a line).
const CHILD_ENV: &str = "SHOREFIX_HOSTILE_MAPS";
/// The child's address space, KiB.
const CHILD_VM_KIB: u64 = 2 << 20;

fn gdynia() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::read_to_string(root.join("examples/cameras/gdynia.toml")).expect("camera file")
}

/// One OpenEXR attribute: name, type name, size, bytes.
fn attr(out: &mut Vec<u8>, name: &str, ty: &str, data: &[u8]) {
    out.extend_from_slice(name.as_bytes());
    out.push(0);
    out.extend_from_slice(ty.as_bytes());
    out.push(0);
    out.extend_from_slice(&(data.len() as i32).to_le_bytes());
    out.extend_from_slice(data);
}

/// A single-part scanline header with the shorefix attributes and data
/// window `window` (x min, y min, x max, y max), FLOAT channels `channels`,
/// OpenEXR compression code `compression` (0 none, 2 ZIPS, 3 ZIP), and no
/// pixel data after it (the offset table is cut off).
fn header(camera: &str, window: [i32; 4], channels: &[String], compression: u8) -> Vec<u8> {
    header_with(camera, window, channels, compression, &[])
}

/// [`header`] with the attributes `extra` (name, type name, bytes) added.
fn header_with(
    camera: &str,
    window: [i32; 4],
    channels: &[String],
    compression: u8,
    extra: &[(&str, &str, &[u8])],
) -> Vec<u8> {
    let mut ch = Vec::new();
    for c in channels {
        ch.extend_from_slice(c.as_bytes());
        ch.push(0);
        ch.extend_from_slice(&2i32.to_le_bytes()); // FLOAT
        ch.extend_from_slice(&[0, 0, 0, 0]); // pLinear, reserved
        ch.extend_from_slice(&1i32.to_le_bytes());
        ch.extend_from_slice(&1i32.to_le_bytes());
    }
    ch.push(0);
    let b: Vec<u8> = window.iter().flat_map(|v| v.to_le_bytes()).collect();
    // The camera's own origin where it loads, so that only the size is wrong.
    let o = shorefix_config::load_str(camera)
        .map(|c| c.frame_origin())
        .map(|o| [o.lat_deg, o.lon_deg, o.h_m])
        .unwrap_or([54.533, 18.563, 31.4]);
    let origin: Vec<u8> = o.iter().flat_map(|v| v.to_le_bytes()).collect();
    let mut h = Vec::new();
    attr(&mut h, "channels", "chlist", &ch);
    attr(&mut h, "compression", "compression", &[compression]);
    attr(&mut h, "dataWindow", "box2i", &b);
    attr(&mut h, "displayWindow", "box2i", &b);
    attr(&mut h, "lineOrder", "lineOrder", &[0]);
    attr(&mut h, "pixelAspectRatio", "float", &1f32.to_le_bytes());
    attr(&mut h, "screenWindowCenter", "v2f", &[0; 8]);
    attr(&mut h, "screenWindowWidth", "float", &1f32.to_le_bytes());
    attr(&mut h, "shorefix.version", "string", b"0.1.0");
    attr(&mut h, "shorefix.camera", "string", camera.as_bytes());
    attr(&mut h, "shorefix.origin", "v3d", &origin);
    for (name, ty, data) in extra {
        attr(&mut h, name, ty, data);
    }
    h.push(0);
    let mut f = vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0];
    f.extend_from_slice(&h);
    f
}

fn seven() -> Vec<String> {
    let mut v: Vec<String> = Channel::ALL.iter().map(|c| c.name().to_owned()).collect();
    v.sort();
    v
}

/// The Gdynia camera at `w` × `h` pixels.
fn sized(w: u32, h: u32) -> String {
    gdynia()
        .replace("width = 1920", &format!("width = {w}"))
        .replace("height = 1080", &format!("height = {h}"))
}

/// Opens every map listed in the child's list and prints one line each:
/// `ok` or `err <message>`.
fn child(list: &str) {
    let paths = std::fs::read_to_string(list).expect("list");
    for p in paths.lines() {
        match Lut::open(p) {
            Ok(_) => println!("{p}\tok"),
            Err(e) => println!("{p}\terr\t{}", e.to_string().replace('\n', "\\n")),
        }
    }
}

/// Runs the child on `maps` under the memory limit; returns its line per
/// map (path → result).
fn open_in_child(dir: &Path, maps: &[PathBuf]) -> Vec<(PathBuf, String)> {
    let list = dir.join("maps.txt");
    let text: Vec<String> = maps.iter().map(|p| p.display().to_string()).collect();
    std::fs::write(&list, text.join("\n")).expect("list");
    let exe = std::env::current_exe().expect("test binary");
    let out = Command::new("sh")
        .arg("-c")
        .arg(format!("ulimit -v {CHILD_VM_KIB} && exec \"$0\" \"$@\""))
        .arg(exe)
        .args([
            "hostile_maps_are_one_line_errors_within_a_memory_limit",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(CHILD_ENV, &list)
        .env("MALLOC_ARENA_MAX", "2")
        .output()
        .expect("child runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the child failed ({}): a map made it abort or panic\nstdout:\n{stdout}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    maps.iter()
        .map(|m| {
            let key = format!("{}\t", m.display());
            let line = stdout
                .lines()
                // The harness's "test … " may start the first line.
                .find_map(|l| l.find(&key).map(|at| &l[at + key.len()..]))
                .unwrap_or_else(|| panic!("no line for {}:\n{stdout}", m.display()));
            (m.clone(), line.to_owned())
        })
        .collect()
}

#[test]
fn hostile_maps_are_one_line_errors_within_a_memory_limit() {
    if let Ok(list) = std::env::var(CHILD_ENV) {
        child(&list);
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let mut maps: Vec<(PathBuf, &str)> = Vec::new();
    let mut put = |name: &str, bytes: &[u8], expect: &'static str| {
        let p = dir.path().join(name);
        std::fs::write(&p, bytes).expect("write");
        maps.push((p, expect));
    };
    // The review's bomb: 100 000 x 100 000 pixels in 1 180 bytes.
    let big = sized(100_000, 100_000);
    put(
        "bomb.exr",
        &header(&big, [0, 0, 99_999, 99_999], &seven(), 3),
        "100000x100000",
    );
    put(
        "wide.exr",
        &header(&sized(100_000, 1080), [0, 0, 99_999, 1079], &seven(), 3),
        "100000x1080",
    );
    // At the side limit: 120 GB of samples declared, over the 16 GiB cap.
    put(
        "limit.exr",
        &header(&sized(65_536, 65_536), [0, 0, 65_535, 65_535], &seven(), 3),
        "bytes of samples",
    );
    // Within every limit, 1.9 GB of samples, but the file is its header.
    let fits = sized(8192, 8192);
    for (c, name) in [
        (0u8, "none"),
        (2, "zips"),
        (3, "zip"),
        (4, "piz"),
        (1, "rle"),
    ] {
        put(
            &format!("short-{name}.exr"),
            &header(&fits, [0, 0, 8191, 8191], &seven(), c),
            "truncated",
        );
    }
    // A window that does not start at the origin, or is empty.
    put(
        "negative.exr",
        &header(&gdynia(), [-10, -10, 1909, 1069], &seven(), 3),
        "",
    );
    put(
        "inverted.exr",
        &header(&gdynia(), [0, 0, -5, -5], &seven(), 3),
        "",
    );
    // Many channels: unknown names, and the same name again and again.
    let many: Vec<String> = (0..5000).map(|k| format!("c{k:05}")).collect();
    put(
        "many.exr",
        &header(&gdynia(), [0, 0, 1919, 1079], &many, 3),
        "unexpected channel",
    );
    let mut twice = seven();
    twice.extend(std::iter::repeat_n("lat".to_owned(), 3000));
    twice.sort();
    put(
        "twice.exr",
        &header(&gdynia(), [0, 0, 1919, 1079], &twice, 3),
        "unique",
    );
    // A tall map of one-line blocks: its offset table alone is 512 KiB.
    let tall = sized(2, 65_536);
    put(
        "table.exr",
        &header(&tall, [0, 0, 1, 65_535], &seven(), 2),
        "truncated",
    );

    // A hostile resolved camera (format 2): far over its size cap, not
    // UTF-8, absurd numbers, a newer format.
    let g = gdynia();
    let window = [0, 0, 1919, 1079];
    let format2: (&str, &str, &[u8]) = ("shorefix.format", "int", &[2, 0, 0, 0]);
    let huge = vec![b'9'; 1 << 20];
    put(
        "resolved-huge.exr",
        &header_with(
            &g,
            window,
            &seven(),
            3,
            &[format2, ("shorefix.resolved", "string", &huge)],
        ),
        "at most 16384",
    );
    put(
        "resolved-binary.exr",
        &header_with(
            &g,
            window,
            &seven(),
            3,
            &[
                format2,
                ("shorefix.resolved", "string", &[0xff, 0xfe, 0, 1]),
            ],
        ),
        "not UTF-8",
    );
    let absurd = "shorefix.resolved 1\nellipsoid 6378137.0 298.257223563\nimage 4294967295 4294967295\n\
        intrinsics 1e308 1e308 -1e308 1e308 0.0\ndistortion 1e300 0.0 0.0 0.0 0.0 0.0 0.0 0.0\n\
        camera 54.533 18.563 73.0\nattitude explicit 0.0 -90.0 0.0\nsurface ellipsoid geodetic 0.0 none\n";
    put(
        "resolved-absurd.exr",
        &header_with(
            &g,
            window,
            &seven(),
            3,
            &[format2, ("shorefix.resolved", "string", absurd.as_bytes())],
        ),
        "shorefix.resolved: camera.width",
    );
    put(
        "resolved-newer.exr",
        &header_with(
            &g,
            window,
            &seven(),
            3,
            &[("shorefix.format", "int", &[3, 0, 0, 0])],
        ),
        "shorefix.format is 3",
    );
    put(
        "resolved-missing.exr",
        &header_with(&g, window, &seven(), 3, &[format2]),
        "shorefix.resolved is missing",
    );

    // A valid map, cut at every 64th of its length, in each compression.
    let cam = shorefix_config::load_str(&sized(96, 54)).expect("camera");
    let text = sized(96, 54);
    let mut wholes = Vec::new();
    for c in MapCompression::ALL {
        let p = dir.path().join(format!("whole-{c}.exr"));
        write_cpu_exr(&p, &cam, &text, c, &mut |_| {}).expect("writes");
        let bytes = std::fs::read(&p).expect("read");
        for k in 1..64 {
            let n = bytes.len() * k / 64;
            put(&format!("cut-{c}-{k:02}.exr"), &bytes[..n], "");
        }
        wholes.push(p);
    }
    maps.extend(wholes.into_iter().map(|p| (p, "ok")));

    let paths: Vec<PathBuf> = maps.iter().map(|(p, _)| p.clone()).collect();
    let results = open_in_child(dir.path(), &paths);
    for ((path, result), (_, expect)) in results.iter().zip(&maps) {
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("?");
        if *expect == "ok" {
            assert_eq!(result, "ok", "{name}");
            continue;
        }
        let message = result
            .strip_prefix("err\t")
            .unwrap_or_else(|| panic!("{name} opened: {result}"));
        assert!(!message.contains("\\n"), "{name}: not one line: {message}");
        assert!(message.contains(name), "{name}: names no file: {message}");
        assert!(message.contains(expect), "{name}: {message}");
    }
}

/// The same bomb from memory (`Lut::from_bytes`): a one-line error.
#[test]
fn the_bomb_in_memory_is_refused_before_any_allocation() {
    let big = sized(100_000, 100_000);
    let bytes = header(&big, [0, 0, 99_999, 99_999], &seven(), 3);
    let e = Lut::from_bytes(&bytes).expect_err("refused");
    assert!(matches!(e, LutError::Size(_)), "{e:?}");
    assert!(e.to_string().contains("100000x100000"), "{e}");
}

/// A file of 65 parts (one more than a map may have) is refused on its
/// part count, before any part is read; and the writer refuses 65 levels
/// before writing anything.
#[test]
fn more_parts_than_a_map_may_have_are_refused() {
    use exr::prelude::*;
    let dir = tempfile::tempdir().expect("tempdir");
    let layers: Vec<_> = (0..65)
        .map(|k| {
            let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = seven()
                .iter()
                .map(|n| AnyChannel::new(n.as_str(), FlatSamples::F32(vec![0.0; 4])))
                .collect();
            let attributes = LayerAttributes {
                layer_name: Some(Text::from(format!("level {k}").as_str())),
                ..Default::default()
            };
            Layer::new(
                (2, 2),
                attributes,
                Encoding::UNCOMPRESSED,
                AnyChannels::sort(channels),
            )
        })
        .collect();
    let p = dir.path().join("parts.exr");
    Image::from_layers(
        ImageAttributes::new(IntegerBounds::from_dimensions((2, 2))),
        layers,
    )
    .write()
    .to_file(&p)
    .expect("writes");
    let Err(e) = Lut::open(&p) else {
        panic!("a 65-part file opened")
    };
    assert!(matches!(e, LutError::Size(_)), "{e:?}");
    assert!(
        e.to_string().contains("65 parts, a map has at most 64"),
        "{e}"
    );

    let text = sized(32, 18);
    let cam = shorefix_config::load_str(&text).expect("camera");
    let levels: Vec<MapLevel> = (0..65)
        .map(|k| MapLevel {
            level: f64::from(k) * 0.1,
            level_h: f64::from(k) * 0.1,
        })
        .collect();
    let out = dir.path().join("levels.exr");
    let e = write_exr_levels(
        &out,
        &cam,
        &text,
        &levels,
        MapCompression::Zip,
        &mut |_, c, ch| generate_cpu(c, ch.as_mut_slices(), &mut |_| {}),
        &mut |_| {},
    )
    .expect_err("refused");
    assert!(
        e.to_string()
            .contains("65 levels, a layered map has at most 64"),
        "{e}"
    );
    assert!(!out.exists());
}
