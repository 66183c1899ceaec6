//! The f64 geodetic position of a map's east/north without a Newton solve
//! per sample: a tiled polynomial fit of [`Camera::surface_point`] over the
//! east/north box of the map's valid pixels, checked against it when the map
//! is opened.
//!
//! On the water surface, latitude, longitude and height are analytic
//! functions of (east, north) in the map's ENU frame that vary on the scale
//! of the earth's radius R, so on a tile of half-size L the error of a
//! polynomial of total degree n falls off like L (L/R)ⁿ: at degree
//! [`DEGREE`] one tile over the 53 km of the bundled `cliff200` camera's 4K
//! map leaves 4e-8 m (measured with pymap3d, and by the check), so one tile
//! is the usual case; a box 4 × larger (200 km) takes 4 × 4. The box is cut into a uniform grid of
//! tiles, the coarsest of 1, 2, 4, …, [`MAX_SPLIT`] along its longer side
//! whose check is within [`FIT_AIM_M`] (else the finest within
//! [`FIT_TOL_M`]). Each tile's fit is the discrete Chebyshev projection on
//! [`NODES`] × [`NODES`] first-kind nodes (exact for degrees below [`NODES`]
//! in each variable; no linear solve), truncated to total degree [`DEGREE`]
//! and rewritten in monomials of the tile's normalised coordinates (exact
//! arithmetic apart, the same polynomial), evaluated for latitude and
//! longitude side by side, two rows of each at a time, in four lanes
//! ([`poly2`]; [`poly2_avx2`] the same in AVX2 registers). A grid is kept
//! only when, on a [`CHECK`] × [`CHECK`] grid over every tile (edges
//! included) and at its nodes, it agrees with [`Camera::surface_point`] to
//! [`FIT_TOL_M`] in position and height; otherwise (a box reaching near a
//! pole, a surface point that does not exist) the sampler keeps calling
//! `surface_point`.

use rayon::prelude::*;
use shorefix_core::surface::Surface;
use shorefix_core::{Camera, Geodetic};

/// Total degree of each tile's polynomial.
pub(crate) const DEGREE: usize = 5;
/// Terms x^i y^j with i + j ≤ DEGREE.
const TERMS: usize = (DEGREE + 1) * (DEGREE + 2) / 2;
/// First-kind Chebyshev nodes per axis of a tile.
pub(crate) const NODES: usize = 8;
/// Points per axis of a tile's acceptance check (uniform, edges included).
pub(crate) const CHECK: usize = 17;
/// The largest disagreement with [`Camera::surface_point`] accepted: 0.1 mm
/// horizontally (latitude and longitude as metres on the ellipsoid's
/// radii) and in height; readers must rebuild positions to the millimetre.
pub(crate) const FIT_TOL_M: f64 = 1e-4;
/// The disagreement the tiling aims at: a tenth of a micrometre, small
/// enough that the map walk's f32 rounding almost never needs
/// `surface_point` ([`SurfaceFit::margin_deg`]).
pub(crate) const FIT_AIM_M: f64 = 1e-7;
/// Tiles along the box's longer side at most.
pub(crate) const MAX_SPLIT: usize = 32;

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

/// Row pairs of a [`Poly`]: rows (powers of s) 2p and 2p + 1, p < PAIRS.
const PAIRS: usize = DEGREE / 2 + 1;
/// The index of row pair p's first coefficient in a [`Poly`]: the pairs
/// before it hold DEGREE + 1 − 2q coefficients each (their longer row's).
#[inline(always)]
const fn pair_start(p: usize) -> usize {
    p * (DEGREE + 1) - p * p.saturating_sub(1)
}
/// Coefficients in a [`Poly`].
const QUADS: usize = pair_start(PAIRS);

/// One tile's polynomial of a pair of values (a, b) in the tile's normalised
/// coordinates (s, t) ∈ [−1, 1]², Σ_{i+j ≤ DEGREE} c_ij s^i t^j, laid out for
/// four-wide registers: row pair p (rows i = 2p and 2p + 1), then t^j, j =
/// 0…DEGREE − 2p, as [a_2p,j, b_2p,j, a_2p+1,j, b_2p+1,j] (zero past the
/// shorter row's end). See [`pack`] and [`poly2`].
type Poly = [Quad; QUADS];

/// Four lanes of a [`Poly`]'s evaluation.
type Quad = [f64; 4];

/// The height of the surface points: the surface's own height for the
/// ellipsoid of constant height, a fit per tile (the first of each pair)
/// for the paper's plane.
#[derive(Clone, Debug)]
enum Height {
    Constant(f64),
    Fitted(Vec<Poly>),
}

/// The fitted position of one layer's surface over an east/north box.
#[derive(Clone, Debug)]
pub(crate) struct SurfaceFit {
    /// X = scale · east + offset (and the same for Y and north): the box's
    /// coordinates in half-tiles, −1 at its west (south) edge, tile c
    /// spanning [2c − 1, 2c + 1], so that in a tile s = X − 2c.
    scale: [f64; 2],
    offset: [f64; 2],
    /// The last tile's column and row, as f64 — in X and Y also the box's
    /// centre lines.
    last: [f64; 2],
    /// The box's half-widths in X and Y (columns, rows, grown by a 1e-12
    /// part so that a point on the edge rounded a few ulps out is still in).
    half: [f64; 2],
    /// Tiles per row of the grid.
    cols: usize,
    /// (lat, lon) in degrees, per tile, rows of tiles from south to north,
    /// west to east within a row: fits of the offsets from the frame
    /// origin, the origin then added to their constant terms.
    latlon: Vec<Poly>,
    h: Height,
    /// The frame origin's latitude and longitude, degrees.
    lat0: f64,
    lon0: f64,
    /// The largest disagreement found by the check, metres.
    checked_error_m: f64,
}

impl SurfaceFit {
    /// Fits `camera`'s surface over east ∈ `east`, north ∈ `north` (metres,
    /// min ≤ max): the coarsest tiling within [`FIT_AIM_M`], else the finest
    /// within [`FIT_TOL_M`], else `None` (some node or check point has no
    /// surface point, or every tiling is off by more than [`FIT_TOL_M`]).
    pub(crate) fn new(camera: &Camera, east: (f64, f64), north: (f64, f64)) -> Option<Self> {
        // A box at least 1 m across, so a single valid pixel fits too.
        let span = |(lo, hi): (f64, f64)| {
            let c = 0.5 * (lo + hi);
            let half = (0.5 * (hi - lo)).max(0.5);
            (c - half, 2.0 * half)
        };
        let ((e0, we), (n0, wn)) = (span(east), span(north));
        if ![e0, we, n0, wn].iter().all(|x| x.is_finite()) {
            return None;
        }
        let mut finest = None;
        let mut split = 1;
        while split <= MAX_SPLIT {
            // Tiles as square as the box allows, `split` along its longer side.
            let across = |w: f64, other: f64| {
                if w >= other {
                    split
                } else {
                    ((split as f64 * w / other).round() as usize).clamp(1, split)
                }
            };
            let tiles = [across(we, wn), across(wn, we)];
            if let Some(fit) = Self::tiled(camera, [e0, n0], [we, wn], tiles) {
                if fit.checked_error_m <= FIT_AIM_M {
                    return Some(fit);
                }
                finest = Some(fit);
            }
            split *= 2;
        }
        finest
    }

    /// The fit on `tiles` (columns, rows) over the box from `corner`
    /// (metres) of size `size` (metres), if every tile passes its check.
    fn tiled(camera: &Camera, corner: [f64; 2], size: [f64; 2], tiles: [usize; 2]) -> Option<Self> {
        let origin = camera.frame_origin();
        let tile_m = [size[0] / tiles[0] as f64, size[1] / tiles[1] as f64];
        let scale = [2.0 / tile_m[0], 2.0 / tile_m[1]];
        let n = [tiles[0] as f64, tiles[1] as f64];
        let mut fit = SurfaceFit {
            scale,
            offset: [-(corner[0] * scale[0] + 1.0), -(corner[1] * scale[1] + 1.0)],
            last: [n[0] - 1.0, n[1] - 1.0],
            half: [n[0] * (1.0 + 1e-12), n[1] * (1.0 + 1e-12)],
            cols: tiles[0],
            latlon: Vec::new(),
            h: Height::Constant(0.0),
            lat0: origin.lat_deg,
            lon0: origin.lon_deg,
            checked_error_m: 0.0,
        };
        // Tile (c, r) covers east ∈ corner + [c, c + 1] tile_m, and so on.
        let tile_box = |k: usize| {
            let (c, r) = (k % tiles[0], k / tiles[0]);
            let centre = [
                corner[0] + (c as f64 + 0.5) * tile_m[0],
                corner[1] + (r as f64 + 0.5) * tile_m[1],
            ];
            (centre, [0.5 * tile_m[0], 0.5 * tile_m[1]])
        };
        let fits: Vec<(Poly, Poly)> = (0..tiles[0] * tiles[1])
            .into_par_iter()
            .map(|k| {
                let (centre, half) = tile_box(k);
                fit_tile(camera, fit.lat0, fit.lon0, centre, half)
            })
            .collect::<Option<_>>()?;
        let (latlon, h): (Vec<Poly>, Vec<Poly>) = fits.into_iter().unzip();
        fit.latlon = latlon;
        fit.h = match camera.surface() {
            Surface::Ellipsoid { height_m } => Height::Constant(*height_m),
            Surface::Plane { .. } => Height::Fitted(h),
        };
        // The check, through `eval` itself: a uniform grid over every tile,
        // edges included, and its nodes.
        let nodes = nodes();
        let cos_lat = fit.lat0.to_radians().cos();
        let worst = (0..tiles[0] * tiles[1])
            .into_par_iter()
            .map(|k| {
                let (centre, half) = tile_box(k);
                let at = |x: f64, y: f64| (centre[0] + half[0] * x, centre[1] + half[1] * y);
                let grid = (0..CHECK * CHECK).map(|g| {
                    let step = |i: usize| -1.0 + 2.0 * i as f64 / (CHECK - 1) as f64;
                    at(step(g % CHECK), step(g / CHECK))
                });
                let at_nodes = (0..NODES * NODES).map(|g| at(nodes[g % NODES], nodes[g / NODES]));
                grid.chain(at_nodes).try_fold(0.0f64, |worst, (e, n)| {
                    let err = fit.error_m(camera, cos_lat, e, n)?;
                    (err <= FIT_TOL_M).then_some(worst.max(err))
                })
            })
            .collect::<Option<Vec<f64>>>()?
            .into_iter()
            .fold(0.0, f64::max);
        fit.checked_error_m = worst;
        Some(fit)
    }

    /// The disagreement (metres) of the fit with [`Camera::surface_point`]
    /// at (east, north): latitude and longitude as metres, and height.
    fn error_m(&self, camera: &Camera, cos_lat: f64, east: f64, north: f64) -> Option<f64> {
        let want = camera.surface_point(east, north)?;
        let got = self.eval::<false>(east, north)?;
        let d_lat = (got.lat_deg - want.lat_deg) * M_PER_DEG;
        let d_lon = wrap180(got.lon_deg - want.lon_deg) * M_PER_DEG * cos_lat;
        Some(d_lat.hypot(d_lon).max((got.h_m - want.h_m).abs()))
    }

    /// The largest disagreement with [`Camera::surface_point`] the check
    /// found, metres.
    pub(crate) fn checked_error_m(&self) -> f64 {
        self.checked_error_m
    }

    /// Tiles (columns, rows) of the grid the fit kept.
    #[cfg(test)]
    pub(crate) fn tiles(&self) -> [usize; 2] {
        [self.cols, self.latlon.len() / self.cols]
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
    /// box (where the fit was not checked): the tile holding the point (the
    /// lower one on a tile edge) and its polynomial at the point.
    ///
    /// `FMA`: with fused multiply–adds ([`mad`]; the check is of the plain
    /// build, from which this differs by rounding alone: a few units in the
    /// last place of the degrees, ~1e-9 m).
    #[inline(always)]
    pub(crate) fn eval<const FMA: bool>(&self, east: f64, north: f64) -> Option<Geodetic> {
        let (k, s, t) = self.locate::<FMA>(east, north)?;
        let [lat, lon] = poly2::<FMA>(self.latlon.get(k)?, s, t);
        let h = match &self.h {
            Height::Constant(h) => *h,
            Height::Fitted(tiles) => poly2::<FMA>(tiles.get(k)?, s, t)[0],
        };
        Some(self.geodetic(lat, lon, h))
    }

    /// [`SurfaceFit::eval`] with fused multiply–adds, the polynomials in
    /// four-wide registers ([`poly2_avx2`]): the same bits as
    /// `eval::<true>`, for the sampler's AVX2 + FMA build.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    pub(crate) fn eval_avx2(&self, east: f64, north: f64) -> Option<Geodetic> {
        let (k, s, t) = self.locate::<true>(east, north)?;
        let [lat, lon] = poly2_avx2(self.latlon.get(k)?, s, t);
        let h = match &self.h {
            Height::Constant(h) => *h,
            Height::Fitted(tiles) => poly2_avx2(tiles.get(k)?, s, t)[0],
        };
        Some(self.geodetic(lat, lon, h))
    }

    /// The tile holding (east, north) (metres) and the point's normalised
    /// coordinates (s, t) ∈ [−1, 1]² in it, or `None` outside the box.
    #[inline(always)]
    fn locate<const FMA: bool>(&self, east: f64, north: f64) -> Option<(usize, f64, f64)> {
        // In half-tiles (one multiply–add: the sampler waits on it); in the
        // box when |X − last| ≤ half, last being the centre line (false for
        // NaN).
        let x = mad::<FMA>(east, self.scale[0], self.offset[0]);
        let y = mad::<FMA>(north, self.scale[1], self.offset[1]);
        // Both tests, then one branch (`&`, not `&&`: two lanes of one
        // comparison in the AVX2 build).
        if !(((x - self.last[0]).abs() <= self.half[0])
            & ((y - self.last[1]).abs() <= self.half[1]))
        {
            return None;
        }
        // One tile (the usual case): X and Y are s and t.
        if self.latlon.len() == 1 {
            return Some((0, x, y));
        }
        // The tile's column c, row r and index k: small non-negative
        // integers, exact in f64; X − 2c is exact.
        let (c, r) = (
            tile_of::<FMA>((x + 1.0) * 0.5, self.last[0]),
            tile_of::<FMA>((y + 1.0) * 0.5, self.last[1]),
        );
        let k = mad::<FMA>(r, self.cols as f64, c) as u32 as usize;
        Some((k, mad::<FMA>(-2.0, c, x), mad::<FMA>(-2.0, r, y)))
    }

    /// The position of fitted (lat, lon) (degrees) at height `h` (metres).
    #[inline(always)]
    fn geodetic(&self, lat: f64, lon: f64, h: f64) -> Geodetic {
        Geodetic::new(lat, wrap180(lon), h)
    }
}

/// The tile (as f64) holding coordinate `x` ∈ [0, last + 1] (in tiles, a
/// rounding past either end allowed): ⌊x⌋ clamped to the tiles. With `FMA`
/// (a build that also has the rounding instructions) a rounding, else a
/// conversion there and back (which saturates below at 0).
#[inline(always)]
fn tile_of<const FMA: bool>(x: f64, last: f64) -> f64 {
    if FMA {
        x.floor().max(0.0).min(last)
    } else {
        f64::from(x as u32).min(last)
    }
}

/// The NODES first-kind Chebyshev nodes x_k = cos(π (k + ½) / NODES).
fn nodes() -> [f64; NODES] {
    core::array::from_fn(|k| angle(1, k).cos())
}

/// π i (k + ½) / NODES: T_i at node k is its cosine.
fn angle(i: usize, k: usize) -> f64 {
    core::f64::consts::PI * (i as f64) * (k as f64 + 0.5) / NODES as f64
}

/// The fit of one tile of centre `centre` and half-size `half` (metres):
/// the Chebyshev projection of (lat − lat0, lon − lon0, h) on the tile's
/// nodes, truncated to total degree [`DEGREE`], in monomials, lat0 and lon0
/// then added to the constant terms: (lat, lon) pairs and (h, 0) pairs;
/// `None` when a node has no surface point.
fn fit_tile(
    camera: &Camera,
    lat0: f64,
    lon0: f64,
    centre: [f64; 2],
    half: [f64; 2],
) -> Option<(Poly, Poly)> {
    let nodes = nodes();
    let mut values = [[[0.0f64; 3]; NODES]; NODES];
    for (k, &x) in nodes.iter().enumerate() {
        for (l, &y) in nodes.iter().enumerate() {
            let g = camera.surface_point(centre[0] + half[0] * x, centre[1] + half[1] * y)?;
            values[k][l] = [g.lat_deg - lat0, wrap180(g.lon_deg - lon0), g.h_m];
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
    let [mut lat, mut lon, h] = coeff.map(|c| monomial(&c));
    // The origin into the constant terms: one addition less per sample (the
    // sums then round at the position's magnitude, ~1e-14 degrees).
    lat[0] += lat0;
    lon[0] += lon0;
    Some((pack(&lat, &lon), pack(&h, &[0.0; TERMS])))
}

/// Two polynomials' monomial coefficients (s^i t^j in the order of
/// [`row_start`]) as a [`Poly`].
fn pack(a: &[f64; TERMS], b: &[f64; TERMS]) -> Poly {
    let mut poly = [[0.0f64; 4]; QUADS];
    for p in 0..PAIRS {
        let i = 2 * p;
        for j in 0..=DEGREE - i {
            let lower = [a[row_start(i) + j], b[row_start(i) + j]];
            // Row i + 1 is one coefficient shorter (or absent).
            let upper = if i < DEGREE && j < DEGREE - i {
                [a[row_start(i + 1) + j], b[row_start(i + 1) + j]]
            } else {
                [0.0; 2]
            };
            poly[pair_start(p) + j] = [lower[0], lower[1], upper[0], upper[1]];
        }
    }
    poly
}

/// Σ_{i+j ≤ DEGREE} c_ij s^i t^j for a pair of polynomials, four lanes at a
/// time: each row pair (rows 2p and 2p + 1 side by side) in t by Estrin's
/// scheme, (c0 + c1 t) + t² (c2 + c3 t) + t⁴ (c4 + c5 t); the pairs summed
/// by Horner in s², R_0 + s² (R_1 + s² R_2), whose halves are then (even
/// rows) + s (odd rows) — eleven four-wide multiply–adds and one two-wide
/// for degree 5; fused when `FMA` ([`mad`]). The sampler waits on this
/// chain, so it is kept short: the highest pair, ready first, is taken
/// first. (Loops over constants and `#[inline(always)]` helpers, no
/// closures: it is inlined into the map walk's and the sampler's builds
/// for AVX2.)
#[inline(always)]
fn poly2<const FMA: bool>(c: &Poly, s: f64, t: f64) -> [f64; 2] {
    const { assert!(DEGREE <= 5, "three pairs a row") };
    let (t2, s2) = (t * t, s * s);
    let t4 = t2 * t2;
    let mut rows = [[0.0f64; 4]; PAIRS];
    let mut p = 0;
    while p < PAIRS {
        rows[p] = estrin::<FMA>(c, pair_start(p), DEGREE + 1 - 2 * p, [t, t2, t4]);
        p += 1;
    }
    // Horner in s² from the highest pair: the shorter pairs are ready first.
    let mut w = rows[PAIRS - 1];
    let mut p = PAIRS - 1;
    while p > 0 {
        p -= 1;
        w = mad4::<FMA>(w, s2, rows[p]);
    }
    [mad::<FMA>(w[2], s, w[0]), mad::<FMA>(w[3], s, w[1])]
}

/// [`poly2::<true>`] in four-wide registers: the same fused multiply–adds
/// on the same lanes in the same order, so the same bits (checked by
/// `poly2_avx2_is_poly2_fused`); the compiler splits the portable loops
/// into two-wide halves.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn poly2_avx2(c: &Poly, s: f64, t: f64) -> [f64; 2] {
    use std::arch::x86_64::{
        __m256d, _mm256_castpd256_pd128, _mm256_extractf128_pd, _mm256_fmadd_pd, _mm256_loadu_pd,
        _mm256_set1_pd, _mm_fmadd_pd, _mm_set1_pd, _mm_storeu_pd,
    };
    const { assert!(DEGREE == 5, "written out for three row pairs of 6, 4, 2") };
    let (t2, s2) = (t * t, s * s);
    let t4 = t2 * t2;
    // Coefficient k (< QUADS) as a register (a macro, not a closure: the
    // loads stay in this function's AVX build).
    macro_rules! q {
        ($k:expr) => {{
            let lanes: &[f64; 4] = &c[$k];
            // SAFETY: the pointer is to four f64, read unaligned.
            let v: __m256d = unsafe { _mm256_loadu_pd(lanes.as_ptr()) };
            v
        }};
    }
    let (vt, vt2, vt4) = (_mm256_set1_pd(t), _mm256_set1_pd(t2), _mm256_set1_pd(t4));
    // Row pairs in t, as `estrin`: (c0 + c1 t) + t² (c2 + c3 t) + t⁴ (c4 + c5 t).
    let mut r0 = _mm256_fmadd_pd(q!(1), vt, q!(0));
    r0 = _mm256_fmadd_pd(_mm256_fmadd_pd(q!(3), vt, q!(2)), vt2, r0);
    r0 = _mm256_fmadd_pd(_mm256_fmadd_pd(q!(5), vt, q!(4)), vt4, r0);
    let mut r1 = _mm256_fmadd_pd(q!(7), vt, q!(6));
    r1 = _mm256_fmadd_pd(_mm256_fmadd_pd(q!(9), vt, q!(8)), vt2, r1);
    let r2 = _mm256_fmadd_pd(q!(11), vt, q!(10));
    // The pairs in s², as `poly2`: R_0 + s² (R_1 + s² R_2).
    let vs2 = _mm256_set1_pd(s2);
    let w = _mm256_fmadd_pd(_mm256_fmadd_pd(r2, vs2, r1), vs2, r0);
    // Even rows + s · odd rows.
    let even = _mm256_castpd256_pd128(w);
    let odd = _mm256_extractf128_pd::<1>(w);
    let mut out = [0.0f64; 2];
    // SAFETY: `out` holds two f64.
    unsafe { _mm_storeu_pd(out.as_mut_ptr(), _mm_fmadd_pd(odd, _mm_set1_pd(s), even)) };
    out
}

/// Σ_{j < len} a[start + j] x^j (len ≤ 6) from x, x², x⁴ (see [`poly2`]).
#[inline(always)]
fn estrin<const FMA: bool>(a: &[Quad], start: usize, len: usize, [x, x2, x4]: [f64; 3]) -> Quad {
    let mut r = pair::<FMA>(a, start, len, 0, x).unwrap_or([0.0; 4]);
    if let Some(p) = pair::<FMA>(a, start, len, 1, x) {
        r = mad4::<FMA>(p, x2, r);
    }
    if let Some(p) = pair::<FMA>(a, start, len, 2, x) {
        r = mad4::<FMA>(p, x4, r);
    }
    r
}

/// Pair m of [`estrin`]: a_2m + a_2m+1 x (a_2m alone at an odd end), over
/// the terms a[start + j], j < len.
#[inline(always)]
fn pair<const FMA: bool>(a: &[Quad], start: usize, len: usize, m: usize, x: f64) -> Option<Quad> {
    let j = 2 * m;
    if j + 1 < len {
        Some(mad4::<FMA>(a[start + j + 1], x, a[start + j]))
    } else if j < len {
        Some(a[start + j])
    } else {
        None
    }
}

/// The index of term s^i t^0 in a list of monomial coefficients (rows of
/// DEGREE + 1 − i terms).
#[inline(always)]
const fn row_start(i: usize) -> usize {
    i * (DEGREE + 1) - i * (i.saturating_sub(1)) / 2
}

/// a x + b, lane by lane.
#[inline(always)]
fn mad4<const FMA: bool>(a: Quad, x: f64, b: Quad) -> Quad {
    let mut r = b;
    let mut k = 0;
    while k < 4 {
        r[k] = mad::<FMA>(a[k], x, b[k]);
        k += 1;
    }
    r
}

/// a b + c: one fused multiply–add (a single rounding) when `FMA` — for
/// builds whose CPU has the instruction; `f64::mul_add` elsewhere is a
/// slow library call — else a product and a sum.
#[inline(always)]
pub(crate) fn mad<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA {
        a.mul_add(b, c)
    } else {
        a * b + c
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

    /// Estrin's scheme is the sum of the terms, fused or not.
    #[test]
    fn estrin_is_the_sum_of_the_terms() {
        let a: [f64; TERMS] = core::array::from_fn(|k| 0.5 + k as f64);
        let b: [f64; TERMS] = core::array::from_fn(|k| -(k as f64) * 0.25);
        let c = pack(&a, &b);
        for &(s, t) in &[(0.3, -0.7), (-1.0, 1.0), (0.99, 0.01)] {
            let mut want = [0.0f64; 2];
            let mut k = 0;
            for i in 0..=DEGREE {
                for j in 0..=DEGREE - i {
                    let w = f64::powi(s, i as i32) * f64::powi(t, j as i32);
                    want = [want[0] + a[k] * w, want[1] + b[k] * w];
                    k += 1;
                }
            }
            let got = poly2::<false>(&c, s, t);
            let fused = poly2::<true>(&c, s, t);
            for (g, w) in got.iter().chain(&fused).zip(want.iter().cycle()) {
                assert!(
                    (g - w).abs() <= 1e-12 * w.abs().max(1.0),
                    "({s}, {t}): {g} vs {w}"
                );
            }
        }
    }

    /// The four-wide build of the polynomial is the fused portable one, bit
    /// for bit, over random coefficients of every size and points inside
    /// and outside [−1, 1]².
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn poly2_avx2_is_poly2_fused() {
        if !crate::avx2_fma_or_skip("poly2_avx2_is_poly2_fused") {
            return;
        }
        let mut uniform = crate::uniform(0x2545_f491_4f6c_dd1d);
        let mut rnd = move || uniform() * 2.0 - 1.0;
        for k in 0..2000 {
            let scale = 10f64.powi(k % 9 - 6);
            let a: [f64; TERMS] = core::array::from_fn(|_| rnd() * scale);
            let b: [f64; TERMS] = core::array::from_fn(|_| rnd() * scale);
            let c = pack(&a, &b);
            let (s, t) = (rnd() * 1.2, rnd() * 1.2);
            // SAFETY: the CPU has AVX2 and FMA, checked above.
            let wide = unsafe { poly2_avx2(&c, s, t) };
            let plain = poly2::<true>(&c, s, t);
            assert_eq!(
                wide.map(f64::to_bits),
                plain.map(f64::to_bits),
                "({s}, {t})"
            );
        }
    }

    /// A box too large for one tile is tiled, and each tile is within the
    /// aim; a small box is one tile.
    #[test]
    fn large_boxes_are_tiled_to_the_aim() {
        let camera = shorefix_config::load_str(
            "[camera]\nwidth = 320\nheight = 180\nfx = 175.0\nfy = 174.9\ncx = 160.1\ncy = 89.8\n\
             [pose]\ncamera = { lat = 50.7361, lon = -1.9792, h = 248.0 }\nyaw = 215.0\npitch = -4.5\nroll = 0.3\n\
             [surface]\nheight = 48.2\nrefraction = 0.13\n",
        )
        .expect("camera");
        // The bundled cliff200 camera's 4K map box: one tile.
        let small = SurfaceFit::new(&camera, (-45e3, 8e3), (-48e3, 3e3)).expect("a fit");
        assert_eq!(small.tiles(), [1, 1]);
        let large = SurfaceFit::new(&camera, (-150e3, 50e3), (-160e3, 30e3)).expect("a fit");
        let [c, r] = large.tiles();
        assert!(c > 1 && r > 1, "{c} x {r} tiles");
        assert!(
            large.checked_error_m() <= FIT_AIM_M,
            "{}",
            large.checked_error_m()
        );
        assert!(
            small.checked_error_m() <= FIT_AIM_M,
            "{}",
            small.checked_error_m()
        );
    }
}
