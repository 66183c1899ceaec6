//! The plan view's grid: north-up cells of side R in a CRS's units.
//!
//! From `--bounds XMIN,YMIN,XMAX,YMAX` and `--resolution R`: cols =
//! (XMAX − XMIN)/R, rows = (YMAX − YMIN)/R, whole numbers; cell (i, j)
//! (column i from the west, row j from the north) has its centre at
//! x = XMIN + (i + ½)R, y = YMAX − (j + ½)R, and the GeoTIFF's geotransform
//! is (XMIN, R, 0, YMAX, 0, −R): GDAL's pixel (i + ½, j + ½) is that centre.

/// The most cells a grid may have: 2³¹.
pub const MAX_CELLS: u64 = 1 << 31;
/// How far from a whole number (relative to it, at least this absolute)
/// (XMAX − XMIN)/R may be and still count as one: the rounding of decimal
/// bounds and resolutions (0.1 is not exact in binary), far below a cell.
pub const WHOLE_TOL: f64 = 1e-9;

/// A north-up grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// West edge, CRS units.
    pub xmin: f64,
    /// North edge, CRS units.
    pub ymax: f64,
    /// Cell side, CRS units.
    pub resolution: f64,
    /// Cells from west to east.
    pub cols: usize,
    /// Cells from north to south.
    pub rows: usize,
}

/// A whole number of cells along one axis, or an error naming `--bounds`.
fn count(min: f64, max: f64, r: f64, axis: &str) -> Result<u64, String> {
    if !(min < max) {
        return Err(format!(
            "--bounds: {axis}MIN ({min}) must be less than {axis}MAX ({max})"
        ));
    }
    let n = (max - min) / r;
    let whole = n.round();
    if !(n.is_finite() && (n - whole).abs() <= WHOLE_TOL * whole.max(1.0) && whole >= 1.0) {
        return Err(format!(
            "--bounds: ({axis}MAX - {axis}MIN) / --resolution = ({max} - {min}) / {r} = {n} cells is not a whole number"
        ));
    }
    if whole > MAX_CELLS as f64 {
        return Err(format!(
            "--bounds: {whole} cells along {axis}: more than 2^31 cells"
        ));
    }
    Ok(whole as u64)
}

impl Grid {
    /// The grid of `bounds` = [XMIN, YMIN, XMAX, YMAX] and cells of side
    /// `resolution`; `Err` names the argument at fault: a bound that is
    /// not finite, XMIN ≥ XMAX or YMIN ≥ YMAX, R ≤ 0, a side that is not a
    /// whole number of cells, more than 2³¹ cells.
    pub fn new(bounds: [f64; 4], resolution: f64) -> Result<Self, String> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(format!(
                "--resolution must be finite and > 0, got {resolution}"
            ));
        }
        if let Some(b) = bounds.iter().find(|b| !b.is_finite()) {
            return Err(format!("--bounds: {b} is not a finite number"));
        }
        let [xmin, ymin, xmax, ymax] = bounds;
        let cols = count(xmin, xmax, resolution, "X")?;
        let rows = count(ymin, ymax, resolution, "Y")?;
        if cols.saturating_mul(rows) > MAX_CELLS {
            return Err(format!(
                "--bounds with --resolution {resolution}: {cols} x {rows} cells, more than 2^31"
            ));
        }
        let too_big = |_| "--bounds: too many cells for this machine".to_string();
        Ok(Self {
            xmin,
            ymax,
            resolution,
            cols: usize::try_from(cols).map_err(too_big)?,
            rows: usize::try_from(rows).map_err(too_big)?,
        })
    }

    /// The centre of cell (`i`, `j`): (x, y) in the CRS's units.
    #[must_use]
    pub fn centre(&self, i: usize, j: usize) -> (f64, f64) {
        (
            self.xmin + (i as f64 + 0.5) * self.resolution,
            self.ymax - (j as f64 + 0.5) * self.resolution,
        )
    }

    /// GDAL's geotransform: (XMIN, R, 0, YMAX, 0, −R).
    #[must_use]
    pub fn geo_transform(&self) -> [f64; 6] {
        [
            self.xmin,
            self.resolution,
            0.0,
            self.ymax,
            0.0,
            -self.resolution,
        ]
    }

    /// The number of cells.
    #[must_use]
    pub fn cells(&self) -> usize {
        self.cols * self.rows
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_bounds_count_whole() {
        let g = Grid::new([0.1, 0.2, 10.1, 5.2], 0.1).unwrap();
        assert_eq!((g.cols, g.rows), (100, 50));
        assert_eq!(g.centre(0, 0), (0.1 + 0.05, 5.2 - 0.05));
    }

    #[test]
    fn bad_grids_name_the_argument() {
        for (b, r, needle) in [
            ([0.0, 0.0, 10.0, 10.0], 0.0, "--resolution"),
            ([0.0, 0.0, 10.0, 10.0], -1.0, "--resolution"),
            (
                [10.0, 0.0, 10.0, 10.0],
                1.0,
                "XMIN (10) must be less than XMAX",
            ),
            (
                [0.0, 5.0, 10.0, 1.0],
                1.0,
                "YMIN (5) must be less than YMAX",
            ),
            ([0.0, 0.0, 10.0, 10.0], 3.0, "not a whole number"),
            ([0.0, 0.0, 1e6, 1e6], 0.01, "more than 2^31"),
            ([f64::NAN, 0.0, 1.0, 1.0], 1.0, "not a finite number"),
        ] {
            let e = Grid::new(b, r).expect_err("refused");
            assert!(e.contains(needle), "{e}");
        }
    }
}
