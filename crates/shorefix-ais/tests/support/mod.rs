//! Test support: the cameras and a small AIS encoder (bit fields, six-bit
//! armouring, NMEA sentences with checksums), following ITU-R M.1371-5
//! (message layouts) and IEC 61162-1 (sentences). The decoding under test is
//! `nmea-parser`'s, an independent implementation.
#![allow(dead_code)]

use shorefix_ais::scenario::{Scenario, Transmission};
use shorefix_ais::{Dimensions, Report};
use shorefix_core::{
    Attitude, Camera, CameraConfig, Distortion, Ellipsoid, Geodetic, Lens, Pose, SurfaceConfig,
};

/// The Gdynia-like camera of examples/cameras/gdynia.toml (no distortion
/// here: the lens is not what is tested).
pub fn gdynia() -> Camera {
    Camera::new(&CameraConfig {
        ellipsoid: Ellipsoid::WGS84,
        lens: Lens {
            width: 1920,
            height: 1080,
            fx: 2200.0,
            fy: 2200.0,
            cx: 959.5,
            cy: 539.5,
            skew: 0.0,
            distortion: Distortion::NONE,
        },
        pose: Pose {
            camera: Geodetic::new(54.5330, 18.5630, 73.0),
            attitude: Attitude::TwoPoint {
                target: Geodetic::new(54.5420, 18.5900, 31.4),
                roll_deg: 0.0,
            },
        },
        surface: SurfaceConfig {
            refraction: 0.13,
            ..SurfaceConfig::default()
        },
    })
    .unwrap()
}

/// A bit string, most significant bit first.
#[derive(Default)]
pub struct Bits(pub Vec<bool>);

impl Bits {
    pub fn u(&mut self, value: u64, n: usize) -> &mut Self {
        for i in (0..n).rev() {
            self.0.push((value >> i) & 1 == 1);
        }
        self
    }
    pub fn zeros(&mut self, n: usize) -> &mut Self {
        self.0.resize(self.0.len() + n, false);
        self
    }
    pub fn i(&mut self, value: i64, n: usize) -> &mut Self {
        self.u((value as u64) & ((1u64 << n) - 1), n)
    }
    /// Six-bit ASCII text, padded with '@'.
    pub fn text(&mut self, s: &str, chars: usize) -> &mut Self {
        let b = s.as_bytes();
        for k in 0..chars {
            let c = b.get(k).copied().unwrap_or(b'@');
            let v = if c >= 64 { c - 64 } else { c };
            self.u(u64::from(v & 63), 6);
        }
        self
    }
    /// Armoured payload and fill bits.
    pub fn armour(&self) -> (String, usize) {
        let fill = (6 - self.0.len() % 6) % 6;
        let mut bits = self.0.clone();
        bits.resize(bits.len() + fill, false);
        let s = bits
            .chunks(6)
            .map(|c| {
                let v = c.iter().fold(0u8, |a, &b| (a << 1) | u8::from(b));
                char::from(if v < 40 { v + 48 } else { v + 56 })
            })
            .collect();
        (s, fill)
    }
}

fn lon_lat(b: &mut Bits, r: &Report) {
    b.i((r.lon_deg * 600_000.0).round() as i64, 28);
    b.i((r.lat_deg * 600_000.0).round() as i64, 27);
}

/// A type 1 position report.
pub fn type1(r: &Report, second: u8) -> Bits {
    let mut b = Bits::default();
    b.u(1, 6)
        .u(0, 2)
        .u(u64::from(r.mmsi), 30)
        .u(0, 4)
        .i(-128, 8);
    b.u(r.sog_kn.map_or(1023, |s| (s * 10.0).round() as u64), 10)
        .u(1, 1);
    lon_lat(&mut b, r);
    b.u(r.cog_deg.map_or(3600, |c| (c * 10.0).round() as u64), 12);
    b.u(r.heading_deg.map_or(511, |h| h.round() as u64), 9);
    b.u(u64::from(second), 6).u(0, 2).u(0, 3).u(0, 1).u(0, 19);
    assert_eq!(b.0.len(), 168);
    b
}

/// A type 18 class B position report.
pub fn type18(r: &Report, second: u8) -> Bits {
    let mut b = Bits::default();
    b.u(18, 6).u(0, 2).u(u64::from(r.mmsi), 30).u(0, 8);
    b.u(r.sog_kn.map_or(1023, |s| (s * 10.0).round() as u64), 10)
        .u(1, 1);
    lon_lat(&mut b, r);
    b.u(r.cog_deg.map_or(3600, |c| (c * 10.0).round() as u64), 12);
    b.u(r.heading_deg.map_or(511, |h| h.round() as u64), 9);
    b.u(u64::from(second), 6)
        .u(0, 2)
        .u(1, 1)
        .u(0, 1)
        .u(1, 1)
        .u(1, 1)
        .u(1, 1)
        .u(0, 1)
        .u(0, 1)
        .u(0, 20);
    assert_eq!(b.0.len(), 168);
    b
}

/// A type 5 static and voyage report.
pub fn type5(mmsi: u32, d: &Dimensions) -> Bits {
    let mut b = Bits::default();
    b.u(5, 6)
        .u(0, 2)
        .u(u64::from(mmsi), 30)
        .u(0, 2)
        .u(9_000_001, 30);
    b.text("SFTEST", 7).text("SHOREFIX TEST", 20).u(70, 8);
    b.u(d.a_m as u64, 9)
        .u(d.b_m as u64, 9)
        .u(d.c_m as u64, 6)
        .u(d.d_m as u64, 6);
    b.u(1, 4)
        .u(12, 4)
        .u(24, 5)
        .u(12, 5)
        .u(0, 6)
        .u(55, 8)
        .text("GDYNIA", 20)
        .u(0, 1)
        .u(0, 1);
    assert_eq!(b.0.len(), 424);
    b
}

/// A type 24 part A (name).
pub fn type24a(mmsi: u32) -> Bits {
    let mut b = Bits::default();
    b.u(24, 6)
        .u(0, 2)
        .u(u64::from(mmsi), 30)
        .u(0, 2)
        .text("SHOREFIX B", 20);
    b
}

/// A type 24 part B (dimensions).
pub fn type24b(mmsi: u32, d: &Dimensions) -> Bits {
    let mut b = Bits::default();
    b.u(24, 6)
        .u(0, 2)
        .u(u64::from(mmsi), 30)
        .u(1, 2)
        .u(37, 8)
        .text("SFX", 3)
        .u(0, 4)
        .u(0, 20);
    b.text("SFB", 7);
    b.u(d.a_m as u64, 9)
        .u(d.b_m as u64, 9)
        .u(d.c_m as u64, 6)
        .u(d.d_m as u64, 6)
        .u(0, 6);
    assert_eq!(b.0.len(), 168);
    b
}

/// `body` with its `*hh` checksum.
pub fn with_checksum(body: &str) -> String {
    let sum = body.bytes().skip(1).fold(0u8, |a, b| a ^ b);
    format!("{body}*{sum:02X}")
}

/// The sentences of a message: one part up to 60 characters, else two
/// (sequence id `seq`).
pub fn sentences(bits: &Bits, seq: u8) -> Vec<String> {
    let (payload, fill) = bits.armour();
    if payload.len() <= 60 {
        return vec![with_checksum(&format!("!AIVDM,1,1,,A,{payload},{fill}"))];
    }
    let (a, b) = payload.split_at(60);
    vec![
        with_checksum(&format!("!AIVDM,2,1,{seq},A,{a},0")),
        with_checksum(&format!("!AIVDM,2,2,{seq},A,{b},{fill}")),
    ]
}

/// A transmission's lines, receive time first.
pub fn lines_of(t: &Transmission) -> Vec<String> {
    let bits = if t.class_b {
        type18(&t.report, t.utc_second)
    } else {
        type1(&t.report, t.utc_second)
    };
    sentences(&bits, 0)
        .into_iter()
        .map(|s| format!("{:.2},{s}", t.receive_s))
        .collect()
}

/// The scenario's AIS as an NMEA log: the static messages (type 5 for
/// class A, 24 A and B for class B) first, then every transmission.
pub fn nmea_log(s: &Scenario) -> String {
    let mut out = String::new();
    let t0 = s.transmissions.first().map_or(0.0, |t| t.receive_s - 1.0);
    for (k, ship) in s.ships.iter().filter(|x| x.has_ais).enumerate() {
        let msgs = if ship.class_b {
            vec![type24a(ship.mmsi), type24b(ship.mmsi, &ship.dimensions)]
        } else {
            vec![type5(ship.mmsi, &ship.dimensions)]
        };
        for m in msgs {
            for line in sentences(&m, (k % 10) as u8) {
                out.push_str(&format!("{t0:.2},{line}\n"));
            }
        }
    }
    for t in &s.transmissions {
        for l in lines_of(t) {
            out.push_str(&l);
            out.push('\n');
        }
    }
    out
}
