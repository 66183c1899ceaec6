//! Round trips: a file imported, exported and imported again gives the same
//! numbers bit for bit; a shorefix lens through either format and back is
//! the same lens bit for bit, except where CIRN's 1-pixel shift rounds
//! (docs/interop.md, "Round trips").

mod common;

use common::data;
use shorefix_core::{Distortion, Lens};
use shorefix_interop::cirn::{self, text};
use shorefix_interop::opencv::{self, OpenCvFormat};
use shorefix_interop::{CirnIntrinsics, OpenCvCalibration, OpenCvPose};

/// Every number of a lens, as bits (f64's == has -0 == +0).
fn bits(l: &Lens) -> Vec<u64> {
    let mut v = vec![u64::from(l.width), u64::from(l.height)];
    v.extend([l.fx, l.fy, l.cx, l.cy, l.skew].map(f64::to_bits));
    v.extend(l.distortion.0.map(f64::to_bits));
    v
}

fn same(a: &OpenCvCalibration, b: &OpenCvCalibration, what: &str) {
    assert_eq!(bits(&a.lens), bits(&b.lens), "{what}");
    let pose_bits =
        |p: &Option<OpenCvPose>| p.map(|p| (p.rvec.map(f64::to_bits), p.tvec.map(f64::to_bits)));
    assert_eq!(pose_bits(&a.pose), pose_bits(&b.pose), "{what}");
}

fn through(c: &OpenCvCalibration, format: OpenCvFormat) -> OpenCvCalibration {
    let text = opencv::to_string(c, format).unwrap();
    opencv::parse(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn opencv_files_import_export_import() {
    let dir = tempfile::tempdir().unwrap();
    for case in ["k4", "k5", "k5col", "k8", "k12", "k14"] {
        for ext in ["yaml", "xml"] {
            let first = opencv::read(&data(&format!("opencv_{case}.{ext}"))).unwrap();
            for format in [OpenCvFormat::Yaml, OpenCvFormat::Xml] {
                same(
                    &first,
                    &through(&first, format),
                    &format!("{case}.{ext} via {format:?}"),
                );
                let out = dir.path().join(format!("{case}-{ext}.out"));
                opencv::write(&out, &first, format).unwrap();
                same(
                    &first,
                    &opencv::read(&out).unwrap(),
                    &format!("{case}.{ext} file"),
                );
            }
        }
    }
}

/// Lenses with every field set, odd values included: -0, subnormal, huge,
/// 0.1 + 0.2, skew, the rational terms.
fn lenses() -> Vec<Lens> {
    let base = Lens {
        width: 4000,
        height: 3000,
        fx: 3_123.456_789_012_345,
        fy: 3120.1 + 1e-9,
        cx: 1999.5,
        cy: 1_499.123_456_789,
        skew: 0.0,
        distortion: Distortion([-0.1234, 0.056_78, 1.5e-4, -2.5e-4, 0.0, 0.0, 0.0, 0.0]),
    };
    let mut odd = base;
    odd.skew = -0.25;
    odd.distortion = Distortion([0.1 + 0.2, -0.0, 5e-324, -1.5e300, 1e-7, 0.42, -0.08, 0.015]);
    let mut neg_k6 = base;
    neg_k6.distortion.0[7] = -0.0;
    let mut neg_k3 = base;
    neg_k3.distortion.0[4] = -0.0;
    vec![base, odd, neg_k6, neg_k3]
}

#[test]
fn shorefix_lens_through_opencv_and_back() {
    let pose = Some(OpenCvPose {
        rvec: [0.1 + 0.2, -1e-300, 3.0],
        tvec: [-0.0, 123_456.789, 1e21],
    });
    for lens in lenses() {
        for p in [None, pose] {
            let c = OpenCvCalibration { lens, pose: p };
            for format in [OpenCvFormat::Yaml, OpenCvFormat::Xml] {
                same(
                    &c,
                    &through(&c, format),
                    &format!("{lens:?} via {format:?}"),
                );
            }
        }
    }
}

#[test]
fn writing_refuses_an_invalid_lens() {
    let mut lens = lenses()[0];
    lens.fy = f64::NAN;
    let c = OpenCvCalibration { lens, pose: None };
    let e = opencv::to_string(&c, OpenCvFormat::Yaml)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "camera_matrix[1][1] (camera.fy): must be a finite number"
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cam.yml");
    let e = opencv::write(&out, &c, OpenCvFormat::Yaml)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with(&out.display().to_string()), "{e}");
    assert!(!out.exists(), "no file is left behind");
}

#[test]
fn cirn_files_import_export_import() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "cirn_calibration.mat",
        "cirn_intrinsics_column.mat",
        "cirn_calibration.txt",
    ] {
        let first = cirn::read(&data(name)).unwrap();
        let t = text::to_string(&first).unwrap();
        let again = text::parse(&t).unwrap();
        assert_eq!(
            first.intrinsics.to_array().map(f64::to_bits),
            again.intrinsics.to_array().map(f64::to_bits),
            "{name}"
        );
        assert_eq!(
            first.extrinsics.map(|e| e.to_array().map(f64::to_bits)),
            again.extrinsics.map(|e| e.to_array().map(f64::to_bits)),
            "{name}"
        );
        let out = dir.path().join("out.txt");
        cirn::write_text(&out, &first).unwrap();
        assert_eq!(cirn::read(&out).unwrap(), first, "{name}");
    }
}

#[test]
fn shorefix_lens_through_cirn_and_back() {
    for lens in lenses() {
        // CIRN has no skew and no k4..k6: only lenses whose are +0 come
        // back bit for bit (a −0 k6 comes back +0).
        if lens.skew.to_bits() != 0 || lens.distortion.0[5..].iter().any(|k| k.to_bits() != 0) {
            continue;
        }
        let i = CirnIntrinsics::from_lens(&lens).unwrap();
        assert_eq!(bits(&i.to_lens().unwrap()), bits(&lens));
        assert_eq!((i.c0u, i.c0v), (lens.cx + 1.0, lens.cy + 1.0));
    }
    // CIRN → shorefix → CIRN: c0U − 1 is exact for c0U in [0.5, 2^53].
    let argus = cirn::read(&data("cirn_calibration.mat"))
        .unwrap()
        .intrinsics;
    for c0u in [0.5, 0.75, 1.0, 1.1, 696.5, 1_024.000_000_000_000_2, 3.3e15] {
        let mut i = argus;
        i.c0u = c0u;
        let back = CirnIntrinsics::from_lens(&i.to_lens().unwrap()).unwrap();
        assert_eq!(back.c0u.to_bits(), c0u.to_bits(), "c0U = {c0u:?}");
    }
}

#[test]
fn where_the_pixel_shift_rounds() {
    // cx < 0.5 with bits below 2^-53: cx + 1 rounds.
    let mut lens = lenses()[0];
    lens.cx = 0.1;
    let i = CirnIntrinsics::from_lens(&lens).unwrap();
    assert_ne!(i.to_lens().unwrap().cx, 0.1);
    // cx + 1 carrying into the next power of two with cx's last bit set.
    lens.cx = 1023.0 + 2f64.powi(-43);
    let i = CirnIntrinsics::from_lens(&lens).unwrap();
    assert_eq!(i.c0u, 1024.0);
    assert_eq!(i.to_lens().unwrap().cx, 1023.0);
    // c0U below 0.5: c0U − 1 rounds.
    let mut c = cirn::read(&data("cirn_calibration.mat"))
        .unwrap()
        .intrinsics;
    c.c0u = 0.1;
    let back = CirnIntrinsics::from_lens(&c.to_lens().unwrap()).unwrap();
    assert_ne!(back.c0u, 0.1);
}
