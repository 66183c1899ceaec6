//! AIS NMEA 0183 with a receive-time prefix, decoded by `nmea-parser`.
//!
//! One sentence a line, preceded by its receive time in UTC seconds (Unix
//! time) and a comma: `1734390000.25,!AIVDM,1,1,,A,13u?etPv2;0n:dDPwUM1U1Cb069D,0*24`.
//! The decoding of payloads is `nmea-parser`'s; this module checks what that
//! crate accepts quietly (a missing checksum, a payload shorter than its
//! message type, which it pads with zero bits, characters outside the
//! six-bit alphabet) so that such lines are counted, not decoded to zeros,
//! and follows the multi-part messages so that a part whose partner never
//! comes is counted too.

use std::collections::HashMap;

use nmea_parser::{ParseError, ParsedMessage};

use crate::bad::BadKind;
use crate::track::{AisData, Dimensions, Report};

/// A report's time from its receive time `t_rx` (s) and the message's UTC
/// second `second` (0–59; else the receive time itself).
///
/// The report time is the instant t with t ≡ `second` (mod 60) closest to
/// `t_rx` within the window [t_rx − 50 s, t_rx + 10 s): the message is taken
/// to be received 0–50 s after it was stamped, or up to 10 s before by the
/// receiver's clock. Equation: δ = ((t_rx − second) mod 60) ∈ [0, 60);
/// δ ≥ 50 → δ − 60; t = t_rx − δ.
#[must_use]
pub fn report_time(t_rx: f64, second: u8) -> f64 {
    if second > 59 {
        return t_rx;
    }
    let mut delta = (t_rx - f64::from(second)).rem_euclid(60.0);
    if delta >= 50.0 {
        delta -= 60.0;
    }
    t_rx - delta
}

/// The six-bit value of one payload character, `None` outside the alphabet
/// (`0`–`W`, `` ` ``–`w`).
fn sixbit(c: u8) -> Option<u8> {
    match c {
        b'0'..=b'W' => Some(c - 48),
        b'`'..=b'w' => Some(c - 56),
        _ => None,
    }
}

/// The fewest payload bits a message of type `ty` (24: `part`, 0 = A, 1 = B)
/// is read from: types 1–3 and 18 are 168 bits, 5 is 424 (420 accepted: the
/// last four are the DTE flag and a spare), 24 A 160, 24 B 168; `None` for
/// other types (not used here).
fn min_bits(ty: u8, part: u8) -> Option<usize> {
    match (ty, part) {
        (1..=3 | 18, _) => Some(168),
        (5, _) => Some(420),
        (24, 0) => Some(160),
        (24, _) => Some(168),
        _ => None,
    }
}

/// The first part of a two-part message, waiting for its second.
struct Pending {
    line: usize,
    payload: String,
}

/// Reads an AIS NMEA log: position reports (types 1, 2, 3, 18) and
/// dimensions (types 5 and 24, the latest of each MMSI). Lines must come in
/// receive-time order; other lines are counted by kind in
/// [`AisData::bad`] and skipped. Empty lines are ignored.
#[must_use]
pub fn read_nmea(text: &str) -> AisData {
    let mut data = AisData::default();
    let mut parser = nmea_parser::NmeaParser::new();
    let mut pending: HashMap<(String, String), Pending> = HashMap::new();
    let mut last_t = f64::NEG_INFINITY;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim();
        if line.is_empty() {
            continue;
        }
        match read_line(line, line_no, &mut last_t, &mut pending, &mut parser) {
            Ok(Some(Decoded::Position(r))) => data.reports.push(r),
            Ok(Some(Decoded::Dims(mmsi, d))) => {
                data.dimensions.insert(mmsi, d);
            }
            Ok(Some(Decoded::NoPosition)) => data.bad.add(BadKind::NoPosition, line_no),
            Ok(Some(Decoded::Other)) => data.other_messages += 1,
            Ok(None) => {}
            Err(kind) => data.bad.add(kind, line_no),
        }
    }
    let mut orphans: Vec<usize> = pending.values().map(|p| p.line).collect();
    orphans.sort_unstable();
    for line in orphans {
        data.bad.add(BadKind::Truncated, line);
    }
    data
}

/// What one line gave.
enum Decoded {
    Position(Report),
    Dims(u32, Dimensions),
    NoPosition,
    Other,
}

/// Checks and decodes one non-empty line. `Ok(None)`: the first part of a
/// two-part message, or the first half of a type 24 (the decoder returns
/// the dimensions once it has both halves).
fn read_line(
    line: &str,
    line_no: usize,
    last_t: &mut f64,
    pending: &mut HashMap<(String, String), Pending>,
    parser: &mut nmea_parser::NmeaParser,
) -> Result<Option<Decoded>, BadKind> {
    let (time, sentence) = line.split_once(',').ok_or(BadKind::Malformed)?;
    let t_rx: f64 = time.trim().parse().map_err(|_| BadKind::Malformed)?;
    if !t_rx.is_finite() {
        return Err(BadKind::Malformed);
    }
    if !sentence.starts_with('!') || !sentence.bytes().all(|b| (0x20..0x7f).contains(&b)) {
        return Err(BadKind::Malformed);
    }
    // The checksum: XOR of the bytes between '!' and '*', two hex digits.
    let star = sentence.rfind('*').ok_or(BadKind::Truncated)?;
    let (body, tail) = sentence.split_at(star);
    let hex = tail.get(1..3).ok_or(BadKind::Truncated)?;
    let given = u8::from_str_radix(hex, 16).map_err(|_| BadKind::Malformed)?;
    let sum = body.bytes().skip(1).fold(0u8, |a, b| a ^ b);
    if sum != given {
        return Err(BadKind::BadChecksum);
    }
    let fields: Vec<&str> = body.split(',').collect();
    let [tag, count, number, seq, channel, payload, fill] = fields[..] else {
        return Err(if fields.len() < 7 {
            BadKind::Truncated
        } else {
            BadKind::Malformed
        });
    };
    if !(tag.len() == 6 && (tag.ends_with("VDM") || tag.ends_with("VDO"))) {
        return Err(BadKind::Malformed);
    }
    let count: u8 = count.parse().map_err(|_| BadKind::Malformed)?;
    let number: u8 = number.parse().map_err(|_| BadKind::Malformed)?;
    let fill: usize = fill.parse().map_err(|_| BadKind::Malformed)?;
    if count == 0 || number == 0 || number > count || fill > 5 || payload.is_empty() {
        return Err(BadKind::Malformed);
    }
    if payload.bytes().any(|b| sixbit(b).is_none()) {
        return Err(BadKind::Malformed);
    }
    if t_rx < *last_t {
        return Err(BadKind::OutOfOrder);
    }
    *last_t = t_rx;
    if count > 2 {
        return Err(BadKind::TooManyParts);
    }
    // The whole payload, for the length check; parts followed here as the
    // decoder joins them (same sequence id and channel).
    let full = if count == 2 {
        let key = (seq.to_string(), channel.to_string());
        if seq.parse::<u64>().is_err() {
            // The decoder joins parts by their sequence id.
            return Err(BadKind::Malformed);
        }
        if number == 1 {
            let replaced = pending.insert(
                key,
                Pending {
                    line: line_no,
                    payload: payload.to_string(),
                },
            );
            // Hand the first part to the decoder, which stores it (and drops
            // an earlier first part of the same id, as here).
            if let Err(e) = parser.parse_sentence(sentence) {
                return Err(kind_of(&e));
            }
            // An earlier first part whose second never came.
            return if replaced.is_some() {
                Err(BadKind::Truncated)
            } else {
                Ok(None)
            };
        }
        let first = pending.remove(&key).ok_or(BadKind::Truncated)?;
        first.payload + payload
    } else {
        payload.to_string()
    };
    let bytes = full.as_bytes();
    let ty = bytes.first().and_then(|b| sixbit(*b)).unwrap_or(0);
    // Type 24's part number: bits 38–39 (the 7th character's bits 2–3).
    let part = bytes
        .get(6)
        .and_then(|b| sixbit(*b))
        .map_or(0, |s| (s >> 2) & 3);
    let bits = (6 * bytes.len()).saturating_sub(fill);
    if let Some(min) = min_bits(ty, part) {
        if bits < min {
            return Err(BadKind::Truncated);
        }
    }
    let msg = parser.parse_sentence(sentence).map_err(|e| kind_of(&e))?;
    Ok(Some(match msg {
        ParsedMessage::VesselDynamicData(d) => match (d.latitude, d.longitude) {
            (Some(lat), Some(lon)) if lat.abs() <= 90.0 && lon.abs() <= 180.0 => {
                Decoded::Position(Report {
                    time_s: report_time(t_rx, d.timestamp_seconds),
                    mmsi: d.mmsi,
                    lat_deg: lat,
                    lon_deg: lon,
                    sog_kn: d.sog_knots,
                    cog_deg: d.cog,
                    heading_deg: d.heading_true,
                })
            }
            _ => Decoded::NoPosition,
        },
        ParsedMessage::VesselStaticData(s) => {
            match (
                s.dimension_to_bow,
                s.dimension_to_stern,
                s.dimension_to_port,
                s.dimension_to_starboard,
            ) {
                (Some(a), Some(b), Some(c), Some(d)) => Decoded::Dims(
                    s.mmsi,
                    Dimensions {
                        a_m: f64::from(a),
                        b_m: f64::from(b),
                        c_m: f64::from(c),
                        d_m: f64::from(d),
                    },
                ),
                _ => Decoded::Other,
            }
        }
        ParsedMessage::Incomplete => return Ok(None),
        _ => Decoded::Other,
    }))
}

/// The kind of a decoder error (the checksum was checked before).
fn kind_of(e: &ParseError) -> BadKind {
    match e {
        ParseError::UnsupportedSentenceType(_) => BadKind::UnknownType,
        ParseError::CorruptedSentence(_) | ParseError::InvalidSentence(_) => BadKind::Malformed,
    }
}
