//! `.mat` files this crate writes, read back by SciPy (`scipy.io.loadmat`
//! and `whosmat` of target/venv-gen): the variables' names, shapes, class
//! and every double bit for bit; and by this crate's reader (the `matfile`
//! crate), bit for bit.

mod common;

use std::process::Command;

use shorefix_interop::cirn;
use shorefix_interop::{CirnCalibration, CirnExtrinsics, CirnIntrinsics};

/// Prints each file's variables as `path name shape class value value …`,
/// numbers in repr, as MATLAB's loader sees them (no squeezing).
const READER: &str = r#"
import sys, scipy.io
for path in sys.argv[1:]:
    kinds = {name: (shape, cls) for name, shape, cls in scipy.io.whosmat(path)}
    m = scipy.io.loadmat(path, squeeze_me=False, mat_dtype=True)
    for name in sorted(k for k in m if not k.startswith("__")):
        a = m[name]
        shape, cls = kinds[name]
        assert tuple(a.shape) == tuple(shape), (name, a.shape, shape)
        print(path, name, "%dx%d" % a.shape, cls, str(a.dtype),
              *[repr(float(x)) for x in a.flatten()])
"#;

fn calibrations() -> Vec<CirnCalibration> {
    let intrinsics = CirnIntrinsics::from_slice(&[
        1392.0, 1040.0, 696.5, 520.5, 1510.2, 1511.7, -0.21, 0.11, -0.02, 0.0003, -0.0005,
    ])
    .unwrap();
    let odd = CirnIntrinsics::from_slice(&[
        4000.0,
        3000.0,
        2000.25,
        1500.0 + 1e-9,
        3_000.123_456_789_012_3,
        3001.0,
        0.1 + 0.2,
        -0.0,
        5e-324,
        -1.5e-300,
        1e-7,
    ])
    .unwrap();
    let extrinsics =
        CirnExtrinsics::from_slice(&[901_726.695_1, 274_606.1, 12.5, 1.2, 1.3, -0.01]).unwrap();
    vec![
        CirnCalibration {
            intrinsics,
            extrinsics: None,
        },
        CirnCalibration {
            intrinsics: odd,
            extrinsics: Some(extrinsics),
        },
    ]
}

/// What SciPy should read: (name, shape, class, dtype, numbers).
fn expected(c: &CirnCalibration) -> Vec<Vec<String>> {
    let mut v = Vec::new();
    let mut row = |name: &str, values: &[f64]| {
        let mut r = vec![
            name.to_string(),
            format!("1x{}", values.len()),
            "double".into(),
            "float64".into(),
        ];
        r.extend(values.iter().map(|x| format!("{x:?}")));
        v.push(r);
    };
    if let Some(e) = c.extrinsics {
        row("extrinsics", &e.to_array());
    }
    row("intrinsics", &c.intrinsics.to_array());
    v
}

#[test]
fn scipy_reads_the_mat_files_this_crate_writes() {
    let Some(python) = common::venv_python("scipy_reads_the_mat_files_this_crate_writes") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (i, c) in calibrations().iter().enumerate() {
        let path = dir.path().join(format!("cal{i}.mat"));
        cirn::write_mat(&path, c).unwrap();
        files.push((path.display().to_string(), expected(c)));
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
    for (path, want) in files {
        let got: Vec<Vec<&str>> = stdout
            .lines()
            .filter_map(|l| l.strip_prefix(&format!("{path} ")))
            .map(|l| l.split(' ').collect())
            .collect();
        assert_eq!(got.len(), want.len(), "{path}: {stdout}");
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(
                g[..4],
                w[..4].iter().map(String::as_str).collect::<Vec<_>>()[..]
            );
            assert_eq!(g.len(), w.len(), "{path} {}", w[0]);
            // Compare as bits: repr and {:?} may spell a number apart.
            for (a, b) in g[4..].iter().zip(&w[4..]) {
                let (a, b): (f64, f64) = (a.parse().unwrap(), b.parse().unwrap());
                assert_eq!(a.to_bits(), b.to_bits(), "{path} {}: {a:?} {b:?}", w[0]);
            }
        }
    }
}

#[test]
fn the_written_mat_files_read_back_bit_for_bit_and_repeat() {
    for c in calibrations() {
        let bytes = cirn::to_mat(&c).unwrap();
        assert_eq!(bytes, cirn::to_mat(&c).unwrap(), "deterministic");
        let back = cirn::parse_mat(&bytes).unwrap();
        assert_eq!(
            back.intrinsics.to_array().map(f64::to_bits),
            c.intrinsics.to_array().map(f64::to_bits)
        );
        assert_eq!(
            back.extrinsics.map(|e| e.to_array().map(f64::to_bits)),
            c.extrinsics.map(|e| e.to_array().map(f64::to_bits))
        );
    }
}

#[test]
fn a_lens_cirn_cannot_hold_writes_no_mat_file() {
    let dir = tempfile::tempdir().unwrap();
    let mut c = calibrations().remove(0);
    c.intrinsics.fx = -1.0;
    let path = dir.path().join("bad.mat");
    let e = cirn::write_mat(&path, &c).expect_err("refused").to_string();
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.contains("bad.mat"), "{e}");
    assert!(!path.exists());
}
