//! Calibration against synthetic truth: a known camera makes the control
//! points and horizon points, seeded noise perturbs their pixels, and the
//! calibration must recover the camera within the σ it reports itself.

mod support;

use support::Rng;

use shorefix_core::calibrate::*;
use shorefix_core::*;

/// The Gdynia camera of `examples/cameras/gdynia.toml` (two-point pose, k = 0.13).
fn gdynia_config() -> CameraConfig {
    let mut c = support::gdynia_config();
    c.surface.refraction = 0.13;
    c
}

/// The "true" camera: the two-point pose turned by (0.4°, −0.15°, 0.6°), as an
/// explicit pose at the same surface height.
fn truth_config(start: &CameraConfig) -> CameraConfig {
    let cam = Camera::new(start).expect("valid");
    let a = explicit_angles(&cam);
    let mut c = *start;
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: a.yaw_deg + 0.4,
        pitch_deg: a.pitch_deg - 0.15,
        roll_deg: a.roll_deg + 0.6,
    };
    c.surface.height_m = Some(cam.surface_height());
    c
}

/// The first row below the horizon at column u (locate's own boundary), by
/// bisection.
fn horizon_row(cam: &Camera, u: f64) -> f64 {
    let (mut sky, mut sea) = (-2000.0, f64::from(cam.lens().height) - 0.5);
    assert!(cam.locate(u, sky).is_err() && cam.locate(u, sea).is_ok());
    for _ in 0..80 {
        let mid = 0.5 * (sky + sea);
        if cam.locate(u, mid).is_ok() {
            sea = mid;
        } else {
            sky = mid;
        }
    }
    sea
}

/// Noise-free control points seen by `truth`: sea points at a spread of
/// pixels below the horizon, and a few raised 6–12 m (beacons, pier lights).
fn exact_points(truth: &Camera) -> (Vec<ControlPoint>, Vec<HorizonPoint>) {
    let pixels = [
        (130.0, 760.0),
        (520.0, 640.0),
        (960.0, 600.0),
        (1410.0, 655.0),
        (1790.0, 820.0),
        (310.0, 1010.0),
        (1040.0, 905.0),
        (1650.0, 1040.0),
        (700.0, 560.0),
        (1250.0, 570.0),
    ];
    let mut cps = Vec::new();
    for (k, &(u, v)) in pixels.iter().enumerate() {
        let f = truth.locate(u, v).expect("sea pixel");
        let raise = if k % 3 == 1 { 6.0 + k as f64 } else { 0.0 };
        let g = Geodetic::new(f.lat_deg, f.lon_deg, f.h_m + raise);
        let px = truth.project(g.lat_deg, g.lon_deg, g.h_m).expect("visible");
        cps.push(ControlPoint {
            u: px.u,
            v: px.v,
            point: g,
            sigma_px: None,
        });
    }
    let hps = [80.0, 480.0, 900.0, 1400.0, 1850.0]
        .iter()
        .map(|&u| HorizonPoint {
            u,
            v: horizon_row(truth, u),
            sigma_px: None,
        })
        .collect();
    (cps, hps)
}

fn noisy(
    cps: &[ControlPoint],
    hps: &[HorizonPoint],
    sigma: f64,
    rng: &mut Rng,
) -> (Vec<ControlPoint>, Vec<HorizonPoint>) {
    let c = cps
        .iter()
        .map(|p| ControlPoint {
            u: p.u + sigma * rng.normal(),
            v: p.v + sigma * rng.normal(),
            ..*p
        })
        .collect();
    // The horizon is nearly level: noise across it is noise in v.
    let h = hps
        .iter()
        .map(|p| HorizonPoint {
            v: p.v + sigma * rng.normal(),
            ..*p
        })
        .collect();
    (c, h)
}

fn run(
    start: &CameraConfig,
    cps: &[ControlPoint],
    hps: &[HorizonPoint],
    options: &Options,
) -> Result<Calibration, CalibrateError> {
    let mut res = vec![Residual::default(); cps.len() + hps.len()];
    let mut scratch = vec![PointKey::default(); cps.len() + hps.len()];
    calibrate(start, cps, hps, options, &mut res, &mut scratch)
}

#[test]
fn explicit_angles_rebuild_the_rotation() {
    for normal in [Normal::Geodetic, Normal::Geocentric] {
        let mut c = gdynia_config();
        c.surface.normal = normal;
        if let Attitude::TwoPoint { roll_deg, .. } = &mut c.pose.attitude {
            *roll_deg = 2.5;
        }
        let cam = Camera::new(&c).expect("valid");
        let a = explicit_angles(&cam);
        let mut e = c;
        e.pose.attitude = Attitude::Explicit {
            yaw_deg: a.yaw_deg,
            pitch_deg: a.pitch_deg,
            roll_deg: a.roll_deg,
        };
        e.surface.height_m = Some(0.0);
        let r = Camera::new(&e).expect("valid").rotation() - cam.rotation();
        let worst = r.to_cols_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        assert!(worst < 1e-14, "{normal:?}: {worst:e}");
    }
}

#[test]
fn horizon_model_matches_locates_own_horizon() {
    // The dip formula against the boundary where locate stops finding water,
    // for refraction 0, 0.13 and 0.5, at five columns.
    for k in [0.0, 0.13, 0.5] {
        let mut c = truth_config(&gdynia_config());
        c.surface.refraction = k;
        let cam = Camera::new(&c).expect("valid");
        for u in [0.0, 400.0, 959.5, 1500.0, 1919.0] {
            let v = horizon_row(&cam, u);
            let (du, dv) = horizon_residual(&cam, u, v).expect("residual");
            let off = du.hypot(dv);
            println!("k {k} u {u}: locate's horizon is {off:.2e} px from the predicted one");
            assert!(
                off < 1e-3,
                "k {k} u {u}: {off} px from the predicted horizon"
            );
            // One pixel above, the residual is one pixel (the horizon is ~level).
            let (du, dv) = horizon_residual(&cam, u, v - 1.0).expect("residual");
            support::assert_near("1 px off", du.hypot(dv), 1.0, 0.02);
        }
    }
}

#[test]
fn noise_free_points_give_the_truth_back_for_every_free_set() {
    let start = gdynia_config();
    let mut truth = truth_config(&start);
    truth.pose.camera = Geodetic::new(54.53312, 18.56270, 74.3);
    truth.lens.fx = 2213.0;
    truth.lens.fy = 2213.0;
    truth.lens.distortion.0[0] = -0.105;
    for free in [
        Free::default(),
        Free {
            height: true,
            ..Free::default()
        },
        Free {
            focal: true,
            k1: true,
            ..Free::default()
        },
        Free {
            position: true,
            focal: true,
            k1: true,
            ..Free::default()
        },
    ] {
        // The truth for what is not freed is the start's.
        let mut t = truth;
        if !free.position {
            t.pose.camera.lat_deg = 54.5330;
            t.pose.camera.lon_deg = 18.5630;
        }
        if !(free.position || free.height) {
            t.pose.camera.h_m = 73.0;
        }
        if !free.focal {
            t.lens.fx = 2200.0;
            t.lens.fy = 2200.0;
        }
        if !free.k1 {
            t.lens.distortion.0[0] = -0.12;
        }
        let tcam = Camera::new(&t).expect("valid");
        let (cps, hps) = exact_points(&tcam);
        let options = Options {
            free,
            ..Options::default()
        };
        let cal = run(&start, &cps, &hps, &options).expect("calibrates");
        let Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        } = t.pose.attitude
        else {
            unreachable!()
        };
        let what = format!("{free:?}");
        support::assert_near(&format!("{what} yaw"), cal.yaw_deg, yaw_deg, 1e-6);
        support::assert_near(&format!("{what} pitch"), cal.pitch_deg, pitch_deg, 1e-6);
        support::assert_near(&format!("{what} roll"), cal.roll_deg, roll_deg, 1e-6);
        let c = cal.config;
        support::assert_near(&what, c.pose.camera.h_m, t.pose.camera.h_m, 1e-4);
        support::assert_near(&what, c.pose.camera.lat_deg, t.pose.camera.lat_deg, 1e-9);
        support::assert_near(&what, c.pose.camera.lon_deg, t.pose.camera.lon_deg, 1e-9);
        support::assert_near(&what, c.lens.fx, t.lens.fx, 1e-4);
        support::assert_near(&what, c.lens.fy, t.lens.fy, 1e-4);
        support::assert_near(&what, c.lens.distortion.0[0], t.lens.distortion.0[0], 1e-6);
        // The horizon points come from locate's boundary, which the dip model
        // meets to ~1e-5 px (`horizon_model_matches_locates_own_horizon`).
        assert!(cal.rms_px < 1e-4, "{what}: rms {}", cal.rms_px);
        // The calibrated file locates like the truth.
        let fix = cal
            .camera()
            .expect("valid")
            .locate(900.0, 800.0)
            .expect("sea");
        let want = tcam.locate(900.0, 800.0).expect("sea");
        let d = support::ground_distance_m(fix.lat_deg, fix.lon_deg, want.lat_deg, want.lon_deg);
        assert!(d < 1e-3, "{what}: {d} m");
    }
}

/// 200 seeded trials: the recovered angles' error against the reported σ.
struct Stats {
    covered: [usize; 3],
    err2: [f64; 3],
    sigma2: [f64; 3],
    trials: usize,
}

fn trials(free: Free, n: usize, seed: u64) -> Stats {
    let start = gdynia_config();
    let truth_c = truth_config(&start);
    let truth = Camera::new(&truth_c).expect("valid");
    let Attitude::Explicit {
        yaw_deg,
        pitch_deg,
        roll_deg,
    } = truth_c.pose.attitude
    else {
        unreachable!()
    };
    let want = [yaw_deg, pitch_deg, roll_deg];
    let (cps, hps) = exact_points(&truth);
    let sigma = 0.5;
    let options = Options {
        free,
        default_sigma_px: sigma,
        ..Options::default()
    };
    let mut rng = Rng(seed);
    let mut s = Stats {
        covered: [0; 3],
        err2: [0.0; 3],
        sigma2: [0.0; 3],
        trials: n,
    };
    for _ in 0..n {
        let (c, h) = noisy(&cps, &hps, sigma, &mut rng);
        let cal = run(&start, &c, &h, &options).expect("calibrates");
        let got = [cal.yaw_deg, cal.pitch_deg, cal.roll_deg];
        let sig = [cal.sigma.yaw_deg, cal.sigma.pitch_deg, cal.sigma.roll_deg];
        for k in 0..3 {
            let e = got[k] - want[k];
            if e.abs() <= 3.0 * sig[k] {
                s.covered[k] += 1;
            }
            s.err2[k] += e * e;
            s.sigma2[k] += sig[k] * sig[k];
        }
    }
    s
}

fn check(s: &Stats, what: &str) {
    for (k, name) in ["yaw", "pitch", "roll"].iter().enumerate() {
        let coverage = s.covered[k] as f64 / s.trials as f64;
        let empirical = (s.err2[k] / s.trials as f64).sqrt();
        let reported = (s.sigma2[k] / s.trials as f64).sqrt();
        let ratio = reported / empirical;
        println!(
            "{what} {name}: within 3 sigma {:.1} %, empirical {empirical:.3e} deg, reported {reported:.3e} deg, ratio {ratio:.3}",
            100.0 * coverage
        );
        assert!(coverage >= 0.95, "{what} {name}: coverage {coverage}");
        assert!(
            (0.8..=1.2).contains(&ratio),
            "{what} {name}: reported/empirical {ratio}"
        );
    }
}

#[test]
fn attitude_is_recovered_within_its_reported_sigma() {
    let s = trials(Free::default(), 200, 0x5eed_0001);
    check(&s, "attitude");
}

#[test]
fn attitude_height_and_focal_within_their_reported_sigma() {
    let free = Free {
        height: true,
        focal: true,
        ..Free::default()
    };
    let s = trials(free, 200, 0x5eed_0002);
    check(&s, "attitude+height+focal");
}

#[test]
fn residuals_are_reported_per_point_in_pixels_and_metres() {
    let start = gdynia_config();
    let truth = Camera::new(&truth_config(&start)).expect("valid");
    let (mut cps, hps) = exact_points(&truth);
    // One control point off by (3, −4) px: its residual is about that.
    cps[2].u += 3.0;
    cps[2].v -= 4.0;
    let mut res = vec![Residual::default(); cps.len() + hps.len()];
    let mut scratch = vec![PointKey::default(); cps.len() + hps.len()];
    let cal = calibrate(
        &start,
        &cps,
        &hps,
        &Options::default(),
        &mut res,
        &mut scratch,
    )
    .expect("calibrates");
    let r = res[2];
    assert!(
        (r.du_px + 3.0).abs() < 1.0 && (r.dv_px - 4.0).abs() < 1.0,
        "{r:?}"
    );
    support::assert_near("px", r.px, r.du_px.hypot(r.dv_px), 1e-12);
    let m = r.metres.expect("a sea point");
    // ~5 px at ~1.3 km from a 42 m camera: metres, not millimetres or kilometres.
    assert!(m > 1.0 && m < 100.0, "{m} m");
    assert!(
        res[cps.len()].metres.is_none(),
        "horizon points have no metres"
    );
    let rms = (res.iter().map(|r| r.px * r.px).sum::<f64>() / res.len() as f64).sqrt();
    support::assert_near("rms", cal.rms_px, rms, 1e-12);
    assert_eq!(cal.equations, 2 * cps.len() + hps.len());
    assert_eq!(cal.parameters, 3);
}

#[test]
fn given_sigma_is_not_rescaled() {
    let start = gdynia_config();
    let truth = Camera::new(&truth_config(&start)).expect("valid");
    let (cps, hps) = exact_points(&truth);
    let (c, h) = noisy(&cps, &hps, 0.5, &mut Rng(7));
    let given = Options {
        covariance: CovarianceScale::Given,
        default_sigma_px: 0.5,
        ..Options::default()
    };
    let a = run(&start, &c, &h, &given).expect("calibrates");
    let post = run(
        &start,
        &c,
        &h,
        &Options {
            covariance: CovarianceScale::APosteriori,
            ..given
        },
    )
    .expect("calibrates");
    support::assert_near(
        "post = given * s0",
        post.sigma.yaw_deg,
        a.sigma.yaw_deg * a.sigma0,
        1e-12 * a.sigma.yaw_deg,
    );
}

// ---- every degenerate input has its error ----

fn setup() -> (CameraConfig, Vec<ControlPoint>, Vec<HorizonPoint>) {
    let start = gdynia_config();
    let truth = Camera::new(&truth_config(&start)).expect("valid");
    let (cps, hps) = exact_points(&truth);
    (start, cps, hps)
}

#[test]
fn too_few_points() {
    let (start, cps, _) = setup();
    let e = run(&start, &cps[..1], &[], &Options::default()).unwrap_err();
    assert_eq!(
        e,
        CalibrateError::TooFewPoints {
            needed: 4,
            given: 2
        }
    );
    let free = Free {
        position: true,
        focal: true,
        ..Free::default()
    };
    let e = run(
        &start,
        &cps[..3],
        &[],
        &Options {
            free,
            ..Options::default()
        },
    )
    .unwrap_err();
    assert_eq!(
        e,
        CalibrateError::TooFewPoints {
            needed: 8,
            given: 6
        }
    );
    assert!(e.to_string().starts_with("too few points"), "{e}");
}

#[test]
fn horizon_points_alone_cannot_give_yaw() {
    let (start, _, hps) = setup();
    let e = run(&start, &[], &hps, &Options::default()).unwrap_err();
    assert_eq!(e, CalibrateError::NoControlPoint);
}

#[test]
fn coincident_control_points() {
    let (start, mut cps, hps) = setup();
    let mut dup = cps[1];
    dup.u += 2.0; // the same world point clicked twice
    cps.push(dup);
    let e = run(&start, &cps, &hps, &Options::default()).unwrap_err();
    assert_eq!(
        e,
        CalibrateError::CoincidentPoints {
            first: 1,
            second: 10
        }
    );
}

#[test]
fn coincident_horizon_points() {
    let (start, cps, mut hps) = setup();
    hps.push(hps[0]);
    let e = run(&start, &cps, &hps, &Options::default()).unwrap_err();
    assert_eq!(
        e,
        CalibrateError::CoincidentPoints {
            first: 10,
            second: 15
        }
    );
}

#[test]
fn collinear_control_points_with_the_position_free() {
    let (start, _, _) = setup();
    let truth = Camera::new(&truth_config(&start)).expect("valid");
    // Five buoys on one straight line on the water (in ECEF), seen by the truth.
    let ell = Ellipsoid::WGS84;
    let a = ell.to_ecef(Geodetic::new(54.5400, 18.5800, 31.4));
    let b = ell.to_ecef(Geodetic::new(54.5450, 18.6000, 31.4));
    let cps: Vec<ControlPoint> = (0..5)
        .map(|i| {
            let g = ell.to_geodetic(a + (b - a) * (i as f64 / 4.0));
            let px = truth.project(g.lat_deg, g.lon_deg, g.h_m).expect("visible");
            ControlPoint {
                u: px.u,
                v: px.v,
                point: g,
                sigma_px: None,
            }
        })
        .collect();
    let free = Free {
        position: true,
        ..Free::default()
    };
    let e = run(
        &start,
        &cps,
        &[],
        &Options {
            free,
            ..Options::default()
        },
    )
    .unwrap_err();
    assert_eq!(e, CalibrateError::CollinearPoints);
}

#[test]
fn control_points_on_one_line_of_sight_leave_the_attitude_undetermined() {
    // Two different world points on the same ray (same pixel) and no horizon:
    // the camera may turn about that ray.
    let (start, _, _) = setup();
    let truth = Camera::new(&truth_config(&start)).expect("valid");
    let ell = Ellipsoid::WGS84;
    let near = truth.locate(700.0, 900.0).expect("sea");
    let pn = ell.to_ecef(Geodetic::new(near.lat_deg, near.lon_deg, near.h_m));
    let pc = truth.centre();
    let mut cps = Vec::new();
    for t in [0.5, 0.8] {
        let g = ell.to_geodetic(pc + (pn - pc) * t);
        let px = truth.project(g.lat_deg, g.lon_deg, g.h_m).expect("visible");
        cps.push(ControlPoint {
            u: px.u,
            v: px.v,
            point: g,
            sigma_px: None,
        });
    }
    let given = Options {
        covariance: CovarianceScale::Given,
        ..Options::default()
    };
    let e = run(&start, &cps, &[], &given).unwrap_err();
    assert!(matches!(e, CalibrateError::Degenerate { .. }), "{e:?}");
    assert!(e.to_string().starts_with("degenerate geometry"), "{e}");
}

#[test]
fn invalid_and_invisible_points() {
    let (start, mut cps, mut hps) = setup();
    let mut bad = cps.clone();
    bad[4].point.lat_deg = f64::NAN;
    let e = run(&start, &bad, &hps, &Options::default()).unwrap_err();
    assert_eq!(e, CalibrateError::InvalidPoint { index: 4 });
    let mut bad = cps.clone();
    bad[0].sigma_px = Some(0.0);
    let e = run(&start, &bad, &hps, &Options::default()).unwrap_err();
    assert_eq!(e, CalibrateError::InvalidPoint { index: 0 });
    hps[1].u = f64::INFINITY;
    let e = run(&start, &cps, &hps, &Options::default()).unwrap_err();
    assert_eq!(e, CalibrateError::InvalidPoint { index: 11 });
    hps[1].u = 480.0;
    // A point behind the camera (it looks north-east; this is south-west).
    cps[3].point = Geodetic::new(54.52, 18.54, 31.4);
    let e = run(&start, &cps, &hps, &Options::default()).unwrap_err();
    assert_eq!(e, CalibrateError::PointNotVisible { index: 3 });
}

#[test]
fn no_convergence_within_the_iteration_limit() {
    let (start, cps, hps) = setup();
    let options = Options {
        max_iterations: 1,
        ..Options::default()
    };
    let e = run(&start, &cps, &hps, &options).unwrap_err();
    assert_eq!(e, CalibrateError::NoConvergence);
    // The same problem converges with the default limit.
    let cal = run(&start, &cps, &hps, &Options::default()).expect("converges");
    assert!(cal.iterations > 1);
}

#[test]
fn bad_options_and_slice_length() {
    let (start, cps, hps) = setup();
    let mut res = vec![Residual::default(); 3];
    let mut scratch = vec![PointKey::default(); 15];
    let e = calibrate(
        &start,
        &cps,
        &hps,
        &Options::default(),
        &mut res,
        &mut scratch,
    )
    .unwrap_err();
    assert_eq!(e, CalibrateError::ResidualsLength { needed: 15 });
    let mut res = vec![Residual::default(); 15];
    let e = calibrate(
        &start,
        &cps,
        &hps,
        &Options::default(),
        &mut res,
        &mut scratch[..14],
    )
    .unwrap_err();
    assert_eq!(e, CalibrateError::ScratchLength { needed: 15 });
    let o = Options {
        default_sigma_px: -1.0,
        ..Options::default()
    };
    assert_eq!(
        run(&start, &cps, &hps, &o).unwrap_err(),
        CalibrateError::InvalidOptions
    );
    let mut c = start;
    c.lens.fx = 0.0;
    assert!(matches!(
        run(&c, &cps, &hps, &Options::default()).unwrap_err(),
        CalibrateError::Config(_)
    ));
}
