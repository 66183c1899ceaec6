//! The cells' water points through the grid's CRS (PROJ, `shorefix-geo`).

use shorefix_geo::{Crs, CrsPoint};

use crate::grid::Grid;
use crate::rectify::CellPoint;

/// Each cell's centre (x, y) to latitude/longitude on the CRS's geographic
/// base, row by row from the north; with `z`, also the ellipsoidal height
/// of z in the CRS's vertical (h = H + N; ellipsoidal for a horizontal-only
/// CRS). `Err` names `--bounds` for a cell PROJ cannot take back (outside
/// the projection's domain) and `--z` for a height it cannot convert (a
/// missing geoid grid: the error names it and where PROJ looked).
pub fn cell_points(grid: &Grid, crs: &Crs, z: Option<f64>) -> Result<Vec<CellPoint>, String> {
    let mut out = Vec::with_capacity(grid.cells());
    for j in 0..grid.rows {
        for i in 0..grid.cols {
            let (x, y) = grid.centre(i, j);
            let g = crs
                .to_geodetic(CrsPoint {
                    x,
                    y,
                    z: z.unwrap_or(0.0),
                })
                .map_err(|e| {
                    let what = if z.is_some() {
                        "--bounds or --z"
                    } else {
                        "--bounds"
                    };
                    format!("{what}: the cell centred at ({x}, {y}): {e}")
                })?;
            out.push((g.lat_deg, g.lon_deg, z.map(|_| g.h_m)));
        }
    }
    Ok(out)
}
