//! A pass over a MATLAB level 5 file before `matfile` sees it.
//!
//! `matfile` 0.5 reads a well-formed file well, but on a damaged one it
//! stops quietly at a cut element (a truncated file would look like one
//! without its later variables), prints to stdout and stderr, and with
//! overflow checks on panics on dimensions whose product overflows i32.
//! So the file's top-level data elements are walked here first: each is an
//! 8-byte tag (type, byte count, in the byte order of the header's bytes
//! 126..128) and its bytes, padded to 8 unless compressed (type 15, a zlib
//! stream holding one element, inflated here under a cap). Of the
//! matrices (type 14) only the wanted names are kept, their dimensions
//! checked, and `matfile` gets a file of those alone, uncompressed.

use std::io::Read as _;

use crate::{shown, Error};

/// The most bytes one compressed variable may inflate to (64 MiB: CIRN's
/// vectors take a few hundred).
const INFLATED_CAP: u64 = 64 * 1024 * 1024;

const MATRIX: u32 = 14;
const COMPRESSED: u32 = 15;

/// The 32-bit word at `at` in the file's byte order.
fn word(bytes: &[u8], at: usize, big: bool) -> Option<u32> {
    let b: [u8; 4] = bytes.get(at..at.checked_add(4)?)?.try_into().ok()?;
    Some(if big {
        u32::from_be_bytes(b)
    } else {
        u32::from_le_bytes(b)
    })
}

/// A matrix element's (type 14, tag included) name, and whether its
/// dimensions multiply without overflow in i32, as `matfile` multiplies
/// them; `None` when its first sub-elements are not flags, dimensions and
/// name (then `matfile` refuses it itself).
fn matrix_name(e: &[u8], big: bool) -> Option<(String, bool)> {
    // Array flags: a full tag (type 6, 8 bytes) and two words.
    let mut at = 8 + 16;
    let (dims_type, dims_len) = (word(e, at, big)?, word(e, at + 4, big)? as usize);
    if dims_type != 5 || dims_len % 4 != 0 {
        return None;
    }
    let mut product: Option<i32> = Some(1);
    for k in 0..dims_len / 4 {
        let d = word(e, at + 8 + 4 * k, big)? as i32;
        product = product.and_then(|p| p.checked_mul(d));
    }
    at += (8 + dims_len).next_multiple_of(8);
    let tag = word(e, at, big)?;
    let name = if tag >> 16 != 0 {
        // Small element: length in the upper half, up to 4 bytes after.
        e.get(at + 4..at + 4 + (tag >> 16) as usize)?
    } else {
        let n = word(e, at + 4, big)? as usize;
        e.get(at + 8..(at + 8).checked_add(n)?)?
    };
    Some((
        String::from_utf8_lossy(name).into_owned(),
        product.is_some(),
    ))
}

/// The file reduced to the matrices named in `wanted` (uncompressed), and
/// the names of every matrix it holds.
pub(crate) fn select(bytes: &[u8], wanted: &[&str]) -> Result<(Vec<u8>, Vec<String>), Error> {
    let big = match bytes.get(126..128) {
        Some(b"IM") => false,
        Some(b"MI") => true,
        _ => {
            return Err(Error(
                "not a MATLAB level 5 .mat file: no byte-order mark in its header".into(),
            ))
        }
    };
    let cut = |at: usize| {
        Error(format!(
            "a truncated .mat file: the data element at byte {at} runs past its end ({} bytes)",
            bytes.len()
        ))
    };
    let mut out = bytes[..128].to_vec();
    let mut names = Vec::new();
    let mut at = 128;
    while at < bytes.len() {
        let (Some(kind), Some(n)) = (word(bytes, at, big), word(bytes, at + 4, big)) else {
            return Err(cut(at));
        };
        if kind >> 16 != 0 {
            // A small element (no variable): its tag holds it whole.
            at += 8;
            continue;
        }
        let end = at
            .checked_add(8 + n as usize)
            .filter(|&e| e <= bytes.len())
            .ok_or_else(|| cut(at))?;
        let inflated;
        let element = match kind {
            COMPRESSED => {
                let mut buf = Vec::new();
                flate2::read::ZlibDecoder::new(&bytes[at + 8..end])
                    .take(INFLATED_CAP + 1)
                    .read_to_end(&mut buf)
                    .map_err(|e| {
                        Error(format!(
                            "the compressed variable at byte {at} does not inflate: {e}"
                        ))
                    })?;
                if buf.len() as u64 > INFLATED_CAP {
                    return Err(Error(format!(
                        "the compressed variable at byte {at} inflates past 64 MiB"
                    )));
                }
                inflated = buf;
                &inflated[..]
            }
            _ => &bytes[at..end],
        };
        at = if kind == COMPRESSED {
            end
        } else {
            end.next_multiple_of(8).min(bytes.len())
        };
        if word(element, 0, big) != Some(MATRIX) {
            continue;
        }
        let Some((name, dims_fit)) = matrix_name(element, big) else {
            continue;
        };
        if wanted.contains(&name.as_str()) {
            if !dims_fit {
                return Err(Error(format!(
                    "{}: its dimensions' product overflows",
                    shown(&name)
                )));
            }
            out.extend_from_slice(element);
            out.resize(out.len().next_multiple_of(8), 0);
        }
        names.push(shown(&name));
    }
    Ok((out, names))
}
