//! CIRN's `.mat` files, read with the `matfile` crate (MATLAB level 5;
//! numeric arrays only, every other variable skipped).

use matfile::{MatFile, NumericData};

use super::{CirnCalibration, CirnExtrinsics, CirnIntrinsics};
use crate::Error;

/// A real numeric array's elements as f64 (every MATLAB numeric class
/// converts exactly except 64-bit integers past 2⁵³).
fn real(a: &matfile::Array) -> Result<Vec<f64>, Error> {
    let name = a.name();
    let complex = || Error(format!("{name}: complex numbers; expected real ones"));
    Ok(match a.data() {
        NumericData::Double { real, imag } => {
            if imag.is_some() {
                return Err(complex());
            }
            real.clone()
        }
        NumericData::Single { real, imag } => {
            if imag.is_some() {
                return Err(complex());
            }
            real.iter().map(|&x| f64::from(x)).collect()
        }
        NumericData::Int8 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::UInt8 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::Int16 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::UInt16 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::Int32 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::UInt32 { real, .. } => real.iter().map(|&x| f64::from(x)).collect(),
        NumericData::Int64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        NumericData::UInt64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
    })
}

/// The vector `name` (1 × n or n × 1) of a .mat file, `None` when absent.
fn vector(m: &MatFile, name: &str, n: usize) -> Result<Option<Vec<f64>>, Error> {
    let Some(a) = m.find_by_name(name) else {
        return Ok(None);
    };
    let size = a.size();
    let is_vector = size.len() == 2 && (size[0] == 1 || size[1] == 1);
    let count: usize = size.iter().product();
    if !is_vector || count != n {
        let shape: Vec<String> = size.iter().map(usize::to_string).collect();
        return Err(Error(format!(
            "{name}: {} ({count} numbers), expected 1 x {n}",
            shape.join(" x ")
        )));
    }
    real(a).map(Some)
}

/// Checks that a level 5 file's top-level data elements fill it exactly:
/// `matfile` stops quietly at a cut element, and a truncated file would
/// otherwise look like one without the variables after the cut. Each
/// element after the 128-byte header is an 8-byte tag (type, byte count;
/// the header's bytes 126..128 say the byte order) and its bytes, padded
/// to 8 except a compressed one (type 15).
fn check_elements(bytes: &[u8]) -> Result<(), Error> {
    let cut = |at: usize| {
        Error(format!(
            "a truncated .mat file: the data element at byte {at} runs past its end ({} bytes)",
            bytes.len()
        ))
    };
    let big = match bytes.get(126..128) {
        Some(b"IM") => false,
        Some(b"MI") => true,
        _ => {
            return Err(Error(
                "not a MATLAB level 5 .mat file: no byte-order mark in its header".into(),
            ))
        }
    };
    let word = |at: usize| -> Option<u32> {
        let b: [u8; 4] = bytes.get(at..at + 4)?.try_into().ok()?;
        Some(if big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    };
    let mut at = 128;
    while at < bytes.len() {
        let (Some(kind), Some(n)) = (word(at), word(at + 4)) else {
            return Err(cut(at));
        };
        let end = if kind >> 16 != 0 {
            // Small element: type, count and up to 4 bytes in one tag.
            at + 8
        } else {
            let end = at
                .checked_add(8 + n as usize)
                .filter(|&e| e <= bytes.len())
                .ok_or_else(|| cut(at))?;
            if kind == 15 {
                end
            } else {
                end.next_multiple_of(8).min(bytes.len())
            }
        };
        at = end;
    }
    Ok(())
}

/// Parses a `.mat` file's bytes: `intrinsics` (required), `extrinsics`.
pub(crate) fn parse(bytes: &[u8]) -> Result<CirnCalibration, Error> {
    if bytes.starts_with(b"MATLAB 7.3") {
        return Err(Error(
            "a MATLAB 7.3 (HDF5) .mat file, which cannot be read here: save it with save(..., '-v7')".into(),
        ));
    }
    check_elements(bytes)?;
    let m = MatFile::parse(bytes).map_err(|e| {
        Error(format!(
            "not a MATLAB level 5 .mat file that can be read: {e}"
        ))
    })?;
    let intrinsics = vector(&m, "intrinsics", 11)?.ok_or_else(|| {
        let names: Vec<&str> = m.arrays().iter().map(matfile::Array::name).collect();
        Error(format!(
            "no variable `intrinsics` (the 1 x 11 vector NU NV c0U c0V fx fy d1 d2 d3 t1 t2); numeric variables: {}",
            if names.is_empty() { "none".to_string() } else { names.join(", ") }
        ))
    })?;
    let intrinsics = CirnIntrinsics::from_slice(&intrinsics)?;
    let extrinsics = match vector(&m, "extrinsics", 6)? {
        Some(v) => Some(CirnExtrinsics::from_slice(&v)?),
        None => None,
    };
    CirnCalibration::checked(intrinsics, extrinsics)
}
