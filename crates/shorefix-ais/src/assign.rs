//! Minimum-cost assignment (the Hungarian method) on f64 costs.
//!
//! Written here rather than taken from `pathfinding`'s `kuhn_munkres`: that
//! one needs integer-like weights (`Ord`), which f64 is not, and scaling the
//! squared Mahalanobis distances to integers would round away the
//! comparisons near the gate. This is the O(n² m) shortest-augmenting-path
//! form with potentials (Kuhn 1955, Munkres 1957; the e-maxx formulation):
//! rows are added one at a time, each by a Dijkstra-like search over the
//! reduced costs c(i, j) − u(i) − v(j) ≥ 0.

/// The assignment of each row of the `rows` × `cols` matrix `cost`
/// (row-major, `rows` ≤ `cols`) to a distinct column minimising the total
/// cost: `out[i]` = the column of row i. Costs must be finite.
#[must_use]
pub fn min_cost_assignment(cost: &[f64], rows: usize, cols: usize) -> Vec<usize> {
    debug_assert!(rows <= cols && cost.len() == rows * cols);
    let at = |i: usize, j: usize| cost.get(i * cols + j).copied().unwrap_or(0.0);
    // 1-based with a virtual column 0, as in the e-maxx formulation.
    let mut u = vec![0.0; rows + 1];
    let mut v = vec![0.0; cols + 1];
    let mut row_of = vec![0usize; cols + 1]; // row_of[j]: row in column j (0: none)
    let mut way = vec![0usize; cols + 1];
    let mut minv = vec![0.0; cols + 1];
    let mut used = vec![false; cols + 1];
    for i in 1..=rows {
        row_of[0] = i;
        let mut j0 = 0;
        minv.iter_mut().for_each(|m| *m = f64::INFINITY);
        used.iter_mut().for_each(|x| *x = false);
        loop {
            used[j0] = true;
            let i0 = row_of[j0];
            let mut delta = f64::INFINITY;
            let mut j1 = 0;
            for j in 1..=cols {
                if !used[j] {
                    let cur = at(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=cols {
                if used[j] {
                    u[row_of[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if row_of[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            row_of[j0] = row_of[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![0; rows];
    for j in 1..=cols {
        if row_of[j] > 0 {
            out[row_of[j] - 1] = j - 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every injective assignment of rows to columns, by brute force.
    fn brute(cost: &[f64], rows: usize, cols: usize) -> f64 {
        fn go(c: &[f64], r: usize, cols: usize, rows: usize, used: &mut Vec<bool>) -> f64 {
            if r == rows {
                return 0.0;
            }
            let mut best = f64::INFINITY;
            for j in 0..cols {
                if !used[j] {
                    used[j] = true;
                    best = best.min(c[r * cols + j] + go(c, r + 1, cols, rows, used));
                    used[j] = false;
                }
            }
            best
        }
        go(cost, 0, cols, rows, &mut vec![false; cols])
    }

    #[test]
    fn optimal_on_random_matrices() {
        let mut s = 0x9e37_79b9_7f4a_7c15_u64;
        let mut rnd = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for rows in 1..=6 {
            for cols in rows..=7 {
                for _ in 0..30 {
                    let cost: Vec<f64> = (0..rows * cols).map(|_| rnd() * 20.0 - 12.0).collect();
                    let a = min_cost_assignment(&cost, rows, cols);
                    let mut seen = vec![false; cols];
                    for &j in &a {
                        assert!(!seen[j], "column used twice");
                        seen[j] = true;
                    }
                    let total: f64 = a.iter().enumerate().map(|(i, j)| cost[i * cols + j]).sum();
                    let best = brute(&cost, rows, cols);
                    assert!(
                        (total - best).abs() < 1e-9,
                        "{rows}x{cols}: {total} vs {best}"
                    );
                }
            }
        }
    }
}
