//! The CSV inputs: AIS reports as data services export them, and camera
//! detections.

use crate::bad::{BadKind, BadLines};
use crate::track::{AisData, Report};

/// One camera detection: where a hull meets the water.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// Frame time, UTC seconds (Unix time); detections with equal times are
    /// one frame.
    pub time_s: f64,
    /// Column of the bottom centre of the box, pixels (u right, the centre
    /// of the top-left pixel at 0).
    pub u: f64,
    /// Row, pixels (v down).
    pub v: f64,
}

/// Detections and the lines skipped.
#[derive(Clone, Debug, Default)]
pub struct Detections {
    /// In input order.
    pub detections: Vec<Detection>,
    /// Skipped lines by kind.
    pub bad: BadLines,
}

/// The header's columns mapped to their positions; `Err` names what is
/// missing.
fn columns<const N: usize>(
    header: &str,
    required: [&str; N],
    optional: &[&str],
    what: &str,
) -> Result<([usize; N], Vec<Option<usize>>), String> {
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let find = |n: &str| names.iter().position(|c| c.eq_ignore_ascii_case(n));
    let mut req = [0; N];
    for (slot, name) in req.iter_mut().zip(required) {
        *slot = find(name).ok_or_else(|| {
            format!(
                "{what}: the first line must be a header naming the columns {}, got {header:?}",
                required.join(",")
            )
        })?;
    }
    Ok((req, optional.iter().map(|n| find(n)).collect()))
}

/// A number in column `i` of `cells`; `Err` when missing or not finite.
fn number(cells: &[&str], i: usize) -> Result<f64, BadKind> {
    let c = cells.get(i).ok_or(BadKind::Truncated)?;
    let x: f64 = c.trim().parse().map_err(|_| BadKind::Malformed)?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(BadKind::Malformed)
    }
}

/// An optional number: no column or an empty cell → `None`.
fn optional(cells: &[&str], i: Option<usize>) -> Result<Option<f64>, BadKind> {
    let Some(i) = i else { return Ok(None) };
    match cells.get(i) {
        Some(c) if !c.trim().is_empty() => number(cells, i).map(Some),
        _ => Ok(None),
    }
}

/// Reads AIS reports from CSV `time,mmsi,lat,lon[,sog,cog,heading]` (a
/// header naming the columns required, in any order; time in UTC seconds,
/// SOG in knots, COG and heading in degrees from true north; empty, or the
/// AIS "not available" values SOG 102.3, COG 360, heading 511, for none).
/// Rows out of time order, malformed or out of range are counted and
/// skipped; `Err` (one line) when the header is missing.
pub fn read_ais_csv(text: &str) -> Result<AisData, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("AIS CSV: the file is empty")?;
    let (req, opt) = columns(
        header,
        ["time", "mmsi", "lat", "lon"],
        &["sog", "cog", "heading"],
        "AIS CSV",
    )?;
    let mut data = AisData::default();
    let mut last_t = f64::NEG_INFINITY;
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let row = || -> Result<Report, BadKind> {
            let [t, m, la, lo] = req;
            let time_s = number(&cells, t)?;
            let mmsi: u32 = cells
                .get(m)
                .ok_or(BadKind::Truncated)?
                .trim()
                .parse()
                .map_err(|_| BadKind::Malformed)?;
            let lat_deg = number(&cells, la)?;
            let lon_deg = number(&cells, lo)?;
            if !(lat_deg.abs() <= 90.0 && lon_deg.abs() <= 180.0) {
                return Err(BadKind::NoPosition);
            }
            let get = |k: usize| optional(&cells, opt.get(k).copied().flatten());
            let sog_kn = get(0)?.filter(|s| (0.0..102.25).contains(s));
            let cog_deg = get(1)?.filter(|c| (0.0..360.0).contains(c));
            let heading_deg = get(2)?.filter(|h| (0.0..360.0).contains(h));
            Ok(Report {
                time_s,
                mmsi,
                lat_deg,
                lon_deg,
                sog_kn,
                cog_deg,
                heading_deg,
            })
        };
        match row() {
            Ok(r) if r.time_s < last_t => data.bad.add(BadKind::OutOfOrder, i + 1),
            Ok(r) => {
                last_t = r.time_s;
                data.reports.push(r);
            }
            Err(k) => data.bad.add(k, i + 1),
        }
    }
    Ok(data)
}

/// Reads detections from CSV `time,u,v[,width,height,score]` (header
/// required; the extra columns are read past). A detection outside the
/// image of `width` × `height` pixels (u in [−0.5, width − 0.5], v alike),
/// out of time order or malformed is counted and skipped; `Err` (one line)
/// when the header is missing.
pub fn read_detections(text: &str, width: u32, height: u32) -> Result<Detections, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("detections: the file is empty")?;
    let (req, _) = columns(header, ["time", "u", "v"], &[], "detections")?;
    let (w, h) = (f64::from(width) - 0.5, f64::from(height) - 0.5);
    let mut out = Detections::default();
    let mut last_t = f64::NEG_INFINITY;
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let [t, u, v] = req;
        let d = (|| {
            Ok::<_, BadKind>(Detection {
                time_s: number(&cells, t)?,
                u: number(&cells, u)?,
                v: number(&cells, v)?,
            })
        })();
        match d {
            Ok(d) if d.time_s < last_t => out.bad.add(BadKind::OutOfOrder, i + 1),
            Ok(d) if !((-0.5..=w).contains(&d.u) && (-0.5..=h).contains(&d.v)) => {
                out.bad.add(BadKind::OutsideImage, i + 1);
            }
            Ok(d) => {
                last_t = d.time_s;
                out.detections.push(d);
            }
            Err(k) => out.bad.add(k, i + 1),
        }
    }
    Ok(out)
}
