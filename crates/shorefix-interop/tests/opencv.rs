//! OpenCV files written by cv2.FileStorage (tests/data/gen_opencv.py): read
//! exactly, projected as cv2.projectPoints does, bad ones refused by name.

mod common;

use common::{csv, data, num};
use shorefix_interop::opencv::{self, OpenCvFormat};

const CASES: [&str; 6] = ["k4", "k5", "k5col", "k8", "k12", "k14"];

fn read(name: &str) -> shorefix_interop::OpenCvCalibration {
    opencv::read(&data(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn files_written_by_opencv_read_bit_for_bit() {
    let cases = csv("opencv_cases.csv");
    assert_eq!(cases.len(), CASES.len());
    for row in cases {
        let k: Vec<f64> = row[3].split(' ').map(num).collect();
        let d: Vec<f64> = row[4].split(' ').map(num).collect();
        for ext in ["yaml", "xml"] {
            let name = format!("opencv_{}.{ext}", row[0]);
            let l = read(&name).lens;
            assert_eq!(l.width, row[1].parse::<u32>().unwrap(), "{name}");
            assert_eq!(l.height, row[2].parse::<u32>().unwrap(), "{name}");
            let got = [l.fx, l.skew, l.cx, l.fy, l.cy];
            let want = [k[0], k[1], k[2], k[4], k[5]];
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "{name}");
            for (i, &c) in l.distortion.0.iter().enumerate() {
                let want = d.get(i).copied().unwrap_or(0.0);
                assert_eq!(c.to_bits(), want.to_bits(), "{name} distortion[{i}]");
            }
        }
    }
}

#[test]
fn yaml_and_xml_agree() {
    for case in CASES {
        let y = read(&format!("opencv_{case}.yaml"));
        let x = read(&format!("opencv_{case}.xml"));
        assert_eq!(y, x, "{case}");
    }
}

#[test]
fn projection_matches_cv2_project_points() {
    let rows = csv("opencv_projection.csv");
    assert!(rows.len() >= 30);
    let mut worst: f64 = 0.0;
    for r in rows {
        let (x, y, z) = (num(&r[1]), num(&r[2]), num(&r[3]));
        let (u, v) = (num(&r[4]), num(&r[5]));
        for ext in ["yaml", "xml"] {
            let lens = read(&format!("opencv_{}.{ext}", r[0])).lens;
            let (pu, pv) = lens.project(x / z, y / z).expect("in front of the pole");
            let e = (pu - u).abs().max((pv - v).abs());
            assert!(
                e <= 1e-9,
                "{} {ext} ({x}, {y}, {z}): ({pu}, {pv}) vs cv2 ({u}, {v})",
                r[0]
            );
            worst = worst.max(e);
        }
    }
    println!("worst difference to cv2.projectPoints: {worst:e} px");
}

#[test]
fn rvec_and_tvec_are_returned() {
    for ext in ["yaml", "xml"] {
        for case in ["k5", "k8"] {
            let p = read(&format!("opencv_{case}.{ext}"))
                .pose
                .expect("rvec/tvec");
            assert_eq!(p.rvec, [0.1, -0.25, 1.5]);
            assert_eq!(p.tvec, [12.5, -3.25, 100.0]);
        }
        assert_eq!(read(&format!("opencv_k4.{ext}")).pose, None);
    }
}

/// The error of a bad file: one line, starting with its path.
fn refusal(name: &str) -> String {
    let path = data(name);
    let e = opencv::read(&path).expect_err(name).to_string();
    assert!(!e.contains('\n'), "{e}");
    let e = e
        .strip_prefix(&format!("{}: ", path.display()))
        .unwrap_or_else(|| panic!("no path in front: {e}"))
        .to_string();
    e
}

#[test]
fn bad_files_from_opencv_are_refused_by_name() {
    for ext in ["yaml", "xml"] {
        let cases = [
            ("k3x4", "camera_matrix: must be 3 x 3, got 3 x 4"),
            (
                "dist6",
                "distortion_coefficients: 6 coefficients; OpenCV's models have 4, 5, 8, 12 or 14",
            ),
            ("dist9", "distortion_coefficients: 9 coefficients;"),
            (
                "prism",
                "distortion_coefficients: s2 = 0.001 not modelled by shorefix",
            ),
            (
                "tilt",
                "distortion_coefficients: τy = 0.002 not modelled by shorefix",
            ),
            ("nocamera", "missing camera_matrix"),
            ("nowidth", "missing image_width"),
        ];
        for (case, want) in cases {
            let e = refusal(&format!("bad_{case}.{ext}"));
            assert!(e.starts_with(want), "{case}.{ext}: {e}");
        }
    }
}

/// A cv2-written file's text with one edit.
fn edited(name: &str, from: &str, to: &str) -> String {
    let t = std::fs::read_to_string(data(name)).unwrap();
    assert!(t.contains(from), "{name} has no {from:?}");
    t.replacen(from, to, 1)
}

fn parse_err(text: &str) -> String {
    let e = opencv::parse(text).expect_err("refused").to_string();
    assert!(!e.contains('\n'), "{e}");
    e
}

#[test]
fn bad_text_is_refused_by_name() {
    let cases = [
        (
            edited(
                "opencv_k5.yaml",
                "data: [ 2200., 0.,",
                "data: [ 2200., abc,",
            ),
            "camera_matrix: data[1]: `abc` is not a number",
        ),
        (
            edited("opencv_k5.xml", "2200. 0. 959.5", "2200. x 959.5"),
            "camera_matrix: data[1]: `x` is not a number",
        ),
        (
            edited("opencv_k5.yaml", "data: [ 2200., 0.,", "data: [ 2200.,"),
            "camera_matrix: rows x cols = 3 x 3 but data has 8 numbers",
        ),
        (
            edited("opencv_k5.xml", "<cols>5</cols>", "<cols>4</cols>"),
            "distortion_coefficients: rows x cols = 1 x 4 but data has 5 numbers",
        ),
        (
            edited("opencv_k5.yaml", "0., 0., 1. ]", "0., 0., 2. ]"),
            "camera_matrix[2][2]: must be 1, got 2.0",
        ),
        (
            edited("opencv_k5.yaml", "2200., 0., 959.5", "-2200., 0., 959.5"),
            "camera_matrix[0][0] (camera.fx): must be greater than 0",
        ),
        (
            edited("opencv_k5.xml", "<image_width>1920", "<image_width>1920.5"),
            "image_width: `1920.5` is not a whole number of pixels",
        ),
        (
            edited("opencv_k5.yaml", "image_width: 1920", "image_width: 100000"),
            "image_width (camera.width): must be at most 65536 pixels",
        ),
        (
            edited("opencv_k5.yaml", "rvec:", "rvex:"),
            "tvec without rvec: a pose needs both",
        ),
        (
            edited("opencv_k5.yaml", "dt: d", "dt: \"2d\""),
            "camera_matrix: dt `2d`: expected one channel",
        ),
        (
            "GIF89a\u{1}\u{2}garbage".to_string(),
            "not an OpenCV FileStorage file: it starts with neither %YAML nor an XML tag",
        ),
        ("%YAML:1.0\n---\n: : [".to_string(), "not OpenCV YAML: "),
        (
            "<?xml version=\"1.0\"?>\n<opencv_storage><a>".to_string(),
            "not OpenCV XML: ",
        ),
        (
            "<?xml version=\"1.0\"?>\n<svg></svg>".to_string(),
            "not OpenCV XML: the root element is <svg>",
        ),
    ];
    for (text, want) in cases {
        let e = parse_err(&text);
        assert!(e.starts_with(want), "{e}\nwanted {want}");
    }
}

#[test]
fn opencv_5_header_and_float_matrices() {
    // OpenCV 5 writes `%YAML 1.2`; a `dt: f` matrix holds f32 values.
    let t = edited("opencv_k5.yaml", "%YAML:1.0", "%YAML 1.2");
    let c = opencv::parse(&t).unwrap();
    assert_eq!(c, read("opencv_k5.yaml"));
    let t = edited(
        "opencv_k5.yaml",
        "dt: d\n   data: [ -0.12",
        "dt: f\n   data: [ -0.12",
    );
    let c = opencv::parse(&t).unwrap();
    assert_eq!(c.lens.distortion.0[0], f64::from(-0.12f32));
}

#[test]
fn format_from_the_file_name() {
    use std::path::Path;
    assert_eq!(
        OpenCvFormat::from_path(Path::new("a/cam.yml")),
        Some(OpenCvFormat::Yaml)
    );
    assert_eq!(
        OpenCvFormat::from_path(Path::new("cam.YAML")),
        Some(OpenCvFormat::Yaml)
    );
    assert_eq!(
        OpenCvFormat::from_path(Path::new("cam.xml")),
        Some(OpenCvFormat::Xml)
    );
    assert_eq!(OpenCvFormat::from_path(Path::new("cam.json")), None);
}

#[test]
fn garbage_files_are_refused_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let not_filestorage =
        "not an OpenCV FileStorage file: it starts with neither %YAML nor an XML tag";
    for (name, bytes, want) in [
        (
            "binary.yml",
            &[0x89, b'P', b'N', b'G', 0xff, 0xfe, 0, 1][..],
            "the calibration is not UTF-8 text (byte 0)",
        ),
        (
            "text.xml",
            &b"camera_matrix = [1 0 0; 0 1 0; 0 0 1]\n"[..],
            not_filestorage,
        ),
        ("empty.yml", &b""[..], not_filestorage),
    ] {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        let e = opencv::read(&path).unwrap_err().to_string();
        assert!(!e.contains('\n'), "{e}");
        assert_eq!(e, format!("{}: {want}", path.display()));
    }
}
