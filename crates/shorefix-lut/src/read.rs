//! The map reader: every declaration checked before anything is allocated
//! for it ([`crate::limits`]), the blocks decoded into the part's planes one
//! part at a time, the pixel checksum and the sparse check of
//! [`crate::integrity`] verified.

use std::fs::File;
use std::io::{BufReader, Cursor, Read, Seek};
use std::path::Path;

use exr::block::chunk::TileCoordinates;
use exr::block::reader::ChunksReader;
use exr::block::{BlockIndex, UncompressedBlock};
use exr::meta::attribute::{AttributeValue, ChannelDescription, SampleType, Text};
use exr::meta::{BlockDescription, MetaData};
use shorefix_core::Geodetic;

use crate::exr_io::{camera_at_height, exr_message, ORIGIN_TOL_DEG, ORIGIN_TOL_M, V3D};
use crate::integrity::{parse_checksum, sparse_check, Combined, ATTR_CHECKSUM};
use crate::limits::{check_declared, PartShape};
use crate::{
    Channel, Channels, LutError, MapCompression, MapHeader, MapLayer, MapLevel, ResolvedCamera,
    SigmaChannel, ATTR_CAMERA, ATTR_FORMAT, ATTR_LEVEL, ATTR_LEVEL_H, ATTR_ORIGIN, ATTR_RESOLVED,
    ATTR_VERSION, MAP_FORMAT, MAX_RESOLVED_BYTES,
};

/// A seekable byte source.
trait Source: Read + Seek {}
impl<T: Read + Seek> Source for T {}

/// Where a map's bytes come from: a file, or bytes in memory.
#[derive(Clone, Copy)]
pub(crate) enum MapBytes<'a> {
    /// A file path.
    Path(&'a Path),
    /// The whole file in memory.
    Bytes(&'a [u8]),
}

impl MapBytes<'_> {
    /// The name messages start with.
    fn name(&self) -> String {
        match self {
            MapBytes::Path(p) => p.display().to_string(),
            MapBytes::Bytes(_) => "map in memory".into(),
        }
    }

    /// A fresh reader at the start, and the length in bytes.
    fn open(&self) -> Result<(Box<dyn Source + '_>, u64), LutError> {
        match self {
            MapBytes::Path(p) => {
                let io = |e: std::io::Error| LutError::Io(format!("{}: {e}", p.display()));
                let f = File::open(p).map_err(io)?;
                let len = f.metadata().map_err(io)?.len();
                Ok((Box::new(BufReader::new(f)), len))
            }
            MapBytes::Bytes(b) => Ok((Box::new(Cursor::new(*b)), b.len() as u64)),
        }
    }
}

/// Reads and validates the single-part map at `path`: all seven channels,
/// the two uncertainty channels into [`Channels::sigma`] when the map has
/// them, and the header. A layered map (several parts,
/// [`crate::write_exr_levels`]) is refused here with a message pointing to
/// [`read_exr_layers`] / [`crate::Lut::open`], which read both.
///
/// Errors, each naming what is wrong: not an OpenEXR file, corrupt or
/// truncated pixel data, a pixel checksum (`shorefix.checksum`) that does
/// not match, or pixels that disagree with the embedded camera
/// ([`LutError::Format`]); more than one part, deep or tiled; a missing,
/// repeated, unexpected, non-FLOAT or subsampled channel
/// ([`LutError::Channels`]); a lossy compression ([`LutError::Compression`]);
/// a data window not starting at (0, 0), not the embedded camera's image
/// size, larger than [`crate::MAX_MAP_SIDE`] either way, more samples than
/// [`crate::MAX_MAP_DECODED_BYTES`], or a file too short for what its header
/// declares ([`LutError::Size`], before anything is allocated for the
/// pixels); a missing or mistyped `shorefix.*` attribute, or an origin that
/// is not the camera's frame origin ([`LutError::Attribute`]); an embedded
/// camera that does not load ([`LutError::Camera`]).
pub fn read_exr(path: &Path) -> Result<(Channels, MapHeader), LutError> {
    let mut layers = read_exr_layers(path)?;
    match layers.len() {
        1 => {
            let MapLayer {
                channels, header, ..
            } = layers.remove(0);
            Ok((channels, header))
        }
        n => Err(LutError::Format(format!(
            "{}: has {n} parts (a layered map, one part per water level): read it with read_exr_layers or Lut::open",
            path.display()
        ))),
    }
}

/// Reads and validates every part of the map at `path`: one for a map of
/// one surface height, one per water level for a layered map
/// ([`crate::write_exr_levels`], at most [`crate::MAX_MAP_LEVELS`]). Each
/// part passes every check of [`read_exr`]; in a layered map each part also
/// carries `shorefix.level` and `shorefix.level_h` (doubles), its
/// `shorefix.camera` is the same text in every part, its camera is that
/// text's camera with the surface at `shorefix.level_h`
/// ([`camera_at_height`]) and its origin that camera's frame origin, and the
/// levels increase strictly from part to part.
///
/// Memory: every part's planes, 28 bytes per pixel per part (36 with the
/// uncertainty channels). [`crate::Lut::open`] reads one part at a time and
/// keeps 20 bytes per pixel per part.
pub fn read_exr_layers(path: &Path) -> Result<Vec<MapLayer>, LutError> {
    let mut layers = Vec::new();
    for_each_layer(MapBytes::Path(path), &mut |l| {
        layers.push(l);
        Ok(())
    })?;
    Ok(layers)
}

/// [`read_exr_layers`] of a whole map file held in memory (every check the
/// same; messages name "map in memory").
pub fn read_exr_layers_from_bytes(bytes: &[u8]) -> Result<Vec<MapLayer>, LutError> {
    let mut layers = Vec::new();
    for_each_layer(MapBytes::Bytes(bytes), &mut |l| {
        layers.push(l);
        Ok(())
    })?;
    Ok(layers)
}

/// Reads the header of `src`, checks every part and the limits, then reads
/// the parts one at a time, each verified, and hands each to `each` before
/// the next is decoded.
pub(crate) fn for_each_layer(
    src: MapBytes<'_>,
    each: &mut dyn FnMut(MapLayer) -> Result<(), LutError>,
) -> Result<(), LutError> {
    let p = src.name();
    let (reader, file_len) = src.open()?;
    let reader = exr::block::read(reader, true).map_err(|e| not_exr(&p, e))?;
    let meta = reader.meta_data().clone();
    let parts = meta.headers.len();
    if parts > crate::MAX_MAP_LEVELS {
        return Err(LutError::Size(format!(
            "{p}: {parts} parts, a map has at most {} (one per water level)",
            crate::MAX_MAP_LEVELS
        )));
    }
    let mut checked: Vec<(MapHeader, Option<MapLevel>, Option<u32>)> = Vec::with_capacity(parts);
    let mut shapes = Vec::with_capacity(parts);
    for (k, header) in meta.headers.iter().enumerate() {
        let part = if parts > 1 {
            format!("{p}: part {k}")
        } else {
            p.clone()
        };
        let (h, level, crc) = check_header(&part, header, parts > 1)?;
        if let Some((first, _, _)) = checked.first() {
            if h.camera_toml != first.camera_toml {
                return Err(LutError::Attribute(format!(
                    "{part}: attribute {ATTR_CAMERA} differs from part 0's: the parts of a layered map share one camera file"
                )));
            }
            if (h.format, &h.resolved) != (first.format, &first.resolved) {
                return Err(LutError::Attribute(format!(
                    "{part}: attribute {ATTR_RESOLVED} or {ATTR_FORMAT} differs from part 0's: the parts of a layered map share one camera"
                )));
            }
        }
        if let (Some(Some(prev)), Some(this)) = (checked.last().map(|(_, l, _)| *l), level) {
            if !(this.level > prev.level && this.level_h > prev.level_h) {
                return Err(LutError::Attribute(format!(
                    "{part}: {ATTR_LEVEL} {} does not increase from the previous part's {}",
                    this.level, prev.level
                )));
            }
        }
        shapes.push(PartShape {
            width: header.layer_size.width() as u64,
            height: header.layer_size.height() as u64,
            channels: header.channels.list.len() as u64,
            lines: header.compression.scan_lines_per_block() as u64,
            compression: h.compression,
        });
        checked.push((h, level, crc));
    }
    check_declared(&p, &shapes, file_len)?;

    let mut reader = Some(reader);
    for (k, (header, level, crc)) in checked.into_iter().enumerate() {
        let part = if parts > 1 {
            format!("{p}: part {k}")
        } else {
            p.clone()
        };
        // The first part reads on from the header already read; each later
        // one from a fresh reader (its blocks found through the offset
        // tables, so only one part's planes are held at a time).
        let r = match reader.take() {
            Some(r) => r,
            None => {
                let (fresh, _) = src.open()?;
                exr::block::read(fresh, true).map_err(|e| not_exr(&p, e))?
            }
        };
        let channels = decode_part(&part, r, k, &meta, crc)?;
        sparse_check(&channels, &header.camera)
            .map_err(|m| LutError::Format(format!("{part}: {m}")))?;
        each(MapLayer {
            channels,
            header,
            level,
        })?;
    }
    Ok(())
}

fn not_exr(p: &str, e: exr::error::Error) -> LutError {
    match e {
        exr::error::Error::Io(e) if e.kind() != std::io::ErrorKind::UnexpectedEof => {
            LutError::Io(format!("{p}: {e}"))
        }
        e => LutError::Format(format!(
            "{p}: not a readable OpenEXR file ({})",
            exr_message(&e)
        )),
    }
}

/// Decodes part `k` of the file behind `reader` (whose header `meta` has
/// passed [`check_header`] and the limits) into its planes, checking that
/// every block is there once, of the declared size, and — when the part
/// carries one — the pixel checksum.
fn decode_part(
    p: &str,
    reader: exr::block::reader::Reader<Box<dyn Source + '_>>,
    k: usize,
    meta: &MetaData,
    crc: Option<u32>,
) -> Result<Channels, LutError> {
    let corrupt = |m: String| {
        LutError::Format(format!(
            "{p}: pixel data unreadable, the file is corrupt or truncated ({m})"
        ))
    };
    let header = meta
        .headers
        .get(k)
        .ok_or_else(|| corrupt(format!("no part {k}")))?;
    // A part after the first is read through a second open: what the
    // planes are sized by must be what was checked.
    let same = reader.meta_data().headers.get(k).is_some_and(|again| {
        again.layer_size == header.layer_size
            && again.channels.list == header.channels.list
            && again.compression == header.compression
            && again.own_attributes.layer_position == header.own_attributes.layer_position
            && again.blocks == header.blocks
    });
    if !same {
        return Err(corrupt("the header changed while the map was read".into()));
    }
    let (w, h) = (header.layer_size.width(), header.layer_size.height());
    let lines = header.compression.scan_lines_per_block().max(1);
    let blocks = h.div_ceil(lines);
    // The file's channel order → our planes (names checked by check_header).
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| String::from_utf8_lossy(c.name.as_slice()).into_owned())
        .collect();
    let c = names.len();
    let row_bytes = w * c * 4;
    // Sizes are within the limits: allocated only now.
    let mut planes: Vec<Vec<f32>> = (0..c).map(|_| vec![0.0f32; w * h]).collect();
    let mut crcs: Vec<Option<(u32, usize)>> = vec![None; blocks];
    let chunks = if meta.headers.len() > 1 {
        reader.filter_chunks(true, |_: &MetaData, _: TileCoordinates, b: BlockIndex| {
            b.layer == k
        })
    } else {
        // A single part: every chunk is its.
        reader.filter_chunks(true, |_: &MetaData, _: TileCoordinates, _: BlockIndex| true)
    }
    .map_err(|e| corrupt(exr_message(&e)))?;
    let mut insert = |_: &MetaData, block: UncompressedBlock| -> exr::error::UnitResult {
        let bad = |m: String| exr::error::Error::Invalid(m.into());
        let (x0, y0) = (
            block.index.pixel_position.x(),
            block.index.pixel_position.y(),
        );
        let (bw, n) = (block.index.pixel_size.x(), block.index.pixel_size.y());
        let b = y0 / lines;
        if block.index.layer != k
            || x0 != 0
            || bw != w
            || y0 % lines != 0
            || b >= blocks
            || n != lines.min(h - y0)
            || block.data.len() != n * row_bytes
        {
            return Err(bad(format!(
                "block at row {y0} is {bw}x{n} pixels, {} bytes",
                block.data.len()
            )));
        }
        if crcs[b].is_some() {
            return Err(bad(format!("block at row {y0} is stored twice")));
        }
        // The checksum's bytes are the little-endian samples; exr hands
        // them over in native order.
        let sum = if cfg!(target_endian = "little") {
            crc32c::crc32c(&block.data)
        } else {
            let le: Vec<u8> = block
                .data
                .chunks_exact(4)
                .flat_map(|s| {
                    let mut a = [0u8; 4];
                    a.copy_from_slice(s);
                    f32::from_ne_bytes(a).to_le_bytes()
                })
                .collect();
            crc32c::crc32c(&le)
        };
        crcs[b] = Some((sum, block.data.len()));
        for (r, row) in block.data.chunks_exact(row_bytes).enumerate() {
            let y = y0 + r;
            for (plane, samples) in planes.iter_mut().zip(row.chunks_exact(w * 4)) {
                let out = plane
                    .get_mut(y * w..(y + 1) * w)
                    .ok_or_else(|| bad("row outside the map".into()))?;
                for (o, s) in out.iter_mut().zip(samples.chunks_exact(4)) {
                    let mut a = [0u8; 4];
                    a.copy_from_slice(s);
                    *o = f32::from_ne_bytes(a);
                }
            }
        }
        Ok(())
    };
    chunks
        .decompress_parallel(true, &mut insert)
        .map_err(|e| corrupt(exr_message(&e)))?;
    let mut total = Combined::default();
    for (b, s) in crcs.iter().enumerate() {
        let Some((sum, len)) = *s else {
            return Err(corrupt(format!("block at row {} is missing", b * lines)));
        };
        total.push(sum, len);
    }
    if let Some(expected) = crc {
        if total.value() != expected {
            return Err(LutError::Format(format!(
                "{p}: map checksum mismatch: the pixel data's CRC-32C is {:08x}, {ATTR_CHECKSUM} says {expected:08x} (the file is corrupt)",
                total.value()
            )));
        }
    }
    let mut data: [Vec<f32>; 7] = Default::default();
    let mut sigma: [Option<Vec<f32>>; 2] = Default::default();
    for (name, plane) in names.iter().zip(planes) {
        if let Some(chan) = Channel::from_name(name) {
            data[chan.index()] = plane;
        } else if let Some(chan) = SigmaChannel::from_name(name) {
            sigma[chan.index()] = Some(plane);
        }
    }
    let sigma = match sigma {
        [Some(a), Some(c)] => Some([a, c]),
        _ => None,
    };
    let channels = Channels {
        width: w as u32,
        height: h as u32,
        data,
        sigma,
    };
    channels
        .check_sizes()
        .map_err(|e| LutError::Size(format!("{p}: {e}")))?;
    Ok(channels)
}

fn check_header(
    p: &str,
    header: &exr::meta::header::Header,
    layered: bool,
) -> Result<(MapHeader, Option<MapLevel>, Option<u32>), LutError> {
    if header.deep {
        return Err(LutError::Format(format!(
            "{p}: deep data, a lookup map is a flat scanline file"
        )));
    }
    if !matches!(header.blocks, BlockDescription::ScanLines) {
        return Err(LutError::Format(format!(
            "{p}: tiled, a lookup map is a scanline file"
        )));
    }
    check_channel_list(&header.channels.list)
        .map_err(|m| LutError::Channels(format!("{p}: {m}")))?;
    let compression = MapCompression::from_exr(header.compression)
        .map_err(|e| LutError::Compression(format!("{p}: {e}")))?;
    let pos = header.own_attributes.layer_position;
    if (pos.x(), pos.y()) != (0, 0) {
        return Err(LutError::Size(format!(
            "{p}: data window starts at ({}, {}), a lookup map's at (0, 0)",
            pos.x(),
            pos.y()
        )));
    }
    let (w, h) = (header.layer_size.width(), header.layer_size.height());
    let side = crate::MAX_MAP_SIDE as usize;
    if w > side || h > side || w == 0 || h == 0 {
        return Err(LutError::Size(format!(
            "{p}: map is {w}x{h} pixels, a map is 1 to {side} pixels each way"
        )));
    }
    let find = |name: &str| {
        header
            .own_attributes
            .other
            .get(&Text::from(name))
            .or_else(|| header.shared_attributes.other.get(&Text::from(name)))
    };
    let attr = |name: &str| {
        find(name).ok_or_else(|| LutError::Attribute(format!("{p}: attribute {name} is missing")))
    };
    let text = |name: &str| -> Result<String, LutError> {
        match attr(name)? {
            AttributeValue::Text(t) => String::from_utf8(t.as_slice().to_vec()).map_err(|_| {
                LutError::Attribute(format!("{p}: attribute {name} is not UTF-8 text"))
            }),
            other => Err(LutError::Attribute(format!(
                "{p}: attribute {name} has type {}, expected string",
                String::from_utf8_lossy(other.kind_name())
            ))),
        }
    };
    let double = |name: &str| -> Result<f64, LutError> {
        match attr(name)? {
            AttributeValue::F64(x) if x.is_finite() => Ok(*x),
            AttributeValue::F64(x) => Err(LutError::Attribute(format!(
                "{p}: attribute {name} is {x}, not a finite number"
            ))),
            other => Err(LutError::Attribute(format!(
                "{p}: attribute {name} has type {}, expected double",
                String::from_utf8_lossy(other.kind_name())
            ))),
        }
    };
    let version = text(ATTR_VERSION)?;
    // Maps written before the checksum have none: they get the sparse check
    // only.
    let crc = match find(ATTR_CHECKSUM) {
        None => None,
        Some(_) => Some(
            parse_checksum(&text(ATTR_CHECKSUM)?)
                .map_err(|m| LutError::Attribute(format!("{p}: {m}")))?,
        ),
    };
    let camera_toml = text(ATTR_CAMERA)?;
    let origin = match attr(ATTR_ORIGIN)? {
        AttributeValue::Custom { kind, bytes } if kind.as_slice() == V3D && bytes.len() == 24 => {
            let mut x = [0.0; 3];
            for (x, b) in x.iter_mut().zip(bytes.chunks_exact(8)) {
                let mut a = [0u8; 8];
                a.copy_from_slice(b);
                *x = f64::from_le_bytes(a);
            }
            Geodetic::new(x[0], x[1], x[2])
        }
        other => {
            return Err(LutError::Attribute(format!(
                "{p}: attribute {ATTR_ORIGIN} has type {} ({} bytes), expected v3d (three doubles: lat, lon, h)",
                String::from_utf8_lossy(other.kind_name()),
                other.byte_size()
            )))
        }
    };
    let level = if layered || find(ATTR_LEVEL).is_some() || find(ATTR_LEVEL_H).is_some() {
        Some(MapLevel {
            level: double(ATTR_LEVEL)?,
            level_h: double(ATTR_LEVEL_H)?,
        })
    } else {
        None
    };
    // Format 2 on: the camera from the resolved numbers alone (no file,
    // no grid, nothing in the working directory). Format 1 (no
    // shorefix.format, no shorefix.resolved): from the camera text, as such
    // maps were always opened.
    let format = match find(ATTR_FORMAT) {
        None => 1,
        Some(AttributeValue::I32(v)) if (2..=MAP_FORMAT).contains(v) => *v,
        Some(AttributeValue::I32(v)) => {
            return Err(LutError::Attribute(format!(
            "{p}: attribute {ATTR_FORMAT} is {v}: this reader opens map formats 1 to {MAP_FORMAT}"
        )))
        }
        Some(other) => {
            return Err(LutError::Attribute(format!(
                "{p}: attribute {ATTR_FORMAT} has type {}, expected int",
                String::from_utf8_lossy(other.kind_name())
            )))
        }
    };
    let resolved = match (format, find(ATTR_RESOLVED)) {
        (1, None) => None,
        (1, Some(_)) => {
            return Err(LutError::Attribute(format!(
                "{p}: attribute {ATTR_RESOLVED} without {ATTR_FORMAT} (a map of format {MAP_FORMAT} has both)"
            )))
        }
        (_, None) => {
            return Err(LutError::Attribute(format!(
                "{p}: attribute {ATTR_RESOLVED} is missing (map format {format})"
            )))
        }
        (_, Some(AttributeValue::Text(t))) if t.as_slice().len() > MAX_RESOLVED_BYTES => {
            return Err(LutError::Size(format!(
                "{p}: attribute {ATTR_RESOLVED} is {} bytes, at most {MAX_RESOLVED_BYTES}",
                t.as_slice().len()
            )))
        }
        (_, Some(_)) => Some(
            ResolvedCamera::parse(&text(ATTR_RESOLVED)?)
                .map_err(|m| LutError::Attribute(format!("{p}: attribute {ATTR_RESOLVED}: {m}")))?,
        ),
    };
    let camera = match &resolved {
        Some(r) => r
            .camera()
            .map_err(|e| LutError::Camera(format!("{p}: attribute {ATTR_RESOLVED}: {e}")))?,
        None => shorefix_config::load_str(&camera_toml)
            .map_err(|e| LutError::Camera(format!("{p}: attribute {ATTR_CAMERA}: {e}")))?,
    };
    let camera = match level {
        Some(l) => camera_at_height(&camera, l.level_h)
            .map_err(|e| LutError::Camera(format!("{p}: {ATTR_LEVEL_H} {}: {e}", l.level_h)))?,
        None => camera,
    };
    let (cw, ch) = (camera.lens().width, camera.lens().height);
    if (w, h) != (cw as usize, ch as usize) {
        return Err(LutError::Size(format!(
            "{p}: map is {w}x{h} pixels, the camera in {ATTR_CAMERA} is {cw}x{ch}"
        )));
    }
    let fo = camera.frame_origin();
    if !((origin.lat_deg - fo.lat_deg).abs() <= ORIGIN_TOL_DEG
        && (origin.lon_deg - fo.lon_deg).abs() <= ORIGIN_TOL_DEG
        && (origin.h_m - fo.h_m).abs() <= ORIGIN_TOL_M)
    {
        return Err(LutError::Attribute(format!(
            "{p}: attribute {ATTR_ORIGIN} ({}, {}, {}) is not the frame origin of the camera in {ATTR_CAMERA} ({}, {}, {})",
            origin.lat_deg, origin.lon_deg, origin.h_m, fo.lat_deg, fo.lon_deg, fo.h_m
        )));
    }
    Ok((
        MapHeader {
            version,
            camera_toml,
            origin,
            compression,
            format,
            resolved,
            camera,
        },
        level,
        crc,
    ))
}

/// Exactly the map's seven channels (`docs/map.md`), or those seven and both
/// uncertainty channels (`sigma_along`, `sigma_cross`), each FLOAT and not
/// subsampled.
fn check_channel_list(list: &[ChannelDescription]) -> Result<(), String> {
    let mut seen = [false; 7];
    let mut seen_sigma = [false; 2];
    for c in list {
        let name = String::from_utf8_lossy(c.name.as_slice());
        let ch = Channel::from_name(&name);
        let sigma = SigmaChannel::from_name(&name);
        if ch.is_none() && sigma.is_none() {
            return Err(format!(
                "unexpected channel {name:?} (a lookup map has exactly lat, lon, east, north, range, footprint_along, footprint_cross, optionally with sigma_along and sigma_cross)"
            ));
        }
        if c.sample_type != SampleType::F32 {
            let t = match c.sample_type {
                SampleType::F16 => "HALF",
                SampleType::U32 => "UINT",
                SampleType::F32 => "FLOAT",
            };
            return Err(format!("channel {name} is {t}, expected FLOAT"));
        }
        if (c.sampling.x(), c.sampling.y()) != (1, 1) {
            return Err(format!(
                "channel {name} is subsampled {}x{}, expected 1x1",
                c.sampling.x(),
                c.sampling.y()
            ));
        }
        let first = match (ch, sigma) {
            (Some(ch), _) => !std::mem::replace(&mut seen[ch.index()], true),
            (None, Some(s)) => !std::mem::replace(&mut seen_sigma[s.index()], true),
            (None, None) => true,
        };
        if !first {
            return Err(format!("channel {name} is listed twice"));
        }
    }
    let missing: Vec<&str> = Channel::ALL
        .iter()
        .zip(seen)
        .filter(|(_, s)| !s)
        .map(|(c, _)| c.name())
        .collect();
    if !missing.is_empty() {
        return Err(format!("missing channel(s) {}", missing.join(", ")));
    }
    match seen_sigma {
        [true, false] => Err(
            "channel sigma_along without sigma_cross (the uncertainty channels come as a pair)"
                .into(),
        ),
        [false, true] => Err(
            "channel sigma_cross without sigma_along (the uncertainty channels come as a pair)"
                .into(),
        ),
        _ => Ok(()),
    }
}
