//! Bad input: each a one-line error naming what is wrong, never a panic,
//! never a number for a point PROJ cannot convert.

use std::path::Path;

use shorefix_geo::{Crs, CrsOptions, CrsPoint, GeoError, Geodetic};

/// The message, checked to be one line.
fn message(e: GeoError) -> String {
    let m = e.to_string();
    assert!(!m.contains('\n'), "not one line: {m}");
    println!("{m}");
    m
}

fn crs_error(definition: &str) -> String {
    match Crs::new(definition) {
        Ok(_) => panic!("{definition}: no error"),
        Err(e) => message(e),
    }
}

#[test]
fn unknown_crs() {
    let m = crs_error("EPSG:999999");
    assert!(
        m.starts_with("CRS \"EPSG:999999\": PROJ cannot make a CRS of it: "),
        "{m}"
    );
    let m = crs_error("garbage");
    assert!(
        m.starts_with("CRS \"garbage\": PROJ cannot make a CRS of it: "),
        "{m}"
    );
}

#[test]
fn not_a_crs_this_crate_converts() {
    let m = crs_error("EPSG:4978");
    assert!(m.contains("a geocentric CRS"), "{m}");
    let m = crs_error("EPSG:5773");
    assert!(m.contains("a vertical CRS"), "{m}");
    let m = crs_error("+proj=utm +zone=34");
    assert!(m.contains("+type=crs"), "{m}");
    // A vertical CRS named for a CRS that has one, or one that is not vertical.
    let e = Crs::with_vertical("EPSG:32634+5773", Some("EPSG:5773"))
        .err()
        .unwrap();
    assert!(message(e).contains("has its own vertical part"));
    let e = Crs::with_vertical("EPSG:32634", Some("EPSG:4326"))
        .err()
        .unwrap();
    assert!(message(e).contains("\"EPSG:4326\" is a geographic CRS, not a vertical CRS"));
}

#[test]
fn crs_without_inverse() {
    // Urmaev V has no inverse in PROJ.
    let m = crs_error("+proj=urm5 +n=0.5 +alpha=2 +q=4 +type=crs");
    assert!(m.ends_with("its projection has no inverse in PROJ"), "{m}");
}

#[test]
fn points_outside_the_projection_domain() {
    let far = CrsPoint {
        x: 1e9,
        y: 1e9,
        z: 0.0,
    };
    // PROJ itself refuses it (transverse Mercator) …
    let utm = Crs::new("EPSG:32634").unwrap();
    let m = message(utm.to_geodetic(far).unwrap_err());
    assert!(
        m.contains("(1000000000, 1000000000) is outside the projection's domain"),
        "{m}"
    );
    // … or gives a latitude that does not project back (Lambert conic).
    let lcc = Crs::new("EPSG:32119").unwrap();
    let m = message(lcc.to_geodetic(far).unwrap_err());
    assert!(
        m.contains("is outside the projection's domain: PROJ's inverse does not come back"),
        "{m}"
    );
    // A geographic CRS: not a latitude.
    let geo = Crs::new("EPSG:4979").unwrap();
    let m = message(geo.to_geodetic(far).unwrap_err());
    assert!(m.contains("PROJ gives latitude 1000000000"), "{m}");
    // 90° from the central meridian on the equator: no transverse Mercator.
    let side = Geodetic {
        lat_deg: 0.0,
        lon_deg: 111.0,
        h_m: 0.0,
    };
    let m = message(utm.from_geodetic(side).unwrap_err());
    assert!(
        m.contains("latitude 0, longitude 111 is outside the projection's domain"),
        "{m}"
    );
    // Not numbers, not a latitude.
    let nan = CrsPoint {
        x: f64::NAN,
        y: 0.0,
        z: 0.0,
    };
    assert!(message(utm.to_geodetic(nan).unwrap_err()).contains("is not a finite point"));
    let pole = Geodetic {
        lat_deg: 91.0,
        lon_deg: 0.0,
        h_m: 0.0,
    };
    assert!(message(utm.from_geodetic(pole).unwrap_err()).contains("is not a geodetic point"));
    assert!(
        message(utm.convergence_deg(f64::INFINITY, 0.0).unwrap_err())
            .contains("is not a geodetic point")
    );
}

/// A folder holding only PROJ's database (and `grids`, copied from
/// /usr/share/proj), so that no other grid can be found there.
fn proj_folder(grids: &[&str]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for f in std::iter::once("proj.db").chain(grids.iter().copied()) {
        let from = Path::new("/usr/share/proj").join(f);
        assert!(
            from.is_file(),
            "{} is missing (Debian: proj-data)",
            from.display()
        );
        std::fs::copy(&from, dir.path().join(f)).unwrap();
    }
    dir
}

fn in_folder(definition: &str, dir: &Path) -> Result<Crs, GeoError> {
    Crs::with_options(
        definition,
        &CrsOptions {
            vertical: None,
            search_path: Some(vec![dir.display().to_string()]),
        },
    )
}

#[test]
fn missing_geoid_grid_names_the_file_and_the_folders() {
    // NAVD88 heights need a NOAA geoid grid (GEOID18 among them), which
    // Debian's proj-data lacks.
    let dir = proj_folder(&[]);
    let folder = dir.path().display().to_string();
    let m = message(in_folder("EPSG:32119+5703", dir.path()).err().unwrap());
    assert!(
        m.starts_with(
            "CRS \"EPSG:32119+5703\": heights in NAVD88 height need one of the geoid grids"
        ),
        "{m}"
    );
    assert!(m.contains("us_noaa_g2018u0.tif"), "{m}");
    assert!(m.contains(&format!("it looked in {folder} ")), "{m}");
    // EGM96 heights without egm96_15.gtx in the folder …
    let m = message(in_folder("EPSG:32634+5773", dir.path()).err().unwrap());
    assert!(m.contains("need the geoid grid us_nga_egm96_15.tif"), "{m}");
    assert!(m.contains(&folder), "{m}");
    // … and with it.
    let with = proj_folder(&["egm96_15.gtx"]);
    let crs = in_folder("EPSG:32634+5773", with.path()).unwrap();
    let g = crs
        .to_geodetic(CrsPoint {
            x: 512_345.0,
            y: 6_000_000.0,
            z: 10.0,
        })
        .unwrap();
    assert!(g.h_m > 30.0, "{g:?}");
}

#[test]
fn default_search_path_lists_debian_grids() {
    let path = shorefix_geo::default_search_path();
    assert!(path.iter().any(|p| p == "/usr/share/proj"), "{path:?}");
    assert!(path.iter().all(|p| !p.contains(':')), "{path:?}");
    // Where GEOID18 is missing, the error lists every folder searched.
    if let Err(e) = Crs::new("EPSG:32119+5703") {
        let m = message(e);
        for p in &path {
            assert!(m.contains(p.as_str()), "{p} not in {m}");
        }
    }
}

#[test]
fn ellipsoid_other_than_expected() {
    // EPSG:32119 is on GRS 1980; a caller on WGS 84 is told both.
    let crs = Crs::new("EPSG:32119").unwrap();
    let m = message(
        crs.check_ellipsoid(6_378_137.0, 298.257_223_563)
            .unwrap_err(),
    );
    assert!(m.contains("GRS 1980"), "{m}");
    assert!(m.contains("1/f = 298.257222101"), "{m}");
    assert!(m.contains("1/f = 298.257223563"), "{m}");
    crs.check_ellipsoid(6_378_137.0, 298.257_222_101).unwrap();
    Crs::new("EPSG:32634")
        .unwrap()
        .check_ellipsoid(6_378_137.0, 298.257_223_563)
        .unwrap();
}
