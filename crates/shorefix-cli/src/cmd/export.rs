//! `shorefix export FORMAT CAMERA.toml [--crs C] [--vertical V] -o FILE`: a
//! camera file's lens (and pose) as an OpenCV or CIRN calibration
//! (`docs/cli.md`, `docs/interop.md`). CIRN: `-o FILE.mat` writes a
//! MATLAB level 5 `.mat` file, any other name (or `-`) the text form.
//!
//! - The lens is `[camera]`, converted exactly by `shorefix-interop`. A
//!   file with `[camera]` and no `[pose]` (as `import` writes from a lens
//!   alone) exports its lens.
//! - CIRN extrinsics `[x y z azimuth tilt swing]` are written when the file
//!   has a `crs` or `--crs` is given. A file written with `crs`, `camera =
//!   { x, y, z }` and `azimuth`/`tilt`/`swing` (and no other `--crs`) gives
//!   its own numbers, the angles as `d.to_radians()` (d × π/180, rounded:
//!   the inverse of `import`). Otherwise the loaded camera is converted:
//!   its position through the CRS (PROJ), azimuth = yaw − γ, tilt = pitch
//!   + 90°, swing = −roll, γ the meridian convergence at the camera.
//! - OpenCV files get `rvec`/`tvec` from the same extrinsics
//!   ([`super::opencv_pose::from_cirn`]), the world frame the CRS's x, y, z.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use shorefix_core::{Attitude, Distortion, Lens};
use shorefix_geo::{Crs, Geodetic, YawPitchRoll};
use shorefix_interop::{cirn, opencv, CirnCalibration, CirnExtrinsics, CirnIntrinsics};
use shorefix_interop::{OpenCvCalibration, OpenCvFormat};

use super::calfile::{self, Format};
use crate::CliError;

/// Arguments of `export`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The format to write: opencv (YAML for .yml/.yaml, XML for .xml) or
    /// cirn (a MATLAB level 5 .mat file for .mat, else the text form).
    #[arg(value_enum)]
    pub format: Format,
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// The CRS of the CIRN extrinsics written (default: the camera file's
    /// crs; without either, the lens only).
    #[arg(long, value_name = "CRS")]
    pub crs: Option<String>,
    /// The vertical CRS of z for a horizontal-only --crs; without it z is
    /// ellipsoidal.
    #[arg(long, value_name = "CRS", requires = "crs")]
    pub vertical: Option<String>,
    /// The calibration file to write, or - for stdout (OpenCV: YAML).
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
}

/// The keys of a camera file this command reads as written (the rest is
/// read by the camera file's own parser).
#[derive(Deserialize)]
struct Raw {
    crs: Option<String>,
    vertical: Option<String>,
    camera: Option<toml::Value>,
    pose: Option<RawPose>,
}

impl Raw {
    /// The CRS of the pose and its vertical: `pose.crs` with
    /// `pose.vertical`, else `crs` with `pose.vertical` or `vertical`.
    fn pose_crs(&self) -> (Option<String>, Option<String>) {
        let pose = self.pose.as_ref();
        match pose.and_then(|p| p.crs.clone()) {
            Some(crs) => (Some(crs), pose.and_then(|p| p.vertical.clone())),
            None => (
                self.crs.clone(),
                pose.and_then(|p| p.vertical.clone())
                    .or_else(|| self.vertical.clone()),
            ),
        }
    }
}

#[derive(Deserialize)]
struct RawPose {
    crs: Option<String>,
    vertical: Option<String>,
    camera: Option<RawPoint>,
    azimuth: Option<f64>,
    tilt: Option<f64>,
    swing: Option<f64>,
}

#[derive(Deserialize)]
struct RawPoint {
    x: Option<f64>,
    y: Option<f64>,
    z: Option<f64>,
}

/// `[camera]` alone, for a file without `[pose]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraTable {
    width: u32,
    height: u32,
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    #[serde(default)]
    skew: f64,
    #[serde(default)]
    distortion: Vec<f64>,
}

impl CameraTable {
    fn lens(self) -> Result<Lens, String> {
        let distortion = Distortion::from_slice(&self.distortion).ok_or_else(|| {
            format!(
                "camera.distortion: at most 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6), got {}",
                self.distortion.len()
            )
        })?;
        let lens = Lens {
            width: self.width,
            height: self.height,
            fx: self.fx,
            fy: self.fy,
            cx: self.cx,
            cy: self.cy,
            skew: self.skew,
            distortion,
        };
        lens.validate().map_err(|e| e.to_string())?;
        Ok(lens)
    }
}

/// The camera's pose as CIRN extrinsics in `crs` (radians).
fn extrinsics(
    camera: &shorefix_core::Camera,
    raw: &Raw,
    crs_def: &str,
    vertical: Option<&str>,
) -> Result<CirnExtrinsics, CliError> {
    let err = |e: shorefix_geo::GeoError| CliError(format!("--crs: {e}"));
    let pose = raw.pose.as_ref();
    let (file_crs, file_vertical) = raw.pose_crs();
    // The file's own numbers when it is in this CRS.
    if file_crs.as_deref() == Some(crs_def) && file_vertical.as_deref() == vertical {
        if let Some(p) = pose {
            if let (
                Some(RawPoint {
                    x: Some(x),
                    y: Some(y),
                    z: Some(z),
                }),
                Some(a),
                Some(t),
            ) = (&p.camera, p.azimuth, p.tilt)
            {
                return Ok(CirnExtrinsics {
                    x: *x,
                    y: *y,
                    z: *z,
                    azimuth: a.to_radians(),
                    tilt: t.to_radians(),
                    swing: p.swing.unwrap_or(0.0).to_radians(),
                });
            }
        }
    }
    let crs = Crs::with_vertical(crs_def, vertical).map_err(err)?;
    let config = camera.config();
    let c = config.pose.camera;
    let Attitude::Explicit {
        yaw_deg,
        pitch_deg,
        roll_deg,
    } = config.pose.attitude
    else {
        return Err(CliError(
            "pose.target: a two-point pose has no CIRN form here; give the explicit pose (shorefix calibrate writes one)".into(),
        ));
    };
    let at = crs
        .from_geodetic(Geodetic {
            lat_deg: c.lat_deg,
            lon_deg: c.lon_deg,
            h_m: c.h_m,
        })
        .map_err(err)?;
    let gamma = crs.convergence_deg(c.lat_deg, c.lon_deg).map_err(err)?;
    let a = shorefix_geo::yaw_pitch_roll_to_cirn(
        YawPitchRoll {
            yaw_deg,
            pitch_deg,
            roll_deg,
        },
        gamma,
    )
    .map_err(err)?;
    Ok(CirnExtrinsics {
        x: at.x,
        y: at.y,
        z: at.z,
        azimuth: a.azimuth_deg.to_radians(),
        tilt: a.tilt_deg.to_radians(),
        swing: a.swing_deg.to_radians(),
    })
}

/// The lens and, when the file has a pose, the loaded camera.
fn load(path: &Path, raw: &Raw) -> Result<(Lens, Option<shorefix_core::Camera>), CliError> {
    if raw.pose.is_some() {
        let (camera, _, _) = super::load_camera_parsed(path)?;
        return Ok((*camera.lens(), Some(camera)));
    }
    let table = raw
        .camera
        .clone()
        .ok_or_else(|| CliError(format!("{}: missing [camera] (the lens)", path.display())))?;
    let lens = CameraTable::deserialize(table)
        .map_err(|e| e.to_string())
        .and_then(CameraTable::lens)
        .map_err(|e| CliError(format!("{}: camera: {}", path.display(), e.trim())))?;
    Ok((lens, None))
}

/// Runs `export`.
pub fn run(args: Args) -> Result<(), CliError> {
    let text = shorefix_io::read_text_capped(&args.camera, 1024 * 1024, "camera file")
        .map_err(|e| CliError(e.0))?;
    let raw: Raw = toml::from_str(&text)
        .map_err(|e| CliError(format!("{}: {}", args.camera.display(), e.message().trim())))?;
    let (lens, camera) = load(&args.camera, &raw)?;
    let inputs = [("camera file", args.camera.as_path())];
    let (file_crs, file_vertical) = raw.pose_crs();
    let (crs, vertical) = if args.crs.is_some() {
        (args.crs.clone(), args.vertical.clone())
    } else {
        (file_crs, file_vertical)
    };
    let extrinsics = match (&camera, crs) {
        (Some(camera), Some(crs)) => Some(extrinsics(camera, &raw, &crs, vertical.as_deref())?),
        (Some(_), None) => {
            crate::output::warn(
                "note: the pose is not exported: the camera file has no crs; give --crs for the extrinsics",
            );
            None
        }
        (None, _) => None,
    };
    match args.format {
        Format::Opencv => {
            let format = if args.output == Path::new("-") {
                OpenCvFormat::Yaml
            } else {
                OpenCvFormat::from_path(&args.output).ok_or_else(|| {
                    CliError(format!(
                        "-o {}: the extension picks the format: .yml or .yaml (YAML), .xml (XML)",
                        args.output.display()
                    ))
                })?
            };
            let pose = extrinsics.as_ref().map(super::opencv_pose::from_cirn);
            let out = opencv::to_string(&OpenCvCalibration { lens, pose }, format)?;
            calfile::write_output(&args.output, &out, &inputs)?;
        }
        Format::Cirn => {
            let intrinsics = CirnIntrinsics::from_lens(&lens)
                .map_err(|e| CliError(format!("{}: {e}", args.camera.display())))?;
            let calibration = CirnCalibration {
                intrinsics,
                extrinsics,
            };
            if args
                .output
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("mat"))
            {
                let bytes = cirn::to_mat(&calibration)?;
                super::check_output(&args.output, &inputs)?;
                shorefix_io::write_file(&args.output, &bytes).map_err(|e| CliError(e.0))?;
            } else {
                let out = cirn::text::to_string(&calibration)?;
                calfile::write_output(&args.output, &out, &inputs)?;
            }
        }
    }
    Ok(())
}
