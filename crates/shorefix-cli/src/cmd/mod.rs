//! One module a subcommand.

pub mod calibrate;
pub mod locate;
pub mod lut;
pub mod preview;
pub mod project;

use std::path::Path;

use shorefix_core::Camera;

use crate::CliError;

/// Loads and validates a camera file; errors name the file and the key.
/// When the file takes its geoid undulation from a grid, says which (stderr).
pub fn load_camera(path: &Path) -> Result<(Camera, String), CliError> {
    load_camera_parsed(path).map(|(camera, text, _)| (camera, text))
}

/// [`load_camera`], also returning the parse (undulation, surface reference).
pub fn load_camera_parsed(
    path: &Path,
) -> Result<(Camera, String, shorefix_config::Parsed), CliError> {
    let (camera, text, parsed) = shorefix_config::load_parsed(path).map_err(|e| CliError(e.0))?;
    if let Some(shorefix_config::Undulation {
        n_m,
        grid: Some(grid),
    }) = &parsed.undulation
    {
        eprintln!(
            "shorefix: geoid undulation N = {n_m:.4} m at the camera, from {}",
            grid.display()
        );
    }
    Ok((camera, text, parsed))
}
