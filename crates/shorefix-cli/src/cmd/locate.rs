//! `shorefix locate CAMERA.toml U V [U V …]`, or the pixels of `--input`;
//! with `--crs`, each fix also in that CRS (x, y, z).

use std::path::PathBuf;

use shorefix_core::{Camera, Sigmas};
use shorefix_geo::Crs;

use crate::crs::{self, CrsArgs, Pool};
use crate::output::{self, LocateLine};
use crate::stream::{self, Job, Values};
use crate::CliError;

/// Arguments of `locate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// Pixel coordinates: U V pairs (u right, v down, top-left pixel centre (0, 0)).
    #[arg(
        required_unless_present = "input",
        conflicts_with = "input",
        num_args = 2..,
        value_name = "U V"
    )]
    pub pixels: Vec<f64>,
    /// One JSON object per line instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Points from a file or a pipe, and where results go.
    #[command(flatten)]
    pub stream: stream::StreamArgs,
    /// Each fix also as x, y, z in a CRS.
    #[command(flatten)]
    pub crs: CrsArgs,
}

/// `locate` of one pixel: the fix, and its 1σ ellipse when the camera file
/// has an `[uncertainty]` table.
struct Locate {
    camera: Camera,
    sigmas: Option<Sigmas>,
    crs: Option<Pool>,
}

impl Job for Locate {
    fn columns(&self) -> &'static [&'static str] {
        &["u", "v"]
    }

    fn optional(&self) -> usize {
        0
    }

    fn check(&self, _: &Values) -> Result<(), (usize, String)> {
        Ok(())
    }

    fn crs(&self) -> Option<&Pool> {
        self.crs.as_ref()
    }

    fn write(
        &self,
        crs: Option<&Crs>,
        p: &Values,
        id: Option<&str>,
        json: bool,
        out: &mut Vec<u8>,
    ) -> Result<(), String> {
        let (u, v) = (p.v[0], p.v[1]);
        let unc = self
            .sigmas
            .as_ref()
            .and_then(|s| self.camera.locate_with_uncertainty(u, v, s).ok());
        let mut line =
            LocateLine::new(u, v, self.camera.locate(u, v)).with_uncertainty(unc.map(|x| x.1));
        if let (Some(crs), Some(pool), Some([lat, lon, h])) = (crs, &self.crs, line.geodetic()) {
            let xyz = crs::from_geodetic(crs, lat, lon, h)
                .map_err(|e| format!("pixel ({u}, {v}): its fix in --crs: {e}"))?;
            line = line.with_xyz(Some(xyz), pool.xy_decimals());
        }
        if json {
            line.write_json(id, out);
        } else {
            line.write_text(id, out);
        }
        Ok(())
    }

    fn header(&self, id: bool) -> String {
        output::locate_header(self.sigmas.is_some(), self.crs.is_some(), id)
    }

    fn dashes(&self) -> &'static [usize] {
        &[10, 10]
    }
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
    let points: Vec<Values> = args
        .pixels
        .chunks_exact(2)
        .map(|p| Values {
            v: [p[0], p[1], 0.0],
            n: 2,
        })
        .collect();
    let crs = Pool::new(&args.crs, &camera)?;
    let job = Locate {
        camera,
        sigmas,
        crs,
    };
    stream::run_job(&job, &args.camera, &points, args.json, &args.stream)
}
