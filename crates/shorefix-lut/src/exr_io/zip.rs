//! OpenEXR's ZIP blocks made here: the predictor, then one zlib stream
//! whose segments are deflated or stored row by row.
//!
//! Kept against the maintained libraries for its speed, measured on this
//! 2-core VM, 2026-12-17, writing the maps from their channels, best of 5
//! (`cargo run --release -p shorefix-lut --features zip-codecs --example
//! zip_codecs -- examples/cameras/cliff200.toml examples/cameras/gdynia.toml`;
//! BENCHMARKS.md, "ZIP blocks: library against hand code"): the 4K
//! `cliff200` map 0.85 s and 112 MB here, 1.80 s and 87.6 MB with
//! libdeflate at its fastest level over whole blocks, 5.78 s and 85.5 MB
//! with exr's own ZIP; the Gdynia map 0.23 s and 23.7 MB, 0.49 s and
//! 16.6 MB, 1.65 s and 15.8 MB. libdeflate makes smaller files at twice the
//! time: the code here stores the precise channels' noise-like rows without
//! trying to deflate them, which one libdeflate call over a block cannot.

use super::blocks::raw_rows;

/// zlib level for ZIP blocks: level 1 (zlib-rs's `deflate_quick`) is ~4×
/// faster than miniz level 4 here and the map grows by about a tenth.
const ZIP_LEVEL: i32 = 1;
/// Output room beyond `compress_bound` for each deflate segment of a block
/// (the end of a block, a stored block's header, byte alignment).
const ZLIB_SLACK_PER_RUN: usize = 16;
/// A row segment is deflated when at least one byte in this many repeats
/// ([`worth_deflating`]).
const REPEATS_TO_DEFLATE: usize = 8;

/// Which encoder makes a map's ZIP and ZIPS blocks (a measurement hook:
/// the writers use [`ZipCodec::Hand`]).
#[doc(hidden)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZipCodec {
    /// [`zip_block`]: the predictor, then zlib-rs, row segments deflated at
    /// level 1 or stored.
    Hand,
    /// The predictor, then libdeflate at level [`LIBDEFLATE_LEVEL`] over the
    /// whole block (feature `zip-codecs`).
    #[cfg(feature = "zip-codecs")]
    Libdeflate,
    /// exr's own ZIP compressor.
    Exr,
}

/// libdeflate's level for `ZipCodec::Libdeflate`: its fastest.
#[cfg(feature = "zip-codecs")]
pub(crate) const LIBDEFLATE_LEVEL: i32 = 1;

/// One ZIP block as [`zip_block`] makes it, deflated whole by libdeflate.
#[cfg(feature = "zip-codecs")]
pub(crate) fn libdeflate_block(
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
) -> Result<Vec<u8>, exr::error::Error> {
    let (t, _) = predicted(planes, w, rows.clone())?;
    let err =
        |e: &dyn std::fmt::Debug| exr::error::Error::Invalid(format!("libdeflate: {e:?}").into());
    let level = libdeflater::CompressionLvl::new(LIBDEFLATE_LEVEL).map_err(|e| err(&e))?;
    let mut c = libdeflater::Compressor::new(level);
    let mut out = vec![0u8; c.zlib_compress_bound(t.len())];
    let len = c.zlib_compress(&t, &mut out).map_err(|e| err(&e))?;
    if len < t.len() {
        out.truncate(len);
        Ok(out)
    } else {
        raw_rows(planes, w, rows, true)
    }
}

/// One OpenEXR ZIP block (rows `rows`): per row, per channel in file order,
/// the little-endian samples; then OpenEXR's predictor (bytes split into
/// even/odd halves, then byte deltas + 128) and zlib. Stored raw when
/// compression does not shrink it, as OpenEXR requires.
///
/// The predictor output is taken in segments — one row of one channel in
/// one half — and the zlib stream has one deflate segment per run of them
/// that [`worth_deflating`] treats alike: the repetitive ones deflated at
/// [`ZIP_LEVEL`], the noise-like ones stored.
pub(crate) fn zip_block(
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
) -> Result<Vec<u8>, exr::error::Error> {
    let (t, deflate) = predicted(planes, w, rows.clone())?;
    let n = t.len();
    let zlib_error =
        |e: &dyn std::fmt::Debug| exr::error::Error::Invalid(format!("zlib: {e:?}").into());
    let segment = 2 * w;
    let runs = 1 + deflate.windows(2).filter(|p| p[0] != p[1]).count();
    let mut out = vec![0u8; zlib_rs::compress_bound(n) + ZLIB_SLACK_PER_RUN * runs];
    let level = |d: bool| if d { ZIP_LEVEL } else { 0 };
    let mut z = zlib_rs::Deflate::new(level(deflate.first() == Some(&true)), true, 15);
    let mut current = deflate.first().copied();
    let mut k = 0;
    loop {
        let d = deflate.get(k).copied();
        let end = deflate
            .iter()
            .skip(k)
            .position(|&x| Some(x) != d)
            .map_or(deflate.len(), |m| k + m);
        if d != current {
            z.set_level(level(d == Some(true)))
                .map_err(|e| zlib_error(&e))?;
            current = d;
        }
        let last = end >= deflate.len();
        let input = t
            .get(k * segment..if last { n } else { end * segment })
            .ok_or_else(|| zlib_error(&"segment"))?;
        let used = usize::try_from(z.total_out()).map_err(|e| zlib_error(&e))?;
        let rest = out
            .get_mut(used..)
            .ok_or_else(|| zlib_error(&"output buffer"))?;
        let flush = if last {
            zlib_rs::DeflateFlush::Finish
        } else {
            zlib_rs::DeflateFlush::Block
        };
        let status = z.compress(input, rest, flush).map_err(|e| zlib_error(&e))?;
        if last {
            if status != zlib_rs::Status::StreamEnd {
                return Err(zlib_error(&status));
            }
            break;
        }
        k = end;
    }
    let len = usize::try_from(z.total_out()).map_err(|e| zlib_error(&e))?;
    if len < n {
        out.truncate(len);
        Ok(out)
    } else {
        // Incompressible: OpenEXR stores the raw samples.
        raw_rows(planes, w, rows, true)
    }
}

/// OpenEXR's ZIP predictor over rows `rows` of the planes (file order): the
/// block's little-endian samples split into even and odd bytes, then byte
/// deltas + 128; and per segment of it (one row of one channel in one half,
/// in stream order) whether [`worth_deflating`] says to deflate it.
pub(crate) fn predicted(
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
) -> Result<(Vec<u8>, Vec<bool>), exr::error::Error> {
    let n = rows.len() * w * 4 * planes.len();
    // The predictor's first half holds the even bytes of the little-endian
    // stream, the second the odd ones. A row's run of samples starts at a
    // multiple of 4, so sample i of a run at byte offset o puts its bytes
    // b0, b2 at even o/2 + 2i, + 1 and b1, b3 at odd o/2 + 2i, + 1. The byte
    // deltas (+ 128) are taken in the same pass: within a half the
    // predecessor of b0 is the previous sample's b2 (of b1, its b3), of b2
    // it is b0 (of b3, b1). The first byte keeps its value (a predecessor of
    // 128 gives that) and the odd half's first byte follows the even half's
    // last, the b2 of the block's last sample.
    fn row_of(p: &[f32], w: usize, y: usize) -> Result<&[f32], exr::error::Error> {
        p.get(y * w..(y + 1) * w)
            .ok_or_else(|| exr::error::Error::Invalid("channel buffer too short".into()))
    }
    let last_b2 = match (rows.clone().last(), planes.last()) {
        (Some(y), Some(p)) => row_of(p, w, y)?.last().map_or(0, |x| x.to_le_bytes()[2]),
        _ => 0,
    };
    let half = n / 2;
    let segments = rows.len() * planes.len();
    let mut t = vec![0u8; n];
    // Per segment, in stream order (the even half's, then the odd half's):
    // deflate it (else store it).
    let mut deflate = vec![false; 2 * segments];
    {
        let (even, odd) = t.split_at_mut(half);
        let (deflate_even, deflate_odd) = deflate.split_at_mut(segments);
        let (mut prev_even, mut prev_odd) = (128u8, last_b2);
        // One row of one channel split into its two halves' bytes, then
        // differenced into `t`: two passes the compiler vectorises (a fused
        // pass carries the previous byte from sample to sample).
        let (mut split_even, mut split_odd) = (vec![0u8; 2 * w], vec![0u8; 2 * w]);
        let mut at = 0;
        let mut s = 0;
        for y in rows.clone() {
            for p in planes {
                let row = row_of(p, w, y)?;
                for ((x, e), o) in row
                    .iter()
                    .zip(split_even.chunks_exact_mut(2))
                    .zip(split_odd.chunks_exact_mut(2))
                {
                    // b0, b2 and b1, b3 of the little-endian sample.
                    let b = x.to_bits();
                    let pair_even = (b & 0xff) | ((b >> 8) & 0xff00);
                    let pair_odd = ((b >> 8) & 0xff) | ((b >> 16) & 0xff00);
                    e.copy_from_slice(&(pair_even as u16).to_le_bytes());
                    o.copy_from_slice(&(pair_odd as u16).to_le_bytes());
                }
                let (e, o) = (&mut even[at..at + 2 * w], &mut odd[at..at + 2 * w]);
                prev_even = differences(&split_even, prev_even, e);
                prev_odd = differences(&split_odd, prev_odd, o);
                if let (Some(de), Some(dodd)) = (deflate_even.get_mut(s), deflate_odd.get_mut(s)) {
                    *de = worth_deflating(e);
                    *dodd = worth_deflating(o);
                }
                at += 2 * w;
                s += 1;
            }
        }
    }
    Ok((t, deflate))
}

/// OpenEXR's predictor over one run of bytes: `out[i] = bytes[i] −
/// bytes[i − 1] + 128` (mod 256), the byte before the run being `before`;
/// returns the run's last byte, the next run's `before`.
#[inline]
fn differences(bytes: &[u8], before: u8, out: &mut [u8]) -> u8 {
    let (Some(&first), Some(&last), Some(o0)) = (bytes.first(), bytes.last(), out.first_mut())
    else {
        return before;
    };
    *o0 = first.wrapping_sub(before).wrapping_add(128);
    for ((o, &b), &a) in out.iter_mut().skip(1).zip(bytes.iter().skip(1)).zip(bytes) {
        *o = b.wrapping_sub(a).wrapping_add(128);
    }
    last
}

/// Whether a segment of predictor output — one row of one channel in one
/// half of a block — is deflated rather than stored: when at least one in
/// [`REPEATS_TO_DEFLATE`] of its bytes equals the byte two before (the same
/// delta in the same byte of the previous sample).
///
/// The precise channels' low bytes are noise and their high bytes a slow
/// drift: level 1 shrinks such a row by at most 18 %, the low-byte half not
/// at all (measured on the `cliff200` 4K map), and in the median row at most
/// one byte in twenty repeats. Rows of a channel
/// that hardly changes from pixel to pixel (latitude quantised to f32, the
/// NaN of the sky) repeat in most bytes and deflate to a few per cent.
#[inline]
fn worth_deflating(segment: &[u8]) -> bool {
    // Counted in runs of 255 into a byte, which the compiler keeps sixteen
    // or thirty-two to a register.
    let later = segment.get(2..).unwrap_or_default();
    let repeats = later
        .chunks(255)
        .zip(segment.chunks(255))
        .map(|(b, a)| {
            let run = b.iter().zip(a).fold(0u8, |n, (x, y)| n + u8::from(x == y));
            usize::from(run)
        })
        .sum::<usize>();
    repeats * REPEATS_TO_DEFLATE >= segment.len()
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    /// A block whose rows alternate between noise (stored), constants and
    /// NaN (deflated) in every pattern inflates, through OpenEXR's inverse
    /// predictor, to its samples, and is smaller than them.
    #[test]
    fn zip_blocks_mixing_stored_and_deflated_rows_decode_to_the_samples() {
        let (w, rows) = (97usize, 16usize);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut noise = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            f32::from_bits(0x3f80_0000 | (seed as u32 & 0x007f_ffff)) * 1000.0
        };
        let planes: Vec<Vec<f32>> = (0..7)
            .map(|k| {
                (0..w * rows)
                    .map(|i| match (k + i / w) % 3 {
                        0 => noise(),
                        1 => 54.25,
                        _ => f32::NAN,
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&[f32]> = planes.iter().map(Vec::as_slice).collect();
        let block = zip_block(&refs, w, 0..rows).expect("block");
        let raw = raw_rows(&refs, w, 0..rows, true).expect("raw");
        assert!(
            block.len() < raw.len() * 3 / 4,
            "{} of {}",
            block.len(),
            raw.len()
        );
        let mut t = vec![0u8; raw.len()];
        let (got, rc) =
            zlib_rs::decompress_slice(&mut t, &block, zlib_rs::InflateConfig::default());
        assert_eq!((rc, got.len()), (zlib_rs::ReturnCode::Ok, raw.len()));
        for i in 1..t.len() {
            t[i] = t[i].wrapping_add(t[i - 1]).wrapping_sub(128);
        }
        let half = t.len() / 2;
        let bytes: Vec<u8> = (0..raw.len())
            .map(|i| t[if i % 2 == 0 { i / 2 } else { half + i / 2 }])
            .collect();
        assert!(bytes == raw, "the block does not decode to its samples");
    }
}
