//! Files this crate writes, read back by OpenCV itself (cv2.FileStorage of
//! target/venv-gen): every number bit for bit.

mod common;

use std::collections::BTreeMap;
use std::process::Command;

use shorefix_core::{Distortion, Lens};
use shorefix_interop::opencv::{self, OpenCvFormat};
use shorefix_interop::{OpenCvCalibration, OpenCvPose};

/// Prints each file's keys as `path key value value …`, numbers in repr
/// (shortest round trip), matrices row-major.
const READER: &str = r#"
import sys, cv2
for path in sys.argv[1:]:
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    if not fs.isOpened():
        sys.exit("cv2 could not open " + path)
    for key in ("image_width", "image_height"):
        print(path, key, repr(float(fs.getNode(key).real())))
    for key in ("camera_matrix", "distortion_coefficients", "rvec", "tvec"):
        node = fs.getNode(key)
        if node.empty():
            continue
        m = node.mat()
        print(path, key, "%dx%d" % m.shape, *[repr(float(x)) for x in m.flatten()])
    fs.release()
"#;

fn calibrations() -> Vec<OpenCvCalibration> {
    let lens = Lens {
        width: 1920,
        height: 1080,
        fx: 2_200.123_456_789_012_3,
        fy: 2201.0,
        cx: 959.5,
        cy: 539.25,
        skew: 0.0,
        distortion: Distortion([-0.12, 0.03, 1e-7, -2.5e-4, 0.0, 0.0, 0.0, 0.0]),
    };
    let mut odd = lens;
    odd.skew = -0.25;
    odd.distortion = Distortion([0.1 + 0.2, -0.0, 5e-324, -1.5e300, 1e-7, 0.42, -0.08, 0.015]);
    let pose = OpenCvPose {
        rvec: [0.1, -0.25, 1.5],
        tvec: [12.5, -1e-300, 1e21],
    };
    vec![
        OpenCvCalibration { lens, pose: None },
        OpenCvCalibration {
            lens: odd,
            pose: Some(pose),
        },
    ]
}

/// What cv2 should read: key → (shape, numbers).
fn expected(c: &OpenCvCalibration) -> BTreeMap<String, Vec<String>> {
    let l = &c.lens;
    let r = |x: f64| format!("{x:?}");
    let k = l.distortion.0;
    let n = if k[5..].iter().all(|x| x.to_bits() == 0) {
        5
    } else {
        8
    };
    let mut m = BTreeMap::new();
    m.insert("image_width".into(), vec![r(f64::from(l.width))]);
    m.insert("image_height".into(), vec![r(f64::from(l.height))]);
    let mut km = vec!["3x3".to_string()];
    km.extend([l.fx, l.skew, l.cx, 0.0, l.fy, l.cy, 0.0, 0.0, 1.0].map(r));
    m.insert("camera_matrix".into(), km);
    let mut d = vec![format!("1x{n}")];
    d.extend(k[..n].iter().map(|&x| r(x)));
    m.insert("distortion_coefficients".into(), d);
    if let Some(p) = c.pose {
        for (name, v) in [("rvec", p.rvec), ("tvec", p.tvec)] {
            let mut e = vec!["3x1".to_string()];
            e.extend(v.map(r));
            m.insert(name.into(), e);
        }
    }
    m
}

#[test]
fn cv2_reads_what_this_crate_writes() {
    let Some(python) = common::venv_python("cv2_reads_what_this_crate_writes") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (i, c) in calibrations().iter().enumerate() {
        for (format, ext) in [(OpenCvFormat::Yaml, "yml"), (OpenCvFormat::Xml, "xml")] {
            let path = dir.path().join(format!("cal{i}.{ext}"));
            opencv::write(&path, c, format).unwrap();
            files.push((path, expected(c)));
        }
    }
    let out = Command::new(&python)
        .arg("-c")
        .arg(READER)
        .args(files.iter().map(|(p, _)| p))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut read: BTreeMap<String, BTreeMap<String, Vec<String>>> = BTreeMap::new();
    for line in stdout.lines() {
        let mut it = line.split(' ');
        let (path, key) = (it.next().unwrap(), it.next().unwrap());
        read.entry(path.into())
            .or_default()
            .insert(key.into(), it.map(String::from).collect());
    }
    for (path, want) in files {
        let got = &read[&path.display().to_string()];
        // Compare as numbers' bits, not text: repr and {:?} may spell the
        // same f64 differently ("1e+21", "1e21").
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            want.keys().collect::<Vec<_>>(),
            "{}",
            path.display()
        );
        for (key, w) in &want {
            let g = &got[key];
            assert_eq!(g.len(), w.len(), "{} {key}: {g:?}", path.display());
            for (a, b) in g.iter().zip(w) {
                if a.contains('x') {
                    assert_eq!(a, b, "{} {key} shape", path.display());
                } else {
                    let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{} {key}: cv2 read {a:?}, wrote {b:?}",
                        path.display()
                    );
                }
            }
        }
    }
}
