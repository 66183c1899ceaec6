//! The meridian convergence γ against pyproj.Geod (GeographicLib): the
//! geodesic azimuth from a point toward the grid point 100 units north of
//! it, averaged with the reversed azimuth toward the one 100 units south
//! (`tests/data/convergence.csv`, `tests/data/gen_crs_vectors.py`).

use shorefix_geo::Crs;

/// Degrees (0.4 mas); the reference's own noise is about 1e-10°.
const TOL_DEG: f64 = 1e-8;

struct Row {
    crs: String,
    lat: f64,
    lon: f64,
    gamma: f64,
}

fn rows() -> Vec<Row> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/convergence.csv");
    let text = std::fs::read_to_string(path).expect("reference vectors");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("crs,lat,lon,gamma_deg"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Row {
                crs: f[0].to_string(),
                lat: f[1].parse().unwrap(),
                lon: f[2].parse().unwrap(),
                gamma: f[3].parse().unwrap(),
            }
        })
        .collect()
}

/// The central meridian of each CRS in the vectors, degrees.
fn central_meridian(crs: &str) -> f64 {
    match crs {
        "EPSG:32634" | "EPSG:32734" => 21.0,
        "EPSG:32119" | "EPSG:2264" => -79.0,
        other => panic!("no central meridian for {other}"),
    }
}

#[test]
fn convergence_against_geodesic_azimuths() {
    let rows = rows();
    assert!(rows.len() >= 36);
    let mut worst = 0.0f64;
    for r in &rows {
        let crs = Crs::new(&r.crs).unwrap();
        let g = crs.convergence_deg(r.lat, r.lon).unwrap();
        let d = (g - r.gamma).abs();
        assert!(
            d <= TOL_DEG,
            "{} at {}, {}: γ {g}, GeographicLib {}",
            r.crs,
            r.lat,
            r.lon,
            r.gamma
        );
        worst = worst.max(d);
    }
    println!("{} points: worst |Δγ| {worst:.1e}°", rows.len());
}

#[test]
fn convergence_sign() {
    // The reference's sign (from geodesic azimuths alone) and ours: grid
    // north lies east of true north (γ > 0) east of the central meridian in
    // the northern hemisphere, west of it (γ < 0) west of it; the other way
    // round south of the equator; 0 on it.
    let mut seen = [false; 4];
    for r in rows() {
        let crs = Crs::new(&r.crs).unwrap();
        let g = crs.convergence_deg(r.lat, r.lon).unwrap();
        let side = (r.lon - central_meridian(&r.crs)).signum() * r.lat.signum();
        if r.lon == central_meridian(&r.crs) {
            assert!(g.abs() < 1e-9 && r.gamma.abs() < 1e-9, "{} {}", r.crs, g);
            continue;
        }
        assert_eq!(g.signum(), side, "{} at {}, {}: γ {g}", r.crs, r.lat, r.lon);
        assert_eq!(r.gamma.signum(), side);
        let i = usize::from(r.lat < 0.0) * 2 + usize::from(r.lon > central_meridian(&r.crs));
        seen[i] = true;
    }
    assert_eq!(seen, [true; 4], "both hemispheres, both sides");
}

#[test]
fn convergence_does_not_depend_on_units() {
    // EPSG:2264 is EPSG:32119 in US survey feet: the same γ.
    let m = Crs::new("EPSG:32119").unwrap();
    let ft = Crs::new("EPSG:2264").unwrap();
    for (lat, lon) in [(34.0, -84.0), (35.9, -75.9), (36.4, -79.5)] {
        let a = m.convergence_deg(lat, lon).unwrap();
        let b = ft.convergence_deg(lat, lon).unwrap();
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[test]
fn geographic_crs_has_no_convergence() {
    let c = Crs::new("EPSG:4326+5773").unwrap();
    assert_eq!(c.convergence_deg(54.5, 18.5).unwrap(), 0.0);
}
