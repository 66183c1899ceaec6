//! `shorefix preview`: the overlays land on the pixels the model predicts.
//! Colours are the documented ones of `src/cmd/preview.rs`.

use assert_cmd::Command;
use image::{Rgb, RgbImage};
use shorefix_core::Camera;

const SEA: Rgb<u8> = Rgb([24, 70, 110]);
const SKY: Rgb<u8> = Rgb([150, 180, 205]);
const GRATICULE: Rgb<u8> = Rgb([235, 235, 235]);
const HORIZON: Rgb<u8> = Rgb([255, 140, 0]);
const TARGET: Rgb<u8> = Rgb([255, 0, 255]);
const MEASURED: Rgb<u8> = Rgb([255, 230, 0]);
const PREDICTED: Rgb<u8> = Rgb([0, 255, 0]);

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn shorefix() -> Command {
    let mut c = Command::cargo_bin("shorefix").expect("binary");
    c.current_dir(root());
    c
}

fn gdynia() -> Camera {
    shorefix_config::load(&root().join("examples/cameras/gdynia.toml"))
        .expect("example camera")
        .0
}

fn render(extra: &[&str]) -> (tempfile::TempDir, RgbImage) {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out.png");
    let run = shorefix()
        .args(["preview", "examples/cameras/gdynia.toml"])
        .args(extra)
        .arg("-o")
        .arg(&out)
        .output()
        .expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let img = image::open(&out).expect("a PNG").to_rgb8();
    (dir, img)
}

/// The first row below the horizon at column u, by bisection on locate.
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

/// The colours within `r` pixels of (u, v) (a square), pixel centre (0, 0) = image (0, 0).
fn near(img: &RgbImage, u: f64, v: f64, r: i64) -> Vec<Rgb<u8>> {
    let (cu, cv) = (u.round() as i64, v.round() as i64);
    let mut out = Vec::new();
    for y in cv - r..=cv + r {
        for x in cu - r..=cu + r {
            if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
                out.push(*img.get_pixel(x as u32, y as u32));
            }
        }
    }
    out
}

#[test]
fn horizon_and_graticule_land_on_the_predicted_pixels() {
    let (_dir, img) = render(&["--graticule", "0.01"]);
    assert_eq!(img.dimensions(), (1920, 1080));
    let cam = gdynia();
    for u in [300.0, 700.0, 1100.0, 1600.0] {
        let v = horizon_row(&cam, u);
        let at = *img.get_pixel(u as u32, v.round() as u32);
        let above = *img.get_pixel(u as u32, v.round() as u32 - 1);
        assert!(
            at == HORIZON || above == HORIZON,
            "u {u}: horizon row {v:.2}: {at:?} {above:?}"
        );
        // Sky a few rows above it, sea (or a sea overlay) a few rows below:
        // the line is where the model puts it, not a band.
        assert_eq!(*img.get_pixel(u as u32, (v - 6.0) as u32), SKY, "u {u}");
        assert_ne!(*img.get_pixel(u as u32, (v + 4.0) as u32), HORIZON, "u {u}");
    }
    // A point on the parallel 54.54° N and one on the meridian 18.57° E.
    for (lat, lon) in [(54.54, 18.575), (54.537, 18.57)] {
        let p = cam.project(lat, lon, 31.4).expect("visible");
        assert!(
            near(&img, p.u, p.v, 1).contains(&GRATICULE),
            "({lat}, {lon}) at ({:.1}, {:.1})",
            p.u,
            p.v
        );
    }
    // A point between the lines is open sea.
    let p = cam.project(54.535, 18.575, 31.4).expect("visible");
    assert!(
        near(&img, p.u, p.v, 1).iter().all(|&c| c == SEA),
        "between the lines"
    );
    // The target P_H at the principal point.
    assert!(near(&img, 959.5 + 10.0, 539.5, 1).contains(&TARGET));
}

#[test]
fn control_points_show_measured_and_predicted() {
    let (_dir, img) = render(&["--points", "examples/points/gdynia.csv"]);
    let cam = gdynia();
    // "buoy G5": measured at (1790.00, 820.14), a 6–7 px circle around it.
    assert!(
        near(&img, 1790.0 + 6.0, 820.14, 0).contains(&MEASURED)
            || near(&img, 1790.0 + 7.0, 820.14, 0).contains(&MEASURED)
    );
    let p = cam.project(54.5333746, 18.5673473, 31.40).expect("visible");
    assert!(
        near(&img, p.u, p.v, 0).contains(&PREDICTED),
        "predicted at ({:.1}, {:.1})",
        p.u,
        p.v
    );
}

#[test]
fn a_frame_is_drawn_on_and_must_match_the_camera() {
    let dir = tempfile::tempdir().expect("temp dir");
    let frame = dir.path().join("frame.png");
    RgbImage::from_pixel(1920, 1080, Rgb([10, 20, 30]))
        .save(&frame)
        .expect("save");
    let (_d, img) = render(&["--frame", frame.to_str().expect("utf-8")]);
    assert_eq!(
        *img.get_pixel(1000, 200),
        Rgb([10, 20, 30]),
        "the frame, not the blank canvas"
    );
    let small = dir.path().join("small.png");
    RgbImage::from_pixel(640, 480, Rgb([0, 0, 0]))
        .save(&small)
        .expect("save");
    let out = shorefix()
        .args(["preview", "examples/cameras/gdynia.toml", "--frame"])
        .arg(&small)
        .arg("-o")
        .arg(dir.path().join("x.png"))
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("640x480") && err.contains("1920x1080"),
        "{err}"
    );
    assert!(!dir.path().join("x.png").exists());
}

#[test]
fn bad_inputs_are_one_line_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "1,2,3\n").expect("write");
    for args in [
        vec!["--points".to_owned(), bad.display().to_string()],
        vec!["--graticule".to_owned(), "-1".to_owned()],
        vec!["--frame".to_owned(), "no-such-frame.png".to_owned()],
    ] {
        let out = shorefix()
            .args(["preview", "examples/cameras/gdynia.toml"])
            .args(&args)
            .arg("-o")
            .arg(dir.path().join("x.png"))
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    }
}

/// The documented sensitivity colour of `src/cmd/preview.rs`: log10 of m/m
/// clamped to [0, 3], linear between the four stops, rounded.
fn sensitivity_colour(s: f64) -> Rgb<u8> {
    let stops = [
        [49.0, 54.0, 149.0],
        [33.0, 145.0, 140.0],
        [253.0, 231.0, 37.0],
        [220.0, 50.0, 32.0],
    ];
    let x = s.log10().clamp(0.0, 3.0);
    let k = (x.floor() as usize).min(2);
    let t = x - k as f64;
    Rgb(std::array::from_fn(|i| {
        (stops[k][i] + t * (stops[k + 1][i] - stops[k][i])).round() as u8
    }))
}

#[test]
fn sensitivity_layer_colours_near_and_far_pixels_by_their_metres_per_metre() {
    // Gdynia at a quarter of its size (same field of view).
    let text = std::fs::read_to_string(root().join("examples/cameras/gdynia.toml")).expect("file");
    let mut t: toml::Table = text.parse().expect("toml");
    let c = t["camera"].as_table_mut().expect("[camera]");
    for (k, v) in [
        ("width", toml::Value::Integer(480)),
        ("height", toml::Value::Integer(270)),
        ("fx", toml::Value::Float(550.0)),
        ("fy", toml::Value::Float(550.0)),
        ("cx", toml::Value::Float(239.5)),
        ("cy", toml::Value::Float(134.5)),
    ] {
        c.insert(k.into(), v);
    }
    let small = toml::to_string(&t).expect("toml");
    let cam = shorefix_config::load_str(&small).expect("camera");
    let dir = tempfile::tempdir().expect("temp dir");
    let file = dir.path().join("small.toml");
    std::fs::write(&file, &small).expect("write");
    let out = dir.path().join("out.png");
    let run = shorefix()
        .arg("preview")
        .arg(&file)
        .arg("--sensitivity")
        .arg("-o")
        .arg(&out)
        .output()
        .expect("runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(stdout.contains("tide sensitivity"), "{stdout}");
    let img = image::open(&out).expect("a PNG").to_rgb8();
    let s = |u: u32, v: u32| {
        let f = cam.locate(f64::from(u), f64::from(v)).expect("sea");
        f.d_east_d_level.hypot(f.d_north_d_level)
    };
    // Near: the bottom row; far: a few rows below the horizon.
    let mut sky = 0.0;
    let mut sea = 269.0;
    for _ in 0..50 {
        let mid = 0.5 * (sky + sea);
        if cam.locate(300.0, mid).is_ok() {
            sea = mid;
        } else {
            sky = mid;
        }
    }
    let far_v = sea.ceil() as u32 + 4;
    let (near, far) = ((300, 268), (300, far_v));
    let (s_near, s_far) = (s(near.0, near.1), s(far.0, far.1));
    assert!(s_far > 10.0 * s_near, "near {s_near} m/m, far {s_far} m/m");
    for ((u, v), sv) in [(near, s_near), (far, s_far)] {
        let want = sensitivity_colour(sv);
        let got = *img.get_pixel(u, v);
        assert_eq!(got, want, "({u}, {v}): {sv} m/m");
        assert_ne!(got, SEA);
    }
    assert_ne!(img.get_pixel(near.0, near.1), img.get_pixel(far.0, far.1));
    // The sky is not painted.
    assert_eq!(*img.get_pixel(300, (sky as u32).saturating_sub(6)), SKY);
}
