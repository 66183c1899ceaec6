//! The one-pixel path and the side-by-side path are one pipeline: on the
//! full-size example cameras (`examples/cameras/cliff200.toml`, a 4K cliff
//! camera with a strong lens and refraction, and `gdynia.toml`), bands of
//! whole rows — around the sea horizon, where lanes are handed to the
//! one-pixel path, and below it, where they stay on the common path —
//! walked LANES rows side by side (`locate_lanes`) give every field of every
//! fix bit for bit as each row walked alone (`locate_near`, the one-lane
//! case), the same errors elsewhere, and the same hints after (the walks
//! go on from them). The lookup map's walk (`locate_lanes_local`) meets the
//! same pixels. If the stages of one path drifted from the other's, a last
//! bit would differ here.

mod support;

use shorefix_core::{
    Attitude, Camera, CameraConfig, Distortion, Ellipsoid, Fix, Geodetic, Lens, Pose, ScanHint,
    SurfaceConfig, LANES,
};

/// `examples/cameras/cliff200.toml`, as the camera file gives it.
fn cliff200() -> Camera {
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 3840,
            height: 2160,
            fx: 2100.0,
            fy: 2098.5,
            cx: 1921.3,
            cy: 1078.2,
            skew: 0.0,
            distortion: Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]),
        },
        pose: Pose {
            camera: Geodetic::new(50.7361, -1.9792, 248.0),
            attitude: Attitude::Explicit {
                yaw_deg: 215.0,
                pitch_deg: -4.5,
                roll_deg: 0.3,
            },
        },
        surface: SurfaceConfig {
            height_m: Some(48.2),
            refraction: 0.13,
            ..SurfaceConfig::default()
        },
    })
    .expect("cliff200 is valid")
}

/// `examples/cameras/gdynia.toml` (two-point pose, k = 0.13).
fn gdynia() -> Camera {
    let mut c = support::gdynia_config();
    c.surface.refraction = 0.13;
    Camera::new(&c).expect("gdynia is valid")
}

/// The fields of a fix as bits, named.
fn bits(f: &Fix) -> [(&'static str, u64); 10] {
    [
        ("lat", f.lat_deg.to_bits()),
        ("lon", f.lon_deg.to_bits()),
        ("h", f.h_m.to_bits()),
        ("range", f.range_m.to_bits()),
        ("east", f.east_m.to_bits()),
        ("north", f.north_m.to_bits()),
        ("along", f.footprint_along_m.to_bits()),
        ("cross", f.footprint_cross_m.to_bits()),
        ("d_east", f.d_east_d_level.to_bits()),
        ("d_north", f.d_north_d_level.to_bits()),
    ]
}

/// First rows of the bands walked: LANES-row groups straddling the sea
/// horizon of the middle column (found by bisection, `horizon_row`) and
/// spread below it to the bottom edge.
fn bands(cam: &Camera) -> Vec<u32> {
    let h = cam.lens().height;
    let u_mid = f64::from(cam.lens().width) / 2.0;
    let horizon = cam.horizon_row(u_mid, 40).expect("the horizon is in view");
    let lanes = LANES as u32;
    let near = (horizon.floor() as u32 / lanes) * lanes;
    let mut rows: Vec<u32> = [
        near.saturating_sub(2 * lanes),
        near.saturating_sub(lanes),
        near,
    ]
    .into_iter()
    .chain((1..=6).map(|i| near + i * (h - near) / 7 / lanes * lanes))
    .chain([h - lanes])
    .filter(|&j| j + lanes <= h)
    .collect();
    rows.dedup();
    rows
}

/// Walks the bands both ways and compares; returns (sea, not) pixel counts.
fn same_both_ways(name: &str, cam: &Camera) -> (u32, u32) {
    let w = cam.lens().width;
    let (mut sea, mut sky) = (0u32, 0u32);
    for j0 in bands(cam) {
        let mut side = [ScanHint::default(); LANES];
        let mut local = [ScanHint::default(); LANES];
        let mut alone = [ScanHint::default(); LANES];
        let v: [f64; LANES] = std::array::from_fn(|k| f64::from(j0) + k as f64);
        for i in 0..w {
            let u = [f64::from(i); LANES];
            let got = cam.locate_lanes(u, v, &mut side);
            let got_local = cam.locate_lanes_local(u, v, &mut local);
            for (((g, gl), hint), &vk) in got.iter().zip(&got_local).zip(&mut alone).zip(&v) {
                let want = cam.locate_near(u[0], vk, hint);
                match (g, &want) {
                    (Ok(a), Ok(b)) => {
                        sea += 1;
                        for ((what, x), (_, y)) in bits(a).into_iter().zip(bits(b)) {
                            assert_eq!(x, y, "{name} ({}, {vk}) {what}: {a:?} vs {b:?}", u[0]);
                        }
                    }
                    (Err(a), Err(b)) => {
                        sky += 1;
                        assert_eq!(a, b, "{name} ({}, {vk})", u[0]);
                    }
                    _ => panic!("{name} ({}, {vk}): lanes {g:?}, one lane {want:?}", u[0]),
                }
                assert_eq!(
                    gl.is_ok(),
                    want.is_ok(),
                    "{name} ({}, {vk}): map walk {gl:?}, one lane {want:?}",
                    u[0]
                );
            }
        }
    }
    eprintln!("{name}: {sea} fixes bit for bit, {sky} errors alike");
    (sea, sky)
}

#[test]
fn cliff200_one_lane_and_side_by_side_are_one_pipeline() {
    let (sea, sky) = same_both_ways("cliff200", &cliff200());
    assert!(sea > 100_000 && sky > 10_000, "sea {sea}, sky {sky}");
}

#[test]
fn gdynia_one_lane_and_side_by_side_are_one_pipeline() {
    let (sea, sky) = same_both_ways("gdynia", &gdynia());
    assert!(sea > 30_000 && sky > 1_000, "sea {sea}, sky {sky}");
}
