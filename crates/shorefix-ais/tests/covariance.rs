//! The projected covariance against a Monte Carlo: ship points drawn with
//! the AIS σ, the camera's yaw and pitch drawn with their σ, pixels with
//! the detection σ; the squared Mahalanobis distances must follow χ² with
//! two degrees of freedom (mean 2, P(m² ≤ 11.618) = 0.997).

mod support;

use shorefix_ais::scenario::Rng;
use shorefix_ais::track::move_en;
use shorefix_ais::{gate_for, Predictor, ShipState, GATE_PROBABILITY};
use shorefix_core::{calibrate::explicit_angles, Attitude, Camera, Sigmas};

/// Mean m² and the share inside the default gate over 3000 draws at each
/// of four image points.
fn draw(sig: Sigmas, ais: f64, px: f64, seed: u64) -> (f64, f64) {
    let camera = support::gdynia();
    let p = Predictor::new(&camera, &sig, ais, px).unwrap();
    let a = explicit_angles(&camera);
    let mut cfg = *camera.config();
    cfg.surface.height_m = Some(camera.surface_height());
    let mut rng = Rng::new(seed);
    let (mut sum, mut inside, mut n) = (0.0, 0, 0);
    let h = camera.surface_height();
    for &(u, v) in &[
        (300.0, 700.0),
        (960.0, 600.0),
        (1700.0, 950.0),
        (960.0, 1050.0),
    ] {
        let f = camera.locate(u, v).unwrap();
        let ship = ShipState {
            mmsi: 1,
            lat_deg: f.lat_deg,
            lon_deg: f.lon_deg,
            extrapolated_s: 0.0,
            growth_s2: 0.0,
        };
        let pred = p.predict(&ship).unwrap();
        for _ in 0..3000 {
            let g = move_en(
                camera.ellipsoid(),
                f.lat_deg,
                f.lon_deg,
                rng.normal() * ais,
                rng.normal() * ais,
            );
            let mut c = cfg;
            c.pose.attitude = Attitude::Explicit {
                yaw_deg: a.yaw_deg + rng.normal() * sig.yaw_deg,
                pitch_deg: a.pitch_deg + rng.normal() * sig.pitch_deg,
                roll_deg: a.roll_deg + rng.normal() * sig.roll_deg,
            };
            c.pose.camera.h_m += rng.normal() * sig.camera_h_m;
            let cam = Camera::new(&c).unwrap();
            let hw = h + rng.normal() * sig.water_m;
            let q = match cam.project(g.lat_deg, g.lon_deg, hw) {
                Ok(q) => (q.u, q.v),
                Err(shorefix_core::ProjectError::OutsideImage { u, v }) => (u, v),
                Err(e) => panic!("{e:?}"),
            };
            let d2 = pred.distance2(q.0 + rng.normal() * px, q.1 + rng.normal() * px);
            sum += d2;
            inside += usize::from(d2 <= gate_for(GATE_PROBABILITY));
            n += 1;
        }
    }
    (sum / n as f64, inside as f64 / n as f64)
}

#[test]
fn mahalanobis_distances_are_chi2_with_two_dof() {
    // The AIS σ dominating; then the camera's inputs dominating (at 0.3 m
    // of AIS σ, 0.1° of yaw is 3.8 px against 0.5 px from the position).
    let cases = [
        (
            Sigmas {
                yaw_deg: 0.05,
                pitch_deg: 0.03,
                ..Sigmas::default()
            },
            10.0,
            2.0,
        ),
        (
            Sigmas {
                yaw_deg: 0.1,
                pitch_deg: 0.1,
                roll_deg: 0.3,
                camera_h_m: 0.5,
                water_m: 0.3,
                ..Sigmas::default()
            },
            0.3,
            0.5,
        ),
        (
            Sigmas {
                roll_deg: 0.5,
                ..Sigmas::default()
            },
            0.0,
            0.3,
        ),
        (
            Sigmas {
                camera_h_m: 1.0,
                water_m: 0.5,
                ..Sigmas::default()
            },
            0.0,
            0.3,
        ),
    ];
    for (k, (sig, ais, px)) in cases.into_iter().enumerate() {
        let (mean, frac) = draw(sig, ais, px, 42 + k as u64);
        // 12 000 draws: the mean of χ²₂ has σ = 2/√12000 = 0.018.
        assert!((mean - 2.0).abs() < 0.08, "case {k}: mean m² {mean}");
        assert!(
            (frac - 0.997).abs() < 0.002,
            "case {k}: inside the gate {frac}"
        );
    }
}
