//! `shorefix ais` end to end: a seeded scenario's NMEA (encoded by the AIS
//! crate's test support, decoded by nmea-parser in the binary) and
//! detections through the command line; MATCHES.csv's header, one line per
//! detection, precision and recall; bad lines counted on stderr; a
//! detections file without its header is a one-line error.

#[path = "../../shorefix-ais/tests/support/mod.rs"]
mod support;

use std::path::Path;

use assert_cmd::Command;
use shorefix_ais::scenario::{generate, ScenarioConfig};

const CAMERA: &str = "\
[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2200.0
cx = 959.5
cy = 539.5

[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
roll = 0.0

[surface]
refraction = 0.13
";

/// Writes the camera, the standard scenario's NMEA and detections into `dir`;
/// returns the truth per detection.
fn scenario(dir: &Path, extra_ais: &str, extra_det: &str) -> Vec<Option<u32>> {
    let camera = support::gdynia();
    let cfg = ScenarioConfig::default();
    let s = generate(&camera, &cfg);
    std::fs::write(dir.join("camera.toml"), CAMERA).unwrap();
    std::fs::write(dir.join("ais.nmea"), support::nmea_log(&s) + extra_ais).unwrap();
    let mut det = String::from("time,u,v,width,height,score\n");
    for d in &s.detections {
        det += &format!("{},{},{},30,10,0.9\n", d.time_s, d.u, d.v);
    }
    det += extra_det;
    std::fs::write(dir.join("detections.csv"), det).unwrap();
    s.truth
}

fn shorefix(dir: &Path, extra: &[&str]) -> std::process::Output {
    Command::cargo_bin("shorefix")
        .unwrap()
        .current_dir(dir)
        .args([
            "ais",
            "camera.toml",
            "--ais",
            "ais.nmea",
            "--detections",
            "detections.csv",
            "-o",
            "matches.csv",
        ])
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn matches_csv_names_the_ships() {
    let dir = tempfile::tempdir().unwrap();
    let truth = scenario(
        dir.path(),
        "9999999999.0,!AIVDM,1,1,,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0*00\n1.0,!AIVDM,1,1,,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0\n",
        "1734399999.0,5000,100\n",
    );
    let out = shorefix(dir.path(), &[]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("ais.nmea: 2 bad lines skipped: 1 truncated (first at line"),
        "{stderr}"
    );
    assert!(stderr.contains("1 bad_checksum"), "{stderr}");
    assert!(
        stderr.contains("detections.csv: 1 bad line skipped: 1 outside_image (first at line"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(dir.path().join("matches.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time,u,v,mmsi,lat,lon,ais_lat,ais_lon,d_along,d_cross,mahalanobis")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), truth.len());
    let (mut matched, mut correct) = (0, 0);
    for (r, t) in rows.iter().zip(&truth) {
        assert_eq!(r.len(), 11);
        if r[3].is_empty() {
            assert!(r[6..].iter().all(|c| c.is_empty()), "{r:?}");
            continue;
        }
        matched += 1;
        let m: f64 = r[10].parse().unwrap();
        assert!((0.0..=11.619_f64.sqrt()).contains(&m));
        if t.map(|t| t.to_string()).as_deref() == Some(r[3]) {
            correct += 1;
        }
        // Below the horizon every detection has a fix, and the ship's point
        // is near it: d_along and d_cross in metres.
        let (along, cross): (f64, f64) = (r[8].parse().unwrap(), r[9].parse().unwrap());
        assert!(along.abs() < 2000.0 && cross.abs() < 200.0, "{r:?}");
    }
    let positives = truth.iter().filter(|t| t.is_some()).count();
    let (precision, recall) = (
        correct as f64 / matched as f64,
        correct as f64 / positives as f64,
    );
    assert!(
        precision >= 0.98 && recall >= 0.98,
        "precision {precision}, recall {recall}"
    );
    // --json: the same, as JSON lines.
    let out = shorefix(dir.path(), &["--json"]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(dir.path().join("matches.csv")).unwrap();
    let first: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    let keys: Vec<&str> = first
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(
        keys,
        [
            "time",
            "u",
            "v",
            "mmsi",
            "lat",
            "lon",
            "ais_lat",
            "ais_lon",
            "d_along",
            "d_cross",
            "mahalanobis"
        ]
    );
    assert_eq!(text.lines().count(), truth.len());
}

#[test]
fn detections_without_header_is_a_one_line_error() {
    let dir = tempfile::tempdir().unwrap();
    scenario(dir.path(), "", "");
    std::fs::write(dir.path().join("detections.csv"), "1734390000.0,100,900\n").unwrap();
    let out = shorefix(dir.path(), &[]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.contains("detections.csv: detections: the first line must be a header naming the columns time,u,v"), "{stderr}");
    assert!(!dir.path().join("matches.csv").exists());
    for (flag, value) in [
        ("--px-sigma", "0"),
        ("--ais-sigma", "-1"),
        ("--gate", "nan"),
    ] {
        let out = shorefix(dir.path(), &[flag, value]);
        assert_eq!(out.status.code(), Some(1), "{flag}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(flag), "{stderr}");
    }
}

#[test]
fn ais_csv_input_matches_a_ship_at_its_projection() {
    let dir = tempfile::tempdir().unwrap();
    let camera = support::gdynia();
    std::fs::write(dir.path().join("camera.toml"), CAMERA).unwrap();
    // Two ships 10 s apart in their reports; detections at their
    // interpolated points' pixels, halfway, and one far from both.
    let (a, b) = (
        camera.locate(700.0, 800.0).unwrap(),
        camera.locate(1300.0, 700.0).unwrap(),
    );
    let ais = format!(
        "time,mmsi,lat,lon,sog,cog,heading\n\
         100.0,244000001,{},{},0,0,0\n100.0,244000002,{},{},0,0,0\n\
         110.0,244000001,{},{},0,0,0\n110.0,244000002,{},{},0,0,0\n",
        a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg, a.lat_deg, a.lon_deg, b.lat_deg, b.lon_deg
    );
    std::fs::write(dir.path().join("ais.nmea"), ais).unwrap();
    let h = camera.surface_height();
    let pa = camera.project(a.lat_deg, a.lon_deg, h).unwrap();
    let pb = camera.project(b.lat_deg, b.lon_deg, h).unwrap();
    let det = format!(
        "time,u,v\n105,{},{}\n105,{},{}\n105,100,1000\n",
        pb.u, pb.v, pa.u, pa.v
    );
    std::fs::write(dir.path().join("detections.csv"), det).unwrap();
    let out = shorefix(dir.path(), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(dir.path().join("matches.csv")).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(
        (rows[0][3], rows[1][3], rows[2][3]),
        ("244000002", "244000001", "")
    );
    for r in &rows[..2] {
        let m: f64 = r[10].parse().unwrap();
        assert!(m < 1e-3, "{r:?}");
        // The fix and the ship's point coincide: both distances near zero.
        let (along, cross): (f64, f64) = (r[8].parse().unwrap(), r[9].parse().unwrap());
        assert!(along.abs() < 0.01 && cross.abs() < 0.01, "{r:?}");
        assert_eq!((r[4], r[5]), (r[6], r[7]));
    }
}
