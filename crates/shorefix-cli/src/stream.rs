//! Points in, results out, in constant memory: `locate` and `project` read
//! their points from the command line or from `--input` (a file or standard
//! input, `-`), and write one result line per point, in input order, to
//! stdout or to `-o FILE` (docs/cli.md, "Points from a file or a pipe").
//!
//! The input is read a chunk at a time (about 256 KiB of whole lines); the
//! chunk is cut into pieces at line ends, the pieces are parsed, computed and
//! formatted in parallel (rayon), and their output is written in order before
//! the next chunk is read. Points given as arguments go through the same
//! pieces and the same formatting, so both paths write the same bytes.
//!
//! With `--crs` each piece takes one PROJ object from the job's
//! [`crate::crs::Pool`] for all its points (a PROJ object is not
//! thread-safe) and gives it back after.
//!
//! Input lines: columns separated by commas (with optional blanks around
//! them) or, in a line without a comma, by blanks; or one JSON object a line
//! (`--json-input`). A line whose first non-blank character is `#`, and a
//! blank line, are skipped (they still count in line numbers). CR before the
//! line end and a UTF-8 byte-order mark on line 1 are ignored. A line longer
//! than [`LINE_CAP`] is an error without being read further (its remaining
//! bytes are skipped up to the next line end).

use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

use crate::output::{self, BadLine};
use crate::CliError;
use shorefix_geo::Crs;

/// The longest input line read, bytes (64 KiB): a point's line is a few
/// dozen bytes; a longer one is refused before it is read whole, so that a
/// file without line ends (100 MB of digits, `/dev/zero`) costs no more
/// memory than a chunk.
pub const LINE_CAP: usize = 64 * 1024;

/// Input read per chunk, bytes (the chunk then grows to the next line end).
const CHUNK_BYTES: usize = 256 * 1024;

/// Pieces of a chunk per rayon thread: enough for the threads to even out.
const PIECES_PER_THREAD: usize = 4;

/// The most points of the command line in one piece.
const ARG_PIECE: usize = 4096;

/// The most characters of a bad value quoted in an error.
const QUOTE_CHARS: usize = 40;

/// One point's numbers in column order (`u v`, `lat lon h` or `x y z`); `n` of them
/// given (an optional last column may be missing).
#[derive(Debug, Clone, Copy)]
pub struct Values {
    /// The numbers, unused ones 0.
    pub v: [f64; 3],
    /// How many were given.
    pub n: usize,
}

/// A point as read: its numbers and, with `--id`, its id.
#[derive(Debug, Clone)]
pub struct Point {
    /// The numbers.
    pub values: Values,
    /// The id, passed through as given.
    pub id: Option<String>,
}

/// What a command does with a point: its columns, its checks, its result.
pub trait Job: Sync {
    /// The columns' names in order (`["u", "v"]`), also the JSON keys.
    fn columns(&self) -> &'static [&'static str];
    /// How many of the last columns may be left out.
    fn optional(&self) -> usize;
    /// Checks a point's values beyond being finite numbers: the index of the
    /// offending column and what is wrong.
    fn check(&self, values: &Values) -> Result<(), (usize, String)>;
    /// The CRS of `--crs`, if any: each piece of points takes a PROJ object
    /// from it, which [`Job::write`] gets.
    fn crs(&self) -> Option<&crate::crs::Pool>;
    /// Computes the point's result and appends its line to `out`; an error
    /// (a point PROJ cannot convert) appends nothing and is the point's,
    /// as a bad input line is.
    fn write(
        &self,
        crs: Option<&Crs>,
        values: &Values,
        id: Option<&str>,
        json: bool,
        out: &mut Vec<u8>,
    ) -> Result<(), String>;
    /// The table's header line (with the id column first when `id`).
    fn header(&self, id: bool) -> String;
    /// The widths of the table's value columns before the status, filled
    /// with `-` on a `bad_input` line.
    fn dashes(&self) -> &'static [usize];
}

/// How the points are given and the results wanted.
#[derive(Debug, Clone, Copy, Default)]
pub struct Options {
    /// JSON lines out (`--json`) instead of the table.
    pub json: bool,
    /// JSON lines in (`--json-input`) instead of columns.
    pub json_input: bool,
    /// Each input line carries an id (`--id`).
    pub id: bool,
    /// A bad line gives a `bad_input` result instead of stopping.
    pub keep_going: bool,
}

/// The options `locate` and `project` share for points from a file or a
/// pipe and for their output.
#[derive(clap::Args, Debug)]
pub struct StreamArgs {
    /// Read the points from FILE (`-`: standard input) instead of the command
    /// line: one point a line, columns separated by blanks or commas; `#`
    /// comment lines and blank lines are skipped.
    #[arg(long, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// The input lines are JSON objects (the result keys: {"u":…,"v":…},
    /// {"lat":…,"lon":…,"h":…} or, with --crs, {"x":…,"y":…,"z":…}) instead
    /// of columns.
    #[arg(long)]
    pub json_input: bool,
    /// Each input line carries an id (the first column, or the "id" key),
    /// written first in its result line.
    #[arg(long)]
    pub id: bool,
    /// A bad input line gives a result line with status bad_input instead of
    /// ending the run.
    #[arg(long)]
    pub keep_going: bool,
    /// Write the results to FILE (replaced atomically: a failed run leaves no
    /// file) instead of stdout; `-`: stdout.
    #[arg(short = 'o', long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

/// Runs `job` on the points of the command line, or on those of `--input`
/// when it is given; `camera` is the camera file (an input `-o` may not
/// replace).
pub fn run_job<J: Job>(
    job: &J,
    camera: &Path,
    arguments: &[Values],
    json: bool,
    args: &StreamArgs,
) -> Result<(), CliError> {
    let opts = Options {
        json,
        json_input: args.json_input,
        id: args.id,
        keep_going: args.keep_going,
    };
    let mut inputs = vec![("camera file", camera)];
    let Some(input) = &args.input else {
        for (given, flag) in [
            (args.json_input, "--json-input"),
            (args.id, "--id"),
            (args.keep_going, "--keep-going"),
        ] {
            if given {
                return Err(CliError(format!(
                    "{flag}: applies to the points of --input, not to points given as arguments"
                )));
            }
        }
        let sink = Sink::open(args.output.as_deref(), &inputs)?;
        return run_points(job, arguments, opts, sink);
    };
    if input == Path::new("-") {
        let sink = Sink::open(args.output.as_deref(), &inputs)?;
        return run_input(job, io::stdin().lock(), "stdin", opts, sink);
    }
    let file = std::fs::File::open(input)
        .map_err(|e| CliError(format!("--input {}: {e}", input.display())))?;
    inputs.push(("--input", input));
    let sink = Sink::open(args.output.as_deref(), &inputs)?;
    run_input(job, file, &input.display().to_string(), opts, sink)
}

// ---------------------------------------------------------------------------
// Where results go
// ---------------------------------------------------------------------------

/// Where results go: stdout, or a file written atomically through
/// `shorefix_io::Output` (a failed run leaves no file).
pub enum Sink {
    /// Standard output; a closed pipe ends the run quietly.
    Stdout,
    /// `-o FILE`, committed at the end.
    File {
        /// The output being written.
        out: shorefix_io::Output,
        /// The path as given, for errors.
        shown: PathBuf,
    },
}

impl Sink {
    /// stdout for no `-o` or `-o -`, else the file (checked first against
    /// the `inputs`, see [`crate::cmd::check_output`]).
    pub fn open(path: Option<&Path>, inputs: &[(&str, &Path)]) -> Result<Self, CliError> {
        match path {
            None => Ok(Sink::Stdout),
            Some(p) if p == Path::new("-") => Ok(Sink::Stdout),
            Some(p) => {
                crate::cmd::check_output(p, inputs)?;
                let out = shorefix_io::Output::create(p).map_err(|e| CliError(e.0))?;
                Ok(Sink::File {
                    out,
                    shown: p.to_path_buf(),
                })
            }
        }
    }

    /// Writes `bytes`; `Ok(false)` when stdout is a closed pipe (stop
    /// quietly, as every command does).
    fn write(&mut self, bytes: &[u8]) -> Result<bool, CliError> {
        if bytes.is_empty() {
            return Ok(true);
        }
        match self {
            Sink::Stdout => {
                let mut o = io::stdout().lock();
                match o.write_all(bytes).and_then(|()| o.flush()) {
                    Ok(()) => Ok(true),
                    Err(e) if e.kind() == io::ErrorKind::BrokenPipe => Ok(false),
                    Err(e) => Err(CliError(format!("stdout: {e}"))),
                }
            }
            Sink::File { out, shown } => out
                .file_mut()
                .write_all(bytes)
                .map(|()| true)
                .map_err(|e| CliError(format!("{}: writing: {e}", shown.display()))),
        }
    }

    /// Puts a file in place (nothing to do for stdout).
    fn finish(self) -> Result<(), CliError> {
        match self {
            Sink::Stdout => Ok(()),
            Sink::File { out, .. } => out.commit().map_err(|e| CliError(e.0)),
        }
    }
}

// ---------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------

/// What a piece of input gave: its output, and the first error that stops
/// the run (without `--keep-going`).
#[derive(Default)]
struct Piece {
    out: Vec<u8>,
    /// (line, message) of the first bad line, without `--keep-going`.
    fatal: Option<(u64, String)>,
    /// `bad_input` lines written (with `--keep-going`), and the first one's
    /// line number.
    bad: u64,
    first_bad: Option<u64>,
}

/// Writes the results of points given as arguments (already checked).
pub fn run_points<J: Job>(
    job: &J,
    points: &[Values],
    opts: Options,
    mut sink: Sink,
) -> Result<(), CliError> {
    if !opts.json && !sink.write(job.header(false).as_bytes())? {
        return Ok(());
    }
    let per = points
        .len()
        .div_ceil(rayon::current_num_threads() * PIECES_PER_THREAD)
        .clamp(1, ARG_PIECE);
    // A bounded number of pieces at a time, so that memory stays flat.
    let group_len = per * rayon::current_num_threads() * PIECES_PER_THREAD;
    for (g, group) in points.chunks(group_len).enumerate() {
        let outs: Vec<(Vec<u8>, Option<String>)> = group
            .par_chunks(per)
            .enumerate()
            .map(|(k, piece)| {
                let mut out = Vec::with_capacity(piece.len() * 64);
                let first = g * group_len + k * per + 1;
                let crs = match job.crs().map(crate::crs::Pool::take).transpose() {
                    Ok(crs) => crs,
                    Err(e) => return (out, Some(format!("point {first}: {e}"))),
                };
                let mut fatal = None;
                for (i, p) in piece.iter().enumerate() {
                    if let Err(e) = job.write(crs.as_ref(), p, None, opts.json, &mut out) {
                        fatal = Some(format!("point {}: {e}", first + i));
                        break;
                    }
                }
                if let (Some(pool), Some(crs)) = (job.crs(), crs) {
                    pool.give_back(crs);
                }
                (out, fatal)
            })
            .collect();
        for (out, fatal) in outs {
            if !sink.write(&out)? {
                return Ok(());
            }
            if let Some(e) = fatal {
                return Err(CliError(e));
            }
        }
    }
    sink.finish()
}

/// Reads points from `input` (named `name` in errors: the path, or
/// `stdin`), writes their results in order, and stops at the first bad line
/// unless `opts.keep_going`.
pub fn run_input<J: Job>(
    job: &J,
    input: impl Read,
    name: &str,
    opts: Options,
    mut sink: Sink,
) -> Result<(), CliError> {
    if !opts.json && !sink.write(job.header(opts.id).as_bytes())? {
        return Ok(());
    }
    let mut reader = Chunks::new(input);
    let (mut bad, mut first_bad) = (0u64, None);
    // One output buffer a piece, kept from chunk to chunk (no page faults
    // for fresh memory on every chunk).
    let mut pieces: Vec<Piece> = Vec::new();
    while let Some(chunk) = reader
        .next_chunk()
        .map_err(|e| CliError(format!("{name}: {e}")))?
    {
        let ranges = split_pieces(chunk.bytes, chunk.first_line);
        if pieces.len() < ranges.len() {
            pieces.resize_with(ranges.len(), Piece::default);
        }
        pieces[..ranges.len()]
            .par_iter_mut()
            .zip(&ranges)
            .for_each(|(piece, &((a, b), line))| {
                process(job, &chunk.bytes[a..b], line, chunk.overlong, opts, piece)
            });
        for piece in &mut pieces[..ranges.len()] {
            if !sink.write(&piece.out)? {
                return Ok(());
            }
            if let Some((line, msg)) = piece.fatal.take() {
                return Err(CliError(format!("{name}: line {line}: {msg}")));
            }
            bad += piece.bad;
            first_bad = first_bad.or(piece.first_bad);
        }
    }
    sink.finish()?;
    if let Some(first) = first_bad {
        output::warn(&format!(
            "{name}: {bad} bad input line{} (the first: line {first}), written as bad_input",
            if bad == 1 { "" } else { "s" }
        ));
    }
    Ok(())
}

/// Cuts a chunk into about [`PIECES_PER_THREAD`] pieces a thread at line
/// ends: (byte range, number of its first line).
fn split_pieces(bytes: &[u8], first_line: u64) -> Vec<((usize, usize), u64)> {
    let want = rayon::current_num_threads() * PIECES_PER_THREAD;
    let step = bytes.len().div_ceil(want).max(1);
    let mut pieces = Vec::with_capacity(want + 1);
    let (mut start, mut line) = (0, first_line);
    while start < bytes.len() {
        let end = match bytes[(start + step).min(bytes.len())..]
            .iter()
            .position(|&b| b == b'\n')
        {
            Some(i) => (start + step).min(bytes.len()) + i + 1,
            None => bytes.len(),
        };
        pieces.push(((start, end), line));
        line += count_lines(&bytes[start..end]);
        start = end;
    }
    pieces
}

fn count_lines(bytes: &[u8]) -> u64 {
    bytes.iter().filter(|&&b| b == b'\n').count() as u64
}

/// Parses, computes and formats the lines of one piece into `piece`
/// (emptied first), `line` the number of its first line.
fn process<J: Job>(
    job: &J,
    bytes: &[u8],
    line: u64,
    overlong: &[u64],
    opts: Options,
    piece: &mut Piece,
) {
    piece.out.clear();
    piece.fatal = None;
    piece.bad = 0;
    piece.first_bad = None;
    let crs = match job.crs().map(crate::crs::Pool::take).transpose() {
        Ok(crs) => crs,
        Err(e) => {
            piece.fatal = Some((line, e));
            return;
        }
    };
    process_lines(job, crs.as_ref(), bytes, line, overlong, opts, piece);
    if let (Some(pool), Some(crs)) = (job.crs(), crs) {
        pool.give_back(crs);
    }
}

/// [`process`] with the piece's PROJ object, if any.
fn process_lines<J: Job>(
    job: &J,
    crs: Option<&Crs>,
    bytes: &[u8],
    mut line: u64,
    overlong: &[u64],
    opts: Options,
    piece: &mut Piece,
) {
    let body = bytes.strip_suffix(b"\n").unwrap_or(bytes);
    for raw in body.split(|&b| b == b'\n') {
        let parsed = if overlong.binary_search(&line).is_ok() || raw.len() > LINE_CAP {
            Some(Err((
                format!("longer than {} (the line cap)", cap_text()),
                None,
            )))
        } else {
            read_line(job, raw, line, opts)
        };
        let written = match parsed {
            Some(Ok(p)) => Some(
                job.write(crs, &p.values, p.id.as_deref(), opts.json, &mut piece.out)
                    .map_err(|e| (e, p.id)),
            ),
            None => None,
            Some(Err((msg, id))) => Some(Err((msg, id.map(str::to_owned)))),
        };
        match written {
            None | Some(Ok(())) => {}
            Some(Err((msg, id))) if opts.keep_going => {
                let id = id.as_deref();
                let bad = BadLine {
                    line,
                    status: "bad_input",
                    error: &msg,
                };
                if opts.json {
                    output::write_json(id, &bad, &mut piece.out);
                } else {
                    let id = if opts.id { id.or(Some("-")) } else { None };
                    bad.write_text(id, job.dashes(), &mut piece.out);
                }
                piece.bad += 1;
                piece.first_bad = piece.first_bad.or(Some(line));
            }
            Some(Err((msg, _))) => {
                piece.fatal = Some((line, msg));
                return;
            }
        }
        line += 1;
    }
}

/// [`LINE_CAP`] as people write it.
fn cap_text() -> String {
    format!("{} KiB", LINE_CAP / 1024)
}

/// A bad line: what is wrong, and its id when it could be read.
type Bad<'a> = (String, Option<&'a str>);

/// One input line: `None` for a blank or comment line.
fn read_line<'a, J: Job>(
    job: &J,
    raw: &'a [u8],
    line: u64,
    opts: Options,
) -> Option<Result<Point, Bad<'a>>> {
    let raw = raw.strip_suffix(b"\r").unwrap_or(raw);
    let raw = if line == 1 {
        raw.strip_prefix("\u{feff}".as_bytes()).unwrap_or(raw)
    } else {
        raw
    };
    let text = match std::str::from_utf8(raw) {
        Ok(t) => t.trim(),
        Err(e) => {
            return Some(Err((
                format!("not UTF-8 text (byte {})", e.valid_up_to() + 1),
                None,
            )))
        }
    };
    if text.is_empty() || text.starts_with('#') {
        return None;
    }
    Some(if opts.json_input {
        json_line(job, text, opts.id).map_err(|m| (m, None))
    } else {
        column_line(job, text, opts.id)
    })
}

/// `"text"` for an error, cut to [`QUOTE_CHARS`] characters.
fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_CHARS) {
        Some((i, _)) => format!("{:?}…", &text[..i]),
        None => format!("{text:?}"),
    }
}

/// A line of columns.
fn column_line<'a, J: Job>(job: &J, text: &'a str, with_id: bool) -> Result<Point, Bad<'a>> {
    let names = job.columns();
    let most = names.len() + usize::from(with_id);
    let least = most - job.optional();
    // Up to one more field than allowed is kept, to say how many there are.
    let mut fields: [&str; 8] = [""; 8];
    let mut count = 0;
    let mut push = |f: &'a str| {
        if count < fields.len() {
            fields[count] = f;
        }
        count += 1;
    };
    if text.contains(',') {
        text.split(',').map(str::trim).for_each(&mut push);
    } else {
        text.split_ascii_whitespace().for_each(&mut push);
    }
    let id = if with_id && count > 0 && !fields[0].is_empty() {
        Some(fields[0])
    } else {
        None
    };
    if count < least || count > most {
        let mut expected: Vec<String> = names.iter().map(|s| (*s).to_owned()).collect();
        if job.optional() > 0 {
            for name in &mut expected[names.len() - job.optional()..] {
                *name = format!("[{name}]");
            }
        }
        if with_id {
            expected.insert(0, "id".to_owned());
        }
        let how_many = if least == most {
            least.to_string()
        } else {
            format!("{least} or {most}")
        };
        return Err((
            format!(
                "{count} column{}, expected {how_many} ({})",
                if count == 1 { "" } else { "s" },
                expected.join(" ")
            ),
            id,
        ));
    }
    let first = usize::from(with_id);
    if with_id && id.is_none() {
        return Err(("column 1 (id): empty".to_owned(), None));
    }
    let mut values = Values {
        v: [0.0; 3],
        n: count - first,
    };
    for (k, field) in fields[first..count].iter().enumerate() {
        let col = first + k + 1;
        let name = names[k];
        if field.is_empty() {
            return Err((format!("column {col} ({name}): empty"), id));
        }
        // The same parse as the command line's arguments (f64's FromStr).
        let x: f64 = field.parse().map_err(|_| {
            (
                format!("column {col} ({name}): not a number: {}", quote(field)),
                id,
            )
        })?;
        if !x.is_finite() {
            return Err((
                format!(
                    "column {col} ({name}): not a finite number: {}",
                    quote(field)
                ),
                id,
            ));
        }
        values.v[k] = x;
    }
    job.check(&values).map_err(|(k, msg)| {
        (
            format!("column {} ({}): {msg}", first + k + 1, names[k]),
            id,
        )
    })?;
    Ok(Point {
        values,
        id: id.map(str::to_owned),
    })
}

/// Every key a JSON input line may have; which ones a command takes is
/// checked after parsing.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonPoint {
    u: Option<f64>,
    v: Option<f64>,
    lat: Option<f64>,
    lon: Option<f64>,
    h: Option<f64>,
    x: Option<f64>,
    y: Option<f64>,
    z: Option<f64>,
    id: Option<serde_json::Value>,
}

impl JsonPoint {
    fn get(&self, key: &str) -> Option<f64> {
        match key {
            "u" => self.u,
            "v" => self.v,
            "lat" => self.lat,
            "lon" => self.lon,
            "h" => self.h,
            "x" => self.x,
            "y" => self.y,
            "z" => self.z,
            _ => None,
        }
    }
}

/// A JSON line: an object with the command's keys (`null` for an optional
/// one is as if it were left out) and, with `--id`, `"id"`.
fn json_line<J: Job>(job: &J, text: &str, with_id: bool) -> Result<Point, String> {
    let names = job.columns();
    let expected = || {
        let mut keys: Vec<String> = names.iter().map(|k| format!("`{k}`")).collect();
        if with_id {
            keys.push("`id`".to_owned());
        }
        keys.join(", ")
    };
    let p: JsonPoint = serde_json::from_str(text).map_err(|e| {
        let msg = e.to_string();
        // serde_json says "at line 1 column C": the line is ours to name.
        let msg = msg.rsplit_once(" at line ").map_or(msg.as_str(), |m| m.0);
        // The keys of this command, not every key the parser knows.
        if let Some(key) = msg
            .strip_prefix("unknown field `")
            .and_then(|m| m.split_once('`'))
        {
            return format!("unknown key `{}`, expected {}", key.0, expected());
        }
        format!("{msg} (at character {})", e.column())
    })?;
    for key in ["u", "v", "lat", "lon", "h", "x", "y", "z"] {
        if !names.contains(&key) && p.get(key).is_some() {
            return Err(format!("unknown key `{key}`, expected {}", expected()));
        }
    }
    let required = names.len() - job.optional();
    let mut values = Values { v: [0.0; 3], n: 0 };
    for (k, key) in names.iter().enumerate() {
        match p.get(key) {
            Some(x) if values.n == k => {
                values.v[k] = x;
                values.n += 1;
            }
            Some(_) => unreachable!("optional keys are the last ones"),
            None if k < required => return Err(format!("`{key}` missing or null")),
            None => {}
        }
    }
    job.check(&values)
        .map_err(|(k, msg)| format!("`{}`: {msg}", names[k]))?;
    let id = match (p.id, with_id) {
        (None, false) => None,
        (None, true) => return Err("`id` missing (--id is given)".to_owned()),
        (Some(_), false) => return Err("has an `id`: give --id to pass ids through".to_owned()),
        (Some(serde_json::Value::String(s)), true) => Some(s),
        (Some(serde_json::Value::Number(n)), true) if n.is_i64() || n.is_u64() => {
            Some(n.to_string())
        }
        (Some(_), true) => return Err("`id`: must be a string or an integer".to_owned()),
    };
    Ok(Point { values, id })
}

// ---------------------------------------------------------------------------
// Reading chunks of whole lines
// ---------------------------------------------------------------------------

/// Whole lines of input and the number of the first one.
struct Chunk<'a> {
    bytes: &'a [u8],
    first_line: u64,
    /// Lines longer than [`LINE_CAP`] cut off while reading (sorted): each is
    /// an empty line in `bytes`.
    overlong: &'a [u64],
}

/// Reads input a chunk of whole lines at a time, never holding more than a
/// chunk and one line of [`LINE_CAP`].
struct Chunks<R> {
    src: R,
    /// The chunk, then the unfinished last line of its last read (moved to
    /// the front for the next chunk).
    buf: Vec<u8>,
    /// Where the unfinished line starts in `buf`.
    carry: usize,
    overlong: Vec<u64>,
    /// The number of the next chunk's first line.
    next_line: u64,
    /// Inside an overlong line: bytes are dropped up to the next line end.
    skipping: bool,
    eof: bool,
    scratch: Vec<u8>,
}

impl<R: Read> Chunks<R> {
    fn new(src: R) -> Self {
        Self {
            src,
            buf: Vec::with_capacity(CHUNK_BYTES + 2 * LINE_CAP),
            carry: 0,
            overlong: Vec::new(),
            next_line: 1,
            skipping: false,
            eof: false,
            scratch: vec![0u8; LINE_CAP],
        }
    }

    fn next_chunk(&mut self) -> io::Result<Option<Chunk<'_>>> {
        if self.eof {
            return Ok(None);
        }
        let first_line = self.next_line;
        self.buf.drain(..self.carry);
        self.overlong.clear();
        let bytes = &mut self.buf;
        // Lines ended in `bytes` so far, and where the unfinished one starts.
        let mut lines = 0u64;
        let mut tail = 0;
        loop {
            if bytes.len() >= CHUNK_BYTES && tail > 0 {
                break;
            }
            let n = match self.src.read(&mut self.scratch) {
                Ok(0) => {
                    self.eof = true;
                    break;
                }
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            let mut new = &self.scratch[..n];
            if self.skipping {
                match new.iter().position(|&b| b == b'\n') {
                    Some(i) => {
                        new = &new[i + 1..];
                        self.skipping = false;
                    }
                    None => continue,
                }
            }
            let from = bytes.len();
            bytes.extend_from_slice(new);
            if let Some(i) = bytes[from..].iter().rposition(|&b| b == b'\n') {
                lines += count_lines(&bytes[from..]);
                tail = from + i + 1;
            }
            if bytes.len() - tail > LINE_CAP {
                // The unfinished line is already too long: kept as an empty
                // line, the rest of it dropped as it comes.
                self.overlong.push(first_line + lines);
                bytes.truncate(tail);
                bytes.push(b'\n');
                lines += 1;
                tail = bytes.len();
                self.skipping = true;
                // Reported now, not after the rest of the line is read
                // (which may never end: `/dev/zero`).
                break;
            }
        }
        let end = if self.eof {
            if bytes.len() > tail {
                lines += 1;
            }
            bytes.len()
        } else {
            tail
        };
        self.carry = end;
        self.next_line = first_line + lines;
        if end == 0 && self.eof {
            return Ok(None);
        }
        Ok(Some(Chunk {
            bytes: &self.buf[..end],
            first_line,
            overlong: &self.overlong,
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads `input` through [`Chunks`] with reads of at most `step` bytes,
    /// returning every line with its number (overlong lines as `None`).
    fn lines_of(input: &[u8], step: usize) -> Vec<(u64, Option<Vec<u8>>)> {
        struct Slow<'a>(&'a [u8], usize);
        impl Read for Slow<'_> {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = self.0.len().min(buf.len()).min(self.1);
                buf[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut c = Chunks::new(Slow(input, step));
        let mut out = Vec::new();
        while let Some(chunk) = c.next_chunk().expect("reads") {
            let body = chunk.bytes.strip_suffix(b"\n").unwrap_or(chunk.bytes);
            for (k, l) in body.split(|&b| b == b'\n').enumerate() {
                let n = chunk.first_line + k as u64;
                let over = chunk.overlong.contains(&n) || l.len() > LINE_CAP;
                out.push((n, if over { None } else { Some(l.to_vec()) }));
            }
        }
        out
    }

    #[test]
    fn chunks_keep_every_line_and_its_number_whatever_the_read_sizes() {
        // Lines of varied lengths, over several chunks; the last without a
        // line end.
        let mut input = Vec::new();
        let mut want = Vec::new();
        for i in 0..60_000u64 {
            let l = format!("{i} {}", "x".repeat((i % 37) as usize));
            input.extend_from_slice(l.as_bytes());
            if i + 1 < 60_000 {
                input.push(b'\n');
            }
            want.push((i + 1, Some(l.into_bytes())));
        }
        for step in [1 << 20, 4096, 7] {
            if step == 7 {
                // Byte-sized reads of the whole file are slow: a prefix.
                let cut = input.len() / 50;
                let cut = cut + input[cut..].iter().position(|&b| b == b'\n').unwrap();
                let got = lines_of(&input[..cut], step);
                assert_eq!(got, want[..got.len()], "step {step}");
                assert_eq!(got.len() as u64, count_lines(&input[..cut]) + 1);
            } else {
                assert_eq!(lines_of(&input, step), want, "step {step}");
            }
        }
    }

    #[test]
    fn an_overlong_line_is_cut_off_and_the_next_lines_keep_their_numbers() {
        let long = vec![b'7'; 3 * LINE_CAP + 5];
        for end in [&b"\n1 2\n3 4"[..], &b""[..]] {
            let mut input = b"0 0\n".to_vec();
            input.extend_from_slice(&long);
            input.extend_from_slice(end);
            for step in [1 << 20, 1000] {
                let got = lines_of(&input, step);
                assert_eq!(got[0], (1, Some(b"0 0".to_vec())));
                assert_eq!(got[1], (2, None), "step {step}");
                if end.is_empty() {
                    assert_eq!(got.len(), 2);
                } else {
                    assert_eq!(
                        got[2..],
                        [(3, Some(b"1 2".to_vec())), (4, Some(b"3 4".to_vec()))]
                    );
                }
            }
        }
    }

    #[test]
    fn pieces_cover_the_chunk_at_line_ends_with_their_first_line_numbers() {
        let text: String = (0..1000).map(|i| format!("{i}\n")).collect();
        let pieces = split_pieces(text.as_bytes(), 11);
        assert!(pieces.len() > 1);
        let mut at = 0;
        for ((a, b), line) in pieces {
            assert_eq!(a, at);
            let first: u64 = text[a..].split('\n').next().unwrap().parse().unwrap();
            assert_eq!(line, first + 11);
            assert!(text.as_bytes()[b - 1] == b'\n');
            at = b;
        }
        assert_eq!(at, text.len());
    }
}
