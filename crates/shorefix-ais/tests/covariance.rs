//! The projected covariance against a Monte Carlo: ship points drawn with
//! the AIS σ, the camera's yaw and pitch drawn with their σ, pixels with
//! the detection σ; the squared Mahalanobis distances must follow χ² with
//! two degrees of freedom (mean 2, P(m² ≤ 11.618) = 0.997).

mod support;

use shorefix_ais::scenario::Rng;
use shorefix_ais::track::move_en;
use shorefix_ais::{gate_for, Predictor, ShipState, GATE_PROBABILITY};
use shorefix_core::{calibrate::explicit_angles, Attitude, Camera, Sigmas};

#[test]
fn mahalanobis_distances_are_chi2_with_two_dof() {
    let camera = support::gdynia();
    let sig = Sigmas {
        yaw_deg: 0.05,
        pitch_deg: 0.03,
        ..Sigmas::default()
    };
    let (ais, px) = (10.0, 2.0);
    let p = Predictor::new(&camera, &sig, ais, px).unwrap();
    let a = explicit_angles(&camera);
    let mut cfg = *camera.config();
    cfg.surface.height_m = Some(camera.surface_height());
    let mut rng = Rng::new(42);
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
                roll_deg: a.roll_deg,
            };
            let cam = Camera::new(&c).unwrap();
            let q = match cam.project(g.lat_deg, g.lon_deg, h) {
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
    let mean = sum / n as f64;
    let frac = inside as f64 / n as f64;
    // 12 000 draws: the mean of χ²₂ has σ = 2/√12000 = 0.018.
    assert!((mean - 2.0).abs() < 0.08, "mean m² {mean}");
    assert!((frac - 0.997).abs() < 0.002, "inside the gate {frac}");
}
