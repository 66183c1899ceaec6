//! Tracks: moves on the ellipsoid against GeographicLib (pyproj.Geod, through
//! tests/data/geod_moves.csv from tests/data/gen_geod.py), interpolation,
//! dead reckoning and the antenna-to-centre offset.

use shorefix_ais::track::{move_en, KNOT_M_S, MAX_EXTRAPOLATION_S};
use shorefix_ais::{AisData, Dimensions, Report, ShipState, Tracks};
use shorefix_core::Ellipsoid;

/// The reference moves: (lat, lon, azimuth, distance, lat2, lon2).
fn moves() -> Vec<[f64; 6]> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/geod_moves.csv"
    ))
    .unwrap();
    text.lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

/// Distance in metres between two nearby points (small-angle, on a sphere
/// of 6371 km: only for errors of millimetres).
fn err_m(lat: f64, lon: f64, lat2: f64, lon2: f64) -> f64 {
    let mut dlon = lon2 - lon;
    if dlon > 180.0 {
        dlon -= 360.0;
    } else if dlon < -180.0 {
        dlon += 360.0;
    }
    let r = 6_371_000.0_f64;
    let (dn, de) = (
        (lat2 - lat).to_radians() * r,
        dlon.to_radians() * r * lat.to_radians().cos(),
    );
    dn.hypot(de)
}

#[test]
fn moves_match_geographiclib() {
    let ell = Ellipsoid::WGS84;
    let m = moves();
    assert_eq!(m.len(), 360);
    let mut worst = 0.0_f64;
    for [lat, lon, az, d, lat2, lon2] in m {
        let (s, c) = az.to_radians().sin_cos();
        let g = move_en(&ell, lat, lon, d * s, d * c);
        worst = worst.max(err_m(g.lat_deg, g.lon_deg, lat2, lon2));
    }
    // The tangent plane against the geodesic: d³/R² terms, 2 µm at 400 m.
    assert!(worst < 1e-4, "worst {worst} m");
}

fn row(lat: f64, lon: f64, az: f64, d: f64) -> [f64; 6] {
    *moves()
        .iter()
        .find(|r| r[0] == lat && r[1] == lon && r[2] == az && r[3] == d)
        .unwrap()
}

fn rep(
    t: f64,
    lat: f64,
    lon: f64,
    sog: Option<f64>,
    cog: Option<f64>,
    heading: Option<f64>,
) -> Report {
    Report {
        time_s: t,
        mmsi: 7,
        lat_deg: lat,
        lon_deg: lon,
        sog_kn: sog,
        cog_deg: cog,
        heading_deg: heading,
    }
}

fn at(data: &AisData, t: f64) -> Option<ShipState> {
    let tracks = Tracks::new(Ellipsoid::WGS84, data);
    let mut v = Vec::new();
    tracks.states_at(t, &mut v);
    v.first().copied()
}

#[test]
fn dead_reckoning_follows_sog_and_cog() {
    let [lat, lon, az, d, lat2, lon2] = row(54.533, 18.563, 37.0, 150.0);
    let sog = d / (20.0 * KNOT_M_S); // 150 m in 20 s
    let data = AisData {
        reports: vec![rep(100.0, lat, lon, Some(sog), Some(az), None)],
        ..AisData::default()
    };
    let s = at(&data, 120.0).unwrap();
    // Interpolated in latitude and longitude toward the point 30 s out:
    // the line in degrees is off the geodesic by millimetres.
    let e = err_m(s.lat_deg, s.lon_deg, lat2, lon2);
    eprintln!("dead reckoning off GeographicLib by {e} m");
    assert!(e < 0.01, "{e} m");
    assert_eq!(s.extrapolated_s, 20.0);
    assert_eq!(s.growth_s2, 400.0);
    assert!(at(&data, 99.9).is_none(), "never before the first report");
    assert!(at(&data, 100.0 + MAX_EXTRAPOLATION_S).is_some());
    assert!(at(&data, 100.0 + MAX_EXTRAPOLATION_S + 0.01).is_none());
    // Moving without a course: not extrapolated; without SOG: only at the report time.
    let no_cog = AisData {
        reports: vec![rep(100.0, lat, lon, Some(3.0), None, None)],
        ..AisData::default()
    };
    assert!(at(&no_cog, 101.0).is_none());
    let no_sog = AisData {
        reports: vec![rep(100.0, lat, lon, None, None, None)],
        ..AisData::default()
    };
    assert!(at(&no_sog, 100.0).is_some() && at(&no_sog, 100.5).is_none());
}

#[test]
fn interpolation_between_reports_at_most_60_s_apart() {
    let a = rep(0.0, 54.50, 18.50, Some(10.0), Some(0.0), Some(0.0));
    let b = rep(40.0, 54.51, 18.52, Some(10.0), Some(0.0), Some(0.0));
    let data = AisData {
        reports: vec![b, a],
        ..AisData::default()
    }; // any order
    let s = at(&data, 10.0).unwrap();
    assert!((s.lat_deg - 54.5025).abs() < 1e-12 && (s.lon_deg - 18.505).abs() < 1e-12);
    assert_eq!(s.extrapolated_s, 0.0);
    assert_eq!(s.growth_s2, 10.0 * 30.0);
    // 61 s apart: dead-reckoned from the first, for 30 s only.
    let c = rep(61.0, 54.51, 18.52, Some(10.0), Some(0.0), Some(0.0));
    let data = AisData {
        reports: vec![a, c],
        ..AisData::default()
    };
    assert_eq!(at(&data, 20.0).unwrap().extrapolated_s, 20.0);
    assert!(at(&data, 45.0).is_none());
}

#[test]
fn the_point_is_moved_to_the_hull_centre() {
    let [lat, lon, az, d, lat2, lon2] = row(54.533, 18.563, 90.0, 150.0);
    // Antenna 300 m behind the bow, at the stern: the centre 150 m ahead.
    let dims = Dimensions {
        a_m: 2.0 * d,
        b_m: 0.0,
        c_m: 4.0,
        d_m: 4.0,
    };
    let mut data = AisData {
        reports: vec![rep(0.0, lat, lon, Some(0.0), Some(10.0), Some(az))],
        ..AisData::default()
    };
    data.dimensions.insert(7, dims);
    let s = at(&data, 0.0).unwrap();
    assert!(err_m(s.lat_deg, s.lon_deg, lat2, lon2) < 1e-4);
    // Heading 511: COG orients the hull.
    data.reports[0].heading_deg = None;
    data.reports[0].cog_deg = Some(az);
    let s = at(&data, 0.0).unwrap();
    assert!(err_m(s.lat_deg, s.lon_deg, lat2, lon2) < 1e-4);
    // Starboard of a ship heading 0° is east: C = 0, D = 300 → 150 m east.
    let [.., lat3, lon3] = row(54.533, 18.563, 90.0, 150.0);
    data.dimensions.insert(
        7,
        Dimensions {
            a_m: 0.0,
            b_m: 0.0,
            c_m: 0.0,
            d_m: 2.0 * d,
        },
    );
    data.reports[0].cog_deg = Some(0.0);
    let s = at(&data, 0.0).unwrap();
    assert!(err_m(s.lat_deg, s.lon_deg, lat3, lon3) < 1e-4);
    // All zero: unknown, the antenna point.
    data.dimensions.insert(7, Dimensions::default());
    let s = at(&data, 0.0).unwrap();
    assert_eq!((s.lat_deg, s.lon_deg), (lat, lon));
}
