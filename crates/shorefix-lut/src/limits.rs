//! What a map may declare before a reader allocates anything for it: the
//! image size, the number of parts, the decoded size, and the least number
//! of bytes a file of that declaration can have (`docs/map.md`, "Limits").
//!
//! Every bound is checked on the header alone, before the pixel buffers are
//! made, so a short file that declares a huge image is an error, never an
//! allocation the machine cannot satisfy.

use crate::{LutError, MapCompression};

/// Largest map width and height, pixels: the camera file's own bound on
/// `camera.width` and `camera.height` (an image wider than any sensor made).
pub const MAX_MAP_SIDE: u32 = 65_536;

/// Most parts (water levels) a map may have. Opening holds 20 bytes per
/// pixel per level (east, north, range and both footprints as f32) plus one
/// part's decoded planes while it is read: a 3840 × 2160 map is 166 MB a
/// level, so 64 levels hold 10.6 GB (measured: `docs/map.md`, "Limits").
pub const MAX_MAP_LEVELS: usize = 64;

/// Most bytes of decoded samples a map may declare over all its parts
/// (width × height × channels × 4): 16 GiB. 64 levels of a 3840 × 2160
/// seven-channel map declare 14.9 GB; an 8K map with both uncertainty
/// channels 1.2 GB.
pub const MAX_MAP_DECODED_BYTES: u64 = 16 << 30;

/// Largest ratio of a ZIP block's samples to its compressed bytes: deflate
/// codes at most 258 bytes (one match) in 2 bits (a length code and a
/// distance code of at least one bit each), 1032 : 1; the zlib header and
/// checksum only add to the compressed side.
const ZIP_MAX_RATIO: u64 = 1032;
/// The same for OpenEXR's RLE: a run token is 2 bytes (count, value) for at
/// most 128 bytes.
const RLE_MAX_RATIO: u64 = 64;
/// The same for PIZ: its Huffman stage codes a run of at most 256 equal
/// 16-bit values in at least 10 bits (the value's code, the run code, an
/// 8-bit count), 409.6 : 1; bounded here ten times lower for margin.
const PIZ_MAX_RATIO: u64 = 4096;

/// The least number of bytes of one block of `raw` decoded bytes in a file
/// of `compression` (OpenEXR stores a block raw when compression does not
/// shrink it, so never more than `raw`).
pub(crate) fn min_block_bytes(compression: MapCompression, raw: u64) -> u64 {
    let ratio = match compression {
        MapCompression::None => 1,
        MapCompression::Rle => RLE_MAX_RATIO,
        MapCompression::Zip | MapCompression::Zips => ZIP_MAX_RATIO,
        MapCompression::Piz => PIZ_MAX_RATIO,
    };
    raw / ratio
}

/// One part's declared shape, as its header gives it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PartShape {
    /// Columns, pixels.
    pub width: u64,
    /// Rows, pixels.
    pub height: u64,
    /// Channels (each FLOAT).
    pub channels: u64,
    /// Scanlines per block.
    pub lines: u64,
    /// The part's compression.
    pub compression: MapCompression,
}

impl PartShape {
    /// Decoded bytes of the part: width × height × channels × 4.
    pub fn decoded_bytes(&self) -> u64 {
        self.width
            .saturating_mul(self.height)
            .saturating_mul(self.channels)
            .saturating_mul(4)
    }

    /// The least number of bytes the part takes in a file: its offset table
    /// (8 bytes a block), each block's chunk header (its y, its byte count,
    /// and in a multi-part file its part number: 4 bytes each) and the least
    /// compressed size of each block's samples.
    pub fn min_file_bytes(&self, multipart: bool) -> u64 {
        let row = self.width.saturating_mul(self.channels).saturating_mul(4);
        let full = self.height / self.lines.max(1);
        let last = self.height % self.lines.max(1);
        let chunk_header = if multipart { 12 } else { 8 };
        let per_block = |rows: u64| {
            8 + chunk_header + min_block_bytes(self.compression, row.saturating_mul(rows))
        };
        full.saturating_mul(per_block(self.lines))
            .saturating_add(if last > 0 { per_block(last) } else { 0 })
    }
}

/// Checks the parts' declared shapes against the limits
/// ([`LutError::Size`]) and the file's length ([`LutError::Format`]: a
/// truncated file); the message names the file (`p`) and what is wrong.
pub(crate) fn check_declared(p: &str, parts: &[PartShape], file_len: u64) -> Result<(), LutError> {
    if parts.len() > MAX_MAP_LEVELS {
        return Err(LutError::Size(format!(
            "{p}: {} parts, a map has at most {MAX_MAP_LEVELS} (one per water level)",
            parts.len()
        )));
    }
    for (k, s) in parts.iter().enumerate() {
        let part = if parts.len() > 1 {
            format!(" (part {k})")
        } else {
            String::new()
        };
        if s.width > u64::from(MAX_MAP_SIDE) || s.height > u64::from(MAX_MAP_SIDE) {
            return Err(LutError::Size(format!(
                "{p}{part}: map is {}x{} pixels, at most {MAX_MAP_SIDE} each way",
                s.width, s.height
            )));
        }
    }
    let decoded = parts
        .iter()
        .fold(0u64, |t, s| t.saturating_add(s.decoded_bytes()));
    if decoded > MAX_MAP_DECODED_BYTES {
        return Err(LutError::Size(format!(
            "{p}: the map declares {decoded} bytes of samples, at most {MAX_MAP_DECODED_BYTES} (16 GiB) are read"
        )));
    }
    let multipart = parts.len() > 1;
    // The magic number and the version field.
    let least = parts
        .iter()
        .fold(8u64, |t, s| t.saturating_add(s.min_file_bytes(multipart)));
    if file_len < least {
        let s = parts.first().map_or(String::new(), |s| {
            format!(
                " ({}x{} pixels, {} channels, {})",
                s.width, s.height, s.channels, s.compression
            )
        });
        return Err(LutError::Format(format!(
            "{p}: truncated: the file is {file_len} bytes, its header{s} needs at least {least}"
        )));
    }
    Ok(())
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    /// The ZIP bound holds for the most compressible block there is (all
    /// zeros) through OpenEXR's predictor and zlib at the strongest level.
    #[test]
    fn zip_bound_is_below_the_best_deflate_of_zeros() {
        use std::io::Write;
        for raw in [4096usize, 1 << 20, 16 << 20] {
            let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::best());
            z.write_all(&vec![128u8; raw]).expect("deflates");
            let n = z.finish().expect("finishes").len() as u64;
            let bound = min_block_bytes(MapCompression::Zip, raw as u64);
            assert!(bound <= n, "{raw} bytes: bound {bound}, deflate gives {n}");
        }
    }

    #[test]
    fn a_short_file_with_a_large_declaration_is_refused() {
        let s = PartShape {
            width: 1000,
            height: 1000,
            channels: 7,
            lines: 16,
            compression: MapCompression::None,
        };
        let e = check_declared("m", &[s], 28_000_000).expect_err("short");
        assert!(matches!(e, LutError::Format(_)), "{e:?}");
        assert!(check_declared("m", &[s], 28_100_000).is_ok());
        let big = PartShape {
            width: 100_000,
            ..s
        };
        let e = check_declared("m", &[big], u64::MAX).expect_err("too wide");
        assert!(matches!(e, LutError::Size(_)), "{e:?}");
        assert!(e.to_string().contains("100000x1000"), "{e}");
    }
}
