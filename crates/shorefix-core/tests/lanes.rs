//! `Camera::locate_lanes` is `Camera::locate_near`, bit for bit: every pixel
//! of whole frames (small ones, so that the test is quick) walked both ways —
//! LANES rows side by side with one hint each, and each row alone — gives
//! the same `Fix` or the same error, on cameras that take every branch: a
//! strong lens with refraction (the common path, sea and sky), a straight
//! ray (k = 0), a lens without distortion and the paper's plane (both handed
//! whole to `locate_near`), a rational lens, a camera looking nearly straight
//! down, the antimeridian and 70° N. The hints must move on identically too:
//! the walks continue from them. `Camera::locate_lanes_local` (the map's
//! walk) is checked over the same frames to the refinement's tolerance.

mod support;

use shorefix_core::{
    Attitude, Camera, CameraConfig, Distortion, Geodetic, LocateError, Normal, Pose, ScanHint,
    SurfaceModel, LANES,
};

fn with(f: impl FnOnce(&mut CameraConfig)) -> CameraConfig {
    let mut c = support::gdynia_config();
    c.lens.width = 160;
    c.lens.height = 92;
    c.lens.fx = 190.0;
    c.lens.fy = 189.5;
    c.lens.cx = 80.3;
    c.lens.cy = 44.9;
    f(&mut c);
    c
}

/// A strong lens with k = 0.13 on an explicit pose at (lat, lon, h) with
/// [yaw, pitch, roll] in degrees, over water at `height` metres.
fn explicit(lat: f64, lon: f64, h: f64, [yaw, pitch, roll]: [f64; 3], height: f64) -> CameraConfig {
    with(|c| {
        c.lens.distortion = Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]);
        c.surface.refraction = 0.13;
        c.pose = Pose {
            camera: Geodetic::new(lat, lon, h),
            attitude: Attitude::Explicit {
                yaw_deg: yaw,
                pitch_deg: pitch,
                roll_deg: roll,
            },
        };
        c.surface.height_m = Some(height);
    })
}

fn cameras() -> Vec<(&'static str, Camera)> {
    let strong = Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]);
    let configs = [
        (
            "strong lens, k = 0.13",
            with(|c| {
                c.lens.distortion = strong;
                c.surface.refraction = 0.13;
            }),
        ),
        (
            "strong lens, straight rays",
            with(|c| c.lens.distortion = strong),
        ),
        (
            "no distortion",
            with(|c| c.lens.distortion = Distortion::NONE),
        ),
        (
            "rational lens, skew",
            with(|c| {
                c.lens.distortion = Distortion([0.1, -0.02, 0.001, 0.0005, 0.0, 0.05, 0.01, 0.002]);
                c.lens.skew = 0.7;
                c.surface.refraction = 0.07;
            }),
        ),
        (
            "the paper's plane",
            with(|c| {
                c.lens.distortion = strong;
                c.surface.model = SurfaceModel::Plane;
                c.surface.normal = Normal::Geocentric;
            }),
        ),
        (
            "looking down",
            explicit(54.5330, 18.5630, 250.0, [40.0, -80.0, 3.0], 31.4),
        ),
        (
            "antimeridian",
            explicit(-16.78, 179.995, 180.0, [95.0, -3.0, 0.0], 0.0),
        ),
        (
            "70 N",
            explicit(70.0, 23.7, 120.0, [300.0, -2.0, -1.0], 20.0),
        ),
    ];
    configs
        .into_iter()
        .map(|(name, c)| {
            (
                name,
                Camera::new(&c).unwrap_or_else(|e| panic!("{name}: {e}")),
            )
        })
        .collect()
}

/// Walks every frame of [`cameras`] both ways — LANES rows side by side with
/// `lanes` and one hint each, each row alone with `locate_near` — and hands
/// each pixel's two answers to `same` (camera name, pixel, lanes, row); the
/// two must agree on which pixels reach the water and on the errors of the
/// others, and every camera must have water.
fn walk_both_ways<T: std::fmt::Debug>(
    lanes: impl Fn(
        &Camera,
        [f64; LANES],
        [f64; LANES],
        &mut [ScanHint; LANES],
    ) -> [Result<T, LocateError>; LANES],
    mut same: impl FnMut(&str, (f64, f64), &T, &shorefix_core::Fix),
) {
    for (name, cam) in cameras() {
        let (w, h) = (cam.lens().width, cam.lens().height);
        let (mut sea, mut sky) = (0u32, 0u32);
        for j0 in (0..h - LANES as u32 + 1).step_by(LANES) {
            let mut hints = [ScanHint::default(); LANES];
            let mut rows = [ScanHint::default(); LANES];
            let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j0) + k as f64);
            for i in 0..w {
                let u = [f64::from(i); LANES];
                let got = lanes(&cam, u, v, &mut hints);
                for (k, (g, hint)) in got.iter().zip(rows.iter_mut()).enumerate() {
                    let want = cam.locate_near(u[k], v[k], hint);
                    match (g, &want) {
                        (Ok(a), Ok(b)) => {
                            sea += 1;
                            same(name, (u[k], v[k]), a, b);
                        }
                        (Err(a), Err(b)) => {
                            sky += 1;
                            assert_eq!(a, b, "{name} ({}, {})", u[k], v[k]);
                        }
                        _ => panic!("{name} ({}, {}): lanes {g:?}, row {want:?}", u[k], v[k]),
                    }
                }
            }
        }
        eprintln!("{name}: {sea} on the water, {sky} not");
        assert!(sea > 0, "{name}: no pixel reached the water");
    }
}

#[test]
fn lanes_are_locate_near_bit_for_bit_over_whole_frames() {
    walk_both_ways(
        |cam, u, v, hints| cam.locate_lanes(u, v, hints),
        |name, (u, v), a, b| {
            for (what, x, y) in [
                ("lat", a.lat_deg, b.lat_deg),
                ("lon", a.lon_deg, b.lon_deg),
                ("h", a.h_m, b.h_m),
                ("range", a.range_m, b.range_m),
                ("east", a.east_m, b.east_m),
                ("north", a.north_m, b.north_m),
                ("along", a.footprint_along_m, b.footprint_along_m),
                ("cross", a.footprint_cross_m, b.footprint_cross_m),
                ("d_east", a.d_east_d_level, b.d_east_d_level),
                ("d_north", a.d_north_d_level, b.d_north_d_level),
            ] {
                assert_eq!(
                    x.to_bits(),
                    y.to_bits(),
                    "{name} ({u}, {v}) {what}: {x} vs {y}"
                );
            }
        },
    );
}

/// `Camera::locate_lanes_local` over the same frames: the same pixels on
/// the water (and the same errors elsewhere), each within a millionth of its
/// along-range footprint of `locate_near`'s crossing (both meet the surface
/// to 1e-7 m in height; along the ray that is 1e-7 m over the grazing
/// angle's sine, which the footprint grows with), footprints to 1e-6
/// relative.
#[test]
fn local_lanes_are_locate_near_to_the_refinements_tolerance_over_whole_frames() {
    let mut worst = 0.0f64;
    walk_both_ways(
        |cam, u, v, hints| cam.locate_lanes_local(u, v, hints),
        |name, (u, v), a, b| {
            let along = b.footprint_along_m;
            for (what, x, y, tol) in [
                ("east", a.east_m, b.east_m, 1e-6 * along + 1e-9),
                ("north", a.north_m, b.north_m, 1e-6 * along + 1e-9),
                ("range", a.range_m, b.range_m, 1e-6 * along + 1e-9),
                ("along", a.footprint_along_m, along, 1e-6 * along),
                (
                    "cross",
                    a.footprint_cross_m,
                    b.footprint_cross_m,
                    1e-6 * b.footprint_cross_m,
                ),
            ] {
                assert!((x - y).abs() <= tol, "{name} ({u}, {v}) {what}: {x} vs {y}");
            }
            worst = worst.max((a.east_m - b.east_m).hypot(a.north_m - b.north_m));
        },
    );
    eprintln!("worst horizontal difference {worst:.2e} m");
}

#[test]
fn lanes_take_bad_pixels_one_by_one() {
    let (_, cam) = cameras().into_iter().next().expect("a camera");
    let mut hints = [ScanHint::default(); LANES];
    // Warm the hints on row 60, then mix a good pixel with bad ones.
    for i in 0..10 {
        let _ = cam.locate_lanes([f64::from(i); LANES], [60.0; LANES], &mut hints);
    }
    let mut u = [10.0; LANES];
    let mut v = [60.0; LANES];
    u[LANES - 1] = f64::NAN;
    v[0] = f64::INFINITY;
    let mut local_hints = hints;
    let local = cam.locate_lanes_local(u, v, &mut local_hints);
    assert_eq!(local[0].err(), Some(LocateError::NotFinite));
    assert_eq!(local[LANES - 1].err(), Some(LocateError::NotFinite));
    let got = cam.locate_lanes(u, v, &mut hints);
    assert_eq!(got[0].err(), Some(LocateError::NotFinite));
    assert_eq!(got[LANES - 1].err(), Some(LocateError::NotFinite));
    for (k, g) in got.iter().enumerate().take(LANES - 1).skip(1) {
        let want = cam.locate(u[k], v[k]).expect("a sea pixel");
        let g = g.as_ref().expect("the good lane");
        assert!((g.east_m - want.east_m).abs() < 1e-6, "lane {k}");
        let l = local[k].as_ref().expect("the good local lane");
        assert!((l.east_m - want.east_m).abs() < 1e-6, "local lane {k}");
    }
}
