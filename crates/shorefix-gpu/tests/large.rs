//! 4K and 8K frames through the tiled dispatch and chunked readback,
//! checked against the f64 core on a sparse grid of pixels with
//! the precision rule of `tests/precision.rs`. Slow on lavapipe (seconds to
//! a minute) and 1 GiB of host memory at 8K, so `#[ignore]`d:
//!
//! `cargo test --release -p shorefix-gpu --test large -- --ignored --nocapture`

use std::path::Path;

use shorefix_core::Camera;
mod support;

fn run(width: u32, height: u32) {
    let Some(gpu) = support::gpu() else {
        return;
    };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/cameras/cliff200.toml");
    let mut config = shorefix_config::parse(&std::fs::read_to_string(path).expect("camera"))
        .expect("valid camera");
    let k = f64::from(width) / f64::from(config.lens.width);
    let l = &mut config.lens;
    l.fx *= k;
    l.fy *= k;
    l.cx = (l.cx + 0.5) * k - 0.5;
    l.cy = (l.cy + 0.5) * k - 0.5;
    l.width = width;
    l.height = height;
    let camera = Camera::new(&config).expect("camera");
    let plan = gpu.plan(width, height);
    assert!(
        plan.rows < height,
        "a {width}x{height} frame takes several tiles"
    );

    let n = width as usize * height as usize;
    let mut planes: Vec<Vec<f32>> = (0..7).map(|_| vec![f32::INFINITY; n]).collect();
    let mut calls = 0u32;
    {
        let [a, b, c, d, e, f, g] = planes.as_mut_slice() else {
            unreachable!()
        };
        gpu.generate(&camera, [a, b, c, d, e, f, g], &mut |_| calls += 1)
            .expect("generation");
    }
    assert_eq!(
        calls,
        height.div_ceil(plan.rows),
        "one progress call per tile row"
    );
    // Every value written (the slices started as +inf, which the kernel never writes).
    for p in &planes {
        assert!(p.iter().all(|x| x.is_nan() || x.is_finite()));
    }
    let (mut checked, mut worst) = (0usize, 0.0f64);
    for k in (0..n).step_by(997) {
        let (u, v) = ((k % width as usize) as f64, (k / width as usize) as f64);
        let g: [f32; 7] = std::array::from_fn(|ch| planes[ch][k]);
        match camera.locate(u, v) {
            Ok(f) => {
                if g[2].is_nan() {
                    // Allowed only at the horizon: the pixel above or below differs.
                    let above = camera.locate(u, v - 1.0).is_ok();
                    let below = camera.locate(u, v + 1.0).is_ok();
                    assert!(
                        !above || !below,
                        "({u}, {v}): NaN on the GPU, valid on the CPU"
                    );
                    continue;
                }
                let tol = (0.01 * f.footprint_along_m).max(0.01);
                let en = (f64::from(g[2]) - f.east_m).hypot(f64::from(g[3]) - f.north_m);
                let dr = (f64::from(g[4]) - f.range_m).abs();
                assert!(
                    en <= tol && dr <= tol,
                    "({u}, {v}): en {en} range {dr} tol {tol}"
                );
                worst = worst.max(en / tol);
                checked += 1;
            }
            Err(_) => {
                if !g[2].is_nan() {
                    let above = camera.locate(u, v - 1.0).is_ok();
                    let below = camera.locate(u, v + 1.0).is_ok();
                    assert!(
                        above || below,
                        "({u}, {v}): valid on the GPU, no fix on the CPU"
                    );
                }
            }
        }
    }
    println!("{width}x{height}: {checked} sampled pixels checked, worst err/tol {worst:.3}");
    assert!(checked > 1000);
}

#[test]
#[ignore = "4K on lavapipe takes seconds; run with --ignored"]
fn frame_4k() {
    run(3840, 2160);
}

#[test]
#[ignore = "8K on lavapipe takes tens of seconds and 1 GiB; run with --ignored"]
fn frame_8k() {
    run(7680, 4320);
}
