//! Writing a camera file from a configuration: what `shorefix
//! calibrate` saves. [`to_toml`] writes every height ellipsoidal (`h`), the
//! surface height explicitly, numbers in Rust's shortest round-trip form, so
//! [`crate::parse`] of the text gives the same configuration back bit for bit.
//! [`to_toml_as`] writes in the conventions the input file was given in
//! ([`Conventions`]): its `crs` keys, its `[datum]`, the camera as `{ x, y, z }`
//! or with an `orthometric` height, a CIRN pose as `azimuth`, `tilt`,
//! `swing`, the surface as a `level` above its datum.

use std::fmt::Write as _;

use shorefix_core::{
    Attitude, CameraConfig, Ellipsoid, Geodetic, HeightRef, Normal, Sigmas, SurfaceModel,
};

use crate::{crs, err, AttitudeForm, Conventions, FileError, PointForm, Undulation};

/// The camera position and the surface as [`to_toml_as`] writes them.
struct As<'a> {
    conv: &'a Conventions,
    /// `orthometric = H` or `{ x, y, z }` in place of h.
    camera: Camera,
    /// CIRN `azimuth`, `tilt`, `swing` (degrees) in place of yaw, pitch,
    /// roll.
    cirn: Option<[f64; 3]>,
    /// `level = L` in place of `height`.
    level: Option<f64>,
}

enum Camera {
    Ellipsoidal,
    Orthometric(f64),
    Grid([f64; 3]),
}

/// TOML's quoted form of a string.
fn quoted(text: &str) -> String {
    toml::Value::String(text.to_owned()).to_string()
}

/// f64 as TOML: shortest round-trip digits, always with a decimal point or an
/// exponent so TOML reads a float.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || !x.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

/// The camera file for `config`, with a leading `# comment` block (each line
/// of `comment` prefixed with `# `) and, when given, an `[uncertainty]` table.
#[must_use]
pub fn to_toml(config: &CameraConfig, uncertainty: Option<&Sigmas>, comment: &str) -> String {
    render(config, uncertainty, comment, None)
}

/// [`to_toml`] in the conventions `conv` of the file the configuration came
/// from: its `crs`, `vertical` (top level and in `[pose]`) and `[datum]`
/// kept, `pose.camera` as `{ x, y, z }` in the pose's CRS or with an
/// `orthometric` height when it was given so, an explicit attitude as CIRN
/// `azimuth` = yaw − γ, `tilt` = pitch + 90°, `swing` = −roll (degrees, γ the
/// meridian convergence of the pose's CRS at the camera) when the pose was
/// given so, and the surface as a `level` above the datum it was given in. N is that of `[datum]` at the (new)
/// camera, as reading the file takes it: `geoid_undulation`, or the grid
/// `undulation` was read from. A file that loads gives back the
/// configuration to within the CRS's and the grid's rounding (below a
/// micrometre).
pub fn to_toml_as(
    config: &CameraConfig,
    uncertainty: Option<&Sigmas>,
    comment: &str,
    conv: &Conventions,
    undulation: Option<&Undulation>,
) -> Result<String, FileError> {
    let camera = config.pose.camera;
    let n = || -> Result<f64, FileError> {
        let d = conv.datum.as_ref();
        if let Some(n) = d.and_then(|d| d.geoid_undulation) {
            return Ok(n);
        }
        let path = undulation.and_then(|u| u.grid.as_deref()).ok_or_else(|| {
            err(
                "datum",
                "no geoid undulation to write heights above the geoid",
            )
        })?;
        let grid = shorefix_geoid::Grid::open(path).map_err(|e| err("datum.geoid_grid", e))?;
        grid.undulation(camera.lat_deg, camera.lon_deg)
            .map_err(|e| err("datum.geoid_grid", e))
    };
    // The pose's CRS, made when a grid camera or a CIRN pose needs it.
    let site = |field: &str, what: &str| -> Result<crs::Site, FileError> {
        let keys = crs::Keys {
            crs: conv.crs.as_deref(),
            vertical: conv.vertical.as_deref(),
            pose_crs: conv.pose_crs.as_deref(),
            pose_vertical: conv.pose_vertical.as_deref(),
        };
        crs::Site::new(&keys, &config.ellipsoid)?
            .ok_or_else(|| err(field, format!("{what} without a crs")))
    };
    let camera_at = Geodetic::new(camera.lat_deg, camera.lon_deg, camera.h_m);
    let camera_as = match conv.camera {
        PointForm::Ellipsoidal => Camera::Ellipsoidal,
        PointForm::Orthometric => Camera::Orthometric(camera.h_m - n()?),
        PointForm::Grid => {
            Camera::Grid(site("pose.camera", "x, y, z")?.grid(camera_at, "pose.camera")?)
        }
    };
    let cirn = match (conv.attitude, config.pose.attitude) {
        (
            AttitudeForm::Cirn,
            Attitude::Explicit {
                yaw_deg,
                pitch_deg,
                roll_deg,
            },
        ) => Some(
            site("pose.azimuth", "azimuth, tilt, swing")?
                .cirn(camera_at, yaw_deg, pitch_deg, roll_deg)?,
        ),
        _ => None,
    };
    let level = match (&conv.surface_datum, config.surface.height_m) {
        (Some(name), Some(h)) => {
            let reference = match name.as_str() {
                "ellipsoid" => HeightRef::Ellipsoidal,
                "geoid" => HeightRef::Orthometric,
                other => HeightRef::AboveDatum {
                    offset_m: conv
                        .datum
                        .as_ref()
                        .and_then(|d| d.vertical.get(other).copied())
                        .ok_or_else(|| err("surface.datum", format!("unknown datum {other:?}")))?,
                },
            };
            let n = if reference.needs_undulation() {
                n()?
            } else {
                0.0
            };
            Some(reference.from_ellipsoidal(h, n))
        }
        _ => None,
    };
    Ok(render(
        config,
        uncertainty,
        comment,
        Some(&As {
            conv,
            camera: camera_as,
            cirn,
            level,
        }),
    ))
}

fn render(
    config: &CameraConfig,
    uncertainty: Option<&Sigmas>,
    comment: &str,
    as_given: Option<&As<'_>>,
) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    if !comment.is_empty() {
        s.push('\n');
    }
    let conv = as_given.map(|a| a.conv);
    let mut top = false;
    for (key, value) in [
        ("crs", conv.and_then(|c| c.crs.as_deref())),
        ("vertical", conv.and_then(|c| c.vertical.as_deref())),
    ] {
        if let Some(v) = value {
            let _ = writeln!(s, "{key} = {}", quoted(v));
            top = true;
        }
    }
    if top {
        s.push('\n');
    }
    let e = config.ellipsoid;
    if e == Ellipsoid::WGS84 {
        s.push_str("[ellipsoid]\nname = \"WGS84\"\n\n");
    } else if e == Ellipsoid::GRS80 {
        s.push_str("[ellipsoid]\nname = \"GRS80\"\n\n");
    } else {
        let _ = writeln!(
            s,
            "[ellipsoid]\na = {}\ninv_f = {}\n",
            num(e.a()),
            num(e.inv_f())
        );
    }
    let l = config.lens;
    let _ = writeln!(
        s,
        "[camera]\nwidth = {}\nheight = {}\nfx = {}\nfy = {}\ncx = {}\ncy = {}\nskew = {}",
        l.width,
        l.height,
        num(l.fx),
        num(l.fy),
        num(l.cx),
        num(l.cy),
        num(l.skew)
    );
    // Trailing zero coefficients are left out (OpenCV zero-pads).
    let k = l.distortion.0;
    let used = k.iter().rposition(|&c| c != 0.0).map_or(0, |i| i + 1);
    let list: Vec<String> = k.iter().take(used).map(|&c| num(c)).collect();
    let _ = writeln!(s, "distortion = [{}]\n", list.join(", "));
    if let Some(d) = conv.and_then(|c| c.datum.as_ref()) {
        s.push_str("[datum]\n");
        if let Some(n) = d.geoid_undulation {
            let _ = writeln!(s, "geoid_undulation = {}", num(n));
        }
        if let Some(g) = &d.geoid_grid {
            let _ = writeln!(s, "geoid_grid = {}", quoted(g));
        }
        if !d.vertical.is_empty() {
            let list: Vec<String> = d
                .vertical
                .iter()
                .map(|(k, v)| format!("{} = {}", quoted(k), num(*v)))
                .collect();
            let _ = writeln!(s, "vertical = {{ {} }}", list.join(", "));
        }
        s.push('\n');
    }
    let p = config.pose;
    let c = p.camera;
    s.push_str("[pose]\n");
    for (key, value) in [
        ("crs", conv.and_then(|c| c.pose_crs.as_deref())),
        ("vertical", conv.and_then(|c| c.pose_vertical.as_deref())),
    ] {
        if let Some(v) = value {
            let _ = writeln!(s, "{key} = {}", quoted(v));
        }
    }
    let _ = match as_given.map(|a| &a.camera) {
        Some(Camera::Grid([x, y, z])) => writeln!(
            s,
            "camera = {{ x = {}, y = {}, z = {} }}",
            num(*x),
            num(*y),
            num(*z)
        ),
        Some(Camera::Orthometric(big_h)) => writeln!(
            s,
            "camera = {{ lat = {}, lon = {}, orthometric = {} }}",
            num(c.lat_deg),
            num(c.lon_deg),
            num(*big_h)
        ),
        _ => writeln!(
            s,
            "camera = {{ lat = {}, lon = {}, h = {} }}",
            num(c.lat_deg),
            num(c.lon_deg),
            num(c.h_m)
        ),
    };
    match (p.attitude, as_given.and_then(|a| a.cirn)) {
        (_, Some([azimuth, tilt, swing])) => {
            let _ = writeln!(
                s,
                "azimuth = {}\ntilt = {}\nswing = {}\n",
                num(azimuth),
                num(tilt),
                num(swing)
            );
        }
        (
            Attitude::Explicit {
                yaw_deg,
                pitch_deg,
                roll_deg,
            },
            None,
        ) => {
            let _ = writeln!(
                s,
                "yaw = {}\npitch = {}\nroll = {}\n",
                num(yaw_deg),
                num(pitch_deg),
                num(roll_deg)
            );
        }
        (Attitude::TwoPoint { target, roll_deg }, None) => {
            let _ = writeln!(
                s,
                "target = {{ lat = {}, lon = {}, h = {} }}\nroll = {}\n",
                num(target.lat_deg),
                num(target.lon_deg),
                num(target.h_m),
                num(roll_deg)
            );
        }
    }
    let sf = config.surface;
    s.push_str("[surface]\n");
    let _ = writeln!(
        s,
        "model = \"{}\"",
        match sf.model {
            SurfaceModel::Ellipsoid => "ellipsoid",
            SurfaceModel::Plane => "plane",
        }
    );
    match (
        as_given.and_then(|a| a.level),
        conv.and_then(|c| c.surface_datum.as_deref()),
    ) {
        (Some(level), Some(datum)) => {
            let _ = writeln!(s, "level = {}\ndatum = {}", num(level), quoted(datum));
        }
        _ => {
            if let Some(h) = sf.height_m {
                let _ = writeln!(s, "height = {}", num(h));
            }
        }
    }
    let _ = writeln!(
        s,
        "normal = \"{}\"\nrefraction = {}",
        match sf.normal {
            Normal::Geodetic => "geodetic",
            Normal::Geocentric => "geocentric",
        },
        num(sf.refraction)
    );
    if let Some(u) = uncertainty {
        let _ = write!(
            s,
            "\n[uncertainty]\nsigma_px = {}\nsigma_yaw = {}\nsigma_pitch = {}\nsigma_roll = {}\nsigma_camera_h = {}\nsigma_water = {}\n",
            num(u.px),
            num(u.yaw_deg),
            num(u.pitch_deg),
            num(u.roll_deg),
            num(u.camera_h_m),
            num(u.water_m)
        );
    }
    s
}
