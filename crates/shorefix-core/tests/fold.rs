//! Lenses whose radial mapping folds: r_d(r) = r (1 + k1 r² + k2 r⁴ + k3 r⁶)
//! / (1 + k4 r² + k5 r⁴ + k6 r⁶) rises from the optical axis to a first
//! turning point r_f and falls (or turns again) beyond. The inverse must stay
//! on the branch 0 ≤ r < r_f that holds the image centre: a pixel whose
//! distorted radius is beyond r_d(r_f) has no preimage there and is
//! `no_convergence` on every path (`locate`, a row walk with `locate_near`,
//! four rows with `locate_lanes`), and `project` of a point past r_f claims
//! no pixel.
//!
//! The reference is written here, apart from the core: r_f by scanning
//! dr_d/dr (its derivative in r, by hand) and bisecting the first sign
//! change; a pixel's r by bisection of r_d(r) = r_d on [0, r_f]; the point
//! on the plane 100 m under a camera looking straight down is then
//! (east, north) = 100 m · (x, −y) (camera x east, y south).

use shorefix_core::{
    Attitude, Camera, CameraConfig, Distortion, Ellipsoid, Geodetic, Lens, LocateError, Pose,
    ProjectError, ScanHint, SurfaceConfig, SurfaceModel, LANES,
};

/// A test lens: a name, OpenCV coefficients, fx = fy, and how many turning
/// points r_d(r) has on r < 3 (checked against the reference's scan).
struct Case {
    name: &'static str,
    k: [f64; 8],
    f: f64,
    turns: usize,
    /// Whether the fold's image circle cuts the 2000 × 1000 frame.
    fold_in_frame: bool,
}

/// k1 k2 k3 for H(s) = 1 + 3 k1 s + 5 k2 s² + 7 k3 s³ = (1 − s/a)(1 − s/b)(1 − s/c)
/// (H is dr_d/dr with s = r²): three turning points, at r² = a, b, c.
fn three_turns(a: f64, b: f64, c: f64) -> [f64; 8] {
    let e1 = 1.0 / a + 1.0 / b + 1.0 / c;
    let e2 = 1.0 / (a * b) + 1.0 / (a * c) + 1.0 / (b * c);
    let e3 = 1.0 / (a * b * c);
    [-e1 / 3.0, e2 / 5.0, 0.0, 0.0, -e3 / 7.0, 0.0, 0.0, 0.0]
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "one turn (k1 only)",
            k: [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            f: 1500.0,
            turns: 1,
            fold_in_frame: true,
        },
        Case {
            name: "two turns (the review's fold3)",
            k: [-1.0, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            f: 2000.0,
            turns: 2,
            fold_in_frame: true,
        },
        Case {
            name: "three turns",
            k: three_turns(0.31, 0.62, 1.07),
            f: 2000.0,
            turns: 3,
            fold_in_frame: true,
        },
        Case {
            name: "rational, two turns",
            k: [-0.62, 0.07, 0.0, 0.0, 0.0, 0.21, 0.0, 0.0],
            f: 1700.0,
            turns: 2,
            fold_in_frame: true,
        },
        Case {
            name: "rational, its pole before any turn",
            k: [-0.3, 0.0, 0.0, 0.0, 0.0, -1.5, 0.0, 0.0],
            f: 2000.0,
            turns: 0,
            fold_in_frame: false,
        },
        Case {
            name: "fold outside the frame",
            k: [-0.21, 0.0, 0.0, 0.0, -0.05, 0.0, 0.0, 0.0],
            f: 2000.0,
            turns: 1,
            fold_in_frame: false,
        },
    ]
}

const W: u32 = 2000;
const H: u32 = 1000;
const CAMERA_H_M: f64 = 100.0;

fn config(c: &Case, model: SurfaceModel) -> CameraConfig {
    CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: W,
            height: H,
            fx: c.f,
            fy: c.f,
            cx: 999.5,
            cy: 499.5,
            skew: 0.0,
            distortion: Distortion(c.k),
        },
        pose: Pose {
            camera: Geodetic::new(54.0, 18.0, CAMERA_H_M),
            attitude: Attitude::Explicit {
                yaw_deg: 0.0,
                pitch_deg: -90.0,
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            model,
            height_m: Some(0.0),
            ..SurfaceConfig::default()
        },
    }
}

/// r_d(r), written in r.
fn rd(k: &[f64; 8], r: f64) -> f64 {
    let [k1, k2, _, _, k3, k4, k5, k6] = *k;
    let (r2, r4, r6) = (r * r, r.powi(4), r.powi(6));
    r * (1.0 + k1 * r2 + k2 * r4 + k3 * r6) / (1.0 + k4 * r2 + k5 * r4 + k6 * r6)
}

/// dr_d/dr by the quotient rule in r.
fn drd(k: &[f64; 8], r: f64) -> f64 {
    let [k1, k2, _, _, k3, k4, k5, k6] = *k;
    let n = r + k1 * r.powi(3) + k2 * r.powi(5) + k3 * r.powi(7);
    let dn = 1.0 + 3.0 * k1 * r * r + 5.0 * k2 * r.powi(4) + 7.0 * k3 * r.powi(6);
    let d = 1.0 + k4 * r * r + k5 * r.powi(4) + k6 * r.powi(6);
    let dd = 2.0 * k4 * r + 4.0 * k5 * r.powi(3) + 6.0 * k6 * r.powi(5);
    (dn * d - n * dd) / (d * d)
}

fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo) > 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == flo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The sign changes of dr_d/dr on (0, 3), by a scan of 30 000 steps and
/// bisection.
fn turns(k: &[f64; 8]) -> Vec<f64> {
    let step = 1e-4;
    let mut out = Vec::new();
    let mut prev = drd(k, 0.0);
    for i in 1..=30_000 {
        let r = step * f64::from(i);
        let g = drd(k, r);
        if (g > 0.0) != (prev > 0.0) {
            out.push(bisect(r - step, r, |t| drd(k, t)));
        }
        prev = g;
    }
    out
}

/// The reference undistorted (x, y) of pixel (u, v), or `None` when its
/// distorted radius is beyond the first fold's.
fn reference(c: &Case, r_fold: f64, u: f64, v: f64) -> Option<(f64, f64)> {
    let (xd, yd) = ((u - 999.5) / c.f, (v - 499.5) / c.f);
    let r_d = xd.hypot(yd);
    if r_d == 0.0 {
        return Some((0.0, 0.0));
    }
    if r_d >= rd(&c.k, r_fold) {
        return None;
    }
    let r = bisect(0.0, r_fold, |t| rd(&c.k, t) - r_d);
    Some((xd * r / r_d, yd * r / r_d))
}

/// Every 9th pixel of every 9th row, and the last row and column.
fn grid() -> Vec<(f64, f64)> {
    let axis = |n: u32| {
        let mut a: Vec<u32> = (0..n).step_by(9).collect();
        a.push(n - 1);
        a
    };
    let mut out = Vec::new();
    for &j in &axis(H) {
        for &i in &axis(W) {
            out.push((f64::from(i), f64::from(j)));
        }
    }
    out
}

/// The end of the branch: the first turning point, or the rational
/// denominator's first zero (by a scan and bisection) when that comes first.
fn r_fold(c: &Case) -> f64 {
    let t = turns(&c.k);
    assert_eq!(t.len(), c.turns, "{}: turning points {t:?}", c.name);
    let [.., k4, k5, k6] = c.k;
    let den = |r: f64| 1.0 + k4 * r * r + k5 * r.powi(4) + k6 * r.powi(6);
    let pole = (1..=30_000)
        .map(|i| 1e-4 * f64::from(i))
        .find(|&r| den(r) <= 0.0)
        .map(|r| bisect(r - 1e-4, r, den));
    match (t.first(), pole) {
        (Some(&f), Some(p)) => f.min(p),
        (Some(&f), None) => f,
        (None, Some(p)) => p,
        (None, None) => f64::INFINITY,
    }
}

/// `locate` on the plane against the reference: every grid pixel agrees to
/// 1 mm, or both say there is no preimage; the folding lenses have both kinds.
#[test]
fn locate_matches_the_bisection_reference() {
    for c in cases() {
        let rf = r_fold(&c);
        let cam = Camera::new(&config(&c, SurfaceModel::Plane)).expect("valid camera");
        let branch = cam.branch();
        assert!(
            (branch.r2_max.sqrt() - rf).abs() <= 1e-9 * rf || branch.r2_max == rf * rf,
            "{}: branch radius {} vs the scan's {rf}",
            c.name,
            branch.r2_max.sqrt()
        );
        let (mut ok, mut none, mut worst) = (0, 0, 0.0f64);
        for (u, v) in grid() {
            let want = reference(&c, rf, u, v);
            match (cam.locate(u, v), want) {
                (Ok(fix), Some((x, y))) => {
                    let (e, n) = (CAMERA_H_M * x, -CAMERA_H_M * y);
                    let err = (fix.east_m - e).hypot(fix.north_m - n);
                    assert!(
                        err <= 1e-3,
                        "{}: ({u}, {v}) at ({}, {}), reference ({e}, {n}): {err} m",
                        c.name,
                        fix.east_m,
                        fix.north_m
                    );
                    worst = worst.max(err);
                    ok += 1;
                }
                (Err(LocateError::NoConvergence), None) => none += 1,
                (got, want) => panic!(
                    "{}: ({u}, {v}): locate {got:?}, reference {want:?} (r_d {} of the fold's {})",
                    c.name,
                    ((u - 999.5) / c.f).hypot((v - 499.5) / c.f),
                    rd(&c.k, rf)
                ),
            }
        }
        eprintln!(
            "{}: {ok} located (worst {worst:.1e} m), {none} beyond the fold",
            c.name
        );
        assert!(ok > 0, "{}: nothing located", c.name);
        assert_eq!(
            none > 0,
            c.fold_in_frame,
            "{}: {none} beyond the fold",
            c.name
        );
    }
}

/// The row walk (`locate_near`) and the four-row lane walk
/// (`locate_lanes`, on the ellipsoid where it has its own path) give
/// `locate`'s answer at every pixel of their rows, or its status.
#[test]
fn row_and_lane_walks_are_locate() {
    for c in cases() {
        for model in [SurfaceModel::Plane, SurfaceModel::Ellipsoid] {
            let cam = Camera::new(&config(&c, model)).expect("valid camera");
            for j0 in (0..H - LANES as u32).step_by(97) {
                let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j0) + k as f64);
                let mut lane_hints = [ScanHint::default(); LANES];
                let mut row_hint = ScanHint::default();
                for i in 0..W {
                    let u = f64::from(i);
                    let lanes = cam.locate_lanes([u; LANES], v, &mut lane_hints);
                    let row = cam.locate_near(u, v[0], &mut row_hint);
                    for (k, got) in lanes.iter().chain([&row]).enumerate() {
                        let vk = v[k % LANES];
                        let want = cam.locate(u, vk);
                        match (got, &want) {
                            (Ok(a), Ok(b)) => {
                                let err = (a.east_m - b.east_m).hypot(a.north_m - b.north_m);
                                assert!(
                                    err <= 1e-3,
                                    "{} {model:?}: ({u}, {vk}) path {k}: {err} m",
                                    c.name
                                );
                            }
                            (Err(a), Err(b)) => {
                                assert_eq!(a, b, "{} {model:?}: ({u}, {vk}) path {k}", c.name)
                            }
                            _ => panic!(
                                "{} {model:?}: ({u}, {vk}) path {k}: {got:?} vs locate {want:?}",
                                c.name
                            ),
                        }
                    }
                }
            }
        }
    }
}

/// `project` of a point on the plane whose undistorted radius is past the
/// fold claims no pixel (`outside_image`); one just inside gets its pixel
/// back, where `locate` finds the point again.
#[test]
fn project_past_the_fold_is_outside_the_image() {
    for c in cases().iter().filter(|c| c.fold_in_frame) {
        let rf = r_fold(c);
        let cam = Camera::new(&config(c, SurfaceModel::Plane)).expect("valid camera");
        let frame = *cam.frame();
        for (r, bearing) in [
            (0.97 * rf, 0.3),
            (1.03 * rf, 0.3),
            (1.2 * rf, 2.0),
            (0.9 * rf, 3.5),
        ] {
            let (x, y) = (r * f64::cos(bearing), r * f64::sin(bearing));
            let p = frame.to_ecef(shorefix_core::DVec3::new(
                CAMERA_H_M * x,
                -CAMERA_H_M * y,
                0.0,
            ));
            let g = cam.ellipsoid().to_geodetic(p);
            let got = cam.project(g.lat_deg, g.lon_deg, g.h_m);
            if r < rf {
                let px = got.unwrap_or_else(|e| panic!("{}: r {r}: {e:?}", c.name));
                let fix = cam.locate(px.u, px.v).expect("located");
                let err = (fix.east_m - CAMERA_H_M * x).hypot(fix.north_m + CAMERA_H_M * y);
                assert!(err < 1e-3, "{}: r {r}: round trip {err} m", c.name);
            } else {
                assert!(
                    matches!(got, Err(ProjectError::OutsideImage { .. })),
                    "{}: r {r} past the fold {rf}: {got:?}",
                    c.name
                );
            }
        }
    }
}

/// With tangential terms (p1, p2) the branch is the radial part's disc:
/// every located pixel's undistorted point lies on it and reprojects to the
/// pixel, pixels far past the fold's image have no point, and the row and
/// lane walks give `locate`'s answer or its status at every pixel.
#[test]
fn tangential_terms_keep_to_the_branch() {
    let c = Case {
        name: "two turns, tangential",
        k: [-1.0, 0.4, 0.0021, -0.0013, 0.0, 0.0, 0.0, 0.0],
        f: 2000.0,
        turns: 2,
        fold_in_frame: true,
    };
    for model in [SurfaceModel::Plane, SurfaceModel::Ellipsoid] {
        let cam = Camera::new(&config(&c, model)).expect("valid camera");
        let branch = *cam.branch();
        let lens = *cam.lens();
        let (mut ok, mut none) = (0, 0);
        for (u, v) in grid() {
            match (cam.undistort(u, v), cam.locate(u, v)) {
                (Some(und), Ok(_)) => {
                    assert!(
                        branch.contains(und.x, und.y),
                        "({u}, {v}): {und:?} off the branch"
                    );
                    let (pu, pv) = lens.project(und.x, und.y).expect("forward");
                    assert!((pu - u).abs() < 1e-8 && (pv - v).abs() < 1e-8, "({u}, {v})");
                    ok += 1;
                }
                (None, Err(LocateError::NoConvergence)) => {
                    let (xd, yd) = ((u - 999.5) / c.f, (v - 499.5) / c.f);
                    assert!(
                        xd * xd + yd * yd > 0.98 * branch.rd2_max,
                        "({u}, {v}) inside the fold's image has no point"
                    );
                    none += 1;
                }
                other => panic!("({u}, {v}): {other:?}"),
            }
        }
        assert!(ok > 0 && none > 0, "{model:?}: {ok} located, {none} not");
        let (mut mismatched, mut compared) = (0, 0);
        for j0 in (0..H - LANES as u32).step_by(61) {
            let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j0) + k as f64);
            let mut lane_hints = [ScanHint::default(); LANES];
            let mut row_hint = ScanHint::default();
            for i in 0..W {
                let u = f64::from(i);
                let lanes = cam.locate_lanes([u; LANES], v, &mut lane_hints);
                let row = cam.locate_near(u, v[0], &mut row_hint);
                for (k, got) in lanes.iter().chain([&row]).enumerate() {
                    let want = cam.locate(u, v[k % LANES]);
                    compared += 1;
                    match (got, &want) {
                        (Ok(a), Ok(b)) => {
                            let err = (a.east_m - b.east_m).hypot(a.north_m - b.north_m);
                            assert!(err <= 1e-3, "({u}, {}) path {k}: {err} m", v[k % LANES]);
                        }
                        (Err(a), Err(b)) if a == b => {}
                        _ => {
                            mismatched += 1;
                            eprintln!("({u}, {}) path {k}: {got:?} vs {want:?}", v[k % LANES]);
                        }
                    }
                }
            }
        }
        eprintln!("{model:?}: {ok} located, {none} not; walks: {mismatched} of {compared} differ");
        assert_eq!(mismatched, 0, "{model:?}");
    }
}
