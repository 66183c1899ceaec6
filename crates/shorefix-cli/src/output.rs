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
    /// Decimals of x and y in the table (`--crs`).
    #[serde(skip)]
    xy_decimals: usize,
}

#[derive(Serialize, Debug)]
struct FixJson {
    lat: f64,
    lon: f64,
    h: f64,
    /// The fix in the CRS of `--crs`: x, y in its unit, z its height.
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    z: Option<f64>,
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
                xy_decimals: 0,
                fix: Some(FixJson {
                    lat: f.lat_deg,
                    lon: f.lon_deg,
                    h: f.h_m,
                    x: None,
                    y: None,
                    z: None,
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
                xy_decimals: 0,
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

    /// The fix's (x, y, z) in the CRS of `--crs` (a fix only), after h;
    /// `xy_decimals` of x and y in the table.
    #[must_use]
    pub fn with_xyz(mut self, xyz: Option<[f64; 3]>, xy_decimals: usize) -> Self {
        if let (Some(f), Some([x, y, z])) = (&mut self.fix, xyz) {
            (f.x, f.y, f.z) = (Some(x), Some(y), Some(z));
        }
        self.xy_decimals = xy_decimals;
        self
    }

    /// The fix's latitude, longitude (degrees) and ellipsoidal height
    /// (metres), None for a pixel without one.
    #[must_use]
    pub fn geodetic(&self) -> Option<[f64; 3]> {
        self.fix.as_ref().map(|f| [f.lat, f.lon, f.h])
    }
}

/// One `project` result (fields in output order).
#[derive(Serialize, Debug)]
pub struct ProjectLine {
    /// The point in the CRS of `--crs`, as given (z: the water surface's
    /// when left out).
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    y: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    z: Option<f64>,
    /// Decimals of x and y in the table.
    #[serde(skip)]
    xy_decimals: usize,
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
            x: None,
            y: None,
            z: None,
            xy_decimals: 0,
            lat,
            lon,
            h,
            status,
            u: px.map(|p| p.0),
            v: px.map(|p| p.1),
        }
    }

    /// The point as given in the CRS of `--crs`, first in the line;
    /// `xy_decimals` of x and y in the table.
    #[must_use]
    pub fn with_xyz(mut self, [x, y, z]: [f64; 3], xy_decimals: usize) -> Self {
        (self.x, self.y, self.z) = (Some(x), Some(y), Some(z));
        self.xy_decimals = xy_decimals;
        self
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
/// an `[uncertainty]` table) the `sig_along`, `sig_cross` columns, with `xyz`
/// (`--crs`) the `x`, `y`, `z` columns after `h`, with `id` the id column
/// first.
pub fn locate_header(sigmas: bool, xyz: bool, id: bool) -> String {
    let mut s = String::new();
    if id {
        s.push_str(&format!("{:<10} ", "id"));
    }
    s.push_str(&format!(
        "{:>10} {:>10}  {:<14} {:>13} {:>14} {:>8}",
        "u", "v", "status", "lat", "lon", "h"
    ));
    if xyz {
        s.push_str(&format!(" {:>14} {:>14} {:>9}", "x", "y", "z"));
    }
    s.push_str(&format!(
        " {:>11} {:>11} {:>11} {:>9} {:>9}",
        "range", "east", "north", "along", "cross"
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
        fixed(out, self.u, 3, 10);
        out.push(b' ');
        fixed(out, self.v, 3, 10);
        status_column(out, self.status);
        if let Some(f) = &self.fix {
            for (x, prec, width) in [(f.lat, 8, 13), (f.lon, 8, 14), (f.h, 3, 8)] {
                out.push(b' ');
                fixed(out, x, prec, width);
            }
            if let (Some(x), Some(y), Some(z)) = (f.x, f.y, f.z) {
                for (x, prec, width) in [
                    (x, self.xy_decimals, 14),
                    (y, self.xy_decimals, 14),
                    (z, 3, 9),
                ] {
                    out.push(b' ');
                    fixed(out, x, prec, width);
                }
            }
            for (x, prec, width) in [
                (f.range, 3, 11),
                (f.east, 3, 11),
                (f.north, 3, 11),
                (f.footprint_along, 3, 9),
                (f.footprint_cross, 3, 9),
            ] {
                out.push(b' ');
                fixed(out, x, prec, width);
            }
            if let (Some(a), Some(c)) = (f.sigma_along, f.sigma_cross) {
                out.push(b' ');
                fixed(out, a, 3, 9);
                out.push(b' ');
                fixed(out, c, 3, 9);
            }
        }
        out.push(b'\n');
    }

    /// Appends this result as one JSON line to `out`: the bytes
    /// `serde_json` writes for [`LocateLine`] (checked by a test), without
    /// its map machinery.
    pub fn write_json(&self, id: Option<&str>, out: &mut Vec<u8>) {
        json_open(out, id);
        json_number(out, b"\"u\":", self.u);
        json_number(out, b",\"v\":", self.v);
        json_status(out, self.status);
        if let Some(f) = &self.fix {
            json_number(out, b",\"lat\":", f.lat);
            json_number(out, b",\"lon\":", f.lon);
            json_number(out, b",\"h\":", f.h);
            if let (Some(x), Some(y), Some(z)) = (f.x, f.y, f.z) {
                json_number(out, b",\"x\":", x);
                json_number(out, b",\"y\":", y);
                json_number(out, b",\"z\":", z);
            }
            json_number(out, b",\"range\":", f.range);
            json_number(out, b",\"east\":", f.east);
            json_number(out, b",\"north\":", f.north);
            json_number(out, b",\"footprint_along\":", f.footprint_along);
            json_number(out, b",\"footprint_cross\":", f.footprint_cross);
            json_number(out, b",\"d_east_d_level\":", f.d_east_d_level);
            json_number(out, b",\"d_north_d_level\":", f.d_north_d_level);
            if let Some(a) = f.sigma_along {
                json_number(out, b",\"sigma_along\":", a);
            }
            if let Some(c) = f.sigma_cross {
                json_number(out, b",\"sigma_cross\":", c);
            }
        }
        out.extend_from_slice(b"}\n");
    }
}

/// `{`, and `"id":"…",` when an id is given.
fn json_open(out: &mut Vec<u8>, id: Option<&str>) {
    out.push(b'{');
    if let Some(id) = id {
        out.extend_from_slice(b"\"id\":");
        // A string into a Vec cannot fail.
        let _ = serde_json::to_writer(&mut *out, id);
        out.push(b',');
    }
}

/// `key` (with its quotes and colon) and `x` as serde_json writes an f64:
/// its shortest round-trip digits, `null` when not finite.
fn json_number(out: &mut Vec<u8>, key: &[u8], x: f64) {
    out.extend_from_slice(key);
    let _ = serde_json::to_writer(&mut *out, &x);
}

/// `,"status":"…"` (the status words need no escaping).
fn json_status(out: &mut Vec<u8>, status: &str) {
    out.extend_from_slice(b",\"status\":\"");
    out.extend_from_slice(status.as_bytes());
    out.push(b'"');
}

/// Two spaces and the status, left-aligned in 14 columns (`  {:<14}`).
fn status_column(out: &mut Vec<u8>, status: &str) {
    out.extend_from_slice(b"  ");
    out.extend_from_slice(status.as_bytes());
    for _ in status.len()..14 {
        out.push(b' ');
    }
}

/// Appends `x` exactly as `format!("{:>width$.prec$}", x)` writes it, fast
/// for the numbers of a result line (checked by a test on many f64).
///
/// Rust writes the exact binary value rounded to `prec` decimals, a tie to
/// the even digit, and keeps the sign of a negative value that rounds to
/// zero (`-0.000`). For a finite |x| < 2^49 and `prec` <= 9 the same is done
/// here in integers: x = m·2^e with m < 2^53 and e < 0, so x·10^prec =
/// m·10^prec / 2^-e: its integer part by a shift, its decimals from the
/// fraction bits times 10^prec in a u128, rounded on the remainder against
/// half the divisor. Anything else goes to
/// `format!` itself.
pub fn fixed(out: &mut Vec<u8>, x: f64, prec: usize, width: usize) {
    const LIMIT: f64 = (1u64 << 49) as f64;
    if !x.is_finite() || x.abs() >= LIMIT || prec > 9 {
        let _ = write!(out, "{x:>width$.prec$}");
        return;
    }
    let bits = x.to_bits();
    let negative = bits >> 63 == 1;
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    // |x| < 2^49 with m >= 2^52 for a normal number: e <= -4, and x is
    // m / 2^shift with shift >= 4. Its integer part is m >> shift; its
    // fraction bits times 10^prec, shifted back, give the decimals, and the
    // bits shifted out decide the rounding.
    let shift = (-e) as u32;
    let pow = 10u64.pow(prec as u32);
    let (mut int, mut frac) = if shift >= 128 {
        // x·10^prec < 2^53·10^9·2^-128, far below one half: 0.
        (0, 0)
    } else {
        let int = if shift < 64 { m >> shift } else { 0 };
        let bits = if shift < 64 {
            m & ((1u64 << shift) - 1)
        } else {
            m
        };
        let scaled = u128::from(bits) * u128::from(pow);
        let q = (scaled >> shift) as u64;
        let r = scaled & ((1u128 << shift) - 1);
        let half = 1u128 << (shift - 1);
        // Ties go to the even last digit: the parity of int·10^prec + q.
        let odd = if prec == 0 { int & 1 == 1 } else { q & 1 == 1 };
        if r > half || (r == half && odd) {
            if q + 1 == pow {
                (int + 1, 0)
            } else {
                (int, q + 1)
            }
        } else {
            (int, q)
        }
    };
    // Digits into a small buffer, right to left (int < 2^49 + 1).
    let mut buf = [0u8; 40];
    let mut at = buf.len();
    if prec > 0 {
        for _ in 0..prec {
            at -= 1;
            buf[at] = b'0' + (frac % 10) as u8;
            frac /= 10;
        }
        at -= 1;
        buf[at] = b'.';
    }
    loop {
        at -= 1;
        buf[at] = b'0' + (int % 10) as u8;
        int /= 10;
        if int == 0 {
            break;
        }
    }
    if negative {
        at -= 1;
        buf[at] = b'-';
    }
    let digits = &buf[at..];
    for _ in digits.len()..width {
        out.push(b' ');
    }
    out.extend_from_slice(digits);
}

/// The header line of the `project` table, with `xyz` (`--crs`) the `x`,
/// `y`, `z` columns first, with `id` the id column before them.
pub fn project_header(xyz: bool, id: bool) -> String {
    let mut s = String::new();
    if id {
        s.push_str(&format!("{:<10} ", "id"));
    }
    if xyz {
        s.push_str(&format!("{:>14} {:>14} {:>9} ", "x", "y", "z"));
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
        if let (Some(x), Some(y), Some(z)) = (self.x, self.y, self.z) {
            for (x, prec, width) in [
                (x, self.xy_decimals, 14),
                (y, self.xy_decimals, 14),
                (z, 3, 9),
            ] {
                fixed(out, x, prec, width);
                out.push(b' ');
            }
        }
        fixed(out, self.lat, 8, 13);
        out.push(b' ');
        fixed(out, self.lon, 8, 14);
        out.push(b' ');
        fixed(out, self.h, 3, 9);
        status_column(out, self.status);
        if let (Some(u), Some(v)) = (self.u, self.v) {
            out.push(b' ');
            fixed(out, u, 6, 12);
            out.push(b' ');
            fixed(out, v, 6, 12);
        }
        out.push(b'\n');
    }

    /// Appends this result as one JSON line to `out` (the bytes serde_json
    /// writes for [`ProjectLine`]).
    pub fn write_json(&self, id: Option<&str>, out: &mut Vec<u8>) {
        json_open(out, id);
        if let (Some(x), Some(y), Some(z)) = (self.x, self.y, self.z) {
            json_number(out, b"\"x\":", x);
            json_number(out, b",\"y\":", y);
            json_number(out, b",\"z\":", z);
            json_number(out, b",\"lat\":", self.lat);
        } else {
            json_number(out, b"\"lat\":", self.lat);
        }
        json_number(out, b",\"lon\":", self.lon);
        json_number(out, b",\"h\":", self.h);
        json_status(out, self.status);
        if let (Some(u), Some(v)) = (self.u, self.v) {
            json_number(out, b",\"u\":", u);
            json_number(out, b",\"v\":", v);
        }
        out.extend_from_slice(b"}\n");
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic stream of f64: random bit patterns (every exponent,
    /// NaN and infinities among them), values in the ranges results take,
    /// exact ties at each precision, and their neighbours.
    struct Numbers(u64);

    impl Numbers {
        fn bits(&mut self) -> u64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        }

        fn unit(&mut self) -> f64 {
            (self.bits() >> 11) as f64 / (1u64 << 53) as f64
        }

        fn next(&mut self) -> f64 {
            let sign = if self.bits() & 1 == 0 { 1.0 } else { -1.0 };
            match self.bits() % 8 {
                0 => f64::from_bits(self.bits()),
                1 => sign * 2e5 * self.unit(),
                2 => sign * 200.0 * self.unit(),
                3 => sign * 10f64.powf(self.unit() * 34.0 - 17.0),
                4 => {
                    // k / 2^j: exact ties of 3, 6 and 8 decimals among them.
                    let j = self.bits() % 30;
                    sign * (self.bits() % (1 << 40)) as f64 / (1u64 << j) as f64
                }
                5 => {
                    // Next to a decimal tie: (n + 0.5)·10^-p and its neighbours.
                    let p = [3, 6, 8][(self.bits() % 3) as usize];
                    let x = ((self.bits() % 100_000_000) as f64 + 0.5) / 10f64.powi(p);
                    let step = (self.bits() % 3) as i64 - 1;
                    sign * f64::from_bits((x.to_bits() as i64 + step) as u64)
                }
                6 => sign * (1u64 << 49) as f64 * (0.999_999 + 2e-6 * self.unit()),
                _ => sign * f64::from_bits(self.bits() % (1 << 52)),
            }
        }
    }

    #[test]
    fn fixed_writes_what_format_writes() {
        let mut n = Numbers(7);
        let mut fast = Vec::new();
        let mut specials = vec![
            0.0,
            -0.0,
            0.25,
            0.125,
            0.375,
            2.5,
            -2.5,
            0.0005,
            f64::from_bits(0.0005f64.to_bits() - 1),
            999.9995,
            -999.9995,
            f64::MIN_POSITIVE,
            5e-324,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            (1u64 << 49) as f64,
            (1u64 << 49) as f64 - 0.5,
            f64::MAX,
        ];
        specials.extend((0..400_000).map(|_| n.next()));
        for x in specials {
            for (prec, width) in [
                (3, 10),
                (3, 8),
                (3, 9),
                (3, 11),
                (6, 12),
                (8, 13),
                (8, 14),
                (0, 0),
                (9, 1),
            ] {
                fast.clear();
                fixed(&mut fast, x, prec, width);
                let want = format!("{x:>width$.prec$}");
                assert_eq!(
                    std::str::from_utf8(&fast).unwrap(),
                    want,
                    "{x:e} ({:#x}) at .{prec}, width {width}",
                    x.to_bits()
                );
            }
        }
    }

    fn fix(n: &mut Numbers) -> Fix {
        Fix {
            lat_deg: n.next(),
            lon_deg: n.next(),
            h_m: n.next(),
            range_m: n.next(),
            east_m: n.next(),
            north_m: n.next(),
            footprint_along_m: n.next(),
            footprint_cross_m: n.next(),
            d_east_d_level: n.next(),
            d_north_d_level: n.next(),
        }
    }

    #[test]
    fn json_lines_are_the_bytes_serde_json_writes() {
        let mut n = Numbers(11);
        let mut fast = Vec::new();
        for k in 0..200_000 {
            let (u, v) = (n.next(), n.next());
            let r = match k % 4 {
                0 => Err(LocateError::AboveHorizon),
                1 => Err(LocateError::NoConvergence),
                _ => Ok(fix(&mut n)),
            };
            let unc = (k % 3 == 0).then(|| Uncertainty {
                sigma_along_m: n.next(),
                sigma_cross_m: n.next(),
                covariance_en: [[0.0; 2]; 2],
            });
            let xyz = (k % 2 == 0).then(|| [n.next(), n.next(), n.next()]);
            let line = LocateLine::new(u, v, r)
                .with_uncertainty(unc)
                .with_xyz(xyz, 3);
            let id = (k % 5 == 0).then_some("a \"b\"\\ c");
            let mut want = Vec::new();
            write_json(id, &line, &mut want);
            fast.clear();
            line.write_json(id, &mut fast);
            assert_eq!(
                String::from_utf8_lossy(&fast),
                String::from_utf8_lossy(&want)
            );

            let (lat, lon, h) = (n.next(), n.next(), n.next());
            let r = match k % 4 {
                0 => Err(ProjectError::BehindCamera),
                1 => Err(ProjectError::OutsideImage {
                    u: n.next(),
                    v: n.next(),
                }),
                2 => Err(ProjectError::NoConvergence),
                _ => Ok(Pixel {
                    u: n.next(),
                    v: n.next(),
                }),
            };
            let mut line = ProjectLine::new(lat, lon, h, r);
            if k % 3 == 1 {
                line = line.with_xyz([n.next(), n.next(), n.next()], 9);
            }
            let mut want = Vec::new();
            write_json(id, &line, &mut want);
            fast.clear();
            line.write_json(id, &mut fast);
            assert_eq!(
                String::from_utf8_lossy(&fast),
                String::from_utf8_lossy(&want)
            );
        }
    }

    #[test]
    fn table_lines_are_the_bytes_of_the_format_strings() {
        let mut n = Numbers(13);
        for k in 0..100_000 {
            let (u, v) = (n.next(), n.next());
            let r = if k % 4 == 0 {
                Err(LocateError::AboveHorizon)
            } else {
                Ok(fix(&mut n))
            };
            let unc = (k % 3 == 0).then(|| Uncertainty {
                sigma_along_m: n.next(),
                sigma_cross_m: n.next(),
                covariance_en: [[0.0; 2]; 2],
            });
            let dec = if k % 3 == 0 { 9 } else { 3 };
            let xyz = (k % 2 == 0).then(|| [n.next(), n.next(), n.next()]);
            let l = LocateLine::new(u, v, r)
                .with_uncertainty(unc)
                .with_xyz(xyz, dec);
            // The format strings the table was written with.
            let mut want = format!("{:>10.3} {:>10.3}  {:<14}", l.u, l.v, l.status);
            if let Some(f) = &l.fix {
                want.push_str(&format!(" {:>13.8} {:>14.8} {:>8.3}", f.lat, f.lon, f.h));
                if let Some([x, y, z]) = xyz {
                    want.push_str(&format!(" {x:>14.dec$} {y:>14.dec$} {z:>9.3}"));
                }
                want.push_str(&format!(
                    " {:>11.3} {:>11.3} {:>11.3} {:>9.3} {:>9.3}",
                    f.range, f.east, f.north, f.footprint_along, f.footprint_cross
                ));
                if let (Some(a), Some(c)) = (f.sigma_along, f.sigma_cross) {
                    want.push_str(&format!(" {a:>9.3} {c:>9.3}"));
                }
            }
            want.push('\n');
            let mut got = Vec::new();
            l.write_text(None, &mut got);
            assert_eq!(String::from_utf8(got).unwrap(), want);

            let mut p = ProjectLine::new(
                n.next(),
                n.next(),
                n.next(),
                Ok(Pixel {
                    u: n.next(),
                    v: n.next(),
                }),
            );
            let mut want = String::new();
            if k % 2 == 1 {
                let [x, y, z] = [n.next(), n.next(), n.next()];
                p = p.with_xyz([x, y, z], dec);
                want = format!("{x:>14.dec$} {y:>14.dec$} {z:>9.3} ");
            }
            want += &format!(
                "{:>13.8} {:>14.8} {:>9.3}  {:<14} {:>12.6} {:>12.6}\n",
                p.lat,
                p.lon,
                p.h,
                p.status,
                p.u.unwrap(),
                p.v.unwrap()
            );
            let mut got = Vec::new();
            p.write_text(None, &mut got);
            assert_eq!(String::from_utf8(got).unwrap(), want);
        }
    }
}
