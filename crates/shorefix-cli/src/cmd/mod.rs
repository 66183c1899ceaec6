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
    let (camera, text, undulation) =
        shorefix_config::load_with_undulation(path).map_err(|e| CliError(e.0))?;
    if let Some(shorefix_config::Undulation {
        n_m,
        grid: Some(grid),
    }) = undulation
    {
        eprintln!(
            "shorefix: geoid undulation N = {n_m:.4} m at the camera, from {}",
            grid.display()
        );
    }
    Ok((camera, text))
}
