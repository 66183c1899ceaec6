//! First-order uncertainty against a Monte Carlo of 10 000 perturbed cameras:
//! each sample rebuilds the camera with `Camera::new` from perturbed angles,
//! heights and pixel (an independent path from the propagation's own
//! perturbed rays) and locates.

mod support;

use support::Rng;

use shorefix_core::calibrate::explicit_angles;
use shorefix_core::*;

/// A two-point camera turned into its explicit equivalent (explicit angles,
/// explicit surface height), so that perturbing its angles and heights is a
/// plain `Camera::new`.
fn explicit(mut c: CameraConfig) -> CameraConfig {
    let cam = Camera::new(&c).expect("valid");
    let a = explicit_angles(&cam);
    c.pose.attitude = Attitude::Explicit {
        yaw_deg: a.yaw_deg,
        pitch_deg: a.pitch_deg,
        roll_deg: a.roll_deg,
    };
    c.surface.height_m = Some(cam.surface_height());
    c
}

fn gdynia(model: SurfaceModel, k: f64) -> CameraConfig {
    let mut c = support::gdynia_config();
    c.pose.attitude = Attitude::TwoPoint {
        target: Geodetic::new(54.5420, 18.5900, 31.4),
        roll_deg: 0.7,
    };
    c.surface.model = model;
    c.surface.refraction = k;
    explicit(c)
}

const SIGMAS: Sigmas = Sigmas {
    px: 0.5,
    yaw_deg: 0.02,
    pitch_deg: 0.01,
    roll_deg: 0.02,
    camera_h_m: 0.3,
    water_m: 0.1,
};

/// Sample σ along and across (axes of the unperturbed fix) of `n` perturbed locates.
fn monte_carlo(c: &CameraConfig, u: f64, v: f64, s: &Sigmas, n: usize, seed: u64) -> (f64, f64) {
    let base = Camera::new(c).expect("valid").locate(u, v).expect("sea");
    let d = base.east_m.hypot(base.north_m);
    let (ae, an) = (base.east_m / d, base.north_m / d);
    let Attitude::Explicit {
        yaw_deg,
        pitch_deg,
        roll_deg,
    } = c.pose.attitude
    else {
        unreachable!()
    };
    let mut rng = Rng(seed);
    let (mut sa, mut sc, mut saa, mut scc) = (0.0, 0.0, 0.0, 0.0);
    let mut got = 0usize;
    for _ in 0..n {
        let mut p = *c;
        p.pose.attitude = Attitude::Explicit {
            yaw_deg: yaw_deg + s.yaw_deg * rng.normal(),
            pitch_deg: pitch_deg + s.pitch_deg * rng.normal(),
            roll_deg: roll_deg + s.roll_deg * rng.normal(),
        };
        p.pose.camera.h_m += s.camera_h_m * rng.normal();
        p.surface.height_m = Some(c.surface.height_m.expect("explicit") + s.water_m * rng.normal());
        let (du, dv) = (s.px * rng.normal(), s.px * rng.normal());
        // East/north of frames at the same lat/lon differ only in their origin's
        // height: the horizontal components are comparable as they are.
        let f = Camera::new(&p)
            .expect("valid")
            .locate(u + du, v + dv)
            .expect("still on the sea");
        let (de, dn) = (f.east_m - base.east_m, f.north_m - base.north_m);
        let (a, cr) = (de * ae + dn * an, -de * an + dn * ae);
        sa += a;
        sc += cr;
        saa += a * a;
        scc += cr * cr;
        got += 1;
    }
    let m = got as f64;
    let var = |s: f64, ss: f64| (ss / m - (s / m) * (s / m)) * m / (m - 1.0);
    (var(sa, saa).sqrt(), var(sc, scc).sqrt())
}

/// The first row below the horizon at column u, by bisection on locate.
fn horizon_row(cam: &Camera, u: f64) -> f64 {
    let (mut sky, mut sea) = (-2000.0, f64::from(cam.lens().height) - 0.5);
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

fn compare(c: &CameraConfig, pixels: &[(&str, f64, f64)], seed: u64) {
    let cam = Camera::new(c).expect("valid");
    for &(name, u, v) in pixels {
        let (fix, unc) = cam.locate_with_uncertainty(u, v, &SIGMAS).expect("sea");
        let (mc_a, mc_c) = monte_carlo(c, u, v, &SIGMAS, 10_000, seed);
        let ra = unc.sigma_along_m / mc_a;
        let rc = unc.sigma_cross_m / mc_c;
        println!(
            "{name} ({u}, {v:.1}) range {:.0} m: along {:.3} m vs MC {mc_a:.3} m (ratio {ra:.3}), cross {:.3} m vs MC {mc_c:.3} m (ratio {rc:.3})",
            fix.range_m, unc.sigma_along_m, unc.sigma_cross_m
        );
        assert!((ra - 1.0).abs() < 0.10, "{name}: along ratio {ra}");
        assert!((rc - 1.0).abs() < 0.10, "{name}: cross ratio {rc}");
    }
}

#[test]
fn propagation_matches_monte_carlo_near_mid_far() {
    let c = gdynia(SurfaceModel::Ellipsoid, 0.13);
    let cam = Camera::new(&c).expect("valid");
    let far_v = horizon_row(&cam, 1300.0) + 15.0;
    compare(
        &c,
        &[
            ("near", 960.0, 1050.0),
            ("mid", 700.0, 640.0),
            ("far", 1300.0, far_v),
        ],
        0x0dd_ba11,
    );
}

#[test]
fn propagation_matches_monte_carlo_on_the_papers_plane() {
    let c = gdynia(SurfaceModel::Plane, 0.0);
    compare(&c, &[("plane mid", 1200.0, 700.0)], 0xfeed);
}

#[test]
fn each_source_alone_adds_in_quadrature() {
    let cam = Camera::new(&gdynia(SurfaceModel::Ellipsoid, 0.13)).expect("valid");
    let (u, v) = (700.0, 640.0);
    let one = |s: Sigmas| cam.locate_with_uncertainty(u, v, &s).expect("sea").1;
    let zero = one(Sigmas::default());
    assert_eq!((zero.sigma_along_m, zero.sigma_cross_m), (0.0, 0.0));
    let parts = [
        Sigmas {
            px: 0.5,
            ..Sigmas::default()
        },
        Sigmas {
            yaw_deg: 0.02,
            ..Sigmas::default()
        },
        Sigmas {
            pitch_deg: 0.01,
            ..Sigmas::default()
        },
        Sigmas {
            roll_deg: 0.02,
            ..Sigmas::default()
        },
        Sigmas {
            camera_h_m: 0.3,
            ..Sigmas::default()
        },
        Sigmas {
            water_m: 0.1,
            ..Sigmas::default()
        },
    ];
    let all = one(SIGMAS);
    let mut cov = [[0.0; 2]; 2];
    for p in parts {
        let c = one(p).covariance_en;
        for i in 0..2 {
            for j in 0..2 {
                cov[i][j] += c[i][j];
            }
        }
    }
    for i in 0..2 {
        for j in 0..2 {
            support::assert_near(
                "covariance",
                all.covariance_en[i][j],
                cov[i][j],
                1e-9 * cov[0][0].abs().max(cov[1][1].abs()),
            );
        }
    }
    // Yaw moves the point across the line of sight by range · σ_yaw (radians).
    let (fix, y) = cam
        .locate_with_uncertainty(
            u,
            v,
            &Sigmas {
                yaw_deg: 0.02,
                ..Sigmas::default()
            },
        )
        .expect("sea");
    let horizontal = fix.east_m.hypot(fix.north_m);
    support::assert_near(
        "yaw → cross",
        y.sigma_cross_m,
        horizontal * 0.02f64.to_radians(),
        1e-3 * y.sigma_cross_m,
    );
    assert!(
        y.sigma_along_m < 1e-5 * y.sigma_cross_m,
        "yaw is a pure turn: {y:?}"
    );
    // Water level moves it along only, by σ_w / tan(depression) to first order.
    let w = one(Sigmas {
        water_m: 0.1,
        ..Sigmas::default()
    });
    assert!(w.sigma_cross_m < 1e-3 * w.sigma_along_m, "{w:?}");
}

#[test]
fn sigmas_are_validated_by_name() {
    assert!(SIGMAS.validate().is_ok());
    let e = Sigmas {
        pitch_deg: -0.1,
        ..SIGMAS
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "uncertainty.sigma_pitch");
    let e = Sigmas {
        water_m: f64::NAN,
        ..SIGMAS
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "uncertainty.sigma_water");
}

#[test]
fn above_the_horizon_is_an_error_not_a_sigma() {
    let cam = Camera::new(&gdynia(SurfaceModel::Ellipsoid, 0.13)).expect("valid");
    assert_eq!(
        cam.locate_with_uncertainty(960.0, 10.0, &SIGMAS)
            .unwrap_err(),
        LocateError::AboveHorizon
    );
}
