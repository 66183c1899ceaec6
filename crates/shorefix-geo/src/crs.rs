//! [`Crs`]: a CRS PROJ knows, made ready to convert positions to and from
//! geodetic coordinates on its own geographic base.

use crate::vertical::{steps, Vertical};
use crate::{default_search_path, pj, CrsOptions, Ellipsoid, GeoError};
use proj_sys as sys;

/// The kind of horizontal CRS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Horizontal {
    Projected,
    Geographic,
}

/// A CRS ready to convert positions to and from geodetic coordinates on its
/// own geographic base. It owns a PROJ context: use it from one thread at a
/// time (it is `Send`, not `Sync`).
pub struct Crs {
    pub(crate) definition: String,
    pub(crate) name: String,
    pub(crate) base_name: String,
    pub(crate) ellipsoid: Ellipsoid,
    pub(crate) horizontal: Horizontal,
    pub(crate) vertical: Option<Vertical>,
    pub(crate) search_path: Vec<String>,
    // PROJ objects, dropped before the context they were made in.
    /// The horizontal CRS → its geographic base (2-D), east first.
    pub(crate) to_base: pj::Obj,
    pub(crate) ctx: pj::Context,
}

// SAFETY: the context and every object made in it belong to this value
// alone and move with it; PROJ allows a context to be used from another
// thread as long as no two threads use it at once, which `&mut`/`&` without
// `Sync` guarantees.
unsafe impl Send for Crs {}

fn is_geographic(kind: sys::PJ_TYPE) -> bool {
    kind == sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_2D_CRS || kind == sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_3D_CRS
}

fn kind_name(kind: sys::PJ_TYPE) -> &'static str {
    match kind {
        sys::PJ_TYPE_PJ_TYPE_GEOCENTRIC_CRS => "a geocentric CRS",
        sys::PJ_TYPE_PJ_TYPE_VERTICAL_CRS => "a vertical CRS",
        sys::PJ_TYPE_PJ_TYPE_ENGINEERING_CRS => "an engineering CRS",
        sys::PJ_TYPE_PJ_TYPE_TEMPORAL_CRS => "a temporal CRS",
        sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_2D_CRS | sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_3D_CRS => {
            "a geographic CRS"
        }
        sys::PJ_TYPE_PJ_TYPE_PROJECTED_CRS => "a projected CRS",
        sys::PJ_TYPE_PJ_TYPE_COMPOUND_CRS => "a compound CRS",
        sys::PJ_TYPE_PJ_TYPE_CONVERSION
        | sys::PJ_TYPE_PJ_TYPE_TRANSFORMATION
        | sys::PJ_TYPE_PJ_TYPE_CONCATENATED_OPERATION
        | sys::PJ_TYPE_PJ_TYPE_OTHER_COORDINATE_OPERATION => {
            "a coordinate operation, not a CRS (a PROJ string needs +type=crs)"
        }
        _ => "not a CRS this crate converts",
    }
}
impl Crs {
    /// The CRS PROJ makes of `definition`, heights in its own vertical part
    /// (ellipsoidal if it has none).
    pub fn new(definition: &str) -> Result<Crs, GeoError> {
        Crs::with_options(definition, &CrsOptions::default())
    }

    /// As [`Crs::new`], a horizontal-only CRS's heights in the vertical CRS
    /// `vertical` (e.g. `"EPSG:5773"`) when given.
    pub fn with_vertical(definition: &str, vertical: Option<&str>) -> Result<Crs, GeoError> {
        Crs::with_options(
            definition,
            &CrsOptions {
                vertical: vertical.map(str::to_string),
                search_path: None,
            },
        )
    }

    /// As [`Crs::new`], with options.
    pub fn with_options(definition: &str, options: &CrsOptions) -> Result<Crs, GeoError> {
        let crs_err = |reason: String| GeoError::Crs {
            definition: definition.to_string(),
            reason,
        };
        let search_path = options
            .search_path
            .clone()
            .unwrap_or_else(default_search_path);
        let ctx = pj::Context::new(&search_path).map_err(crs_err)?;
        let obj = ctx
            .create(definition)
            .map_err(|r| crs_err(format!("PROJ cannot make a CRS of it: {r}")))?;
        let obj = strip_bound(&ctx, obj);
        let name = obj.name();
        let area = ctx.area_of_use(&obj);

        let (horizontal_crs, vertical_crs) = if obj.kind() == sys::PJ_TYPE_PJ_TYPE_COMPOUND_CRS {
            if let Some(v) = &options.vertical {
                return Err(crs_err(format!(
                    "a compound CRS has its own vertical part; a vertical CRS ({v:?}) cannot be added"
                )));
            }
            let h = ctx
                .sub_crs(&obj, 0)
                .ok_or_else(|| crs_err("PROJ gives no horizontal part".to_string()))?;
            let v = ctx
                .sub_crs(&obj, 1)
                .ok_or_else(|| crs_err("PROJ gives no vertical part".to_string()))?;
            (strip_bound(&ctx, h), Some(v))
        } else {
            let v = match &options.vertical {
                None => None,
                Some(_) if obj.kind() == sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_3D_CRS => {
                    return Err(crs_err(
                        "a 3-D geographic CRS has ellipsoidal heights; a vertical CRS cannot be added"
                            .to_string(),
                    ))
                }
                Some(v) => {
                    let o = ctx.create(v).map_err(|r| {
                        crs_err(format!("vertical CRS {v:?}: PROJ cannot make a CRS of it: {r}"))
                    })?;
                    let kind = base_kind(&ctx, &o);
                    if kind != sys::PJ_TYPE_PJ_TYPE_VERTICAL_CRS {
                        return Err(crs_err(format!(
                            "vertical CRS {v:?} is {}, not a vertical CRS",
                            kind_name(kind)
                        )));
                    }
                    Some(o)
                }
            };
            (obj, v)
        };
        let kind = horizontal_crs.kind();
        let horizontal = if kind == sys::PJ_TYPE_PJ_TYPE_PROJECTED_CRS {
            Horizontal::Projected
        } else if is_geographic(kind) {
            Horizontal::Geographic
        } else {
            return Err(crs_err(format!(
                "{}; give a projected, geographic or compound CRS",
                kind_name(kind)
            )));
        };

        let base = ctx
            .geodetic_crs(&horizontal_crs)
            .ok_or_else(|| crs_err("PROJ gives no geographic base".to_string()))?;
        let base_2d = if base.kind() == sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_3D_CRS {
            ctx.demote_to_2d(&base)
                .ok_or_else(|| crs_err("PROJ cannot make its 2-D geographic base".to_string()))?
        } else if base.kind() == sys::PJ_TYPE_PJ_TYPE_GEOGRAPHIC_2D_CRS {
            base
        } else {
            return Err(crs_err(format!(
                "its base {:?} is not a geographic CRS",
                base.name()
            )));
        };
        let base_name = base_2d.name();
        let to_base = ctx.crs_to_crs(&horizontal_crs, &base_2d).map_err(|r| {
            crs_err(format!(
                "PROJ cannot convert it to its base {base_name}: {r}"
            ))
        })?;
        check_no_datum_shift(&ctx, &to_base, &base_name).map_err(crs_err)?;
        check_inverse(&to_base).map_err(crs_err)?;

        let (ell_name, a_m, inv_f) = ctx
            .ellipsoid(&base_2d)
            .ok_or_else(|| crs_err("PROJ gives no ellipsoid".to_string()))?;
        let ellipsoid = Ellipsoid {
            name: ell_name,
            a_m,
            inv_f,
        };

        let vertical = match vertical_crs {
            None => None,
            Some(v) => Some(Vertical::new(
                &ctx,
                definition,
                &base_2d,
                &v,
                area.or_else(|| ctx.area_of_use(&horizontal_crs)),
                &search_path,
            )?),
        };

        Ok(Crs {
            definition: definition.to_string(),
            name,
            base_name,
            ellipsoid,
            horizontal,
            vertical,
            search_path,
            to_base,
            ctx,
        })
    }

    /// The definition as given.
    #[must_use]
    pub fn definition(&self) -> &str {
        &self.definition
    }

    /// PROJ's name of the CRS ("NAD83 / North Carolina + NAVD88 height").
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// PROJ's name of the geographic base the latitudes and longitudes are on
    /// ("NAD83").
    #[must_use]
    pub fn base_name(&self) -> &str {
        &self.base_name
    }

    /// Whether the horizontal CRS is geographic: x, y are then longitude and
    /// latitude in degrees, else easting and northing in the CRS's unit.
    #[must_use]
    pub fn is_geographic(&self) -> bool {
        self.horizontal == Horizontal::Geographic
    }

    /// The vertical CRS the heights z are in, None when they are ellipsoidal.
    #[must_use]
    pub fn vertical_name(&self) -> Option<&str> {
        self.vertical.as_ref().map(|v| v.name.as_str())
    }

    /// The folders PROJ searches, in order.
    #[must_use]
    pub fn search_path(&self) -> &[String] {
        &self.search_path
    }

    /// The base's ellipsoid.
    #[must_use]
    pub fn ellipsoid(&self) -> &Ellipsoid {
        &self.ellipsoid
    }

    /// Ok when the base's ellipsoid is (a_m, inv_f) — a within 1 µm, 1/f
    /// within 1e-9 — else [`GeoError::EllipsoidMismatch`] naming both (WGS 84
    /// and GRS 1980 differ in 1/f by 1.5e-6).
    pub fn check_ellipsoid(&self, a_m: f64, inv_f: f64) -> Result<(), GeoError> {
        let e = &self.ellipsoid;
        if (e.a_m - a_m).abs() <= 1e-6 && (e.inv_f - inv_f).abs() <= 1e-9 {
            Ok(())
        } else {
            Err(GeoError::EllipsoidMismatch {
                definition: self.definition.clone(),
                crs_ellipsoid: e.name.clone(),
                crs_a_m: e.a_m,
                crs_inv_f: e.inv_f,
                expected_a_m: a_m,
                expected_inv_f: inv_f,
            })
        }
    }

    pub(crate) fn point_err(&self, reason: String) -> GeoError {
        GeoError::Point {
            definition: self.definition.clone(),
            reason,
        }
    }
}

/// datum shift); any other object as it is.
fn strip_bound(ctx: &pj::Context, obj: pj::Obj) -> pj::Obj {
    if obj.kind() == sys::PJ_TYPE_PJ_TYPE_BOUND_CRS {
        ctx.source_crs(&obj).unwrap_or(obj)
    } else {
        obj
    }
}

/// The CRS → base operation must only un-project (no Helmert, no grid shift).
fn check_no_datum_shift(ctx: &pj::Context, op: &pj::Obj, base: &str) -> Result<(), String> {
    const SHIFTS: [&str; 8] = [
        "helmert",
        "hgridshift",
        "gridshift",
        "xyzgridshift",
        "molodensky",
        "deformation",
        "tinshift",
        "vgridshift",
    ];
    if let Some(s) = ctx.proj_string(op) {
        if let Some(step) = steps(&s).into_iter().find(|st| SHIFTS.contains(st)) {
            return Err(format!(
                "PROJ would shift the datum ({step}) to reach its base {base}"
            ));
        }
    }
    Ok(())
}

/// The CRS → base operation must run both ways (it is the projection's
/// inverse, and `from_geodetic` runs the projection).
fn check_inverse(op: &pj::Obj) -> Result<(), String> {
    if op.has_inverse() {
        Ok(())
    } else {
        Err("its projection has no inverse in PROJ".to_string())
    }
}

/// The kind of a CRS, of a bound CRS's base.
fn base_kind(ctx: &pj::Context, obj: &pj::Obj) -> sys::PJ_TYPE {
    if obj.kind() == sys::PJ_TYPE_PJ_TYPE_BOUND_CRS {
        ctx.source_crs(obj).map_or(obj.kind(), |b| b.kind())
    } else {
        obj.kind()
    }
}
