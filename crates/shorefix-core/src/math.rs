//! The one math backend of the core.
//!
//! Every transcendental function goes through [`libm`], with std and without,
//! so a host build and a Cortex-M build compute the same bits (the C ABI's
//! firmware test relies on it). `sqrt` is correctly rounded everywhere.

/// sin(x), x in radians.
#[inline]
#[must_use]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}
/// cos(x), x in radians.
#[inline]
#[must_use]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}
/// (sin x, cos x), x in radians.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}
/// atan2(y, x) in radians, in [−π, π].
#[inline]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}
/// atan(x) in radians.
#[inline]
#[must_use]
pub fn atan(x: f64) -> f64 {
    libm::atan(x)
}
/// asin(x) in radians.
#[inline]
#[must_use]
pub fn asin(x: f64) -> f64 {
    libm::asin(x)
}
/// Square root (IEEE 754, correctly rounded).
#[inline]
#[must_use]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}
/// |x|.
#[inline]
#[must_use]
pub fn abs(x: f64) -> f64 {
    libm::fabs(x)
}
/// √(x² + y²), plainly: the core's arguments are at most earth-sized (and
/// squares stay finite below 1e154), so libm's overflow-safe `hypot`, four
/// times slower, buys nothing here.
#[inline]
#[must_use]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::sqrt(x * x + y * y)
}

/// Degrees → radians.
#[inline]
#[must_use]
pub fn rad(deg: f64) -> f64 {
    deg * (core::f64::consts::PI / 180.0)
}
/// Radians → degrees.
#[inline]
#[must_use]
pub fn deg(rad: f64) -> f64 {
    rad * (180.0 / core::f64::consts::PI)
}

/// Longitude in degrees wrapped into (−180, 180].
#[must_use]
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

/// A number the core's per-pixel formulas are written over: `f64` for one
/// pixel, [`crate::lanes::Lanes`] for several side by side. Every operation
/// is the IEEE 754 one, lane by lane, so a formula written once over `Real`
/// gives the same bits for a pixel whichever way it is evaluated.
///
/// Constants stand on the right (`x * 2.0`, `t + 1.0`; IEEE addition and
/// multiplication commute exactly) or are splat (`T::splat(1.0) - x`), since
/// a bound `f64: Mul<T>` would stop `f64 * f64` from type-checking in the
/// same function.
pub trait Real:
    Copy
    + core::ops::Add<Output = Self>
    + core::ops::Sub<Output = Self>
    + core::ops::Mul<Output = Self>
    + core::ops::Div<Output = Self>
    + core::ops::Neg<Output = Self>
    + core::ops::Add<f64, Output = Self>
    + core::ops::Sub<f64, Output = Self>
    + core::ops::Mul<f64, Output = Self>
    + core::ops::Div<f64, Output = Self>
{
    /// Every lane `x`.
    #[must_use]
    fn splat(x: f64) -> Self;
    /// Square root, correctly rounded.
    #[must_use]
    fn sqrt(self) -> Self;
    /// |x| (exact).
    #[must_use]
    fn abs(self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        libm::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        libm::fabs(self)
    }
}
