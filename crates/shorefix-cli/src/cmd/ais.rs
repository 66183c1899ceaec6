//! `shorefix ais CAMERA.toml --ais FILE --detections FILE -o MATCHES.csv`:
//! camera detections named by AIS ships (docs/ais.md).
//!
//! Reads the AIS file (NMEA with receive times, or CSV; told apart by the
//! first non-empty line: a `!` sentence after the time is NMEA) and the
//! detections CSV, associates them per frame ([`shorefix_ais::associate()`])
//! and writes one line per detection, in input order, atomically
//! (`shorefix_io::write_file`). Skipped input lines are counted by kind on
//! stderr, with a summary line of what was matched.

use std::fmt::Write as _;
use std::path::PathBuf;

use serde::Serialize;
use shorefix_ais::{
    associate, gate_for, read_ais_csv, read_detections, read_nmea, Association, Predictor, Tracks,
    GATE_PROBABILITY,
};

use crate::CliError;

/// The largest AIS or detections file read: 1 GiB (a day of a busy
/// receiver's NMEA is a few hundred MiB).
const INPUT_CAP: u64 = 1024 * 1024 * 1024;
/// The pixel σ of the detections when neither `--px-sigma` nor the camera
/// file's `[uncertainty] sigma_px` gives one.
const DEFAULT_PX_SIGMA: f64 = 2.0;
/// The header of MATCHES.csv.
pub const HEADER: &str = "time,u,v,mmsi,lat,lon,ais_lat,ais_lon,d_along,d_cross,mahalanobis";

/// Arguments of `ais`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Camera file (TOML); its `[uncertainty]` table, if any, enters the
    /// covariance.
    pub camera: PathBuf,
    /// AIS file: NMEA 0183 sentences each preceded by its receive time in
    /// UTC seconds and a comma, or CSV `time,mmsi,lat,lon[,sog,cog,heading]`
    /// with its header.
    #[arg(long, value_name = "FILE")]
    pub ais: PathBuf,
    /// Detections CSV `time,u,v[,width,height,score]` with its header:
    /// (u, v) where the hull meets the water; equal times make a frame.
    #[arg(long, value_name = "FILE")]
    pub detections: PathBuf,
    /// Where to write the matches (CSV, or JSON lines with --json): a file
    /// is replaced atomically, a device or FIFO written into (docs/files.md).
    #[arg(short = 'o', long = "output", value_name = "MATCHES.csv")]
    pub output: PathBuf,
    /// Write JSON lines (the CSV's columns as keys, null for empty) instead
    /// of CSV.
    #[arg(long)]
    pub json: bool,
    /// 1σ of an AIS position, metres, each axis.
    #[arg(
        long,
        value_name = "M",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub ais_sigma: f64,
    /// 1σ of a detection's u and v, pixels (default: the camera file's
    /// `[uncertainty]` `sigma_px` when > 0, else 2).
    #[arg(long, value_name = "PX", allow_negative_numbers = true)]
    pub px_sigma: Option<f64>,
    /// The χ² gate on the squared Mahalanobis distance (default:
    /// −2 ln(1 − 0.997) = 11.618, the 99.7 % point of 2 degrees of freedom).
    #[arg(long, value_name = "G", allow_negative_numbers = true)]
    pub gate: Option<f64>,
}

/// One line of the output.
#[derive(Serialize)]
struct Line {
    time: f64,
    u: f64,
    v: f64,
    mmsi: Option<u32>,
    lat: Option<f64>,
    lon: Option<f64>,
    ais_lat: Option<f64>,
    ais_lon: Option<f64>,
    d_along: Option<f64>,
    d_cross: Option<f64>,
    mahalanobis: Option<f64>,
}

/// Runs `ais`.
pub fn run(args: Args) -> Result<(), CliError> {
    let (camera, text, parsed) = super::load_camera_parsed(&args.camera)?;
    let mut inputs = vec![
        ("camera file", args.camera.as_path()),
        ("AIS file", args.ais.as_path()),
        ("detections file", args.detections.as_path()),
    ];
    inputs.extend(super::grid_input(&parsed).map(|g| ("geoid grid", g)));
    super::check_output(&args.output, &inputs)?;
    let sigmas = shorefix_config::uncertainty(&text)
        .map_err(|e| CliError(format!("{}: {e}", args.camera.display())))?
        .unwrap_or_default();
    let px_sigma = args.px_sigma.unwrap_or(if sigmas.px > 0.0 {
        sigmas.px
    } else {
        DEFAULT_PX_SIGMA
    });
    let gate = args.gate.unwrap_or_else(|| gate_for(GATE_PROBABILITY));
    if !(gate.is_finite() && gate > 0.0) {
        return Err(CliError(format!(
            "--gate must be finite and > 0, got {gate}"
        )));
    }
    let predictor = Predictor::new(&camera, &sigmas, args.ais_sigma, px_sigma).map_err(CliError)?;
    let ais_text = shorefix_io::read_text_capped(&args.ais, INPUT_CAP, "AIS file")
        .map_err(|e| CliError(e.0))?;
    let data = if is_nmea(&ais_text) {
        read_nmea(&ais_text)
    } else {
        read_ais_csv(&ais_text).map_err(|e| CliError(format!("{}: {e}", args.ais.display())))?
    };
    let det_text = shorefix_io::read_text_capped(&args.detections, INPUT_CAP, "detections file")
        .map_err(|e| CliError(e.0))?;
    let lens = camera.lens();
    let dets = read_detections(&det_text, lens.width, lens.height)
        .map_err(|e| CliError(format!("{}: {e}", args.detections.display())))?;
    for (bad, path) in [(&data.bad, &args.ais), (&dets.bad, &args.detections)] {
        if let Some(s) = bad.summary(&path.display().to_string()) {
            crate::output::warn(&s);
        }
    }
    let tracks = Tracks::new(*camera.ellipsoid(), &data);
    let out = associate(&predictor, &tracks, &dets.detections, gate);
    let mut body = String::with_capacity(out.len() * 96 + HEADER.len() + 1);
    if !args.json {
        body.push_str(HEADER);
        body.push('\n');
    }
    let mut matched = 0;
    let mut ships = std::collections::BTreeSet::new();
    for a in &out {
        if let Some(s) = a.ship {
            matched += 1;
            ships.insert(s.mmsi);
        }
        let line = line_of(a);
        if args.json {
            body.push_str(&serde_json::to_string(&line)?);
            body.push('\n');
        } else {
            write_csv(&line, &mut body);
        }
    }
    shorefix_io::write_file(&args.output, body.as_bytes())
        .map_err(|e| CliError(format!("-o {}", e.0)))?;
    crate::output::warn(&format!(
        "{} detections, {matched} matched to {} of {} ships; written to {}",
        out.len(),
        ships.len(),
        tracks.len(),
        args.output.display()
    ));
    Ok(())
}

/// The first non-empty line holds a `!` sentence after its time.
fn is_nmea(text: &str) -> bool {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty())
        .and_then(|l| l.split_once(','))
        .is_some_and(|(_, rest)| rest.starts_with('!'))
}

fn line_of(a: &Association) -> Line {
    let d = a.detection;
    let s = a.ship;
    Line {
        time: d.time_s,
        u: d.u,
        v: d.v,
        mmsi: s.map(|s| s.mmsi),
        lat: a.fix.map(|f| f.0),
        lon: a.fix.map(|f| f.1),
        ais_lat: s.map(|s| s.ais_lat_deg),
        ais_lon: s.map(|s| s.ais_lon_deg),
        d_along: s.and_then(|s| s.d_along_m),
        d_cross: s.and_then(|s| s.d_cross_m),
        mahalanobis: s.map(|s| s.mahalanobis),
    }
}

/// One CSV line: times and pixels as read (shortest round trip), degrees to
/// 1e-9 (0.1 mm), metres to 1 mm, the distance to 1e-4; empty for none.
fn write_csv(l: &Line, out: &mut String) {
    let opt = |out: &mut String, x: Option<f64>, prec: usize| {
        out.push(',');
        if let Some(x) = x {
            let _ = write!(out, "{x:.prec$}");
        }
    };
    let _ = write!(out, "{},{},{},", l.time, l.u, l.v);
    if let Some(m) = l.mmsi {
        let _ = write!(out, "{m}");
    }
    opt(out, l.lat, 9);
    opt(out, l.lon, 9);
    opt(out, l.ais_lat, 9);
    opt(out, l.ais_lon, 9);
    opt(out, l.d_along, 3);
    opt(out, l.d_cross, 3);
    opt(out, l.mahalanobis, 4);
    out.push('\n');
}
