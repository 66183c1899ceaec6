//! `shorefix project CAMERA.toml LAT LON [H]`.

use std::path::PathBuf;

use crate::output::{self, ProjectLine};
use crate::CliError;

/// Arguments of `project`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// Geodetic latitude, degrees (south negative).
    pub lat: f64,
    /// Longitude, degrees (west negative).
    pub lon: f64,
    /// Ellipsoidal height, metres; default: the camera's water surface height.
    pub h: Option<f64>,
    /// One JSON object per line instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `project`.
pub fn run(args: Args) -> Result<(), CliError> {
    for (name, value) in [
        ("LAT", args.lat),
        ("LON", args.lon),
        ("H", args.h.unwrap_or(0.0)),
    ] {
        if !value.is_finite() {
            return Err(CliError(format!(
                "{name}: must be a finite number, got {value}"
            )));
        }
    }
    if !(-90.0..=90.0).contains(&args.lat) {
        return Err(CliError(format!(
            "LAT: must be in [-90, 90], got {}",
            args.lat
        )));
    }
    let (camera, _) = super::load_camera(&args.camera)?;
    let h = args.h.unwrap_or(camera.surface_height());
    let line = ProjectLine::new(args.lat, args.lon, h, camera.project(args.lat, args.lon, h));
    output::print_project(&[line], args.json)
}
