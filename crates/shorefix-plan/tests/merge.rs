//! Merging cameras and what a camera does not see: two overlapping cameras
//! on a uniform scene give a uniform plan view, and with noise no seam
//! step; with different brightness the overlap blends; water beyond the sea horizon
//! takes nothing, where the core's own visibility test says so.

mod common;

use common::{camera, uniform, utm, xy};
use shorefix_plan::{beyond_horizon, cell_points, rectify, Format, Grid, View};

const GREY: Format = Format {
    channels: 1,
    bits: 8,
};

/// A grid over both cameras' views (yaw 40° and 80°, frames 47° wide).
fn grid() -> Grid {
    Grid::new([342_300.0, 6_045_300.0, 344_300.0, 6_047_300.0], 10.0).unwrap()
}

#[test]
fn two_cameras_on_a_uniform_scene_give_a_uniform_plan_view() {
    let g = grid();
    let points = cell_points(&g, &utm(), None).unwrap();
    let views: Vec<View> = [40.0, 80.0]
        .iter()
        .map(|&y| View::new(camera(y), uniform(&camera(y), 100.0, GREY)).unwrap())
        .collect();
    let plan = rectify(&g, &points, &views, 2).unwrap();
    let seen: Vec<u16> = (0..g.cells())
        .filter(|&k| plan.alpha[k] == 255)
        .map(|k| plan.bands[0][k])
        .collect();
    assert!(seen.len() > g.cells() / 4, "{} cells seen", seen.len());
    assert!(seen.iter().all(|&v| v == 100));
    assert!(
        (0..g.cells()).all(|k| plan.alpha[k] == 255 || (plan.alpha[k], plan.bands[0][k]) == (0, 0))
    );
}

/// A frame of `camera` of `value` plus noise uniform in [−4, 4] grey levels
/// (a fixed linear congruential sequence from `seed`).
fn noisy(cam: &shorefix_core::Camera, value: f32, seed: u64) -> shorefix_plan::Frame {
    let mut f = uniform(cam, value, GREY);
    let mut x = seed;
    for s in &mut f.samples {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        *s += ((x >> 40) as f32 / (1u64 << 24) as f32 - 0.5) * 8.0;
    }
    f
}

#[test]
fn the_overlap_of_a_uniform_noisy_scene_has_no_seam_step() {
    let g = grid();
    let points = cell_points(&g, &utm(), None).unwrap();
    let views = [
        View::new(camera(40.0), noisy(&camera(40.0), 100.0, 1)).unwrap(),
        View::new(camera(80.0), noisy(&camera(80.0), 100.0, 2)).unwrap(),
    ];
    let both = rectify(&g, &points, &views, 2).unwrap();
    let only = |k: usize| rectify(&g, &points, &views[k..=k], 2).unwrap().alpha;
    let (a, b) = (only(0), only(1));
    // Neighbouring cells on the two sides of each seam: one seen by one
    // camera, the other by both.
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    for j in 0..g.rows {
        for i in 0..g.cols - 1 {
            let (k, n) = (j * g.cols + i, j * g.cols + i + 1);
            let two = |m: usize| a[m] > 0 && b[m] > 0;
            let one = |m: usize| (a[m] > 0) != (b[m] > 0);
            for (x, y) in [(k, n), (n, k)] {
                if two(x) && one(y) {
                    inside.push(f64::from(both.bands[0][x]));
                    outside.push(f64::from(both.bands[0][y]));
                }
            }
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(inside.len() > 50, "{} cells along the seams", inside.len());
    let step = mean(&inside) - mean(&outside);
    // The noise's σ is 4/√3 = 2.3 grey levels a sample: the means of the
    // two sides agree far inside it.
    assert!(step.abs() < 0.5, "a seam step of {step:.3} grey levels");
    assert!((mean(&inside) - 100.0).abs() < 0.5);
}

#[test]
fn the_overlap_blends_two_brightnesses() {
    let g = grid();
    let points = cell_points(&g, &utm(), None).unwrap();
    let views = [
        View::new(camera(40.0), uniform(&camera(40.0), 100.0, GREY)).unwrap(),
        View::new(camera(80.0), uniform(&camera(80.0), 200.0, GREY)).unwrap(),
    ];
    let both = rectify(&g, &points, &views, 2).unwrap();
    let one = |k: usize| rectify(&g, &points, &views[k..=k], 2).unwrap().alpha;
    let (a, b) = (one(0), one(1));
    let (mut overlap, mut between) = (0, 0);
    for k in 0..g.cells() {
        let v = both.bands[0][k];
        match (a[k] > 0, b[k] > 0) {
            (true, true) => {
                overlap += 1;
                assert!((100..=200).contains(&v), "{v}");
                between += usize::from((110..=190).contains(&v));
            }
            (true, false) => assert_eq!(v, 100),
            (false, true) => assert_eq!(v, 200),
            (false, false) => assert_eq!(both.alpha[k], 0),
        }
    }
    // The weights fall towards each frame's edge: much of the overlap is a
    // blend, not one camera's value.
    assert!(overlap > 1000, "{overlap} cells in the overlap");
    assert!(between * 4 > overlap, "{between} of {overlap} blended");
}

#[test]
fn water_beyond_the_horizon_is_not_seen_where_the_core_says_so() {
    // Along the camera's azimuth from 10 km to 40 km: the horizon of a
    // camera 41.6 m above the water with k = 0.13 is near 24.6 km.
    let cam = camera(60.0);
    let crs = utm();
    let (x0, y0) = xy(&crs, 54.5330, 18.5630);
    let (s, c) = 60f64.to_radians().sin_cos();
    let mut disagree = 0;
    let mut last_seen: f64 = 0.0;
    for k in 0..=300 {
        let d = 10_000.0 + 100.0 * f64::from(k);
        let g = crs
            .to_geodetic(shorefix_geo::CrsPoint {
                x: x0 + d * s,
                y: y0 + d * c,
                z: 0.0,
            })
            .unwrap();
        let h = cam.surface_height_at(g.lat_deg, g.lon_deg);
        let ours = !beyond_horizon(&cam, g.lat_deg, g.lon_deg, h);
        let core = cam.visible_pixel(g.lat_deg, g.lon_deg).is_some();
        if ours {
            last_seen = d;
        }
        disagree += usize::from(ours != core);
    }
    // The two tests differ only where locate's tolerance and the chord's
    // model meet: within a few hundred metres of a 24 km horizon.
    assert!((20_000.0..30_000.0).contains(&last_seen), "{last_seen}");
    assert!(disagree <= 3, "{disagree} of 301 points disagree");
}
