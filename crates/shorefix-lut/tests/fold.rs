//! The CPU map of a lens whose radial mapping folds (r_d(r) turns back
//! inside the frame) is `locate`'s at every pixel: the same mask (a pixel
//! beyond the fold's image circle has no point on the lens's inner branch
//! and is NaN in the map and `no_convergence` for `locate`), and east/north
//! within 1 mm. The map walks rows with warm starts of the distortion
//! inverse ([`shorefix_core::Camera::locate_lanes_local`]); a warm start
//! must not walk onto the lens's outer branch.
//!
//! The review's camera (`fold3`: k1 = −1, k2 = 0.4, 2000 × 1000, 100 m
//! straight down over a plane) at full resolution, with its example pixel
//! (232, 217); the other lenses at 500 × 250 over the plane and the
//! ellipsoid (where the lane walk has its own path).

use shorefix_core::Camera;
use shorefix_lut::{generate_cpu, Channel};

/// A camera 100 m straight down, `w` × `h` pixels, focal length `f`.
fn camera(k: &str, w: u32, h: u32, f: f64, model: &str) -> Camera {
    let text = format!(
        "[camera]\nwidth = {w}\nheight = {h}\nfx = {f}\nfy = {f}\ncx = {}\ncy = {}\n\
         distortion = {k}\n\
         [pose]\ncamera = {{ lat = 54.0, lon = 18.0, h = 100.0 }}\nyaw = 0.0\npitch = -90.0\nroll = 0.0\n\
         [surface]\nmodel = \"{model}\"\nheight = 0.0\n",
        f64::from(w) / 2.0 - 0.5,
        f64::from(h) / 2.0 - 0.5,
    );
    shorefix_config::load_str(&text).expect("camera")
}

/// The map's planes.
fn map(cam: &Camera) -> Vec<Vec<f32>> {
    let n = (cam.lens().width * cam.lens().height) as usize;
    let mut planes: Vec<Vec<f32>> = (0..7).map(|_| vec![0.0; n]).collect();
    let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
        unreachable!("seven planes")
    };
    generate_cpu(cam, [a, b, c, d, e, f, g], &mut |_| {}).expect("map");
    planes
}

/// Every pixel of the map against `locate`: (pixels, NaN pixels, worst m).
fn check(name: &str, cam: &Camera) -> (usize, usize, f64) {
    let planes = map(cam);
    let (east, north) = (
        &planes[Channel::East.index()],
        &planes[Channel::North.index()],
    );
    let w = cam.lens().width as usize;
    let (mut nan, mut worst) = (0, 0.0f64);
    for (k, (&e, &n)) in east.iter().zip(north).enumerate() {
        let (u, v) = ((k % w) as f64, (k / w) as f64);
        match cam.locate(u, v) {
            Ok(fix) => {
                assert!(
                    !e.is_nan(),
                    "{name}: ({u}, {v}) NaN in the map, locate {fix:?}"
                );
                let err = (f64::from(e) - fix.east_m).hypot(f64::from(n) - fix.north_m);
                assert!(
                    err <= 1e-3,
                    "{name}: ({u}, {v}) map ({e}, {n}), locate ({}, {}): {err} m",
                    fix.east_m,
                    fix.north_m
                );
                worst = worst.max(err);
            }
            Err(why) => {
                assert!(
                    e.is_nan(),
                    "{name}: ({u}, {v}) map ({e}, {n}), locate {why:?}"
                );
                nan += 1;
            }
        }
    }
    eprintln!(
        "{name}: {} pixels, {nan} with no point on the branch, worst {worst:.1e} m",
        east.len()
    );
    (east.len(), nan, worst)
}

/// The review's camera, whole: the map was 51 m off `locate` on 52 134
/// pixels (at (232, 217): −101.7, 37.4 m against −53.5, 19.7 m).
#[test]
fn fold3_map_is_locate() {
    let cam = camera("[-1.0, 0.4, 0, 0, 0]", 2000, 1000, 2000.0, "plane");
    let fix = cam.locate(232.0, 217.0).expect("located");
    // The inner branch: r_d(r) = r − r³ + 0.4 r⁵ = 0.408920 at r = 0.570192
    // (bisection), so the point is 57.019 m from the nadir, at
    // (−53.5095, 19.6957) m.
    let err = (fix.east_m + 53.5095).hypot(fix.north_m - 19.6957);
    assert!(err < 1e-3, "{fix:?}");
    let (_, nan, _) = check("fold3", &cam);
    assert!(nan > 0, "pixels past the fold");
}

/// Lenses with one, two and three turning points of r_d(r), a rational
/// one, and one folding outside the frame, over the plane and the ellipsoid.
#[test]
fn folding_lenses_maps_are_locate() {
    for (name, k, f, folds_in_frame) in [
        ("one turn", "[-0.5, 0, 0, 0, 0]", 375.0, true),
        ("two turns", "[-1.0, 0.4, 0, 0, 0]", 500.0, true),
        (
            "three turns",
            "[-2.0, 2.111111, 0, 0, -0.793651]",
            500.0,
            true,
        ),
        (
            "rational",
            "[-0.62, 0.07, 0, 0, 0, 0.21, 0, 0]",
            425.0,
            true,
        ),
        ("outside the frame", "[-0.21, 0, 0, 0, -0.05]", 500.0, false),
    ] {
        for model in ["plane", "ellipsoid"] {
            let cam = camera(k, 500, 250, f, model);
            let (_, nan, _) = check(&format!("{name} ({model})"), &cam);
            assert_eq!(nan > 0, folds_in_frame, "{name} ({model}): {nan} NaN");
        }
    }
}
