//! The text form of a CIRN calibration:
//!
//! ```text
//! # intrinsics: NU NV c0U c0V fx fy d1 d2 d3 t1 t2
//! 1392 1040 696.5 520.5 1510.2 1511.7 -0.21 0.11 -0.02 0.0003 -0.0005
//! # extrinsics: x y z azimuth tilt swing (radians)
//! 412.5, 1180.25, 15.75, 4.71238898038469, 1.2217304763960306, -0.0174532925199433
//! ```
//!
//! `#` starts a comment to the end of the line; blank lines are skipped.
//! The first line of numbers is the intrinsics (11 numbers), an optional
//! second the extrinsics (6); numbers are separated by white space and/or
//! commas (as MATLAB's `dlmwrite` and `disp` print a vector). Nothing else
//! may follow.

use std::fmt::Write as _;

use super::{CirnCalibration, CirnExtrinsics, CirnIntrinsics, EXTRINSICS_NAMES, INTRINSICS_NAMES};
use crate::{number, Error};

/// Parses the text form; errors name the line.
pub fn parse(text: &str) -> Result<CirnCalibration, Error> {
    let mut vectors: Vec<(usize, Vec<f64>)> = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line_no = i + 1;
        let content = line.split('#').next().unwrap_or("");
        let tokens: Vec<&str> = content
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .collect();
        if tokens.is_empty() {
            continue;
        }
        if vectors.len() == 2 {
            return Err(Error(format!(
                "line {line_no}: a third line of numbers; the file holds the intrinsics (11 numbers) and the extrinsics (6) only"
            )));
        }
        let mut v = Vec::with_capacity(tokens.len());
        for t in tokens {
            let x = number::parse(t).ok_or_else(|| {
                Error(format!(
                    "line {line_no}: `{}` is not a number",
                    crate::shown(t)
                ))
            })?;
            v.push(x);
        }
        vectors.push((line_no, v));
    }
    let mut it = vectors.into_iter();
    let (line_no, v) = it.next().ok_or_else(|| {
        Error(format!(
            "no intrinsics: expected a line of 11 numbers ({})",
            INTRINSICS_NAMES.join(" ")
        ))
    })?;
    let at = |e: Error, n: usize| Error(format!("line {n}: {}", e.0));
    let intrinsics = CirnIntrinsics::from_slice(&v).map_err(|e| at(e, line_no))?;
    let extrinsics = match it.next() {
        Some((n, v)) => Some(CirnExtrinsics::from_slice(&v).map_err(|e| at(e, n))?),
        None => None,
    };
    CirnCalibration::checked(intrinsics, extrinsics)
}

/// The text form, numbers in the shortest form that reads back bit for bit;
/// the intrinsics are checked first.
pub fn to_string(c: &CirnCalibration) -> Result<String, Error> {
    c.intrinsics.to_lens()?;
    let line = |v: &[f64]| {
        v.iter()
            .map(|&x| number::format(x))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# CIRN intrinsics: {} (c0U, c0V 1-based: U = 1 at the centre of the first column)\n{}",
        INTRINSICS_NAMES.join(" "),
        line(&c.intrinsics.to_array())
    );
    if let Some(e) = c.extrinsics {
        let _ = writeln!(
            s,
            "# CIRN extrinsics: {} (radians)\n{}",
            EXTRINSICS_NAMES.join(" "),
            line(&e.to_array())
        );
    }
    Ok(s)
}
