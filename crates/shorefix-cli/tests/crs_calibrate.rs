//! `shorefix calibrate --crs`: a calibration from control points given in
//! EPSG:32119+5773 (NAD83 / North Carolina, EGM96 heights) equals the
//! calibration from the same points converted to latitude, longitude and
//! ellipsoidal height by pyproj (`tests/data/crs_nc_egm96_points.csv`, made
//! by `tests/data/gen_crs_cli.py`), and is written back in the conventions
//! of its camera file (`crs`, x, y, z, `[datum]`, a surface level).

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

const LENS: &str = "[ellipsoid]\nname = \"GRS80\"\n[camera]\nwidth = 1920\nheight = 1080\n\
                    fx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n";

fn camera(yaw: f64, pitch: f64, roll: f64, h: f64) -> String {
    format!(
        "{LENS}[pose]\ncamera = {{ lat = 35.2, lon = -75.6, h = {h:?} }}\nyaw = {yaw:?}\n\
         pitch = {pitch:?}\nroll = {roll:?}\n[surface]\nheight = -36.0\n"
    )
}

/// x, y, z, lat, lon, h of each control point.
fn points() -> Vec<[f64; 6]> {
    rows("crs_nc_egm96_points.csv")
}

fn rows(file: &str) -> Vec<[f64; 6]> {
    let path = root().join("crates/shorefix-cli/tests/data").join(file);
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path:?}: {e}"))
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect()
}

fn run_json(args: &[&str], stdin: &str) -> Vec<Value> {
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
        .map(|l| serde_json::from_str(l).expect("JSON"))
        .collect()
}

#[test]
fn a_calibration_from_points_in_a_crs_equals_the_one_from_pyprojs_latitudes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = |name: &str| dir.path().join(name).display().to_string();
    let pts = points();
    assert_eq!(pts.len(), 8);
    // The pixels the points have in a camera of known pose, moved by a few
    // tenths of a pixel so that the fit is not exact.
    std::fs::write(path("true.toml"), camera(70.0, -6.0, 0.5, 30.0)).unwrap();
    let input: String = pts
        .iter()
        .map(|p| format!("{:?} {:?} {:?}\n", p[3], p[4], p[5]))
        .collect();
    let pixels: Vec<(f64, f64)> = run_json(
        &["project", &path("true.toml"), "--input", "-", "--json"],
        &input,
    )
    .iter()
    .enumerate()
    .map(|(i, l)| {
        assert_eq!(l["status"], "ok", "{l}");
        let k = i as f64;
        (
            l["u"].as_f64().unwrap() + 0.3 * (k * 1.7).sin(),
            l["v"].as_f64().unwrap() + 0.2 * (k * 2.3).cos(),
        )
    })
    .collect();
    let mut in_crs = String::from("u,v,x,y,z\n");
    let mut geodetic = String::from("u,v,lat,lon,h\n");
    for ((u, v), p) in pixels.iter().zip(&pts) {
        in_crs.push_str(&format!("{u:?},{v:?},{:?},{:?},{:?}\n", p[0], p[1], p[2]));
        geodetic.push_str(&format!("{u:?},{v:?},{:?},{:?},{:?}\n", p[3], p[4], p[5]));
    }
    std::fs::write(path("crs.csv"), in_crs).unwrap();
    std::fs::write(path("geodetic.csv"), geodetic).unwrap();
    std::fs::write(path("start.toml"), camera(68.5, -5.0, 0.0, 28.0)).unwrap();
    // The same start in the CRS, with the sea as a level above the geoid
    // (N from the camera's z: h = z + N).
    let [cam] = rows("crs_nc_egm96_camera.csv")[..] else {
        panic!("one camera row")
    };
    let n = cam[5] - cam[2];
    let in_crs_form = format!(
        "crs = \"EPSG:32119+5773\"\n{LENS}[datum]\ngeoid_undulation = {n:?}\n[pose]\n\
         camera = {{ x = {:?}, y = {:?}, z = {:?} }}\nyaw = 68.5\npitch = -5.0\nroll = 0.0\n\
         [surface]\nlevel = {:?}\n",
        cam[0],
        cam[1],
        cam[2],
        -36.0 - n
    );
    std::fs::write(path("start-crs.toml"), in_crs_form).unwrap();
    let calibrate = |start: &str, points: &str, out: &str, crs: &[&str]| {
        let mut args = vec![
            "calibrate".to_owned(),
            path(start),
            path(points),
            "--free".to_owned(),
            "position".to_owned(),
            "-o".to_owned(),
            path(out),
            "--json".to_owned(),
        ];
        args.extend(crs.iter().map(|s| (*s).to_owned()));
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let summary = run_json(&refs, "").pop().expect("the summary line");
        let text = std::fs::read_to_string(path(out)).unwrap();
        let config = shorefix_config::parse(&text).expect("the written file loads");
        (summary, config, text)
    };
    let (a, ca, text) = calibrate(
        "start-crs.toml",
        "crs.csv",
        "a.toml",
        &["--crs", "EPSG:32119+5773"],
    );
    let (b, cb, _) = calibrate("start.toml", "geodetic.csv", "b.toml", &[]);
    // Written as it was given.
    for part in [
        "\ncrs = \"EPSG:32119+5773\"\n",
        "\n[datum]\ngeoid_undulation = ",
        "\ncamera = { x = ",
        "\nlevel = ",
        "\ndatum = \"geoid\"\n",
    ] {
        assert!(text.contains(part), "{part:?} not in {text}");
    }
    let surface = &text[text.find("[surface]").unwrap()..];
    assert!(!surface.contains("height = "), "{surface}");
    let (sa, sb) = (ca.surface.height_m.unwrap(), cb.surface.height_m.unwrap());
    assert!((sa - sb).abs() < 1e-9, "{sa} {sb}");
    // The fit moved: it is a calibration, not the start pose.
    assert!((a["yaw"].as_f64().unwrap() - 68.5).abs() > 1.0, "{a}");
    for key in ["yaw", "pitch", "roll"] {
        let d = (a[key].as_f64().unwrap() - b[key].as_f64().unwrap()).abs();
        assert!(d <= 1e-6, "{key}: {d} degrees");
    }
    let (pa, pb) = (ca.pose.camera, cb.pose.camera);
    let r = 6_371_000.0_f64;
    let dn = (pa.lat_deg - pb.lat_deg).to_radians() * r;
    let de = (pa.lon_deg - pb.lon_deg).to_radians() * r * pa.lat_deg.to_radians().cos();
    assert!(dn.hypot(de) <= 1e-3, "{} m", dn.hypot(de));
    assert!((pa.h_m - pb.h_m).abs() <= 1e-3, "{} m", pa.h_m - pb.h_m);
    let d = (a["rms_px"].as_f64().unwrap() - b["rms_px"].as_f64().unwrap()).abs();
    assert!(d <= 1e-9, "rms: {a} {b}");
}

#[test]
fn bad_points_in_a_crs_are_one_line_naming_the_row() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, camera(70.0, -6.0, 0.5, 30.0)).unwrap();
    let cases = [
        (
            "u,v,lat,lon,h\n1,2,35.2,-75.6,0\n",
            "row 1: the header must be u,v,x,y,z or u,v,x,y,z,sigma_px (x, y, z in the CRS of --crs)",
        ),
        (
            "1,2,919392.276,166374.243,4.127\n3,4,1e9,1e9,0\n",
            "row 2: x, y, z: CRS \"EPSG:32119+5773\": (1000000000, 1000000000) is outside the projection's domain",
        ),
        (
            "1,2,919392.276,x,4.127\n",
            "row 1, column 4 (y): not a finite number: \"x\"",
        ),
    ];
    for (csv, want) in cases {
        let pts = dir.path().join("pts.csv");
        std::fs::write(&pts, csv).unwrap();
        let out_file = dir.path().join("out.toml");
        let out = shorefix()
            .arg("calibrate")
            .args([&cam, &pts])
            .args(["--crs", "EPSG:32119+5773", "-o"])
            .arg(&out_file)
            .output()
            .expect("runs");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        let start = format!("shorefix: {}: {want}", pts.display());
        assert!(err.starts_with(&start), "{err}\nwanted {start}");
        assert!(!out_file.exists());
    }
    // x, y, z columns without --crs.
    let pts = dir.path().join("pts.csv");
    std::fs::write(&pts, "u,v,x,y,z\n1,2,3,4,5\n").unwrap();
    let out = shorefix()
        .arg("calibrate")
        .args([&cam, &pts])
        .arg("-o")
        .arg(dir.path().join("out.toml"))
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(err.contains("(x, y, z columns need --crs)"), "{err}");
}

#[test]
fn a_camera_file_with_a_datum_is_written_back_with_it() {
    // Orthometric heights from the EGM96 grid and the sea as a level above
    // a chart datum: all kept, the values those of the solved camera.
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("cal.toml");
    let input = "examples/cameras/gdynia-datum.toml";
    let args = [
        "calibrate",
        input,
        "examples/points/gdynia.csv",
        "--free",
        "position",
        "--json",
        "-o",
        out.to_str().unwrap(),
    ];
    let summary = run_json(&args, "").pop().expect("the summary line");
    let text = std::fs::read_to_string(&out).unwrap();
    for part in [
        "\n[datum]\ngeoid_grid = \"egm96_15.gtx\"\nvertical = { \"CD\" = -0.5 }\n",
        "\ncamera = { lat = ",
        ", orthometric = ",
        "\nlevel = ",
        "\ndatum = \"CD\"\n",
    ] {
        assert!(text.contains(part), "{part:?} not in {text}");
    }
    let cameras = root().join("examples/cameras");
    let written = shorefix_config::parse_file(&text, Some(&cameras)).expect("loads");
    let given = shorefix_config::load_parsed(&root().join(input))
        .expect("loads")
        .2;
    let h = written.config.pose.camera.h_m;
    assert!(
        (h - summary["camera_h"].as_f64().unwrap()).abs() < 1e-6,
        "{h} {summary}"
    );
    let (sw, sg) = (
        written.config.surface.height_m.unwrap(),
        given.config.surface.height_m.unwrap(),
    );
    assert!((sw - sg).abs() < 1e-6, "{sw} {sg}");
    assert_eq!(written.conventions, given.conventions);
}

#[test]
fn points_with_heights_above_the_geoid_or_a_datum_calibrate_as_ellipsoidal_ones() {
    // h = H + N and h = L + Z_D + N with the camera file's N and chart
    // datum: the same points in the three forms give the same calibration.
    let dir = tempfile::tempdir().expect("tempdir");
    let (n, cd) = (29.5, -0.5);
    let example = std::fs::read_to_string(root().join("examples/cameras/gdynia.toml")).unwrap();
    let cam = dir.path().join("cam.toml");
    std::fs::write(
        &cam,
        format!("[datum]\ngeoid_undulation = {n:?}\nvertical = {{ CD = {cd:?} }}\n{example}"),
    )
    .unwrap();
    let text = std::fs::read_to_string(root().join("examples/points/gdynia.csv")).unwrap();
    let (mut ortho, mut level) = (
        String::from("u,v,lat,lon,orthometric,sigma_px\n"),
        String::from("U,V,LAT,LON,LEVEL,DATUM,SIGMA_PX\n"),
    );
    let mut k = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f[2] == "horizon" {
            ortho.push_str(&format!("{line}\n"));
            level.push_str(&format!("{line}\n"));
            continue;
        }
        let h: f64 = f[4].parse().unwrap();
        let sigma = f.get(5).map(|s| format!(",{s}")).unwrap_or_default();
        let head = f[..4].join(",");
        ortho.push_str(&format!("{head},{:?}{sigma}\n", h - n));
        let (value, datum) = match k % 3 {
            0 => (h - n - cd, "CD"),
            1 => (h - n, "geoid"),
            _ => (h, "ellipsoid"),
        };
        level.push_str(&format!("{head},{value:?},{datum}{sigma}\n"));
        k += 1;
    }
    let run = |points: &str, csv: &str| {
        let pts = dir.path().join(points);
        std::fs::write(&pts, csv).unwrap();
        let out = dir.path().join(format!("{points}.toml"));
        let args = [
            "calibrate",
            cam.to_str().unwrap(),
            pts.to_str().unwrap(),
            "--free",
            "height",
            "--json",
            "-o",
            out.to_str().unwrap(),
        ];
        run_json(&args, "").pop().expect("the summary")
    };
    let plain = run("plain.csv", &text);
    for (name, csv) in [("ortho.csv", &ortho), ("level.csv", &level)] {
        let other = run(name, csv);
        for key in ["yaw", "pitch", "roll", "camera_h"] {
            let d = (plain[key].as_f64().unwrap() - other[key].as_f64().unwrap()).abs();
            assert!(d < 1e-9, "{name} {key}: {d}");
        }
    }
    // A named datum the camera file does not have, and no N at all.
    let pts = dir.path().join("bad.csv");
    std::fs::write(
        &pts,
        "u,v,lat,lon,level,datum\n150.34,759.90,54.5355134,18.5666133,1.9,LAT\n",
    )
    .unwrap();
    let out = shorefix()
        .arg("calibrate")
        .args([&cam, &pts])
        .arg("-o")
        .arg(dir.path().join("bad.toml"))
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains(
            "row 2, column 6 (datum): unknown datum \"LAT\" (known: ellipsoid, geoid, CD)"
        ),
        "{err}"
    );
    std::fs::write(
        &pts,
        "u,v,lat,lon,orthometric\n150.34,759.90,54.5355134,18.5666133,1.9\n",
    )
    .unwrap();
    let out = shorefix()
        .arg("calibrate")
        .arg(root().join("examples/cameras/gdynia.toml"))
        .arg(&pts)
        .arg("-o")
        .arg(dir.path().join("bad.toml"))
        .output()
        .expect("runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        err.contains("row 2, column 5 (orthometric): needs the geoid undulation"),
        "{err}"
    );
}
