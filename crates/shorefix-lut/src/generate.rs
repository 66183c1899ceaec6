//! The CPU generator: the f64 core at every pixel centre, on all cores,
//! each row walked with [`Camera::locate_near`], [`LANES`] rows side by side
//! ([`Camera::locate_lanes_local`]: the crossing to the refinement's
//! tolerance with one height evaluation a pixel), latitude and longitude
//! from east/north through the fitted surface ([`MapWalk`]).

use rayon::prelude::*;
use shorefix_core::{Camera, Fix, LocalFix, LocateError, ScanHint, Sigmas, LANES};

use crate::channels::{check_slices, pixel_count};
use crate::surface_fit::{Extent, SurfaceFit};
use crate::{Channel, Channels, LutError};

/// Rows per progress report. Rows inside a band are spread over the rayon
/// pool one row at a time, so a band of sky (all NaN, cheap) next to a band of
/// sea balances; a band boundary is a barrier, and 32 rows of a 4K frame
/// (≈ 120 k pixels, ≈ 10 ms on two cores) keep that idle tail small.
const BAND_ROWS: usize = 32;

/// The seven map values of pixel centre (u, v) = (i, j), in
/// [`crate::Channel::ALL`] order; NaN in all seven when the ray reaches no
/// water or the distortion inverse does not converge.
#[must_use]
pub fn locate_pixel(camera: &Camera, i: u32, j: u32) -> [f32; 7] {
    locate_pixel_near(camera, i, j, &mut ScanHint::default())
}

/// [`locate_pixel`] along a row: [`Camera::locate_near`] with the row's
/// `hint` (the distortion inverse starts from the previous pixels' answers,
/// [`shorefix_core::Lens::undistort_scan`]).
fn locate_pixel_near(camera: &Camera, i: u32, j: u32, hint: &mut ScanHint) -> [f32; 7] {
    values(camera.locate_near(f64::from(i), f64::from(j), hint))
}

/// A fix's seven map values, rounded to f32; NaN in all seven for none.
#[inline]
fn values(fix: Result<Fix, LocateError>) -> [f32; 7] {
    match fix {
        Ok(f) => [
            f.lat_deg as f32,
            f.lon_deg as f32,
            f.east_m as f32,
            f.north_m as f32,
            f.range_m as f32,
            f.footprint_along_m as f32,
            f.footprint_cross_m as f32,
        ],
        Err(_) => [f32::NAN; 7],
    }
}

/// A camera ready for the map walk: with the fit of its surface over the
/// east/north box its image covers, from which the walk takes each pixel's
/// f32 latitude and longitude — the f32 nearest to the fitted value when the
/// fit's margin ([`SurfaceFit::margin_deg`]) rounds to the same f32 on both
/// sides, so the f32 nearest to [`Camera::surface_point`]'s; else
/// `surface_point`'s own. Without a fit (refused: a box near a pole, …) the
/// walk is [`Camera::locate_lanes`]'s, with the core's own latitude and
/// longitude.
pub(crate) struct MapWalk<'a> {
    camera: &'a Camera,
    fit: Option<(SurfaceFit, [f64; 2])>,
}

/// Grid step (pixels) of the survey that finds the east/north box of a map
/// before its walk ([`MapWalk::new`]).
const SURVEY_STEP: u32 = 32;

impl<'a> MapWalk<'a> {
    /// Surveys `camera`'s image — every [`SURVEY_STEP`]-th pixel of every
    /// [`SURVEY_STEP`]-th row, and the last pixel on the water between
    /// neighbouring survey pixels of which one is and one is not (found by
    /// bisection: the horizon's far points) — and fits its surface over the
    /// box of their east/north, widened by 2 % and a metre. A pixel of the
    /// map outside that box gets `surface_point`'s latitude and longitude.
    pub(crate) fn new(camera: &'a Camera) -> Self {
        let (w, h) = (camera.lens().width, camera.lens().height);
        let axis = |n: u32| -> Vec<u32> {
            let mut a: Vec<u32> = (0..n).step_by(SURVEY_STEP as usize).collect();
            if a.last() != Some(&(n - 1)) {
                a.push(n - 1);
            }
            a
        };
        let (cols, rows) = (axis(w), axis(h));
        let fix = |i: u32, j: u32| camera.locate(f64::from(i), f64::from(j)).ok();
        // The last pixel on the water going from `from` (on it) towards `to`
        // (not), along one axis.
        let edge = |from: (u32, u32), to: (u32, u32)| -> Option<Fix> {
            let (mut good, mut bad) = (from, to);
            let mut best = fix(good.0, good.1)?;
            loop {
                let mid = ((good.0 + bad.0) / 2, (good.1 + bad.1) / 2);
                if mid == good || mid == bad {
                    return Some(best);
                }
                match fix(mid.0, mid.1) {
                    Some(f) => (good, best) = (mid, f),
                    None => bad = mid,
                }
            }
        };
        // Each survey pixel located once; then each pair of neighbours (to
        // the right, below) with one on the water and one not bisected.
        let grid: Vec<Vec<Option<Fix>>> = rows
            .par_iter()
            .map(|&j| cols.iter().map(|&i| fix(i, j)).collect())
            .collect();
        let at = |r: usize, c: usize| -> Option<(u32, u32, bool)> {
            let on = grid.get(r)?.get(c)?.is_some();
            Some((*cols.get(c)?, *rows.get(r)?, on))
        };
        let extent = grid
            .par_iter()
            .enumerate()
            .map(|(r, line)| {
                let mut b = Extent::EMPTY;
                for (c, here) in line.iter().enumerate() {
                    if let Some(f) = here {
                        b = b.with(f.east_m, f.north_m);
                    }
                    let Some((i, j, on)) = at(r, c) else { continue };
                    for (i2, j2, there) in [at(r, c + 1), at(r + 1, c)].into_iter().flatten() {
                        let far = match (on, there) {
                            (true, false) => edge((i, j), (i2, j2)),
                            (false, true) => edge((i2, j2), (i, j)),
                            _ => None,
                        };
                        if let Some(f) = far {
                            b = b.with(f.east_m, f.north_m);
                        }
                    }
                }
                b
            })
            .reduce(|| Extent::EMPTY, Extent::union);
        let fit = extent
            .bounds()
            .and_then(|(e, n)| {
                let widen = |(lo, hi): (f64, f64)| {
                    let m = 0.02 * (hi - lo) + 1.0;
                    (lo - m, hi + m)
                };
                SurfaceFit::new(camera, widen(e), widen(n))
            })
            .map(|f| {
                let margin = f.margin_deg();
                (f, margin)
            });
        MapWalk { camera, fit }
    }

    /// The f32 latitude and longitude of the surface point at (east, north)
    /// (metres) from its fitted latitude and longitude `fitted` (degrees;
    /// `None` outside the fit's box); `None` when it has no surface point.
    #[inline(always)]
    fn lat_lon(&self, east_m: f64, north_m: f64, fitted: Option<(f64, f64)>) -> Option<(f32, f32)> {
        if let (Some((_, [m_lat, m_lon])), Some((lat, lon))) = (&self.fit, fitted) {
            if let (Some(lat), Some(lon)) = (round_within(lat, *m_lat), round_within(lon, *m_lon)) {
                return Some((lat, lon));
            }
        }
        self.solve_lat_lon(east_m, north_m)
    }

    /// [`MapWalk::lat_lon`] by [`Camera::surface_point`], off the fast path.
    #[cold]
    #[inline(never)]
    fn solve_lat_lon(&self, east_m: f64, north_m: f64) -> Option<(f32, f32)> {
        let g = self.camera.surface_point(east_m, north_m)?;
        Some((g.lat_deg as f32, g.lon_deg as f32))
    }

    /// The seven values of each of [`Camera::locate_lanes_local`]'s fixes of
    /// pixels (u[k], v[k]), the fit evaluated for each ([`SurfaceFit::eval`];
    /// plain loops, no closures: those are not inlined into the AVX2 build).
    #[inline(always)]
    fn values_lanes(
        &self,
        fixes: [Result<LocalFix, LocateError>; LANES],
        u: [f64; LANES],
        v: [f64; LANES],
    ) -> [[f32; 7]; LANES] {
        let (mut east, mut north) = ([0.0; LANES], [0.0; LANES]);
        for ((e, n), f) in east.iter_mut().zip(north.iter_mut()).zip(&fixes) {
            if let Ok(f) = f {
                (*e, *n) = (f.east_m, f.north_m);
            }
        }
        let mut fitted = [None; LANES];
        if let Some((fit, _)) = &self.fit {
            for ((f, &e), &n) in fitted.iter_mut().zip(&east).zip(&north) {
                if let Some(g) = fit.eval::<false>(e, n) {
                    *f = Some((g.lat_deg, g.lon_deg));
                }
            }
        }
        let mut out = [[f32::NAN; 7]; LANES];
        for (((o, f), ll), (&uk, &vk)) in
            out.iter_mut().zip(&fixes).zip(fitted).zip(u.iter().zip(&v))
        {
            let Ok(f) = f else { continue };
            *o = match self.lat_lon(f.east_m, f.north_m, ll) {
                Some((lat, lon)) => [
                    lat,
                    lon,
                    f.east_m as f32,
                    f.north_m as f32,
                    f.range_m as f32,
                    f.footprint_along_m as f32,
                    f.footprint_cross_m as f32,
                ],
                None => values(self.camera.locate(uk, vk)),
            };
        }
        out
    }
}

/// `x` rounded to f32 when `x − margin` and `x + margin` round to the same
/// f32 (so does every value within `margin` of `x`).
#[inline(always)]
fn round_within(x: f64, margin: f64) -> Option<f32> {
    let r = x as f32;
    ((x - margin) as f32 == r && (x + margin) as f32 == r).then_some(r)
}

/// Fills `out` (the seven planes, [`crate::Channel::ALL`] order, each
/// width · height of the camera's image, row-major) with the map of `camera`,
/// using every thread of the current rayon pool. `progress` is called on the
/// calling thread with the number of rows finished so far, after every band
/// of rows and once at the end with the image height.
///
/// Errors (nothing written) when a buffer is not width · height long.
pub fn generate_cpu(
    camera: &Camera,
    out: [&mut [f32]; 7],
    progress: &mut dyn FnMut(u32),
) -> Result<(), LutError> {
    let (width, height) = (camera.lens().width, camera.lens().height);
    let n = pixel_count(width, height)?;
    check_slices(&out.each_ref().map(|s| &**s), n)?;
    let w = width as usize;
    // One entry per row: the seven row slices. 4320 rows × 7 slices is a
    // few hundred kilobytes of pointers, not a copy of the map.
    let mut planes = out.map(|s| s.chunks_exact_mut(w));
    let mut rows: Vec<[&mut [f32]; 7]> = Vec::with_capacity(height as usize);
    while let Some(row) = all_some(planes.each_mut().map(|it| it.next())) {
        rows.push(row);
    }
    let walk = MapWalk::new(camera);
    let mut done = 0u32;
    for (band_index, band) in rows.chunks_mut(BAND_ROWS).enumerate() {
        let j0 = band_index * BAND_ROWS;
        band.par_chunks_mut(LANES)
            .enumerate()
            .for_each(|(k, group)| {
                // j0 + k · LANES < height ≤ u32::MAX.
                fill_rows(&walk, (j0 + k * LANES) as u32, group);
            });
        done += band.len() as u32;
        progress(done);
    }
    Ok(())
}

/// The seven values of every pixel of row `j` into the row slices `row`
/// ([`crate::Channel::ALL`] order), walked left to right with one
/// [`ScanHint`].
pub(crate) fn fill_row(camera: &Camera, j: u32, row: &mut [&mut [f32]; 7]) {
    let [lat, lon, east, north, range, along, cross] = row;
    let cols = lat
        .iter_mut()
        .zip(lon.iter_mut())
        .zip(east.iter_mut())
        .zip(north.iter_mut())
        .zip(range.iter_mut())
        .zip(along.iter_mut())
        .zip(cross.iter_mut());
    let mut hint = ScanHint::default();
    for (i, ((((((lat, lon), east), north), range), along), cross)) in cols.enumerate() {
        // i < width ≤ u32::MAX.
        let [a, b, c, d, e, f, g] = locate_pixel_near(camera, i as u32, j, &mut hint);
        (*lat, *lon, *east, *north, *range, *along, *cross) = (a, b, c, d, e, f, g);
    }
}

/// The seven values of every pixel of rows `j0`, `j0` + 1, … (one entry of
/// `rows` a row, as in [`fill_row`]): [`LANES`] rows at a time walked left
/// to right together with [`Camera::locate_lanes_local`] (with
/// [`Camera::locate_lanes`] when `walk` has no fit), each row with its own
/// [`ScanHint`]; the rows left over one by one. On an x86-64 CPU with AVX2
/// the walk runs compiled for AVX2 (four f64 lanes in one register instead
/// of two): the same operations, so the same bits.
pub(crate) fn fill_rows(walk: &MapWalk<'_>, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    let local = walk.fit.is_some();
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        unsafe {
            if local {
                fill_rows_avx2::<true>(walk, j0, rows)
            } else {
                fill_rows_avx2::<false>(walk, j0, rows)
            }
        };
        return;
    }
    if local {
        fill_rows_baseline::<true>(walk, j0, rows)
    } else {
        fill_rows_baseline::<false>(walk, j0, rows)
    }
}

/// [`fill_rows`] compiled for AVX2; `LOCAL`: with
/// [`Camera::locate_lanes_local`] (`walk` has a fit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fill_rows_avx2<const LOCAL: bool>(walk: &MapWalk<'_>, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    walk_rows::<LOCAL>(walk, j0, rows);
}

/// [`fill_rows`] for the target's baseline instruction set.
pub(crate) fn fill_rows_baseline<const LOCAL: bool>(
    walk: &MapWalk<'_>,
    j0: u32,
    rows: &mut [[&mut [f32]; 7]],
) {
    walk_rows::<LOCAL>(walk, j0, rows);
}

/// The body of [`fill_rows`], inlined into each instruction-set version.
#[inline(always)]
fn walk_rows<const LOCAL: bool>(walk: &MapWalk<'_>, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    let camera = walk.camera;
    let mut j = j0;
    let mut groups = rows.chunks_exact_mut(LANES);
    for group in groups.by_ref() {
        let w = group.first().map_or(0, |r| r[0].len());
        let mut hints = [ScanHint::default(); LANES];
        let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j) + k as f64);
        for i in 0..w {
            let u = [i as f64; LANES];
            if LOCAL {
                let fixes = camera.locate_lanes_local(u, v, &mut hints);
                for (row, vals) in group.iter_mut().zip(walk.values_lanes(fixes, u, v)) {
                    put(row, i, vals);
                }
            } else {
                let fixes = camera.locate_lanes(u, v, &mut hints);
                for (row, fix) in group.iter_mut().zip(fixes) {
                    put(row, i, values(fix));
                }
            }
        }
        j += LANES as u32;
    }
    for row in groups.into_remainder() {
        fill_row(camera, j, row);
        j += 1;
    }
}

/// Pixel `i` of the seven row slices `row` ← `vals`.
#[inline(always)]
fn put(row: &mut [&mut [f32]; 7], i: usize, vals: [f32; 7]) {
    for (plane, x) in row.iter_mut().zip(vals) {
        if let Some(p) = plane.get_mut(i) {
            *p = x;
        }
    }
}

/// The seven row slices when every plane has one more row.
pub(crate) fn all_some<T>(row: [Option<T>; 7]) -> Option<[T; 7]> {
    let [a, b, c, d, e, f, g] = row;
    Some([a?, b?, c?, d?, e?, f?, g?])
}

/// Fills the uncertainty planes of `channels` (`channels.sigma`, created
/// here, replacing any already there): at every pixel centre (u, v) = (i, j)
/// the 1σ `sigma_along`, `sigma_cross` of
/// [`Camera::locate_with_uncertainty`] with `sigmas`, rounded to f32, rows
/// spread over the current rayon pool. NaN where that locate fails, and also
/// wherever `range` is already NaN in `channels`, so the σ planes have the
/// seven channels' mask whichever backend filled those (the σ are always
/// computed here, on the CPU, in f64).
///
/// Errors (nothing written) when the seven planes are not the camera's
/// width · height.
pub fn generate_uncertainty_cpu(
    camera: &Camera,
    sigmas: &Sigmas,
    channels: &mut Channels,
) -> Result<(), LutError> {
    let (width, height) = (camera.lens().width, camera.lens().height);
    let n = pixel_count(width, height)?;
    if (channels.width, channels.height) != (width, height) {
        return Err(LutError::Size(format!(
            "map is {}x{} pixels, the camera is {width}x{height}",
            channels.width, channels.height
        )));
    }
    channels.check_sizes()?;
    let w = width as usize;
    let mut along = vec![f32::NAN; n];
    let mut cross = vec![f32::NAN; n];
    let range = channels.channel(Channel::Range);
    along
        .par_chunks_mut(w)
        .zip(cross.par_chunks_mut(w))
        .zip(range.par_chunks(w))
        .enumerate()
        .for_each(|(j, ((along, cross), range))| {
            for (i, ((a, c), r)) in along
                .iter_mut()
                .zip(cross.iter_mut())
                .zip(range)
                .enumerate()
            {
                if r.is_nan() {
                    continue;
                }
                // i < width, j < height, both ≤ u32::MAX.
                if let Ok((_, s)) = camera.locate_with_uncertainty(i as f64, j as f64, sigmas) {
                    *a = s.sigma_along_m as f32;
                    *c = s.sigma_cross_m as f32;
                }
            }
        });
    channels.sigma = Some([along, cross]);
    Ok(())
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    type Fill = fn(&MapWalk<'_>, u32, &mut [[&mut [f32]; 7]]);

    /// The seven planes of `walk`'s map made by `fill`, called on groups
    /// of ten rows.
    fn map(walk: &MapWalk<'_>, fill: Fill) -> Vec<Vec<f32>> {
        let lens = walk.camera.lens();
        let (w, h) = (lens.width as usize, lens.height as usize);
        let mut planes: Vec<Vec<f32>> = (0..7).map(|_| vec![0.0; w * h]).collect();
        let mut its: Vec<_> = planes.iter_mut().map(|p| p.chunks_exact_mut(w)).collect();
        let mut rows = Vec::new();
        for _ in 0..h {
            let row: [Option<&mut [f32]>; 7] = std::array::from_fn(|k| its[k].next());
            rows.push(all_some(row).expect("a row in every plane"));
        }
        // Groups of 10 rows: full lane groups and a remainder.
        for (g, chunk) in rows.chunks_mut(10).enumerate() {
            fill(walk, (g * 10) as u32, chunk);
        }
        drop(rows);
        planes
    }

    fn bit_equal(a: &[f32], b: &[f32]) -> bool {
        a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// The map walks on a strong lens with refraction (sea, sky and the
    /// horizon): every instruction-set version of a lane walk is the same
    /// bits (on this machine's CPU, so where it has AVX2 the AVX2 build is
    /// what is checked against the baseline build); the walk with the core's
    /// latitude and longitude ([`Camera::locate_lanes`]) is the row-by-row
    /// walk (`locate_near`) bit for bit; the map's own walk
    /// ([`Camera::locate_lanes_local`], latitude and longitude from the fit)
    /// is it but for a last-bit rounding of a few values, and has a fit.
    #[test]
    fn lane_walks_are_the_row_walk() {
        let camera = shorefix_config::load_str(
            "[camera]\nwidth = 321\nheight = 183\nfx = 176.0\nfy = 175.9\ncx = 160.4\ncy = 91.1\n\
             distortion = [-0.28, 0.09, 0.0006, -0.0004, -0.012]\n\
             [pose]\ncamera = { lat = 50.7361, lon = -1.9792, h = 248.0 }\nyaw = 215.0\npitch = -4.5\nroll = 0.3\n\
             [surface]\nheight = 48.2\nrefraction = 0.13\n",
        )
        .expect("camera");
        let walk = MapWalk::new(&camera);
        assert!(walk.fit.is_some(), "the map's surface is fitted");
        let rows = map(&walk, |w, j0, rows| {
            for (k, row) in rows.iter_mut().enumerate() {
                fill_row(w.camera, j0 + k as u32, row);
            }
        });
        let valid = rows[4].iter().filter(|r| !r.is_nan()).count();
        assert!(valid > 0 && valid < rows[4].len(), "sea and sky: {valid}");
        let exact = map(&walk, fill_rows_baseline::<false>);
        let local = map(&walk, fill_rows_baseline::<true>);
        for (c, (a, b)) in exact.iter().zip(&rows).enumerate() {
            assert!(
                bit_equal(a, b),
                "exact lanes: plane {c} differs from the row walk"
            );
        }
        #[cfg(target_arch = "x86_64")]
        if crate::avx2_fma_or_skip("the AVX2 walk against the baseline walk") {
            for (name, fill, want) in [
                (
                    "exact",
                    // SAFETY: this loop runs only where the CPU has AVX2
                    // (checked by the `if` above).
                    (|w, j, r| unsafe { fill_rows_avx2::<false>(w, j, r) }) as Fill,
                    &exact,
                ),
                (
                    "local",
                    // SAFETY: as above.
                    |w, j, r| unsafe { fill_rows_avx2::<true>(w, j, r) },
                    &local,
                ),
            ] {
                let got = map(&walk, fill);
                for (c, (a, b)) in got.iter().zip(want).enumerate() {
                    assert!(
                        bit_equal(a, b),
                        "AVX2 {name}: plane {c} differs from the baseline build"
                    );
                }
            }
        }
        let got = map(&walk, fill_rows);
        for (c, (a, b)) in got.iter().zip(&local).enumerate() {
            assert!(
                bit_equal(a, b),
                "dispatched: plane {c} differs from the local walk"
            );
        }
        let (mut values, mut differ) = (0usize, 0usize);
        for (c, (a, b)) in local.iter().zip(&rows).enumerate() {
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                assert_eq!(x.is_nan(), y.is_nan(), "plane {c} pixel {k}: mask");
                if y.is_nan() {
                    continue;
                }
                values += 1;
                if x.to_bits() != y.to_bits() {
                    differ += 1;
                    let step = (f32::from_bits(y.to_bits() + 1) - y).abs();
                    assert!((x - y).abs() <= step, "plane {c} pixel {k}: {x} vs {y}");
                }
            }
        }
        assert!(
            differ * 1000 <= values,
            "{differ} of {values} values differ in the last bit"
        );
    }
}
