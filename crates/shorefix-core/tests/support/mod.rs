//! Shared test helpers: the committed authority vectors and an approx-assert
//! that prints expected, actual and difference.
#![allow(dead_code)]

use std::collections::HashMap;

/// One CSV row: column name → text.
pub struct Row(pub HashMap<String, String>);

impl Row {
    /// Column as f64; panics with the column name when missing or unparsable.
    pub fn f(&self, col: &str) -> f64 {
        self.0
            .get(col)
            .unwrap_or_else(|| panic!("missing column {col}"))
            .parse()
            .unwrap_or_else(|e| panic!("column {col}: {e}"))
    }
    /// Column as text.
    pub fn s(&self, col: &str) -> &str {
        self.0
            .get(col)
            .unwrap_or_else(|| panic!("missing column {col}"))
    }
}

/// Reads `tests/data/NAME` at the repository root (header line + rows).
pub fn vectors(name: &str) -> Vec<Row> {
    let path = format!("{}/../../tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows: Vec<Row> = lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            Row(header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_owned))
                .collect())
        })
        .collect();
    assert!(!rows.is_empty(), "{name} has no rows");
    rows
}

/// Asserts |actual − expected| ≤ tol, printing both and the difference.
#[track_caller]
pub fn assert_near(what: &str, actual: f64, expected: f64, tol: f64) {
    let diff = (actual - expected).abs();
    assert!(
        diff <= tol,
        "{what}: expected {expected:.17e}, actual {actual:.17e}, difference {diff:.3e} > {tol:.1e}"
    );
}

/// Horizontal distance in metres between two nearby geodetic points at
/// latitude `lat` (degrees), spherical approximation; fine for sub-metre
/// differences.
pub fn ground_distance_m(lat1: f64, lon1: f64, lat2: f64, lon2: f64) -> f64 {
    let r = 6_371_000.0;
    let dlat = (lat1 - lat2).to_radians();
    let mut dlon = lon1 - lon2;
    if dlon > 180.0 {
        dlon -= 360.0;
    }
    if dlon < -180.0 {
        dlon += 360.0;
    }
    let dlon = dlon.to_radians() * lat1.to_radians().cos();
    r * (dlat * dlat + dlon * dlon).sqrt()
}
