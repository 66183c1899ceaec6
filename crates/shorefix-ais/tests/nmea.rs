//! AIS NMEA decoding through `nmea-parser`: every message type used, two-part
//! messages, report times, and bad lines counted by kind.

mod support;

use shorefix_ais::nmea::report_time;
use shorefix_ais::{read_nmea, BadKind, Dimensions, Report};
use support::*;

fn report(mmsi: u32, heading: Option<f64>) -> Report {
    Report {
        time_s: 0.0,
        mmsi,
        lat_deg: 54.54321,
        lon_deg: 18.60123,
        sog_kn: Some(12.3),
        cog_deg: Some(224.5),
        heading_deg: heading,
    }
}

#[test]
fn position_and_static_messages_decode() {
    let dims = Dimensions {
        a_m: 100.0,
        b_m: 20.0,
        c_m: 5.0,
        d_m: 11.0,
    };
    let mut log = String::new();
    for (k, s) in sentences(&type5(244_000_001, &dims), 3).iter().enumerate() {
        log += &format!("1734390000.{k},{s}\n");
    }
    log += &format!("1734390001.0,{}\n", sentences(&type24a(244_000_002), 0)[0]);
    log += &format!(
        "1734390001.5,{}\n",
        sentences(&type24b(244_000_002, &dims), 0)[0]
    );
    log += &format!(
        "1734390012.25,{}\n",
        sentences(&type1(&report(244_000_001, Some(223.0)), 10), 0)[0]
    );
    log += &format!(
        "1734390013.0,{}\n",
        sentences(&type18(&report(244_000_002, None), 12), 0)[0]
    );
    let d = read_nmea(&log);
    assert_eq!(d.bad.total(), 0, "{:?}", d.bad.summary("ais"));
    assert_eq!(d.dimensions.get(&244_000_001), Some(&dims));
    assert_eq!(d.dimensions.get(&244_000_002), Some(&dims));
    assert_eq!(d.reports.len(), 2);
    let (a, b) = (d.reports[0], d.reports[1]);
    assert_eq!(a.mmsi, 244_000_001);
    assert_eq!(a.time_s, 1_734_390_010.0); // 1734390012.25 is second 12; the message says 10
    assert!((a.lat_deg - 54.54321).abs() < 1e-6 && (a.lon_deg - 18.60123).abs() < 1e-6);
    assert_eq!(a.sog_kn, Some(12.3));
    assert!((a.cog_deg.unwrap() - 224.5).abs() < 1e-9);
    assert_eq!(a.heading_deg, Some(223.0));
    assert_eq!(b.mmsi, 244_000_002);
    assert_eq!(b.time_s, 1_734_390_012.0);
    assert_eq!(b.heading_deg, None); // 511
}

#[test]
fn report_time_is_the_message_second_before_receipt() {
    // 1734390000 is second 0 of its minute.
    assert_eq!(report_time(1_734_390_012.25, 10), 1_734_390_010.0);
    assert_eq!(report_time(1_734_390_001.0, 58), 1_734_389_998.0); // across the minute
    assert_eq!(report_time(1_734_390_009.5, 12), 1_734_390_012.0); // clock 2.5 s behind
    assert_eq!(report_time(1_734_390_012.25, 60), 1_734_390_012.25); // not available
    assert_eq!(report_time(1_734_390_040.0, 59), 1_734_389_999.0); // 41 s late
}

#[test]
fn bad_lines_are_counted_by_kind() {
    let good = sentences(&type1(&report(244_000_001, Some(223.0)), 10), 0)[0].clone();
    let (body, _) = good.rsplit_once('*').unwrap();
    let dims = Dimensions {
        a_m: 10.0,
        b_m: 20.0,
        c_m: 5.0,
        d_m: 1.0,
    };
    let two = sentences(&type5(244_000_003, &dims), 4);
    let short = with_checksum("!AIVDM,1,1,,A,13u?etPv2;0n:dDP,0");
    let mut bits8 = Bits::default();
    bits8
        .u(8, 6)
        .u(0, 2)
        .u(244_000_001, 30)
        .u(0, 2)
        .u(0, 16)
        .u(0, 48);
    let type8 = sentences(&bits8, 0)[0].clone();
    let mut bits19 = Bits::default();
    bits19.u(19, 6).u(0, 2).u(244_000_001, 30).zeros(276);
    let type19 = sentences(&bits19, 0)[0].clone();
    let mut bits63 = Bits::default();
    bits63.u(63, 6).zeros(162);
    let type63 = sentences(&bits63, 0)[0].clone();
    let mut no_pos = report(244_000_001, None);
    no_pos.lat_deg = 91.0;
    no_pos.lon_deg = 181.0;
    let no_pos = sentences(&type1(&no_pos, 1), 0)[0].clone();
    let lines = [
        format!("10.0,{good}"),                                        // good
        format!("11.0,{body}*00"),                                     // bad checksum
        format!("12.0,{body}"),                                        // no checksum: truncated
        format!("13.0,{short}"),                                       // payload too short
        format!("garbage,{good}"),                                     // no time
        format!("14.0,{}", with_checksum("!AIVDM,1,1,,A,13u?é,0")),    // not ASCII
        format!("15.0,{}", with_checksum("!AIVDM,1,1,,A,13u\"etP,0")), // outside the alphabet
        format!("16.0,{}", with_checksum("!AIVDM,1,1")),               // too few fields
        format!("17.0,{type8}"),                                       // type 8: not read
        format!("18.0,{type19}"),                                      // type 19: not read
        format!("19.0,{type63}"),                                      // no such type
        format!("9.0,{good}"),                                         // out of order
        format!(
            "20.0,{}",
            with_checksum("!AIVDM,3,1,7,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0")
        ),
        format!("21.0,{}", two[1]), // second part without first
        format!("22.0,{}", two[0]), // first part, never completed
        format!("23.0,{no_pos}"),   // position not available
        "".to_string(),             // ignored
        format!("24.0,{good}"),     // good
    ];
    let d = read_nmea(&lines.join("\n"));
    let c = |k| d.bad.count(k);
    assert_eq!(d.reports.len(), 2);
    assert_eq!(c(BadKind::BadChecksum), 1);
    assert_eq!(c(BadKind::Truncated), 5, "{:?}", d.bad.summary("ais"));
    assert_eq!(c(BadKind::Malformed), 3);
    assert_eq!(c(BadKind::UnknownType), 3);
    assert_eq!(c(BadKind::OutOfOrder), 1);
    assert_eq!(c(BadKind::TooManyParts), 1);
    assert_eq!(c(BadKind::NoPosition), 1);
    let s = d.bad.summary("ais").unwrap();
    assert!(s.starts_with("ais: 15 bad lines skipped: 3 malformed (first at line 5), 5 truncated (first at line 3)"), "{s}");
}

#[test]
fn every_cut_of_a_log_is_read_without_a_panic() {
    let dims = Dimensions {
        a_m: 10.0,
        b_m: 20.0,
        c_m: 5.0,
        d_m: 1.0,
    };
    let mut log = String::new();
    for s in sentences(&type5(244_000_003, &dims), 4) {
        log += &format!("1.0,{s}\n");
    }
    log += &format!(
        "2.0,{}\n",
        sentences(&type18(&report(244_000_002, None), 12), 0)[0]
    );
    for cut in 0..log.len() {
        let mut damaged = log.clone();
        damaged.truncate(cut);
        let _ = read_nmea(&damaged);
        let mut flipped = log.clone().into_bytes();
        flipped[cut] ^= 0x15;
        let _ = read_nmea(&String::from_utf8_lossy(&flipped));
    }
}
