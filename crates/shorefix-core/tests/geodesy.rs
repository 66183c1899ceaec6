//! ECEF ⇄ geodetic against GeographicLib's `CartConvert` (tests/data/ecef_geodetic*.csv).

mod support;

use shorefix_core::{DVec3, Ellipsoid, Geodetic};
use support::{assert_near, vectors};

/// Required: ECEF → geodetic accurate to 1e-6 m in position.
const REVERSE_POSITION_TOL_M: f64 = 1e-6;
/// Eq. 6 forward: CartConvert prints 1e-10 m; f64 ECEF rounds at ~1e-9 m.
const FORWARD_TOL_M: f64 = 1e-8;
/// The asserted error budget of the paper's one-step Bowring (eq. 11), metres
/// of position, by height band; measured values are in its doc comment.
const BOWRING_1976_ERROR_10KM_M: f64 = 1e-6;
const BOWRING_1976_ERROR_1000KM_M: f64 = 0.05;

fn ell(row: &support::Row) -> Ellipsoid {
    Ellipsoid::new(row.f("a"), row.f("inv_f")).expect("valid ellipsoid")
}

#[test]
fn forward_matches_cartconvert() {
    let rows = vectors("ecef_geodetic.csv");
    for r in &rows {
        let p = ell(r).to_ecef(Geodetic::new(r.f("lat"), r.f("lon"), r.f("h")));
        let want = DVec3::new(r.f("x"), r.f("y"), r.f("z"));
        assert_near(
            &format!("|ecef - CartConvert| at {:?}", r.0),
            (p - want).length(),
            0.0,
            FORWARD_TOL_M,
        );
    }
}

/// Position error of a geodetic answer: convert both back with eq. 6 (exact to
/// 1e-8 m by the test above) and measure in ECEF.
fn position_error(e: &Ellipsoid, got: Geodetic, want: Geodetic) -> f64 {
    (e.to_ecef(got) - e.to_ecef(want)).length()
}

#[test]
fn reverse_matches_cartconvert() {
    let mut worst = 0.0f64;
    for file in ["ecef_geodetic_reverse.csv", "ecef_geodetic.csv"] {
        for r in &vectors(file) {
            let e = ell(r);
            let p = DVec3::new(r.f("x"), r.f("y"), r.f("z"));
            let got = e.to_geodetic(p);
            let want = Geodetic::new(r.f("lat"), r.f("lon"), r.f("h"));
            let err = position_error(&e, got, want);
            worst = worst.max(err);
            assert!(
                err <= REVERSE_POSITION_TOL_M,
                "{file} {:?}: got {got:?}, error {err:.3e} m",
                r.0
            );
            assert_near("h", got.h_m, want.h_m, REVERSE_POSITION_TOL_M);
            assert!(
                got.lon_deg > -180.0 && got.lon_deg <= 180.0,
                "lon {} outside (-180, 180]",
                got.lon_deg
            );
        }
    }
    eprintln!("worst ECEF→geodetic position error vs CartConvert: {worst:.3e} m");
}

#[test]
fn antimeridian_is_reported_as_plus_180() {
    let e = Ellipsoid::WGS84;
    let g = e.to_geodetic(DVec3::new(-6_378_137.0, 0.0, 0.0));
    assert_eq!(g.lon_deg, 180.0);
    let g = e.to_geodetic(DVec3::new(-6_378_137.0, -0.0, 0.0));
    assert_eq!(g.lon_deg, 180.0);
}

#[test]
fn bowring_1976_error_budget() {
    let mut worst_low = 0.0f64;
    let mut worst_high = 0.0f64;
    for r in &vectors("ecef_geodetic.csv") {
        let e = ell(r);
        let p = DVec3::new(r.f("x"), r.f("y"), r.f("z"));
        let want = Geodetic::new(r.f("lat"), r.f("lon"), r.f("h"));
        let err = position_error(&e, e.bowring_1976(p), want);
        if want.h_m.abs() <= 10_000.0 {
            worst_low = worst_low.max(err);
        } else {
            worst_high = worst_high.max(err);
        }
    }
    eprintln!("Bowring 1976 worst position error: |h| <= 10 km {worst_low:.3e} m, up to 1000 km {worst_high:.3e} m");
    assert!(worst_low <= BOWRING_1976_ERROR_10KM_M, "{worst_low}");
    assert!(worst_high <= BOWRING_1976_ERROR_1000KM_M, "{worst_high}");
}
