//! N against PROJ's own vgridshift (tests/data/geoid_egm96.csv, made by
//! tests/data/gen_geoid_vectors.py with pyproj and cct). The grid is Debian's
//! `proj-data` egm96_15.gtx, which the test command installs.

use std::path::Path;

use shorefix_geoid::Grid;

/// N within 1 mm of PROJ's.
const N_TOL_M: f64 = 1e-3;

fn egm96() -> Grid {
    Grid::find("egm96_15.gtx", None)
        .expect("egm96_15.gtx from Debian's proj-data (scripts/test installs it)")
}

#[test]
fn undulation_matches_proj_worldwide() {
    let grid = egm96();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/geoid_egm96.csv");
    let text = std::fs::read_to_string(&path).expect("vectors");
    let mut n = 0;
    let mut worst = 0.0f64;
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("number"))
            .collect();
        let got = grid
            .undulation(f[0], f[1])
            .unwrap_or_else(|e| panic!("{e}"));
        let d = (got - f[2]).abs();
        worst = worst.max(d);
        assert!(
            d <= N_TOL_M,
            "({}, {}): N {got} vs PROJ {} (diff {d:.2e} m)",
            f[0],
            f[1],
            f[2]
        );
        n += 1;
    }
    assert!(n >= 100, "{n} sites");
    eprintln!("{n} sites, worst |N - PROJ| = {worst:.2e} m");
}

#[test]
fn bad_files_are_named_errors() {
    let dir = std::env::temp_dir().join(format!("shorefix-geoid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let short = dir.join("short.gtx");
    std::fs::write(&short, [0u8; 12]).expect("write");
    assert!(Grid::open(&short)
        .expect_err("truncated")
        .0
        .contains("short.gtx"));
    let wrong = dir.join("grid.tif");
    std::fs::write(&wrong, [0u8; 64]).expect("write");
    assert!(Grid::open(&wrong)
        .expect_err("tif")
        .0
        .contains("grid.tif: not a TIFF"));
    let other = dir.join("grid.nc");
    std::fs::write(&other, [0u8; 64]).expect("write");
    assert!(Grid::open(&other).expect_err("nc").0.contains("GeoTIFF"));
    assert!(Grid::find("no_such_grid.gtx", Some(&dir))
        .expect_err("missing")
        .0
        .contains("no_such_grid.gtx"));
    std::fs::remove_dir_all(&dir).ok();
    assert!(egm96().undulation(f64::NAN, 0.0).is_err());
    assert!(egm96().undulation(95.0, 0.0).is_err());
}

#[test]
fn geotiff_grid_matches_proj() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data");
    let grid = Grid::open(&dir.join("egm96_baltic.tif")).unwrap_or_else(|e| panic!("{e}"));
    let gtx = egm96();
    let text = std::fs::read_to_string(dir.join("geoid_egm96_baltic.csv")).expect("vectors");
    let mut n = 0;
    for line in text.lines().skip(1) {
        let f: Vec<f64> = line
            .split(',')
            .map(|x| x.parse().expect("number"))
            .collect();
        let got = grid
            .undulation(f[0], f[1])
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            (got - f[2]).abs() <= N_TOL_M,
            "({}, {}): {got} vs PROJ {}",
            f[0],
            f[1],
            f[2]
        );
        // The same nodes as the GTX it was cut from.
        assert!((got - gtx.undulation(f[0], f[1]).expect("gtx")).abs() <= 1e-9);
        n += 1;
    }
    assert!(n >= 60);
    assert!(grid.undulation(44.0, 20.0).is_err(), "outside the cut");
}
