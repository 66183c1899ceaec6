//! A georeferenced pattern rendered into a frame through the camera model
//! (each pixel the colour of the water point `locate` gives it, in UTM 34N
//! through PROJ) and rectified back: the checkerboard's edges where they
//! were drawn, within half a cell, wherever the frame has at least one
//! pixel per cell across the edge.

mod common;

use common::{camera, render, utm};
use shorefix_plan::{cell_points, rectify, Grid, View};

/// The checkerboard's square, metres.
const SQUARE: f64 = 100.0;
/// The grid's cell, metres.
const CELL: f64 = 5.0;

fn checker(x: f64, y: f64) -> f32 {
    if ((x / SQUARE).floor() + (y / SQUARE).floor()).rem_euclid(2.0) == 0.0 {
        255.0
    } else {
        0.0
    }
}

/// The distance of `t` from the nearest multiple of [`SQUARE`].
fn off_edge(t: f64) -> f64 {
    let r = t.rem_euclid(SQUARE);
    r.min(SQUARE - r)
}

#[test]
fn checkerboard_edges_come_back_within_half_a_cell() {
    let cam = camera(60.0);
    let crs = utm();
    let frame = render(&cam, &crs, checker, 128.0);
    let grid = Grid::new([342_400.0, 6_045_500.0, 343_800.0, 6_046_500.0], CELL).unwrap();
    let points = cell_points(&grid, &crs, None).unwrap();
    let views = [View::new(cam, frame).unwrap()];
    let plan = rectify(&grid, &points, &views, 2).unwrap();
    let (cols, rows) = (grid.cols, grid.rows);
    let at = |i: usize, j: usize| (plan.bands[0][j * cols + i], plan.alpha[j * cols + i]);
    // The pixel of a cell's centre, to tell how many pixels a cell spans.
    let pixel = |i: usize, j: usize| {
        let (lat, lon, _) = points[j * cols + i];
        cam.project(lat, lon, cam.surface_height_at(lat, lon)).ok()
    };
    // The smaller singular value of ∂(u, v)/∂(cell i, cell j) at a cell,
    // from its neighbours' pixels.
    let pixels_per_cell = |i: usize, j: usize| -> Option<f64> {
        if i + 1 >= cols || j + 1 >= rows {
            return None;
        }
        let (p, pi, pj) = (pixel(i, j)?, pixel(i + 1, j)?, pixel(i, j + 1)?);
        let (a, b, c, d) = (pi.u - p.u, pj.u - p.u, pi.v - p.v, pj.v - p.v);
        // Singular values of [[a, b], [c, d]].
        let s1 = (a * a + b * b + c * c + d * d) / 2.0;
        let det = (a * d - b * c).abs();
        Some((s1 - (s1 * s1 - det * det).max(0.0).sqrt()).max(0.0).sqrt())
    };
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    // Across x (vertical edges) along rows, and across y along columns.
    for axis in [0, 1] {
        let (n_along, n_across) = if axis == 0 {
            (rows, cols)
        } else {
            (cols, rows)
        };
        for a in 0..n_along {
            for k in 0..n_across - 1 {
                let (c0, c1) = if axis == 0 {
                    ((k, a), (k + 1, a))
                } else {
                    ((a, k), (a, k + 1))
                };
                let ((v0, a0), (v1, a1)) = (at(c0.0, c0.1), at(c1.0, c1.1));
                if a0 == 0 || a1 == 0 || (v0 >= 128) == (v1 >= 128) {
                    continue;
                }
                let (x0, y0) = grid.centre(c0.0, c0.1);
                let (x1, y1) = grid.centre(c1.0, c1.1);
                // Away from the squares' corners: the other coordinate more
                // than a cell from an edge.
                let other = if axis == 0 { y0 } else { x0 };
                if off_edge(other) <= CELL {
                    continue;
                }
                // At least one pixel per cell in every direction: the
                // smaller singular value of the cell-to-pixel Jacobian.
                if pixels_per_cell(c0.0, c0.1).is_none_or(|s| s < 1.0) {
                    continue;
                }
                let f = (127.5 - f64::from(v0)) / (f64::from(v1) - f64::from(v0));
                let crossing = if axis == 0 {
                    x0 + f * (x1 - x0)
                } else {
                    y0 + f * (y1 - y0)
                };
                let miss = off_edge(crossing);
                worst = worst.max(miss);
                checked += 1;
                assert!(
                    miss <= 0.5 * CELL,
                    "an edge at {crossing:.3} (axis {axis}) is {miss:.3} m from where it was drawn"
                );
            }
        }
    }
    eprintln!("{checked} edge crossings, worst {worst:.3} m (cell {CELL} m)");
    assert!(checked > 150, "only {checked} edges checked");
}
