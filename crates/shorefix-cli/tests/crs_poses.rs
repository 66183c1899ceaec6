//! Camera files in a CRS locate the same points as their twins in
//! latitude, longitude, ellipsoidal height and yaw/pitch/roll, through the
//! command line. The twins come from pyproj and from CIRN's rotation written
//! out apart (`tests/data/gen_crs_cli.py`, `crs_cirn_poses.csv`) and, for
//! the Gdynia example, from shorefix-geo's pyproj vectors.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The CSV rows of a vector file (comments and the header line dropped).
fn rows(path: &str) -> Vec<Vec<String>> {
    let path = root().join(path);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|e| panic!("{s}: {e}"))
}

/// `shorefix locate FILE PIXELS --json`: (lat, lon, h) of each pixel, which
/// must all be on the water.
fn locate(file: &Path, pixels: &[[f64; 2]]) -> Vec<[f64; 3]> {
    let mut args = vec![
        "locate".to_owned(),
        file.display().to_string(),
        "--json".to_owned(),
    ];
    for p in pixels {
        args.extend([p[0].to_string(), p[1].to_string()]);
    }
    let out = Command::cargo_bin("shorefix")
        .expect("binary")
        .current_dir(root())
        .args(&args)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}: {}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| {
            let v: Value = serde_json::from_str(l).expect("JSON");
            assert_eq!(v["status"], "ok", "{}: {l}", file.display());
            [
                v["lat"].as_f64().unwrap(),
                v["lon"].as_f64().unwrap(),
                v["h"].as_f64().unwrap(),
            ]
        })
        .collect()
}

/// The largest distance, metres, between the fixes of the two files
/// (horizontal on a sphere of radius 6 371 km, which is ample for a bound
/// of a millimetre, and vertical).
fn largest_gap(a: &Path, b: &Path, pixels: &[[f64; 2]]) -> f64 {
    let (fa, fb) = (locate(a, pixels), locate(b, pixels));
    assert_eq!(fa.len(), pixels.len());
    let r = 6_371_000.0_f64;
    fa.iter()
        .zip(&fb)
        .map(|(p, q)| {
            let dn = (p[0] - q[0]).to_radians() * r;
            let de = (p[1] - q[1]).to_radians() * r * p[0].to_radians().cos();
            (dn.hypot(de)).max((p[2] - q[2]).abs())
        })
        .fold(0.0, f64::max)
}

const PIXELS: [[f64; 2]; 5] = [
    [959.5, 539.5],
    [100.0, 700.0],
    [1800.0, 650.0],
    [500.0, 1050.0],
    [1500.0, 1000.0],
];

#[test]
fn the_gdynia_example_in_utm_with_egm96_heights_locates_as_the_example() {
    let dir = tempfile::tempdir().expect("tempdir");
    let example = root().join("examples/cameras/gdynia.toml");
    let text = std::fs::read_to_string(&example).unwrap();
    let points = rows("crates/shorefix-geo/tests/data/gdynia_utm34n_egm96.csv");
    let xyz = |name: &str| {
        let r = points.iter().find(|r| r[0] == name).expect("the row");
        format!("{{ x = {}, y = {}, z = {} }}", r[1], r[2], r[3])
    };
    let in_crs = text
        .replace(
            "camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }",
            &format!("camera = {}", xyz("camera")),
        )
        .replace(
            "target = { lat = 54.5420, lon = 18.5900, h = 31.4 }",
            &format!("target = {}", xyz("target")),
        );
    assert_ne!(in_crs, text);
    let in_crs = format!("crs = \"EPSG:32634+5773\"\n{in_crs}");
    let file = dir.path().join("gdynia-utm.toml");
    std::fs::write(&file, in_crs).unwrap();
    let gap = largest_gap(&file, &example, &PIXELS);
    assert!(gap <= 1e-3, "{gap} m");
}

#[test]
fn cirn_poses_locate_as_their_yaw_pitch_roll_twins() {
    let dir = tempfile::tempdir().expect("tempdir");
    let lens =
        "[camera]\nwidth = 1920\nheight = 1080\nfx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n\
                distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]\n";
    let surface = "[surface]\nheight = 0.0\nrefraction = 0.13\n";
    let cases = rows("crates/shorefix-cli/tests/data/crs_cirn_poses.csv");
    assert_eq!(cases.len(), 8);
    let mut sides = std::collections::BTreeSet::new();
    for (i, r) in cases.iter().enumerate() {
        let (crs, ellipsoid) = (&r[0], &r[1]);
        let ell = format!("[ellipsoid]\nname = \"{ellipsoid}\"\n");
        let cirn = format!(
            "crs = \"{crs}\"\n{lens}{ell}[pose]\ncamera = {{ x = {}, y = {}, z = {} }}\n\
             azimuth = {}\ntilt = {}\nswing = {}\n{surface}",
            r[2], r[3], r[4], r[5], r[6], r[7]
        );
        let twin = format!(
            "{lens}{ell}[pose]\ncamera = {{ lat = {}, lon = {}, h = {} }}\n\
             yaw = {}\npitch = {}\nroll = {}\n{surface}",
            r[8], r[9], r[10], r[12], r[13], r[14]
        );
        let (a, b) = (
            dir.path().join(format!("cirn{i}.toml")),
            dir.path().join(format!("twin{i}.toml")),
        );
        std::fs::write(&a, cirn).unwrap();
        std::fs::write(&b, twin).unwrap();
        let gap = largest_gap(&a, &b, &PIXELS);
        assert!(gap <= 1e-3, "{crs} at {}, {}: {gap} m", r[8], r[9]);
        // γ is about 1.5° to 2.4° here: leaving it out would move the
        // fixes by metres, which the test would see.
        let gamma = num(&r[11]);
        assert!(gamma.abs() > 1.0, "{gamma}");
        sides.insert((crs.clone(), gamma > 0.0));
    }
    // Each CRS on both sides of its central meridian.
    assert_eq!(sides.len(), 6, "{sides:?}");
}
