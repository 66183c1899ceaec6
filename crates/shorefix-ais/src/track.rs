//! Ship tracks: each MMSI's reports, and its waterline point at any time.
//!
//! ## Model
//!
//! Each report's antenna point is first moved to the waterline below the
//! hull's centre, c₀ … cₙ (report times t₀ ≤ … ≤ tₙ, seconds). At time t:
//!
//! - t < t₀: no position (never extrapolated backwards).
//! - tᵢ ≤ t ≤ tᵢ₊₁ with tᵢ₊₁ − tᵢ ≤ [`MAX_GAP_S`] (60 s): cᵢ and cᵢ₊₁
//!   interpolated linearly in latitude and longitude, s = (t − tᵢ)/(tᵢ₊₁ −
//!   tᵢ) (a straight line in degrees over a few hundred metres is off the
//!   geodesic by millimetres: 1.3 mm at 150 m of 225 m at 54.5° N,
//!   `tests/track.rs`).
//! - otherwise, 0 ≤ t − tᵢ ≤ [`MAX_EXTRAPOLATION_S`] (30 s) after the
//!   latest report tᵢ ≤ t: dead reckoning, cᵢ moved SOG · (t − tᵢ) metres
//!   (SOG in knots × 1852/3600) along the azimuth COG, as the linear
//!   interpolation in latitude and longitude between cᵢ and cᵢ moved for the
//!   whole 30 s (at most 232 m at 15 kn: millimetres again); a
//!   report without SOG, or moving without COG, is not extrapolated.
//!
//! The centre: with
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
    ships: Vec<(u32, Vec<Node>)>,
}

/// One report, moved to the hull centre, with its dead-reckoning end.
#[derive(Clone, Copy, Debug)]
struct Node {
    time_s: f64,
    /// The hull centre at the report, degrees.
    lat: f64,
    lon: f64,
    /// That point dead-reckoned [`MAX_EXTRAPOLATION_S`] along COG; `None`
    /// without SOG, or moving without COG.
    end: Option<(f64, f64)>,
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
                let dims = data.dimensions.get(&mmsi);
                let nodes = rs.iter().map(|r| node(&ellipsoid, r, dims)).collect();
                (mmsi, nodes)
            })
            .collect();
        ships.sort_by_key(|s| s.0);
        Self { ships }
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
        for (mmsi, nodes) in &self.ships {
            if let Some(s) = state_at(*mmsi, nodes, t_s) {
                out.push(s);
            }
        }
    }
}

/// A report's hull centre and dead-reckoning end (see the module's model).
fn node(ell: &Ellipsoid, r: &Report, dims: Option<&Dimensions>) -> Node {
    let (mut lat, mut lon) = (r.lat_deg, r.lon_deg);
    if let (Some((fwd, stbd)), Some(theta)) =
        (dims.and_then(Dimensions::centre_offset), orientation(r))
    {
        let (s, c) = theta.to_radians().sin_cos();
        let g = move_en(ell, lat, lon, fwd * s + stbd * c, fwd * c - stbd * s);
        (lat, lon) = (g.lat_deg, g.lon_deg);
    }
    let end = r.sog_kn.and_then(|sog| {
        if sog == 0.0 {
            return Some((lat, lon));
        }
        let cog = r.cog_deg?;
        let d = sog * KNOT_M_S * MAX_EXTRAPOLATION_S;
        let (s, c) = cog.to_radians().sin_cos();
        let g = move_en(ell, lat, lon, d * s, d * c);
        Some((g.lat_deg, g.lon_deg))
    });
    Node {
        time_s: r.time_s,
        lat,
        lon,
        end,
    }
}

/// (lat, lon) a fraction `s` of the way from `a` to `b`, the longitude
/// across the antimeridian the short way.
fn lerp(a: (f64, f64), b: (f64, f64), s: f64) -> (f64, f64) {
    let mut dlon = b.1 - a.1;
    if dlon > 180.0 {
        dlon -= 360.0;
    } else if dlon < -180.0 {
        dlon += 360.0;
    }
    let mut lon = a.1 + s * dlon;
    if lon > 180.0 {
        lon -= 360.0;
    } else if lon <= -180.0 {
        lon += 360.0;
    }
    (a.0 + s * (b.0 - a.0), lon)
}

/// One ship's waterline point at `t` (see the module's model).
fn state_at(mmsi: u32, nodes: &[Node], t: f64) -> Option<ShipState> {
    // The last report at or before t.
    let i = nodes.partition_point(|r| r.time_s <= t).checked_sub(1)?;
    let r0 = nodes.get(i)?;
    let next = nodes
        .get(i + 1)
        .filter(|r1| r1.time_s - r0.time_s <= MAX_GAP_S);
    let ((lat_deg, lon_deg), dt, growth) = match next {
        // Past the partition point: r1.time_s > t ≥ r0.time_s.
        Some(r1) => {
            let s = (t - r0.time_s) / (r1.time_s - r0.time_s);
            let p = lerp((r0.lat, r0.lon), (r1.lat, r1.lon), s);
            (p, 0.0, (t - r0.time_s) * (r1.time_s - t))
        }
        None => {
            let dt = t - r0.time_s;
            if dt > MAX_EXTRAPOLATION_S {
                return None;
            }
            let p = if dt == 0.0 {
                (r0.lat, r0.lon)
            } else {
                lerp((r0.lat, r0.lon), r0.end?, dt / MAX_EXTRAPOLATION_S)
            };
            (p, dt, dt * dt)
        }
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
