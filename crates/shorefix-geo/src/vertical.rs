//! Heights in a vertical CRS (EGM96 height, NAVD88 height…) to and from
//! ellipsoidal heights on the horizontal CRS's geographic base, through the
//! geoid models PROJ knows: h = H + N, N read from the model's grid at the
//! point (`vgridshift`).
//!
//! PROJ lists every operation from (base, vertical CRS) to the base's 3-D
//! form, best first by its own ranking, grids present or not. This crate
//! keeps those that change the height only — their PROJ string has no step
//! other than `axisswap`, `unitconvert` and `vgridshift` — so latitude and
//! longitude are never shifted and PROJ's "ballpark" h = H is never used.
//! At each point the first kept model whose area of use contains the point
//! and whose grids PROJ finds is used.

use crate::{pj, GeoError};

/// Operations whose PROJ string has only these steps change heights only.
const HEIGHT_ONLY_STEPS: [&str; 4] = ["pipeline", "axisswap", "unitconvert", "vgridshift"];

/// The `+proj=` step names of a PROJ string.
pub(crate) fn steps(proj_string: &str) -> Vec<&str> {
    proj_string
        .split_whitespace()
        .filter_map(|t| t.strip_prefix("+proj="))
        .collect()
}

/// One of PROJ's height-only operations from (base, vertical) to the base's
/// ellipsoidal heights, east-first axis order.
struct GeoidModel {
    op: pj::Obj,
    /// Its area of use (west, south, east, north degrees), None: anywhere.
    area: Option<[f64; 4]>,
    /// The grid files (PROJ's names) PROJ cannot find.
    missing: Vec<String>,
}

/// Heights above the geoid of a vertical CRS, to ellipsoidal: the candidate
/// geoid models, best first.
pub(crate) struct Vertical {
    pub(crate) name: String,
    models: Vec<GeoidModel>,
}

/// (lon, lat) inside a (west, south, east, north) area, degrees; an area
/// with west > east crosses the antimeridian.
fn area_contains([w, s, e, n]: [f64; 4], lon: f64, lat: f64) -> bool {
    let lon = (lon + 180.0).rem_euclid(360.0) - 180.0;
    let in_lon = if w <= e {
        (w..=e).contains(&lon)
    } else {
        lon >= w || lon <= e
    };
    in_lon && (s..=n).contains(&lat)
}

/// Two (west, south, east, north) areas overlap (antimeridian-crossing
/// areas are taken as overlapping in longitude).
fn areas_meet(a: [f64; 4], b: [f64; 4]) -> bool {
    let lat = a[1] <= b[3] && b[1] <= a[3];
    let lon = a[0] > a[2] || b[0] > b[2] || (a[0] <= b[2] && b[0] <= a[2]);
    lat && lon
}

/// The distinct missing grids of `models`, in the models' order.
fn missing_grids<'a>(models: impl Iterator<Item = &'a GeoidModel>) -> Vec<String> {
    let mut grids: Vec<String> = Vec::new();
    for g in models.flat_map(|m| m.missing.iter()) {
        if !grids.contains(g) {
            grids.push(g.clone());
        }
    }
    grids
}

impl Vertical {
    /// PROJ's height-only operations from (`base_2d`, `vertical`) to the
    /// base's ellipsoidal heights, best first, for the CRS's area of use
    /// `area`; an error where there is none, or none with its grids present
    /// (naming every missing grid of the models meeting the area, best
    /// first, and the folders searched).
    pub(crate) fn new(
        ctx: &pj::Context,
        definition: &str,
        base_2d: &pj::Obj,
        vertical: &pj::Obj,
        area: Option<[f64; 4]>,
        search_path: &[String],
    ) -> Result<Vertical, GeoError> {
        let crs_err = |reason: String| GeoError::Crs {
            definition: definition.to_string(),
            reason,
        };
        let name = vertical.name();
        let source = ctx
            .compound(base_2d, vertical)
            .ok_or_else(|| crs_err(format!("PROJ cannot pair its base with {name}")))?;
        let base_3d = ctx
            .promote_to_3d(base_2d)
            .ok_or_else(|| crs_err("PROJ cannot make its 3-D geographic base".to_string()))?;
        let ops = ctx.operations(&source, &base_3d, area).map_err(|r| {
            crs_err(format!(
                "PROJ found no operation from {name} to ellipsoidal heights: {r}"
            ))
        })?;
        let mut models = Vec::new();
        for op in ops {
            let Some(s) = ctx.proj_string(&op) else {
                continue;
            };
            let st = steps(&s);
            if !st.contains(&"vgridshift") || !st.iter().all(|x| HEIGHT_ONLY_STEPS.contains(x)) {
                continue;
            }
            let op_area = ctx.area_of_use(&op);
            if let (Some(a), Some(b)) = (op_area, area) {
                if !areas_meet(a, b) {
                    continue;
                }
            }
            let missing: Vec<String> = ctx
                .grids(&op)
                .into_iter()
                .filter(|(_, found)| !found)
                .map(|(g, _)| g)
                .collect();
            let Ok(op) = ctx.normalize(&op) else {
                continue;
            };
            models.push(GeoidModel {
                op,
                area: op_area,
                missing,
            });
        }
        if models.is_empty() {
            return Err(GeoError::NoGeoidModel {
                definition: definition.to_string(),
                vertical: name,
            });
        }
        if models.iter().all(|m| !m.missing.is_empty()) {
            return Err(GeoError::MissingGrid {
                definition: definition.to_string(),
                vertical: name,
                grids: missing_grids(models.iter()),
                search_path: search_path.to_vec(),
            });
        }
        Ok(Vertical { name, models })
    }

    /// The geoid model for (lon, lat): the first whose area contains it with
    /// its grids present; else an error naming the missing grids of the
    /// models that contain it, or saying that none does.
    fn model_at(
        &self,
        definition: &str,
        search_path: &[String],
        lon: f64,
        lat: f64,
    ) -> Result<&GeoidModel, GeoError> {
        let covering = || {
            self.models
                .iter()
                .filter(move |m| m.area.is_none_or(|a| area_contains(a, lon, lat)))
        };
        if let Some(m) = covering().find(|m| m.missing.is_empty()) {
            return Ok(m);
        }
        let grids = missing_grids(covering());
        if grids.is_empty() {
            return Err(GeoError::Point {
                definition: definition.to_string(),
                reason: format!(
                    "latitude {lat}, longitude {lon} is outside every geoid model PROJ knows \
                     for {}",
                    self.name
                ),
            });
        }
        Err(GeoError::MissingGrid {
            definition: definition.to_string(),
            vertical: self.name.clone(),
            grids,
            search_path: search_path.to_vec(),
        })
    }

    /// The height `z` at (lon, lat) degrees: from the vertical CRS to
    /// ellipsoidal (`to_ellipsoidal`, h = H + N) or back (H = h − N), metres.
    pub(crate) fn convert(
        &self,
        ctx: &pj::Context,
        definition: &str,
        search_path: &[String],
        (lon, lat): (f64, f64),
        z: f64,
        to_ellipsoidal: bool,
    ) -> Result<f64, GeoError> {
        let m = self.model_at(definition, search_path, lon, lat)?;
        let out =
            m.op.trans(ctx, to_ellipsoidal, [lon, lat, z])
                .map_err(|r| GeoError::Point {
                    definition: definition.to_string(),
                    reason: format!(
                        "latitude {lat}, longitude {lon}: no geoid height from {}: {r}",
                        self.name
                    ),
                })?;
        Ok(out[2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn areas() {
        assert!(area_contains([-10.0, 40.0, 10.0, 50.0], 0.0, 45.0));
        assert!(!area_contains([-10.0, 40.0, 10.0, 50.0], 11.0, 45.0));
        // Across the antimeridian, and a longitude given past 180.
        assert!(area_contains([170.0, 50.0, -170.0, 60.0], 185.0, 55.0));
        assert!(!area_contains([170.0, 50.0, -170.0, 60.0], 0.0, 55.0));
        assert!(areas_meet(
            [-84.3, 33.8, -75.4, 36.6],
            [-124.8, 24.4, -66.9, 49.4]
        ));
        assert!(!areas_meet(
            [-84.3, 33.8, -75.4, 36.6],
            [-118.5, 23.8, -86.7, 32.7]
        ));
    }

    #[test]
    fn step_names() {
        let s =
            "+proj=pipeline +step +proj=axisswap +order=2,1 +step +proj=vgridshift +grids=a.tif";
        assert_eq!(steps(s), ["pipeline", "axisswap", "vgridshift"]);
    }
}
