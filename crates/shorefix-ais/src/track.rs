//! Ship tracks: each MMSI's reports, and its waterline point at any time.
//!
//! ## Model
//!
//! At time t the track of one MMSI with reports r₀ … rₙ (report times
//! t₀ ≤ … ≤ tₙ, seconds):
//!
//! - t < t₀: no position (never extrapolated backwards).
//! - tᵢ ≤ t ≤ tᵢ₊₁ with tᵢ₊₁ − tᵢ ≤ [`MAX_GAP_S`] (60 s): latitude and
//!   longitude interpolated linearly, s = (t − tᵢ)/(tᵢ₊₁ − tᵢ) (the chord
//!   of a few hundred metres differs from the geodesic by micrometres);
//!   orientation from the nearer report.
//! - otherwise, 0 ≤ t − tᵢ ≤ [`MAX_EXTRAPOLATION_S`] (30 s) after the
//!   latest report tᵢ ≤ t: dead reckoning, moved SOG · (t − tᵢ) metres
//!   (SOG in knots × 1852/3600) along the azimuth COG; a report without SOG,
//!   or moving without COG, is not extrapolated.
//!
//! The antenna is then moved to the waterline below the hull's centre: with
//! AIS dimensions A (antenna to bow), B (to stern), C (to port), D (to
//! starboard), metres, and the orientation θ (true heading, or COG when the
//! heading is 511 "not available"), the centre is
//! ((A − B)/2) f + ((D − C)/2) s from the antenna, f = (sin θ, cos θ) the
//! bow's direction and s = (cos θ, −sin θ) starboard, in (east, north).
//! All-zero dimensions are "unknown", and so is a ship without a
//! dimensions message or orientation: the antenna point is used.
//!
//! Both moves are made in the local east-north-up frame at the point
//! ([`shorefix_core::Enu`]): ECEF = origin + R (e, n, 0), then back to
//! geodetic ([`shorefix_core::Ellipsoid::to_geodetic`]). The tangent plane
//! rises above the ellipsoid by d²/(2R), 0.8 mm at 100 m: the height is
//! then set to the water's.

use std::collections::HashMap;

use shorefix_core::{DVec3, Ellipsoid, Enu, Geodetic, Normal};

use crate::bad::BadLines;

/// Reports at most this far apart (seconds) are interpolated.
pub const MAX_GAP_S: f64 = 60.0;
/// How long after its latest report a ship is dead-reckoned, seconds.
pub const MAX_EXTRAPOLATION_S: f64 = 30.0;
/// One knot, metres per second (1852 m per hour).
pub const KNOT_M_S: f64 = 1852.0 / 3600.0;

/// One position report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Report {
    /// Report time, UTC seconds (Unix time): for NMEA the receive time
    /// corrected to the message's second ([`crate::nmea::report_time`]).
    pub time_s: f64,
    /// The ship's MMSI.
    pub mmsi: u32,
    /// Antenna latitude, degrees (WGS84).
    pub lat_deg: f64,
    /// Antenna longitude, degrees.
    pub lon_deg: f64,
    /// Speed over ground, knots.
    pub sog_kn: Option<f64>,
    /// Course over ground, degrees clockwise from true north.
    pub cog_deg: Option<f64>,
    /// True heading, degrees clockwise from north.
    pub heading_deg: Option<f64>,
}

/// AIS dimensions: the antenna's distances to the hull's ends, metres.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Dimensions {
    /// A: antenna to bow.
    pub a_m: f64,
    /// B: antenna to stern.
    pub b_m: f64,
    /// C: antenna to port.
    pub c_m: f64,
    /// D: antenna to starboard.
    pub d_m: f64,
}

impl Dimensions {
    /// The hull centre from the antenna in the ship's frame, metres: (forward,
    /// starboard) = ((A − B)/2, (D − C)/2); `None` when all four are zero
    /// ("unknown").
    #[must_use]
    pub fn centre_offset(&self) -> Option<(f64, f64)> {
        if self.a_m == 0.0 && self.b_m == 0.0 && self.c_m == 0.0 && self.d_m == 0.0 {
            return None;
        }
        Some((0.5 * (self.a_m - self.b_m), 0.5 * (self.d_m - self.c_m)))
    }
}

/// What an AIS file gave.
#[derive(Clone, Debug, Default)]
pub struct AisData {
    /// Position reports, in file order.
    pub reports: Vec<Report>,
    /// The latest dimensions of each MMSI.
    pub dimensions: HashMap<u32, Dimensions>,
    /// Lines skipped, by kind.
    pub bad: BadLines,
    /// Messages decoded but not used (other types, dimensions messages
    /// without dimensions).
    pub other_messages: usize,
}

/// A ship's waterline point at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShipState {
    /// The ship's MMSI.
    pub mmsi: u32,
    /// Waterline point below the hull's centre (or the antenna), degrees.
    pub lat_deg: f64,
    /// Longitude, degrees.
    pub lon_deg: f64,
    /// How far past its last report the point was dead-reckoned, seconds (0
    /// when interpolated).
    pub extrapolated_s: f64,
    /// The motion model's time product, s²: τ₀τ₁ between reports (τ₀ = t −
    /// tᵢ, τ₁ = tᵢ₊₁ − t), (t − tᵢ)² when dead-reckoned. An unmodelled
    /// acceleration a moves the ship up to ½ a τ₀τ₁ off the chord, ½ a τ²
    /// off the dead-reckoned line ([`crate::predict`]).
    pub growth_s2: f64,
}

/// The tracks of all ships.
#[derive(Clone, Debug)]
pub struct Tracks {
    ellipsoid: Ellipsoid,
    ships: Vec<(u32, Vec<Report>, Option<Dimensions>)>,
}

impl Tracks {
    /// Tracks from reports (any order) and dimensions, on `ellipsoid`.
    #[must_use]
    pub fn new(ellipsoid: Ellipsoid, data: &AisData) -> Self {
        let mut by: HashMap<u32, Vec<Report>> = HashMap::new();
        for r in &data.reports {
            by.entry(r.mmsi).or_default().push(*r);
        }
        let mut ships: Vec<_> = by
            .into_iter()
            .map(|(mmsi, mut rs)| {
                rs.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
                (mmsi, rs, data.dimensions.get(&mmsi).copied())
            })
            .collect();
        ships.sort_by_key(|s| s.0);
        Self { ellipsoid, ships }
    }

    /// Number of ships (MMSIs with at least one report).
    #[must_use]
    pub fn len(&self) -> usize {
        self.ships.len()
    }

    /// No ships.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.ships.is_empty()
    }

    /// Every ship with a position at `t_s`, by MMSI, appended to `out`
    /// (cleared first).
    pub fn states_at(&self, t_s: f64, out: &mut Vec<ShipState>) {
        out.clear();
        for (mmsi, reports, dims) in &self.ships {
            if let Some(s) = state_at(&self.ellipsoid, *mmsi, reports, dims.as_ref(), t_s) {
                out.push(s);
            }
        }
    }
}

/// One ship's waterline point at `t` (see the module's model).
fn state_at(
    ell: &Ellipsoid,
    mmsi: u32,
    reports: &[Report],
    dims: Option<&Dimensions>,
    t: f64,
) -> Option<ShipState> {
    // The last report at or before t.
    let i = reports.partition_point(|r| r.time_s <= t).checked_sub(1)?;
    let r0 = reports.get(i)?;
    let next = reports
        .get(i + 1)
        .filter(|r1| r1.time_s - r0.time_s <= MAX_GAP_S);
    let (lat, lon, orient, dt, growth, travel) = match next {
        Some(r1) if r1.time_s > r0.time_s => {
            let s = (t - r0.time_s) / (r1.time_s - r0.time_s);
            let mut dlon = r1.lon_deg - r0.lon_deg;
            if dlon > 180.0 {
                dlon -= 360.0;
            } else if dlon < -180.0 {
                dlon += 360.0;
            }
            let near = if s < 0.5 { r0 } else { r1 };
            let lat = r0.lat_deg + s * (r1.lat_deg - r0.lat_deg);
            let growth = (t - r0.time_s) * (r1.time_s - t);
            (
                lat,
                r0.lon_deg + s * dlon,
                orientation(near),
                0.0,
                growth,
                0.0,
            )
        }
        _ => {
            let dt = t - r0.time_s;
            if dt > MAX_EXTRAPOLATION_S {
                return None;
            }
            let speed = if dt > 0.0 {
                r0.sog_kn.map(|k| k * KNOT_M_S)?
            } else {
                0.0
            };
            if speed > 0.0 && r0.cog_deg.is_none() {
                return None;
            }
            (
                r0.lat_deg,
                r0.lon_deg,
                orientation(r0),
                dt,
                dt * dt,
                speed * dt,
            )
        }
    };
    let mut east = 0.0;
    let mut north = 0.0;
    if travel > 0.0 {
        let (s, c) = r0.cog_deg.unwrap_or(0.0).to_radians().sin_cos();
        east += travel * s;
        north += travel * c;
    }
    if let (Some((fwd, stbd)), Some(theta)) = (dims.and_then(Dimensions::centre_offset), orient) {
        let (s, c) = theta.to_radians().sin_cos();
        east += fwd * s + stbd * c;
        north += fwd * c - stbd * s;
    }
    let (lat_deg, lon_deg) = if east == 0.0 && north == 0.0 {
        (lat, lon)
    } else {
        let g = move_en(ell, lat, lon, east, north);
        (g.lat_deg, g.lon_deg)
    };
    Some(ShipState {
        mmsi,
        lat_deg,
        lon_deg,
        extrapolated_s: dt,
        growth_s2: growth,
    })
}

/// The point `east_m`, `north_m` metres from (lat, lon) in its local ENU
/// frame (see the module's model), as geodetic degrees.
#[must_use]
pub fn move_en(ell: &Ellipsoid, lat_deg: f64, lon_deg: f64, east_m: f64, north_m: f64) -> Geodetic {
    let frame = Enu::new(ell, Geodetic::new(lat_deg, lon_deg, 0.0), Normal::Geodetic);
    ell.to_geodetic(frame.to_ecef(DVec3::new(east_m, north_m, 0.0)))
}

/// The hull's orientation: the true heading, else COG, degrees.
fn orientation(r: &Report) -> Option<f64> {
    r.heading_deg.or(r.cog_deg)
}
