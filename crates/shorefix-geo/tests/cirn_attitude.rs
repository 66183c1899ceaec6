//! CIRN/Argus azimuth/tilt/swing → yaw/pitch/roll, checked on the rotation
//! matrices: the camera's axes built from CIRN's own equations (its
//! `CIRNangles2R`, a Z-X-Z rotation, world to camera, in the CRS's grid
//! frame) and turned by γ into true-north ENU, against shorefix-core's
//! rotation from the converted yaw/pitch/roll (`pose::explicit_enu`).

use shorefix_core::pose::explicit_enu;
use shorefix_core::{DMat3, DVec3};
use shorefix_geo::{
    cirn_to_yaw_pitch_roll, yaw_pitch_roll_to_cirn, Cirn, Crs, CrsPoint, YawPitchRoll,
};

/// CIRN's R (world → camera) from azimuth a, tilt t, swing s (radians),
/// as CIRNangles2R writes it: its rows are the camera axes Xc (image
/// right to left), Yc (image bottom to top), Zc (out of the lens) in world
/// components (x grid east, y grid north, z up).
fn cirn_r(a: f64, t: f64, s: f64) -> [[f64; 3]; 3] {
    let (sa, ca) = a.sin_cos();
    let (st, ct) = t.sin_cos();
    let (ss, cs) = s.sin_cos();
    [
        [-ca * cs - sa * ct * ss, cs * sa - ss * ct * ca, -ss * st],
        [-ss * ca + cs * ct * sa, ss * sa + cs * ct * ca, cs * st],
        [st * sa, st * ca, -ct],
    ]
}

/// OpenCV's camera axes (x right, y down, z forward) in true-north ENU:
/// x = −Xc, y = −Yc, z = Zc (CIRN's K has −fx, −fy), each grid vector
/// (E, N, U) turned clockwise by γ seen from above, so that grid north
/// (0, 1, 0) gets the true azimuth γ: (E cos γ + N sin γ, −E sin γ + N cos γ, U).
fn cirn_camera_in_enu(c: Cirn, gamma_deg: f64) -> DMat3 {
    let r = cirn_r(
        c.azimuth_deg.to_radians(),
        c.tilt_deg.to_radians(),
        c.swing_deg.to_radians(),
    );
    let (sg, cg) = gamma_deg.to_radians().sin_cos();
    let to_true = |v: [f64; 3]| DVec3::new(v[0] * cg + v[1] * sg, -v[0] * sg + v[1] * cg, v[2]);
    let neg = |v: [f64; 3]| [-v[0], -v[1], -v[2]];
    DMat3::from_cols(to_true(neg(r[0])), to_true(neg(r[1])), to_true(r[2]))
}

fn max_diff(a: DMat3, b: DMat3) -> f64 {
    (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| (a.col(i)[j] - b.col(i)[j]).abs())
        .fold(0.0, f64::max)
}

/// Azimuths, tilts (nadir, through level, to zenith) and swings, degrees.
/// At nadir and zenith yaw and roll turn about the same axis; the matrices
/// still agree because the conversion keeps azimuth and swing apart.
fn attitudes() -> Vec<Cirn> {
    let mut v = Vec::new();
    for &azimuth_deg in &[0.0, 17.5, 90.0, 133.0, 180.0, 251.2, 359.0] {
        for &tilt_deg in &[0.0, 1.0, 30.0, 62.5, 85.0, 90.0, 95.0, 150.0, 179.0, 180.0] {
            for &swing_deg in &[-170.0, -20.0, -0.7, 0.0, 3.0, 45.0, 180.0] {
                v.push(Cirn {
                    azimuth_deg,
                    tilt_deg,
                    swing_deg,
                });
            }
        }
    }
    v
}

#[test]
fn cirn_rotation_equals_the_converted_pose() {
    let mut worst = 0.0f64;
    for gamma in [0.0, 1.6068840030826266, -2.3, 12.0] {
        for c in attitudes() {
            let a = cirn_to_yaw_pitch_roll(c, gamma).unwrap();
            let ours = explicit_enu(a.yaw_deg, a.pitch_deg, a.roll_deg);
            let cirn = cirn_camera_in_enu(c, gamma);
            let d = max_diff(ours, cirn);
            assert!(d <= 1e-12, "{c:?} γ {gamma}: {a:?}, |ΔR| {d:e}");
            worst = worst.max(d);
        }
    }
    println!("worst |ΔR| {worst:.1e}");
}

#[test]
fn the_conversion_is_yaw_azimuth_plus_gamma() {
    let a = cirn_to_yaw_pitch_roll(
        Cirn {
            azimuth_deg: 250.0,
            tilt_deg: 75.0,
            swing_deg: 2.0,
        },
        1.5,
    )
    .unwrap();
    assert_eq!(
        a,
        YawPitchRoll {
            yaw_deg: 251.5,
            pitch_deg: -15.0,
            roll_deg: -2.0,
        }
    );
    // Wrapping: yaw in [0, 360), roll in (−180, 180].
    let w = cirn_to_yaw_pitch_roll(
        Cirn {
            azimuth_deg: 359.0,
            tilt_deg: 90.0,
            swing_deg: -180.0,
        },
        2.0,
    )
    .unwrap();
    assert_eq!((w.yaw_deg, w.roll_deg), (1.0, 180.0));
}

#[test]
fn back_and_forth() {
    for gamma in [0.0, -1.2, 3.4] {
        for c in attitudes() {
            let a = cirn_to_yaw_pitch_roll(c, gamma).unwrap();
            let b = yaw_pitch_roll_to_cirn(a, gamma).unwrap();
            let az = (b.azimuth_deg - c.azimuth_deg).rem_euclid(360.0);
            let sw = (b.swing_deg - c.swing_deg).rem_euclid(360.0);
            assert!(az.min(360.0 - az) < 1e-12, "{c:?} → {b:?}");
            assert!(sw.min(360.0 - sw) < 1e-12, "{c:?} → {b:?}");
            assert!((b.tilt_deg - c.tilt_deg).abs() < 1e-12, "{c:?} → {b:?}");
        }
    }
}

#[test]
fn a_camera_in_utm_uses_gamma_at_the_camera() {
    // A camera west of UTM 34N's central meridian, where γ < 0.
    let crs = Crs::new("EPSG:32634+5773").unwrap();
    let camera = CrsPoint {
        x: 372_000.0,
        y: 6_045_000.0,
        z: 40.0,
    };
    let c = Cirn {
        azimuth_deg: 10.0,
        tilt_deg: 80.0,
        swing_deg: 1.0,
    };
    let g = crs.to_geodetic(camera).unwrap();
    let gamma = crs.convergence_deg(g.lat_deg, g.lon_deg).unwrap();
    assert!(gamma < -1.0, "γ {gamma}");
    let a = crs.cirn_to_yaw_pitch_roll(camera, c).unwrap();
    assert!((a.yaw_deg - (10.0 + gamma)).abs() < 1e-12);
    let d = max_diff(
        explicit_enu(a.yaw_deg, a.pitch_deg, a.roll_deg),
        cirn_camera_in_enu(c, gamma),
    );
    assert!(d <= 1e-12, "|ΔR| {d:e}");
}

#[test]
fn angles_out_of_range_are_errors() {
    let bad_tilt = Cirn {
        azimuth_deg: 0.0,
        tilt_deg: 181.0,
        swing_deg: 0.0,
    };
    let e = cirn_to_yaw_pitch_roll(bad_tilt, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("tilt: must be in [0, 180]"), "{e}");
    let nan = Cirn {
        azimuth_deg: f64::NAN,
        tilt_deg: 90.0,
        swing_deg: 0.0,
    };
    let e = cirn_to_yaw_pitch_roll(nan, 0.0).unwrap_err().to_string();
    assert!(e.starts_with("azimuth: not a finite number"), "{e}");
    let up = YawPitchRoll {
        yaw_deg: 0.0,
        pitch_deg: 91.0,
        roll_deg: 0.0,
    };
    let e = yaw_pitch_roll_to_cirn(up, 0.0).unwrap_err().to_string();
    assert!(e.starts_with("pitch: must be in [-90, 90]"), "{e}");
}
