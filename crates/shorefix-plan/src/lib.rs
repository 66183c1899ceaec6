//! Plan views: camera frames resampled onto a north-up grid in any CRS PROJ
//! knows, merged across cameras, and written as GeoTIFF through GDAL — what
//! CIRN's `imageRectifier` makes — for `shorefix rectify`
//! (`docs/plan-views.md`).
//!
//! - [`Grid`]: the cells of `--bounds` and `--resolution`;
//! - [`cell_points`]: each cell's water point through the CRS (PROJ);
//! - [`Frame`]: a camera frame read through GDAL (grey or RGB, 8 or 16 bit);
//! - [`rectify()`]: each cell projected into every camera, sampled
//!   bilinearly and merged with weights that fall to 0 at each frame's edge;
//! - [`geotiff`]: the GeoTIFF written atomically.
//!
//! Units: the CRS's (metres for a projected CRS), degrees, pixels (u right,
//! v down, the top-left pixel's centre at (0, 0)).

mod cells;
mod frame;
pub mod geotiff;
mod grid;
mod rectify;

pub use cells::cell_points;
pub use frame::{Format, Frame};
pub use grid::{Grid, MAX_CELLS, WHOLE_TOL};
pub use rectify::{beyond_horizon, rectify, CellPoint, Plan, View, FEATHER};

/// GDAL's messages are not printed: every failure comes back as an error
/// that says it in one line.
pub(crate) fn quiet() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| gdal::config::set_error_handler(|_, _, _| {}));
}
