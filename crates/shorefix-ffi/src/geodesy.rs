//! Geodetic ⇄ ECEF on any ellipsoid.

use shorefix_core::DVec3;

use crate::ptr::{check, check_mut, tri};
use crate::status::SfStatus;
use crate::types::{SfEcef, SfEllipsoid, SfGeodetic};

/// Geodetic (latitude, longitude in degrees, ellipsoidal height in metres) →
/// ECEF metres (paper eq. 6).
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_INVALID_INPUT` (a NaN/infinite number or
/// |lat| > 90), the `ellipsoid.a` / `ellipsoid.inv_f` statuses for an invalid
/// ellipsoid, `SF_STATUS_NULL_POINTER` or `SF_STATUS_MISALIGNED`; `*ecef` is
/// written only on `SF_STATUS_OK`.
///
/// Threads: safe from any number of threads at once (pure: reads only its
/// arguments, keeps no state).
///
/// # Safety
///
/// `ellipsoid` must be NULL or point to a readable `SfEllipsoid`; `ecef` must be
/// NULL or point to a writable `SfEcef`. Anything else is undefined behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_geodetic_to_ecef(
    ellipsoid: *const SfEllipsoid,
    lat_deg: f64,
    lon_deg: f64,
    h_m: f64,
    ecef: *mut SfEcef,
) -> SfStatus {
    tri!(check(ellipsoid));
    tri!(check_mut(ecef));
    // SAFETY: non-null, aligned, readable per the contract; any f64 bits are valid.
    let ell = tri!(unsafe { ellipsoid.read() }.to_core());
    if !(lat_deg.is_finite() && lon_deg.is_finite() && h_m.is_finite()) || lat_deg.abs() > 90.0 {
        return SfStatus::InvalidInput;
    }
    let p = ell.to_ecef(shorefix_core::Geodetic::new(lat_deg, lon_deg, h_m));
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe {
        ecef.write(SfEcef {
            x_m: p.x,
            y_m: p.y,
            z_m: p.z,
        })
    };
    SfStatus::Ok
}

/// The shared body of the two reverse conversions.
///
/// # Safety
///
/// As for `sf_ecef_to_geodetic`.
unsafe fn reverse(
    ellipsoid: *const SfEllipsoid,
    p: [f64; 3],
    out: *mut SfGeodetic,
    bowring: bool,
) -> SfStatus {
    tri!(check(ellipsoid));
    tri!(check_mut(out));
    // SAFETY: non-null, aligned, readable per the contract; any f64 bits are valid.
    let ell = tri!(unsafe { ellipsoid.read() }.to_core());
    let [x, y, z] = p;
    let v = DVec3::new(x, y, z);
    // NaN, infinite and |coordinate| > 1e12 m are refused (the squares of
    // the reverse overflow from about 1e154 m and gave NaN with OK).
    let g = if bowring {
        ell.try_bowring_1976(v)
    } else {
        ell.try_to_geodetic(v)
    };
    let Some(g) = g else {
        return SfStatus::InvalidInput;
    };
    // SAFETY: non-null, aligned (checked), writable per the contract.
    unsafe { out.write(SfGeodetic::from(g)) };
    SfStatus::Ok
}

/// ECEF metres → geodetic (degrees, degrees in (−180, 180], metres).
///
/// The core's iterated Bowring reverse: within 1e-6 m in position of
/// GeographicLib for heights −10 km … +1000 km (measured: a few nanometres),
/// and checked against a bisection up to 1e12 m from the centre. At the
/// earth's centre (every coordinate within 1e-100 m of it) it returns the
/// north pole at h = −b.
///
/// Returns `SF_STATUS_OK`, `SF_STATUS_INVALID_INPUT` (a NaN/infinite
/// coordinate or one beyond ±1e12 m), the `ellipsoid.*` statuses, `SF_STATUS_NULL_POINTER` or
/// `SF_STATUS_MISALIGNED`; `*geodetic` is written only on `SF_STATUS_OK`.
///
/// Threads: safe from any number of threads at once (pure: reads only its
/// arguments, keeps no state).
///
/// # Safety
///
/// `ellipsoid` must be NULL or point to a readable `SfEllipsoid`; `geodetic`
/// must be NULL or point to a writable `SfGeodetic`. Anything else is undefined
/// behaviour.
#[no_mangle]
pub unsafe extern "C" fn sf_ecef_to_geodetic(
    ellipsoid: *const SfEllipsoid,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    geodetic: *mut SfGeodetic,
) -> SfStatus {
    // SAFETY: forwarded contract.
    unsafe { reverse(ellipsoid, [x_m, y_m, z_m], geodetic, false) }
}

/// ECEF metres → geodetic by Bowring's 1976 formula exactly as the paper
/// prints it (eqs. 11–12, one step, not iterated).
///
/// Measured position error against GeographicLib: at most 0.8 µm for
/// |h| ≤ 10 km and 5.2 mm at h = 1000 km (`shorefix_core`'s
/// `Ellipsoid::bowring_1976`). Prefer `sf_ecef_to_geodetic` unless the
/// paper's exact arithmetic is wanted. Statuses and writes as for
/// `sf_ecef_to_geodetic`.
///
/// Threads: safe from any number of threads at once (pure: reads only its
/// arguments, keeps no state).
///
/// # Safety
///
/// As for `sf_ecef_to_geodetic`.
#[no_mangle]
pub unsafe extern "C" fn sf_ecef_to_geodetic_bowring_1976(
    ellipsoid: *const SfEllipsoid,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    geodetic: *mut SfGeodetic,
) -> SfStatus {
    // SAFETY: forwarded contract.
    unsafe { reverse(ellipsoid, [x_m, y_m, z_m], geodetic, true) }
}
