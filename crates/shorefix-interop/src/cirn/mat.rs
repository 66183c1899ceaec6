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
    let count = size.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    if !is_vector || count != Some(n) {
        let count = count.map_or_else(|| "too many".into(), |c| c.to_string());
        let shape: Vec<String> = size.iter().map(usize::to_string).collect();
        return Err(Error(format!(
            "{name}: {} ({count} numbers), expected 1 x {n}",
            shape.join(" x ")
        )));
    }
    real(a).map(Some)
}

/// Parses a `.mat` file's bytes: `intrinsics` (required), `extrinsics`.
pub(crate) fn parse(bytes: &[u8]) -> Result<CirnCalibration, Error> {
    if bytes.starts_with(b"MATLAB 7.3") {
        return Err(Error(
            "a MATLAB 7.3 (HDF5) .mat file, which cannot be read here: save it with save(..., '-v7')".into(),
        ));
    }
    let (reduced, names) = super::level5::select(bytes, &["intrinsics", "extrinsics"])?;
    let m = MatFile::parse(reduced.as_slice()).map_err(|e| {
        Error(format!(
            "not a MATLAB level 5 .mat file that can be read: {e}"
        ))
    })?;
    let intrinsics = vector(&m, "intrinsics", 11)?.ok_or_else(|| {
        if names.iter().any(|n| n == "intrinsics") {
            return Error(
                "intrinsics: not a real numeric matrix, or damaged (matfile cannot read it)"
                    .into(),
            );
        }
        Error(format!(
            "no variable `intrinsics` (the 1 x 11 vector NU NV c0U c0V fx fy d1 d2 d3 t1 t2); variables: {}",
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
