//! The scenario camera shared by the `reference` and `bench_rust` examples
//! (and mirrored in `examples/c/*.c` and `examples/firmware`).

use shorefix_core::{
    Attitude, CameraConfig, Distortion, Ellipsoid, Geodetic, Lens, Pose, SurfaceConfig,
};

/// The scenario's camera: Gdynia-like, two-point, non-round intrinsics, a real
/// lens, standard refraction. Keep in sync with `gdynia()` in
/// `examples/c/example.c` and `examples/firmware/src/main.rs`
/// (the printed inputs catch a mismatch).
pub fn config() -> CameraConfig {
    CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2201.5,
            fy: 2198.25,
            cx: 961.25,
            cy: 538.75,
            skew: 0.0,
            distortion: Distortion([-0.12, 0.03, 1e-4, -2e-4, 0.0, 0.0, 0.0, 0.0]),
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude: Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 31.4),
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            refraction: 0.13,
            ..SurfaceConfig::default()
        },
    }
}
