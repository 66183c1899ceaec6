//! Reading the resolved camera's record back: line by line, each record
//! once, every number finite, errors one line naming the record's line.

use shorefix_core::{
    Attitude, CameraConfig, Distortion, Ellipsoid, Geodetic, HeightRef, Lens, Normal, Pose, Sigmas,
    SurfaceConfig, SurfaceModel,
};

use super::{ResolvedCamera, MAGIC, MAX_RESOLVED_BYTES, RECORD_VERSION};

/// [`ResolvedCamera::parse`].
pub(super) fn read(text: &str) -> Result<ResolvedCamera, String> {
    if text.len() > MAX_RESOLVED_BYTES {
        return Err(format!(
            "{} bytes, at most {MAX_RESOLVED_BYTES}",
            text.len()
        ));
    }
    let mut lines = text.lines().enumerate().map(|(k, l)| (k + 1, l));
    match lines.next() {
        Some((_, l)) if l == format!("{MAGIC} {RECORD_VERSION}") => {}
        Some((_, l)) if l.starts_with(MAGIC) => {
            return Err(format!(
            "line 1: {:?}: record version {} is not {RECORD_VERSION}, the one this reader knows",
            clip(l),
            l.get(MAGIC.len()..).unwrap_or("").trim()
        ))
        }
        _ => return Err(format!("line 1: not \"{MAGIC} {RECORD_VERSION}\"")),
    }
    let mut r = Reader::default();
    for (k, l) in lines {
        r.line(l).map_err(|m| format!("line {k}: {m}"))?;
    }
    r.finish()
}

/// At most 40 characters of `s`, for messages.
fn clip(s: &str) -> String {
    let c: String = s.chars().take(40).collect();
    if c.len() < s.len() {
        format!("{c}…")
    } else {
        c
    }
}

/// The record's lines as they are read.
#[derive(Default)]
struct Reader {
    ellipsoid: Option<(f64, f64)>,
    image: Option<(u32, u32)>,
    intrinsics: Option<[f64; 5]>,
    distortion: Option<[f64; 8]>,
    camera: Option<Geodetic>,
    attitude: Option<Attitude>,
    surface: Option<SurfaceConfig>,
    geoid_undulation_m: Option<f64>,
    vertical: Vec<(String, f64)>,
    surface_reference: Option<HeightRef>,
    sigmas: Option<Sigmas>,
}

/// `n` finite numbers from `fields`, exactly.
fn numbers<const N: usize>(key: &str, fields: &[&str]) -> Result<[f64; N], String> {
    if fields.len() != N {
        return Err(format!("{key}: {} fields, expected {N}", fields.len()));
    }
    let mut out = [0.0; N];
    for (o, f) in out.iter_mut().zip(fields) {
        *o = number(key, f)?;
    }
    Ok(out)
}

fn number(key: &str, f: &str) -> Result<f64, String> {
    match f.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("{key}: {:?} is not a finite number", clip(f))),
    }
}

fn once<T>(slot: &mut Option<T>, key: &str, value: T) -> Result<(), String> {
    if slot.replace(value).is_some() {
        return Err(format!("{key} given twice"));
    }
    Ok(())
}

impl Reader {
    fn line(&mut self, l: &str) -> Result<(), String> {
        let mut parts = l.split(' ');
        let key = parts.next().unwrap_or("");
        let f: Vec<&str> = parts.collect();
        match key {
            "ellipsoid" => {
                let [a, inv_f] = numbers("ellipsoid", &f)?;
                once(&mut self.ellipsoid, key, (a, inv_f))
            }
            "image" => {
                let [w, h] = match f.as_slice() {
                    [w, h] => [w, h].map(|s| s.parse::<u32>().ok()),
                    _ => [None, None],
                };
                match (w, h) {
                    (Some(w), Some(h)) => once(&mut self.image, key, (w, h)),
                    _ => Err("image: expected two whole numbers (width height)".into()),
                }
            }
            "intrinsics" => {
                let v = numbers::<5>(key, &f)?;
                once(&mut self.intrinsics, key, v)
            }
            "distortion" => {
                let v = numbers::<8>(key, &f)?;
                once(&mut self.distortion, key, v)
            }
            "camera" => {
                let [lat, lon, h] = numbers(key, &f)?;
                once(&mut self.camera, key, Geodetic::new(lat, lon, h))
            }
            "attitude" => {
                let a = match f.split_first() {
                    Some((&"explicit", rest)) => {
                        let [yaw_deg, pitch_deg, roll_deg] = numbers("attitude explicit", rest)?;
                        Attitude::Explicit {
                            yaw_deg,
                            pitch_deg,
                            roll_deg,
                        }
                    }
                    Some((&"two_point", rest)) => {
                        let [lat, lon, h, roll_deg] = numbers("attitude two_point", rest)?;
                        Attitude::TwoPoint {
                            target: Geodetic::new(lat, lon, h),
                            roll_deg,
                        }
                    }
                    _ => return Err("attitude: expected explicit or two_point".into()),
                };
                once(&mut self.attitude, key, a)
            }
            "surface" => {
                let [model, normal, k, height] = f.as_slice() else {
                    return Err(format!("surface: {} fields, expected 4", f.len()));
                };
                let model = match *model {
                    "ellipsoid" => SurfaceModel::Ellipsoid,
                    "plane" => SurfaceModel::Plane,
                    m => {
                        return Err(format!(
                            "surface: model {:?} is not ellipsoid or plane",
                            clip(m)
                        ))
                    }
                };
                let normal = match *normal {
                    "geodetic" => Normal::Geodetic,
                    "geocentric" => Normal::Geocentric,
                    n => {
                        return Err(format!(
                            "surface: normal {:?} is not geodetic or geocentric",
                            clip(n)
                        ))
                    }
                };
                let refraction = number("surface refraction", k)?;
                let height_m = match *height {
                    "none" => None,
                    h => Some(number("surface height", h)?),
                };
                once(
                    &mut self.surface,
                    key,
                    SurfaceConfig {
                        model,
                        height_m,
                        normal,
                        refraction,
                    },
                )
            }
            "geoid_undulation" => {
                let [n] = numbers(key, &f)?;
                once(&mut self.geoid_undulation_m, key, n)
            }
            "vertical" => {
                let Some((z, name)) = l.get("vertical ".len()..).and_then(|r| r.split_once(' '))
                else {
                    return Err("vertical: expected OFFSET NAME".into());
                };
                let z = number(key, z)?;
                if name.is_empty() || self.vertical.iter().any(|(n, _)| n == name) {
                    return Err(format!(
                        "vertical: datum {:?} empty or given twice",
                        clip(name)
                    ));
                }
                self.vertical.push((name.to_owned(), z));
                Ok(())
            }
            "surface_reference" => {
                let r = match f.as_slice() {
                    ["ellipsoidal"] => HeightRef::Ellipsoidal,
                    ["geoid"] => HeightRef::Orthometric,
                    ["datum", z] => HeightRef::AboveDatum {
                        offset_m: number(key, z)?,
                    },
                    _ => {
                        return Err(
                            "surface_reference: expected ellipsoidal, geoid or datum OFFSET".into(),
                        )
                    }
                };
                once(&mut self.surface_reference, key, r)
            }
            "uncertainty" => {
                let [px, yaw_deg, pitch_deg, roll_deg, camera_h_m, water_m] = numbers(key, &f)?;
                once(
                    &mut self.sigmas,
                    key,
                    Sigmas {
                        px,
                        yaw_deg,
                        pitch_deg,
                        roll_deg,
                        camera_h_m,
                        water_m,
                    },
                )
            }
            other => Err(format!("unknown record {:?}", clip(other))),
        }
    }

    fn finish(self) -> Result<ResolvedCamera, String> {
        let missing = |k: &str| format!("record {k} is missing");
        let (a, inv_f) = self.ellipsoid.ok_or_else(|| missing("ellipsoid"))?;
        let ellipsoid = Ellipsoid::new(a, inv_f).map_err(|e| e.to_string())?;
        let (width, height) = self.image.ok_or_else(|| missing("image"))?;
        let [fx, fy, cx, cy, skew] = self.intrinsics.ok_or_else(|| missing("intrinsics"))?;
        let distortion = Distortion(self.distortion.ok_or_else(|| missing("distortion"))?);
        let camera = self.camera.ok_or_else(|| missing("camera"))?;
        let attitude = self.attitude.ok_or_else(|| missing("attitude"))?;
        let surface = self.surface.ok_or_else(|| missing("surface"))?;
        if let Some(g) = &self.sigmas {
            g.validate().map_err(|e| e.to_string())?;
        }
        Ok(ResolvedCamera {
            config: CameraConfig {
                ellipsoid,
                lens: Lens {
                    width,
                    height,
                    fx,
                    fy,
                    cx,
                    cy,
                    skew,
                    distortion,
                },
                pose: Pose { camera, attitude },
                surface,
            },
            geoid_undulation_m: self.geoid_undulation_m,
            vertical: self.vertical,
            surface_reference: self.surface_reference,
            sigmas: self.sigmas,
        })
    }
}
