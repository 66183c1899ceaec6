//! `Camera::locate_near` (a row walk with warm-started undistortion) is
//! `Camera::locate` to within the required tolerances: the same pixels reach
//! the water, positions agree to a micrometre and footprints to 1e-9 of
//! their size, on the Gdynia camera and on a strongly distorted cliff camera
//! with refraction.

mod support;

use shorefix_core::{Camera, ScanHint};

fn cliff() -> Camera {
    let mut c = support::gdynia_config();
    c.lens.distortion =
        shorefix_core::Distortion([-0.28, 0.09, 0.0006, -0.0004, -0.012, 0.0, 0.0, 0.0]);
    c.surface.refraction = 0.13;
    Camera::new(&c).expect("valid camera")
}

#[test]
fn row_walk_is_locate_within_its_tolerances() {
    for (name, cam) in [
        (
            "gdynia",
            Camera::new(&support::gdynia_config()).expect("valid"),
        ),
        ("cliff", cliff()),
    ] {
        let (w, h) = (cam.lens().width, cam.lens().height);
        let (mut valid, mut sky) = (0, 0);
        for j in [0, h / 3, h / 2, h * 2 / 3, h - 1] {
            let mut hint = ScanHint::default();
            for i in 0..w {
                let (u, v) = (f64::from(i), f64::from(j));
                let near = cam.locate_near(u, v, &mut hint);
                let cold = cam.locate(u, v);
                match (near, cold) {
                    (Ok(a), Ok(b)) => {
                        valid += 1;
                        let d = (a.east_m - b.east_m).hypot(a.north_m - b.north_m);
                        assert!(d < 1e-6, "{name} ({u}, {v}): {d} m apart");
                        assert!((a.lat_deg - b.lat_deg).abs() < 1e-11, "{name} ({u}, {v})");
                        assert!((a.lon_deg - b.lon_deg).abs() < 1e-11, "{name} ({u}, {v})");
                        for (x, y) in [
                            (a.footprint_along_m, b.footprint_along_m),
                            (a.footprint_cross_m, b.footprint_cross_m),
                            (a.range_m, b.range_m),
                        ] {
                            assert!(
                                (x - y).abs() <= 1e-9 * y.abs(),
                                "{name} ({u}, {v}): {x} vs {y}"
                            );
                        }
                    }
                    (Err(a), Err(b)) => {
                        sky += 1;
                        assert_eq!(a, b, "{name} ({u}, {v})");
                    }
                    (a, b) => panic!("{name} ({u}, {v}): near {a:?}, cold {b:?}"),
                }
            }
        }
        assert!(
            valid > 0 && sky > 0,
            "{name}: rows must hold sea and sky ({valid}, {sky})"
        );
    }
}
