//! What each fuzz target checks of one input. Every function returns quietly
//! for an input that is correctly refused and panics (a finding) where the
//! library panics, aborts, allocates without bound, or breaks a property
//! stated in its docs. The same file is compiled into the stable replay test
//! of `tests/data/fuzz/` (`crates/shorefix-lut/tests/fuzz_regressions.rs`).

use shorefix_core::calibrate::{check_coincident, CalibrateError, PointKey, COINCIDENT_M};
use shorefix_core::calibrate::{ControlPoint, HorizonPoint, COINCIDENT_PX};
use shorefix_core::{Camera, Ellipsoid};

/// The camera file as text: parsing (with its `[uncertainty]` table), the
/// validation, and for a valid camera what `shorefix calibrate` relies on —
/// `to_toml` writes a file that loads as a valid camera and that writes
/// itself back to the same text — and `locate`/`project` at the image's
/// centre and corners: an error or finite numbers, never a panic.
pub fn camera(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let sigmas = shorefix_config::uncertainty(text).ok().flatten();
    let Ok(parsed) = shorefix_config::parse_file(text, None) else {
        return;
    };
    let Ok(cam) = Camera::new(&parsed.config) else {
        return;
    };
    let written = shorefix_config::to_toml(cam.config(), sigmas.as_ref(), "fuzz");
    let again = match shorefix_config::load_str(&written) {
        Ok(c) => c,
        Err(e) => panic!("to_toml of a valid camera does not load: {e}\n{written}"),
    };
    let rewritten = shorefix_config::to_toml(again.config(), sigmas.as_ref(), "fuzz");
    assert_eq!(written, rewritten, "to_toml ∘ parse is not the identity");
    let (w, h) = (f64::from(cam.lens().width), f64::from(cam.lens().height));
    for (u, v) in [
        (0.5 * (w - 1.0), 0.5 * (h - 1.0)),
        (0.0, 0.0),
        (w - 1.0, h - 1.0),
        (0.0, h - 1.0),
    ] {
        if let Ok(f) = cam.locate(u, v) {
            assert!(
                f.lat_deg.is_finite() && f.lat_deg.abs() <= 90.0 && f.lon_deg.is_finite(),
                "locate({u}, {v}) = {f:?}"
            );
            if let Ok(px) = cam.project(f.lat_deg, f.lon_deg, f.h_m) {
                assert!(px.u.is_finite() && px.v.is_finite(), "project: {px:?}");
            }
        }
    }
}

/// The points file as text: a parsed file has one row number per point,
/// finite numbers, |lat| ≤ 90 and σ > 0; the calibration's coincidence check
/// on it equals the pairwise loop (for up to 256 points; more are only run).
pub fn points(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(pts) = shorefix_config::parse_points(text) else {
        return;
    };
    assert_eq!(pts.control.len(), pts.control_rows.len());
    assert_eq!(pts.horizon.len(), pts.horizon_rows.len());
    let sigma_ok = |s: Option<f64>| s.is_none_or(|s| s.is_finite() && s > 0.0);
    for cp in &pts.control {
        let g = cp.point;
        assert!(
            [cp.u, cp.v, g.lat_deg, g.lon_deg, g.h_m]
                .iter()
                .all(|x| x.is_finite())
                && g.lat_deg.abs() <= 90.0
                && sigma_ok(cp.sigma_px),
            "{cp:?}"
        );
    }
    for hp in &pts.horizon {
        assert!(
            hp.u.is_finite() && hp.v.is_finite() && sigma_ok(hp.sigma_px),
            "{hp:?}"
        );
    }
    let ell = Ellipsoid::WGS84;
    let mut scratch = vec![PointKey::default(); pts.control.len() + pts.horizon.len()];
    let fast = check_coincident(&ell, &pts.control, &pts.horizon, &mut scratch);
    if pts.control.len() + pts.horizon.len() <= 256 {
        assert_eq!(fast, pairwise(&ell, &pts.control, &pts.horizon));
    }
}

/// The coincidence check as a pairwise loop: the reference.
fn pairwise(
    ell: &Ellipsoid,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
) -> Result<(), CalibrateError> {
    for (i, a) in points.iter().enumerate() {
        for (j, b) in points.iter().enumerate().skip(i + 1) {
            if (ell.to_ecef(a.point) - ell.to_ecef(b.point)).length() < COINCIDENT_M {
                return Err(CalibrateError::CoincidentPoints {
                    first: i,
                    second: j,
                });
            }
        }
    }
    for (i, a) in horizon.iter().enumerate() {
        for (j, b) in horizon.iter().enumerate().skip(i + 1) {
            let (du, dv) = (a.u - b.u, a.v - b.v);
            if (du * du + dv * dv).sqrt() < COINCIDENT_PX {
                return Err(CalibrateError::CoincidentPoints {
                    first: points.len() + i,
                    second: points.len() + j,
                });
            }
        }
    }
    Ok(())
}

/// A lookup map file's bytes: `Lut::from_bytes` (every check of
/// `Lut::open`), and on a map it accepts, samples at the corners, the centre
/// and between pixels, plain and (for a layered map) between its levels: an
/// error or a finite position with |lat| ≤ 90, never a panic.
pub fn lut_open(data: &[u8]) {
    let Ok(lut) = shorefix_lut::Lut::from_bytes(data) else {
        return;
    };
    let (w, h) = (f64::from(lut.width()), f64::from(lut.height()));
    let spots = [
        (0.0, 0.0),
        (w - 1.0, h - 1.0),
        (0.5 * (w - 1.0), 0.5 * (h - 1.0)),
        (0.37 * w, 0.61 * h),
        (-0.5, 0.0),
        (w, h),
    ];
    let levels = lut.levels();
    for (u, v) in spots {
        if let Ok(s) = lut.sample(u, v) {
            assert!(
                s.lat_deg.is_finite() && s.lat_deg.abs() <= 90.0 && s.lon_deg.is_finite(),
                "sample({u}, {v}) = {s:?}"
            );
        }
        if let [first, .., last] = levels.as_slice() {
            let level = 0.5 * (first.level + last.level);
            if let Ok(s) = lut.sample_at_level(u, v, level) {
                assert!(
                    s.lat_deg.is_finite() && s.lat_deg.abs() <= 90.0,
                    "sample_at_level({u}, {v}, {level}) = {s:?}"
                );
            }
        }
    }
}
