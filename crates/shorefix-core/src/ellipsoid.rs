//! Reference ellipsoids and the geodetic ⇄ ECEF conversions.
//!
//! ECEF is the paper's geocentric frame 𝔗^G: Z on the rotation axis, X in the
//! 0° meridian, Y at 90° E; metres. Geodetic coordinates are degrees at the
//! public interface ([`Geodetic`]) and radians inside.

use glam::DVec3;

use crate::error::{ConfigError, ConfigErrorKind};
use crate::math::{abs, atan, atan2, deg, hypot, rad, sin_cos, sqrt, wrap_lon_deg, Real};

/// A geodetic position: latitude φ and longitude λ in degrees, ellipsoidal
/// height h in metres.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Geodetic {
    /// Geodetic latitude φ, degrees, north positive.
    pub lat_deg: f64,
    /// Longitude λ, degrees, east positive.
    pub lon_deg: f64,
    /// Ellipsoidal height h, metres.
    pub h_m: f64,
}

impl Geodetic {
    /// A position from degrees and metres.
    #[must_use]
    pub const fn new(lat_deg: f64, lon_deg: f64, h_m: f64) -> Self {
        Self {
            lat_deg,
            lon_deg,
            h_m,
        }
    }
}

/// An oblate ellipsoid of revolution given by its semi-major axis a (metres)
/// and inverse flattening 1/f.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipsoid {
    a: f64,
    inv_f: f64,
    f: f64,
    b: f64,
    /// First eccentricity squared e² = (a² − b²)/a² = f(2 − f).
    e2: f64,
    /// Second eccentricity squared e′² = (a² − b²)/b².
    ep2: f64,
}

/// Convergence bound of the iterated Bowring reverse beyond 1000 km (change
/// of the unit latitude vector between iterations).
const REVERSE_TOL: f64 = 1e-16;
/// Iterations allowed beyond 1000 km.
const REVERSE_MAX_ITER: usize = 8;
/// |h| up to which one Bowring step is exact to f64 (≤ 1.3e-16 rad).
pub(crate) const ONE_STEP_MAX_H_M: f64 = 300.0;
/// |h| up to which two steps are (≤ 4e-21 rad at 1000 km).
const TWO_STEP_MAX_H_M: f64 = 1.2e6;
/// The largest |x|, |y|, |z| (metres) that [`Ellipsoid::try_to_geodetic`]
/// and [`Ellipsoid::try_bowring_1976`] accept: 1e12 m, about seven times the
/// sun's distance, where an earth-fixed frame has long lost its meaning.
/// Beyond about 1e154 m the squares in the reverse overflow and the result is
/// NaN; the bound keeps far from that, and the tests check the reverse
/// against a bisection reference up to it.
pub const ECEF_MAX_M: f64 = 1e12;

/// The smallest semi-major axis of a custom ellipsoid, metres (100 km). The
/// camera heights allowed (up to 100 km) and the one-step inverse (checked
/// against GeographicLib on earth-sized bodies) assume a body at least this
/// large; an axis of 1e-265 m once made a located latitude of −148°.
pub const A_MIN_M: f64 = 1e5;
/// The largest semi-major axis of a custom ellipsoid, metres (100 000 km,
/// larger than Jupiter's 71 492 km).
pub const A_MAX_M: f64 = 1e8;
/// max(|x|, |y|, |z|) below which [`Ellipsoid::to_geodetic`] answers as at the
/// centre (the north pole at h = −b, which is the centre itself): 1e-100 m.
/// Below about 1e-154 m the squares of the reduced-latitude start underflow
/// to zero and would give 0/0; the answer's position error is below 2e-100 m.
const CENTRE_M: f64 = 1e-100;

impl Ellipsoid {
    /// WGS84: a = 6378137 m, 1/f = 298.257223563.
    pub const WGS84: Ellipsoid = Ellipsoid::from_parts(6_378_137.0, 298.257_223_563);
    /// GRS80: a = 6378137 m, 1/f = 298.257222101.
    pub const GRS80: Ellipsoid = Ellipsoid::from_parts(6_378_137.0, 298.257_222_101);

    const fn from_parts(a: f64, inv_f: f64) -> Self {
        let f = 1.0 / inv_f;
        let b = a * (1.0 - f);
        let e2 = f * (2.0 - f);
        Self {
            a,
            inv_f,
            f,
            b,
            e2,
            ep2: e2 / (1.0 - e2),
        }
    }

    /// A custom ellipsoid. `a_m` must be finite, > 0 and within
    /// [[`A_MIN_M`], [`A_MAX_M`]]; `inv_f` finite and > 1 (a sphere is not an
    /// ellipsoid here: use a tiny flattening instead).
    pub fn new(a_m: f64, inv_f: f64) -> Result<Self, ConfigError> {
        if !a_m.is_finite() {
            return Err(ConfigError::new("ellipsoid.a", ConfigErrorKind::NotFinite));
        }
        if a_m <= 0.0 {
            return Err(ConfigError::new(
                "ellipsoid.a",
                ConfigErrorKind::NotPositive,
            ));
        }
        if !(A_MIN_M..=A_MAX_M).contains(&a_m) {
            return Err(ConfigError::new(
                "ellipsoid.a",
                ConfigErrorKind::OutOfRange("in [100000, 100000000] metres"),
            ));
        }
        if !inv_f.is_finite() {
            return Err(ConfigError::new(
                "ellipsoid.inv_f",
                ConfigErrorKind::NotFinite,
            ));
        }
        if inv_f <= 1.0 {
            return Err(ConfigError::new(
                "ellipsoid.inv_f",
                ConfigErrorKind::OutOfRange("greater than 1"),
            ));
        }
        Ok(Self::from_parts(a_m, inv_f))
    }

    /// Semi-major axis a, metres.
    #[must_use]
    pub const fn a(&self) -> f64 {
        self.a
    }
    /// Semi-minor axis b = a(1 − f), metres.
    #[must_use]
    pub const fn b(&self) -> f64 {
        self.b
    }
    /// Inverse flattening 1/f.
    #[must_use]
    pub const fn inv_f(&self) -> f64 {
        self.inv_f
    }
    /// Flattening f.
    #[must_use]
    pub const fn f(&self) -> f64 {
        self.f
    }
    /// First eccentricity squared e².
    #[must_use]
    pub const fn e2(&self) -> f64 {
        self.e2
    }

    /// Geodetic (φ, λ in radians, h in metres) → ECEF metres, paper eq. 6:
    /// x = (N + h) cos φ cos λ, y = (N + h) cos φ sin λ, z = (N(1 − e²) + h) sin φ,
    /// N = a / √(1 − e² sin² φ).
    #[must_use]
    pub fn ecef_from_rad(&self, lat: f64, lon: f64, h: f64) -> DVec3 {
        let (sp, cp) = sin_cos(lat);
        let (sl, cl) = sin_cos(lon);
        let n = self.a / sqrt(1.0 - self.e2 * sp * sp);
        DVec3::new(
            (n + h) * cp * cl,
            (n + h) * cp * sl,
            (n * (1.0 - self.e2) + h) * sp,
        )
    }

    /// Geodetic (degrees, metres) → ECEF metres (paper eq. 6).
    #[must_use]
    pub fn to_ecef(&self, g: Geodetic) -> DVec3 {
        self.ecef_from_rad(rad(g.lat_deg), rad(g.lon_deg), g.h_m)
    }

    /// ECEF metres → geodetic (degrees, metres), longitude in (−180, 180].
    ///
    /// Bowring's parametric-latitude formula (paper eq. 11), iterated:
    /// β₀ = atan(a z / (b p)), tan φᵢ = (z + e′² b sin³βᵢ)/(p − e² a cos³βᵢ),
    /// tan βᵢ₊₁ = (1 − f) tan φᵢ; h = p cos φ + z sin φ − a √(1 − e² sin² φ),
    /// which has no cancellation near the poles. One step for |h| ≤ 300 m, two
    /// up to 1200 km, a fixed-point loop beyond (the measured convergence is in
    /// `reverse`). Worked with unnormalised (sin, cos) pairs, so the poles
    /// (p = 0) need no special case.
    ///
    /// Accuracy, measured against GeographicLib's `CartConvert -r`
    /// (`tests/data/ecef_geodetic*.csv`, `tests/geodesy.rs`): ≤ 1e-6 m
    /// in position for h from −10 km to +1000 km (the required bound; the
    /// measured worst case is a few nanometres, the rounding of f64 ECEF).
    /// At the earth's centre (every coordinate within 1e-100 m of it) it
    /// returns the north pole at h = −b. A coordinate beyond about 1e154 m or
    /// not finite gives NaN: [`Ellipsoid::try_to_geodetic`] checks the input.
    #[must_use]
    pub fn to_geodetic(&self, p: DVec3) -> Geodetic {
        let r = self.reverse(p);
        Geodetic {
            lat_deg: deg(atan2(r.sin_lat, r.cos_lat)),
            lon_deg: wrap_lon_deg(deg(atan2(p.y, p.x))),
            h_m: r.h,
        }
    }

    /// [`Ellipsoid::to_geodetic`] for a point given by untrusted numbers:
    /// `None` when a coordinate is NaN, infinite or beyond [`ECEF_MAX_M`]
    /// (1e12 m) in magnitude, else the geodetic position (always finite).
    #[must_use]
    pub fn try_to_geodetic(&self, p: DVec3) -> Option<Geodetic> {
        ecef_in_range(p).then(|| self.to_geodetic(p))
    }

    /// [`Ellipsoid::bowring_1976`] for a point given by untrusted numbers,
    /// with [`Ellipsoid::try_to_geodetic`]'s bounds.
    #[must_use]
    pub fn try_bowring_1976(&self, p: DVec3) -> Option<Geodetic> {
        if !ecef_in_range(p) {
            return None;
        }
        let g = self.bowring_1976(p);
        (g.lat_deg.is_finite() && g.lon_deg.is_finite() && g.h_m.is_finite()).then_some(g)
    }

    /// The trigonometry-free part of [`Ellipsoid::to_geodetic`]: sin φ, cos φ,
    /// h and the unit geodetic normal at `p` (the gradient of h).
    pub(crate) fn reverse(&self, p: DVec3) -> Reverse {
        let rho2 = p.x * p.x + p.y * p.y;
        let rho = sqrt(rho2);
        if rho2 < CENTRE_M * CENTRE_M && abs(p.z) < CENTRE_M {
            // The centre: every direction is a normal. Take the north pole
            // (also for points within CENTRE_M, whose squares underflow).
            return Reverse {
                sin_lat: 1.0,
                cos_lat: 0.0,
                h: -self.b,
                normal: DVec3::Z,
            };
        }
        // One Bowring step from (sin β, cos β) ([`Ellipsoid::bowring_step`]),
        // β₀ from tan β = a z / (b p) ([`Ellipsoid::bowring_start`]).
        let step = |sb: f64, cb: f64| self.bowring_step(rho, p.z, sb, cb);
        let (sb, cb) = self.bowring_start(rho2, rho, p.z);
        let (mut sp, mut cp, mut h) = step(sb, cb);
        // The iteration converges about cubically (measured in 50-digit
        // arithmetic on WGS84, every latitude): one step leaves ≤ 1.3e-16 rad
        // for |h| ≤ 300 m, a second ≤ 4e-21 rad up to h = 1000 km. Farther out,
        // iterate to a fixed point.
        let steps = if abs(h) <= ONE_STEP_MAX_H_M {
            0
        } else if abs(h) <= TWO_STEP_MAX_H_M {
            1
        } else {
            REVERSE_MAX_ITER
        };
        for _ in 0..steps {
            // tan β = (b/a) tan φ.
            let (sb, cb) = unit2(self.b * sp, self.a * cp);
            let (sp1, cp1, h1) = step(sb, cb);
            let change = abs(sp1 - sp) + abs(cp1 - cp);
            (sp, cp, h) = (sp1, cp1, h1);
            if change <= REVERSE_TOL {
                break;
            }
        }
        let (cl, sl) = if rho > 0.0 {
            let inv = 1.0 / rho;
            (p.x * inv, p.y * inv)
        } else {
            (1.0, 0.0)
        };
        Reverse {
            sin_lat: sp,
            cos_lat: cp,
            h,
            normal: DVec3::new(cp * cl, cp * sl, sp),
        }
    }

    /// sin β, cos β of the reduced latitude from tan β = a z / (b p), with
    /// p² = x² + y² = `rho2`, p = `rho` (no wait for √(p²)): the start of
    /// [`Ellipsoid::reverse`]'s iteration.
    #[inline(always)]
    pub(crate) fn bowring_start<T: Real>(&self, rho2: T, rho: T, z: T) -> (T, T) {
        let (a, b) = (self.a, self.b);
        let inv0 = T::splat(1.0) / (z * (a * a) * z + rho2 * (b * b)).sqrt();
        (z * a * inv0, rho * b * inv0)
    }

    /// One Bowring step from (sin β, cos β): tan φ = (z + e′² b sin³β)/(p −
    /// e² a cos³β) as the unnormalised pair (n_s, n_c), then
    /// h = p cos φ + z sin φ − a √(1 − e² sin² φ), where
    /// √(1 − e² sin² φ) = √(n_c² + (1 − e²) n_s²) / |n|: the two square
    /// roots are independent, so they overlap instead of chaining.
    /// Returns (sin φ, cos φ, h).
    #[inline(always)]
    pub(crate) fn bowring_step<T: Real>(&self, rho: T, z: T, sb: T, cb: T) -> (T, T, T) {
        let (a, b, e2, ep2) = (self.a, self.b, self.e2, self.ep2);
        let ns = z + sb * (ep2 * b) * sb * sb;
        let nc = rho - cb * (e2 * a) * cb * cb;
        let inv = T::splat(1.0) / (ns * ns + nc * nc).sqrt();
        let w = (nc * nc + ns * (1.0 - e2) * ns).sqrt();
        let (sp, cp) = (ns * inv, nc * inv);
        (sp, cp, rho * cp + z * sp - w * a * inv)
    }

    /// Bowring 1976, paper eqs. 11–12 exactly: one non-iterated step,
    /// φ = atan((z + e′² b sin³u)/(p − e² a cos³u)), u = atan(a z/(b p)),
    /// λ = atan(y/x) (taken as atan2 here: eq. 12 as printed loses the
    /// quadrant). The paper gives no height; h is computed as in
    /// [`Ellipsoid::to_geodetic`].
    ///
    /// Measured position error against GeographicLib (`tests/geodesy.rs`,
    /// `tests/data/ecef_geodetic.csv`, three ellipsoids): at most 0.8 µm for
    /// |h| ≤ 10 km (the worst at h = −10 km) and 5.2 mm at h = 1000 km — the
    /// budgets asserted there are 1 µm and 5 cm. Use [`Ellipsoid::to_geodetic`]
    /// unless the paper's exact arithmetic is wanted.
    #[must_use]
    pub fn bowring_1976(&self, p: DVec3) -> Geodetic {
        let (a, b, e2, ep2) = (self.a, self.b, self.e2, self.ep2);
        let rho = hypot(p.x, p.y);
        let u = atan2(a * p.z, b * rho);
        let (su, cu) = sin_cos(u);
        let lat = atan2(p.z + ep2 * b * su * su * su, rho - e2 * a * cu * cu * cu);
        let (sp, cp) = sin_cos(lat);
        let h = rho * cp + p.z * sp - a * sqrt(1.0 - e2 * sp * sp);
        Geodetic {
            lat_deg: deg(lat),
            lon_deg: wrap_lon_deg(deg(atan2(p.y, p.x))),
            h_m: h,
        }
    }

    /// Gaussian mean radius of curvature R = √(M N) at latitude φ (radians),
    /// metres: M = a(1 − e²)/W³, N = a/W, W = √(1 − e² sin² φ). The
    /// refraction curvature is k/R with R taken at the camera.
    #[must_use]
    pub fn gaussian_radius(&self, lat: f64) -> f64 {
        let (sp, _) = sin_cos(lat);
        let w2 = 1.0 - self.e2 * sp * sp;
        self.a * sqrt(1.0 - self.e2) / w2
    }

    /// Geocentric latitude ψ (radians) of an ECEF point, paper eq. 7:
    /// ψ = atan(z / √(x² + y²)).
    #[must_use]
    pub fn geocentric_latitude(p: DVec3) -> f64 {
        let rho = hypot(p.x, p.y);
        if rho == 0.0 {
            return if p.z >= 0.0 {
                core::f64::consts::FRAC_PI_2
            } else {
                -core::f64::consts::FRAC_PI_2
            };
        }
        atan(p.z / rho)
    }
}

impl Default for Ellipsoid {
    fn default() -> Self {
        Self::WGS84
    }
}

/// sin φ, cos φ, h and the geodetic normal of one ECEF point.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reverse {
    pub sin_lat: f64,
    pub cos_lat: f64,
    pub h: f64,
    /// Unit geodetic normal (cos φ cos λ, cos φ sin λ, sin φ) = ∇h.
    pub normal: DVec3,
}

/// Every coordinate finite and within ±[`ECEF_MAX_M`].
fn ecef_in_range(p: DVec3) -> bool {
    // `!(x <= max)` is also true for NaN.
    [p.x, p.y, p.z].iter().all(|c| abs(*c) <= ECEF_MAX_M)
}

/// (s, c) scaled to unit length.
#[inline]
fn unit2(s: f64, c: f64) -> (f64, f64) {
    let inv = 1.0 / hypot(s, c);
    (s * inv, c * inv)
}
