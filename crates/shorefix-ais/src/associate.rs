//! Detections named by ships: per frame, a globally optimal assignment
//! under a χ² gate.
//!
//! A frame is a run of detections with equal times. Each ship with a
//! position at that time ([`Tracks::states_at`]) that projects into the
//! image ([`Predictor::predict`]) is a candidate; a detection–ship pair is
//! admissible when its squared Mahalanobis distance m² ≤ G, the gate. Among
//! the one-to-one matchings of admissible pairs, the one of least
//! Σ (m² − G) is taken: every admissible pair is worth G − m² > 0, so the
//! matching is as large and as close as it can be, and no detection or ship
//! is used twice. It is found by [`min_cost_assignment`] on each connected
//! group of admissible pairs (most are one ship and one detection), with
//! cost m² − G for admissible pairs and 0 (no match) otherwise.
//!
//! With Gaussian errors m² of the true pair is χ² with 2 degrees of
//! freedom, P(m² ≤ x) = 1 − e^(−x/2): the gate of probability p is
//! G = −2 ln(1 − p), [`gate_for`]; the default p = 0.997 gives 11.618.

use shorefix_core::{DVec3, Geodetic};

use crate::assign::min_cost_assignment;
use crate::csv::Detection;
use crate::predict::{Predicted, Predictor};
use crate::track::{ShipState, Tracks};

/// The default gate's probability of holding the true pair.
pub const GATE_PROBABILITY: f64 = 0.997;

/// The χ² gate of 2 degrees of freedom holding the true pair with
/// probability `p` ∈ (0, 1): G = −2 ln(1 − p).
#[must_use]
pub fn gate_for(p: f64) -> f64 {
    -2.0 * (-p).ln_1p()
}

/// The ship a detection was matched to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Matched {
    /// The ship's MMSI.
    pub mmsi: u32,
    /// The ship's waterline point used for the association, degrees.
    pub ais_lat_deg: f64,
    /// Longitude, degrees.
    pub ais_lon_deg: f64,
    /// That point minus the detection's fix along the line of sight from
    /// the camera (positive away), metres; `None` without a fix.
    pub d_along_m: Option<f64>,
    /// Across it, positive to the right looking out, metres.
    pub d_cross_m: Option<f64>,
    /// The Mahalanobis distance m (not squared).
    pub mahalanobis: f64,
}

/// One detection's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Association {
    /// The detection.
    pub detection: Detection,
    /// The camera's fix of (u, v) on the water: (lat, lon, east, north) in
    /// degrees and metres in the camera's frame; `None` above the horizon.
    pub fix: Option<(f64, f64, f64, f64)>,
    /// The ship, or `None` when unmatched.
    pub ship: Option<Matched>,
}

/// Associates `detections` (in time order, as [`crate::csv::read_detections`]
/// gives them) with the ships of `tracks` under the gate `gate` (m²); one
/// result per detection, in input order.
#[must_use]
pub fn associate(
    predictor: &Predictor,
    tracks: &Tracks,
    detections: &[Detection],
    gate: f64,
) -> Vec<Association> {
    let mut out = Vec::with_capacity(detections.len());
    let mut states: Vec<ShipState> = Vec::new();
    let mut work = Work::default();
    let mut start = 0;
    while start < detections.len() {
        let t = detections.get(start).map_or(0.0, |d| d.time_s);
        let len = detections
            .get(start..)
            .map_or(0, |r| r.iter().take_while(|d| d.time_s == t).count())
            .max(1);
        let frame = detections.get(start..start + len).unwrap_or(&[]);
        tracks.states_at(t, &mut states);
        let ships: Vec<Predicted> = states.iter().filter_map(|s| predictor.predict(s)).collect();
        let assigned = work.frame(&ships, frame, gate);
        for (d, a) in frame.iter().zip(assigned) {
            out.push(result(predictor, d, a.map(|(k, m2)| (ships.get(k), m2))));
        }
        start += len;
    }
    out
}

/// One detection's row from its assignment.
fn result(p: &Predictor, d: &Detection, a: Option<(Option<&Predicted>, f64)>) -> Association {
    let cam = p.camera();
    let fix = cam
        .locate(d.u, d.v)
        .ok()
        .map(|f| (f.lat_deg, f.lon_deg, f.east_m, f.north_m));
    let ship = match a {
        Some((Some(s), m2)) => {
            let (lat, lon) = (s.ship.lat_deg, s.ship.lon_deg);
            let (along, cross) = match fix {
                Some((_, _, fe, fn_)) => {
                    let ecef =
                        cam.ellipsoid()
                            .to_ecef(Geodetic::new(lat, lon, cam.surface_height()));
                    let l: DVec3 = cam.frame().to_local(ecef);
                    let dist = fe.hypot(fn_);
                    let (ae, an) = if dist > 0.0 {
                        (fe / dist, fn_ / dist)
                    } else {
                        (0.0, 1.0)
                    };
                    let (de, dn) = (l.x - fe, l.y - fn_);
                    (Some(de * ae + dn * an), Some(de * an - dn * ae))
                }
                None => (None, None),
            };
            Some(Matched {
                mmsi: s.ship.mmsi,
                ais_lat_deg: lat,
                ais_lon_deg: lon,
                d_along_m: along,
                d_cross_m: cross,
                mahalanobis: m2.max(0.0).sqrt(),
            })
        }
        _ => None,
    };
    Association {
        detection: *d,
        fix,
        ship,
    }
}

/// Buffers reused between frames.
#[derive(Default)]
struct Work {
    parent: Vec<usize>,
    d2: Vec<f64>,
}

impl Work {
    /// Root of node `i` in the union-find forest.
    fn root(&mut self, mut i: usize) -> usize {
        while let Some(&p) = self.parent.get(i) {
            if p == i {
                break;
            }
            let gp = self.parent.get(p).copied().unwrap_or(p);
            if let Some(x) = self.parent.get_mut(i) {
                *x = gp;
            }
            i = gp;
        }
        i
    }

    /// Each detection's (ship index, m²), or `None`.
    fn frame(
        &mut self,
        ships: &[Predicted],
        dets: &[Detection],
        gate: f64,
    ) -> Vec<Option<(usize, f64)>> {
        let (nd, ns) = (dets.len(), ships.len());
        let mut out = vec![None; nd];
        if ns == 0 {
            return out;
        }
        // Nodes: detections 0..nd, ships nd..nd + ns.
        self.parent.clear();
        self.parent.extend(0..nd + ns);
        self.d2.clear();
        let mut edges = 0usize;
        for d in dets {
            for s in ships {
                self.d2.push(s.distance2(d.u, d.v));
            }
        }
        for i in 0..nd {
            for k in 0..ns {
                if self.d2.get(i * ns + k).is_some_and(|&m2| m2 <= gate) {
                    edges += 1;
                    let (a, b) = (self.root(i), self.root(nd + k));
                    if a != b {
                        if let Some(x) = self.parent.get_mut(a) {
                            *x = b;
                        }
                    }
                }
            }
        }
        if edges == 0 {
            return out;
        }
        // Group the nodes by root (sorted, no hashing); solve each group
        // that has a detection and a ship.
        let mut nodes: Vec<(usize, usize)> = (0..nd + ns).map(|i| (self.root(i), i)).collect();
        nodes.sort_unstable();
        let mut start = 0;
        while start < nodes.len() {
            let r = nodes.get(start).map_or(0, |n| n.0);
            let len = nodes
                .get(start..)
                .map_or(0, |g| g.iter().take_while(|n| n.0 == r).count());
            let group = nodes.get(start..start + len).unwrap_or(&[]);
            start += len;
            let di: Vec<usize> = group.iter().filter(|n| n.1 < nd).map(|n| n.1).collect();
            let sk: Vec<usize> = group
                .iter()
                .filter(|n| n.1 >= nd)
                .map(|n| n.1 - nd)
                .collect();
            if di.is_empty() || sk.is_empty() {
                continue;
            }
            let m2 = |i: usize, k: usize| self.d2.get(i * ns + k).copied().unwrap_or(f64::INFINITY);
            let cost = |i: usize, k: usize| {
                let x = m2(i, k);
                if x <= gate {
                    x - gate
                } else {
                    0.0
                }
            };
            if di.len() == 1 && sk.len() == 1 {
                let (i, k) = (di[0], sk[0]);
                if m2(i, k) <= gate {
                    out[i] = Some((k, m2(i, k)));
                }
                continue;
            }
            let pairs: Vec<(usize, usize)> = if di.len() <= sk.len() {
                let c: Vec<f64> = di
                    .iter()
                    .flat_map(|&i| sk.iter().map(move |&k| (i, k)))
                    .map(|(i, k)| cost(i, k))
                    .collect();
                let a = min_cost_assignment(&c, di.len(), sk.len());
                di.iter().zip(a).map(|(&i, j)| (i, sk[j])).collect()
            } else {
                let c: Vec<f64> = sk
                    .iter()
                    .flat_map(|&k| di.iter().map(move |&i| (i, k)))
                    .map(|(i, k)| cost(i, k))
                    .collect();
                let a = min_cost_assignment(&c, sk.len(), di.len());
                sk.iter().zip(a).map(|(&k, j)| (di[j], k)).collect()
            };
            for (i, k) in pairs {
                let x = m2(i, k);
                if x <= gate {
                    out[i] = Some((k, x));
                }
            }
        }
        out
    }
}
