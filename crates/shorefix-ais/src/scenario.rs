//! Seeded synthetic traffic: ships, their AIS transmissions and the
//! camera's detections, with the truth, for tests and benchmarks.
//!
//! ## What is simulated
//!
//! - Ships in the camera's view: each starts at a random water pixel of
//!   the image's lower part (located with [`Camera::locate`]), steams at a
//!   constant 2–15 kn, half of them on a straight course and half turning at
//!   ±0.1–0.5°/s; a ship that leaves the middle of the image's lower part
//!   turns back toward the middle of the water seen at 1°/s. Hulls 20–200 m long with an antenna somewhere on them
//!   (AIS dimensions A/B/C/D).
//! - AIS: class A ships report every 10 s below 14 kn and every 6 s above
//!   (every 3.3 s while turning), class B every 30 s, each with a random
//!   phase. A report carries the antenna position of the GNSS fix taken at
//!   a whole second (the message's UTC second), with white GNSS noise of a
//!   per-ship σ of 3–10 m (each axis), and is received 0.2–2 s later.
//!   SOG to 0.1 kn, COG to 0.1°, heading to 1° (class B: none, 511).
//!   A few ships carry no AIS at all.
//! - Detections at a fixed frame rate: the true waterline point below each
//!   hull's centre projected by the camera, plus pixel noise of a per-ship σ
//!   of 1–3 px; each missed with a per-ship probability of 5–20 %; clutter
//!   detections at random water pixels.
//!
//! Everything comes from one seed through a SplitMix64 generator (Steele,
//! Lea & Flood 2014) and Box–Muller normals: the same seed gives the same
//! scenario on every machine.

use shorefix_core::{Camera, Geodetic};

use crate::csv::Detection;
use crate::track::{move_en, Dimensions, Report, KNOT_M_S};

/// SplitMix64: a small, fast, seedable generator.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from `seed`.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The scenario's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioConfig {
    /// The seed.
    pub seed: u64,
    /// Start, UTC seconds (Unix time).
    pub start_s: f64,
    /// Length of the detections, seconds (AIS starts 60 s before).
    pub duration_s: f64,
    /// Ships with AIS.
    pub ships: usize,
    /// Ships without AIS (seen, never reported).
    pub ships_without_ais: usize,
    /// Fraction of the AIS ships that are class B.
    pub class_b_fraction: f64,
    /// Frames per second.
    pub frame_rate_hz: f64,
    /// Clutter detections per frame (on average).
    pub clutter_per_frame: f64,
}

impl Default for ScenarioConfig {
    /// The standard scenario: 20 AIS ships (a third class B), 3 without,
    /// 10 minutes at 2 frames per second, 0.5 clutter detections a frame.
    fn default() -> Self {
        Self {
            seed: 1,
            start_s: 1_734_390_000.0,
            duration_s: 600.0,
            ships: 20,
            ships_without_ais: 3,
            class_b_fraction: 1.0 / 3.0,
            frame_rate_hz: 2.0,
            clutter_per_frame: 0.5,
        }
    }
}

/// One AIS transmission.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transmission {
    /// Receive time, UTC seconds.
    pub receive_s: f64,
    /// The message's UTC second (0–59).
    pub utc_second: u8,
    /// Class B (type 18) rather than class A (type 1).
    pub class_b: bool,
    /// The report as sent; `time_s` is the true fix time.
    pub report: Report,
}

/// A ship's static data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShipInfo {
    /// MMSI.
    pub mmsi: u32,
    /// Class B.
    pub class_b: bool,
    /// Whether it sends AIS.
    pub has_ais: bool,
    /// Dimensions A/B/C/D, metres.
    pub dimensions: Dimensions,
}

/// A generated scenario.
#[derive(Clone, Debug, Default)]
pub struct Scenario {
    /// The ships.
    pub ships: Vec<ShipInfo>,
    /// AIS transmissions in receive-time order.
    pub transmissions: Vec<Transmission>,
    /// Detections in time order.
    pub detections: Vec<Detection>,
    /// For each detection, the MMSI of the ship it shows; `None` for
    /// clutter and ships without AIS.
    pub truth: Vec<Option<u32>>,
}

/// One simulated ship's state in the camera's ENU frame.
struct Sim {
    info: ShipInfo,
    east: f64,
    north: f64,
    course_deg: f64,
    speed: f64,
    turn_deg_s: f64,
    gnss_sigma: f64,
    px_sigma: f64,
    miss: f64,
    interval: f64,
    next_tx: f64,
}

/// The seen region in the camera's frame (east, north) and a water-pixel
/// sampler.
struct View {
    lo: (f64, f64),
    hi: (f64, f64),
}

/// A random pixel of the image's lower part that sees water, located.
fn water_point(camera: &Camera, rng: &mut Rng) -> Option<(f64, f64, f64, f64)> {
    let l = camera.lens();
    let (w, h) = (f64::from(l.width), f64::from(l.height));
    for _ in 0..100 {
        let u = rng.range(0.1 * w, 0.9 * w);
        let v = rng.range(0.55 * h, 0.95 * h);
        if let Ok(f) = camera.locate(u, v) {
            return Some((u, v, f.east_m, f.north_m));
        }
    }
    None
}

/// Generates the scenario `cfg` for `camera`.
#[must_use]
pub fn generate(camera: &Camera, cfg: &ScenarioConfig) -> Scenario {
    let mut rng = Rng::new(cfg.seed);
    let mut view = View {
        lo: (f64::INFINITY, f64::INFINITY),
        hi: (f64::NEG_INFINITY, f64::NEG_INFINITY),
    };
    for _ in 0..200 {
        if let Some((_, _, e, n)) = water_point(camera, &mut rng) {
            view.lo = (view.lo.0.min(e), view.lo.1.min(n));
            view.hi = (view.hi.0.max(e), view.hi.1.max(n));
        }
    }
    let t0 = cfg.start_s - 60.0;
    let total = cfg.ships + cfg.ships_without_ais;
    let mut sims: Vec<Sim> = Vec::with_capacity(total);
    for k in 0..total {
        let Some((_, _, east, north)) = water_point(camera, &mut rng) else {
            break;
        };
        let has_ais = k < cfg.ships;
        let class_b = has_ais && rng.uniform() < cfg.class_b_fraction;
        let len = rng.range(20.0, 200.0);
        let beam = (len / 6.0).max(5.0);
        let a = (rng.range(0.1, 0.9) * len).round();
        let c = (rng.range(0.2, 0.8) * beam).round();
        let speed = rng.range(2.0, 15.0) * KNOT_M_S;
        let turning = rng.uniform() < 0.5;
        let interval = if class_b {
            30.0
        } else if turning {
            10.0 / 3.0
        } else if speed > 14.0 * KNOT_M_S {
            6.0
        } else {
            10.0
        };
        sims.push(Sim {
            info: ShipInfo {
                mmsi: 211_000_000 + k as u32 * 7 + 1,
                class_b,
                has_ais,
                dimensions: Dimensions {
                    a_m: a,
                    b_m: (len - a).round(),
                    c_m: c,
                    d_m: (beam - c).round(),
                },
            },
            east,
            north,
            course_deg: rng.range(0.0, 360.0),
            speed,
            turn_deg_s: if turning {
                rng.range(0.1, 0.5) * if rng.uniform() < 0.5 { -1.0 } else { 1.0 }
            } else {
                0.0
            },
            gnss_sigma: rng.range(3.0, 10.0),
            px_sigma: rng.range(1.0, 3.0),
            miss: rng.range(0.05, 0.20),
            interval,
            next_tx: t0 + rng.range(0.0, interval),
        });
    }
    let mut out = Scenario {
        ships: sims.iter().map(|s| s.info).collect(),
        ..Scenario::default()
    };
    // Advance in steps of 0.1 s; fixes on whole seconds, frames at the rate.
    let dt = 0.1;
    let steps = ((cfg.duration_s + 60.0) / dt).round() as usize;
    let frame_every = (1.0 / (cfg.frame_rate_hz * dt)).round().max(1.0) as usize;
    let frame_phase = (60.0 / dt).round() as usize;
    let mut last_fix: Vec<Option<(f64, Geodetic, f64, f64)>> = vec![None; sims.len()];
    let mut pending: Vec<Transmission> = Vec::new();
    for step in 0..=steps {
        let t = t0 + step as f64 * dt;
        let whole = step % 10 == 0;
        for (k, s) in sims.iter_mut().enumerate() {
            if whole {
                last_fix[k] = Some((t, antenna(camera, s), s.course_deg, s.speed));
            }
            if s.info.has_ais && t >= s.next_tx {
                s.next_tx += s.interval;
                if let Some((tf, g, course, speed)) = last_fix[k] {
                    let (ne, nn) = (rng.normal() * s.gnss_sigma, rng.normal() * s.gnss_sigma);
                    let p = move_en(camera.ellipsoid(), g.lat_deg, g.lon_deg, ne, nn);
                    let q = |x: f64, r: f64| (x / r).round() * r;
                    let utc = (tf.round() as i64).rem_euclid(60) as u8;
                    pending.push(Transmission {
                        receive_s: t + rng.range(0.2, 2.0),
                        utc_second: utc,
                        class_b: s.info.class_b,
                        report: Report {
                            time_s: tf,
                            mmsi: s.info.mmsi,
                            lat_deg: p.lat_deg,
                            lon_deg: p.lon_deg,
                            sog_kn: Some(q(speed / KNOT_M_S, 0.1)),
                            cog_deg: Some(q(course, 0.1).rem_euclid(360.0)),
                            heading_deg: (!s.info.class_b)
                                .then(|| q(course, 1.0).rem_euclid(360.0)),
                        },
                    });
                }
            }
        }
        if step >= frame_phase && (step - frame_phase) % frame_every == 0 {
            frame(camera, cfg, &mut rng, &sims, t, &mut out);
        }
        for s in &mut sims {
            advance(camera, s, &view, dt);
        }
    }
    pending.sort_by(|a, b| a.receive_s.total_cmp(&b.receive_s));
    out.transmissions = pending;
    out
}

/// One frame's detections at time `t`.
fn frame(
    camera: &Camera,
    cfg: &ScenarioConfig,
    rng: &mut Rng,
    sims: &[Sim],
    t: f64,
    out: &mut Scenario,
) {
    let l = camera.lens();
    let h = camera.surface_height();
    for s in sims {
        if rng.uniform() < s.miss {
            continue;
        }
        let Some(g) = camera.surface_point(s.east, s.north) else {
            continue;
        };
        let Ok(p) = camera.project(g.lat_deg, g.lon_deg, h) else {
            continue;
        };
        let (u, v) = (
            p.u + rng.normal() * s.px_sigma,
            p.v + rng.normal() * s.px_sigma,
        );
        if l.contains(u, v) {
            out.detections.push(Detection { time_s: t, u, v });
            out.truth.push(s.info.has_ais.then_some(s.info.mmsi));
        }
    }
    // Clutter: a Bernoulli count with the mean clutter_per_frame (whole
    // part always, the fraction with its probability).
    let mut n = cfg.clutter_per_frame.floor() as usize;
    if rng.uniform() < cfg.clutter_per_frame.fract() {
        n += 1;
    }
    for _ in 0..n {
        if let Some((u, v, _, _)) = water_point(camera, rng) {
            out.detections.push(Detection { time_s: t, u, v });
            out.truth.push(None);
        }
    }
}

/// The antenna's geodetic position: the hull centre moved back by the
/// dimensions' offset.
fn antenna(camera: &Camera, s: &Sim) -> Geodetic {
    let centre = camera
        .surface_point(s.east, s.north)
        .unwrap_or(camera.frame_origin());
    let (fwd, stbd) = s.info.dimensions.centre_offset().unwrap_or((0.0, 0.0));
    let (sn, cs) = s.course_deg.to_radians().sin_cos();
    let (e, n) = (fwd * sn + stbd * cs, fwd * cs - stbd * sn);
    move_en(camera.ellipsoid(), centre.lat_deg, centre.lon_deg, -e, -n)
}

/// Whether the ship's point is in the middle of the image's lower part (v
/// below 55 % of the height, u within 15 % to 85 % of the width): a ship
/// turns back from there, still in the image while it turns.
fn in_view(camera: &Camera, s: &Sim) -> bool {
    let l = camera.lens();
    camera
        .surface_point(s.east, s.north)
        .and_then(|g| camera.project(g.lat_deg, g.lon_deg, g.h_m).ok())
        .is_some_and(|p| {
            p.v > 0.45 * f64::from(l.height)
                && p.u > 0.05 * f64::from(l.width)
                && p.u < 0.95 * f64::from(l.width)
        })
}

/// Moves a ship by `dt` seconds (headings in the camera's frame): its own
/// turn rate while in view, else toward the view's middle at 1°/s.
fn advance(camera: &Camera, s: &mut Sim, view: &View, dt: f64) {
    let turn = if in_view(camera, s) {
        s.turn_deg_s
    } else {
        let (me, mn) = (0.5 * (view.lo.0 + view.hi.0), 0.5 * (view.lo.1 + view.hi.1));
        let want = (me - s.east).atan2(mn - s.north).to_degrees();
        let diff = (want - s.course_deg + 540.0).rem_euclid(360.0) - 180.0;
        if diff.abs() < dt {
            diff / dt
        } else {
            diff.signum()
        }
    };
    s.course_deg = (s.course_deg + turn * dt).rem_euclid(360.0);
    let (sn, cs) = s.course_deg.to_radians().sin_cos();
    s.east += s.speed * dt * sn;
    s.north += s.speed * dt * cs;
}
