//! What makes a corrupt map an error at open: the pixel checksum written in
//! every part's header (`shorefix.checksum`) and a sparse comparison of
//! stored pixels with the map's own camera (`docs/map.md`, "Checksum").
//!
//! **The checksum.** `shorefix.checksum` is a `string` attribute
//! `crc32c:XXXXXXXX`: eight lower-case hexadecimal digits of the CRC-32C
//! (Castagnoli polynomial 0x1EDC6F41, reflected, initial value and final xor
//! 0xFFFFFFFF: the CRC of iSCSI, ext4 and `crc32c` in Python) of the part's
//! decoded samples in OpenEXR's own scanline layout: for each row y = 0 …
//! height − 1, for each channel in the file's channel list order (sorted by
//! name), the row's `width` samples as little-endian IEEE 754 binary32. It is
//! the concatenation of every block's uncompressed bytes in increasing y, so
//! it does not depend on the compression. Each part of a layered map has
//! its own.
//!
//! **The sparse check.** At open, the pixel centres (round(k (w − 1) / 8),
//! round(l (h − 1) / 8)), k, l = 0 … 8 (the corners among them), are located
//! with the part's camera ([`crate::locate_pixel`]) and compared with the
//! stored east, north and range: they must agree to the accuracy every
//! backend meets (max(1 cm, 1 % of the pixel's along-line-of-sight footprint)
//! plus the f32 rounding), and a pixel has water in the map exactly where the
//! camera sees water, but for a pixel on the map's own water/sky boundary.

use std::io::{Seek, SeekFrom, Write};

use shorefix_core::Camera;

use crate::{Channel, Channels};

/// Header attribute: the CRC-32C of the part's decoded samples (`string`,
/// `crc32c:` and eight lower-case hex digits; see the module doc).
pub const ATTR_CHECKSUM: &str = "shorefix.checksum";

/// The attribute's text before its digits.
const PREFIX: &str = "crc32c:";

/// The attribute's value as written before the pixels are: the digits are
/// filled in once every block is written ([`patch_checksums`]).
pub(crate) const PLACEHOLDER: &str = "crc32c:00000000";

/// The attribute's value for `crc`.
#[cfg(test)]
pub(crate) fn checksum_text(crc: u32) -> String {
    format!("{PREFIX}{crc:08x}")
}

/// The CRC of an attribute's text, or why it is not one.
pub(crate) fn parse_checksum(text: &str) -> Result<u32, String> {
    let digits = text
        .strip_prefix(PREFIX)
        .filter(|d| d.len() == 8 && d.bytes().all(|b| b.is_ascii_hexdigit()))
        .ok_or_else(|| {
            format!("attribute {ATTR_CHECKSUM} is {text:?}, expected \"crc32c:\" and 8 hex digits")
        })?;
    u32::from_str_radix(digits, 16).map_err(|e| format!("attribute {ATTR_CHECKSUM}: {e}"))
}

/// CRC-32C of `samples` as little-endian binary32, continuing from `crc`.
pub(crate) fn append_samples(crc: u32, samples: &[f32]) -> u32 {
    #[cfg(target_endian = "little")]
    {
        crc32c::crc32c_append(crc, bytemuck::cast_slice(samples))
    }
    #[cfg(not(target_endian = "little"))]
    {
        let bytes: Vec<u8> = samples.iter().flat_map(|x| x.to_le_bytes()).collect();
        crc32c::crc32c_append(crc, &bytes)
    }
}

/// The checksum of rows `rows` of `planes` (in file channel order, rows of
/// `w` samples): one block's share of the part's checksum.
pub(crate) fn block_checksum(planes: &[&[f32]], w: usize, rows: std::ops::Range<usize>) -> u32 {
    let mut crc = 0;
    for y in rows {
        for p in planes {
            crc = append_samples(crc, p.get(y * w..(y + 1) * w).unwrap_or_default());
        }
    }
    crc
}

/// Per-block checksums in block order → the part's: CRC-32C is combined
/// from its pieces without their bytes (`crc32c_combine`).
#[derive(Clone, Debug, Default)]
pub(crate) struct Combined {
    crc: u32,
}

impl Combined {
    /// Appends the next block's checksum, of `len` bytes.
    pub fn push(&mut self, crc: u32, len: usize) {
        self.crc = crc32c::crc32c_combine(self.crc, crc, len);
    }

    /// The checksum so far.
    pub fn value(&self) -> u32 {
        self.crc
    }
}

/// The header bytes just before a placeholder's digits: the attribute's
/// name, its type and its size (OpenEXR's attribute layout).
fn marker() -> Vec<u8> {
    let mut m = Vec::new();
    m.extend_from_slice(ATTR_CHECKSUM.as_bytes());
    m.push(0);
    m.extend_from_slice(b"string\0");
    m.extend_from_slice(&(PLACEHOLDER.len() as i32).to_le_bytes());
    m.extend_from_slice(PREFIX.as_bytes());
    m
}

/// A writer that passes everything through and notes the stream positions
/// of the first `want` placeholders' digits (the headers come first in an
/// OpenEXR file, so those are the parts' checksum attributes, in part
/// order).
pub(crate) struct Marking<W> {
    inner: W,
    pos: u64,
    marker: Vec<u8>,
    tail: Vec<u8>,
    found: Vec<u64>,
    want: usize,
}

impl<W> Marking<W> {
    /// Watches for `want` placeholders in what is written to `inner`.
    pub fn new(inner: W, want: usize) -> Self {
        Self {
            inner,
            pos: 0,
            marker: marker(),
            tail: Vec::new(),
            found: Vec::new(),
            want,
        }
    }

    /// The digits' positions, one per part, or an error when the headers
    /// did not hold them all.
    pub fn positions(&self) -> Result<Vec<u64>, exr::error::Error> {
        if self.found.len() == self.want {
            Ok(self.found.clone())
        } else {
            Err(exr::error::Error::Invalid(
                format!(
                    "{} of {} checksum attributes found in the headers written",
                    self.found.len(),
                    self.want
                )
                .into(),
            ))
        }
    }
}

impl<W: Write> Write for Marking<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        if self.found.len() < self.want {
            let start = self.pos - self.tail.len() as u64;
            self.tail.extend_from_slice(&buf[..n]);
            let m = self.marker.len();
            let mut k = 0;
            while self.found.len() < self.want {
                let Some(at) = self.tail[k..].windows(m).position(|w| w == self.marker) else {
                    break;
                };
                self.found.push(start + (k + at + m) as u64);
                k += at + m;
            }
            let keep = self.tail.len().saturating_sub(m - 1).max(k);
            self.tail.drain(..keep.min(self.tail.len()));
        }
        self.pos += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

impl<W: Seek> Seek for Marking<W> {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        self.pos = self.inner.seek(to)?;
        // Bytes on both sides of a seek are not one run.
        self.tail.clear();
        Ok(self.pos)
    }
}

/// Writes each part's checksum digits at its position (from [`Marking`])
/// and leaves `w` at the end of the file.
pub(crate) fn patch_checksums<W: Write + Seek>(
    w: &mut W,
    positions: &[u64],
    crcs: &[u32],
) -> std::io::Result<()> {
    for (&at, &crc) in positions.iter().zip(crcs) {
        w.seek(SeekFrom::Start(at))?;
        w.write_all(format!("{crc:08x}").as_bytes())?;
    }
    w.seek(SeekFrom::End(0))?;
    Ok(())
}

/// Steps of the sparse check's grid across each axis (9 × 9 pixels).
const SPARSE_STEPS: u32 = 8;
/// The position accuracy every backend meets against the f64 core: 1 cm …
const SPARSE_TOL_M: f64 = 0.01;
/// … or this fraction of the pixel's along-line-of-sight footprint.
const SPARSE_TOL_FOOTPRINT: f64 = 0.01;

/// Compares the sparse grid of `channels` with `camera` (see the module
/// doc); the message says which pixel disagrees, and by how much.
pub(crate) fn sparse_check(channels: &Channels, camera: &Camera) -> Result<(), String> {
    let (w, h) = (channels.width, channels.height);
    let at = |n: u32, k: u32| {
        ((u64::from(n - 1) * u64::from(k) + u64::from(SPARSE_STEPS) / 2) / u64::from(SPARSE_STEPS))
            as u32
    };
    let stored = |i: u32, j: u32| channels.pixel(i, j);
    for l in 0..=SPARSE_STEPS {
        for k in 0..=SPARSE_STEPS {
            let (i, j) = (at(w, k), at(h, l));
            let Some(s) = stored(i, j) else {
                return Err(format!("pixel ({i}, {j}) is outside the map"));
            };
            let c = crate::locate_pixel(camera, i, j);
            let water_s = !s.iter().any(|x| x.is_nan());
            let water_c = !c.iter().any(|x| x.is_nan());
            if water_s != water_c {
                // The horizon may pass between the f64 core and a backend
                // within one pixel: tolerated on the map's own boundary.
                let on_boundary = [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .filter_map(|(di, dj)| {
                        let (ni, nj) = (i64::from(i) + di, i64::from(j) + dj);
                        let ni = u32::try_from(ni).ok()?;
                        let nj = u32::try_from(nj).ok()?;
                        stored(ni, nj)
                    })
                    .any(|n| n.iter().any(|x| x.is_nan()) == water_s);
                if on_boundary {
                    continue;
                }
                return Err(if water_s {
                    format!(
                        "pixel ({i}, {j}) holds a position where the map's camera sees no water"
                    )
                } else {
                    format!("pixel ({i}, {j}) holds no position where the map's camera sees water")
                });
            }
            if !water_s {
                continue;
            }
            let e = Channel::East.index();
            let n = Channel::North.index();
            let r = Channel::Range.index();
            let f = Channel::FootprintAlong.index();
            let half_ulp = |x: f32| f64::from(x.abs().max(1.0)) * f64::from(f32::EPSILON);
            let tol = SPARSE_TOL_M.max(SPARSE_TOL_FOOTPRINT * f64::from(c[f]))
                + 2.0 * half_ulp(c[e].abs().max(c[n].abs()).max(c[r]));
            let d = (f64::from(s[e]) - f64::from(c[e])).hypot(f64::from(s[n]) - f64::from(c[n]));
            let dr = (f64::from(s[r]) - f64::from(c[r])).abs();
            if !(d <= tol && dr <= tol) {
                return Err(format!(
                    "pixel ({i}, {j}) disagrees with the map's camera by {:.3} m (east/north {} {}, range {} stored; the camera gives {} {}, {}; tolerance {tol:.3} m)",
                    d.max(dr),
                    s[e],
                    s[n],
                    s[r],
                    c[e],
                    c[n],
                    c[r]
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    /// The CRC-32C check value of the standard "123456789" (RFC 3720's
    /// polynomial; the catalogue of parametrised CRCs gives 0xE3069283).
    #[test]
    fn crc32c_is_the_catalogued_one() {
        assert_eq!(crc32c::crc32c(b"123456789"), 0xe306_9283);
    }

    #[test]
    fn combined_block_checksums_are_the_checksum_of_the_whole() {
        let planes: Vec<Vec<f32>> = (0..3)
            .map(|k| (0..5 * 7).map(|i| (i * 3 + k) as f32 * 0.37).collect())
            .collect();
        let refs: Vec<&[f32]> = planes.iter().map(Vec::as_slice).collect();
        let mut whole = Vec::new();
        for y in 0..7 {
            for p in &refs {
                for x in &p[y * 5..(y + 1) * 5] {
                    whole.extend_from_slice(&x.to_le_bytes());
                }
            }
        }
        let mut c = Combined::default();
        for rows in [0..2, 2..3, 3..7] {
            c.push(
                block_checksum(&refs, 5, rows.clone()),
                rows.len() * 5 * 4 * 3,
            );
        }
        assert_eq!(c.value(), crc32c::crc32c(&whole));
    }

    #[test]
    fn placeholders_are_found_across_write_boundaries() {
        let m = marker();
        let mut stream = b"xx".to_vec();
        stream.extend_from_slice(&m);
        stream.extend_from_slice(b"00000000yyy");
        let second = stream.len() + m.len();
        stream.extend_from_slice(&m);
        stream.extend_from_slice(b"00000000");
        for piece in [1, 3, 7, 64] {
            let mut w = Marking::new(std::io::Cursor::new(Vec::new()), 2);
            for c in stream.chunks(piece) {
                w.write_all(c).expect("writes");
            }
            let at = w.positions().expect("both found");
            assert_eq!(
                at,
                [(2 + m.len()) as u64, second as u64],
                "pieces of {piece}"
            );
        }
        assert_eq!(parse_checksum(&checksum_text(0x0abc_def1)), Ok(0x0abc_def1));
        assert!(parse_checksum("crc32c:0abc").is_err());
        assert!(parse_checksum("md5:00000000").is_err());
    }
}
