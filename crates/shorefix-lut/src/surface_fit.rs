//! The f64 geodetic position of a map's east/north without a Newton solve
//! per sample: a Chebyshev fit of [`Camera::surface_point`] over the east/north
//! box of the map's valid pixels, checked against it when the map is opened.
//!
//! On the water surface, latitude, longitude and height are analytic
//! functions of (east, north) in the map's ENU frame that vary on the scale
//! of the earth's radius R, so over a box of half-size L their Chebyshev
//! coefficients fall off like (L/R)ⁿ: at L = 50 km a total degree of
//! [`DEGREE`] leaves well below a micrometre (measured: 8e-8 m over the
//! 53 km of the bundled `cliff200` camera's 4K map). The fit is the discrete
//! Chebyshev projection on [`NODES`] × [`NODES`] first-kind nodes (exact
//! for degrees below [`NODES`] in each variable; no linear solve),
//! truncated to total degree [`DEGREE`], then rewritten in monomials
//! x^i y^j (exact arithmetic apart, the same polynomial), which evaluate
//! for latitude and longitude side by side with independent products and
//! pairwise sums: a chain of a dozen operations instead of the Chebyshev
//! recurrences' and Clenshaw's dozens. It is kept only when, on a
//! [`CHECK`] × [`CHECK`] grid over the box (edges included) and at the nodes,
//! it agrees with [`Camera::surface_point`] to [`FIT_TOL_M`] in position and
//! height; otherwise (a box reaching near a pole, a surface point that does
//! not exist) the sampler keeps calling `surface_point`.

use shorefix_core::surface::Surface;
use shorefix_core::{Camera, Geodetic, Lanes, LANES};

/// Total degree of the fitted polynomial.
pub(crate) const DEGREE: usize = 5;
/// Terms T_i(x) T_j(y) with i + j ≤ DEGREE.
const TERMS: usize = (DEGREE + 1) * (DEGREE + 2) / 2;
/// First-kind Chebyshev nodes per axis.
pub(crate) const NODES: usize = 12;
/// Points per axis of the acceptance check (uniform, edges included).
pub(crate) const CHECK: usize = 33;
/// The largest disagreement with [`Camera::surface_point`] accepted: 0.1 mm
/// horizontally (latitude and longitude as metres on the ellipsoid's
/// radii) and in height; SPEC §4 asks the readers for the millimetre.
pub(crate) const FIT_TOL_M: f64 = 1e-4;

/// Metres per degree of arc on a sphere of the equatorial radius, used to
/// express latitude/longitude errors as distances (an upper bound within
/// 0.7 % of the ellipsoid's own radii).
const M_PER_DEG: f64 = 6_378_137.0 * core::f64::consts::PI / 180.0;

/// The east/north box of a set of points in a map's ENU frame (metres):
/// (min, max) of east and of north, empty until a point is added.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Extent {
    east: (f64, f64),
    north: (f64, f64),
}

impl Extent {
    /// No point yet.
    pub(crate) const EMPTY: Extent = Extent {
        east: (f64::INFINITY, f64::NEG_INFINITY),
        north: (f64::INFINITY, f64::NEG_INFINITY),
    };

    /// This box grown to hold (east, north).
    #[inline]
    pub(crate) fn with(self, east: f64, north: f64) -> Self {
        Extent {
            east: (self.east.0.min(east), self.east.1.max(east)),
            north: (self.north.0.min(north), self.north.1.max(north)),
        }
    }

    /// The box holding both.
    pub(crate) fn union(self, o: Self) -> Self {
        Extent {
            east: (self.east.0.min(o.east.0), self.east.1.max(o.east.1)),
            north: (self.north.0.min(o.north.0), self.north.1.max(o.north.1)),
        }
    }

    /// ((min, max) of east, (min, max) of north), or `None` when no point
    /// was added.
    pub(crate) fn bounds(self) -> Option<((f64, f64), (f64, f64))> {
        (self.east.0 <= self.east.1 && self.north.0 <= self.north.1)
            .then_some((self.east, self.north))
    }
}

/// The height of the surface points: the surface's own height for the
/// ellipsoid of constant height, a fit for the paper's plane.
#[derive(Clone, Debug)]
enum Height {
    Constant(f64),
    Fitted([f64; TERMS]),
}

/// The fitted position of one layer's surface over an east/north box.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceFit {
    /// Box centre (east, north), metres.
    centre: [f64; 2],
    /// 1 / half-size of the box (east, north), 1/metres.
    inv_half: [f64; 2],
    /// The frame origin's latitude and longitude, degrees: the fits are of
    /// the offsets from them.
    lat0: f64,
    lon0: f64,
    /// Monomial coefficients of (lat − lat0, lon − lon0) (degrees) in the
    /// box's normalised coordinates, term x^i y^j in the order i = 0…DEGREE,
    /// j = 0…DEGREE − i; the pair is evaluated side by side.
    latlon: [[f64; 2]; TERMS],
    h: Height,
    /// The largest disagreement found by the check, metres.
    checked_error_m: f64,
}

impl SurfaceFit {
    /// Fits `camera`'s surface over east ∈ `east`, north ∈ `north` (metres,
    /// min ≤ max), or `None` when any node or check point has no surface
    /// point or the check finds more than [`FIT_TOL_M`].
    pub(crate) fn new(camera: &Camera, east: (f64, f64), north: (f64, f64)) -> Option<Self> {
        let origin = camera.frame_origin();
        let (lat0, lon0) = (origin.lat_deg, origin.lon_deg);
        // A box at least 1 m across, so a single valid pixel fits too.
        let half = |(lo, hi): (f64, f64)| (0.5 * (hi - lo)).max(0.5);
        let centre = [0.5 * (east.0 + east.1), 0.5 * (north.0 + north.1)];
        let halves = [half(east), half(north)];
        if !(centre.iter().chain(&halves).all(|x| x.is_finite())) {
            return None;
        }
        let offsets = |g: Geodetic| [g.lat_deg - lat0, wrap180(g.lon_deg - lon0), g.h_m];
        // Node k: x_k = cos(π (k + ½) / NODES); T_i(x_k) = cos(i π (k + ½) / NODES).
        let angle = |i: usize, k: usize| {
            core::f64::consts::PI * (i as f64) * (k as f64 + 0.5) / NODES as f64
        };
        let nodes: [f64; NODES] = core::array::from_fn(|k| angle(1, k).cos());
        let mut values = [[[0.0f64; 3]; NODES]; NODES];
        for (k, &x) in nodes.iter().enumerate() {
            for (l, &y) in nodes.iter().enumerate() {
                let g =
                    camera.surface_point(centre[0] + halves[0] * x, centre[1] + halves[1] * y)?;
                values[k][l] = offsets(g);
            }
        }
        let mut coeff = [[0.0f64; TERMS]; 3];
        let mut t = 0;
        for i in 0..=DEGREE {
            for j in 0..=DEGREE - i {
                let norm = |d: usize| if d == 0 { 1.0 } else { 2.0 } / NODES as f64;
                let mut sum = [0.0f64; 3];
                for (k, row) in values.iter().enumerate() {
                    let ti = angle(i, k).cos();
                    for (l, v) in row.iter().enumerate() {
                        let w = ti * angle(j, l).cos();
                        for (s, x) in sum.iter_mut().zip(v) {
                            *s += w * x;
                        }
                    }
                }
                for (c, s) in coeff.iter_mut().zip(sum) {
                    c[t] = s * norm(i) * norm(j);
                }
                t += 1;
            }
        }
        let [lat, lon, h] = coeff.map(|c| monomial(&c));
        let mut fit = SurfaceFit {
            centre,
            inv_half: [1.0 / halves[0], 1.0 / halves[1]],
            lat0,
            lon0,
            latlon: core::array::from_fn(|t| [lat[t], lon[t]]),
            h: match camera.surface() {
                Surface::Ellipsoid { height_m } => Height::Constant(*height_m),
                Surface::Plane { .. } => Height::Fitted(h),
            },
            checked_error_m: 0.0,
        };
        // The check: a uniform grid over the box, edges included, and the nodes.
        let cos_lat = lat0.to_radians().cos();
        let mut worst = 0.0f64;
        let mut check = |e: f64, n: f64| -> Option<()> {
            let want = camera.surface_point(e, n)?;
            let got = fit.eval(e, n)?;
            let d_lat = (got.lat_deg - want.lat_deg) * M_PER_DEG;
            let d_lon = wrap180(got.lon_deg - want.lon_deg) * M_PER_DEG * cos_lat;
            let err = d_lat.hypot(d_lon).max((got.h_m - want.h_m).abs());
            worst = worst.max(err);
            (err <= FIT_TOL_M).then_some(())
        };
        for a in 0..CHECK {
            for b in 0..CHECK {
                let x = -1.0 + 2.0 * a as f64 / (CHECK - 1) as f64;
                let y = -1.0 + 2.0 * b as f64 / (CHECK - 1) as f64;
                check(centre[0] + halves[0] * x, centre[1] + halves[1] * y)?;
            }
        }
        for &x in &nodes {
            for &y in &nodes {
                check(centre[0] + halves[0] * x, centre[1] + halves[1] * y)?;
            }
        }
        fit.checked_error_m = worst;
        Some(fit)
    }

    /// The largest disagreement with [`Camera::surface_point`] the check
    /// found, metres.
    pub(crate) fn checked_error_m(&self) -> f64 {
        self.checked_error_m
    }

    /// Latitude and longitude margins (degrees) around the fitted values
    /// that hold [`Camera::surface_point`]'s: four times the check's largest
    /// disagreement (at least a nanometre), in the check's own measure of
    /// degrees as metres.
    pub(crate) fn margin_deg(&self) -> [f64; 2] {
        let m = 4.0 * self.checked_error_m.max(1e-9);
        let lat = m / M_PER_DEG;
        [lat, lat / self.lat0.to_radians().cos()]
    }

    /// The fitted position of (east, north) (metres), or `None` outside the
    /// box (where the fit was not checked).
    #[inline(always)]
    pub(crate) fn eval(&self, east: f64, north: f64) -> Option<Geodetic> {
        let x = (east - self.centre[0]) * self.inv_half[0];
        let y = (north - self.centre[1]) * self.inv_half[1];
        if !(x.abs() <= 1.0 && y.abs() <= 1.0) {
            return None;
        }
        let (xp, yp) = (powers(x), powers(y));
        let [lat, lon] = poly2(&self.latlon, &xp, &yp);
        let h = match &self.h {
            Height::Constant(h) => *h,
            Height::Fitted(c) => {
                let c2: [[f64; 2]; TERMS] = core::array::from_fn(|t| [c[t], 0.0]);
                poly2(&c2, &xp, &yp)[0]
            }
        };
        Some(Geodetic::new(self.lat0 + lat, wrap180(self.lon0 + lon), h))
    }
}

impl SurfaceFit {
    /// [`SurfaceFit::eval`] at [`LANES`] points at once — lane by lane the
    /// same operations in the same order, so the same bits — `None` in a
    /// lane outside the box.
    #[inline(always)]
    pub(crate) fn eval_lanes(&self, east: Lanes, north: Lanes) -> [Option<Geodetic>; LANES] {
        let x = (east - self.centre[0]) * self.inv_half[0];
        let y = (north - self.centre[1]) * self.inv_half[1];
        let (xp, yp) = (powers(x), powers(y));
        let mut out = [None; LANES];
        let lat = poly_lanes(&self.latlon, 0, &xp, &yp);
        let lon = poly_lanes(&self.latlon, 1, &xp, &yp);
        let h = match &self.h {
            Height::Constant(h) => Lanes([*h; LANES]),
            Height::Fitted(c) => {
                let c2: [[f64; 2]; TERMS] = core::array::from_fn(|t| [c[t], 0.0]);
                poly_lanes(&c2, 0, &xp, &yp)
            }
        };
        for (k, o) in out.iter_mut().enumerate() {
            let (Some(&xk), Some(&yk), Some(&a), Some(&b), Some(&hk)) = (
                x.0.get(k),
                y.0.get(k),
                lat.0.get(k),
                lon.0.get(k),
                h.0.get(k),
            ) else {
                continue;
            };
            if xk.abs() <= 1.0 && yk.abs() <= 1.0 {
                *o = Some(Geodetic::new(self.lat0 + a, wrap180(self.lon0 + b), hk));
            }
        }
        out
    }
}

/// Component `which` of [`poly2`] for [`LANES`] points, in its order.
#[inline(always)]
fn poly_lanes(
    c: &[[f64; 2]; TERMS],
    which: usize,
    xp: &[Lanes; DEGREE + 1],
    yp: &[Lanes; DEGREE + 1],
) -> Lanes {
    let zero = Lanes([0.0; LANES]);
    let mut rows = [zero; DEGREE + 1];
    let mut t = 0;
    for (i, row) in rows.iter_mut().enumerate() {
        let len = DEGREE + 1 - i;
        let mut terms = [zero; DEGREE + 1];
        for (j, term) in terms.iter_mut().enumerate().take(len) {
            let cij = c.get(t + j).map_or(0.0, |p| p[which & 1]);
            *term = yp[j] * cij;
        }
        t += len;
        *row = tree_sum(&terms, len) * xp[i];
    }
    tree_sum(&rows, DEGREE + 1)
}

/// Σ_{i+j ≤ DEGREE} c_ij x^i y^j for two polynomials at once, from the
/// powers `xp`, `yp`: every product is independent and the sums are pairwise
/// trees, so the dependency chain is a few operations long (a Horner or
/// Clenshaw scheme chains all 21 terms).
#[inline(always)]
fn poly2(c: &[[f64; 2]; TERMS], xp: &[f64; DEGREE + 1], yp: &[f64; DEGREE + 1]) -> [f64; 2] {
    let mut rows = [[0.0f64; 2]; DEGREE + 1];
    let mut t = 0;
    for (i, row) in rows.iter_mut().enumerate() {
        let len = DEGREE + 1 - i;
        let mut terms = [[0.0f64; 2]; DEGREE + 1];
        for (j, term) in terms.iter_mut().enumerate().take(len) {
            *term = [c[t + j][0] * yp[j], c[t + j][1] * yp[j]];
        }
        t += len;
        let s = tree_sum(&terms, len);
        *row = [s[0] * xp[i], s[1] * xp[i]];
    }
    tree_sum(&rows, DEGREE + 1)
}

/// The sum of the first `len` (1 ≤ len ≤ 6) of `a`, pairwise:
/// ((a0 + a1) + (a2 + a3)) + (a4 + a5) for six.
#[inline(always)]
fn tree_sum<T: Sum2>(a: &[T; DEGREE + 1], len: usize) -> T {
    let head = || a[0].add2(a[1]).add2(a[2].add2(a[3]));
    match len {
        1 => a[0],
        2 => a[0].add2(a[1]),
        3 => a[0].add2(a[1]).add2(a[2]),
        4 => head(),
        5 => head().add2(a[4]),
        _ => head().add2(a[4].add2(a[5])),
    }
}

/// What [`tree_sum`] adds: a latitude/longitude pair, or [`LANES`] values.
trait Sum2: Copy {
    fn add2(self, o: Self) -> Self;
}
impl Sum2 for [f64; 2] {
    #[inline(always)]
    fn add2(self, o: Self) -> Self {
        [self[0] + o[0], self[1] + o[1]]
    }
}
impl Sum2 for Lanes {
    #[inline(always)]
    fn add2(self, o: Self) -> Self {
        self + o
    }
}

/// 1, x, …, x^DEGREE with the shortest chain (x⁴ = (x²)², x⁵ = x⁴ x).
#[inline(always)]
fn powers<T: Copy + core::ops::Mul<Output = T> + From1>(x: T) -> [T; DEGREE + 1] {
    let x2 = x * x;
    let x4 = x2 * x2;
    [T::one(), x, x2, x2 * x, x4, x4 * x]
}

/// The 1 of [`powers`].
trait From1 {
    fn one() -> Self;
}
impl From1 for f64 {
    #[inline(always)]
    fn one() -> Self {
        1.0
    }
}
impl From1 for Lanes {
    #[inline(always)]
    fn one() -> Self {
        Lanes([1.0; LANES])
    }
}

/// Chebyshev coefficients (T_i(x) T_j(y), i + j ≤ DEGREE, in the order of
/// [`SurfaceFit`]'s terms) → monomial ones (x^k y^l, same order), with
/// T_i(x) = Σ_k t_ik x^k from T_{i+1} = 2x T_i − T_{i−1}. On [−1, 1]² the
/// monomial form of a degree-5 fit loses at most a few bits (|t_ik| ≤ 16).
fn monomial(c: &[f64; TERMS]) -> [f64; TERMS] {
    let mut t = [[0.0f64; DEGREE + 1]; DEGREE + 1];
    t[0][0] = 1.0;
    t[1][1] = 1.0;
    for i in 2..=DEGREE {
        for k in 0..=i {
            let up = if k > 0 { 2.0 * t[i - 1][k - 1] } else { 0.0 };
            t[i][k] = up - t[i - 2][k];
        }
    }
    let index = |i: usize, j: usize| (0..i).map(|r| DEGREE + 1 - r).sum::<usize>() + j;
    let mut m = [0.0f64; TERMS];
    for i in 0..=DEGREE {
        for j in 0..=DEGREE - i {
            let cij = c[index(i, j)];
            for k in 0..=i {
                for l in 0..=j {
                    m[index(k, l)] += cij * t[i][k] * t[j][l];
                }
            }
        }
    }
    m
}

/// An angle in degrees wrapped into (−180, 180].
#[inline]
fn wrap180(d: f64) -> f64 {
    if d > 180.0 {
        d - 360.0
    } else if d <= -180.0 {
        d + 360.0
    } else {
        d
    }
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    /// The fit for four points at once is the fit one point at a time, bit
    /// for bit, inside the box; and nothing outside it.
    #[test]
    fn lanes_evaluate_the_fit_bit_for_bit() {
        let camera = shorefix_config::load_str(
            "[camera]\nwidth = 320\nheight = 180\nfx = 175.0\nfy = 174.9\ncx = 160.1\ncy = 89.8\n\
             [pose]\ncamera = { lat = 50.7361, lon = -1.9792, h = 248.0 }\nyaw = 215.0\npitch = -4.5\nroll = 0.3\n\
             [surface]\nheight = 48.2\nrefraction = 0.13\n",
        )
        .expect("camera");
        let fit = SurfaceFit::new(&camera, (-30e3, 2e3), (-40e3, 1e3)).expect("a fit");
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..500 {
            let east: [f64; LANES] = core::array::from_fn(|_| -31e3 + 34e3 * rnd());
            let north: [f64; LANES] = core::array::from_fn(|_| -41e3 + 43e3 * rnd());
            let got = fit.eval_lanes(Lanes(east), Lanes(north));
            for (k, g) in got.iter().enumerate() {
                let want = fit.eval(east[k], north[k]);
                let bits = |x: Option<Geodetic>| {
                    x.map(|p| (p.lat_deg.to_bits(), p.lon_deg.to_bits(), p.h_m.to_bits()))
                };
                assert_eq!(bits(*g), bits(want), "({}, {})", east[k], north[k]);
            }
        }
    }
}
