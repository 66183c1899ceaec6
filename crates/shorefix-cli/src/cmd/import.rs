//! `shorefix import FORMAT FILE [--crs C] [--vertical V] [--z Z] -o CAMERA.toml`:
//! a camera file from an OpenCV or CIRN calibration (`docs/cli.md`,
//! `docs/interop.md`).
//!
//! - `[camera]` is the lens, converted exactly by `shorefix-interop`.
//! - CIRN extrinsics `[x y z azimuth tilt swing]` (radians, the world frame
//!   a CRS named by `--crs`) become the top-level `crs` (and `vertical`),
//!   `[pose] camera = { x, y, z }` and `azimuth`, `tilt`, `swing` in degrees
//!   ([`super::calfile::deg_of_rad`]: the double of degrees whose radians
//!   are nearest, so that import → export → import repeats exactly).
//! - `--z Z`, the water in the CRS's vertical (ellipsoidal for a
//!   horizontal-only CRS without `--vertical`), becomes `[surface] height`,
//!   ellipsoidal: h = the height PROJ gives for (x, y, Z) at the camera's
//!   x and y, h = Z + N there for a geoid model.
//! - OpenCV's `rvec`/`tvec` with `--crs` become the same keys: the camera
//!   C = −Rᵀ t and CIRN's angles of R, the world frame the CRS's x, y, z
//!   ([`super::opencv_pose`]); without `--crs` the lens alone, and a note.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use shorefix_core::Lens;
use shorefix_geo::{Crs, CrsPoint};
use shorefix_interop::{cirn, opencv, CirnExtrinsics};

use super::calfile::{self, deg_of_rad, num, quoted, Format};
use crate::CliError;

/// Arguments of `import`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// The calibration's format: opencv (cv::FileStorage YAML or XML) or
    /// cirn (a MATLAB .mat file or the text form).
    #[arg(value_enum)]
    pub format: Format,
    /// The calibration file.
    pub file: PathBuf,
    /// The CRS of the pose's world frame, CIRN extrinsics or OpenCV
    /// rvec/tvec (an EPSG code such as EPSG:32119, a compound
    /// EPSG:32119+5703, a PROJ string, WKT); required with CIRN extrinsics.
    #[arg(long, value_name = "CRS")]
    pub crs: Option<String>,
    /// The vertical CRS of z for a horizontal-only --crs (EPSG:5773,
    /// EGM96 height); without it z is ellipsoidal.
    #[arg(long, value_name = "CRS", requires = "crs")]
    pub vertical: Option<String>,
    /// The water surface's height in the CRS's vertical (metres;
    /// ellipsoidal without a vertical datum), written as surface.height;
    /// without it the file has no surface table, to be filled in.
    #[arg(long, value_name = "Z")]
    pub z: Option<f64>,
    /// The camera file to write (TOML), or - for stdout.
    #[arg(short, long, value_name = "CAMERA.toml")]
    pub output: PathBuf,
}

/// A CIRN pose as the camera file's keys take it: the camera in the CRS,
/// the angles in degrees.
struct CirnPose {
    x: f64,
    y: f64,
    z: f64,
    azimuth_deg: f64,
    tilt_deg: f64,
    swing_deg: f64,
}

impl CirnPose {
    fn of(e: &CirnExtrinsics) -> Self {
        Self {
            x: e.x,
            y: e.y,
            z: e.z,
            azimuth_deg: deg_of_rad(e.azimuth),
            tilt_deg: deg_of_rad(e.tilt),
            swing_deg: deg_of_rad(e.swing),
        }
    }
}

/// What was read from the calibration file.
struct Read {
    lens: Lens,
    extrinsics: Option<CirnExtrinsics>,
    /// The extrinsics came from OpenCV's rvec/tvec (optional without --crs).
    opencv_pose: bool,
}

fn read(args: &Args) -> Result<Read, CliError> {
    Ok(match args.format {
        Format::Opencv => {
            let c = opencv::read(&args.file)?;
            Read {
                lens: c.lens,
                extrinsics: c.pose.as_ref().map(super::opencv_pose::to_cirn),
                opencv_pose: c.pose.is_some(),
            }
        }
        Format::Cirn => {
            let c = cirn::read(&args.file)?;
            let lens = c
                .intrinsics
                .to_lens()
                .map_err(|e| CliError(format!("{}: {e}", args.file.display())))?;
            Read {
                lens,
                extrinsics: c.extrinsics,
                opencv_pose: false,
            }
        }
    })
}

/// The `[ellipsoid]` table for the CRS's ellipsoid: by name for WGS84 and
/// GRS80, else a and 1/f.
fn ellipsoid_table(crs: &Crs) -> Result<String, CliError> {
    let e = crs.ellipsoid();
    let wgs84 = shorefix_core::Ellipsoid::WGS84;
    let grs80 = shorefix_core::Ellipsoid::GRS80;
    if e.a_m == wgs84.a() && e.inv_f == wgs84.inv_f() {
        Ok("[ellipsoid]\nname = \"WGS84\"\n".into())
    } else if e.a_m == grs80.a() && e.inv_f == grs80.inv_f() {
        Ok("[ellipsoid]\nname = \"GRS80\"\n".into())
    } else if e.inv_f > 1.0 {
        Ok(format!(
            "[ellipsoid]\na = {}\ninv_f = {}\n",
            num(e.a_m),
            num(e.inv_f)
        ))
    } else {
        Err(CliError(format!(
            "--crs {}: its ellipsoid {} is a sphere, which a camera file cannot hold",
            crs.definition(),
            e.name
        )))
    }
}

/// The camera file's text.
fn camera_file(
    args: &Args,
    lens: &Lens,
    crs: Option<&Crs>,
    pose: Option<&CirnPose>,
    surface_h: Option<f64>,
) -> Result<String, CliError> {
    let mut s = String::new();
    let fmt = match args.format {
        Format::Opencv => "opencv",
        Format::Cirn => "cirn",
    };
    let _ = writeln!(
        s,
        "# shorefix import {fmt} {}",
        args.file.file_name().map_or_else(
            || args.file.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        )
    );
    if let (Some(crs), Some(_)) = (crs, pose) {
        let _ = writeln!(s, "crs = {}", quoted(&args.crs.clone().unwrap_or_default()));
        if let Some(v) = &args.vertical {
            let _ = writeln!(s, "vertical = {}", quoted(v));
        }
        s.push('\n');
        s.push_str(&ellipsoid_table(crs)?);
        s.push('\n');
    }
    s.push_str(&calfile::camera_table(lens));
    if let Some(p) = pose {
        let _ = writeln!(
            s,
            "\n# The camera in the CRS; azimuth, tilt, swing in degrees\n[pose]\ncamera = {{ x = {}, y = {}, z = {} }}\nazimuth = {}\ntilt = {}\nswing = {}",
            num(p.x),
            num(p.y),
            num(p.z),
            num(p.azimuth_deg),
            num(p.tilt_deg),
            num(p.swing_deg)
        );
    }
    if let (Some(h), Some(z)) = (surface_h, args.z) {
        let _ = writeln!(
            s,
            "\n# --z {}: the water's ellipsoidal height at the camera\n[surface]\nheight = {}",
            num(z),
            num(h)
        );
    }
    Ok(s)
}

/// The water's ellipsoidal height for `--z`: through the CRS's vertical at
/// the camera's x and y, or Z itself when the heights are ellipsoidal.
fn surface_height(
    z: f64,
    crs: Option<&Crs>,
    pose: Option<&CirnPose>,
    file: &Path,
) -> Result<f64, CliError> {
    let z = calfile::finite("--z", z)?;
    match (crs, pose) {
        (Some(crs), Some(p)) => crs
            .to_geodetic(CrsPoint { x: p.x, y: p.y, z })
            .map(|g| g.h_m)
            .map_err(|e| CliError(format!("--z: {e}"))),
        (Some(crs), None) if crs.vertical_name().is_some() => Err(CliError(format!(
            "--z: a height in {} is converted at the camera, and {} has no camera position (extrinsics)",
            crs.vertical_name().unwrap_or_default(),
            file.display()
        ))),
        _ => Ok(z),
    }
}

/// Runs `import`.
pub fn run(args: Args) -> Result<(), CliError> {
    let read = read(&args)?;
    let crs = match &args.crs {
        Some(c) => Some(
            Crs::with_vertical(c, args.vertical.as_deref())
                .map_err(|e| CliError(format!("--crs: {e}")))?,
        ),
        None => None,
    };
    let pose = match (&read.extrinsics, &crs) {
        (Some(_), None) if read.opencv_pose => None,
        (Some(_), None) => {
            return Err(CliError(format!(
                "{}: has extrinsics (x y z azimuth tilt swing): --crs must name the CRS of their world frame",
                args.file.display()
            )))
        }
        (Some(e), Some(_)) => Some(CirnPose::of(e)),
        (None, _) => None,
    };
    if let (Some(p), Some(crs)) = (&pose, &crs) {
        // Checked here too, for a file written without --z (not loaded).
        let cirn = shorefix_geo::Cirn {
            azimuth_deg: p.azimuth_deg,
            tilt_deg: p.tilt_deg,
            swing_deg: p.swing_deg,
        };
        shorefix_geo::cirn_to_yaw_pitch_roll(cirn, 0.0)
            .map_err(|e| CliError(format!("{}: extrinsics: {e}", args.file.display())))?;
        crs.to_geodetic(CrsPoint {
            x: p.x,
            y: p.y,
            z: p.z,
        })
        .map_err(|e| CliError(format!("{}: extrinsics: {e}", args.file.display())))?;
    }
    let surface_h = match args.z {
        Some(z) => Some(surface_height(z, crs.as_ref(), pose.as_ref(), &args.file)?),
        None => None,
    };
    let text = camera_file(&args, &read.lens, crs.as_ref(), pose.as_ref(), surface_h)?;
    if pose.is_some() && surface_h.is_some() {
        // A complete file: it must load.
        shorefix_config::load_str(&text)
            .map_err(|e| CliError(format!("the imported camera: {}", e.0)))?;
    }
    calfile::write_output(&args.output, &text, &[("calibration", &args.file)])?;
    let shown = if args.output == Path::new("-") {
        "the camera file".to_owned()
    } else {
        args.output.display().to_string()
    };
    if read.opencv_pose && pose.is_none() {
        crate::output::warn(&format!(
            "note: {shown}: rvec/tvec not imported: give --crs, the CRS of their world frame"
        ));
    }
    match (pose.is_some(), surface_h.is_some()) {
        (false, false) => crate::output::warn(&format!(
            "note: {shown}: has the lens only: fill in [pose] and [surface] (surface.height or surface.level) before using it"
        )),
        (false, true) => crate::output::warn(&format!(
            "note: {shown}: has no pose: fill in [pose] before using it"
        )),
        (true, false) => crate::output::warn(&format!(
            "note: {shown}: has no [surface]: fill in surface.height (ellipsoidal) or surface.level, or import with --z"
        )),
        (true, true) => {}
    }
    Ok(())
}
