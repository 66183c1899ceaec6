//! The calibration's coincidence check (`check_coincident`, sorted grid
//! cells) against the pairwise loop it replaced, kept here as the reference;
//! pairs at the tolerance's edge along every axis; and sets of 200 000 points,
//! which the pairwise loop would take hours over.

mod support;

use proptest::prelude::*;

use shorefix_core::calibrate::*;
use shorefix_core::*;

/// The pairwise check the calibration used before: every pair, control points
/// first, the first (i, j) in loop order.
fn pairwise(
    ell: &Ellipsoid,
    points: &[ControlPoint],
    horizon: &[HorizonPoint],
) -> Result<(), CalibrateError> {
    let ecef = |cp: &ControlPoint| ell.to_ecef(cp.point);
    for (i, a) in points.iter().enumerate() {
        for (j, b) in points.iter().enumerate().skip(i + 1) {
            if (ecef(a) - ecef(b)).length() < COINCIDENT_M {
                return Err(CalibrateError::CoincidentPoints {
                    first: i,
                    second: j,
                });
            }
        }
    }
    let base = points.len();
    for (i, a) in horizon.iter().enumerate() {
        for (j, b) in horizon.iter().enumerate().skip(i + 1) {
            let (du, dv) = (a.u - b.u, a.v - b.v);
            if (du * du + dv * dv).sqrt() < COINCIDENT_PX {
                return Err(CalibrateError::CoincidentPoints {
                    first: base + i,
                    second: base + j,
                });
            }
        }
    }
    Ok(())
}

fn fast(points: &[ControlPoint], horizon: &[HorizonPoint]) -> Result<(), CalibrateError> {
    let mut scratch = vec![PointKey::default(); points.len() + horizon.len()];
    check_coincident(&Ellipsoid::WGS84, points, horizon, &mut scratch)
}

/// A sea point off Gdynia, ECEF metres.
fn base() -> DVec3 {
    Ellipsoid::WGS84.to_ecef(Geodetic::new(54.5412, 18.5817, 31.4))
}

/// The control point at ECEF `p` (its pixel is not looked at).
fn at(p: DVec3) -> ControlPoint {
    ControlPoint {
        u: 100.0,
        v: 200.0,
        point: Ellipsoid::WGS84.to_geodetic(p),
        sigma_px: None,
    }
}

fn hp(u: f64, v: f64) -> HorizonPoint {
    HorizonPoint {
        u,
        v,
        sigma_px: None,
    }
}

#[test]
fn control_points_at_the_tolerance_along_every_axis() {
    // One millimetre less or more by 1e-4 of it: far above the geodetic round
    // trip's ~1e-9 m, so the distance the check sees is on the intended side.
    let b = base();
    let axes = [
        DVec3::X,
        DVec3::Y,
        DVec3::Z,
        DVec3::new(1.0, 1.0, 1.0).normalize(),
    ];
    for axis in axes {
        for sign in [1.0, -1.0] {
            for (factor, coincide) in [(1.0 - 1e-4, true), (1.0 + 1e-4, false)] {
                let d = axis * (sign * factor * COINCIDENT_M);
                let far = at(b + DVec3::new(5.0, 0.0, 0.0));
                let cps = [far, at(b), at(b + d)];
                let got = fast(&cps, &[]);
                assert_eq!(got, pairwise(&Ellipsoid::WGS84, &cps, &[]));
                let want = if coincide {
                    Err(CalibrateError::CoincidentPoints {
                        first: 1,
                        second: 2,
                    })
                } else {
                    Ok(())
                };
                assert_eq!(got, want, "axis {axis:?} sign {sign} factor {factor}");
            }
        }
    }
}

#[test]
fn horizon_points_at_the_tolerance_along_every_axis() {
    let cps = [at(base())];
    // Around pixel zero too, where the cells either side of 0 merge.
    for (u0, v0) in [(812.25, 431.5), (0.0, 0.0), (-0.0004, 0.0007)] {
        for (du, dv) in [(1.0, 0.0), (0.0, 1.0), (0.6, 0.8)] {
            for sign in [1.0, -1.0] {
                for (factor, coincide) in [(1.0 - 1e-6, true), (1.0 + 1e-6, false)] {
                    let t = sign * factor * COINCIDENT_PX;
                    let hps = [hp(5.0, 5.0), hp(u0, v0), hp(u0 + du * t, v0 + dv * t)];
                    let got = fast(&cps, &hps);
                    assert_eq!(got, pairwise(&Ellipsoid::WGS84, &cps, &hps));
                    let want = if coincide {
                        Err(CalibrateError::CoincidentPoints {
                            first: 2,
                            second: 3,
                        })
                    } else {
                        Ok(())
                    };
                    assert_eq!(got, want, "at ({u0}, {v0}) along ({du}, {dv}) × {t}");
                }
            }
        }
    }
}

#[test]
fn the_pair_reported_is_the_pairwise_loops_first() {
    let b = base();
    let p = |x: f64| at(b + DVec3::new(x, 0.0, 0.0));
    // Q (1) and Q' (3) pair up before P' (4) closes P (0) in index order of
    // the second point, but the loop over i meets P's pair first.
    let cps = [p(0.0), p(10.0), p(20.0), p(10.0002), p(0.0003)];
    assert_eq!(
        fast(&cps, &[]),
        Err(CalibrateError::CoincidentPoints {
            first: 0,
            second: 4
        })
    );
    // Two partners of P: the smaller index.
    let cps = [p(0.0), p(10.0), p(0.0009), p(30.0), p(0.0001)];
    assert_eq!(
        fast(&cps, &[]),
        Err(CalibrateError::CoincidentPoints {
            first: 0,
            second: 2
        })
    );
    // Control points are checked before horizon points.
    let hps = [hp(1.0, 1.0), hp(1.0, 1.0)];
    assert_eq!(
        fast(&[p(0.0), p(0.0)], &hps),
        Err(CalibrateError::CoincidentPoints {
            first: 0,
            second: 1
        })
    );
    assert_eq!(
        fast(&[p(0.0), p(1.0)], &hps),
        Err(CalibrateError::CoincidentPoints {
            first: 2,
            second: 3
        })
    );
}

#[test]
fn scratch_too_short() {
    let cps = [at(base()), at(base() + DVec3::X)];
    let mut scratch = [PointKey::default(); 2];
    let e = check_coincident(&Ellipsoid::WGS84, &cps, &[hp(1.0, 2.0)], &mut scratch);
    assert_eq!(e, Err(CalibrateError::ScratchLength { needed: 3 }));
}

/// Offsets on a 0.5 mm lattice (pairs at 0.5, 0.71, 0.87, 1.0 mm…), jittered by
/// up to 2 µm so the 1 mm pairs fall either side of the tolerance, over a box
/// wider than the 2 mm cells.
fn lattice() -> impl Strategy<Value = Vec<(i32, i32, i32, f64, f64, f64)>> {
    prop::collection::vec(
        (
            -4i32..4,
            -4i32..4,
            -4i32..4,
            -1.0f64..1.0,
            -1.0f64..1.0,
            -1.0f64..1.0,
        ),
        0..24,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn sorted_check_equals_the_pairwise_loop(
        control in lattice(),
        horizon in lattice(),
        centre in (-1.0f64..1.0, -1.0f64..1.0),
    ) {
        let step = 0.5e-3;
        let jitter = 2e-6;
        // Any sea point within ~100 km: the cells' phase varies with it.
        let origin = Ellipsoid::WGS84.to_ecef(Geodetic::new(
            54.5 + centre.0,
            18.5 + centre.1,
            31.4,
        ));
        let cps: Vec<ControlPoint> = control
            .iter()
            .map(|&(i, j, k, a, b, c)| {
                let o = DVec3::new(
                    f64::from(i) * step + a * jitter,
                    f64::from(j) * step + b * jitter,
                    f64::from(k) * step + c * jitter,
                );
                at(origin + o)
            })
            .collect();
        // Pixels around 0 and around (1000.3, 600.7).
        let hps: Vec<HorizonPoint> = horizon
            .iter()
            .map(|&(i, j, k, a, b, _)| {
                let far = if k >= 0 { (1000.3, 600.7) } else { (0.0, 0.0) };
                hp(
                    far.0 + f64::from(i) * step + a * jitter,
                    far.1 + f64::from(j) * step + b * jitter,
                )
            })
            .collect();
        prop_assert_eq!(fast(&cps, &hps), pairwise(&Ellipsoid::WGS84, &cps, &hps));
        // Without the control points, the horizon check alone.
        prop_assert_eq!(fast(&[], &hps), pairwise(&Ellipsoid::WGS84, &[], &hps));
    }
}

/// `n` control points on a lattice `step` metres apart, 60 × 60 × …, around
/// `base()`.
fn lattice_points(n: usize, step: f64) -> Vec<ControlPoint> {
    let b = base();
    let side = 60;
    (0..n)
        .map(|i| {
            let (x, y, z) = (i % side, (i / side) % side, i / (side * side));
            at(b + DVec3::new(x as f64, y as f64, z as f64) * step)
        })
        .collect()
}

#[test]
fn two_hundred_thousand_points() {
    // Control points 0.7 m apart (a dense survey), horizon points 1.2e-3 px
    // apart (every cell and its neighbours full).
    let n = 200_000;
    let mut cps = lattice_points(n, 0.7);
    let hps: Vec<HorizonPoint> = (0..n)
        .map(|i| hp((i % 500) as f64 * 1.2e-3, (i / 500) as f64 * 1.2e-3))
        .collect();
    assert_eq!(fast(&cps, &hps), Ok(()));
    // One point repeated at the end, 0.5 mm off.
    let mut dup = at(Ellipsoid::WGS84.to_ecef(cps[123_456].point) + DVec3::Y * 0.5e-3);
    dup.u += 3.0;
    cps.push(dup);
    assert_eq!(
        fast(&cps, &hps),
        Err(CalibrateError::CoincidentPoints {
            first: 123_456,
            second: n
        })
    );
    // The same point 200 000 times.
    let same = vec![cps[0]; n];
    assert_eq!(
        fast(&same, &[]),
        Err(CalibrateError::CoincidentPoints {
            first: 0,
            second: 1
        })
    );
}

#[test]
fn dense_lattices_and_clusters() {
    // 1.2 mm apart: every point has neighbours in the cells around it, none
    // within the tolerance.
    let mut cps = lattice_points(20_000, 1.2e-3);
    assert_eq!(fast(&cps, &[]), Ok(()));
    cps[17_000] = at(Ellipsoid::WGS84.to_ecef(cps[9_001].point) + DVec3::Z * 0.9e-3);
    assert_eq!(
        fast(&cps, &[]),
        Err(CalibrateError::CoincidentPoints {
            first: 9_001,
            second: 17_000
        })
    );
    // A lone point 1.5 mm from a cluster of 20 000 repeats of one point, and
    // the repeats' first pair after it.
    let b = base();
    let mut cps = vec![at(b + DVec3::X * 1.5e-3)];
    cps.extend(std::iter::repeat_n(at(b), 20_000));
    assert_eq!(
        fast(&cps, &[]),
        Err(CalibrateError::CoincidentPoints {
            first: 1,
            second: 2
        })
    );
}

#[test]
fn two_hundred_thousand_collinear_points_through_calibrate() {
    // With the position free and no horizon point, calibrate runs both the
    // coincidence and the collinearity check over every point before it
    // solves anything: 200 000 buoys 5 mm apart on one ECEF line.
    let start = support::gdynia_config();
    let n = 200_000;
    let b = base();
    let dir = DVec3::new(0.3, 0.5, -0.2).normalize();
    let cps: Vec<ControlPoint> = (0..n).map(|i| at(b + dir * (i as f64 * 5e-3))).collect();
    let options = Options {
        free: Free {
            position: true,
            ..Free::default()
        },
        ..Options::default()
    };
    let mut res = vec![Residual::default(); n];
    let mut scratch = vec![PointKey::default(); n];
    let e = calibrate(&start, &cps, &[], &options, &mut res, &mut scratch).unwrap_err();
    assert_eq!(e, CalibrateError::CollinearPoints);
}
