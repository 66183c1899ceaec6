//! # shorefix-config
//!
//! The camera file (TOML; every key, its range and its error: `docs/camera-file.md`)
//! → [`shorefix_core::CameraConfig`].
//! Unknown keys are errors, `width`/`height` are integers, `cx`/`cy` are
//! required, ellipsoid names are case-insensitive and a name together with
//! `a`/`inv_f` is an error. Every error is one line naming the key
//! (`camera.fx: …`), and validation by [`shorefix_core::Camera::new`] follows
//! parsing, so a loaded camera is a valid camera.
//!
//! Feature `crs` (off by default; links the system PROJ through
//! `shorefix-geo`): the keys `crs` and `vertical` (top level, and in
//! `[pose]`), points as `{ x, y, z }` in that CRS and CIRN
//! `azimuth`/`tilt`/`swing` poses, converted when the file is read.
//! Without it the keys are still known and giving one is an error naming
//! the feature.

mod crs;
pub mod points;
mod uncertainty;
mod write;

pub use points::{parse_points, parse_points_in, Heights, Points};
pub use uncertainty::uncertainty;
pub use write::{to_toml, to_toml_as};

use std::fmt;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use shorefix_core::{
    Attitude, Camera, CameraConfig, ConfigError, ConfigErrorKind, Distortion, Ellipsoid, Geodetic,
    HeightRef, Lens, Normal, Pose, SurfaceConfig, SurfaceModel,
};

/// A camera file that could not be read, parsed or validated: one line.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError(pub String);

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for FileError {}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileT {
    /// The file's CRS (top level, before any table).
    crs: Option<String>,
    /// The vertical CRS of z for a horizontal-only `crs`.
    vertical: Option<String>,
    ellipsoid: Option<EllipsoidT>,
    datum: Option<DatumT>,
    camera: CameraT,
    pose: PoseT,
    surface: Option<SurfaceT>,
    #[allow(dead_code)] // read by `uncertainty()`; here so the table is a known key
    uncertainty: Option<uncertainty::UncertaintyT>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EllipsoidT {
    name: Option<String>,
    a: Option<f64>,
    inv_f: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraT {
    width: u32,
    height: u32,
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    skew: Option<f64>,
    distortion: Option<Vec<f64>>,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct DatumT {
    geoid_undulation: Option<f64>,
    geoid_grid: Option<String>,
    #[serde(default)]
    vertical: std::collections::BTreeMap<String, f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointT {
    lat: Option<f64>,
    lon: Option<f64>,
    h: Option<f64>,
    orthometric: Option<f64>,
    x: Option<f64>,
    y: Option<f64>,
    z: Option<f64>,
}

/// Where a point is: latitude and longitude (its height still to come from
/// `h` or `orthometric`), or the whole geodetic point from (x, y, z) in
/// the pose's CRS.
enum Place {
    LatLon(f64, f64),
    Grid(Geodetic),
}

impl Place {
    fn of(p: &PointT, field: &str, site: Option<&crs::Site>) -> Result<Place, FileError> {
        match (p.x, p.y, p.z) {
            (None, None, None) => {
                let lat = p.lat.ok_or_else(|| {
                    err(
                        &format!("{field}.lat"),
                        "missing (give lat, lon and h, or x, y and z in a crs)",
                    )
                })?;
                let lon = p
                    .lon
                    .ok_or_else(|| err(&format!("{field}.lon"), "missing"))?;
                Ok(Place::LatLon(lat, lon))
            }
            (Some(x), Some(y), Some(z)) => {
                if p.lat.is_some() || p.lon.is_some() || p.h.is_some() || p.orthometric.is_some() {
                    return Err(err(
                        &format!("{field}.x"),
                        "give x, y, z (in a crs) or lat, lon and a height, not both",
                    ));
                }
                let site = site.ok_or_else(|| {
                    err(
                        &format!("{field}.x"),
                        "x, y, z need crs (the CRS they are in; top level or in [pose])",
                    )
                })?;
                Ok(Place::Grid(site.geodetic(x, y, z, field)?))
            }
            (x, y, _) => {
                let missing = if x.is_none() {
                    "x"
                } else if y.is_none() {
                    "y"
                } else {
                    "z"
                };
                Err(err(
                    &format!("{field}.{missing}"),
                    "missing: a point in a crs needs x, y and z",
                ))
            }
        }
    }

    fn lat_lon(&self) -> (f64, f64) {
        match *self {
            Place::LatLon(lat, lon) => (lat, lon),
            Place::Grid(g) => (g.lat_deg, g.lon_deg),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseT {
    /// The CRS of the pose's points and azimuth, over the top-level `crs`.
    crs: Option<String>,
    /// The vertical CRS of z, over the top-level `vertical`.
    vertical: Option<String>,
    camera: PointT,
    target: Option<PointT>,
    yaw: Option<f64>,
    pitch: Option<f64>,
    roll: Option<f64>,
    azimuth: Option<f64>,
    tilt: Option<f64>,
    swing: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum ModelT {
    Ellipsoid,
    Plane,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum NormalT {
    Geodetic,
    Geocentric,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SurfaceT {
    model: Option<ModelT>,
    height: Option<f64>,
    level: Option<f64>,
    datum: Option<String>,
    normal: Option<NormalT>,
    refraction: Option<f64>,
}

fn err(field: &str, msg: impl fmt::Display) -> FileError {
    FileError(format!("{field}: {msg}"))
}

/// 1-based line of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text.get(..offset).map_or(0, |t| t.matches('\n').count()) + 1
}

/// Parses camera-file text into a configuration (not yet validated; see
/// [`load_str`] for both). A relative `datum.geoid_grid` is looked for from the
/// working directory; see [`parse_file`].
pub fn parse(text: &str) -> Result<CameraConfig, FileError> {
    parse_file(text, None).map(|p| p.config)
}

/// Parses camera-file text; a relative `datum.geoid_grid` is looked for in
/// `base` (the camera file's folder) first.
pub fn parse_file(text: &str, base: Option<&Path>) -> Result<Parsed, FileError> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(text, &e, ""))?;
    let file: FileT = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        toml_error(text, e.inner(), if path == "." { "" } else { &path })
    })?;
    convert(file, base)
}

pub(crate) fn toml_error(text: &str, e: &toml::de::Error, path: &str) -> FileError {
    let msg = e.message().trim().replace('\n', " ");
    let line = e
        .span()
        .map(|s| format!(" (line {})", line_of(text, s.start)))
        .unwrap_or_default();
    if path.is_empty() {
        FileError(format!("{msg}{line}"))
    } else {
        FileError(format!("{path}: {msg}{line}"))
    }
}

/// The geoid undulation a camera file used, and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Undulation {
    /// N, metres: the geoid's height above the ellipsoid at the camera.
    pub n_m: f64,
    /// The grid it was interpolated from (`datum.geoid_grid`), or `None` when
    /// given as `datum.geoid_undulation`.
    pub grid: Option<PathBuf>,
}

/// A parsed camera file: the configuration (all heights ellipsoidal) and the
/// undulation used to get there, if any.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed {
    /// The camera description, heights converted to ellipsoidal.
    pub config: CameraConfig,
    /// N, when the file gives one (`[datum]`).
    pub undulation: Option<Undulation>,
    /// The reference the surface height was given in: the datum of
    /// `[surface] level` (`datum`, default "geoid"), else ellipsoidal. Water
    /// levels on the command line (`lut --water-levels`) use the same.
    pub surface_reference: HeightRef,
    /// A default the file relied on that the user should hear of once (one
    /// line, no key prefix to strip): an explicit pose with neither
    /// `surface.height` nor `surface.level` but a geoid in `[datum]` puts
    /// the sea at level 0 above the geoid, and this says so with N.
    pub surface_note: Option<String>,
    /// How the file gave its heights and positions, for writing a camera
    /// back in the same form ([`to_toml_as`]).
    pub conventions: Conventions,
}

/// How a camera file gave what [`to_toml_as`] writes back: its CRS keys,
/// its `[datum]` table, the form of `pose.camera` and the datum of a
/// surface `level`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Conventions {
    /// The top-level `crs` and `vertical`, as written.
    pub crs: Option<String>,
    /// The top-level `vertical`.
    pub vertical: Option<String>,
    /// `pose.crs`, as written.
    pub pose_crs: Option<String>,
    /// `pose.vertical`.
    pub pose_vertical: Option<String>,
    /// `[datum]`, as written.
    pub datum: Option<DatumKeys>,
    /// How `pose.camera` was given.
    pub camera: PointForm,
    /// How the pose's attitude was given.
    pub attitude: AttitudeForm,
    /// The datum of `surface.level` (`"geoid"` when it was left out), None
    /// when the surface was given as `height` or not at all.
    pub surface_datum: Option<String>,
}

/// The keys of a `[datum]` table.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DatumKeys {
    /// `geoid_undulation`, metres.
    pub geoid_undulation: Option<f64>,
    /// `geoid_grid`, as written (a relative name is looked for from the
    /// camera file's folder).
    pub geoid_grid: Option<String>,
    /// `vertical`: each named datum's zero above the geoid, metres.
    pub vertical: std::collections::BTreeMap<String, f64>,
}

/// The form a point was given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PointForm {
    /// `{ lat, lon, h }`.
    #[default]
    Ellipsoidal,
    /// `{ lat, lon, orthometric }`: H above the geoid of `[datum]`.
    Orthometric,
    /// `{ x, y, z }` in the pose's CRS.
    Grid,
}

/// The form the pose's attitude was given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AttitudeForm {
    /// `yaw`, `pitch`, `roll`, or a two-point `target` (written back as
    /// yaw, pitch, roll).
    #[default]
    YawPitchRoll,
    /// CIRN `azimuth`, `tilt`, `swing` against the grid north of the pose's
    /// CRS.
    Cirn,
}

/// The site's vertical references from `[datum]` (conversions:
/// `shorefix_core::datum`).
struct Datums {
    n: Option<Undulation>,
    vertical: std::collections::BTreeMap<String, f64>,
}

impl Datums {
    fn resolve(
        d: Option<DatumT>,
        (cam_lat, cam_lon): (f64, f64),
        base: Option<&Path>,
    ) -> Result<Self, FileError> {
        let Some(d) = d else {
            return Ok(Self {
                n: None,
                vertical: Default::default(),
            });
        };
        let n = match (d.geoid_undulation, d.geoid_grid) {
            (Some(_), Some(_)) => {
                return Err(err(
                    "datum.geoid_grid",
                    "give geoid_undulation or geoid_grid, not both",
                ))
            }
            (Some(n), None) => {
                if !n.is_finite() {
                    return Err(err("datum.geoid_undulation", "must be a finite number"));
                }
                Some(Undulation { n_m: n, grid: None })
            }
            (None, Some(name)) => {
                let grid = shorefix_geoid::Grid::find(&name, base)
                    .map_err(|e| err("datum.geoid_grid", e))?;
                let n = grid
                    .undulation(cam_lat, cam_lon)
                    .map_err(|e| err("datum.geoid_grid", e))?;
                Some(Undulation {
                    n_m: n,
                    grid: Some(grid.path().to_path_buf()),
                })
            }
            (None, None) => None,
        };
        if let Some((name, _)) = d.vertical.iter().find(|(_, z)| !z.is_finite()) {
            return Err(err(
                &format!("datum.vertical.{name}"),
                "must be a finite number",
            ));
        }
        Ok(Self {
            n,
            vertical: d.vertical,
        })
    }

    fn undulation(&self, field: &str) -> Result<f64, FileError> {
        self.n.as_ref().map(|u| u.n_m).ok_or_else(|| {
            err(
                field,
                "needs the geoid undulation: set datum.geoid_undulation or datum.geoid_grid",
            )
        })
    }

    /// A point: from (x, y, z) in the pose's CRS, or from lat, lon and its
    /// ellipsoidal height from `h` or `orthometric` (exactly one).
    fn point(
        &self,
        p: &PointT,
        field: &str,
        site: Option<&crs::Site>,
    ) -> Result<Geodetic, FileError> {
        let (lat, lon) = match Place::of(p, field, site)? {
            Place::Grid(g) => return Ok(g),
            Place::LatLon(lat, lon) => (lat, lon),
        };
        let h = match (p.h, p.orthometric) {
            (Some(h), None) => h,
            (None, Some(big_h)) => HeightRef::Orthometric
                .to_ellipsoidal(big_h, self.undulation(&format!("{field}.orthometric"))?),
            (Some(_), Some(_)) => {
                return Err(err(
                    &format!("{field}.h"),
                    "give h (ellipsoidal) or orthometric, not both",
                ))
            }
            (None, None) => {
                return Err(err(
                    &format!("{field}.h"),
                    "missing (h ellipsoidal, or orthometric)",
                ))
            }
        };
        Ok(Geodetic::new(lat, lon, h))
    }

    /// The reference of a named vertical datum: "ellipsoid", "geoid", or a
    /// name in `datum.vertical`.
    fn reference(&self, name: &str) -> Result<HeightRef, FileError> {
        match name {
            "ellipsoid" => Ok(HeightRef::Ellipsoidal),
            "geoid" => Ok(HeightRef::Orthometric),
            _ => match self.vertical.get(name) {
                Some(&offset_m) => Ok(HeightRef::AboveDatum { offset_m }),
                None => {
                    let known: Vec<&str> = ["ellipsoid", "geoid"]
                        .into_iter()
                        .chain(self.vertical.keys().map(String::as_str))
                        .collect();
                    Err(err(
                        "surface.datum",
                        format!("unknown datum {name:?} (known: {})", known.join(", ")),
                    ))
                }
            },
        }
    }
}

fn convert(f: FileT, base: Option<&Path>) -> Result<Parsed, FileError> {
    let ellipsoid = match f.ellipsoid {
        None => Ellipsoid::WGS84,
        Some(EllipsoidT {
            name: Some(name),
            a,
            inv_f,
        }) => {
            if a.is_some() || inv_f.is_some() {
                return Err(err(
                    "ellipsoid.name",
                    "give a name or a and inv_f, not both",
                ));
            }
            match name.to_ascii_uppercase().as_str() {
                "WGS84" => Ellipsoid::WGS84,
                "GRS80" => Ellipsoid::GRS80,
                _ => {
                    return Err(err(
                        "ellipsoid.name",
                        format!("unknown ellipsoid {name:?} (WGS84 or GRS80, or give a and inv_f)"),
                    ))
                }
            }
        }
        Some(EllipsoidT {
            name: None,
            a: Some(a),
            inv_f: Some(inv_f),
        }) => Ellipsoid::new(a, inv_f).map_err(|e| FileError(e.to_string()))?,
        Some(EllipsoidT { name: None, a, .. }) => {
            return Err(err(
                if a.is_none() {
                    "ellipsoid.a"
                } else {
                    "ellipsoid.inv_f"
                },
                "missing (give both a and inv_f, or a name)",
            ));
        }
    };
    let site = crs::Site::new(
        &crs::Keys {
            crs: f.crs.as_deref(),
            vertical: f.vertical.as_deref(),
            pose_crs: f.pose.crs.as_deref(),
            pose_vertical: f.pose.vertical.as_deref(),
        },
        &ellipsoid,
    )?;
    let site = site.as_ref();
    let camera_place = Place::of(&f.pose.camera, "pose.camera", site)?;
    let mut conventions = Conventions {
        crs: f.crs.clone(),
        vertical: f.vertical.clone(),
        pose_crs: f.pose.crs.clone(),
        pose_vertical: f.pose.vertical.clone(),
        datum: f.datum.clone().map(|d| DatumKeys {
            geoid_undulation: d.geoid_undulation,
            geoid_grid: d.geoid_grid,
            vertical: d.vertical,
        }),
        camera: match (&camera_place, f.pose.camera.orthometric) {
            (Place::Grid(_), _) => PointForm::Grid,
            (Place::LatLon(..), Some(_)) => PointForm::Orthometric,
            (Place::LatLon(..), None) => PointForm::Ellipsoidal,
        },
        attitude: AttitudeForm::YawPitchRoll,
        surface_datum: None,
    };
    let datums = Datums::resolve(f.datum, camera_place.lat_lon(), base)?;
    let c = f.camera;
    let distortion = match c.distortion {
        None => Distortion::NONE,
        Some(k) => Distortion::from_slice(&k).ok_or_else(|| {
            err(
                "camera.distortion",
                format!(
                    "at most 8 coefficients (k1 k2 p1 p2 k3 k4 k5 k6), got {}",
                    k.len()
                ),
            )
        })?,
    };
    let lens = Lens {
        width: c.width,
        height: c.height,
        fx: c.fx,
        fy: c.fy,
        cx: c.cx,
        cy: c.cy,
        skew: c.skew.unwrap_or(0.0),
        distortion,
    };
    let p = f.pose;
    let camera = datums.point(&p.camera, "pose.camera", site)?;
    let roll_deg = p.roll.unwrap_or(0.0);
    let cirn = p.azimuth.is_some() || p.tilt.is_some() || p.swing.is_some();
    let attitude = match (&p.target, p.yaw, p.pitch) {
        _ if cirn => {
            conventions.attitude = AttitudeForm::Cirn;
            cirn_attitude(&p, camera, site)?
        }
        (Some(t), None, None) => Attitude::TwoPoint {
            target: datums.point(t, "pose.target", site)?,
            roll_deg,
        },
        (None, Some(yaw_deg), Some(pitch_deg)) => Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        },
        (Some(_), _, _) => {
            return Err(err(
                "pose.target",
                "give either target (two-point) or yaw and pitch (explicit), not both",
            ))
        }
        (None, None, _) => {
            return Err(err(
                "pose.yaw",
                "missing: give target (two-point) or yaw and pitch (explicit)",
            ))
        }
        (None, Some(_), None) => {
            return Err(err(
                "pose.pitch",
                "missing: an explicit pose needs yaw and pitch",
            ))
        }
    };
    let s = f.surface.unwrap_or(SurfaceT {
        model: None,
        height: None,
        level: None,
        datum: None,
        normal: None,
        refraction: None,
    });
    let mut surface_reference = HeightRef::Ellipsoidal;
    let height_m = match (s.height, s.level, s.datum.as_deref()) {
        (Some(_), Some(_), _) => {
            return Err(err(
                "surface.level",
                "give height (ellipsoidal) or level (above a datum), not both",
            ))
        }
        (Some(_), None, Some(_)) => {
            return Err(err(
                "surface.datum",
                "a datum goes with level, not with height (ellipsoidal)",
            ))
        }
        (h, None, None) => h,
        (None, None, Some(_)) => {
            return Err(err(
                "surface.level",
                "missing: surface.datum names the datum of a level",
            ))
        }
        (None, Some(level), datum) => {
            conventions.surface_datum = Some(datum.unwrap_or("geoid").to_owned());
            let reference = datums.reference(datum.unwrap_or("geoid"))?;
            surface_reference = reference;
            let n = if reference.needs_undulation() {
                datums.undulation("surface.level")?
            } else {
                0.0
            };
            Some(reference.to_ellipsoidal(level, n))
        }
    };
    let (height_m, surface_note) = match (height_m, &attitude) {
        (None, Attitude::Explicit { .. }) => {
            let n_m = sea_at_the_geoid(&datums)?;
            surface_reference = HeightRef::Orthometric;
            let note =
                format!("surface.level not given: the sea at 0 m above the geoid (N = {n_m:.4} m)");
            (
                Some(HeightRef::Orthometric.to_ellipsoidal(0.0, n_m)),
                Some(note),
            )
        }
        (h, _) => (h, None),
    };
    let surface = SurfaceConfig {
        model: match s.model {
            Some(ModelT::Plane) => SurfaceModel::Plane,
            _ => SurfaceModel::Ellipsoid,
        },
        height_m,
        normal: match s.normal {
            Some(NormalT::Geocentric) => Normal::Geocentric,
            _ => Normal::Geodetic,
        },
        refraction: s.refraction.unwrap_or(0.0),
    };
    Ok(Parsed {
        config: CameraConfig {
            ellipsoid,
            lens,
            pose: Pose { camera, attitude },
            surface,
        },
        undulation: datums.n,
        surface_reference,
        surface_note,
        conventions,
    })
}

/// A CIRN pose (`azimuth`, `tilt`, `swing` against the grid north of
/// the pose's CRS) as the explicit pose yaw = azimuth + γ, pitch = tilt − 90°,
/// roll = −swing, γ the meridian convergence at the camera.
fn cirn_attitude(
    p: &PoseT,
    camera: Geodetic,
    site: Option<&crs::Site>,
) -> Result<Attitude, FileError> {
    if p.target.is_some() || p.yaw.is_some() || p.pitch.is_some() || p.roll.is_some() {
        return Err(err(
            "pose.azimuth",
            "give azimuth, tilt, swing (CIRN) or yaw, pitch, roll or a target, not both",
        ));
    }
    let site = site.ok_or_else(|| {
        err(
            "pose.azimuth",
            "azimuth, tilt and swing are against a CRS's grid north: they need crs (top level or in [pose])",
        )
    })?;
    let azimuth = p.azimuth.ok_or_else(|| {
        err(
            "pose.azimuth",
            "missing: a CIRN pose needs azimuth and tilt",
        )
    })?;
    let tilt = p
        .tilt
        .ok_or_else(|| err("pose.tilt", "missing: a CIRN pose needs azimuth and tilt"))?;
    let [yaw_deg, pitch_deg, roll_deg] =
        site.yaw_pitch_roll(camera, azimuth, tilt, p.swing.unwrap_or(0.0))?;
    Ok(Attitude::Explicit {
        yaw_deg,
        pitch_deg,
        roll_deg,
    })
}

/// N (metres) for an explicit pose given no sea height: the sea is then the
/// geoid's level 0, which needs `[datum]` to give the geoid
/// (`geoid_undulation` or `geoid_grid`). Without it the sea's height is
/// unknown, and the error is the core's (`surface.height: missing: …`):
/// 0 m ellipsoidal would be N (30 m at Gdynia) off the sea.
fn sea_at_the_geoid(datums: &Datums) -> Result<f64, FileError> {
    datums.n.as_ref().map(|u| u.n_m).ok_or_else(|| {
        FileError(
            ConfigError {
                field: "surface.height",
                kind: ConfigErrorKind::ExplicitPoseNeedsSurfaceHeight,
            }
            .to_string(),
        )
    })
}

/// Parses and validates camera-file text.
pub fn load_str(text: &str) -> Result<Camera, FileError> {
    let config = parse(text)?;
    Camera::new(&config).map_err(|e| FileError(e.to_string()))
}

/// A camera file read from disk: the validated camera and the file's text
/// (which lookup maps embed). Errors start with the path.
pub fn load(path: &Path) -> Result<(Camera, String), FileError> {
    load_with_undulation(path).map(|(c, t, _)| (c, t))
}

/// [`load`], also returning the geoid undulation the file used, if any.
pub fn load_with_undulation(
    path: &Path,
) -> Result<(Camera, String, Option<Undulation>), FileError> {
    load_parsed(path).map(|(c, t, p)| (c, t, p.undulation))
}

/// [`load`], also returning the whole parse: undulation and the surface
/// height's reference.
pub fn load_parsed(path: &Path) -> Result<(Camera, String, Parsed), FileError> {
    let in_file = |e: FileError| FileError(format!("{}: {e}", path.display()));
    // Capped (shorefix_io::CAMERA_FILE_CAP), so a pipe or a device such as
    // /dev/zero is an error rather than the end of the memory.
    let text = shorefix_io::read_text_capped(path, shorefix_io::CAMERA_FILE_CAP, "camera file")
        .map_err(|e| FileError(e.0))?;
    let parsed = parse_file(&text, path.parent()).map_err(in_file)?;
    let camera = Camera::new(&parsed.config).map_err(|e| in_file(FileError(e.to_string())))?;
    Ok((camera, text, parsed))
}

#[cfg(test)]
mod tests {
    use super::*;

    const GDYNIA: &str = r#"
[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2200.0
cx = 959.5
cy = 539.5
distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]

[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
"#;

    fn with(extra: &str) -> Result<Camera, FileError> {
        load_str(&GDYNIA.replace("[pose]", &format!("{extra}\n[pose]")))
    }

    #[test]
    fn spec_example_loads() {
        let cam = load_str(GDYNIA).expect("valid");
        assert_eq!(cam.surface_height(), 31.4);
        assert_eq!(cam.lens().distortion.0[0], -0.12);
    }

    #[test]
    fn unknown_keys_are_named() {
        let e = with("focal = 3").expect_err("rejected").0;
        assert!(e.contains("focal"), "{e}");
        let e = load_str(&GDYNIA.replace("[pose]", "[pose]\nyawn = 3"))
            .expect_err("rejected")
            .0;
        assert!(e.contains("yawn"), "{e}");
        let e = load_str(&format!("{GDYNIA}\n[surface]\nhieght = 3\n"))
            .expect_err("rejected")
            .0;
        assert!(e.contains("hieght"), "{e}");
    }

    #[test]
    fn width_must_be_an_integer_and_cx_is_required() {
        let e = load_str(&GDYNIA.replace("width = 1920", "width = 1920.0"))
            .expect_err("rejected")
            .0;
        assert!(e.starts_with("camera.width"), "{e}");
        let e = load_str(&GDYNIA.replace("cx = 959.5\n", ""))
            .expect_err("rejected")
            .0;
        assert!(e.contains("cx"), "{e}");
    }

    #[test]
    fn ellipsoid_names() {
        let t = format!("[ellipsoid]\nname = \"grs80\"\n{GDYNIA}");
        assert_eq!(
            load_str(&t).expect("grs80").ellipsoid().inv_f(),
            298.257_222_101
        );
        let t = format!("[ellipsoid]\nname = \"WGS84\"\na = 6378137.0\ninv_f = 298.0\n{GDYNIA}");
        assert!(load_str(&t)
            .expect_err("rejected")
            .0
            .starts_with("ellipsoid.name"));
        let t = format!("[ellipsoid]\nname = \"Clarke\"\n{GDYNIA}");
        assert!(load_str(&t)
            .expect_err("rejected")
            .0
            .starts_with("ellipsoid.name"));
        let t = format!("[ellipsoid]\na = 6377397.155\ninv_f = 299.1528128\n{GDYNIA}");
        assert_eq!(load_str(&t).expect("custom").ellipsoid().a(), 6_377_397.155);
    }

    #[test]
    fn pose_forms() {
        let explicit = GDYNIA.replace(
            "target = { lat = 54.5420, lon = 18.5900, h = 31.4 }",
            "yaw = 63.0\npitch = -1.2",
        );
        assert!(
            load_str(&explicit).is_err(),
            "an explicit pose needs surface.height"
        );
        let explicit = format!("{explicit}\n[surface]\nheight = 0.0\n");
        assert!(load_str(&explicit).is_ok());
        let both = GDYNIA.replace("[pose]", "[pose]\nyaw = 3.0\npitch = -1.0");
        assert!(load_str(&both)
            .expect_err("rejected")
            .0
            .starts_with("pose.target"));
        let no_pitch = explicit.replace("pitch = -1.2", "");
        assert!(load_str(&no_pitch)
            .expect_err("rejected")
            .0
            .starts_with("pose.pitch"));
    }

    #[test]
    fn validation_errors_name_the_field() {
        let e = load_str(&GDYNIA.replace("fx = 2200.0", "fx = -1.0"))
            .expect_err("rejected")
            .0;
        assert!(e.starts_with("camera.fx"), "{e}");
        let e = load_str(&format!("{GDYNIA}\n[surface]\nrefraction = 1.2\n"))
            .expect_err("rejected")
            .0;
        assert!(e.starts_with("surface.refraction"), "{e}");
        let e = load_str(&GDYNIA.replace(
            "distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]",
            "distortion = [1,2,3,4,5,6,7,8,9]",
        ))
        .expect_err("rejected")
        .0;
        assert!(e.starts_with("camera.distortion"), "{e}");
        let e = load_str(&format!("{GDYNIA}\n[surface]\nmodel = \"sphere\"\n"))
            .expect_err("rejected")
            .0;
        assert!(e.starts_with("surface.model"), "{e}");
    }

    #[test]
    fn errors_are_one_line() {
        for bad in [
            "[camera",
            "x = ",
            &GDYNIA.replace("width = 1920", "width = \"wide\""),
        ] {
            let e = load_str(bad).expect_err("rejected").0;
            assert!(!e.contains('\n'), "{e}");
        }
    }
}
