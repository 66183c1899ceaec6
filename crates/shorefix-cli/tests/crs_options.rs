//! `project --crs` and `locate --crs` against pyproj's points
//! (`tests/data/crs_gdynia_points.csv`, made by `tests/data/gen_crs_cli.py`),
//! streaming, and their bad input.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

const GDYNIA: &str = "examples/cameras/gdynia.toml";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

/// The points: lat, lon, h, then x, y, z in EPSG:32634 and in
/// EPSG:32634+5773.
fn points() -> Vec<[f64; 9]> {
    let path = root().join("crates/shorefix-cli/tests/data/crs_gdynia_points.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let rows: Vec<[f64; 9]> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect();
    assert_eq!(rows.len(), 15);
    rows
}

/// Runs shorefix; its JSON lines on success.
fn json(args: &[&str], stdin: &str) -> Vec<Value> {
    let out = shorefix()
        .args(args)
        .write_stdin(stdin)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} missing in {v}"))
}

/// The pixels `project` (lat, lon, h) gives for the points.
fn pixels_of_lat_lon(rows: &[[f64; 9]]) -> Vec<[f64; 2]> {
    let input: String = rows
        .iter()
        .map(|r| format!("{:?} {:?} {:?}\n", r[0], r[1], r[2]))
        .collect();
    json(&["project", GDYNIA, "--input", "-", "--json"], &input)
        .iter()
        .map(|l| {
            assert_eq!(l["status"], "ok", "{l}");
            [f(l, "u"), f(l, "v")]
        })
        .collect()
}

#[test]
fn project_in_a_crs_gives_the_pixels_of_pyprojs_latitude_and_longitude() {
    let rows = points();
    let want = pixels_of_lat_lon(&rows);
    // (columns of x, y, z in the row, the CRS options)
    let cases: [(usize, &[&str]); 3] = [
        (3, &["--crs", "EPSG:32634"]),
        (6, &["--crs", "EPSG:32634+5773"]),
        (6, &["--crs", "EPSG:32634", "--vertical", "EPSG:5773"]),
    ];
    for (at, options) in cases {
        for with_z in [true, false] {
            let input: String = rows
                .iter()
                .map(|r| {
                    if with_z {
                        format!("{:?} {:?} {:?}\n", r[at], r[at + 1], r[at + 2])
                    } else {
                        // Z left out: the water surface, which the points are on.
                        format!("{:?},{:?}\n", r[at], r[at + 1])
                    }
                })
                .collect();
            let mut args = vec!["project", GDYNIA, "--input", "-", "--json"];
            args.extend(options);
            let got = json(&args, &input);
            assert_eq!(got.len(), rows.len());
            for ((l, r), px) in got.iter().zip(&rows).zip(&want) {
                let keys: Vec<&str> = l.as_object().unwrap().keys().map(String::as_str).collect();
                assert_eq!(keys, ["x", "y", "z", "lat", "lon", "h", "status", "u", "v"]);
                assert_eq!(l["status"], "ok");
                assert!((f(l, "u") - px[0]).abs() < 1e-6 && (f(l, "v") - px[1]).abs() < 1e-6);
                assert!((f(l, "lat") - r[0]).abs() < 1e-9 && (f(l, "lon") - r[1]).abs() < 1e-9);
                assert!((f(l, "h") - r[2]).abs() < 1e-3, "{options:?}: {l}");
                // The water surface's z: pyproj's.
                assert!((f(l, "z") - r[at + 2]).abs() < 1e-3, "{options:?}: {l}");
            }
        }
    }
    // One point on the command line, and JSON input with x, y, z keys.
    let r = rows[4];
    let line = json(
        &[
            "project",
            GDYNIA,
            "--crs",
            "EPSG:32634+5773",
            &r[6].to_string(),
            &r[7].to_string(),
            &r[8].to_string(),
            "--json",
        ],
        "",
    );
    assert!((f(&line[0], "u") - want[4][0]).abs() < 1e-6);
    let input = format!(
        "{{\"x\": {:?}, \"y\": {:?}, \"z\": {:?}}}\n",
        r[6], r[7], r[8]
    );
    let line = json(
        &[
            "project",
            GDYNIA,
            "--crs",
            "EPSG:32634+5773",
            "--input",
            "-",
            "--json-input",
            "--json",
        ],
        &input,
    );
    assert!((f(&line[0], "v") - want[4][1]).abs() < 1e-6);
}

#[test]
fn locate_in_a_crs_adds_pyprojs_x_y_z() {
    let rows = points();
    let pixels = pixels_of_lat_lon(&rows);
    let input: String = pixels
        .iter()
        .map(|p| format!("{:?} {:?}\n", p[0], p[1]))
        .collect();
    for (at, options) in [
        (3, &["--crs", "EPSG:32634"][..]),
        (6, &["--crs", "EPSG:32634+5773"][..]),
        (6, &["--crs", "EPSG:32634", "--vertical", "EPSG:5773"][..]),
    ] {
        let mut args = vec!["locate", GDYNIA, "--input", "-", "--json"];
        args.extend(options);
        let got = json(&args, &input);
        assert_eq!(got.len(), rows.len());
        for (l, r) in got.iter().zip(&rows) {
            let keys: Vec<&str> = l.as_object().unwrap().keys().map(String::as_str).collect();
            assert_eq!(
                keys[..10],
                ["u", "v", "status", "lat", "lon", "h", "x", "y", "z", "range"]
            );
            // locate(project(p)) is p within micrometres; x, y, z are then
            // pyproj's within a millimetre.
            assert!((f(l, "lat") - r[0]).abs() < 1e-9 && (f(l, "lon") - r[1]).abs() < 1e-9);
            for (k, key) in ["x", "y", "z"].iter().enumerate() {
                let d = (f(l, key) - r[at + k]).abs();
                assert!(d < 1e-3, "{options:?} {key}: {d} m in {l}");
            }
        }
    }
    // The table has the x, y, z columns after h.
    let out = shorefix()
        .args(["locate", GDYNIA, "--crs", "EPSG:32634+5773"])
        .args([pixels[0][0].to_string(), pixels[0][1].to_string()])
        .output()
        .expect("runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split_whitespace().collect();
    assert_eq!(
        header[..9],
        ["u", "v", "status", "lat", "lon", "h", "x", "y", "z"]
    );
    let values: Vec<&str> = text.lines().nth(1).unwrap().split_whitespace().collect();
    assert_eq!(values[6], format!("{:.3}", rows[0][6]));
    assert_eq!(values[8], format!("{:.3}", rows[0][8]));
    // A geographic CRS: x, y are the longitude and latitude, to 9 decimals.
    let out = shorefix()
        .args(["locate", GDYNIA, "--crs", "EPSG:4326"])
        .args([pixels[0][0].to_string(), pixels[0][1].to_string()])
        .output()
        .expect("runs");
    let text = String::from_utf8(out.stdout).unwrap();
    let values: Vec<&str> = text.lines().nth(1).unwrap().split_whitespace().collect();
    assert_eq!(values[6], format!("{:.9}", rows[0][1]));
    assert_eq!(values[7], format!("{:.9}", rows[0][0]));
}

#[test]
fn streaming_many_points_gives_what_each_point_alone_gives() {
    // Enough lines for several chunks and every rayon thread, each piece
    // with its own PROJ object.
    let mut input = String::new();
    for k in 0..40_000u32 {
        let u = f64::from(k % 1920);
        let v = 560.0 + f64::from(k % 500);
        input.push_str(&format!("{u} {v}\n"));
    }
    let args = [
        "locate",
        GDYNIA,
        "--crs",
        "EPSG:32634+5773",
        "--input",
        "-",
        "--json",
    ];
    let all = json(&args, &input);
    assert_eq!(all.len(), 40_000);
    for k in [0usize, 1, 9_999, 20_001, 39_999] {
        let (u, v) = (all[k]["u"].to_string(), all[k]["v"].to_string());
        let one = json(
            &[
                "locate",
                GDYNIA,
                "--crs",
                "EPSG:32634+5773",
                &u,
                &v,
                "--json",
            ],
            "",
        );
        assert_eq!(one[0], all[k], "line {}", k + 1);
    }
}

/// Runs shorefix with `-o` into a fresh folder: exit 1, one line on stderr
/// that starts with `start`, and no file written.
fn fails(args: &[&str], stdin: &str, start: &str) {
    let dir = tempfile::tempdir().expect("tempdir");
    let out_file = dir.path().join("out.txt");
    let out = shorefix()
        .args(args)
        .arg("-o")
        .arg(&out_file)
        .write_stdin(stdin)
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(&format!("shorefix: {start}")),
        "{args:?}: {err}"
    );
    assert!(!out_file.exists(), "{args:?} wrote {out_file:?}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn bad_crs_input_is_one_line_exit_1_and_nothing_written() {
    let p = ["project", GDYNIA, "--input", "-"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        p.iter().copied().chain(extra.iter().copied()).collect()
    };
    fails(
        &with(&["--crs", "EPSG:999999"]),
        "1 2\n",
        "--crs: CRS \"EPSG:999999\": PROJ cannot make a CRS of it",
    );
    fails(
        &with(&["--crs", "+proj=urm5 +n=0.5 +alpha=2 +q=4 +type=crs"]),
        "1 2\n",
        "--crs: CRS \"+proj=urm5 +n=0.5 +alpha=2 +q=4 +type=crs\": its projection has no inverse in PROJ",
    );
    fails(
        &with(&["--crs", "EPSG:32634"]),
        "343009.7 6046134.6\n1e9 1e9\n",
        "stdin: line 2: x, y: CRS \"EPSG:32634\": (1000000000, 1000000000) is outside the projection's domain",
    );
    fails(
        &["project", GDYNIA, "--crs", "EPSG:32634", "1e9", "1e9"],
        "",
        "point 1: x, y: CRS \"EPSG:32634\": (1000000000, 1000000000) is outside the projection's domain",
    );
    fails(
        &with(&["--crs", "EPSG:32119"]),
        "1 2\n",
        "--crs: CRS \"EPSG:32119\" is on the ellipsoid GRS 1980",
    );
    fails(
        &with(&["--crs", "EPSG:32634", "--vertical", "EPSG:32633"]),
        "1 2\n",
        "--vertical: CRS \"EPSG:32634\": vertical CRS \"EPSG:32633\" is a projected CRS",
    );
    fails(
        &with(&["--vertical", "EPSG:5773"]),
        "1 2\n",
        "the following required arguments were not provided: --crs",
    );
    fails(
        &with(&["--crs", "EPSG:32634", "--json-input"]),
        "{\"lat\": 54.5, \"lon\": 18.5}\n",
        "stdin: line 1: unknown key `lat`, expected `x`, `y`, `z`",
    );
    fails(
        &["locate", GDYNIA, "--crs", "EPSG:999999", "960", "700"],
        "",
        "--crs: CRS \"EPSG:999999\"",
    );
}

#[test]
fn navd88_heights_without_the_geoid18_grid_are_an_error_naming_it() {
    // A camera in North Carolina on NAD83's ellipsoid; Debian's proj-data
    // has no NAVD88 geoid grid.
    let dir = tempfile::tempdir().expect("tempdir");
    let camera = dir.path().join("nc.toml");
    std::fs::write(
        &camera,
        "[ellipsoid]\nname = \"GRS80\"\n[camera]\nwidth = 1920\nheight = 1080\nfx = 2200.0\n\
         fy = 2200.0\ncx = 959.5\ncy = 539.5\n[pose]\ncamera = { lat = 35.2, lon = -75.6, h = 30.0 }\n\
         yaw = 70.0\npitch = -6.0\n[surface]\nheight = -36.0\n",
    )
    .unwrap();
    let camera = camera.to_str().unwrap();
    let args = [
        "project",
        camera,
        "--crs",
        "EPSG:32119+5703",
        "919124",
        "166149",
    ];
    let out = shorefix().args(args).output().expect("runs");
    if out.status.success() {
        // A NAVD88 grid is installed here: the geoid (about −36 m) applied.
        let z: Value = serde_json::from_slice(
            &shorefix()
                .args(args)
                .arg("--json")
                .output()
                .expect("runs")
                .stdout,
        )
        .unwrap();
        assert!((f(&z, "z") - f(&z, "h")).abs() > 20.0, "{z}");
        return;
    }
    fails(
        &args,
        "",
        "--crs: CRS \"EPSG:32119+5703\": heights in NAVD88 height need one of the geoid grids",
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("us_noaa_g2018u0.tif"), "{err}");
    assert!(err.contains("it looked in "), "{err}");
}
