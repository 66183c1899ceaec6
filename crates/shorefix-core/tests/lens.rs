//! OpenCV's distortion model against `cv2.projectPoints` / `cv2.undistortPoints`
//! (tests/data/distortion.csv, undistortion.csv).

mod support;

use shorefix_core::{Distortion, Lens};
use support::{assert_near, vectors, Row};

/// Required: ≤ 1e-6 px against OpenCV.
const PX_TOL: f64 = 1e-6;

fn lens(r: &Row) -> Lens {
    let k = ["k1", "k2", "p1", "p2", "k3", "k4", "k5", "k6"].map(|c| r.f(c));
    Lens {
        width: 1920,
        height: 1080,
        fx: r.f("fx"),
        fy: r.f("fy"),
        cx: r.f("cx"),
        cy: r.f("cy"),
        skew: 0.0,
        distortion: Distortion(k),
    }
}

#[test]
fn forward_matches_project_points() {
    for r in &vectors("distortion.csv") {
        let (u, v) = lens(r)
            .project(r.f("x"), r.f("y"))
            .expect("inside the model");
        assert_near(
            &format!("u {} {:?}", r.s("lens"), (r.f("x"), r.f("y"))),
            u,
            r.f("u"),
            PX_TOL,
        );
        assert_near("v", v, r.f("v"), PX_TOL);
    }
}

#[test]
fn inverse_matches_undistort_points() {
    let mut lenses = std::collections::BTreeSet::new();
    for r in &vectors("undistortion.csv") {
        let l = lens(r);
        let und = l
            .undistort(r.f("u"), r.f("v"))
            .unwrap_or_else(|| panic!("no convergence at {:?}", r.0));
        // Compare in pixels: a normalised error times the focal length.
        assert_near(
            &format!("x {} at ({}, {})", r.s("lens"), r.f("u"), r.f("v")),
            und.x * l.fx,
            r.f("x") * l.fx,
            PX_TOL,
        );
        assert_near("y", und.y * l.fy, r.f("y") * l.fy, PX_TOL);
        lenses.insert(r.s("lens").to_owned());
    }
    assert!(lenses.len() >= 5, "expected five lenses, got {lenses:?}");
}

#[test]
fn skew_acts_on_distorted_coordinates() {
    // Intrinsics: u = fx x_d + skew y_d + cx; undistort inverts it exactly.
    let mut l = lens(&vectors("distortion.csv")[0]);
    l.skew = 3.25;
    l.distortion = Distortion([-0.2, 0.05, 0.001, -0.0005, 0.0, 0.0, 0.0, 0.0]);
    for &(u, v) in &[(0.0, 0.0), (1919.0, 1079.0), (500.25, 800.75)] {
        let und = l.undistort(u, v).expect("converges");
        let (u2, v2) = l.project(und.x, und.y).expect("inside");
        assert_near("u", u2, u, 1e-9);
        assert_near("v", v2, v, 1e-9);
    }
    let ((xd, yd), _, _) = l.distortion.apply(0.1, 0.2);
    let (u, _) = l.project(0.1, 0.2).expect("inside");
    assert_near("skew on distorted", u, l.fx * xd + 3.25 * yd + l.cx, 1e-9);
}

#[test]
fn folded_lens_reports_no_convergence() {
    // k1 = -1 folds at r² = 1/3: a pixel past the fold has no inverse.
    let mut l = lens(&vectors("distortion.csv")[0]);
    l.distortion = Distortion([-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let r_max = (1.0f64 / 3.0).sqrt() * (1.0 - 1.0 / 3.0); // the largest distorted radius
    let u = l.cx + l.fx * (r_max * 1.01);
    assert!(l.undistort(u, l.cy).is_none());
}

/// `undistort_scan` (warm starts along a row) meets the same 1e-6 px rule as
/// `undistort`: on each of the OpenCV vector lenses, every pixel of rows
/// across the frame (walked left to right, then with steps that are not one
/// column, then after a pixel the lens cannot undistort) reprojects within
/// 1e-9 px and agrees with the cold `undistort` to 1e-8 px (two answers
/// within 1e-9 px of reprojection differ by that times the inverse lens
/// magnification, up to a few on the strong lenses).
#[test]
fn scan_inverse_meets_the_same_tolerance_as_the_cold_one() {
    let rows = vectors("undistortion.csv");
    let mut seen = std::collections::BTreeSet::new();
    for r in &rows {
        if !seen.insert(r.s("lens").to_owned()) {
            continue;
        }
        let l = lens(r);
        let check = |u: f64, v: f64, got: Option<shorefix_core::lens::Undistorted>| {
            let cold = l.undistort(u, v);
            assert_eq!(got.is_some(), cold.is_some(), "{} ({u}, {v})", r.s("lens"));
            let (Some(g), Some(c)) = (got, cold) else {
                return;
            };
            let (pu, pv) = l.project(g.x, g.y).expect("inside the model");
            assert!(
                (pu - u).abs() < 1e-9 && (pv - v).abs() < 1e-9,
                "{} ({u}, {v}): reprojects to ({pu}, {pv})",
                r.s("lens")
            );
            assert!(
                ((g.x - c.x) * l.fx).abs() < 1e-8 && ((g.y - c.y) * l.fy).abs() < 1e-8,
                "{} ({u}, {v}): scan and cold differ",
                r.s("lens")
            );
        };
        for v in [0.0, 137.0, 539.5, 801.25, 1079.0] {
            let mut hint = shorefix_core::ScanHint::default();
            for i in 0..1920 {
                let u = f64::from(i);
                check(u, v, l.undistort_scan(u, v, &mut hint));
            }
            // Uneven steps and a row change keep to the first-order start.
            let mut hint = shorefix_core::ScanHint::default();
            for (u, v) in [(3.0, v), (5.5, v), (6.5, v + 1.0), (900.0, v), (1919.0, v)] {
                check(u, v, l.undistort_scan(u, v, &mut hint));
            }
            // A pixel that cannot be undistorted resets the hint.
            assert!(l.undistort_scan(f64::NAN, v, &mut hint).is_none());
            check(10.0, v, l.undistort_scan(10.0, v, &mut hint));
        }
    }
    assert!(seen.len() >= 5, "expected five lenses, got {seen:?}");
}
