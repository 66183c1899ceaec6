//! The resolved camera a map records (`shorefix.resolved`): every number
//! the map's camera is built from once the camera file's datums are
//! resolved, so that opening a map never reads a geoid grid, PROJ's data
//! or anything in the working directory (`docs/map.md`).
//!
//! The attribute is UTF-8 text, one record a line, fields separated by one
//! space, every f64 written with Rust's `{:?}` (the shortest decimal that
//! reads back to the same bits) and read back with `str::parse::<f64>`:
//!
//! ```text
//! shorefix.resolved 1
//! ellipsoid A INV_F
//! image WIDTH HEIGHT
//! intrinsics FX FY CX CY SKEW
//! distortion K1 K2 P1 P2 K3 K4 K5 K6
//! camera LAT LON H
//! attitude explicit YAW PITCH ROLL  |  attitude two_point LAT LON H ROLL
//! surface ellipsoid|plane geodetic|geocentric REFRACTION HEIGHT|none
//! geoid_undulation N                              (when the file gave or read one)
//! vertical OFFSET NAME                            (each datum.vertical entry)
//! surface_reference ellipsoidal|geoid|datum OFFSET (the surface height's reference)
//! uncertainty PX YAW PITCH ROLL CAMERA_H WATER    (the [uncertainty] table, if any)
//! ```
//!
//! Degrees and metres as in the camera file; heights ellipsoidal.

mod parse;

use shorefix_core::{Attitude, Camera, CameraConfig, HeightRef, Normal, Sigmas, SurfaceModel};

/// Header attribute: the resolved camera (`string`, the text above).
pub const ATTR_RESOLVED: &str = "shorefix.resolved";
/// Header attribute: the map file's format version (`int`). Absent in maps
/// of format 1, which have no `shorefix.resolved`.
pub const ATTR_FORMAT: &str = "shorefix.format";
/// The format version this crate writes: 2, the first with
/// `shorefix.resolved`.
pub const MAP_FORMAT: i32 = 2;
/// Largest `shorefix.resolved` accepted, bytes: the record is about 600
/// bytes, plus one line per vertical datum.
pub const MAX_RESOLVED_BYTES: usize = 16 * 1024;

/// The first line of the record, and its version.
pub(crate) const MAGIC: &str = "shorefix.resolved";
pub(crate) const RECORD_VERSION: u32 = 1;

/// The resolved camera a map records: the core configuration the map was
/// made with (heights ellipsoidal) and, for the record, the datum numbers
/// that gave them and the `[uncertainty]` table.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedCamera {
    /// The configuration the map's camera is built from.
    pub config: CameraConfig,
    /// N, metres, when the camera file gave one or read it from a grid.
    pub geoid_undulation_m: Option<f64>,
    /// `datum.vertical`: each datum's zero above the geoid, metres.
    pub vertical: Vec<(String, f64)>,
    /// The reference the surface height was given in, when the camera file
    /// gave it as a `level`.
    pub surface_reference: Option<HeightRef>,
    /// The camera file's `[uncertainty]` table.
    pub sigmas: Option<Sigmas>,
}

impl ResolvedCamera {
    /// The record of `camera` (whose configuration is taken as it is) made
    /// from the camera file text `camera_toml`: the datum numbers and the
    /// uncertainty table are read from the text without any file. N from a
    /// `datum.geoid_grid` is recorded only when parsing the text again (the
    /// grid looked for from the working directory, as [`shorefix_config::parse`]
    /// does) gives this very configuration.
    #[must_use]
    pub fn from_camera(camera: &Camera, camera_toml: &str) -> Self {
        let config = *camera.config();
        let table: Option<toml::Table> = camera_toml.parse().ok();
        let datum = table
            .as_ref()
            .and_then(|t| t.get("datum"))
            .and_then(|d| d.as_table());
        let number = |v: &toml::Value| match v {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(i) => Some(*i as f64),
            _ => None,
        };
        let vertical = datum
            .and_then(|d| d.get("vertical"))
            .and_then(|v| v.as_table())
            .map(|v| {
                v.iter()
                    .filter_map(|(k, z)| number(z).map(|z| (k.clone(), z)))
                    .collect()
            })
            .unwrap_or_default();
        let has_grid = datum.is_some_and(|d| d.contains_key("geoid_grid"));
        let parsed = if datum.is_some() && !has_grid {
            shorefix_config::parse_file(camera_toml, None).ok()
        } else if has_grid {
            shorefix_config::parse_file(camera_toml, None)
                .ok()
                .filter(|p| p.config == config)
        } else {
            None
        };
        let geoid_undulation_m = parsed
            .as_ref()
            .and_then(|p| p.undulation.as_ref())
            .map(|u| u.n_m);
        let level = table
            .as_ref()
            .and_then(|t| t.get("surface"))
            .and_then(|s| s.as_table())
            .is_some_and(|s| s.contains_key("level"));
        let surface_reference = parsed
            .as_ref()
            .filter(|_| level)
            .map(|p| p.surface_reference);
        Self {
            config,
            geoid_undulation_m,
            vertical,
            surface_reference,
            sigmas: shorefix_config::uncertainty(camera_toml).ok().flatten(),
        }
    }

    /// The camera the record describes (validated by the core).
    pub fn camera(&self) -> Result<Camera, String> {
        Camera::new(&self.config).map_err(|e| e.to_string())
    }

    /// The attribute's text. Errors when a number is not finite or a datum
    /// name holds a character that would break the record's lines.
    pub fn to_text(&self) -> Result<String, String> {
        let c = &self.config;
        let mut out = format!("{MAGIC} {RECORD_VERSION}\n");
        let mut line = |key: &str, fields: &[Field]| -> Result<(), String> {
            out.push_str(key);
            for f in fields {
                out.push(' ');
                match f {
                    Field::F(x) if x.is_finite() => out.push_str(&format!("{x:?}")),
                    Field::F(x) => return Err(format!("{key}: {x} is not finite")),
                    Field::U(n) => out.push_str(&n.to_string()),
                    Field::W(w) => out.push_str(w),
                }
            }
            out.push('\n');
            Ok(())
        };
        use Field::{F, U, W};
        line("ellipsoid", &[F(c.ellipsoid.a()), F(c.ellipsoid.inv_f())])?;
        let l = &c.lens;
        line("image", &[U(l.width), U(l.height)])?;
        line(
            "intrinsics",
            &[F(l.fx), F(l.fy), F(l.cx), F(l.cy), F(l.skew)],
        )?;
        let d: Vec<Field> = l.distortion.0.iter().map(|&k| F(k)).collect();
        line("distortion", &d)?;
        let p = c.pose.camera;
        line("camera", &[F(p.lat_deg), F(p.lon_deg), F(p.h_m)])?;
        match c.pose.attitude {
            Attitude::Explicit {
                yaw_deg,
                pitch_deg,
                roll_deg,
            } => line(
                "attitude",
                &[W("explicit"), F(yaw_deg), F(pitch_deg), F(roll_deg)],
            )?,
            Attitude::TwoPoint { target, roll_deg } => line(
                "attitude",
                &[
                    W("two_point"),
                    F(target.lat_deg),
                    F(target.lon_deg),
                    F(target.h_m),
                    F(roll_deg),
                ],
            )?,
        }
        let s = &c.surface;
        let height = s.height_m.map_or(W("none"), F);
        line(
            "surface",
            &[
                W(match s.model {
                    SurfaceModel::Ellipsoid => "ellipsoid",
                    SurfaceModel::Plane => "plane",
                }),
                W(match s.normal {
                    Normal::Geodetic => "geodetic",
                    Normal::Geocentric => "geocentric",
                }),
                F(s.refraction),
                height,
            ],
        )?;
        if let Some(n) = self.geoid_undulation_m {
            line("geoid_undulation", &[F(n)])?;
        }
        for (name, z) in &self.vertical {
            if name.is_empty() || name.chars().any(|ch| ch.is_control()) {
                return Err(format!(
                    "datum.vertical.{name:?}: a datum name with a control character (or none) cannot be recorded"
                ));
            }
            line("vertical", &[F(*z), W(name)])?;
        }
        match self.surface_reference {
            None => {}
            Some(HeightRef::Ellipsoidal) => line("surface_reference", &[W("ellipsoidal")])?,
            Some(HeightRef::Orthometric) => line("surface_reference", &[W("geoid")])?,
            Some(HeightRef::AboveDatum { offset_m }) => {
                line("surface_reference", &[W("datum"), F(offset_m)])?
            }
        }
        if let Some(g) = self.sigmas {
            line(
                "uncertainty",
                &[
                    F(g.px),
                    F(g.yaw_deg),
                    F(g.pitch_deg),
                    F(g.roll_deg),
                    F(g.camera_h_m),
                    F(g.water_m),
                ],
            )?;
        }
        Ok(out)
    }

    /// Reads the attribute's text back. The message of an error is one line
    /// naming the record's line and what is wrong with it.
    pub fn parse(text: &str) -> Result<Self, String> {
        parse::read(text)
    }
}

/// One field of a record line.
enum Field<'a> {
    F(f64),
    U(u32),
    W(&'a str),
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;

    const DATUM: &str = "[datum]\ngeoid_undulation = 29.078812345678\nvertical = { CD = -0.5, \"Low water\" = -1.25 }\n\
        [camera]\nwidth = 40\nheight = 30\nfx = 50.1\nfy = 50.3\ncx = 19.5\ncy = 14.5\nskew = 0.1\ndistortion = [-0.12, 0.03, 1e-4, -2e-4, 0.001]\n\
        [pose]\ncamera = { lat = 54.533, lon = 18.563, orthometric = 43.9 }\ntarget = { lat = 54.542, lon = 18.590, orthometric = 0.4 }\nroll = 0.3\n\
        [surface]\nlevel = 0.9\ndatum = \"CD\"\nrefraction = 0.13\n\
        [uncertainty]\nsigma_px = 0.5\nsigma_water = 0.1\n";

    /// Every number of the configuration, N, the datums and the σ read back
    /// to the same bits, and the camera built from them is the file's.
    #[test]
    fn the_record_reads_back_bit_for_bit() {
        let camera = shorefix_config::load_str(DATUM).expect("camera");
        let r = ResolvedCamera::from_camera(&camera, DATUM);
        assert_eq!(r.geoid_undulation_m, Some(29.078_812_345_678));
        assert_eq!(r.vertical.len(), 2);
        assert_eq!(
            r.surface_reference,
            Some(HeightRef::AboveDatum { offset_m: -0.5 })
        );
        assert_eq!(r.sigmas.map(|s| s.px), Some(0.5));
        let text = r.to_text().expect("text");
        let back = ResolvedCamera::parse(&text).expect("parses");
        assert_eq!(back, r, "{text}");
        assert_eq!(back.camera().expect("camera"), camera);
        // Explicit pose, plane, no datum.
        let explicit =
            "[camera]\nwidth = 40\nheight = 30\nfx = 50.0\nfy = 50.0\ncx = 19.5\ncy = 14.5\n\
            [pose]\ncamera = { lat = -33.9, lon = 151.2, h = 80.0 }\nyaw = 123.456\npitch = -7.0\n\
            [surface]\nmodel = \"plane\"\nnormal = \"geocentric\"\nheight = 1.5\n";
        let camera = shorefix_config::load_str(explicit).expect("camera");
        let r = ResolvedCamera::from_camera(&camera, explicit);
        assert_eq!(r.geoid_undulation_m, None);
        let back = ResolvedCamera::parse(&r.to_text().expect("text")).expect("parses");
        assert_eq!(back, r);
        assert_eq!(back.camera().expect("camera"), camera);
    }

    #[test]
    fn a_malformed_record_is_a_one_line_error_naming_the_line() {
        let camera = shorefix_config::load_str(DATUM).expect("camera");
        let text = ResolvedCamera::from_camera(&camera, DATUM)
            .to_text()
            .expect("text");
        let cases: Vec<(String, &str)> = vec![
            (
                text.replace("intrinsics 50.1", "intrinsics 5x.1"),
                "line 4: intrinsics",
            ),
            (
                text.replace("shorefix.resolved 1", "shorefix.resolved 7"),
                "record version 7",
            ),
            (text.replace("image 40 30\n", ""), "record image is missing"),
            (format!("{text}image 40 30\n"), "image given twice"),
            (format!("{text}lens 1\n"), "unknown record"),
            (
                text.replace("surface ellipsoid", "surface sphere"),
                "sphere",
            ),
            (
                text.replace("ellipsoid 6378137.0", "ellipsoid -1.0"),
                "ellipsoid.a",
            ),
            (
                text.replace("intrinsics 50.1", "intrinsics NaN"),
                "not a finite number",
            ),
            ("x".repeat(MAX_RESOLVED_BYTES + 1), "at most"),
            (String::new(), "line 1"),
        ];
        for (bad, want) in cases {
            let e = ResolvedCamera::parse(&bad).expect_err("malformed");
            assert!(e.contains(want) && !e.contains('\n'), "{want}: {e}");
        }
    }
}
