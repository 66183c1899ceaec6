//! One module a subcommand.

pub mod locate;
pub mod project;

use std::path::Path;

use shorefix_core::Camera;

use crate::CliError;

/// Loads and validates a camera file; errors name the file and the key.
pub fn load_camera(path: &Path) -> Result<(Camera, String), CliError> {
    shorefix_config::load(path).map_err(|e| CliError(e.0))
}
