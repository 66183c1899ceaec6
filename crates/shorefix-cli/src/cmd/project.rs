//! `shorefix project CAMERA.toml LAT LON [H]`, or the points of `--input`;
//! with `--crs`, `X Y [Z]` in that CRS.

use std::path::PathBuf;

use shorefix_core::Camera;
use shorefix_geo::Crs;

use crate::crs::{self, CrsArgs, Pool};
use crate::output::{self, ProjectLine};
use crate::stream::{self, Job, Values};
use crate::CliError;

/// Arguments of `project`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// Geodetic latitude, degrees (south negative); with --crs: x, the
    /// CRS's first (east) coordinate.
    #[arg(
        required_unless_present = "input",
        conflicts_with = "input",
        value_name = "LAT|X"
    )]
    pub lat: Option<f64>,
    /// Longitude, degrees (west negative); with --crs: y, its second
    /// (north) coordinate.
    #[arg(required_unless_present = "input", value_name = "LON|Y")]
    pub lon: Option<f64>,
    /// Ellipsoidal height, metres; with --crs: z, the CRS's height; default:
    /// the camera's water surface.
    #[arg(value_name = "H|Z")]
    pub h: Option<f64>,
    /// One JSON object per line instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Points from a file or a pipe, and where results go.
    #[command(flatten)]
    pub stream: stream::StreamArgs,
    /// Points as x, y, z in a CRS.
    #[command(flatten)]
    pub crs: CrsArgs,
}

/// `project` of one point; a left-out height is the water surface's.
struct Project {
    camera: Camera,
    crs: Option<Pool>,
}

impl Project {
    /// The point's latitude, longitude, ellipsoidal height, and with a CRS
    /// its (x, y, z), z the water surface's when left out.
    fn geodetic(
        &self,
        crs: Option<&Crs>,
        p: &Values,
    ) -> Result<([f64; 3], Option<[f64; 3]>), String> {
        let surface = self.camera.surface_height();
        let Some(crs) = crs else {
            let h = if p.n > 2 { p.v[2] } else { surface };
            return Ok(([p.v[0], p.v[1], h], None));
        };
        let (x, y) = (p.v[0], p.v[1]);
        if p.n > 2 {
            let g = crs::to_geodetic(crs, x, y, p.v[2]).map_err(|e| format!("x, y, z: {e}"))?;
            return Ok((g, Some([x, y, p.v[2]])));
        }
        // x, y alone: its latitude and longitude (z plays no part in them),
        // then the water surface's z there.
        let [lat, lon, _] = crs::to_geodetic(crs, x, y, 0.0).map_err(|e| format!("x, y: {e}"))?;
        let [_, _, z] = crs::from_geodetic(crs, lat, lon, surface)
            .map_err(|e| format!("x, y: the water surface's z: {e}"))?;
        Ok(([lat, lon, surface], Some([x, y, z])))
    }
}

impl Job for Project {
    fn columns(&self) -> &'static [&'static str] {
        if self.crs.is_some() {
            &["x", "y", "z"]
        } else {
            &["lat", "lon", "h"]
        }
    }

    fn optional(&self) -> usize {
        1
    }

    fn check(&self, p: &Values) -> Result<(), (usize, String)> {
        if self.crs.is_none() && !(-90.0..=90.0).contains(&p.v[0]) {
            return Err((0, format!("must be in [-90, 90], got {}", p.v[0])));
        }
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
        let ([lat, lon, h], xyz) = self.geodetic(crs, p)?;
        let mut line = ProjectLine::new(lat, lon, h, self.camera.project(lat, lon, h));
        if let (Some(xyz), Some(pool)) = (xyz, &self.crs) {
            line = line.with_xyz(xyz, pool.xy_decimals());
        }
        if json {
            line.write_json(id, out);
        } else {
            line.write_text(id, out);
        }
        Ok(())
    }

    fn header(&self, id: bool) -> String {
        output::project_header(self.crs.is_some(), id)
    }

    fn dashes(&self) -> &'static [usize] {
        if self.crs.is_some() {
            &[14, 14, 9]
        } else {
            &[13, 14, 9]
        }
    }
}

/// Runs `project`.
pub fn run(args: Args) -> Result<(), CliError> {
    let mut points = Vec::new();
    let names = if args.crs.crs.is_some() {
        ["X", "Y", "Z"]
    } else {
        ["LAT", "LON", "H"]
    };
    if let (Some(lat), Some(lon)) = (args.lat, args.lon) {
        for (name, value) in names.iter().zip([lat, lon, args.h.unwrap_or(0.0)]) {
            if !value.is_finite() {
                return Err(CliError(format!(
                    "{name}: must be a finite number, got {value}"
                )));
            }
        }
        if args.crs.crs.is_none() && !(-90.0..=90.0).contains(&lat) {
            return Err(CliError(format!("LAT: must be in [-90, 90], got {lat}")));
        }
        points.push(Values {
            v: [lat, lon, args.h.unwrap_or(0.0)],
            n: if args.h.is_some() { 3 } else { 2 },
        });
    }
    let (camera, _) = super::load_camera(&args.camera)?;
    let crs = Pool::new(&args.crs, &camera)?;
    let job = Project { camera, crs };
    stream::run_job(&job, &args.camera, &points, args.json, &args.stream)
}
