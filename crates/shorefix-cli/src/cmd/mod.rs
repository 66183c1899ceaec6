//! One module a subcommand.

pub mod ais;
pub mod calfile;
pub mod calibrate;
pub mod export;
pub mod import;
pub mod locate;
pub mod lut;
pub mod opencv_pose;
pub mod preview;
pub mod project;
pub mod rectify;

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
        crate::output::warn(&format!(
            "geoid undulation N = {n_m:.4} m at the camera, from {}",
            grid.display()
        ));
    }
    if let Some(note) = &parsed.surface_note {
        crate::note_once(note);
    }
    Ok((camera, text, parsed))
}

/// Checks `-o` before anything is computed: a folder, a socket, a block
/// device or a dangling symlink is refused ([`shorefix_io::destination`]),
/// and so is the same file (device and inode, so also through a symlink or
/// a hard link) as any `(what, path)` of `inputs` ("camera file",
/// `--frame`, …); the error names both.
pub fn check_output(output: &Path, inputs: &[(&str, &Path)]) -> Result<(), CliError> {
    shorefix_io::destination(output).map_err(|e| CliError(format!("-o {e}")))?;
    for (what, input) in inputs {
        if shorefix_io::same_file(output, input) {
            return Err(CliError(format!(
                "-o {}: is the same file as the {what} {} (an output never replaces an input)",
                output.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// The geoid grid a camera file read, as an input not to overwrite.
pub fn grid_input(parsed: &shorefix_config::Parsed) -> Option<&Path> {
    parsed.undulation.as_ref()?.grid.as_deref()
}
