//! The camera file's `[crs]`: points as (x, y, z) in a CRS and CIRN
//! attitudes, against pyproj's numbers (`crates/shorefix-geo/tests/data`,
//! made by its `gen_crs_vectors.py`). Without the `crs` feature, a `[crs]`
//! table is an error saying so.

const LENS: &str =
    "[camera]\nwidth = 1920\nheight = 1080\nfx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n";

#[cfg(not(feature = "crs"))]
#[test]
fn without_the_feature_crs_is_an_error_naming_it() {
    let text = format!(
        "{LENS}[crs]\ndefinition = \"EPSG:32634\"\n[pose]\ncamera = {{ x = 1.0, y = 2.0, z = 3.0 }}\nyaw = 0\npitch = -5\n"
    );
    let e = shorefix_config::parse(&text).unwrap_err().0;
    assert!(
        e.starts_with(
            "crs: this build of shorefix does not read [crs] (shorefix-config's `crs` feature"
        ),
        "{e}"
    );
}

#[cfg(feature = "crs")]
mod with_proj {
    use super::LENS;
    use shorefix_core::{Attitude, CameraConfig};

    fn data(file: &str) -> String {
        let path = format!(
            "{}/../shorefix-geo/tests/data/{file}",
            env!("CARGO_MANIFEST_DIR")
        );
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    /// The camera and target rows: (x, y, z, lat, lon, h).
    fn gdynia() -> [[f64; 6]; 2] {
        let text = data("gdynia_utm34n_egm96.csv");
        let rows: Vec<[f64; 6]> = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("point,"))
            .map(|l| {
                let v: Vec<f64> = l.split(',').skip(1).map(|f| f.parse().unwrap()).collect();
                [v[0], v[1], v[2], v[3], v[4], v[5]]
            })
            .collect();
        [rows[0], rows[1]]
    }

    fn parse(text: &str) -> Result<CameraConfig, String> {
        shorefix_config::parse(text).map_err(|e| e.0)
    }

    #[test]
    fn points_in_utm_with_egm96_heights_are_pyprojs_geodetic_points() {
        let [c, t] = gdynia();
        let text = format!(
            "{LENS}[crs]\ndefinition = \"EPSG:32634+5773\"\n[pose]\n\
             camera = {{ x = {}, y = {}, z = {} }}\ntarget = {{ x = {}, y = {}, z = {} }}\n",
            c[0], c[1], c[2], t[0], t[1], t[2]
        );
        let cfg = parse(&text).unwrap();
        let cam = cfg.pose.camera;
        assert!((cam.lat_deg - c[3]).abs() < 1e-9 && (cam.lon_deg - c[4]).abs() < 1e-9);
        assert!((cam.h_m - c[5]).abs() < 1e-3, "{cam:?}");
        let Attitude::TwoPoint { target, .. } = cfg.pose.attitude else {
            panic!("not a two-point pose");
        };
        assert!((target.lat_deg - t[3]).abs() < 1e-9 && (target.lon_deg - t[4]).abs() < 1e-9);
        assert!((target.h_m - t[5]).abs() < 1e-3, "{target:?}");
        // The same file with the EGM96 heights named apart from UTM 34N.
        let apart = text.replace(
            "definition = \"EPSG:32634+5773\"",
            "definition = \"EPSG:32634\"\nvertical = \"EPSG:5773\"",
        );
        assert_eq!(parse(&apart).unwrap().pose, cfg.pose);
    }

    /// γ at (54.5, 18.2) in UTM 34N from GeographicLib (convergence.csv).
    fn gamma_54_5_18_2() -> f64 {
        data("convergence.csv")
            .lines()
            .find_map(|l| l.strip_prefix("EPSG:32634,54.5,18.2,"))
            .expect("the row")
            .parse()
            .unwrap()
    }

    #[test]
    fn cirn_angles_become_yaw_pitch_roll_with_the_convergence() {
        let text = format!(
            "{LENS}[crs]\ndefinition = \"EPSG:32634\"\n[pose]\n\
             camera = {{ lat = 54.5, lon = 18.2, h = 60.0 }}\nazimuth = 250.0\ntilt = 80.0\nswing = 1.5\n\
             [surface]\nheight = 30.0\n"
        );
        let cfg = parse(&text).unwrap();
        let Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        } = cfg.pose.attitude
        else {
            panic!("not an explicit pose");
        };
        let gamma = gamma_54_5_18_2();
        assert!(gamma < -2.0, "west of the central meridian: {gamma}");
        assert!(
            (yaw_deg - (250.0 + gamma)).abs() < 1e-8,
            "{yaw_deg} vs {gamma}"
        );
        assert!((pitch_deg - -10.0).abs() < 1e-12);
        assert!((roll_deg - -1.5).abs() < 1e-12);
    }

    fn error(extra_crs: &str, pose: &str) -> String {
        let text = format!("{LENS}{extra_crs}[pose]\n{pose}\n[surface]\nheight = 30.0\n");
        let e = parse(&text).expect_err("an error");
        assert!(!e.contains('\n'), "{e}");
        e
    }

    #[test]
    fn errors_name_the_key() {
        let utm = "[crs]\ndefinition = \"EPSG:32634\"\n";
        let at = "camera = { lat = 54.5, lon = 18.2, h = 60.0 }";
        let e = error(
            "",
            "camera = { x = 1.0, y = 2.0, z = 3.0 }\nyaw = 0\npitch = -5",
        );
        assert_eq!(e, "pose.camera.x: x, y, z need [crs] (the CRS they are in)");
        let e = error(
            utm,
            "camera = { x = 342318.8, y = 6045557.9 }\nyaw = 0\npitch = -5",
        );
        assert_eq!(
            e,
            "pose.camera.z: missing: a point in [crs] needs x, y and z"
        );
        let e = error(
            utm,
            "camera = { x = 1.0, y = 2.0, z = 3.0, lat = 1.0 }\nyaw = 0\npitch = -5",
        );
        assert!(
            e.starts_with("pose.camera.x: give x, y, z (in [crs]) or lat"),
            "{e}"
        );
        let e = error(utm, "camera = { h = 60.0 }\nyaw = 0\npitch = -5");
        assert!(e.starts_with("pose.camera.lat: missing"), "{e}");
        let e = error(
            utm,
            "camera = { x = 1e9, y = 1e9, z = 3.0 }\nyaw = 0\npitch = -5",
        );
        assert!(
            e.starts_with("pose.camera: CRS \"EPSG:32634\": (1000000000, 1000000000) is outside"),
            "{e}"
        );
        let e = error("", &format!("{at}\nazimuth = 10\ntilt = 80"));
        assert!(
            e.starts_with("pose.azimuth: azimuth, tilt and swing are against a CRS's grid north"),
            "{e}"
        );
        let e = error(utm, &format!("{at}\nazimuth = 10\ntilt = 80\nyaw = 3"));
        assert!(
            e.starts_with("pose.azimuth: give azimuth, tilt, swing (CIRN) or"),
            "{e}"
        );
        let e = error(utm, &format!("{at}\nazimuth = 10"));
        assert_eq!(e, "pose.tilt: missing: a CIRN pose needs azimuth and tilt");
        let e = error(utm, &format!("{at}\nazimuth = 10\ntilt = 200"));
        assert!(
            e.starts_with("pose.tilt: must be in [0, 180] degrees"),
            "{e}"
        );
        let e = error("[crs]\ndefinition = \"EPSG:999999\"\n", at);
        assert!(
            e.starts_with("crs.definition: CRS \"EPSG:999999\": PROJ cannot make a CRS of it"),
            "{e}"
        );
        let e = error("[crs]\nvertical = \"EPSG:5773\"\n", at);
        assert!(e.contains("missing field `definition`"), "{e}");
    }

    #[test]
    fn the_crs_must_be_on_the_files_ellipsoid() {
        // EPSG:32119 is on NAD83 (GRS 1980); the file's default is WGS 84.
        let nc = "[crs]\ndefinition = \"EPSG:32119\"\n";
        let e = error(
            nc,
            "camera = { lat = 35.2, lon = -75.6, h = 30.0 }\nyaw = 0\npitch = -5",
        );
        assert!(
            e.starts_with("crs.definition: CRS \"EPSG:32119\" is on the ellipsoid GRS 1980"),
            "{e}"
        );
        assert!(e.ends_with("set [ellipsoid] to match"), "{e}");
        let text = format!(
            "{LENS}[ellipsoid]\nname = \"GRS80\"\n{nc}[pose]\ncamera = {{ x = 901000.0, y = 250000.0, z = 30.0 }}\n\
             yaw = 0\npitch = -5\n[surface]\nheight = 0.0\n"
        );
        let cfg = parse(&text).unwrap();
        assert!(
            (cfg.pose.camera.lat_deg - 35.96).abs() < 0.01,
            "{:?}",
            cfg.pose.camera
        );
    }

    #[test]
    fn a_missing_geoid_grid_is_named() {
        // NAVD88 heights need a NOAA grid Debian's proj-data lacks; where it
        // is installed this file loads instead.
        let text = format!(
            "{LENS}[ellipsoid]\nname = \"GRS80\"\n[crs]\ndefinition = \"EPSG:32119+5703\"\n[pose]\n\
             camera = {{ x = 901000.0, y = 250000.0, z = 30.0 }}\nyaw = 0\npitch = -5\n[surface]\nheight = 0.0\n"
        );
        match parse(&text) {
            Err(e) => assert!(
                e.starts_with(
                    "crs.definition: CRS \"EPSG:32119+5703\": heights in NAVD88 height need"
                ) && e.contains("us_noaa_g2018u0.tif"),
                "{e}"
            ),
            // A NAVD88 grid is installed: N (about −35 m in North Carolina)
            // must then have been applied.
            Ok(cfg) => assert!(
                (cfg.pose.camera.h_m - 30.0).abs() > 20.0,
                "{:?}",
                cfg.pose.camera
            ),
        }
    }

    #[test]
    fn the_example_of_camera_file_md_loads() {
        let doc = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../docs/camera-file.md"
        ))
        .unwrap();
        let start = doc.find("```toml\n[crs]\n").expect("the [crs] example") + 8;
        let example = &doc[start..start + doc[start..].find("```").unwrap()];
        let text = format!("{LENS}{example}[surface]\nheight = 31.4\n");
        let camera = shorefix_config::load_str(&text).unwrap_or_else(|e| panic!("{e}"));
        let Attitude::Explicit { pitch_deg, .. } = camera.config().pose.attitude else {
            panic!("not an explicit pose");
        };
        assert!((pitch_deg - -6.0).abs() < 1e-12);
    }
}
