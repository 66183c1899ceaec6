//! `shorefix calibrate CAMERA.toml POINTS.csv [--free height,position,focal,k1] -o CALIBRATED.toml`.
//!
//! ## The points file (CSV)
//!
//! Described and parsed in `shorefix_config::points`: `u,v,lat,lon,h[,sigma_px]`
//! control points (with `--crs`: `u,v,x,y,z[,sigma_px]`, x, y, z in that
//! CRS) and `u,v,horizon[,sigma_px]` horizon points, one a line.
//!
//! ## The written camera file
//!
//! The input camera with the solved pose (yaw, pitch, roll, and the camera
//! position if freed), fx/fy and k1 if freed, the surface written out, in
//! the input's conventions (its `crs` keys and `[datum]` kept, the camera as
//! `{ x, y, z }` or with an orthometric height, the attitude as CIRN
//! azimuth, tilt, swing (γ at the solved camera) and the surface as a level
//! above its datum when the input gave them so; else ellipsoidal and yaw,
//! pitch, roll), and an
//! `[uncertainty]` table: `sigma_yaw`,
//! `sigma_pitch`, `sigma_roll` (and `sigma_camera_h` if the height was freed)
//! from the calibration; `sigma_px` = s₀ × the RMS of the points' σ (the pixel
//! σ the residuals show); `sigma_water` and an unfreed `sigma_camera_h` kept
//! from the input's `[uncertainty]` table, else 0. Written atomically (a
//! temporary file in the same folder, then renamed; `docs/files.md`). The
//! output may be the input camera file (calibration in place), never the
//! points file.

use std::path::{Path, PathBuf};

use serde::Serialize;
use shorefix_config::Points;
use shorefix_core::calibrate::{calibrate, Calibration, Free, Options, PointKey, Residual};
use shorefix_core::Sigmas;

use crate::crs::{self, CrsArgs, Pool};
use crate::CliError;

/// A parameter `--free` can release.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FreeParam {
    /// The camera's ellipsoidal height.
    Height,
    /// The camera's full position (east, north, height).
    Position,
    /// The focal length (fx and fy scaled together).
    Focal,
    /// The first radial distortion coefficient.
    K1,
}

/// Arguments of `calibrate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Camera file (TOML): the start pose and everything held fixed.
    pub camera: PathBuf,
    /// Points file (CSV): `u,v,lat,lon,h[,sigma_px]` control points (with
    /// --crs: `u,v,x,y,z[,sigma_px]`) and `u,v,horizon[,sigma_px]` horizon
    /// points.
    pub points: PathBuf,
    /// Parameters to solve besides yaw, pitch and roll (comma-separated).
    #[arg(long, value_enum, value_delimiter = ',')]
    pub free: Vec<FreeParam>,
    /// Where to write the calibrated camera file (may be the input camera
    /// file, never the points file): a file is replaced atomically, a device
    /// or FIFO written into (docs/files.md).
    #[arg(short = 'o', long = "output", value_name = "CALIBRATED.toml")]
    pub output: PathBuf,
    /// One JSON object per point, then one with the parameters, instead of tables.
    #[arg(long)]
    pub json: bool,
    /// The control points as x, y, z in a CRS.
    #[command(flatten)]
    pub crs: CrsArgs,
}

/// The camera file's vertical references, for points files whose heights
/// are above the geoid or a named datum.
pub fn heights_of(parsed: &shorefix_config::Parsed) -> shorefix_config::Heights {
    shorefix_config::Heights {
        n_m: parsed.undulation.as_ref().map(|u| u.n_m),
        vertical: parsed
            .conventions
            .datum
            .as_ref()
            .map(|d| d.vertical.clone())
            .unwrap_or_default(),
    }
}

/// Reads a points file (see the module docs), its control points as x, y, z
/// in the CRS of `crs` when given, heights above a datum through `heights`
/// (the camera file's); errors name the file, the row and the column.
pub fn read_points(
    path: &Path,
    crs: Option<&Pool>,
    heights: &shorefix_config::Heights,
) -> Result<Points, CliError> {
    let text = shorefix_io::read_text_capped(path, shorefix_io::POINTS_FILE_CAP, "points file")
        .map_err(|e| CliError(e.0))?;
    let in_file = |e: shorefix_config::FileError| CliError(format!("{}: {e}", path.display()));
    let Some(pool) = crs else {
        return shorefix_config::parse_points_in(&text, None, Some(heights)).map_err(in_file);
    };
    let proj = pool.take().map_err(CliError)?;
    let mut to_geodetic = |x, y, z| {
        crs::to_geodetic(&proj, x, y, z)
            .map(|[lat, lon, h]| shorefix_core::Geodetic::new(lat, lon, h))
    };
    let pts = shorefix_config::parse_points_in(&text, Some(&mut to_geodetic), Some(heights))
        .map_err(in_file);
    pool.give_back(proj);
    pts
}

#[derive(Serialize)]
struct PointJson {
    row: usize,
    kind: &'static str,
    u: f64,
    v: f64,
    du: f64,
    dv: f64,
    px: f64,
    metres: Option<f64>,
}

#[derive(Serialize)]
struct SummaryJson {
    yaw: f64,
    sigma_yaw: f64,
    pitch: f64,
    sigma_pitch: f64,
    roll: f64,
    sigma_roll: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    lat: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_east: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lon: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_north: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    camera_h: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_camera_h: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fx: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_fx: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k1: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    sigma_k1: Option<f64>,
    rms_px: f64,
    sigma0: f64,
    iterations: usize,
    output: String,
}

/// Runs `calibrate`: checks `-o`, reads the camera's `[uncertainty]` and the
/// points, solves, writes the calibrated camera file and reports the
/// residuals and parameters (tables, or JSON lines with `--json`).
pub fn run(args: Args) -> Result<(), CliError> {
    let (camera, text, parsed) = super::load_camera_parsed(&args.camera)?;
    // The camera file may be calibrated in place; the points are survey
    // data and never replaced.
    let mut inputs = vec![("points file", args.points.as_path())];
    inputs.extend(super::grid_input(&parsed).map(|g| ("geoid grid", g)));
    super::check_output(&args.output, &inputs)?;
    let input_sigmas = shorefix_config::uncertainty(&text)
        .map_err(|e| CliError(format!("{}: {e}", args.camera.display())))?;
    let pool = Pool::new(&args.crs, &camera)?;
    let pts = read_points(&args.points, pool.as_ref(), &heights_of(&parsed))?;
    let free = free_of(&args.free);
    let options = Options {
        free,
        ..Options::default()
    };
    let mut residuals = vec![Residual::default(); pts.control.len() + pts.horizon.len()];
    let mut scratch = vec![PointKey::default(); residuals.len()];
    let rows: Vec<usize> = pts
        .control_rows
        .iter()
        .chain(&pts.horizon_rows)
        .copied()
        .collect();
    let cal = calibrate(
        camera.config(),
        &pts.control,
        &pts.horizon,
        &options,
        &mut residuals,
        &mut scratch,
    )
    .map_err(|e| in_points_file(&args.points, &e, &rows, pts.control.len()))?;
    let sigmas = shorefix_config::points::calibrated_sigmas(
        &cal,
        &pts,
        options.default_sigma_px,
        input_sigmas.unwrap_or_default(),
    );
    let comment = file_comment(&args.points, &pts, free, &cal);
    write_calibrated(&args, &parsed, &cal, &sigmas, &comment)?;
    let report = if args.json {
        json_report(&cal, &pts, &residuals, &rows, free, &args.output)?
    } else {
        table_report(&cal, &pts, &residuals, &rows, &args.output)
    };
    crate::output::emit_report(&report, &args.output)
}

/// The `--free` list as the solver's [`Free`].
fn free_of(list: &[FreeParam]) -> Free {
    Free {
        height: list.contains(&FreeParam::Height),
        position: list.contains(&FreeParam::Position),
        focal: list.contains(&FreeParam::Focal),
        k1: list.contains(&FreeParam::K1),
    }
}

/// A calibration error as one line starting with the points file, naming the
/// file's rows (`rows`: the row of each point, control points first;
/// `control`: how many control points) rather than the solver's point
/// indices.
fn in_points_file(
    points: &Path,
    e: &shorefix_core::calibrate::CalibrateError,
    rows: &[usize],
    control: usize,
) -> CliError {
    use shorefix_core::calibrate::CalibrateError as E;
    let row = |i: usize| rows.get(i).copied().unwrap_or(0);
    let msg = match *e {
        E::InvalidPoint { index } | E::PointNotVisible { index } => {
            format!("row {}: {}", row(index), e)
        }
        E::CoincidentPoints { first, second } => {
            // The first such pair in the file, as the solver reports it.
            let what = if first < control {
                format!(
                    "the same position to within {} m",
                    shorefix_core::calibrate::COINCIDENT_M
                )
            } else {
                format!(
                    "the same horizon pixel to within {} px",
                    shorefix_core::calibrate::COINCIDENT_PX
                )
            };
            format!(
                "rows {} and {}: the points coincide ({what})",
                row(first),
                row(second)
            )
        }
        _ => e.to_string(),
    };
    CliError(format!("{}: {msg}", points.display()))
}

/// The comment at the top of the written file: the points file's name, the
/// counts, what was freed, the fit (RMS, s₀, iterations).
fn file_comment(points: &Path, pts: &Points, free: Free, cal: &Calibration) -> String {
    let mut freed = vec!["yaw", "pitch", "roll"];
    for (on, name) in [
        (free.position, "position"),
        (free.height && !free.position, "height"),
        (free.focal, "focal"),
        (free.k1, "k1"),
    ] {
        if on {
            freed.push(name);
        }
    }
    format!(
        "Calibrated by `shorefix calibrate` from {} ({} control points, {} horizon points).\nFree: {}. RMS {:.3} px, s0 {:.3}, {} iterations.",
        points
            .file_name()
            .map_or_else(|| points.display().to_string(), |n| n.to_string_lossy().into_owned()),
        pts.control.len(),
        pts.horizon.len(),
        freed.join(", "),
        cal.rms_px,
        cal.sigma0,
        cal.iterations
    )
}

/// Writes the calibrated camera file in the conventions of the input
/// (`parsed`) through [`shorefix_io::write_file`] (atomic for a file), after
/// checking that its text loads (a relative geoid grid looked for from the
/// input camera file's folder, as the input's was).
fn write_calibrated(
    args: &Args,
    parsed: &shorefix_config::Parsed,
    cal: &Calibration,
    sigmas: &Sigmas,
    comment: &str,
) -> Result<(), CliError> {
    let toml = shorefix_config::to_toml_as(
        &cal.config,
        Some(sigmas),
        comment,
        &parsed.conventions,
        parsed.undulation.as_ref(),
    )
    .map_err(|e| CliError(format!("{}: writing: {e}", args.output.display())))?;
    // The file must load as what was solved.
    let back = shorefix_config::parse_file(&toml, args.camera.parent())
        .map_err(|e| CliError(format!("internal: {e}")))?;
    shorefix_core::Camera::new(&back.config).map_err(|e| CliError(format!("internal: {e}")))?;
    shorefix_io::write_file(&args.output, toml.as_bytes()).map_err(|e| CliError(e.0))
}

/// Each point's (kind, measured u, measured v), control points first.
fn point_kinds(pts: &Points) -> impl Iterator<Item = (&'static str, f64, f64)> + '_ {
    pts.control
        .iter()
        .map(|p| ("control", p.u, p.v))
        .chain(pts.horizon.iter().map(|p| ("horizon", p.u, p.v)))
}

/// `--json`: one object per point (row, kind, pixel, residual), then one with
/// the parameters, their σ, the fit and the output's path.
fn json_report(
    cal: &Calibration,
    pts: &Points,
    residuals: &[Residual],
    rows: &[usize],
    free: Free,
    output: &Path,
) -> Result<String, CliError> {
    let c = cal.config;
    let s = cal.sigma;
    let mut text = String::new();
    for ((r, (kind, u, v)), row) in residuals.iter().zip(point_kinds(pts)).zip(rows) {
        let line = PointJson {
            row: *row,
            kind,
            u,
            v,
            du: r.du_px,
            dv: r.dv_px,
            px: r.px,
            metres: r.metres,
        };
        text.push_str(&serde_json::to_string(&line)?);
        text.push('\n');
    }
    let pos = free.position;
    let summary = SummaryJson {
        yaw: cal.yaw_deg,
        sigma_yaw: s.yaw_deg,
        pitch: cal.pitch_deg,
        sigma_pitch: s.pitch_deg,
        roll: cal.roll_deg,
        sigma_roll: s.roll_deg,
        lat: pos.then_some(c.pose.camera.lat_deg),
        sigma_east: s.east_m,
        lon: pos.then_some(c.pose.camera.lon_deg),
        sigma_north: s.north_m,
        camera_h: s.camera_h_m.map(|_| c.pose.camera.h_m),
        sigma_camera_h: s.camera_h_m,
        fx: s.fx_px.map(|_| c.lens.fx),
        sigma_fx: s.fx_px,
        k1: s.k1.map(|_| c.lens.distortion.0[0]),
        sigma_k1: s.k1,
        rms_px: cal.rms_px,
        sigma0: cal.sigma0,
        iterations: cal.iterations,
        output: output.display().to_string(),
    };
    text.push_str(&serde_json::to_string(&summary)?);
    text.push('\n');
    Ok(text)
}

/// The text report: the residual table (one row per point), the fit's line,
/// the parameter table (value, 1σ, unit; the freed ones only) and the
/// output's path.
fn table_report(
    cal: &Calibration,
    pts: &Points,
    residuals: &[Residual],
    rows: &[usize],
    output: &Path,
) -> String {
    let c = cal.config;
    let s = cal.sigma;
    let mut text = String::new();
    text.push_str(&format!(
        "{:>5}  {:<8} {:>10} {:>10} {:>9} {:>9} {:>8} {:>9}\n",
        "row", "kind", "u", "v", "du_px", "dv_px", "px", "metres"
    ));
    for ((r, (kind, u, v)), row) in residuals.iter().zip(point_kinds(pts)).zip(rows) {
        let m = r
            .metres
            .map_or_else(|| "-".to_owned(), |m| format!("{m:.3}"));
        text.push_str(&format!(
            "{row:>5}  {kind:<8} {u:>10.3} {v:>10.3} {:>9.3} {:>9.3} {:>8.3} {m:>9}\n",
            r.du_px, r.dv_px, r.px
        ));
    }
    text.push_str(&format!(
        "\nrms {:.3} px over {} points, s0 {:.3} ({} equations, {} parameters), {} iterations\n\n",
        cal.rms_px,
        residuals.len(),
        cal.sigma0,
        cal.equations,
        cal.parameters,
        cal.iterations
    ));
    text.push_str(&format!(
        "{:<10} {:>16} {:>12}\n",
        "parameter", "value", "1 sigma"
    ));
    let mut row = |name: &str, value: f64, sigma: f64, unit: &str| {
        text.push_str(&format!("{name:<10} {value:>16.9} {sigma:>12.6} {unit}\n"));
    };
    row("yaw", cal.yaw_deg, s.yaw_deg, "deg");
    row("pitch", cal.pitch_deg, s.pitch_deg, "deg");
    row("roll", cal.roll_deg, s.roll_deg, "deg");
    if let (Some(se), Some(sn)) = (s.east_m, s.north_m) {
        row("lat", c.pose.camera.lat_deg, se, "m (east)");
        row("lon", c.pose.camera.lon_deg, sn, "m (north)");
    }
    if let Some(sh) = s.camera_h_m {
        row("camera_h", c.pose.camera.h_m, sh, "m");
    }
    if let Some(sf) = s.fx_px {
        row("fx", c.lens.fx, sf, "px");
        row("fy", c.lens.fy, sf * c.lens.fy / c.lens.fx, "px");
    }
    if let Some(sk) = s.k1 {
        row("k1", c.lens.distortion.0[0], sk, "");
    }
    text.push_str(&format!("\nwrote {}\n", output.display()));
    text
}
