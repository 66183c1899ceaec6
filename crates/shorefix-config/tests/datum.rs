//! Height datums in the camera file: orthometric + N and levels above
//! a named datum give exactly the ellipsoidal result of the same heights given
//! directly; bad datums are named errors.

use shorefix_config::{load_str, parse_file};

fn camera(datum: &str, cam_h: &str, target_h: &str, surface: &str) -> String {
    format!(
        r#"{datum}
[camera]
width = 1920
height = 1080
fx = 2200.0
fy = 2201.5
cx = 959.5
cy = 539.5
distortion = [-0.12, 0.03]

[pose]
camera = {{ lat = 54.5330, lon = 18.5630, {cam_h} }}
target = {{ lat = 54.5420, lon = 18.5900, {target_h} }}

[surface]
refraction = 0.13
{surface}
"#
    )
}

#[test]
fn orthometric_and_datum_levels_equal_the_ellipsoidal_result() {
    for n in [29.078785, -17.25, 0.0, 47.9] {
        for (datum_name, z) in [("LAT", -0.52), ("CD", 0.31), ("geoid", 0.0)] {
            let level = 0.8;
            let h_water = level + z + n;
            let h_cam = 73.0;
            let direct = camera(
                "",
                &format!("h = {h_cam:?}"),
                &format!("h = {h_water:?}"),
                &format!("height = {h_water:?}"),
            );
            let datum = format!(
                "[datum]\ngeoid_undulation = {n:?}\nvertical = {{ LAT = -0.52, CD = 0.31 }}"
            );
            let given = camera(
                &datum,
                &format!("orthometric = {:?}", h_cam - n),
                &format!("orthometric = {:?}", h_water - n),
                &format!("level = {level:?}\ndatum = \"{datum_name}\""),
            );
            let a = load_str(&direct).expect("direct");
            let b = load_str(&given).unwrap_or_else(|e| panic!("{e}"));
            assert!(
                (a.surface_height() - b.surface_height()).abs() < 1e-12,
                "{} vs {}",
                a.surface_height(),
                b.surface_height()
            );
            for &(u, v) in &[(960.0, 700.0), (100.25, 1000.5), (1800.0, 560.0)] {
                let (fa, fb) = (a.locate(u, v).expect("sea"), b.locate(u, v).expect("sea"));
                assert!(
                    (fa.east_m - fb.east_m).abs() < 1e-6 && (fa.north_m - fb.north_m).abs() < 1e-6,
                    "N {n} {datum_name}: {fa:?} vs {fb:?}"
                );
                assert!((fa.h_m - fb.h_m).abs() < 1e-6);
            }
        }
    }
}

#[test]
fn geoid_grid_gives_n_at_the_camera() {
    let text = camera(
        "[datum]\ngeoid_grid = \"egm96_15.gtx\"",
        "orthometric = 43.92",
        "h = 31.4",
        "level = 0.0\ndatum = \"geoid\"",
    );
    let parsed =
        parse_file(&text, None).expect("egm96_15.gtx from proj-data (installed by scripts/test)");
    let u = parsed.undulation.expect("undulation");
    let grid = shorefix_geoid::Grid::find("egm96_15.gtx", None).expect("grid");
    assert_eq!(u.n_m, grid.undulation(54.5330, 18.5630).expect("N"));
    assert!(u.grid.expect("path").ends_with("egm96_15.gtx"));
    assert!((parsed.config.pose.camera.h_m - (43.92 + u.n_m)).abs() < 1e-12);
    assert_eq!(parsed.config.surface.height_m, Some(u.n_m));
}

#[track_caller]
fn fails(text: &str, field: &str) {
    let e = load_str(text)
        .err()
        .unwrap_or_else(|| panic!("accepted; expected an error naming {field}"))
        .0;
    assert!(e.starts_with(field), "{e} does not start with {field}");
}

#[test]
fn bad_datums_are_named() {
    let n = "[datum]\ngeoid_undulation = 29.0\nvertical = { LAT = -0.5 }";
    fails(
        &camera(n, "h = 73.0", "h = 31.4", "level = 0.5\ndatum = \"MLLW\""),
        "surface.datum",
    );
    fails(
        &camera("", "h = 73.0", "h = 31.4", "level = 0.5"),
        "surface.level",
    );
    fails(
        &camera("", "orthometric = 44.0", "h = 31.4", ""),
        "pose.camera.orthometric",
    );
    fails(
        &camera(n, "h = 73.0, orthometric = 44.0", "h = 31.4", ""),
        "pose.camera.h",
    );
    fails(
        &camera(n, "h = 73.0", "h = 31.4", "level = 0.5\nheight = 31.4"),
        "surface.level",
    );
    fails(
        &camera(n, "h = 73.0", "h = 31.4", "datum = \"LAT\""),
        "surface.level",
    );
    fails(
        &camera(
            "[datum]\ngeoid_undulation = 29.0\ngeoid_grid = \"egm96_15.gtx\"",
            "h = 73.0",
            "h = 31.4",
            "",
        ),
        "datum.geoid_grid",
    );
    fails(
        &camera(
            "[datum]\ngeoid_grid = \"nowhere.gtx\"",
            "h = 73.0",
            "h = 31.4",
            "",
        ),
        "datum.geoid_grid",
    );
    fails(
        &camera(
            "[datum]\ngeoid_undulation = 29.0\nwhatever = 1",
            "h = 73.0",
            "h = 31.4",
            "",
        ),
        "datum",
    );
    // A level at or above the camera: 73 m ellipsoidal camera, water at 45 + 29 = 74 m.
    fails(
        &camera(n, "h = 73.0", "h = 31.4", "level = 45.0\ndatum = \"geoid\""),
        "pose.camera.h",
    );
}

#[test]
fn surface_reference_is_the_datum_of_the_level() {
    use shorefix_core::HeightRef;
    let n = "[datum]\ngeoid_undulation = 29.0\nvertical = { LAT = -0.52 }";
    let of = |surface: &str| {
        parse_file(&camera(n, "h = 73.0", "h = 31.4", surface), None)
            .expect("valid")
            .surface_reference
    };
    assert_eq!(
        of("level = 0.5\ndatum = \"LAT\""),
        HeightRef::AboveDatum { offset_m: -0.52 }
    );
    assert_eq!(of("level = 0.5"), HeightRef::Orthometric);
    assert_eq!(
        of("level = 30.5\ndatum = \"ellipsoid\""),
        HeightRef::Ellipsoidal
    );
    assert_eq!(of("height = 31.4"), HeightRef::Ellipsoidal);
    assert_eq!(of(""), HeightRef::Ellipsoidal);
}
