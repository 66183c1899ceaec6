//! The camera file's `crs` and `vertical` (top level and in `[pose]`):
//! points as (x, y, z) in a CRS and CIRN attitudes, against pyproj's numbers
//! (`crates/shorefix-geo/tests/data`, made by its `gen_crs_vectors.py`).
//! Without the `crs` feature, each key is an error saying so.

const LENS: &str =
    "[camera]\nwidth = 1920\nheight = 1080\nfx = 2200.0\nfy = 2200.0\ncx = 959.5\ncy = 539.5\n";

#[cfg(not(feature = "crs"))]
#[test]
fn without_the_feature_crs_is_an_error_naming_it() {
    let pose = "camera = { x = 1.0, y = 2.0, z = 3.0 }\nyaw = 0\npitch = -5\n";
    for (top, in_pose, key) in [
        ("crs = \"EPSG:32634\"\n", "", "crs"),
        ("vertical = \"EPSG:5773\"\n", "", "vertical"),
        ("", "crs = \"EPSG:32634\"\n", "pose.crs"),
        ("", "vertical = \"EPSG:5773\"\n", "pose.vertical"),
    ] {
        let text = format!("{top}{LENS}[pose]\n{in_pose}{pose}");
        let e = shorefix_config::parse(&text).unwrap_err().0;
        assert!(
            e.starts_with(&format!(
                "{key}: this build of shorefix does not read CRSs (shorefix-config's `crs` feature"
            )),
            "{e}"
        );
    }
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

    /// The Gdynia camera and target as x, y, z, with `top` before the lens
    /// and `in_pose` at the start of `[pose]`.
    fn gdynia_file(top: &str, in_pose: &str) -> String {
        let [c, t] = gdynia();
        format!(
            "{top}{LENS}[pose]\n{in_pose}\
             camera = {{ x = {}, y = {}, z = {} }}\ntarget = {{ x = {}, y = {}, z = {} }}\n",
            c[0], c[1], c[2], t[0], t[1], t[2]
        )
    }

    #[test]
    fn points_in_utm_with_egm96_heights_are_pyprojs_geodetic_points() {
        let [c, t] = gdynia();
        let cfg = parse(&gdynia_file("crs = \"EPSG:32634+5773\"\n", "")).unwrap();
        let cam = cfg.pose.camera;
        assert!((cam.lat_deg - c[3]).abs() < 1e-9 && (cam.lon_deg - c[4]).abs() < 1e-9);
        assert!((cam.h_m - c[5]).abs() < 1e-3, "{cam:?}");
        let Attitude::TwoPoint { target, .. } = cfg.pose.attitude else {
            panic!("not a two-point pose");
        };
        assert!((target.lat_deg - t[3]).abs() < 1e-9 && (target.lon_deg - t[4]).abs() < 1e-9);
        assert!((target.h_m - t[5]).abs() < 1e-3, "{target:?}");
        // The same points with the EGM96 heights named apart from UTM 34N,
        // or the keys in [pose], or [pose]'s over other top-level ones.
        for (top, in_pose) in [
            ("crs = \"EPSG:32634\"\nvertical = \"EPSG:5773\"\n", ""),
            ("", "crs = \"EPSG:32634+5773\"\n"),
            ("", "crs = \"EPSG:32634\"\nvertical = \"EPSG:5773\"\n"),
            ("crs = \"EPSG:32634\"\n", "vertical = \"EPSG:5773\"\n"),
            ("crs = \"EPSG:32633\"\n", "crs = \"EPSG:32634+5773\"\n"),
            (
                "crs = \"EPSG:32634\"\nvertical = \"EPSG:5773\"\n",
                "crs = \"EPSG:32634+5773\"\n",
            ),
        ] {
            let other = parse(&gdynia_file(top, in_pose)).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(other.pose, cfg.pose, "{top}{in_pose}");
        }
        // Without the EGM96 part, z is taken as ellipsoidal: N (about 30 m
        // at Gdynia) lower.
        let ellipsoidal = parse(&gdynia_file("crs = \"EPSG:32634\"\n", "")).unwrap();
        assert!((cam.h_m - ellipsoidal.pose.camera.h_m - 30.0).abs() < 2.0);
        let overridden = parse(&gdynia_file(
            "crs = \"EPSG:32634+5773\"\n",
            "crs = \"EPSG:32634\"\n",
        ))
        .unwrap();
        assert_eq!(overridden.pose, ellipsoidal.pose);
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

    fn cirn_yaw(top: &str, in_pose: &str) -> [f64; 3] {
        let text = format!(
            "{top}{LENS}[pose]\n{in_pose}\
             camera = {{ lat = 54.5, lon = 18.2, h = 60.0 }}\nazimuth = 250.0\ntilt = 80.0\nswing = 1.5\n\
             [surface]\nheight = 30.0\n"
        );
        let cfg = parse(&text).unwrap_or_else(|e| panic!("{e}"));
        let Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        } = cfg.pose.attitude
        else {
            panic!("not an explicit pose");
        };
        [yaw_deg, pitch_deg, roll_deg]
    }

    #[test]
    fn cirn_angles_become_yaw_pitch_roll_with_the_convergence() {
        let [yaw_deg, pitch_deg, roll_deg] = cirn_yaw("crs = \"EPSG:32634\"\n", "");
        let gamma = gamma_54_5_18_2();
        assert!(gamma < -2.0, "west of the central meridian: {gamma}");
        assert!(
            (yaw_deg - (250.0 + gamma)).abs() < 1e-8,
            "{yaw_deg} vs {gamma}"
        );
        assert!((pitch_deg - -10.0).abs() < 1e-12);
        assert!((roll_deg - -1.5).abs() < 1e-12);
        // The azimuth is against the grid north of [pose]'s crs: in
        // geographic coordinates grid north is true north (γ = 0), and
        // UTM 34N in [pose] wins over it at the top level.
        let [yaw_deg, ..] = cirn_yaw("crs = \"EPSG:4326\"\n", "");
        assert!((yaw_deg - 250.0).abs() < 1e-9, "{yaw_deg}");
        let [yaw_deg, ..] = cirn_yaw("crs = \"EPSG:4326\"\n", "crs = \"EPSG:32634\"\n");
        assert!((yaw_deg - (250.0 + gamma)).abs() < 1e-8, "{yaw_deg}");
    }

    /// γ of UTM 34N at (lat, lon) from GeographicLib (convergence.csv).
    fn gamma_utm34n(lat_lon: &str) -> f64 {
        let prefix = format!("EPSG:32634,{lat_lon},");
        data("convergence.csv")
            .lines()
            .find_map(|l| l.strip_prefix(prefix.as_str()))
            .expect("the row")
            .parse()
            .unwrap()
    }

    #[test]
    fn a_cirn_pose_is_written_back_as_cirn_with_the_convergence_at_the_new_camera() {
        // The azimuth against [pose]'s UTM 34N, not the top-level
        // geographic CRS; the camera moved east of the central meridian, so
        // the azimuth written is yaw − γ there.
        let text = format!(
            "crs = \"EPSG:4326\"\n{LENS}[pose]\ncrs = \"EPSG:32634\"\n\
             camera = {{ lat = 54.5, lon = 18.2, h = 60.0 }}\nazimuth = 250.0\ntilt = 80.0\n\
             swing = 1.5\n[surface]\nheight = 30.0\n"
        );
        let parsed = shorefix_config::parse_file(&text, None).unwrap_or_else(|e| panic!("{e}"));
        let mut config = parsed.config;
        config.pose.camera.lon_deg = 23.8;
        let written =
            shorefix_config::to_toml_as(&config, None, "", &parsed.conventions, None).unwrap();
        for key in ["yaw", "pitch", "roll"] {
            assert!(!written.contains(&format!("\n{key} = ")), "{written}");
        }
        let value = |key: &str| -> f64 {
            let line = written
                .lines()
                .find_map(|l| l.strip_prefix(&format!("{key} = ")))
                .unwrap_or_else(|| panic!("{key} in {written}"));
            line.parse().unwrap()
        };
        let want = 250.0 + gamma_utm34n("54.5,18.2") - gamma_utm34n("54.5,23.8");
        assert!((value("azimuth") - want).abs() < 1e-8, "{written}");
        assert!((value("tilt") - 80.0).abs() < 1e-12, "{written}");
        assert!((value("swing") - 1.5).abs() < 1e-12, "{written}");
        // Read back: the same pose and conventions.
        let back = shorefix_config::parse_file(&written, None).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back.conventions, parsed.conventions);
        let (
            Attitude::Explicit {
                yaw_deg: a,
                pitch_deg: b,
                roll_deg: c,
            },
            Attitude::Explicit {
                yaw_deg: x,
                pitch_deg: y,
                roll_deg: z,
            },
        ) = (back.config.pose.attitude, config.pose.attitude)
        else {
            panic!("not explicit poses");
        };
        for (got, was) in [(a, x), (b, y), (c, z)] {
            assert!((got - was).abs() < 1e-9, "{got} {was}");
        }
    }

    fn error(top: &str, pose: &str) -> String {
        let text = format!("{top}{LENS}[pose]\n{pose}\n[surface]\nheight = 30.0\n");
        let e = parse(&text).expect_err("an error");
        assert!(!e.contains('\n'), "{e}");
        e
    }

    #[test]
    fn errors_name_the_key() {
        let utm = "crs = \"EPSG:32634\"\n";
        let at = "camera = { lat = 54.5, lon = 18.2, h = 60.0 }";
        let e = error(
            "",
            "camera = { x = 1.0, y = 2.0, z = 3.0 }\nyaw = 0\npitch = -5",
        );
        assert_eq!(
            e,
            "pose.camera.x: x, y, z need crs (the CRS they are in; top level or in [pose])"
        );
        let e = error(
            utm,
            "camera = { x = 342318.8, y = 6045557.9 }\nyaw = 0\npitch = -5",
        );
        assert_eq!(
            e,
            "pose.camera.z: missing: a point in a crs needs x, y and z"
        );
        let e = error(
            utm,
            "camera = { x = 1.0, y = 2.0, z = 3.0, lat = 1.0 }\nyaw = 0\npitch = -5",
        );
        assert!(
            e.starts_with("pose.camera.x: give x, y, z (in a crs) or lat"),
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
    }

    #[test]
    fn errors_of_the_crs_keys_name_them() {
        let at = "camera = { lat = 54.5, lon = 18.2, h = 60.0 }";
        let starts = |top: &str, in_pose: &str, start: &str| {
            let e = error(top, &format!("{in_pose}{at}"));
            assert!(e.starts_with(start), "{top}{in_pose}: {e}");
        };
        let unknown = "CRS \"EPSG:999999\": PROJ cannot make a CRS of it";
        starts("crs = \"EPSG:999999\"\n", "", &format!("crs: {unknown}"));
        starts(
            "",
            "crs = \"EPSG:999999\"\n",
            &format!("pose.crs: {unknown}"),
        );
        // A wrong top-level crs is an error even where [pose] has its own.
        starts(
            "crs = \"EPSG:999999\"\n",
            "crs = \"EPSG:32634\"\n",
            &format!("crs: {unknown}"),
        );
        starts(
            "vertical = \"EPSG:5773\"\n",
            "",
            "vertical: the vertical datum of z for a horizontal-only crs: give crs too",
        );
        starts(
            "",
            "vertical = \"EPSG:5773\"\n",
            "pose.vertical: the vertical datum of z for a horizontal-only crs: give crs or pose.crs too",
        );
        let not_vertical = "CRS \"EPSG:32634\": vertical CRS \"EPSG:32633\" is a projected CRS";
        starts(
            "crs = \"EPSG:32634\"\nvertical = \"EPSG:32633\"\n",
            "",
            &format!("vertical: {not_vertical}"),
        );
        starts(
            "crs = \"EPSG:32634\"\n",
            "vertical = \"EPSG:32633\"\n",
            &format!("pose.vertical: {not_vertical}"),
        );
        starts(
            "",
            "crs = \"EPSG:32634+5773\"\nvertical = \"EPSG:5773\"\n",
            "pose.vertical: CRS \"EPSG:32634+5773\": a compound CRS has its own vertical part",
        );
        starts(
            "crs = \"garbage\"\n",
            "",
            "crs: CRS \"garbage\": PROJ cannot make a CRS of it",
        );
    }

    #[test]
    fn the_crs_must_be_on_the_files_ellipsoid() {
        // EPSG:32119 is on NAD83 (GRS 1980); the file's default is WGS 84.
        let nc = "crs = \"EPSG:32119\"\n";
        let e = error(
            nc,
            "camera = { lat = 35.2, lon = -75.6, h = 30.0 }\nyaw = 0\npitch = -5",
        );
        assert!(
            e.starts_with("crs: CRS \"EPSG:32119\" is on the ellipsoid GRS 1980"),
            "{e}"
        );
        assert!(e.ends_with("set [ellipsoid] to match"), "{e}");
        let e = error(
            "",
            &format!("{nc}camera = {{ lat = 35.2, lon = -75.6, h = 30.0 }}\nyaw = 0\npitch = -5"),
        );
        assert!(
            e.starts_with("pose.crs: CRS \"EPSG:32119\" is on the ellipsoid GRS 1980"),
            "{e}"
        );
        let text = format!(
            "{nc}{LENS}[ellipsoid]\nname = \"GRS80\"\n[pose]\ncamera = {{ x = 901000.0, y = 250000.0, z = 30.0 }}\n\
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
        let text = |top: &str| {
            format!(
                "{top}{LENS}[ellipsoid]\nname = \"GRS80\"\n[pose]\n\
                 camera = {{ x = 901000.0, y = 250000.0, z = 30.0 }}\nyaw = 0\npitch = -5\n[surface]\nheight = 0.0\n"
            )
        };
        for (top, start) in [
            (
                "crs = \"EPSG:32119+5703\"\n",
                "crs: CRS \"EPSG:32119+5703\": heights in NAVD88 height need",
            ),
            (
                "crs = \"EPSG:32119\"\nvertical = \"EPSG:5703\"\n",
                "vertical: CRS \"EPSG:32119\": heights in NAVD88 height need",
            ),
        ] {
            match parse(&text(top)) {
                Err(e) => assert!(
                    e.starts_with(start) && e.contains("us_noaa_g2018u0.tif"),
                    "{e}"
                ),
                // A NAVD88 grid is installed: N (about −35 m in North
                // Carolina) must then have been applied.
                Ok(cfg) => assert!(
                    (cfg.pose.camera.h_m - 30.0).abs() > 20.0,
                    "{:?}",
                    cfg.pose.camera
                ),
            }
        }
    }

    #[test]
    fn the_example_of_camera_file_md_loads() {
        let doc = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../docs/camera-file.md"
        ))
        .unwrap();
        let start = doc.find("```toml\ncrs = ").expect("the crs example") + 8;
        let example = &doc[start..start + doc[start..].find("```").unwrap()];
        let (top, pose) = example.split_once("[pose]\n").expect("a [pose]");
        let text = format!("{top}{LENS}[pose]\n{pose}[surface]\nheight = 31.4\n");
        let camera = shorefix_config::load_str(&text).unwrap_or_else(|e| panic!("{e}"));
        let Attitude::Explicit { pitch_deg, .. } = camera.config().pose.attitude else {
            panic!("not an explicit pose");
        };
        assert!((pitch_deg - -6.0).abs() < 1e-12);
    }
}
