//! `shorefix lut` as a user runs it: the summary line, the backend message,
//! and one-line errors with exit status 1.

use assert_cmd::Command;

/// The Gdynia test camera, 64 × 36 (tests/data/cameras/).
const TOML: &str = include_str!("../../../tests/data/cameras/gdynia-64x36.toml");

fn shorefix() -> Command {
    Command::cargo_bin("shorefix").expect("binary")
}

struct Run {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn run(args: &[&str]) -> Run {
    let out = shorefix().args(args).output().expect("runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn setup() -> (tempfile::TempDir, String, String) {
    let dir = tempfile::tempdir().expect("tempdir");
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, TOML).expect("camera file");
    let map = dir.path().join("map.exr");
    let s = |p: std::path::PathBuf| p.to_string_lossy().into_owned();
    (dir, s(cam), s(map))
}

#[test]
fn lut_cpu_writes_the_map_and_one_summary_line() {
    let (_dir, cam, map) = setup();
    let r = run(&["lut", &cam, "-o", &map, "--backend", "cpu"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{}", r.stdout);
    let l = lines[0];
    for part in [
        "64x36 = 2304 pixels",
        "% valid",
        "range ",
        " m, cpu backend",
        "compute ",
        "write ",
        "(zip)",
        "total ",
    ] {
        assert!(l.contains(part), "summary lacks {part:?}: {l}");
    }
    // The valid fraction and range in the summary are the map's.
    let lut = shorefix_lut::Lut::open(&map).expect("the map opens");
    let (camera, _) = shorefix_config::load(std::path::Path::new(&cam)).expect("camera");
    let valid = (0..36u32)
        .flat_map(|j| (0..64u32).map(move |i| (i, j)))
        .filter(|&(i, j)| camera.locate(f64::from(i), f64::from(j)).is_ok())
        .count();
    assert!(
        l.contains(&format!("{:.2} % valid", 100.0 * valid as f64 / 2304.0)),
        "{l}"
    );
    assert_eq!(lut.width(), 64);
    // Quiet on success: the backend asked for runs without a word on stderr.
    assert_eq!(r.stderr, "", "stderr of a successful --backend cpu run");
    assert!(
        !r.stderr.contains('\r'),
        "no progress bar off a terminal: {:?}",
        r.stderr
    );
}

#[test]
fn lut_auto_says_which_backend_it_used() {
    let (_dir, cam, map) = setup();
    let r = run(&["lut", &cam, "-o", &map, "--compression", "piz"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    // On success stderr is empty (a hardware GPU ran) or one short line
    // saying the CPU ran instead; no line from Vulkan's layers
    // ("XDG_RUNTIME_DIR is invalid …" on a headless machine).
    let said: Vec<&str> = r.stderr.lines().collect();
    assert!(said.len() <= 1, "{}", r.stderr);
    let backend = match said.first() {
        None => "gpu",
        Some(line) => {
            assert!(
                line.starts_with("shorefix: ") && line.ends_with(" — using the CPU"),
                "{line}"
            );
            assert!(line.chars().count() <= 100, "one short line: {line}");
            "cpu"
        }
    };
    assert!(r.stdout.contains(&format!(" m, {backend}")), "{}", r.stdout);
    assert!(r.stdout.contains("(piz)"), "{}", r.stdout);
}

fn one_line_error(args: &[&str], needle: &str) {
    let r = run(args);
    assert_eq!(r.code, Some(1), "{args:?}: {}", r.stderr);
    let lines: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| !l.ends_with(" — using the CPU"))
        .collect();
    assert_eq!(lines.len(), 1, "{args:?}: {}", r.stderr);
    assert!(lines[0].starts_with("shorefix: "), "{}", lines[0]);
    assert!(
        lines[0].contains(needle),
        "{args:?}: {} lacks {needle:?}",
        lines[0]
    );
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
}

#[test]
fn lut_bad_arguments_exit_1_with_one_line() {
    let (dir, cam, map) = setup();
    one_line_error(
        &["lut", &cam, "-o", &map, "--compression", "pxr24"],
        "PXR24",
    );
    one_line_error(&["lut", &cam, "-o", &map, "--compression", "dwaa"], "lossy");
    one_line_error(&["lut", &cam, "-o", &map, "--backend", "tpu"], "tpu");
    one_line_error(&["lut", &cam], "--output");
    one_line_error(
        &["lut", "no-such-camera.toml", "-o", &map],
        "no-such-camera.toml",
    );
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, TOML.replace("fx = 73.4", "fx = 0.0")).expect("write");
    one_line_error(&["lut", &bad.to_string_lossy(), "-o", &map], "camera.fx");
    let nowhere = dir.path().join("no/such/dir/map.exr");
    one_line_error(
        &[
            "lut",
            &cam,
            "-o",
            &nowhere.to_string_lossy(),
            "--backend",
            "cpu",
        ],
        "no/such/dir",
    );
    assert!(
        !std::path::Path::new(&map).exists(),
        "no map after failed runs"
    );
}

#[test]
fn lut_gpu_runs_on_an_adapter_or_fails_in_one_line_without_fallback() {
    let (_dir, cam, map) = setup();
    let r = run(&["lut", &cam, "-o", &map, "--backend", "gpu"]);
    let ours: Vec<&str> = r.stderr.lines().collect();
    match r.code {
        Some(0) => {
            assert_eq!(r.stderr, "", "quiet on success");
            assert!(r.stdout.contains("gpu ("), "{}", r.stdout);
            assert!(shorefix_lut::Lut::open(&map).is_ok());
        }
        code => {
            assert_eq!(code, Some(1), "{}", r.stderr);
            assert_eq!(ours.len(), 1, "{}", r.stderr);
            assert!(ours[0].contains("--backend gpu: "), "{}", ours[0]);
            assert!(
                !r.stderr.contains("using the CPU"),
                "no silent fallback: {}",
                r.stderr
            );
            assert!(!std::path::Path::new(&map).exists());
        }
    }
}

/// The test camera with a `[datum]` table and the surface given as a level
/// above chart datum CD (0.5 m below the geoid; N = 31.0 m).
fn datum_toml(surface_datum: &str) -> String {
    TOML.replace(
        "[pose]",
        "[datum]\ngeoid_undulation = 31.0\nvertical = { CD = -0.5 }\n[pose]",
    ) + &format!("[surface]\nlevel = 0.3\ndatum = \"{surface_datum}\"\n")
}

#[test]
fn lut_water_levels_writes_one_part_per_level_in_the_files_convention() {
    let (dir, _cam, map) = setup();
    // Levels above chart datum: h = L + Z_CD + N = L − 0.5 + 31.0.
    let cam = dir.path().join("cd.toml");
    std::fs::write(&cam, datum_toml("CD")).expect("camera file");
    let cam = cam.to_string_lossy().into_owned();
    let r = run(&[
        "lut",
        &cam,
        "-o",
        &map,
        "--backend",
        "cpu",
        "--water-levels",
        "-0.5, 0,0.75",
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines.len(), 4, "{}", r.stdout);
    assert!(
        lines[0].contains("level -0.5 m (30 m ellipsoidal)"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].contains("level 0 m (30.5 m ellipsoidal)"),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].contains("level 0.75 m (31.25 m ellipsoidal)"),
        "{}",
        lines[2]
    );
    assert!(
        lines[3].contains("3 levels, 64x36 = 2304 pixels each, cpu backend"),
        "{}",
        lines[3]
    );
    let layers = shorefix_lut::read_exr_layers(std::path::Path::new(&map)).expect("reads");
    let got: Vec<(f64, f64)> = layers
        .iter()
        .map(|l| {
            let lv = l.level.expect("level attributes");
            (lv.level, lv.level_h)
        })
        .collect();
    assert_eq!(got, vec![(-0.5, 30.0), (0.0, 30.5), (0.75, 31.25)]);
    // Each layer is the camera with its surface at that height, made
    // directly: compare with `locate` of a camera file giving the height.
    let lut = shorefix_lut::Lut::open(&map).expect("opens");
    for (level, h) in [(-0.5, 30.0), (0.75, 31.25)] {
        let text = TOML.to_owned() + &format!("[surface]\nheight = {h:?}\n");
        let direct = shorefix_config::load_str(&text).expect("camera");
        let fix = direct.locate(20.0, 30.0).expect("water");
        let s = lut.sample_at_level(20.0, 30.0, level).expect("sample");
        assert!(
            (s.east_m - fix.east_m).abs() < 2e-3 && (s.north_m - fix.north_m).abs() < 2e-3,
            "level {level}: {s:?} vs {fix:?}"
        );
    }
    // Ellipsoidal file: the levels are ellipsoidal heights.
    let (_d2, cam2, map2) = setup();
    let r = run(&[
        "lut",
        &cam2,
        "-o",
        &map2,
        "--backend",
        "cpu",
        "--water-levels",
        "31,31.5",
    ]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    let lut = shorefix_lut::Lut::open(&map2).expect("opens");
    let lv: Vec<(f64, f64)> = lut.levels().iter().map(|l| (l.level, l.level_h)).collect();
    assert_eq!(lv, vec![(31.0, 31.0), (31.5, 31.5)]);
}

#[test]
fn lut_water_levels_bad_input_exits_1_with_one_line() {
    let (dir, cam, map) = setup();
    for (levels, needle) in [
        ("a,b", "--water-levels: \"a\" is not a number"),
        ("31,,32", "--water-levels: empty entry"),
        ("31,x1", "--water-levels: \"x1\" is not a number"),
        ("", "--water-levels: empty entry"),
        ("nan", "--water-levels: \"nan\" is not a finite number"),
        ("31,inf", "--water-levels: \"inf\" is not a finite number"),
        ("31.5,31.5", "--water-levels: levels must increase strictly: 31.5 follows 31.5"),
        ("32,31", "--water-levels: levels must increase strictly: 31 follows 32"),
        ("31,73", "--water-levels: level 73 m (73 m ellipsoidal) is at or above the camera (73 m ellipsoidal)"),
        ("31,80.5", "--water-levels: level 80.5 m"),
    ] {
        one_line_error(
            &["lut", &cam, "-o", &map, "--backend", "cpu", "--water-levels", levels],
            needle,
        );
        assert!(!std::path::Path::new(&map).exists(), "{levels}: a map was written");
    }
    // In the file's convention: level 42.6 above CD is h = 42.6 − 0.5 + 31.0
    // = 73.1 m, above the 73 m camera.
    let cd = dir.path().join("cd.toml");
    std::fs::write(&cd, datum_toml("CD")).expect("camera file");
    let cd = cd.to_string_lossy().into_owned();
    one_line_error(
        &[
            "lut",
            &cd,
            "-o",
            &map,
            "--backend",
            "cpu",
            "--water-levels",
            "0,42.6",
        ],
        "--water-levels: level 42.6 m (73.1",
    );
    // An unknown datum in the camera file is the file's one-line error.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, datum_toml("MLLW")).expect("camera file");
    let bad = bad.to_string_lossy().into_owned();
    one_line_error(
        &[
            "lut",
            &bad,
            "-o",
            &map,
            "--backend",
            "cpu",
            "--water-levels",
            "0,0.5",
        ],
        "surface.datum: unknown datum \"MLLW\"",
    );
    assert!(!std::path::Path::new(&map).exists());
}

/// The test camera with an `[uncertainty]` table.
fn uncertainty_toml() -> String {
    format!("{TOML}[uncertainty]\nsigma_px = 0.5\nsigma_yaw = 0.02\nsigma_pitch = 0.01\nsigma_roll = 0.02\nsigma_camera_h = 0.3\nsigma_water = 0.1\n")
}

#[test]
fn lut_uncertainty_writes_sigma_channels_equal_to_the_core() {
    let (dir, _, map) = setup();
    let cam = dir.path().join("unc.toml");
    let text = uncertainty_toml();
    std::fs::write(&cam, &text).expect("camera file");
    let cam = cam.to_string_lossy().into_owned();
    let r = run(&["lut", &cam, "-o", &map, "--backend", "cpu", "--uncertainty"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert_eq!(r.stdout.lines().count(), 1, "{}", r.stdout);
    assert!(
        r.stdout
            .contains("cpu backend, sigma_along/sigma_cross on cpu"),
        "{}",
        r.stdout
    );
    let (channels, _) = shorefix_lut::read_exr(std::path::Path::new(&map)).expect("reads");
    let sigma = channels.sigma.as_ref().expect("sigma channels");
    let (camera, _) = shorefix_config::load(std::path::Path::new(&cam)).expect("camera");
    let sigmas = shorefix_config::uncertainty(&text)
        .expect("table")
        .expect("present");
    let mut valid = 0;
    for j in 0..36u32 {
        for i in 0..64u32 {
            let k = (j * 64 + i) as usize;
            match camera.locate_with_uncertainty(f64::from(i), f64::from(j), &sigmas) {
                Ok((_, u)) => {
                    valid += 1;
                    assert_eq!(sigma[0][k].to_bits(), (u.sigma_along_m as f32).to_bits());
                    assert_eq!(sigma[1][k].to_bits(), (u.sigma_cross_m as f32).to_bits());
                }
                Err(_) => assert!(sigma[0][k].is_nan() && sigma[1][k].is_nan()),
            }
        }
    }
    assert!(valid > 0);
    // Without the flag the same camera file makes a seven-channel map.
    let r = run(&["lut", &cam, "-o", &map, "--backend", "cpu"]);
    assert_eq!(r.code, Some(0), "{}", r.stderr);
    assert!(!r.stdout.contains("sigma"), "{}", r.stdout);
    let (channels, _) = shorefix_lut::read_exr(std::path::Path::new(&map)).expect("reads");
    assert!(channels.sigma.is_none());
}

#[test]
fn lut_uncertainty_errors_name_the_flag() {
    let (dir, cam, map) = setup();
    // No [uncertainty] table in the camera file.
    one_line_error(
        &["lut", &cam, "-o", &map, "--backend", "cpu", "--uncertainty"],
        "--uncertainty: ",
    );
    one_line_error(
        &["lut", &cam, "-o", &map, "--backend", "cpu", "--uncertainty"],
        "no [uncertainty] table",
    );
    let unc = dir.path().join("unc.toml");
    std::fs::write(&unc, uncertainty_toml()).expect("camera file");
    let unc = unc.to_string_lossy().into_owned();
    one_line_error(
        &[
            "lut",
            &unc,
            "-o",
            &map,
            "--backend",
            "cpu",
            "--uncertainty",
            "--water-levels",
            "31,32",
        ],
        "--uncertainty: not available with --water-levels",
    );
    // A bad σ in the table.
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        uncertainty_toml().replace("sigma_px = 0.5", "sigma_px = -1.0"),
    )
    .expect("camera file");
    one_line_error(
        &[
            "lut",
            &bad.to_string_lossy(),
            "-o",
            &map,
            "--backend",
            "cpu",
            "--uncertainty",
        ],
        "--uncertainty: ",
    );
    assert!(
        !std::path::Path::new(&map).exists(),
        "no map after failed runs"
    );
}

/// A camera file whose geoid grid lies beside it (not in PROJ's folders nor
/// the working directory) makes a map with σ channels, from another working
/// directory, and the map opens without the grid: the writer records the
/// camera the command resolved, it does not resolve the text again.
#[test]
fn a_map_of_a_camera_with_its_grid_beside_it_is_written_from_anywhere() {
    let dir = tempfile::tempdir().expect("tempdir");
    let grid =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/egm96_baltic.tif");
    std::fs::copy(&grid, dir.path().join("site-grid.tif")).expect("grid");
    let text =
        uncertainty_toml().replace("[pose]", "[datum]\ngeoid_grid = \"site-grid.tif\"\n[pose]");
    let cam = dir.path().join("cam.toml");
    std::fs::write(&cam, text).expect("camera file");
    let elsewhere = tempfile::tempdir().expect("tempdir");
    let map = elsewhere.path().join("map.exr");
    let out = shorefix()
        .current_dir(elsewhere.path())
        .env("PROJ_DATA", elsewhere.path())
        .env("PROJ_LIB", elsewhere.path())
        .args([
            "lut",
            &cam.to_string_lossy(),
            "-o",
            "map.exr",
            "--backend",
            "cpu",
            "--uncertainty",
        ])
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    std::fs::remove_file(dir.path().join("site-grid.tif")).expect("grid removed");
    let lut = shorefix_lut::Lut::open(&map).expect("the map opens without its grid");
    assert_eq!(lut.width(), 64);
}
