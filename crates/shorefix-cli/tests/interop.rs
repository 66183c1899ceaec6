//! `shorefix import` and `shorefix export` as a user runs them: the files
//! `cv2.FileStorage` wrote (`crates/shorefix-interop/tests/data`) imported,
//! import → export → import exact in both formats, a CIRN station imported
//! and then `project`/`locate` against CIRN's equations re-derived in
//! `tests/data/gen_cirn_station.py`, and bad input refused in one line with
//! nothing written.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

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
    // Export: an unknown extension.
    let cam = dir.path().join("cam.toml");
    ok(&[
        "import",
        "opencv",
        s(&interop_data("opencv_k5.yaml")),
        "-o",
        s(&cam),
    ]);
    let dest = dir.path().join("x.json");
    let err = fails(&["export", "opencv", s(&cam), "-o", s(&dest)]);
    assert!(err.contains("the extension picks the format"), "{err}");
    assert!(!dest.exists());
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

/// The points of `cirn_station_points.csv`: (lat, lon, h, u, v, flat U, flat V).
fn station_points() -> Vec<[f64; 7]> {
    let text = std::fs::read_to_string(data("cirn_station_points.csv")).expect("points");
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5], v[6]]
        })
        .collect()
}

fn json_lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8_lossy(out)
        .lines()
        .map(|l| serde_json::from_str(l).expect("JSON line"))
        .collect()
}

/// Imports the CIRN station with its CRS and water height.
fn import_station(dir: &Path) -> PathBuf {
    let cam = dir.join("station.toml");
    ok(&[
        "import",
        "cirn",
        s(&data("cirn_station.txt")),
        "--crs",
        "EPSG:32119",
        "--z",
        "-36.9",
        "-o",
        s(&cam),
    ]);
    cam
}

/// A CIRN station imported with `--crs EPSG:32119 --z` (heights
/// ellipsoidal): `project` of the water points gives CIRN's pixels within
/// 1e-6 px, and `locate` of those pixels gives the points back within
/// 1e-9 degrees. CIRN's pixels are computed by its own equations in the
/// camera's grid-aligned local frame (`gen_cirn_station.py`); taken flat on
/// the CRS's coordinates, as CIRN itself does, they are within 0.1 px.
#[test]
fn an_imported_cirn_station_projects_and_locates_as_cirn() {
    let dir = tmp();
    let cam = import_station(dir.path());
    let pts = station_points();
    assert!(pts.len() >= 40, "{} points", pts.len());
    let input = dir.path().join("latlon.txt");
    let lines: Vec<String> = pts
        .iter()
        .map(|p| format!("{:?} {:?} {:?}", p[0], p[1], p[2]))
        .collect();
    std::fs::write(&input, lines.join("\n") + "\n").expect("write");
    let out = shorefix()
        .args(["project", s(&cam), "--input", s(&input), "--json"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let px = json_lines(&out.stdout);
    assert_eq!(px.len(), pts.len());
    let (mut worst, mut worst_flat) = (0.0_f64, 0.0_f64);
    for (p, r) in pts.iter().zip(&px) {
        assert_eq!(r["status"], "ok", "{r}");
        let (u, v) = (r["u"].as_f64().expect("u"), r["v"].as_f64().expect("v"));
        worst = worst.max((u - p[3]).hypot(v - p[4]));
        worst_flat = worst_flat.max((u + 1.0 - p[5]).hypot(v + 1.0 - p[6]));
    }
    assert!(worst <= 1e-6, "project vs CIRN: {worst:e} px");
    assert!(
        worst_flat <= 0.1,
        "project vs CIRN on flat CRS coordinates: {worst_flat} px"
    );
    let input = dir.path().join("uv.txt");
    let lines: Vec<String> = pts
        .iter()
        .map(|p| format!("{:?} {:?}", p[3], p[4]))
        .collect();
    std::fs::write(&input, lines.join("\n") + "\n").expect("write");
    let out = shorefix()
        .args(["locate", s(&cam), "--input", s(&input), "--json"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fixes = json_lines(&out.stdout);
    assert_eq!(fixes.len(), pts.len());
    let mut worst_deg = 0.0_f64;
    for (p, r) in pts.iter().zip(&fixes) {
        assert_eq!(r["status"], "ok", "{r}");
        let (lat, lon) = (
            r["lat"].as_f64().expect("lat"),
            r["lon"].as_f64().expect("lon"),
        );
        worst_deg = worst_deg.max((lat - p[0]).abs()).max((lon - p[1]).abs());
    }
    assert!(worst_deg <= 1e-9, "locate vs CIRN: {worst_deg:e} degrees");
}

/// CIRN with extrinsics: import → export → import gives the same camera
/// file (every key and number), export → import → export the same text
/// byte for byte; the radians come back within 1 ulp.
#[test]
fn cirn_station_import_export_import_is_exact() {
    let dir = tmp();
    let first = import_station(dir.path());
    let text1 = dir.path().join("one.txt");
    ok(&["export", "cirn", s(&first), "-o", s(&text1)]);
    let second = dir.path().join("second.toml");
    ok(&[
        "import",
        "cirn",
        s(&text1),
        "--crs",
        "EPSG:32119",
        "--z",
        "-36.9",
        "-o",
        s(&second),
    ]);
    let t = |p: &Path| -> toml::Table {
        std::fs::read_to_string(p)
            .expect("read")
            .parse()
            .expect("TOML")
    };
    assert_eq!(t(&first), t(&second));
    let text2 = dir.path().join("two.txt");
    ok(&["export", "cirn", s(&second), "-o", s(&text2)]);
    let read = |p: &Path| std::fs::read_to_string(p).expect("read");
    assert_eq!(read(&text1), read(&text2));
    // The same through a .mat file (MATLAB level 5, read back by SciPy in
    // shorefix-interop's tests): the same camera file again.
    let mat = dir.path().join("one.mat");
    ok(&["export", "cirn", s(&second), "-o", s(&mat)]);
    assert!(std::fs::read(&mat)
        .expect("mat")
        .starts_with(b"MATLAB 5.0 MAT-file"));
    let third = dir.path().join("third.toml");
    ok(&[
        "import",
        "cirn",
        s(&mat),
        "--crs",
        "EPSG:32119",
        "--z",
        "-36.9",
        "-o",
        s(&third),
    ]);
    assert_eq!(t(&first), t(&third));
    let station = read(&data("cirn_station.txt"));
    let numbers = |text: &str| -> Vec<f64> {
        let line = text
            .lines()
            .filter(|l| !l.starts_with('#'))
            .nth(1)
            .expect("extrinsics");
        line.split([',', ' '])
            .filter(|x| !x.is_empty())
            .map(|x| x.parse().expect("number"))
            .collect()
    };
    let (a, b) = (numbers(&station), numbers(&read(&text1)));
    assert_eq!(a[..3], b[..3], "x y z");
    for i in 3..6 {
        assert!(
            (a[i] - b[i]).abs() <= f64::EPSILON * a[i].abs(),
            "angle {i}: {} vs {}",
            a[i],
            b[i]
        );
    }
}

/// Without --z the file has no [surface]: a note says so, and the file
/// then gives a clear error naming surface.height.
#[test]
fn without_z_the_surface_is_to_be_filled_in() {
    let dir = tmp();
    let cam = dir.path().join("nosurface.toml");
    let err = ok(&[
        "import",
        "cirn",
        s(&data("cirn_station.txt")),
        "--crs",
        "EPSG:32119",
        "-o",
        s(&cam),
    ]);
    assert!(
        err.contains("has no [surface]: fill in surface.height"),
        "{err}"
    );
    let text = std::fs::read_to_string(&cam).expect("read");
    assert!(!text.contains("[surface]"), "{text}");
    let err = fails(&["locate", s(&cam), "600", "700"]);
    assert!(err.contains("surface.height: missing"), "{err}");
}

/// Projects `lat lon h` lines through `cam`; the (u, v) of each.
fn project_all(cam: &Path, dir: &Path, pts: &[[f64; 3]]) -> Vec<(f64, f64)> {
    let input = dir.join("project.txt");
    let lines: Vec<String> = pts
        .iter()
        .map(|p| format!("{:?} {:?} {:?}", p[0], p[1], p[2]))
        .collect();
    std::fs::write(&input, lines.join("\n") + "\n").expect("write");
    let out = shorefix()
        .args(["project", s(cam), "--input", s(&input), "--json"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    json_lines(&out.stdout)
        .iter()
        .map(|r| {
            assert_eq!(r["status"], "ok", "{r}");
            (r["u"].as_f64().expect("u"), r["v"].as_f64().expect("v"))
        })
        .collect()
}

/// An OpenCV file with rvec/tvec (written by cv2.FileStorage) imported with
/// `--crs EPSG:32119 --z`: `project` of water points gives
/// `cv2.projectPoints`' pixels within 1e-6 px (`gen_opencv_station.py`);
/// exported back to OpenCV and imported again, within 1e-6 px too.
#[test]
fn an_imported_opencv_pose_projects_as_cv2() {
    let dir = tmp();
    let cam = dir.path().join("ocv.toml");
    let args = ["--crs", "EPSG:32119", "--z", "-36.9", "-o"];
    let file = data("opencv_station.yaml");
    let mut a = vec!["import", "opencv", s(&file)];
    a.extend(args);
    a.push(s(&cam));
    ok(&a);
    let text = std::fs::read_to_string(data("opencv_station_points.csv")).expect("points");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().expect("number")).collect())
        .collect();
    assert!(rows.len() >= 30, "{} points", rows.len());
    let pts: Vec<[f64; 3]> = rows.iter().map(|r| [r[0], r[1], r[2]]).collect();
    let check = |cam: &Path, what: &str| {
        let px = project_all(cam, dir.path(), &pts);
        let worst = px
            .iter()
            .zip(&rows)
            .map(|((u, v), r)| (u - r[3]).hypot(v - r[4]))
            .fold(0.0, f64::max);
        assert!(worst <= 1e-6, "{what}: {worst:e} px");
    };
    check(&cam, "imported");
    for ext in ["yml", "xml"] {
        let exported = dir.path().join(format!("back.{ext}"));
        ok(&["export", "opencv", s(&cam), "-o", s(&exported)]);
        let again = dir.path().join(format!("again_{ext}.toml"));
        let mut a = vec!["import", "opencv", s(&exported)];
        a.extend(args);
        a.push(s(&again));
        ok(&a);
        check(&again, ext);
    }
}

/// A camera file in latitude, longitude and yaw/pitch/roll (west of its UTM
/// zone's central meridian, so γ ≠ 0) exported as CIRN extrinsics in
/// EPSG:32630 and imported again locates the same points within 1e-9°.
#[test]
fn a_geodetic_pose_exports_to_cirn_and_back() {
    let dir = tmp();
    let cam = dir.path().join("cliff.toml");
    std::fs::write(
        &cam,
        "[camera]\nwidth = 3840\nheight = 2160\nfx = 2100.0\nfy = 2098.5\ncx = 1921.3\ncy = 1078.2\n\
         distortion = [-0.28, 0.09, 0.0006, -0.0004, -0.012]\n\n[pose]\n\
         camera = { lat = 50.7361, lon = -1.9792, h = 248.0 }\nyaw = 215.0\npitch = -4.5\nroll = 0.3\n\n\
         [surface]\nheight = 48.2\n",
    )
    .expect("write");
    let txt = dir.path().join("cliff.txt");
    ok(&[
        "export",
        "cirn",
        s(&cam),
        "--crs",
        "EPSG:32630",
        "-o",
        s(&txt),
    ]);
    let back = dir.path().join("back.toml");
    ok(&[
        "import",
        "cirn",
        s(&txt),
        "--crs",
        "EPSG:32630",
        "--z",
        "48.2",
        "-o",
        s(&back),
    ]);
    let locate = |c: &Path| -> Vec<Value> {
        let out = shorefix()
            .args([
                "locate",
                s(c),
                "100",
                "2000",
                "1920",
                "1500",
                "3700",
                "1900",
                "--json",
            ])
            .output()
            .expect("runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        json_lines(&out.stdout)
    };
    for (a, b) in locate(&cam).iter().zip(&locate(&back)) {
        assert_eq!(a["status"], "ok", "{a}");
        for key in ["lat", "lon"] {
            let d = (a[key].as_f64().expect(key) - b[key].as_f64().expect(key)).abs();
            assert!(d <= 1e-9, "{key}: {a} vs {b}");
        }
    }
}

/// CIRN extrinsics shorefix cannot take — a tilt past zenith, a camera
/// outside the projection's domain — are refused when imported, with or
/// without --z, naming the file and nothing written.
#[test]
fn bad_extrinsics_are_refused_at_import() {
    let inputs = tmp();
    let dir = tmp();
    let lens = "1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 0.0003 -0.0005\n";
    for (extrinsics, needle) in [
        (
            "342318.83, 6045557.99, 43.92, 1.0, 3.5, 0.0",
            "extrinsics: tilt: must be in [0, 180] degrees",
        ),
        (
            "1e9, 1e9, 43.92, 1.0, 1.4, 0.0",
            "outside the projection's domain",
        ),
    ] {
        let file = inputs.path().join("bad.txt");
        std::fs::write(&file, format!("{lens}{extrinsics}\n")).expect("write");
        let out = dir.path().join("never.toml");
        for z in [None, Some("0")] {
            let mut args = vec![
                "import",
                "cirn",
                s(&file),
                "--crs",
                "EPSG:32634",
                "-o",
                s(&out),
            ];
            if let Some(z) = z {
                args.extend(["--z", z]);
            }
            let err = fails(&args);
            assert!(err.contains(needle) && err.contains("bad.txt"), "{err}");
            assert!(std::fs::read_dir(dir.path()).expect("dir").next().is_none());
        }
    }
}

/// An output that is the input is refused, and the input stays as it was.
#[test]
fn the_output_may_not_be_the_input() {
    let dir = tmp();
    let file = dir.path().join("station.txt");
    std::fs::copy(data("cirn_station.txt"), &file).expect("copy");
    let before = std::fs::read(&file).expect("read");
    let err = fails(&[
        "import",
        "cirn",
        s(&file),
        "--crs",
        "EPSG:32119",
        "-o",
        s(&file),
    ]);
    assert!(err.contains("is the same file as the calibration"), "{err}");
    let cam = dir.path().join("cam.toml");
    ok(&[
        "import",
        "cirn",
        s(&file),
        "--crs",
        "EPSG:32119",
        "--z",
        "-36.9",
        "-o",
        s(&cam),
    ]);
    let err = fails(&["export", "cirn", s(&cam), "-o", s(&cam)]);
    assert!(err.contains("is the same file as the camera file"), "{err}");
    assert_eq!(std::fs::read(&file).expect("read"), before);
}
