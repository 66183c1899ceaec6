//! `shorefix locate CAMERA.toml U V [U V …]`.

use std::path::PathBuf;

use crate::output::{self, LocateLine};
use crate::CliError;

/// Arguments of `locate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// Pixel coordinates: U V pairs (u right, v down, top-left pixel centre (0, 0)).
    #[arg(required = true, num_args = 2.., value_name = "U V")]
    pub pixels: Vec<f64>,
    /// One JSON object per line instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `locate`.
pub fn run(args: Args) -> Result<(), CliError> {
    if !args.pixels.len().is_multiple_of(2) {
        return Err(CliError(format!(
            "U V: pixel coordinates come in pairs, got {} numbers",
            args.pixels.len()
        )));
    }
    if let Some(bad) = args.pixels.iter().find(|x| !x.is_finite()) {
        return Err(CliError(format!(
            "U V: pixel coordinates must be finite numbers, got {bad}"
        )));
    }
    let (camera, text) = super::load_camera(&args.camera)?;
    let sigmas = shorefix_config::uncertainty(&text)
        .map_err(|e| CliError(format!("{}: {e}", args.camera.display())))?;
    let lines: Vec<LocateLine> = args
        .pixels
        .chunks_exact(2)
        .map(|p| {
            let (u, v) = (p[0], p[1]);
            let unc = sigmas.and_then(|s| camera.locate_with_uncertainty(u, v, &s).ok());
            LocateLine::new(u, v, camera.locate(u, v)).with_uncertainty(unc.map(|x| x.1))
        })
        .collect();
    output::print_locate(&lines, args.json)
}
