//! The points file (CSV) parser: what spreadsheets write, and its errors.

use shorefix_config::parse_points;

const ROWS: &str = "u,v,lat,lon,h\n960.5,700.25,54.5349,18.5689,31.4\n120.0,402.0,horizon\n";

#[test]
fn a_byte_order_mark_before_the_header_is_skipped() {
    // Excel's "CSV UTF-8" starts the file with U+FEFF.
    let text = format!("\u{feff}{ROWS}");
    let pts = parse_points(&text).expect("a BOM is not part of the header");
    assert_eq!(pts.control.len(), 1);
    assert_eq!(pts.horizon.len(), 1);
    assert_eq!(pts.control_rows, [2]);
    assert_eq!(pts.horizon_rows, [3]);
    assert_eq!(pts.control[0].u, 960.5);
}

#[test]
fn a_byte_order_mark_before_the_first_point_is_skipped() {
    let text = "\u{feff}960.5,700.25,54.5349,18.5689,31.4,0.5\r\n120.0,402.0,horizon\r\n";
    let pts = parse_points(text).expect("a BOM is not part of u");
    assert_eq!(pts.control[0].u, 960.5);
    assert_eq!(pts.control[0].sigma_px, Some(0.5));
    assert_eq!(pts.horizon[0].v, 402.0);
    // Before a comment line, too.
    let text = format!("\u{feff}# surveyed 2024-05-02\n{ROWS}");
    assert_eq!(parse_points(&text).expect("parses").control_rows, [3]);
}

#[test]
fn a_byte_order_mark_elsewhere_is_still_an_error() {
    let text = "960.5,700.25,54.5349,18.5689,31.4\n\u{feff}120.0,402.0,horizon\n";
    let e = parse_points(text).unwrap_err().to_string();
    assert!(
        e.starts_with("row 2, column 1 (u): not a finite number"),
        "{e}"
    );
}

#[test]
fn errors_name_row_and_column() {
    let e = parse_points("u,v,lat,lon,h\n1,2,95,18,0\n")
        .unwrap_err()
        .to_string();
    assert_eq!(e, "row 2, column 3 (lat): must be in [-90, 90], got 95");
    let e = parse_points("1,2,horizon,0\n").unwrap_err().to_string();
    assert_eq!(
        e,
        "row 1, column 4 (sigma_px): must be greater than 0, got 0"
    );
    let e = parse_points("1,2,3\n").unwrap_err().to_string();
    assert!(e.starts_with("row 1: expected u,v,lat,lon,h"), "{e}");
}
