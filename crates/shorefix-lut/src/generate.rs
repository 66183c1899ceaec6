//! The CPU generator: the f64 core at every pixel centre, on all cores,
//! each row walked with [`Camera::locate_near`], [`LANES`] rows side by side
//! ([`Camera::locate_lanes`], the same answers bit for bit).

use rayon::prelude::*;
use shorefix_core::{Camera, Fix, LocateError, ScanHint, Sigmas, LANES};

use crate::channels::{check_slices, pixel_count};
use crate::{Channel, Channels, LutError};

/// Rows per progress report. Rows inside a band are spread over the rayon
/// pool one row at a time, so a band of sky (all NaN, cheap) next to a band of
/// sea balances; a band boundary is a barrier, and 32 rows of a 4K frame
/// (≈ 120 k pixels, ≈ 10 ms on two cores) keep that idle tail small.
const BAND_ROWS: usize = 32;

/// The seven SPEC §4 values of pixel centre (u, v) = (i, j), in
/// [`crate::Channel::ALL`] order; NaN in all seven when the ray reaches no
/// water or the distortion inverse does not converge.
pub fn locate_pixel(camera: &Camera, i: u32, j: u32) -> [f32; 7] {
    locate_pixel_near(camera, i, j, &mut ScanHint::default())
}

/// [`locate_pixel`] along a row: [`Camera::locate_near`] with the row's
/// `hint` (the distortion inverse starts from the previous pixels' answers,
/// [`shorefix_core::Lens::undistort_scan`]).
fn locate_pixel_near(camera: &Camera, i: u32, j: u32, hint: &mut ScanHint) -> [f32; 7] {
    values(camera.locate_near(f64::from(i), f64::from(j), hint))
}

/// A fix's seven SPEC §4 values, rounded to f32; NaN in all seven for none.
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
    let mut done = 0u32;
    for (band_index, band) in rows.chunks_mut(BAND_ROWS).enumerate() {
        let j0 = band_index * BAND_ROWS;
        band.par_chunks_mut(LANES)
            .enumerate()
            .for_each(|(k, group)| {
                // j0 + k · LANES < height ≤ u32::MAX.
                fill_rows(camera, (j0 + k * LANES) as u32, group);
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
/// to right together with [`Camera::locate_lanes`], each row with its own
/// [`ScanHint`]; the rows left over one by one. On an x86-64 CPU with AVX2
/// the walk runs compiled for AVX2 (four f64 lanes in one register instead
/// of two): the same operations, so the same bits.
pub(crate) fn fill_rows(camera: &Camera, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        unsafe { fill_rows_avx2(camera, j0, rows) };
        return;
    }
    fill_rows_baseline(camera, j0, rows);
}

/// [`fill_rows`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn fill_rows_avx2(camera: &Camera, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    walk_rows(camera, j0, rows);
}

/// [`fill_rows`] for the target's baseline instruction set.
pub(crate) fn fill_rows_baseline(camera: &Camera, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    walk_rows(camera, j0, rows);
}

/// The body of [`fill_rows`], inlined into each instruction-set version.
#[inline(always)]
fn walk_rows(camera: &Camera, j0: u32, rows: &mut [[&mut [f32]; 7]]) {
    let mut j = j0;
    let mut groups = rows.chunks_exact_mut(LANES);
    for group in groups.by_ref() {
        let w = group.first().map_or(0, |r| r[0].len());
        let mut hints = [ScanHint::default(); LANES];
        let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j) + k as f64);
        for i in 0..w {
            let u = [i as f64; LANES];
            let fixes = camera.locate_lanes(u, v, &mut hints);
            for (row, fix) in group.iter_mut().zip(fixes) {
                for (plane, x) in row.iter_mut().zip(values(fix)) {
                    if let Some(p) = plane.get_mut(i) {
                        *p = x;
                    }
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

    /// The seven planes of `camera`'s map made by `fill`, called on groups
    /// of ten rows.
    fn map(camera: &Camera, fill: fn(&Camera, u32, &mut [[&mut [f32]; 7]])) -> Vec<Vec<f32>> {
        let (w, h) = (camera.lens().width as usize, camera.lens().height as usize);
        let mut planes: Vec<Vec<f32>> = (0..7).map(|_| vec![0.0; w * h]).collect();
        let mut its: Vec<_> = planes.iter_mut().map(|p| p.chunks_exact_mut(w)).collect();
        let mut rows = Vec::new();
        for _ in 0..h {
            let row: [Option<&mut [f32]>; 7] = std::array::from_fn(|k| its[k].next());
            rows.push(all_some(row).expect("a row in every plane"));
        }
        // Groups of 10 rows: full lane groups and a remainder.
        for (g, chunk) in rows.chunks_mut(10).enumerate() {
            fill(camera, (g * 10) as u32, chunk);
        }
        drop(rows);
        planes
    }

    /// Every instruction-set version of the lanes walk is the row-by-row
    /// walk (`locate_near`), bit for bit, on a strong lens with refraction
    /// (sea, sky and the horizon) — on this machine's CPU, so where it has
    /// AVX2 the AVX2 build is what is checked against the baseline build.
    #[test]
    fn lane_walks_are_the_row_walk_bit_for_bit() {
        let camera = shorefix_config::load_str(
            "[camera]\nwidth = 321\nheight = 183\nfx = 176.0\nfy = 175.9\ncx = 160.4\ncy = 91.1\n\
             distortion = [-0.28, 0.09, 0.0006, -0.0004, -0.012]\n\
             [pose]\ncamera = { lat = 50.7361, lon = -1.9792, h = 248.0 }\nyaw = 215.0\npitch = -4.5\nroll = 0.3\n\
             [surface]\nheight = 48.2\nrefraction = 0.13\n",
        )
        .expect("camera");
        let rows = map(&camera, |c, j0, rows| {
            for (k, row) in rows.iter_mut().enumerate() {
                fill_row(c, j0 + k as u32, row);
            }
        });
        let valid = rows[4].iter().filter(|r| !r.is_nan()).count();
        assert!(valid > 0 && valid < rows[4].len(), "sea and sky: {valid}");
        for (name, fill) in [
            (
                "dispatched",
                fill_rows as fn(&Camera, u32, &mut [[&mut [f32]; 7]]),
            ),
            ("baseline", fill_rows_baseline),
        ] {
            let got = map(&camera, fill);
            for (c, (a, b)) in got.iter().zip(&rows).enumerate() {
                let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
                assert!(same, "{name}: plane {c} differs from the row walk");
            }
        }
    }
}
