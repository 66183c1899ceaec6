//! # shorefix-ais
//!
//! Ships as moving control points: AIS reports (NMEA 0183 with a
//! receive-time prefix, [`nmea`], or CSV, [`csv`]) make per-ship tracks
//! ([`track`]) that give each ship's waterline point at any detection time.
//!
//! Units: degrees and metres (WGS84 or the camera's ellipsoid), seconds of
//! UTC (Unix time), knots for SOG as AIS sends it, pixels in the project's
//! convention (u right, v down, the top-left pixel's centre at (0, 0)).

pub mod bad;
pub mod csv;
pub mod nmea;
pub mod track;

pub use bad::{BadKind, BadLines};
pub use csv::{read_ais_csv, read_detections, Detection, Detections};
pub use nmea::read_nmea;
pub use track::{AisData, Dimensions, Report, ShipState, Tracks};
