//! A real AIS log: a subset of gpsd's test/sample.aivdm (tests/data, with
//! its source and licence), given receive times, decoded through
//! `nmea-parser`. Every message type in it decodes or is counted, the
//! two-part type 5 joins, type 24's halves join, a bad checksum is counted;
//! the expected values are the sample file's own comments (decodes checked
//! by its authors with the noaadata tools and the Maritec decoder).

use shorefix_ais::{read_nmea, BadKind, Dimensions};

/// The sample's sentences, each prefixed with a receive time (1000 s + its
/// index; UTC seconds 0–59 of the messages are then corrected into the
/// minute before), plus one copy of the first with a broken checksum.
fn log() -> String {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/gpsd-sample.aivdm"
    ))
    .unwrap();
    let mut out = String::new();
    let mut k = 0;
    for l in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
    {
        out += &format!("{}.0,{l}\n", 1200 + k);
        k += 1;
    }
    let first = text.lines().find(|l| l.starts_with("!AIVDM")).unwrap();
    out += &format!("{}.0,{}\n", 1200 + k, first.replace("*4A", "*4B"));
    out
}

#[test]
fn every_type_in_a_real_log_decodes_or_is_counted() {
    let d = read_nmea(&log());
    let c = |k| d.bad.count(k);
    assert_eq!(c(BadKind::BadChecksum), 1);
    assert_eq!(c(BadKind::Malformed), 1, "the part without '!'");
    assert_eq!(c(BadKind::TooManyParts), 3, "the three-part type 8");
    assert_eq!(c(BadKind::Truncated), 1, "the 163-bit type 1");
    assert_eq!(
        c(BadKind::UnknownType),
        1,
        "type 19 (not decoded by nmea-parser)"
    );
    assert_eq!(d.bad.total(), 7, "{:?}", d.bad.summary("sample"));
    assert_eq!(d.other_messages, 2, "types 4 and 21");
    // (mmsi, lat, lon, sog, cog, heading, UTC second) from the file's comments.
    let expected = [
        (
            371_798_000,
            48.381_633_333,
            -123.395_383_333,
            Some(12.3),
            Some(224.0),
            Some(215.0),
            33,
        ),
        (
            440_348_000,
            43.080_15,
            -70.7582,
            Some(0.0),
            Some(93.4),
            None,
            13,
        ),
        (
            356_302_000,
            40.392_358_333,
            -71.626_143_333,
            Some(13.9),
            Some(87.7),
            Some(91.0),
            41,
        ),
        (
            563_808_000,
            36.91,
            -76.327_533_333,
            Some(0.0),
            Some(252.0),
            Some(352.0),
            35,
        ),
        (
            338_087_471,
            40.684_54,
            -74.072_131_667,
            Some(0.1),
            Some(79.6),
            None,
            49,
        ),
        (
            338_088_483,
            43.115_558_33,
            -70.811_196_6,
            Some(0.0),
            Some(171.6),
            None,
            20,
        ),
        (
            368_161_000,
            39.480_925,
            -72.233_848_333,
            Some(5.1),
            Some(34.9),
            None,
            17,
        ),
    ];
    assert_eq!(d.reports.len(), expected.len());
    for (r, (mmsi, lat, lon, sog, cog, hdg, sec)) in d.reports.iter().zip(expected) {
        assert_eq!(r.mmsi, mmsi);
        // AIS positions are in 1/10 000 minute (1.7e-6°).
        assert!(
            (r.lat_deg - lat).abs() < 2e-6 && (r.lon_deg - lon).abs() < 2e-6,
            "{r:?}"
        );
        let close = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(a), Some(b)) => (a - b).abs() < 1e-9,
            (a, b) => a == b,
        };
        assert!(
            close(r.sog_kn, sog) && close(r.cog_deg, cog) && close(r.heading_deg, hdg),
            "{r:?}"
        );
        assert_eq!(r.time_s.rem_euclid(60.0), f64::from(sec), "{r:?}");
    }
    let dims = |a, b, c, d| Dimensions {
        a_m: a,
        b_m: b,
        c_m: c,
        d_m: d,
    };
    assert_eq!(
        d.dimensions.get(&351_759_000),
        Some(&dims(225.0, 70.0, 1.0, 31.0)),
        "type 5, two parts"
    );
    assert_eq!(
        d.dimensions.get(&271_041_815),
        Some(&dims(0.0, 15.0, 0.0, 5.0)),
        "type 24 A and B"
    );
    assert_eq!(d.dimensions.len(), 2);
}
