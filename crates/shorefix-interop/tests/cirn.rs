//! CIRN calibrations: the lens against CIRN's distortUV equations
//! (tests/data/gen_cirn.py), the .mat files scipy wrote, the text form, and
//! bad input refused by name.

mod common;

use common::{csv, data, num};
use shorefix_interop::cirn::{self, text};
use shorefix_interop::{CirnCalibration, CirnIntrinsics};

#[test]
fn lens_matches_cirn_distort_uv() {
    let rows = csv("cirn_distort.csv");
    assert!(rows.len() >= 24);
    let mut worst: f64 = 0.0;
    for r in rows {
        let v: Vec<f64> = r[1..12].iter().map(|s| num(s)).collect();
        let lens = CirnIntrinsics::from_slice(&v).unwrap().to_lens().unwrap();
        let (x, y) = (num(&r[12]), num(&r[13]));
        let (ud, vd) = (num(&r[14]), num(&r[15]));
        let (u, v) = lens.project(x, y).unwrap();
        // shorefix's 0-based pixel is CIRN's 1-based one less 1.
        let e = (u + 1.0 - ud).abs().max((v + 1.0 - vd).abs());
        assert!(
            e <= 1e-9,
            "{} ({x}, {y}): ({u}, {v}) + 1 vs CIRN ({ud}, {vd})",
            r[0]
        );
        worst = worst.max(e);
    }
    println!("worst difference to distortUV: {worst:e} px");
}

const ARGUS: [f64; 11] = [
    1392.0, 1040.0, 696.5, 520.5, 1510.2, 1511.7, -0.21, 0.11, -0.02, 3e-4, -5e-4,
];
const EXTRINSICS: [f64; 6] = [
    412.5,
    1180.25,
    15.75,
    4.712_388_980_384_69,
    1.221_730_476_396_030_6,
    -0.017_453_292_519_943_3,
];

fn argus() -> CirnCalibration {
    cirn::read(&data("cirn_calibration.mat")).unwrap()
}

#[test]
fn mat_file_written_by_scipy() {
    let c = argus();
    assert_eq!(c.intrinsics.to_array(), ARGUS);
    assert_eq!(c.extrinsics.unwrap().to_array(), EXTRINSICS);
    let l = c.intrinsics.to_lens().unwrap();
    assert_eq!((l.width, l.height), (1392, 1040));
    assert_eq!((l.cx, l.cy), (695.5, 519.5));
    assert_eq!(
        l.distortion.0,
        [-0.21, 0.11, 3e-4, -5e-4, -0.02, 0.0, 0.0, 0.0]
    );
    // Compressed (miCOMPRESSED elements), as MATLAB's default save writes.
    assert_eq!(
        cirn::read(&data("cirn_calibration_compressed.mat")).unwrap(),
        c
    );
    // 11 x 1, no extrinsics.
    let col = cirn::read(&data("cirn_intrinsics_column.mat")).unwrap();
    assert_eq!(col.intrinsics, c.intrinsics);
    assert_eq!(col.extrinsics, None);
}

#[test]
fn text_form_from_the_generator() {
    let t = cirn::read(&data("cirn_calibration.txt")).unwrap();
    assert_eq!(t, argus());
}

fn refusal(name: &str) -> String {
    let path = data(name);
    let e = cirn::read(&path).expect_err(name).to_string();
    assert!(!e.contains('\n'), "{e}");
    e.strip_prefix(&format!("{}: ", path.display()))
        .unwrap_or_else(|| panic!("no path in front: {e}"))
        .to_string()
}

#[test]
fn bad_mat_files_are_refused_by_name() {
    let e = refusal("bad_cirn_nointrinsics.mat");
    assert!(
        e.starts_with("no variable `intrinsics` (the 1 x 11 vector NU NV c0U c0V fx fy d1 d2 d3 t1 t2); variables: extrinsics"),
        "{e}"
    );
    let e = refusal("bad_cirn_intrinsics10.mat");
    assert_eq!(e, "intrinsics: 1 x 10 (10 numbers), expected 1 x 11");
    // Not a .mat: the first bytes of the XML fixture, then garbage.
    let e = refusal("opencv_k5.xml");
    assert!(e.starts_with("line 1: `<?xml` is not a number"), "{e}");
    // A level 5 header on broken contents.
    let bytes = std::fs::read(data("cirn_calibration.mat")).unwrap();
    for n in [130, 150, 200, 300, bytes.len() - 1] {
        let e = cirn::parse_mat(&bytes[..n])
            .expect_err("truncated")
            .to_string();
        assert!(
            e.starts_with("a truncated .mat file: the data element at byte "),
            "{n}: {e}"
        );
    }
    let e = cirn::parse_mat(&bytes[..100])
        .expect_err("header only")
        .to_string();
    assert!(e.starts_with("not a MATLAB level 5 .mat file"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let garbage = dir.path().join("garbage.mat");
    std::fs::write(&garbage, [0x89, b'P', b'N', b'G', 0xff, 0xfe, 0, 1]).unwrap();
    let e = cirn::read(&garbage).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: neither a MATLAB .mat file nor text (not UTF-8)",
            garbage.display()
        )
    );
    let e = cirn::parse_mat(b"MATLAB 7.3 MAT-file, HDF5")
        .expect_err("7.3")
        .to_string();
    assert!(e.contains("save it with save(..., '-v7')"), "{e}");
}

#[test]
fn bad_text_is_refused_by_name() {
    let ten = "1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 3e-4\n";
    let cases = [
        (
            format!("# ten\n{ten}"),
            "line 2: intrinsics: 10 numbers, expected 11 (NU NV c0U c0V fx fy d1 d2 d3 t1 t2)",
        ),
        (
            "1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 3e-4 abc".into(),
            "line 1: `abc` is not a number",
        ),
        (
            "# nothing\n\n".into(),
            "no intrinsics: expected a line of 11 numbers",
        ),
        (
            "1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 3e-4 0\n1 2 3 4 5\n".into(),
            "line 2: extrinsics: 5 numbers, expected 6 (x y z azimuth tilt swing)",
        ),
        (
            "1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 3e-4 0\n1 2 3 4 5 6\n7\n".into(),
            "line 3: a third line of numbers",
        ),
        (
            "1392.5 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 3e-4 0".into(),
            "intrinsics NU: `1392.5` is not a whole number of pixels",
        ),
        (
            "1392 1040 696.5 520.5 0 1511.7 -0.21 0.11 -0.02 3e-4 0".into(),
            "intrinsics fx (camera.fx): must be greater than 0",
        ),
        (
            "1392 1040 .nan 520.5 1 1511.7 -0.21 0.11 -0.02 3e-4 0".into(),
            "intrinsics c0U (camera.cx): must be a finite number",
        ),
        (
            "1392 1040 696.5 520.5 1 1511.7 -0.21 0.11 -0.02 3e-4 0\n1 2 3 4 5 -.inf".into(),
            "line 2: extrinsics swing: must be a finite number, got -inf",
        ),
    ];
    for (t, want) in cases {
        let e = text::parse(&t).expect_err(&t).to_string();
        assert!(!e.contains('\n'), "{e}");
        assert!(e.starts_with(want), "{e}\nwanted {want}");
    }
}

#[test]
fn lenses_cirn_cannot_hold_are_refused() {
    let mut lens = argus().intrinsics.to_lens().unwrap();
    lens.skew = 0.5;
    let e = CirnIntrinsics::from_lens(&lens).unwrap_err().to_string();
    assert_eq!(e, "camera.skew = 0.5: CIRN's intrinsics have no skew");
    lens.skew = 0.0;
    lens.distortion.0[6] = 0.01;
    let e = CirnIntrinsics::from_lens(&lens).unwrap_err().to_string();
    assert!(
        e.starts_with(
            "camera.distortion: k4 k5 k6 = 0.0 0.01 0.0: CIRN's lens has no rational terms"
        ),
        "{e}"
    );
}
