//! `shorefix rectify VIEW… --crs CRS --bounds XMIN,YMIN,XMAX,YMAX
//! --resolution R -o PLAN.tif`: a plan view — the frames of one or more
//! cameras resampled onto a north-up grid in a CRS and merged — as a
//! GeoTIFF (`docs/plan-views.md`, `shorefix-plan`).
//!
//! A VIEW is a camera file (`.toml`) followed by its frame. The grid's
//! cells are taken to latitude/longitude through the CRS (PROJ), each cell
//! projected into every camera and sampled bilinearly; the GeoTIFF is
//! written through GDAL, atomically.

use std::path::PathBuf;

use shorefix_plan::{cell_points, geotiff, rectify, Frame, Grid, View};

use crate::CliError;

/// Arguments of `rectify`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Views: a camera file (.toml) followed by one frame of that camera
    /// (PNG, JPEG, TIFF; grey or RGB; 8 or 16 bit), for each camera.
    #[arg(required = true, value_name = "VIEW")]
    pub views: Vec<PathBuf>,
    /// The plan view's CRS (an EPSG code such as EPSG:32119, a compound,
    /// a PROJ string, WKT), on the camera files' ellipsoid.
    #[arg(long, value_name = "CRS")]
    pub crs: String,
    /// The vertical CRS of --z for a horizontal-only --crs (EPSG:5773:
    /// EGM96 height).
    #[arg(long, value_name = "CRS")]
    pub vertical: Option<String>,
    /// The grid's edges in the CRS's units: XMIN,YMIN,XMAX,YMAX (each side
    /// a whole number of cells).
    #[arg(long, value_name = "XMIN,YMIN,XMAX,YMAX", allow_hyphen_values = true)]
    pub bounds: String,
    /// The cells' side, in the CRS's units.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    pub resolution: f64,
    /// The water's height in the CRS's vertical (ellipsoidal for a
    /// horizontal-only CRS without --vertical); default: each camera
    /// file's water surface.
    #[arg(long, value_name = "Z", allow_negative_numbers = true)]
    pub z: Option<f64>,
    /// The GeoTIFF to write (replaced atomically).
    #[arg(short = 'o', long = "output", value_name = "PLAN.tif")]
    pub output: PathBuf,
}

/// `--bounds` as four numbers.
fn bounds(text: &str) -> Result<[f64; 4], CliError> {
    let v: Vec<&str> = text.split(',').map(str::trim).collect();
    let parsed: Option<Vec<f64>> = v.iter().map(|s| s.parse().ok()).collect();
    match parsed.as_deref() {
        Some(&[a, b, c, d]) => Ok([a, b, c, d]),
        _ => Err(CliError(format!(
            "--bounds {text:?}: expected four numbers XMIN,YMIN,XMAX,YMAX"
        ))),
    }
}

/// The views of the command line: each camera file and its frame.
fn views(args: &Args) -> Result<Vec<(PathBuf, PathBuf)>, CliError> {
    let is_camera = |p: &PathBuf| {
        p.extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
    };
    let mut out: Vec<(PathBuf, Vec<PathBuf>)> = Vec::new();
    for p in &args.views {
        if is_camera(p) {
            out.push((p.clone(), Vec::new()));
        } else if let Some(last) = out.last_mut() {
            last.1.push(p.clone());
        } else {
            return Err(CliError(format!(
                "VIEW: {} comes before any camera file: a view is CAMERA.toml FRAME",
                p.display()
            )));
        }
    }
    out.into_iter()
        .map(|(camera, frames)| match frames.as_slice() {
            [frame] => Ok((camera, frame.clone())),
            [] => Err(CliError(format!(
                "VIEW: {} has no frame after it: a view is CAMERA.toml FRAME",
                camera.display()
            ))),
            _ => Err(CliError(format!(
                "VIEW: {} has {} frames: one frame per camera (time stacks are not supported yet)",
                camera.display(),
                frames.len()
            ))),
        })
        .collect()
}

/// Runs `rectify`.
pub fn run(args: Args) -> Result<(), CliError> {
    let pairs = views(&args)?;
    let mut inputs: Vec<(&str, &std::path::Path)> = Vec::new();
    for (camera, frame) in &pairs {
        inputs.push(("camera file", camera.as_path()));
        inputs.push(("frame", frame.as_path()));
    }
    super::check_output(&args.output, &inputs)?;
    let grid = Grid::new(bounds(&args.bounds)?, args.resolution).map_err(CliError)?;
    let crs = crate::crs::open(&args.crs, args.vertical.as_deref())?;
    let mut views = Vec::with_capacity(pairs.len());
    for (camera_path, frame_path) in &pairs {
        let (camera, _) = super::load_camera(camera_path)?;
        let ell = camera.ellipsoid();
        crs.check_ellipsoid(ell.a(), ell.inv_f()).map_err(|e| {
            CliError(format!(
                "--crs: {e}: the [ellipsoid] of {} must be the CRS's",
                camera_path.display()
            ))
        })?;
        let frame = Frame::read(frame_path).map_err(CliError)?;
        let view = View::new(camera, frame).map_err(|e| {
            CliError(format!(
                "{}: {e} ({})",
                frame_path.display(),
                camera_path.display()
            ))
        })?;
        views.push(view);
    }
    let points = cell_points(&grid, &crs, args.z).map_err(CliError)?;
    let threads = std::thread::available_parallelism().map_or(1, std::num::NonZero::get);
    let plan = rectify(&grid, &points, &views, threads).map_err(CliError)?;
    geotiff::write(&args.output, &plan, &grid, &args.crs)
        .map_err(|e| CliError(format!("-o {}: {e}", args.output.display())))?;
    let seen = plan.alpha.iter().filter(|&&a| a > 0).count();
    crate::output::warn(&format!(
        "{} x {} cells, {seen} seen by a camera; written to {}",
        grid.cols,
        grid.rows,
        args.output.display()
    ));
    Ok(())
}
