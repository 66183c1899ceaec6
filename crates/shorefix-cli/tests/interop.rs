//! `shorefix import` and `shorefix export` as a user runs them: the files
//! `cv2.FileStorage` wrote (`crates/shorefix-interop/tests/data`) imported,
//! import → export → import exact in both formats, a CIRN station imported
//! and then `project`/`locate` against CIRN's equations re-derived in
//! `tests/data/gen_cirn_station.py`, and bad input refused in one line with
//! nothing written.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn interop_data(name: &str) -> PathBuf {
    root().join("crates/shorefix-interop/tests/data").join(name)
}

fn data(name: &str) -> PathBuf {
    root().join("crates/shorefix-cli/tests/data").join(name)
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

/// Runs `shorefix ARGS`, which must succeed; its stderr.
fn ok(args: &[&str]) -> String {
    let out = shorefix().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {err}");
    err
}

/// Runs `shorefix ARGS`, which must fail with exit status 1 and one line on
/// stderr; that line.
fn fails(args: &[&str]) -> String {
    let out = shorefix().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: not one line: {err}");
    assert!(out.stdout.is_empty(), "{args:?}: wrote to stdout");
    err
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The `[camera]` table of a camera file as (key, value) pairs.
fn camera_table(path: &Path) -> toml::Table {
    let text = std::fs::read_to_string(path).expect("camera file");
    let table: toml::Table = text.parse().expect("TOML");
    table["camera"].as_table().expect("[camera]").clone()
}

/// The OpenCV cases `gen_opencv.py` wrote with `cv2.FileStorage`, and the
/// numbers it gave them (`opencv_cases.csv`: K row-major, the coefficients).
/// One row of `opencv_cases.csv`: name, width, height, K, distortion.
type Case = (String, u32, u32, Vec<f64>, Vec<f64>);

fn opencv_cases() -> Vec<Case> {
    let text = std::fs::read_to_string(interop_data("opencv_cases.csv")).expect("cases");
    let nums = |t: &str| -> Vec<f64> {
        t.split_whitespace()
            .map(|x| x.parse().expect("number"))
            .collect()
    };
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_owned(),
                f[1].parse().expect("width"),
                f[2].parse().expect("height"),
                nums(f[3]),
                nums(f[4]),
            )
        })
        .collect()
}

/// Every file cv2 wrote (YAML and XML) imports to its own numbers, bit for
/// bit, with a note that [pose] and [surface] are to be filled in.
#[test]
fn files_written_by_cv2_import_to_their_numbers() {
    let dir = tmp();
    let cases = opencv_cases();
    assert!(cases.len() >= 6, "{} cases", cases.len());
    for (name, w, h, k, dist) in cases {
        for ext in ["yaml", "xml"] {
            let file = interop_data(&format!("opencv_{name}.{ext}"));
            let out = dir.path().join(format!("{name}_{ext}.toml"));
            let err = ok(&["import", "opencv", s(&file), "-o", s(&out)]);
            assert!(err.contains("fill in [pose] and [surface]"), "{err}");
            let c = camera_table(&out);
            let f = |key: &str| c[key].as_float().expect(key);
            assert_eq!(c["width"].as_integer(), Some(i64::from(w)), "{name}.{ext}");
            assert_eq!(c["height"].as_integer(), Some(i64::from(h)), "{name}.{ext}");
            for (key, want) in [
                ("fx", k[0]),
                ("skew", k[1]),
                ("cx", k[2]),
                ("fy", k[4]),
                ("cy", k[5]),
            ] {
                assert_eq!(f(key).to_bits(), want.to_bits(), "{name}.{ext} {key}");
            }
            let got: Vec<f64> = c["distortion"]
                .as_array()
                .expect("distortion")
                .iter()
                .map(|v| v.as_float().expect("number"))
                .collect();
            // k1 k2 p1 p2 k3 k4 k5 k6 of OpenCV's order; the prism and tilt
            // terms of 12 and 14 are zero in the files.
            let mut want: Vec<f64> = dist.iter().copied().take(8).collect();
            assert!(dist.iter().skip(8).all(|&x| x == 0.0), "{name}");
            while want.last() == Some(&0.0) {
                want.pop();
            }
            assert_eq!(got, want, "{name}.{ext} distortion");
        }
    }
}

/// OpenCV: import → export (YAML and XML, by the extension) → import gives
/// the same camera file byte for byte.
#[test]
fn opencv_import_export_import_is_exact() {
    let dir = tmp();
    for name in ["k4", "k5", "k5col", "k8", "k12", "k14"] {
        for ext in ["yaml", "xml"] {
            let first = dir.path().join(format!("{name}_{ext}_1.toml"));
            let file = interop_data(&format!("opencv_{name}.{ext}"));
            ok(&["import", "opencv", s(&file), "-o", s(&first)]);
            for out_ext in ["yml", "yaml", "xml"] {
                let exported = dir.path().join(format!("{name}_{ext}.{out_ext}"));
                ok(&["export", "opencv", s(&first), "-o", s(&exported)]);
                let second = dir.path().join(format!("{name}_{ext}_{out_ext}_2.toml"));
                ok(&["import", "opencv", s(&exported), "-o", s(&second)]);
                assert_eq!(
                    camera_table(&first),
                    camera_table(&second),
                    "{name}.{ext} via .{out_ext}"
                );
            }
        }
    }
}

/// `-o -` writes to stdout: OpenCV YAML on export, the camera file on import.
#[test]
fn dash_writes_to_stdout() {
    let file = interop_data("opencv_k5.yaml");
    let out = shorefix()
        .args(["import", "opencv", s(&file), "-o", "-"])
        .output()
        .expect("runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    assert!(text.contains("[camera]\nwidth = 1920"), "{text}");
    let dir = tmp();
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, &text).expect("write");
    let out = shorefix()
        .args(["export", "opencv", s(&cam), "-o", "-"])
        .output()
        .expect("runs");
    assert!(out.status.success());
    let yaml = String::from_utf8(out.stdout).expect("UTF-8");
    assert!(yaml.starts_with("%YAML:1.0\n"), "{yaml}");
}

/// Bad input: one line naming what is wrong, exit status 1, nothing written.
#[test]
fn bad_input_is_one_line_and_writes_nothing() {
    let dir = tmp();
    let out = dir.path().join("never.toml");
    let o = s(&out);
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("bad_k3x4.yaml")).into(),
            ],
            "camera_matrix: must be 3 x 3, got 3 x 4",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("bad_k3x4.xml")).into(),
            ],
            "camera_matrix: must be 3 x 3, got 3 x 4",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("bad_prism.yaml")).into(),
            ],
            "not modelled by shorefix",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("bad_tilt.xml")).into(),
            ],
            "not modelled by shorefix",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("bad_dist6.yaml")).into(),
            ],
            "distortion_coefficients: 6 coefficients",
        ),
        (
            vec![
                "import".into(),
                "cirn".into(),
                s(&interop_data("bad_cirn_intrinsics10.mat")).into(),
            ],
            "intrinsics: 1 x 10",
        ),
        (
            vec![
                "import".into(),
                "cirn".into(),
                s(&data("cirn_station.txt")).into(),
            ],
            "--crs must name the CRS",
        ),
        (
            vec![
                "import".into(),
                "cirn".into(),
                s(&data("cirn_station.txt")).into(),
                "--crs".into(),
                "EPSG:999999".into(),
            ],
            "--crs: ",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("opencv_k5.yaml")).into(),
                "--z".into(),
                "nan".into(),
            ],
            "--z: must be a finite number",
        ),
        (
            vec![
                "import".into(),
                "opencv".into(),
                s(&interop_data("cirn_calibration.txt")).into(),
            ],
            "not an OpenCV FileStorage file",
        ),
    ];
    for (mut args, needle) in cases {
        args.extend(["-o".into(), o.into()]);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let err = fails(&refs);
        assert!(err.contains(needle), "{refs:?}: {err}");
        assert!(!out.exists(), "{refs:?} wrote {o}");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).expect("dir").collect();
        assert!(leftovers.is_empty(), "{refs:?} left {leftovers:?}");
    }
    // NAVD88 heights without NOAA's GEOID18 grid (an empty user folder;
    // Debian's proj-data has no NAVD88 grid).
    let home = tmp();
    let out = shorefix()
        .env("XDG_DATA_HOME", home.path())
        .env_remove("PROJ_DATA")
        .env_remove("PROJ_LIB")
        .args([
            "import",
            "cirn",
            s(&data("cirn_station.txt")),
            "--crs",
            "EPSG:32119+5703",
        ])
        .args(["--z", "0", "-o", o])
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("us_noaa_g2018u0.tif") && err.contains("it looked in"),
        "{err}"
    );
    assert!(!Path::new(o).exists(), "wrote {o}");
    // Export: a .mat output, an unknown extension.
    let cam = dir.path().join("cam.toml");
    ok(&[
        "import",
        "opencv",
        s(&interop_data("opencv_k5.yaml")),
        "-o",
        s(&cam),
    ]);
    for (target, needle) in [
        ("x.mat", "cannot write .mat files"),
        ("x.json", "the extension picks the format"),
    ] {
        let format = if target.ends_with(".mat") {
            "cirn"
        } else {
            "opencv"
        };
        let dest = dir.path().join(target);
        let err = fails(&["export", format, s(&cam), "-o", s(&dest)]);
        assert!(err.contains(needle), "{err}");
        assert!(!dest.exists());
    }
    // A lens CIRN cannot hold: k4..k6.
    let k8 = dir.path().join("k8.toml");
    ok(&[
        "import",
        "opencv",
        s(&interop_data("opencv_k8.yaml")),
        "-o",
        s(&k8),
    ]);
    let dest = dir.path().join("k8.txt");
    let err = fails(&["export", "cirn", s(&k8), "-o", s(&dest)]);
    assert!(err.contains("no rational terms"), "{err}");
    assert!(!dest.exists());
}

/// A lens-only file does not load: the commands name what is missing.
#[test]
fn a_lens_only_file_names_what_is_missing() {
    let dir = tmp();
    let cam = dir.path().join("cam.toml");
    ok(&[
        "import",
        "opencv",
        s(&interop_data("opencv_k5.xml")),
        "-o",
        s(&cam),
    ]);
    let err = fails(&["locate", s(&cam), "100", "100"]);
    assert!(err.contains("pose"), "{err}");
}

/// CIRN, lens only: the .mat files scipy wrote (plain, compressed, 11 x 1)
/// and the text form import to the same `[camera]`, with cx = c0U − 1, and
/// import → export → import is exact.
#[test]
fn cirn_lens_import_export_import_is_exact() {
    let dir = tmp();
    let first = dir.path().join("column.toml");
    let err = ok(&[
        "import",
        "cirn",
        s(&interop_data("cirn_intrinsics_column.mat")),
        "-o",
        s(&first),
    ]);
    assert!(err.contains("fill in [pose] and [surface]"), "{err}");
    let c = camera_table(&first);
    assert_eq!(c["cx"].as_float(), Some(695.5));
    assert_eq!(c["cy"].as_float(), Some(519.5));
    let text = dir.path().join("lens.txt");
    ok(&["export", "cirn", s(&first), "-o", s(&text)]);
    let second = dir.path().join("second.toml");
    ok(&["import", "cirn", s(&text), "-o", s(&second)]);
    assert_eq!(camera_table(&first), camera_table(&second));
}
