//! `shorefix`: the command line (`docs/cli.md`).
//!
//! Every command that prints results takes `--json`: one JSON object per line,
//! per point, in input order. Exit status 0 on success (a point with a non-ok
//! status is still a success), 1 on a usage or input error with one line on
//! stderr naming what is wrong.

use std::io::Write as _;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cmd;
mod crs;
mod output;
mod stream;

/// The end of `shorefix --help`: the conventions in one line, the exit
/// statuses, and where everything is said in full.
const AFTER_HELP: &str = "\
Each command's options: shorefix COMMAND --help (or shorefix help COMMAND).
Pixels: u right, v down, (0, 0) the centre of the top-left pixel. Degrees,
metres, ellipsoidal heights. Negative numbers are values (south, west).
Exit status 0 on success (a point with a status other than ok is a success),
1 on a usage or input error, with one line on stderr naming what is wrong.

Documentation: docs/cli.md (every command and option, the text and JSON
output, statuses, exit statuses), docs/camera-file.md (every key of the
camera file), docs/README.md (the index).";

/// Pixel ⇄ latitude/longitude on the sea surface for a fixed shore camera.
#[derive(Parser, Debug)]
#[command(name = "shorefix", version, long_about = None, after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Pixel(s) → position on the water: `shorefix locate CAMERA.toml U V [U V …]`,
    /// or many from a file or a pipe: `--input FILE|-`; `--crs C`: also as x, y, z.
    Locate(cmd::locate::Args),
    /// Position → pixel: `shorefix project CAMERA.toml LAT LON [H]`, or `X Y [Z]`
    /// in `--crs C`, or many from a file or a pipe: `--input FILE|-`.
    Project(cmd::project::Args),
    /// Full-frame lookup map (OpenEXR): `shorefix lut CAMERA.toml -o MAP.exr`.
    Lut(cmd::lut::Args),
    /// Pose (and optionally height, position, focal length, k1) from control points:
    /// `shorefix calibrate CAMERA.toml POINTS.csv -o CALIBRATED.toml`.
    Calibrate(cmd::calibrate::Args),
    /// PNG with the graticule, range rings, horizon and control points:
    /// `shorefix preview CAMERA.toml -o OUT.png`.
    Preview(cmd::preview::Args),
    /// Detections named by AIS ships: `shorefix ais CAMERA.toml --ais FILE
    /// --detections FILE -o MATCHES.csv`.
    Ais(cmd::ais::Args),
    /// Camera file from an OpenCV or CIRN calibration:
    /// `shorefix import opencv|cirn FILE [--crs C] [--z Z] -o CAMERA.toml`.
    Import(cmd::import::Args),
    /// OpenCV or CIRN calibration from a camera file:
    /// `shorefix export opencv|cirn CAMERA.toml [--crs C] -o FILE`.
    Export(cmd::export::Args),
    /// Plan view (GeoTIFF) of camera frames on a north-up grid in a CRS:
    /// `shorefix rectify CAMERA.toml FRAME [CAMERA.toml FRAME …] --crs C
    /// --bounds XMIN,YMIN,XMAX,YMAX --resolution R -o PLAN.tif`.
    Rectify(cmd::rectify::Args),
}

/// A usage or input error: printed as one line, exit status 1.
#[derive(Debug)]
pub struct CliError(pub String);

impl<E: std::fmt::Display> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError(e.to_string())
    }
}

/// Prints a note on a default the camera file relied on
/// (`shorefix_config::Parsed::surface_note`) as one line on stderr, once per
/// run however often the file is loaded.
pub fn note_once(note: &str) {
    static SAID: std::sync::Once = std::sync::Once::new();
    SAID.call_once(|| output::warn(&format!("note: {note}")));
}

/// `-o -` of the commands that write a file of their own (a map, a camera
/// file, a PNG, matches, a GeoTIFF): standard output, as `-o /dev/stdout`
/// (a pipe or terminal is written into, a redirected file replaced
/// atomically, the command's report moved to stderr: docs/files.md).
fn stdout_alias(output: &mut std::path::PathBuf) {
    if output.as_os_str() == "-" {
        *output = std::path::PathBuf::from("/dev/stdout");
    }
}

fn main() -> ExitCode {
    // Mesa's Vulkan device-selection layer looks for a Wayland or X display
    // when the GPU backend starts and prints "XDG_RUNTIME_DIR is invalid" on
    // a headless machine. The map generator picks its adapter itself, so the
    // layer is switched off (its manifest's own switch) unless the user set
    // the variable. Set here, before any thread exists.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        std::env::set_var("NODEVICE_SELECT", "1");
    }
    // Temporaries are removed on SIGINT, SIGTERM and SIGHUP (docs/files.md).
    if let Err(e) = shorefix_io::install_signal_cleanup() {
        output::warn(&e.0);
        return ExitCode::from(1);
    }
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                return match output::emit(&e.render().to_string()) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(CliError(msg)) => {
                        output::warn(&msg);
                        ExitCode::from(1)
                    }
                };
            }
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                let mut err = std::io::stderr().lock();
                let _ = write!(err, "{}", e.render()).and_then(|()| err.flush());
                return ExitCode::from(1);
            }
            // clap's message up to its usage block, as one line.
            let text = e.to_string();
            let line: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:"))
                .filter(|l| !l.is_empty())
                .collect();
            output::warn(line.join(" ").trim_start_matches("error: "));
            return ExitCode::from(1);
        }
    };
    let result = match cli.command {
        Command::Locate(a) => cmd::locate::run(a),
        Command::Project(a) => cmd::project::run(a),
        Command::Lut(mut a) => {
            stdout_alias(&mut a.output);
            cmd::lut::run(a)
        }
        Command::Calibrate(mut a) => {
            stdout_alias(&mut a.output);
            cmd::calibrate::run(a)
        }
        Command::Preview(mut a) => {
            stdout_alias(&mut a.output);
            cmd::preview::run(a)
        }
        Command::Ais(mut a) => {
            stdout_alias(&mut a.output);
            cmd::ais::run(a)
        }
        Command::Import(a) => cmd::import::run(a),
        Command::Export(a) => cmd::export::run(a),
        Command::Rectify(mut a) => {
            stdout_alias(&mut a.output);
            cmd::rectify::run(a)
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError(msg)) => {
            output::warn(&msg.replace('\n', " "));
            ExitCode::from(1)
        }
    }
}
