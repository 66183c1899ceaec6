//! The CSV inputs: required headers, bad rows counted by kind.

use shorefix_ais::{read_ais_csv, read_detections, BadKind};

#[test]
fn detections_need_their_header() {
    let e = read_detections("1734390000.0,512.5,700.25\n", 1920, 1080).unwrap_err();
    assert!(
        e.starts_with("detections: the first line must be a header naming the columns time,u,v"),
        "{e}"
    );
    assert!(!e.contains('\n'));
    assert!(read_detections("", 1920, 1080).is_err());
}

#[test]
fn detections_bad_rows_are_counted() {
    let text = "time,u,v,width,height,score\n\
                10.0,512.5,700.25,40,12,0.9\n\
                10.0,1919.5,1079.5\n\
                10.0,1920.0,500\n\
                10.0,-0.6,500\n\
                9.0,100,100\n\
                11.0,abc,100\n\
                11.0,100\n\
                11.0,NaN,100\n\
                12.0,100,100\n";
    let d = read_detections(text, 1920, 1080).unwrap();
    assert_eq!(d.detections.len(), 3);
    assert_eq!(d.detections[1].u, 1919.5);
    assert_eq!(d.bad.count(BadKind::OutsideImage), 2);
    assert_eq!(d.bad.count(BadKind::OutOfOrder), 1);
    assert_eq!(d.bad.count(BadKind::Malformed), 2);
    assert_eq!(d.bad.count(BadKind::Truncated), 1);
    // Columns in another order are read by name.
    let d = read_detections("u,v,time\n1,2,3\n", 1920, 1080).unwrap();
    assert_eq!(
        (d.detections[0].time_s, d.detections[0].u, d.detections[0].v),
        (3.0, 1.0, 2.0)
    );
}

#[test]
fn ais_csv() {
    let e = read_ais_csv("1,2,3,4\n").unwrap_err();
    assert!(
        e.starts_with(
            "AIS CSV: the first line must be a header naming the columns time,mmsi,lat,lon"
        ),
        "{e}"
    );
    let text = "time,mmsi,lat,lon,sog,cog,heading\n\
                1.0,244000001,54.5,18.6,10.5,90.0,511\n\
                2.0,244000001,54.5,18.6,,,\n\
                3.0,244000001,91.0,18.6,1,1,1\n\
                1.5,244000001,54.5,18.6\n\
                4.0,x,54.5,18.6\n\
                5.0,244000002,54.5,18.6,102.3,360,89\n";
    let d = read_ais_csv(text).unwrap();
    assert_eq!(d.reports.len(), 3);
    let r = d.reports[0];
    assert_eq!(
        (r.sog_kn, r.cog_deg, r.heading_deg),
        (Some(10.5), Some(90.0), None)
    );
    assert_eq!((d.reports[1].sog_kn, d.reports[1].cog_deg), (None, None));
    let r = d.reports[2];
    assert_eq!(
        (r.sog_kn, r.cog_deg, r.heading_deg),
        (None, None, Some(89.0))
    );
    assert_eq!(d.bad.count(BadKind::NoPosition), 1);
    assert_eq!(d.bad.count(BadKind::OutOfOrder), 1);
    assert_eq!(d.bad.count(BadKind::Malformed), 1);
}
