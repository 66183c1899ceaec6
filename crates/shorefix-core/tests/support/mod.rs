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

/// The Gdynia camera of `examples/cameras/gdynia.toml` without its
/// refraction: two-point pose, k1/k2 lens, the surface at the target's height.
pub fn gdynia_config() -> shorefix_core::CameraConfig {
    use shorefix_core::*;
    CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2200.0,
            fy: 2200.0,
            cx: 959.5,
            cy: 539.5,
            skew: 0.0,
            distortion: Distortion([-0.12, 0.03, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude: Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 31.4),
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig::default(),
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014) with Box–Muller normals: a seeded,
/// dependency-free generator for Monte Carlo and trial tests.
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        let (a, b) = (self.uniform(), self.uniform());
        (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
    }
}
