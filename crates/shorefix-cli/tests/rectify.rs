//! `shorefix rectify`: a frame through the command line to a GeoTIFF that
//! `gdalinfo` reads (CRS, geotransform, bands), and bad input — each a
//! one-line error naming the argument, exit 1, no output file.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The Gdynia example camera, 1920 × 1080.
const GDYNIA: &str = "examples/cameras/gdynia.toml";

/// A grey (or RGB) 8-bit PNG of `w` × `h` pixels, a gradient, written by
/// gdal_translate from a raw file (GDAL's own tools make the frames).
fn png(dir: &Path, name: &str, w: usize, h: usize, bands: usize) -> PathBuf {
    let raw = dir.join(format!("{name}.raw"));
    let bytes: Vec<u8> = (0..bands * w * h)
        .map(|k| ((k % w) * 255 / w) as u8)
        .collect();
    std::fs::write(&raw, bytes).unwrap();
    let hdr = format!(
        "ENVI\nsamples = {w}\nlines = {h}\nbands = {bands}\nheader offset = 0\nfile type = ENVI Standard\n\
         data type = 1\ninterleave = bsq\nbyte order = 0\n"
    );
    std::fs::write(dir.join(format!("{name}.hdr")), hdr).unwrap();
    let out = dir.join(format!("{name}.png"));
    let st = std::process::Command::new("gdal_translate")
        .args(["-q", "-of", "PNG", s(&raw), s(&out)])
        .status()
        .expect("gdal_translate (gdal-bin) runs");
    assert!(st.success());
    out
}

fn gdalinfo(path: &Path) -> serde_json::Value {
    let out = std::process::Command::new("gdalinfo")
        .arg("-json")
        .arg(path)
        .output()
        .expect("gdalinfo runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

/// The sea in front of the Gdynia camera, UTM 34N, 10 m cells.
const BOUNDS: &str = "342000,6045000,346000,6049000";

#[test]
fn a_frame_becomes_a_geotiff_gdal_reads() {
    let dir = tempfile::tempdir().unwrap();
    let frame = png(dir.path(), "f", 1920, 1080, 1);
    let out = dir.path().join("plan.tif");
    let run = shorefix()
        .args([
            "rectify",
            GDYNIA,
            s(&frame),
            "--crs",
            "EPSG:32634",
            "--bounds",
            BOUNDS,
        ])
        .args(["--resolution", "10", "-o", s(&out)])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("400 x 400 cells"), "{err}");
    let info = gdalinfo(&out);
    assert_eq!(info["size"], serde_json::json!([400, 400]));
    assert_eq!(
        info["geoTransform"],
        serde_json::json!([342000.0, 10.0, 0.0, 6049000.0, 0.0, -10.0])
    );
    let wkt = info["coordinateSystem"]["wkt"].as_str().unwrap();
    assert!(wkt.trim_end().ends_with("ID[\"EPSG\",32634]]"), "{wkt}");
    let colours: Vec<&str> = info["bands"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["colorInterpretation"].as_str().unwrap())
        .collect();
    assert_eq!(colours, ["Gray", "Alpha"]);
    // With --z in EGM96 heights: the sea about 29.5 m above the ellipsoid.
    let z = dir.path().join("plan_z.tif");
    let run = shorefix()
        .args([
            "rectify",
            GDYNIA,
            s(&frame),
            "--crs",
            "EPSG:32634",
            "--vertical",
            "EPSG:5773",
        ])
        .args([
            "--bounds",
            BOUNDS,
            "--resolution",
            "10",
            "--z",
            "0",
            "-o",
            s(&z),
        ])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}

/// Runs `shorefix rectify ARGS`, which must fail with one line naming
/// `needle`, exit status 1 and no `out` left.
fn refused(args: &[&str], out: &Path, needle: &str) {
    let run = shorefix()
        .arg("rectify")
        .args(args)
        .args(["-o", s(out)])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!out.exists(), "{args:?}: wrote {}", out.display());
    let left: Vec<_> = std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .filter_map(Result::ok)
        .filter(|e| e.file_name().to_string_lossy().contains("shorefix-"))
        .collect();
    assert!(left.is_empty(), "{args:?}: temporaries left: {left:?}");
}

#[test]
fn bad_input_is_one_line_naming_the_argument() {
    let dir = tempfile::tempdir().unwrap();
    let frame = png(dir.path(), "f", 1920, 1080, 1);
    let small = png(dir.path(), "small", 640, 360, 1);
    let rgb = png(dir.path(), "rgb", 1920, 1080, 3);
    let not_image = dir.path().join("notes.png");
    std::fs::write(&not_image, "not an image").unwrap();
    let out = dir.path().join("plan.tif");
    let f = s(&frame);
    let grid = |b: &'static str, r: &'static str| -> Vec<&'static str> {
        vec!["--crs", "EPSG:32634", "--bounds", b, "--resolution", r]
    };
    let cases: Vec<(Vec<&str>, Vec<&str>, &str)> = vec![
        (
            vec![GDYNIA, f],
            grid("346000,6045000,342000,6049000", "10"),
            "--bounds: XMIN (346000) must be less than XMAX",
        ),
        (
            vec![GDYNIA, f],
            grid(BOUNDS, "0"),
            "--resolution must be finite and > 0",
        ),
        (
            vec![GDYNIA, f],
            grid(BOUNDS, "-5"),
            "--resolution must be finite and > 0",
        ),
        (vec![GDYNIA, f], grid(BOUNDS, "3"), "is not a whole number"),
        (
            vec![GDYNIA, f],
            grid("0,0,1e6,1e6", "0.01"),
            "more than 2^31",
        ),
        (
            vec![GDYNIA, f],
            grid("342000,6045000,346000", "10"),
            "--bounds",
        ),
        (
            vec![GDYNIA, s(&small)],
            grid(BOUNDS, "10"),
            "small.png: the frame is 640 x 360 pixels, its camera 1920 x 1080",
        ),
        (
            vec![GDYNIA, s(&not_image)],
            grid(BOUNDS, "10"),
            "notes.png: cannot read the image",
        ),
        (
            vec![GDYNIA, f, GDYNIA, s(&rgb)],
            grid(BOUNDS, "10"),
            "must share channels and depth: grey 8-bit and RGB 8-bit",
        ),
        (
            vec![f, GDYNIA],
            grid(BOUNDS, "10"),
            "comes before any camera file",
        ),
        (vec![GDYNIA], grid(BOUNDS, "10"), "has no frame after it"),
        (vec![GDYNIA, f, f], grid(BOUNDS, "10"), "has 2 frames"),
        (
            vec![GDYNIA, f],
            vec![
                "--crs",
                "EPSG:999999",
                "--bounds",
                BOUNDS,
                "--resolution",
                "10",
            ],
            "--crs",
        ),
    ];
    for (views, options, needle) in cases {
        let args: Vec<&str> = views.into_iter().chain(options).collect();
        refused(&args, &out, needle);
    }
    // An output that is an input.
    let run = shorefix()
        .args([
            "rectify",
            GDYNIA,
            f,
            "--crs",
            "EPSG:32634",
            "--bounds",
            BOUNDS,
            "--resolution",
            "10",
        ])
        .args(["-o", f])
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("is the same file as the frame"));
}

/// `-o -`: the GeoTIFF on stdout, the same bytes as `-o FILE`, the report
/// on stderr; and a map, a PNG and a calibrated camera file likewise.
#[test]
fn dash_writes_the_file_to_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let frame = png(dir.path(), "f", 1920, 1080, 1);
    let file = dir.path().join("plan.tif");
    let args = |o: &str| -> Vec<String> {
        [
            "rectify",
            GDYNIA,
            s(&frame),
            "--crs",
            "EPSG:32634",
            "--bounds",
            BOUNDS,
            "--resolution",
            "10",
            "-o",
            o,
        ]
        .map(String::from)
        .to_vec()
    };
    let run = shorefix().args(args(s(&file))).output().unwrap();
    assert!(run.status.success());
    let piped = shorefix().args(args("-")).output().unwrap();
    assert!(
        piped.status.success(),
        "{}",
        String::from_utf8_lossy(&piped.stderr)
    );
    assert_eq!(piped.stdout, std::fs::read(&file).unwrap());
    assert!(String::from_utf8_lossy(&piped.stderr).contains("400 x 400 cells"));
    assert!(!root().join("-").exists(), "a file named -");
    // The others: their bytes on stdout, their reports on stderr.
    for (args, magic) in [
        (vec!["lut", GDYNIA, "-o", "-"], &b"\x76\x2f\x31\x01"[..]),
        (vec!["preview", GDYNIA, "-o", "-"], &b"\x89PNG"[..]),
        (
            vec!["calibrate", GDYNIA, "examples/points/gdynia.csv", "-o", "-"],
            &b"#"[..],
        ),
    ] {
        let out = shorefix().args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            out.stdout.starts_with(magic),
            "{args:?}: {:?}",
            &out.stdout[..16.min(out.stdout.len())]
        );
        assert!(!root().join("-").exists(), "{args:?}: a file named -");
    }
}
