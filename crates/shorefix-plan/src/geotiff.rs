//! The plan view as a GeoTIFF, through GDAL's GTiff driver: the CRS as GDAL
//! reads the definition given (`EPSG:32119` identifies as EPSG:32119), the
//! geotransform of [`Grid::geo_transform`], one band per colour channel
//! (Byte for 8-bit frames, UInt16 for 16-bit) with its colour
//! interpretation, then the alpha band marked as alpha (`ALPHA=YES`:
//! unassociated, as GDAL reads it for a mask); DEFLATE-compressed, BigTIFF
//! when the file could pass 4 GiB. Written in memory (`/vsimem/`) and then
//! to its path atomically ([`shorefix_io::write_file`]): a failed run
//! leaves no file and an earlier one in place.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use gdal::cpl::CslStringList;
use gdal::raster::{Buffer, ColorInterpretation, GdalType};
use gdal::spatial_ref::SpatialRef;
use gdal::DriverManager;

use crate::grid::Grid;
use crate::rectify::Plan;

static NEXT: AtomicU64 = AtomicU64::new(0);

/// The GeoTIFF's bytes.
pub fn to_bytes(plan: &Plan, grid: &Grid, crs_definition: &str) -> Result<Vec<u8>, String> {
    crate::quiet();
    let name = format!(
        "/vsimem/shorefix-plan-{}-{}.tif",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    );
    let result = if plan.format.bits == 8 {
        write_as::<u8>(plan, grid, crs_definition, &name)
    } else {
        write_as::<u16>(plan, grid, crs_definition, &name)
    };
    match result {
        Ok(()) => gdal::vsi::get_vsi_mem_file_bytes_owned(&name)
            .map_err(|e| format!("GDAL: reading the GeoTIFF back from memory: {e}")),
        Err(e) => {
            let _ = gdal::vsi::unlink_mem_file(&name);
            Err(e)
        }
    }
}

/// Writes the GeoTIFF to `path` atomically.
pub fn write(path: &Path, plan: &Plan, grid: &Grid, crs_definition: &str) -> Result<(), String> {
    let bytes = to_bytes(plan, grid, crs_definition)?;
    shorefix_io::write_file(path, &bytes).map_err(|e| e.0)
}

/// Samples as `T` (u8 for 8-bit plans; their values are ≤ 255).
trait FromSample: GdalType + Copy {
    fn from_sample(s: u16) -> Self;
}
impl FromSample for u8 {
    fn from_sample(s: u16) -> Self {
        u8::try_from(s).unwrap_or(u8::MAX)
    }
}
impl FromSample for u16 {
    fn from_sample(s: u16) -> Self {
        s
    }
}

fn write_as<T: FromSample>(
    plan: &Plan,
    grid: &Grid,
    crs_definition: &str,
    name: &str,
) -> Result<(), String> {
    let gdal_err = |what: &str, e: gdal::errors::GdalError| format!("GDAL: {what}: {e}");
    let srs = SpatialRef::from_definition(crs_definition)
        .map_err(|e| format!("--crs {crs_definition:?}: GDAL cannot take it: {e}"))?;
    let driver =
        DriverManager::get_driver_by_name("GTiff").map_err(|e| gdal_err("no GTiff driver", e))?;
    let rgb = plan.format.channels == 3;
    let mut options = CslStringList::new();
    for (k, v) in [
        ("COMPRESS", "DEFLATE"),
        ("PHOTOMETRIC", if rgb { "RGB" } else { "MINISBLACK" }),
        ("ALPHA", "YES"),
        ("BIGTIFF", "IF_SAFER"),
    ] {
        options
            .set_name_value(k, v)
            .map_err(|e| gdal_err("creation options", e))?;
    }
    let n_bands = plan.bands.len() + 1;
    let mut ds = driver
        .create_with_band_type_with_options::<T, _>(name, grid.cols, grid.rows, n_bands, &options)
        .map_err(|e| gdal_err("creating the GeoTIFF", e))?;
    ds.set_geo_transform(&grid.geo_transform())
        .map_err(|e| gdal_err("the geotransform", e))?;
    ds.set_spatial_ref(&srs)
        .map_err(|e| gdal_err("the CRS", e))?;
    let colour = |k: usize| match (rgb, k) {
        (_, k) if k == plan.bands.len() => ColorInterpretation::AlphaBand,
        (true, 0) => ColorInterpretation::RedBand,
        (true, 1) => ColorInterpretation::GreenBand,
        (true, _) => ColorInterpretation::BlueBand,
        (false, _) => ColorInterpretation::GrayIndex,
    };
    for (k, samples) in plan.bands.iter().chain([&plan.alpha]).enumerate() {
        let mut band = ds.rasterband(k + 1).map_err(|e| gdal_err("a band", e))?;
        let data: Vec<T> = samples.iter().map(|&s| T::from_sample(s)).collect();
        let mut buf = Buffer::new((grid.cols, grid.rows), data);
        band.write((0, 0), (grid.cols, grid.rows), &mut buf)
            .map_err(|e| gdal_err("writing a band", e))?;
        band.set_color_interpretation(colour(k))
            .map_err(|e| gdal_err("a band's colour", e))?;
    }
    ds.close().map_err(|e| gdal_err("closing the GeoTIFF", e))
}
