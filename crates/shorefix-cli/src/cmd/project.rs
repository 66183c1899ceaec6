//! `shorefix project CAMERA.toml LAT LON [H]`, or the points of `--input`.

use std::path::PathBuf;

use shorefix_core::Camera;

use crate::output::{self, ProjectLine};
use crate::stream::{self, Job, Values};
use crate::CliError;

/// Arguments of `project`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// Geodetic latitude, degrees (south negative).
    #[arg(required_unless_present = "input", conflicts_with = "input")]
    pub lat: Option<f64>,
    /// Longitude, degrees (west negative).
    #[arg(required_unless_present = "input")]
    pub lon: Option<f64>,
    /// Ellipsoidal height, metres; default: the camera's water surface height.
    pub h: Option<f64>,
    /// One JSON object per line instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Points from a file or a pipe, and where results go.
    #[command(flatten)]
    pub stream: stream::StreamArgs,
}

/// `project` of one point; a left-out height is the water surface's.
struct Project {
    camera: Camera,
}

impl Job for Project {
    fn columns(&self) -> &'static [&'static str] {
        &["lat", "lon", "h"]
    }

    fn optional(&self) -> usize {
        1
    }

    fn check(&self, p: &Values) -> Result<(), (usize, String)> {
        if !(-90.0..=90.0).contains(&p.v[0]) {
            return Err((0, format!("must be in [-90, 90], got {}", p.v[0])));
        }
        Ok(())
    }

    fn write(&self, p: &Values, id: Option<&str>, json: bool, out: &mut Vec<u8>) {
        let (lat, lon) = (p.v[0], p.v[1]);
        let h = if p.n > 2 {
            p.v[2]
        } else {
            self.camera.surface_height()
        };
        let line = ProjectLine::new(lat, lon, h, self.camera.project(lat, lon, h));
        if json {
            line.write_json(id, out);
        } else {
            line.write_text(id, out);
        }
    }

    fn header(&self, id: bool) -> String {
        output::project_header(id)
    }

    fn dashes(&self) -> &'static [usize] {
        &[13, 14, 9]
    }
}

/// Runs `project`.
pub fn run(args: Args) -> Result<(), CliError> {
    let mut points = Vec::new();
    if let (Some(lat), Some(lon)) = (args.lat, args.lon) {
        for (name, value) in [("LAT", lat), ("LON", lon), ("H", args.h.unwrap_or(0.0))] {
            if !value.is_finite() {
                return Err(CliError(format!(
                    "{name}: must be a finite number, got {value}"
                )));
            }
        }
        if !(-90.0..=90.0).contains(&lat) {
            return Err(CliError(format!("LAT: must be in [-90, 90], got {lat}")));
        }
        points.push(Values {
            v: [lat, lon, args.h.unwrap_or(0.0)],
            n: if args.h.is_some() { 3 } else { 2 },
        });
    }
    let (camera, _) = super::load_camera(&args.camera)?;
    let job = Project { camera };
    stream::run_job(&job, &args.camera, &points, args.json, &args.stream)
}
