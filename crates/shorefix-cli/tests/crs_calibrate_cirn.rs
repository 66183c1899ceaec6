//! `shorefix calibrate` of a camera file whose pose is CIRN `azimuth`,
//! `tilt`, `swing` against the grid north of EPSG:32119 (NAD83 / North
//! Carolina): the calibrated attitude is written back as azimuth, tilt,
//! swing (with the meridian convergence at the solved camera), the file
//! locates as the solved yaw/pitch/roll camera does, and its angles are
//! those of the camera that made the pixels.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn run_json(args: &[&str], stdin: &str) -> Vec<Value> {
    let out = Command::cargo_bin("shorefix")
        .expect("binary")
        .current_dir(root())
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

const LENS: &str = "[ellipsoid]\nname = \"GRS80\"\n[camera]\nwidth = 1920\nheight = 1080\n\
                    fx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n";
const SURFACE: &str = "[surface]\nheight = -36.0\n";

/// A camera file with a CIRN pose in EPSG:32119 (z ellipsoidal).
fn cirn_camera(lat: f64, lon: f64, h: f64, [azimuth, tilt, swing]: [f64; 3]) -> String {
    format!(
        "crs = \"EPSG:32119\"\n{LENS}[pose]\ncamera = {{ lat = {lat:?}, lon = {lon:?}, h = {h:?} }}\n\
         azimuth = {azimuth:?}\ntilt = {tilt:?}\nswing = {swing:?}\n{SURFACE}"
    )
}

/// The value of `key = number` in a camera file's text.
fn value(text: &str, key: &str) -> f64 {
    let start = format!("\n{key} = ");
    let at = text
        .find(&start)
        .unwrap_or_else(|| panic!("{key} in {text}"))
        + start.len();
    let end = text[at..].find('\n').map_or(text.len(), |e| at + e);
    text[at..end]
        .parse()
        .unwrap_or_else(|e| panic!("{key}: {e}"))
}

#[test]
fn a_cirn_pose_is_calibrated_and_written_back_as_azimuth_tilt_swing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = |name: &str| dir.path().join(name).display().to_string();
    // Lat, lon, h of control points near Cape Hatteras (pyproj, from
    // tests/data/gen_crs_cli.py).
    let text = std::fs::read_to_string(
        root().join("crates/shorefix-cli/tests/data/crs_nc_egm96_points.csv"),
    )
    .expect("points");
    let pts: Vec<[f64; 3]> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            [v[3], v[4], v[5]]
        })
        .collect();
    assert_eq!(pts.len(), 8);
    // The true camera makes the pixels; the start is off by degrees and
    // metres.
    let truth = [68.0, 84.0, -0.5];
    std::fs::write(path("true.toml"), cirn_camera(35.2, -75.6, 30.0, truth)).unwrap();
    let input: String = pts
        .iter()
        .map(|p| format!("{:?} {:?} {:?}\n", p[0], p[1], p[2]))
        .collect();
    let projected = run_json(
        &["project", &path("true.toml"), "--input", "-", "--json"],
        &input,
    );
    let mut csv = String::from("u,v,lat,lon,h\n");
    for (l, p) in projected.iter().zip(&pts) {
        assert_eq!(l["status"], "ok", "{l}");
        let (u, v) = (l["u"].as_f64().unwrap(), l["v"].as_f64().unwrap());
        csv.push_str(&format!("{u:?},{v:?},{:?},{:?},{:?}\n", p[0], p[1], p[2]));
    }
    std::fs::write(path("points.csv"), csv).unwrap();
    std::fs::write(
        path("start.toml"),
        cirn_camera(35.2002, -75.6003, 27.0, [66.5, 85.0, 0.0]),
    )
    .unwrap();
    let summary = run_json(
        &[
            "calibrate",
            &path("start.toml"),
            &path("points.csv"),
            "--free",
            "position",
            "-o",
            &path("cal.toml"),
            "--json",
        ],
        "",
    )
    .pop()
    .expect("the summary line");
    let written = std::fs::read_to_string(path("cal.toml")).unwrap();
    // Written as it was given: CIRN angles, no yaw/pitch/roll.
    assert!(written.contains("\ncrs = \"EPSG:32119\"\n"), "{written}");
    for key in ["yaw", "pitch", "roll"] {
        assert!(
            !written.contains(&format!("\n{key} = ")),
            "{key} in {written}"
        );
    }
    let got = ["azimuth", "tilt", "swing"].map(|k| value(&written, k));
    // The angles of the true camera, to the calibration's precision (the
    // pixels are exact: the fit's residuals are rounding).
    assert!(summary["rms_px"].as_f64().unwrap() < 1e-6, "{summary}");
    for ((g, t), k) in got.iter().zip(truth).zip(["azimuth", "tilt", "swing"]) {
        assert!((g - t).abs() < 1e-6, "{k}: {g} against {t}");
    }
    // The solved yaw/pitch/roll camera, as the summary gives it.
    let num = |k: &str| {
        summary[k]
            .as_f64()
            .unwrap_or_else(|| panic!("{k}: {summary}"))
    };
    assert!(
        (num("yaw") - truth[0]).abs() > 0.01,
        "γ is not negligible here"
    );
    std::fs::write(
        path("ypr.toml"),
        format!(
            "{LENS}[pose]\ncamera = {{ lat = {:?}, lon = {:?}, h = {:?} }}\nyaw = {:?}\n\
             pitch = {:?}\nroll = {:?}\n{SURFACE}",
            num("lat"),
            num("lon"),
            num("camera_h"),
            num("yaw"),
            num("pitch"),
            num("roll"),
        ),
    )
    .unwrap();
    let pixels: String = projected
        .iter()
        .map(|l| {
            format!(
                "{:?} {:?}\n",
                l["u"].as_f64().unwrap(),
                l["v"].as_f64().unwrap()
            )
        })
        .collect();
    let locate = |file: &str| run_json(&["locate", &path(file), "--input", "-", "--json"], &pixels);
    let (a, b) = (locate("cal.toml"), locate("ypr.toml"));
    assert_eq!(a.len(), pts.len());
    let r = 6_371_000.0_f64;
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p["status"], "ok", "{p}");
        let d = |k: &str| p[k].as_f64().unwrap() - q[k].as_f64().unwrap();
        let (dn, de) = (
            d("lat").to_radians() * r,
            d("lon").to_radians() * r * 35.2_f64.to_radians().cos(),
        );
        assert!(dn.hypot(de) < 1e-3, "{} m apart: {p} {q}", dn.hypot(de));
        assert!(d("h").abs() < 1e-3, "{p} {q}");
    }
    // And it is a calibration, not the start pose given back.
    assert!((got[0] - 66.5).abs() > 1.0, "{written}");
}
