//! The GPU map of a lens whose radial mapping folds inside the frame is
//! `locate`'s: the kernel keeps the distortion inverse on the lens's branch
//! (the disc up to the first fold, `Camera::branch`, passed in the uniform)
//! as the core does, so a pixel past the fold's image circle is NaN where
//! `locate` says `no_convergence`, and every other pixel is within 1 mm of
//! `locate` — or, within 0.05 px of the fold's image circle, where the
//! inverse's Jacobian grows without bound and the error of the kernel's f32
//! direction with it, within 1 % of the pixel's footprint, the GPU map's own
//! bound (measured on lavapipe: every pixel over 1 mm lies within 0.01 px of
//! the circle; the worst, 11 mm, on the rational lens) (the review's fold3 camera had its GPU map right only by luck of
//! the start; this holds it to the rule on lenses with one, two and three
//! turning points of r_d(r), a rational one and one folding outside the
//! frame).
//!
//! The mask is also checked against a reference written here: r_d(r_f), the
//! largest distorted radius before r_d(r) first stops rising, by a scan of
//! r in steps of 1e-5; a pixel is NaN exactly when its distorted radius is
//! r_d(r_f) or more. Both checks skip the pixels whose distorted radius is
//! within 0.01 px of that circle: there the f32 kernel's own tolerance
//! (4e-3 px) cannot tell on which side a pixel lies.
//!
//! Without a GPU adapter the test prints "skipped" and passes, except under
//! `CI=true`, where it fails (Mesa's lavapipe is an adapter).

mod support;
use support::gpu;

use shorefix_core::Camera;
use shorefix_gpu::GpuGenerator;

/// r_d(r_f) for OpenCV coefficients `k` (no tangential terms): the last
/// value of r_d(r) = r N(r²)/D(r²) before it stops rising, r scanned in steps
/// of 1e-5 up to 3 (near its maximum r_d is flat, so the step costs below
/// 1e-9 of it); infinite when it rises all the way.
fn rd_fold_reference(k: &[f64; 8]) -> f64 {
    let [k1, k2, _, _, k3, k4, k5, k6] = *k;
    let rd = |r: f64| {
        let (r2, r4, r6) = (r * r, r.powi(4), r.powi(6));
        r * (1.0 + k1 * r2 + k2 * r4 + k3 * r6) / (1.0 + k4 * r2 + k5 * r4 + k6 * r6)
    };
    let mut prev = 0.0;
    for i in 1..=300_000 {
        let f = rd(1e-5 * f64::from(i));
        if !(f > prev) {
            return prev;
        }
        prev = f;
    }
    f64::INFINITY
}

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

/// Every pixel of the GPU map against `locate`: (NaN pixels, worst m).
/// Prints how many pixels are over 1 mm, and the least distance of those
/// from the fold's image circle (pixels).
fn check(gpu: &GpuGenerator, name: &str, cam: &Camera) -> (usize, f64) {
    let lens = *cam.lens();
    let (w, h) = (lens.width as usize, lens.height as usize);
    let mut planes = vec![vec![0.0f32; w * h]; 7];
    {
        let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
            unreachable!("seven planes")
        };
        gpu.generate(cam, [a, b, c, d, e, f, g], &mut |_| {})
            .expect("GPU map");
    }
    let (east, north) = (&planes[2], &planes[3]);
    // The fold's image circle (normalised radius).
    let rd_fold = rd_fold_reference(&lens.distortion.0);
    let (mut nan, mut undecided, mut worst) = (0, 0, 0.0f64);
    let (mut over_mm, mut over_mm_farthest_px) = (0, 0.0f64);
    for (k, (&e, &n)) in east.iter().zip(north).enumerate() {
        let (u, v) = ((k % w) as f64, (k / w) as f64);
        let (xd, yd) = ((u - lens.cx) / lens.fx, (v - lens.cy) / lens.fy);
        let from_fold_px = ((xd.hypot(yd) - rd_fold) * lens.fx).abs();
        let near_fold = from_fold_px <= 0.01;
        assert!(
            near_fold || e.is_nan() == (xd.hypot(yd) >= rd_fold),
            "{name}: ({u}, {v}) GPU ({e}, {n}), {from_fold_px} px {} the fold's image",
            if xd.hypot(yd) >= rd_fold {
                "outside"
            } else {
                "inside"
            }
        );
        match cam.locate(u, v) {
            Ok(fix) if !e.is_nan() => {
                let err = (f64::from(e) - fix.east_m).hypot(f64::from(n) - fix.north_m);
                let tol = if from_fold_px > 0.05 {
                    1e-3
                } else {
                    f64::max(1e-3, 0.01 * fix.footprint_along_m)
                };
                assert!(
                    err <= tol,
                    "{name}: ({u}, {v}) GPU ({e}, {n}), locate ({}, {}): {err} m, {from_fold_px} px \
                     from the fold's image",
                    fix.east_m,
                    fix.north_m
                );
                if err > 1e-3 {
                    over_mm += 1;
                    over_mm_farthest_px = over_mm_farthest_px.max(from_fold_px);
                }
                worst = worst.max(err);
            }
            Err(_) if e.is_nan() => nan += 1,
            _ if near_fold => undecided += 1,
            got => panic!("{name}: ({u}, {v}) GPU ({e}, {n}), locate {got:?}"),
        }
    }
    eprintln!(
        "{name}: {} pixels, {nan} past the fold on both, {undecided} within 0.01 px of the fold's \
         image differ, worst {worst:.1e} m; {over_mm} over 1 mm, the farthest {:.2} px from the \
         fold's image",
        w * h,
        over_mm_farthest_px
    );
    (nan, worst)
}

#[test]
fn folding_lenses_gpu_maps_are_locate() {
    let Some(gpu) = gpu() else {
        eprintln!("GPU fold maps: skipped (no GPU adapter)");
        return;
    };
    for (name, k, f, folds_in_frame) in [
        ("one turn", "[-0.5, 0, 0, 0, 0]", 375.0, true),
        ("two turns (fold3)", "[-1.0, 0.4, 0, 0, 0]", 500.0, true),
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
            let (nan, _) = check(gpu, &format!("{name} ({model})"), &cam);
            assert_eq!(nan > 0, folds_in_frame, "{name} ({model}): {nan} NaN");
        }
    }
}
