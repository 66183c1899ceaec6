//! `shorefix calibrate` as a user runs it, and the generator of the example
//! points file `examples/points/gdynia.csv`.
//!
//! The example file is made by [`example_points`] from a known "true" camera
//! (the Gdynia example turned by [`TRUE_OFFSETS`]) with seeded pixel noise;
//! `example_points_file_matches_its_generator` checks the committed file
//! against it, and `SHOREFIX_BLESS=1 cargo test -p shorefix-cli --test
//! calibrate` rewrites it.

use assert_cmd::Command;
use serde_json::Value;
use shorefix_core::calibrate::explicit_angles;
use shorefix_core::{Attitude, Camera, Geodetic};

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

/// (yaw, pitch, roll) of the true camera minus the example file's two-point pose, degrees.
const TRUE_OFFSETS: [f64; 3] = [0.35, -0.12, 0.5];
/// Pixel noise of the example points, pixels (a person clicking on a frame).
const NOISE_PX: f64 = 0.3;

/// SplitMix64 with Box–Muller normals (seeded, dependency-free).
struct Rng(u64);
impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}

/// The example camera and the true camera the points come from.
fn cameras() -> (Camera, Camera) {
    let (start, _) = shorefix_config::load(&root().join("examples/cameras/gdynia.toml"))
        .expect("example camera");
    let a = explicit_angles(&start);
    let mut c = *start.config();
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: a.yaw_deg + TRUE_OFFSETS[0],
        pitch_deg: a.pitch_deg + TRUE_OFFSETS[1],
        roll_deg: a.roll_deg + TRUE_OFFSETS[2],
    };
    c.surface.height_m = Some(start.surface_height());
    (start, Camera::new(&c).expect("valid"))
}

fn truth_angles() -> [f64; 3] {
    let a = explicit_angles(&cameras().1);
    [a.yaw_deg, a.pitch_deg, a.roll_deg]
}

/// The first row below the horizon at column u (locate's boundary), by bisection.
fn horizon_row(cam: &Camera, u: f64) -> f64 {
    let (mut sky, mut sea) = (-0.5, 1079.5);
    for _ in 0..60 {
        let mid = 0.5 * (sky + sea);
        if cam.locate(u, mid).is_ok() {
            sea = mid;
        } else {
            sky = mid;
        }
    }
    sea
}

/// The example points file's text.
fn example_points() -> String {
    let (_, truth) = cameras();
    let mut rng = Rng(0x0064_796e_6961);
    let mut s = String::from(
        "# Control points for examples/cameras/gdynia.toml, made by the generator in\n\
         # crates/shorefix-cli/tests/calibrate.rs from a known camera: the example's\n\
         # two-point pose turned by yaw +0.35, pitch -0.12, roll +0.5 degrees, with\n\
         # 0.3 px of seeded pixel noise (0.6 px where a row gives sigma_px 0.6).\n\
         # Heights are ellipsoidal (WGS84); the sea surface is at 31.4 m.\n\
         u,v,lat,lon,h,sigma_px\n",
    );
    // (name, pixel the true camera sees it at, height above the sea, sigma)
    let marks: [(&str, f64, f64, f64, Option<f64>); 9] = [
        ("buoy G1", 150.0, 760.0, 0.0, None),
        ("buoy G2", 520.0, 640.0, 0.0, None),
        ("buoy G3", 960.0, 600.0, 0.0, None),
        ("buoy G4", 1410.0, 655.0, 0.0, None),
        ("buoy G5", 1790.0, 820.0, 0.0, None),
        ("mooring post", 310.0, 1010.0, 1.2, None),
        ("pier head light", 1040.0, 905.0, 4.5, None),
        ("breakwater beacon", 1250.0, 575.0, 12.5, Some(0.6)),
        ("dolphin", 1650.0, 1040.0, 2.0, None),
    ];
    for (name, u, v, raise, sigma) in marks {
        let f = truth.locate(u, v).expect("sea pixel");
        let g = Geodetic::new(f.lat_deg, f.lon_deg, f.h_m + raise);
        let px = truth.project(g.lat_deg, g.lon_deg, g.h_m).expect("visible");
        let n = sigma.unwrap_or(NOISE_PX);
        let (mu, mv) = (px.u + n * rng.normal(), px.v + n * rng.normal());
        s.push_str(&format!(
            "# {name}\n{mu:.2},{mv:.2},{:.7},{:.7},{:.2}",
            g.lat_deg, g.lon_deg, g.h_m
        ));
        if let Some(sig) = sigma {
            s.push_str(&format!(",{sig}"));
        }
        s.push('\n');
    }
    s.push_str("# the sea horizon\n");
    for u in [120.0, 640.0, 1280.0, 1800.0] {
        let v = horizon_row(&truth, u) + NOISE_PX * rng.normal();
        s.push_str(&format!("{u:.2},{v:.2},horizon\n"));
    }
    s
}

#[test]
fn example_points_file_matches_its_generator() {
    let path = root().join("examples/points/gdynia.csv");
    let want = example_points();
    if std::env::var_os("SHOREFIX_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().expect("folder")).expect("mkdir");
        std::fs::write(&path, &want).expect("write");
    }
    let got = std::fs::read_to_string(&path).expect("examples/points/gdynia.csv");
    let (gl, wl): (Vec<&str>, Vec<&str>) = (got.lines().collect(), want.lines().collect());
    assert_eq!(
        gl.len(),
        wl.len(),
        "line count; regenerate with SHOREFIX_BLESS=1"
    );
    // Numbers may differ in the last printed digit across platforms' libm.
    for (g, w) in gl.iter().zip(&wl) {
        for (a, b) in g.split(',').zip(w.split(',')) {
            match (a.parse::<f64>(), b.parse::<f64>()) {
                (Ok(x), Ok(y)) => {
                    let decimals = b.split('.').nth(1).map_or(0, str::len) as i32;
                    assert!(
                        (x - y).abs() <= 1.01 * 10f64.powi(-decimals),
                        "{g} vs {w}: regenerate with SHOREFIX_BLESS=1"
                    );
                }
                _ => assert_eq!(a, b, "regenerate with SHOREFIX_BLESS=1"),
            }
        }
    }
}

fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temp dir")
}

fn json_lines(out: &[u8]) -> Vec<Value> {
    String::from_utf8_lossy(out)
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON object per line"))
        .collect()
}

fn one_line_error(out: &std::process::Output) -> String {
    assert_eq!(out.status.code(), Some(1), "exit status");
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn calibration_recovers_the_true_camera_and_writes_a_loadable_file() {
    let dir = tmp();
    let out_path = dir.path().join("cal.toml");
    let out = shorefix()
        .args([
            "calibrate",
            "examples/cameras/gdynia.toml",
            "examples/points/gdynia.csv",
            "--json",
            "-o",
        ])
        .arg(&out_path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out.stdout);
    assert_eq!(lines.len(), 9 + 4 + 1, "a line per point and a summary");
    assert_eq!(lines[0]["kind"], "control");
    assert_eq!(lines[0]["row"], 8, "rows are file lines");
    assert_eq!(lines[12]["kind"], "horizon");
    assert!(lines[12]["metres"].is_null());
    let s = &lines[13];
    let truth = truth_angles();
    for (k, name) in ["yaw", "pitch", "roll"].iter().enumerate() {
        let got = s[*name].as_f64().expect("number");
        let sigma = s[format!("sigma_{name}")].as_f64().expect("number");
        assert!(sigma > 0.0 && sigma < 0.05, "{name} sigma {sigma}");
        assert!(
            (got - truth[k]).abs() <= 3.0 * sigma,
            "{name}: {got} vs truth {} (sigma {sigma})",
            truth[k]
        );
    }
    assert!(s["rms_px"].as_f64().expect("rms") < 1.0, "{s}");
    // The file: explicit pose, surface height, [uncertainty] from the calibration.
    let text = std::fs::read_to_string(&out_path).expect("written");
    assert!(
        text.starts_with("# Calibrated by `shorefix calibrate` from gdynia.csv"),
        "{text}"
    );
    let (cam, _) = shorefix_config::load(&out_path).expect("loads");
    let Attitude::Explicit { yaw_deg, .. } = cam.config().pose.attitude else {
        panic!("explicit pose expected")
    };
    // JSON numbers may lose the last bit (serde_json's default float parser).
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
    assert!(close(yaw_deg, s["yaw"].as_f64().expect("yaw")));
    assert_eq!(cam.surface_height(), 31.4);
    let sig = shorefix_config::uncertainty(&text)
        .expect("valid")
        .expect("table");
    assert!(close(sig.yaw_deg, s["sigma_yaw"].as_f64().expect("sigma")));
    assert!(
        sig.px > 0.1 && sig.px < 1.0,
        "a-posteriori pixel sigma {}",
        sig.px
    );
    // No temporary file is left beside it.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");

    // locate with the calibrated file adds sigma_along/sigma_cross after the fields every result has.
    let out = shorefix()
        .args(["locate"])
        .arg(&out_path)
        .args(["960", "700", "960", "10", "--json"])
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let lines = json_lines(&out.stdout);
    let keys: Vec<&str> = lines[0]
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    let at = |k: &str| {
        keys.iter()
            .position(|x| *x == k)
            .unwrap_or_else(|| panic!("{k} in {keys:?}"))
    };
    assert!(
        at("sigma_along") > at("footprint_cross") && at("sigma_cross") == at("sigma_along") + 1
    );
    assert_eq!(keys.last(), Some(&"sigma_cross"));
    let (a, c) = (
        lines[0]["sigma_along"].as_f64().unwrap(),
        lines[0]["sigma_cross"].as_f64().unwrap(),
    );
    assert!(a > c && c > 0.0, "along {a} cross {c}");
    assert_eq!(lines[1]["status"], "above_horizon");
    assert!(lines[1].get("sigma_along").is_none());
    // And the table shows them.
    let out = shorefix()
        .args(["locate"])
        .arg(&out_path)
        .args(["960", "700"])
        .output()
        .expect("runs");
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.lines().next().expect("header").contains("sig_along"),
        "{table}"
    );
    // Without an [uncertainty] table, no sigma fields.
    let out = shorefix()
        .args([
            "locate",
            "examples/cameras/gdynia.toml",
            "960",
            "700",
            "--json",
        ])
        .output()
        .expect("runs");
    assert!(json_lines(&out.stdout)[0].get("sigma_along").is_none());
}

#[test]
fn freed_height_and_focal_are_reported_and_written() {
    let dir = tmp();
    let out_path = dir.path().join("cal.toml");
    let out = shorefix()
        .args([
            "calibrate",
            "examples/cameras/gdynia.toml",
            "examples/points/gdynia.csv",
            "--free",
            "height,focal",
            "-o",
        ])
        .arg(&out_path)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    for word in [
        "row", "kind", "metres", "yaw", "pitch", "roll", "camera_h", "fx", "fy", "wrote",
    ] {
        assert!(table.contains(word), "{word} in {table}");
    }
    let (cam, text) = shorefix_config::load(&out_path).expect("loads");
    // The truth has the file's h = 73 and fx = 2200: within a few σ.
    assert!((cam.config().pose.camera.h_m - 73.0).abs() < 3.0, "{text}");
    assert!((cam.lens().fx - 2200.0).abs() < 60.0, "{text}");
    let sig = shorefix_config::uncertainty(&text)
        .expect("valid")
        .expect("table");
    assert!(sig.camera_h_m > 0.0, "the freed height's sigma is written");
}

#[test]
fn bad_points_files_name_row_and_column() {
    let dir = tmp();
    let cases = [
        (
            "u,v,lat,lon,h\n960,700,54.54,18.5x,31.4\n",
            "row 2, column 4 (lon)",
        ),
        ("960,700,54.54\n", "row 1: expected u,v,lat,lon,h"),
        ("# c\n960,700,95,18.5,31.4\n", "row 2, column 3 (lat)"),
        ("960,700,54.5,18.5,31.4,-1\n", "row 1, column 6 (sigma_px)"),
        ("u,v,lat,lon\n", "row 1: the header must be"),
        ("10,nan,horizon\n", "row 1, column 2 (v)"),
        ("10,20,horizon,1,2\n", "row 1: a horizon row is"),
    ];
    for (text, want) in cases {
        let p = dir.path().join("bad.csv");
        std::fs::write(&p, text).expect("write");
        let out = shorefix()
            .args(["calibrate", "examples/cameras/gdynia.toml"])
            .arg(&p)
            .arg("-o")
            .arg(dir.path().join("x.toml"))
            .output()
            .expect("runs");
        let err = one_line_error(&out);
        assert!(err.contains(want), "{text:?}: {err}");
        assert!(!dir.path().join("x.toml").exists());
    }
}

#[test]
fn solver_errors_are_one_line_naming_the_rows() {
    let dir = tmp();
    let p = dir.path().join("few.csv");
    std::fs::write(&p, "960,700,54.54,18.59,31.4\n").expect("write");
    let run = |points: &std::path::Path, extra: &[&str]| {
        shorefix()
            .args(["calibrate", "examples/cameras/gdynia.toml"])
            .arg(points)
            .args(extra)
            .arg("-o")
            .arg(dir.path().join("x.toml"))
            .output()
            .expect("runs")
    };
    assert!(one_line_error(&run(&p, &[])).contains("too few points"));
    std::fs::write(&p, "u,v,lat,lon,h\n960,700,54.54,18.59,31.4\n# again\n965,702,54.54,18.59,31.4\n10,500,horizon\n")
        .expect("write");
    assert!(one_line_error(&run(&p, &[])).contains("rows 2 and 4: the points coincide"));
    let err = one_line_error(&run(
        &root().join("examples/points/gdynia.csv"),
        &["--free", "heights"],
    ));
    assert!(err.contains("heights"), "{err}");
    let out = shorefix()
        .args([
            "calibrate",
            "examples/cameras/gdynia.toml",
            "examples/points/gdynia.csv",
            "-o",
        ])
        .arg(dir.path().join("no/such/folder/x.toml"))
        .output()
        .expect("runs");
    assert!(one_line_error(&out).contains("x.toml"));
}
