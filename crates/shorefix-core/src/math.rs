//! The one math backend of the core.
//!
//! Every transcendental function goes through [`libm`], with std and without,
//! so a host build and a Cortex-M build compute the same bits (the C ABI's
//! firmware test relies on it). `sqrt` is correctly rounded everywhere.

/// sin(x), x in radians.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}
/// cos(x), x in radians.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}
/// (sin x, cos x), x in radians.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
/// atan2(y, x) in radians, in [−π, π].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}
/// atan(x) in radians.
#[inline]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}
/// asin(x) in radians.
#[inline]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}
/// Square root (IEEE 754, correctly rounded).
#[inline]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}
/// |x|.
#[inline]
pub fn abs(x: f64) -> f64 {
    libm::fabs(x)
}
/// √(x² + y²), plainly: the core's arguments are at most earth-sized (and
/// squares stay finite below 1e154), so libm's overflow-safe `hypot`, four
/// times slower, buys nothing here.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::sqrt(x * x + y * y)
}

/// Degrees → radians.
#[inline]
pub fn rad(deg: f64) -> f64 {
    deg * (core::f64::consts::PI / 180.0)
}
/// Radians → degrees.
#[inline]
pub fn deg(rad: f64) -> f64 {
    rad * (180.0 / core::f64::consts::PI)
}

/// Longitude in degrees wrapped into (−180, 180] (SPEC §1).
pub fn wrap_lon_deg(lon: f64) -> f64 {
    if lon > -180.0 && lon <= 180.0 {
        return lon;
    }
    let mut l = libm::fmod(lon, 360.0);
    if l <= -180.0 {
        l += 360.0;
    } else if l > 180.0 {
        l -= 360.0;
    }
    l
}
