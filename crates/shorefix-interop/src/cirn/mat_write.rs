//! CIRN's `.mat` files written: a MATLAB level 5 MAT-file, uncompressed,
//! little-endian, as MathWorks' "MAT-File Format" describes it (the
//! sections "MAT-File Header Format", "Data Element Format", "Small Data
//! Element Format" and "Numeric and Character Arrays").
//!
//! ```text
//! header, 128 bytes: text (116, space-padded) | subsystem offset (8, zero)
//!                    | version 0x0100 (u16) | endian indicator "IM"
//! per variable:      miMATRIX (14) tag: [14, n] (u32 each), n bytes of
//!   array flags      [miUINT32 (6), 8]  [mxDOUBLE_CLASS (6), 0]
//!   dimensions       [miINT32 (5), 8]   [1, N]
//!   array name       [miINT8 (1), len]  name, zero-padded to 8 bytes
//!                    (len ≤ 4: the small format, [len << 16 | 1] name)
//!   real part        [miDOUBLE (9), 8N] N doubles
//! ```
//!
//! The `matfile` crate only reads `.mat` files, and `matrw` (which writes
//! them) stamps the header with the local time; this writer is
//! deterministic: the same calibration gives the same bytes.

use super::CirnCalibration;
use crate::Error;

/// The header's text (the first 116 bytes, padded with spaces): fixed, no
/// date, so that the output repeats.
const HEADER_TEXT: &[u8] = b"MATLAB 5.0 MAT-file, Platform: any, Created by: shorefix-interop (CIRN intrinsics, extrinsics)";

const MI_INT8: u32 = 1;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_DOUBLE: u32 = 9;
const MI_MATRIX: u32 = 14;
const MX_DOUBLE_CLASS: u32 = 6;

/// Appends a data element tag: `[type, bytes]`, little-endian.
fn tag(out: &mut Vec<u8>, kind: u32, bytes: u32) {
    out.extend_from_slice(&kind.to_le_bytes());
    out.extend_from_slice(&bytes.to_le_bytes());
}

/// Pads `out` with zeros to a multiple of 8 bytes.
fn pad8(out: &mut Vec<u8>) {
    out.resize(out.len().next_multiple_of(8), 0);
}

/// The 128-byte header.
fn header() -> Vec<u8> {
    let mut h = HEADER_TEXT.to_vec();
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    h
}

/// A real double 1 × N matrix named `name` (ASCII, at most 63 bytes),
/// appended as one miMATRIX element.
fn matrix(out: &mut Vec<u8>, name: &str, values: &[f64]) -> Result<(), Error> {
    let too_big = || Error(format!("{name}: too many numbers for a .mat file"));
    let n = u32::try_from(values.len()).map_err(|_| too_big())?;
    let mut body = Vec::new();
    tag(&mut body, MI_UINT32, 8);
    body.extend_from_slice(&MX_DOUBLE_CLASS.to_le_bytes());
    body.extend_from_slice(&0u32.to_le_bytes());
    tag(&mut body, MI_INT32, 8);
    body.extend_from_slice(&1i32.to_le_bytes());
    body.extend_from_slice(&i32::try_from(n).map_err(|_| too_big())?.to_le_bytes());
    let name_bytes = name.as_bytes();
    let len = u32::try_from(name_bytes.len()).map_err(|_| too_big())?;
    if len <= 4 {
        body.extend_from_slice(&((len << 16) | MI_INT8).to_le_bytes());
        body.extend_from_slice(name_bytes);
    } else {
        tag(&mut body, MI_INT8, len);
        body.extend_from_slice(name_bytes);
    }
    pad8(&mut body);
    tag(&mut body, MI_DOUBLE, n.checked_mul(8).ok_or_else(too_big)?);
    for v in values {
        body.extend_from_slice(&v.to_le_bytes());
    }
    tag(
        out,
        MI_MATRIX,
        u32::try_from(body.len()).map_err(|_| too_big())?,
    );
    out.extend_from_slice(&body);
    Ok(())
}

/// The `.mat` file's bytes: `intrinsics` (1 × 11) and, when present,
/// `extrinsics` (1 × 6), each double kept bit for bit; the intrinsics are
/// checked first.
pub(crate) fn to_bytes(c: &CirnCalibration) -> Result<Vec<u8>, Error> {
    c.intrinsics.to_lens()?;
    let mut out = header();
    matrix(&mut out, "intrinsics", &c.intrinsics.to_array())?;
    if let Some(e) = c.extrinsics {
        matrix(&mut out, "extrinsics", &e.to_array())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    /// A name of up to 4 bytes takes the small data element format: its
    /// tag holds the length in the upper half and the bytes follow.
    #[test]
    fn short_names_use_the_small_format() {
        let mut out = Vec::new();
        super::matrix(&mut out, "ab", &[1.5]).expect("matrix");
        // 8 tag + 16 flags + 16 dims + 8 name + 8 tag + 8 data.
        assert_eq!(out.len(), 64);
        assert_eq!(&out[40..48], &[1, 0, 2, 0, b'a', b'b', 0, 0]);
        assert_eq!(&out[56..64], &1.5f64.to_le_bytes());
    }
}
