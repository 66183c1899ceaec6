//! # shorefix-ais
//!
//! Documentation: `docs/ais.md`.
//!
//! Ships as moving control points: AIS reports (NMEA 0183 with a
//! receive-time prefix, [`nmea`], or CSV, [`csv`]) make per-ship tracks
//! ([`track`]), each ship's waterline point is projected into the image
//! with its covariance ([`predict`]), and the camera's detections of hulls
//! are matched to ships frame by frame by an optimal assignment under a χ²
//! gate ([`associate`](mod@associate)). [`scenario`] makes seeded synthetic traffic for
//! tests and benchmarks.
//!
//! Units: degrees and metres (WGS84 or the camera's ellipsoid), seconds of
//! UTC (Unix time), knots for SOG as AIS sends it, pixels in the project's
//! convention (u right, v down, the top-left pixel's centre at (0, 0)).

pub mod assign;
pub mod associate;
pub mod bad;
pub mod csv;
pub mod nmea;
pub mod predict;
pub mod scenario;
pub mod track;

pub use associate::{associate, gate_for, Association, Matched, GATE_PROBABILITY};
pub use bad::{BadKind, BadLines};
pub use csv::{read_ais_csv, read_detections, Detection, Detections};
pub use nmea::read_nmea;
pub use predict::{Predicted, Predictor};
pub use track::{AisData, Dimensions, Report, ShipState, Tracks};
