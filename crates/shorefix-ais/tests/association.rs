//! Association on the standard seeded scenario, through NMEA encoded here
//! and decoded by `nmea-parser`: precision and recall ≥ 98 %.

mod support;

use shorefix_ais::scenario::{generate, ScenarioConfig};
use shorefix_ais::{associate, gate_for, read_nmea, Predictor, Tracks, GATE_PROBABILITY};
use shorefix_core::Sigmas;

/// (precision, recall, matches) of one seed's standard scenario.
fn run(seed: u64) -> (f64, f64, usize) {
    let camera = support::gdynia();
    let cfg = ScenarioConfig {
        seed,
        ..ScenarioConfig::default()
    };
    let s = generate(&camera, &cfg);
    let log = support::nmea_log(&s);
    let data = read_nmea(&log);
    assert_eq!(data.bad.total(), 0, "{:?}", data.bad.summary("ais"));
    assert_eq!(data.dimensions.len(), cfg.ships);
    let tracks = Tracks::new(*camera.ellipsoid(), &data);
    let p = Predictor::new(&camera, &Sigmas::default(), 10.0, 2.0).unwrap();
    let out = associate(&p, &tracks, &s.detections, gate_for(GATE_PROBABILITY));
    assert_eq!(out.len(), s.detections.len());
    let (mut matched, mut correct) = (0, 0);
    for (a, truth) in out.iter().zip(&s.truth) {
        if let Some(m) = a.ship {
            matched += 1;
            if Some(m.mmsi) == *truth {
                correct += 1;
            }
        }
    }
    let positives = s.truth.iter().filter(|t| t.is_some()).count();
    (
        correct as f64 / matched as f64,
        correct as f64 / positives as f64,
        matched,
    )
}

#[test]
fn standard_scenario_precision_and_recall() {
    for seed in 1..=3 {
        let (precision, recall, n) = run(seed);
        eprintln!("seed {seed}: precision {precision:.4}, recall {recall:.4}, {n} matches");
        assert!(n > 5_000, "seed {seed}: {n} matches");
        assert!(precision >= 0.98, "seed {seed}: precision {precision}");
        assert!(recall >= 0.98, "seed {seed}: recall {recall}");
    }
}

#[test]
fn default_gate_is_the_997_point_of_two_dof() {
    // χ² with 2 dof: P(x) = 1 − exp(−x/2).
    let g = gate_for(GATE_PROBABILITY);
    assert!((1.0 - (-g / 2.0).exp() - 0.997).abs() < 1e-15);
    assert!((g - 11.618).abs() < 1e-3);
}

#[test]
fn along_and_across_the_line_of_sight() {
    use shorefix_ais::track::move_en;
    use shorefix_ais::{AisData, Detection, Report};
    let camera = support::gdynia();
    let f = camera.locate(1200.0, 750.0).unwrap();
    // The line of sight's azimuth at the fix, from the camera's nadir.
    let az = f.east_m.atan2(f.north_m);
    let p = Predictor::new(&camera, &Sigmas::default(), 10.0, 2.0).unwrap();
    for (along, right) in [
        (20.0, 0.0),
        (-12.0, 0.0),
        (0.0, 15.0),
        (0.0, -8.0),
        (6.0, 4.0),
    ] {
        let (e, n) = (
            along * az.sin() + right * az.cos(),
            along * az.cos() - right * az.sin(),
        );
        let g = move_en(camera.ellipsoid(), f.lat_deg, f.lon_deg, e, n);
        let r = Report {
            time_s: 0.0,
            mmsi: 9,
            lat_deg: g.lat_deg,
            lon_deg: g.lon_deg,
            sog_kn: Some(0.0),
            cog_deg: None,
            heading_deg: None,
        };
        let data = AisData {
            reports: vec![r],
            ..AisData::default()
        };
        let tracks = Tracks::new(*camera.ellipsoid(), &data);
        let det = [Detection {
            time_s: 0.0,
            u: 1200.0,
            v: 750.0,
        }];
        let out = associate(&p, &tracks, &det, gate_for(GATE_PROBABILITY));
        let m = out[0].ship.expect("matched");
        let (da, dc) = (m.d_along_m.unwrap(), m.d_cross_m.unwrap());
        assert!(
            (da - along).abs() < 0.02 && (dc - right).abs() < 0.02,
            "{along} {right}: {da} {dc}"
        );
    }
}
