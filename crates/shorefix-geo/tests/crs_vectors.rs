//! (x, y, z) ⇄ (lat, lon, h) against pyproj (PROJ 9.5 in pyproj's wheel;
//! `tests/data/gen_crs_vectors.py`): 120 points per CRS, both directions,
//! to 1e-9° and 1 mm.

use std::path::PathBuf;

use shorefix_geo::{Crs, CrsPoint, Geodetic};

/// Latitude and longitude, degrees (about 0.1 mm).
const TOL_DEG: f64 = 1e-9;
/// Heights and projected coordinates, metres.
const TOL_M: f64 = 1e-3;

struct Row {
    grid: CrsPoint,
    geo: Geodetic,
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

fn rows(file: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(data(file)).expect("reference vectors");
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    assert_eq!(lines.next(), Some("x,y,z,lat,lon,h"), "{file}: header");
    let rows: Vec<Row> = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().expect("a number")).collect();
            assert_eq!(v.len(), 6, "{file}: {l}");
            Row {
                grid: CrsPoint {
                    x: v[0],
                    y: v[1],
                    z: v[2],
                },
                geo: Geodetic {
                    lat_deg: v[3],
                    lon_deg: v[4],
                    h_m: v[5],
                },
            }
        })
        .collect();
    assert!(rows.len() >= 100, "{file}: {} rows", rows.len());
    rows
}

/// Every row both ways through `crs`; `xy_tol` in the CRS's units.
fn check(crs: &Crs, file: &str, xy_tol: f64) {
    let mut worst = [0.0f64; 4];
    for (i, r) in rows(file).iter().enumerate() {
        let g = crs
            .to_geodetic(r.grid)
            .unwrap_or_else(|e| panic!("{file} row {i}: {e}"));
        let d_lat = (g.lat_deg - r.geo.lat_deg).abs();
        let d_lon = (g.lon_deg - r.geo.lon_deg).abs();
        let d_h = (g.h_m - r.geo.h_m).abs();
        assert!(
            d_lat <= TOL_DEG && d_lon <= TOL_DEG && d_h <= TOL_M,
            "{file} row {i} ({}): to_geodetic {g:?}, pyproj {:?}",
            crs.definition(),
            r.geo
        );
        let p = crs
            .from_geodetic(r.geo)
            .unwrap_or_else(|e| panic!("{file} row {i}: {e}"));
        let d_xy = (p.x - r.grid.x).abs().max((p.y - r.grid.y).abs());
        let d_z = (p.z - r.grid.z).abs();
        assert!(
            d_xy <= xy_tol && d_z <= TOL_M,
            "{file} row {i} ({}): from_geodetic {p:?}, pyproj {:?}",
            crs.definition(),
            r.grid
        );
        worst = [
            worst[0].max(d_lat.max(d_lon)),
            worst[1].max(d_h),
            worst[2].max(d_xy),
            worst[3].max(d_z),
        ];
    }
    println!(
        "{file} via {:.40}: worst |Δlat|,|Δlon| {:.1e}°, |Δh| {:.1e} m, |Δx|,|Δy| {:.1e}, |Δz| {:.1e} m",
        crs.definition(),
        worst[0],
        worst[1],
        worst[2],
        worst[3]
    );
}

#[test]
fn utm_34n() {
    let crs = Crs::new("EPSG:32634").unwrap();
    assert_eq!(crs.base_name(), "WGS 84");
    assert_eq!(crs.vertical_name(), None);
    check(&crs, "crs_utm34n.csv", TOL_M);
    // The same CRS as a PROJ string.
    let s = Crs::new("+proj=utm +zone=34 +datum=WGS84 +units=m +no_defs +type=crs").unwrap();
    check(&s, "crs_utm34n.csv", TOL_M);
}

#[test]
fn north_carolina_on_nad83() {
    let crs = Crs::new("EPSG:32119").unwrap();
    // The CRS's own base, not WGS 84: no datum shift.
    assert_eq!(crs.base_name(), "NAD83");
    assert_eq!(crs.ellipsoid().name, "GRS 1980");
    check(&crs, "crs_nc_nad83.csv", TOL_M);
    // The same CRS as WKT 2, WKT 1 and PROJJSON.
    for file in ["nc_nad83.wkt", "nc_nad83.wkt1", "nc_nad83.json"] {
        let text = std::fs::read_to_string(data(file)).unwrap();
        let w = Crs::new(text.trim()).unwrap();
        assert_eq!(w.base_name(), "NAD83", "{file}");
        check(&w, "crs_nc_nad83.csv", TOL_M);
    }
}

#[test]
fn utm_34n_with_egm96_heights() {
    let crs = Crs::new("EPSG:32634+5773").unwrap();
    assert_eq!(crs.vertical_name(), Some("EGM96 height"));
    check(&crs, "crs_utm34n_egm96.csv", TOL_M);
    // A horizontal CRS with the vertical CRS named apart gives the same.
    let apart = Crs::with_vertical("EPSG:32634", Some("EPSG:5773")).unwrap();
    assert_eq!(apart.vertical_name(), Some("EGM96 height"));
    check(&apart, "crs_utm34n_egm96.csv", TOL_M);
}

#[test]
fn wgs84_with_egm96_heights() {
    let crs = Crs::new("EPSG:4326+5773").unwrap();
    // x, y are longitude, latitude (east first) in degrees.
    check(&crs, "crs_wgs84_egm96.csv", TOL_DEG);
}

#[test]
fn heights_change_only_with_a_vertical_crs() {
    // The same point: ellipsoidal z passes through; EGM96 z gains N
    // (about 29-40 m on the Baltic coast).
    let p = CrsPoint {
        x: 512_345.0,
        y: 6_000_000.0,
        z: 10.0,
    };
    let plain = Crs::new("EPSG:32634").unwrap().to_geodetic(p).unwrap();
    let egm = Crs::new("EPSG:32634+5773").unwrap().to_geodetic(p).unwrap();
    assert_eq!(plain.h_m, 10.0);
    assert_eq!((plain.lat_deg, plain.lon_deg), (egm.lat_deg, egm.lon_deg));
    let n = egm.h_m - 10.0;
    assert!((25.0..45.0).contains(&n), "N = {n}");
}

#[test]
fn a_towgs84_clause_shifts_nothing() {
    // A bound CRS is taken as its base: the +towgs84 Helmert shift to WGS 84
    // is not applied, and the base is the CRS's own (GRS 1980 here).
    let plain = Crs::new("+proj=utm +zone=34 +ellps=GRS80 +units=m +type=crs").unwrap();
    let bound =
        Crs::new("+proj=utm +zone=34 +ellps=GRS80 +towgs84=100,-50,30 +units=m +type=crs").unwrap();
    assert_eq!(bound.ellipsoid().name, "GRS 1980");
    let p = CrsPoint {
        x: 480_000.0,
        y: 6_050_000.0,
        z: 20.0,
    };
    assert_eq!(plain.to_geodetic(p).unwrap(), bound.to_geodetic(p).unwrap());
}
