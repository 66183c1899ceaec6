//! Result lines: one JSON object per point (README.md, "Command line"), or a
//! human table. Each result is written into a byte buffer by itself, so the
//! points of the command line and those read from `--input` go through the
//! same formatting, a chunk at a time (`crate::stream`).

use std::io::Write;

use serde::Serialize;
use shorefix_core::{Fix, LocateError, Pixel, ProjectError, Uncertainty};

use crate::CliError;

/// One `locate` result (fields in output order).
#[derive(Serialize, Debug)]
pub struct LocateLine {
    u: f64,
    v: f64,
    status: &'static str,
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    fix: Option<FixJson>,
}

#[derive(Serialize, Debug)]
struct FixJson {
    lat: f64,
    lon: f64,
    h: f64,
    range: f64,
    east: f64,
    north: f64,
    footprint_along: f64,
    footprint_cross: f64,
    d_east_d_level: f64,
    d_north_d_level: f64,
    /// 1σ along/across the line of sight (metres), when the camera file has an
    /// `[uncertainty]` table: after the fields every result has.
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_along: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_cross: Option<f64>,
}

impl LocateLine {
    /// A line for pixel (u, v) and its result.
    pub fn new(u: f64, v: f64, r: Result<Fix, LocateError>) -> Self {
        match r {
            Ok(f) => Self {
                u,
                v,
                status: "ok",
                fix: Some(FixJson {
                    lat: f.lat_deg,
                    lon: f.lon_deg,
                    h: f.h_m,
                    range: f.range_m,
                    east: f.east_m,
                    north: f.north_m,
                    footprint_along: f.footprint_along_m,
                    footprint_cross: f.footprint_cross_m,
                    d_east_d_level: f.d_east_d_level,
                    d_north_d_level: f.d_north_d_level,
                    sigma_along: None,
                    sigma_cross: None,
                }),
            },
            Err(e) => Self {
                u,
                v,
                status: e.status(),
                fix: None,
            },
        }
    }
}

impl LocateLine {
    /// Adds the fix's 1σ error ellipse (`sigma_along`, `sigma_cross`, metres).
    pub fn with_uncertainty(mut self, unc: Option<Uncertainty>) -> Self {
        if let (Some(f), Some(u)) = (self.fix.as_mut(), unc) {
            f.sigma_along = Some(u.sigma_along_m);
            f.sigma_cross = Some(u.sigma_cross_m);
        }
        self
    }
}

/// One `project` result (fields in output order).
#[derive(Serialize, Debug)]
pub struct ProjectLine {
    lat: f64,
    lon: f64,
    h: f64,
    status: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    u: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    v: Option<f64>,
}

impl ProjectLine {
    /// A line for point (lat, lon, h) and its result; `outside_image` keeps u, v.
    pub fn new(lat: f64, lon: f64, h: f64, r: Result<Pixel, ProjectError>) -> Self {
        let (status, px) = match r {
            Ok(p) => ("ok", Some((p.u, p.v))),
            Err(e @ ProjectError::OutsideImage { u, v }) => (e.status(), Some((u, v))),
            Err(e) => (e.status(), None),
        };
        Self {
            lat,
            lon,
            h,
            status,
            u: px.map(|p| p.0),
            v: px.map(|p| p.1),
        }
    }
}

/// Writes `text` to stdout: a closed pipe (`| head`, `| true`) ends quietly,
/// any other failure (a full device) is an error naming stdout. Every
/// stdout write of the command line goes through here: `print!` would
/// panic.
pub fn emit(text: &str) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // A closed pipe is not an error of ours.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError(format!("stdout: {e}"))),
    }
}

/// A writing command's report (summary, residuals): [`emit`], unless the
/// command's output file *is* stdout (`-o /dev/stdout` into a pipe or a
/// terminal): then the report goes to stderr, so as not to be mixed into
/// the file's bytes.
pub fn emit_report(text: &str, output: &std::path::Path) -> Result<(), CliError> {
    if shorefix_io::same_file(output, std::path::Path::new("/dev/stdout")) {
        let mut err = std::io::stderr().lock();
        let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
        return Ok(());
    }
    emit(text)
}

/// Writes `shorefix: MESSAGE` and a newline to stderr; a stderr that cannot
/// be written (closed, full) is ignored, as there is nowhere left to say so
/// (`eprintln!` would panic).
pub fn warn(message: &str) {
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "shorefix: {message}").and_then(|()| err.flush());
}

/// Appends `line` as one JSON object and a newline to `out`, with `"id"`
/// (a JSON string) first when an id is given. Numbers are serde_json's
/// shortest round-trip digits, the same for every path.
pub fn write_json<T: Serialize>(id: Option<&str>, line: &T, out: &mut Vec<u8>) {
    let start = out.len();
    // Serializing plain structs of numbers and static strings into a Vec
    // cannot fail.
    let _ = serde_json::to_writer(&mut *out, line);
    if let Some(id) = id {
        let mut head = Vec::with_capacity(id.len() + 8);
        head.extend_from_slice(b"{\"id\":");
        let _ = serde_json::to_writer(&mut head, id);
        head.push(b',');
        // Replace the object's opening brace by `{"id":"…",`.
        out.splice(start..start + 1, head);
    }
    out.push(b'\n');
}

/// The id column of the table: left-aligned, at least 10 wide.
fn write_id(id: Option<&str>, out: &mut Vec<u8>) {
    if let Some(id) = id {
        let _ = write!(out, "{id:<10} ");
    }
}

/// The header line of the `locate` table; with `sigmas` (the camera file has
/// an `[uncertainty]` table) the `sig_along`, `sig_cross` columns, with `id`
/// the id column first.
pub fn locate_header(sigmas: bool, id: bool) -> String {
    let mut s = String::new();
    if id {
        s.push_str(&format!("{:<10} ", "id"));
    }
    s.push_str(&format!(
        "{:>10} {:>10}  {:<14} {:>13} {:>14} {:>8} {:>11} {:>11} {:>11} {:>9} {:>9}",
        "u", "v", "status", "lat", "lon", "h", "range", "east", "north", "along", "cross"
    ));
    if sigmas {
        s.push_str(&format!(" {:>9} {:>9}", "sig_along", "sig_cross"));
    }
    s.push('\n');
    s
}

impl LocateLine {
    /// Appends this result as one table line to `out`.
    pub fn write_text(&self, id: Option<&str>, out: &mut Vec<u8>) {
        write_id(id, out);
        let _ = write!(
            out,
            "{:>10.3} {:>10.3}  {:<14}",
            self.u, self.v, self.status
        );
        if let Some(f) = &self.fix {
            let _ = write!(
                out,
                " {:>13.8} {:>14.8} {:>8.3} {:>11.3} {:>11.3} {:>11.3} {:>9.3} {:>9.3}",
                f.lat, f.lon, f.h, f.range, f.east, f.north, f.footprint_along, f.footprint_cross
            );
            if let (Some(a), Some(c)) = (f.sigma_along, f.sigma_cross) {
                let _ = write!(out, " {a:>9.3} {c:>9.3}");
            }
        }
        out.push(b'\n');
    }
}

/// The header line of the `project` table, with `id` the id column first.
pub fn project_header(id: bool) -> String {
    let mut s = String::new();
    if id {
        s.push_str(&format!("{:<10} ", "id"));
    }
    s.push_str(&format!(
        "{:>13} {:>14} {:>9}  {:<14} {:>12} {:>12}\n",
        "lat", "lon", "h", "status", "u", "v"
    ));
    s
}

impl ProjectLine {
    /// Appends this result as one table line to `out`.
    pub fn write_text(&self, id: Option<&str>, out: &mut Vec<u8>) {
        write_id(id, out);
        let _ = write!(
            out,
            "{:>13.8} {:>14.8} {:>9.3}  {:<14}",
            self.lat, self.lon, self.h, self.status
        );
        if let (Some(u), Some(v)) = (self.u, self.v) {
            let _ = write!(out, " {u:>12.6} {v:>12.6}");
        }
        out.push(b'\n');
    }
}

/// The result of an input line that could not be read (`--keep-going`).
#[derive(Serialize, Debug)]
pub struct BadLine<'a> {
    /// The line's number in the input, from 1.
    pub line: u64,
    /// Always `bad_input`.
    pub status: &'static str,
    /// What is wrong with it.
    pub error: &'a str,
}

impl BadLine<'_> {
    /// Appends this line to the table: `-` in each of the `dashes` value
    /// columns before the status (their widths), then the line number and
    /// the error.
    pub fn write_text(&self, id: Option<&str>, dashes: &[usize], out: &mut Vec<u8>) {
        write_id(id, out);
        for (i, w) in dashes.iter().enumerate() {
            let sep = if i == 0 { "" } else { " " };
            let _ = write!(out, "{sep}{:>w$}", "-");
        }
        let _ = writeln!(
            out,
            "  {:<14} line {}: {}",
            self.status, self.line, self.error
        );
    }
}
