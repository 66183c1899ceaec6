//! The map file (`docs/map.md`): writer and validating reader.

use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::Path;

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::{
    Blocks, Encoding, Image, Layer, LayerAttributes, LineOrder, SmallVec, SpecificChannels,
    WritableImage,
};
use shorefix_core::{Camera, Geodetic};

use crate::integrity::{block_checksum, patch_checksums, Marking, ATTR_CHECKSUM, PLACEHOLDER};
use crate::{Channel, Channels, LutError, MapCompression, SigmaChannel};

/// Header attribute: the shorefix version that wrote the map (`string`).
pub const ATTR_VERSION: &str = "shorefix.version";
/// Header attribute: the camera file's TOML text (`string`, UTF-8 bytes).
pub const ATTR_CAMERA: &str = "shorefix.camera";
/// Header attribute: the ENU frame origin (`v3d`: lat degrees, lon degrees,
/// h metres, three little-endian f64).
pub const ATTR_ORIGIN: &str = "shorefix.origin";

/// OpenEXR's type name of `Imath::V3d`, three doubles.
pub(crate) const V3D: &[u8] = b"v3d";

/// Largest disagreement, in degrees, tolerated between `shorefix.origin` and
/// the embedded camera's frame origin (1e-9° ≈ 0.1 mm): both are the same f64
/// numbers when shorefix wrote the file, so any larger difference means the
/// attributes were edited apart.
pub(crate) const ORIGIN_TOL_DEG: f64 = 1e-9;
/// The same for the origin's height, metres.
pub(crate) const ORIGIN_TOL_M: f64 = 1e-6;

/// A map file's header, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct MapHeader {
    /// `shorefix.version`: the version that wrote the map.
    pub version: String,
    /// `shorefix.camera`: the camera file's TOML text.
    pub camera_toml: String,
    /// `shorefix.origin`: the ENU frame origin (degrees, degrees, metres).
    pub origin: Geodetic,
    /// The file's (lossless) compression.
    pub compression: MapCompression,
    /// The camera rebuilt from `camera_toml` (validated; its image size is the
    /// map's and its frame origin is `origin`).
    pub camera: Camera,
}

/// Writes `channels` as a map file (`docs/map.md`) at `path`, atomically: the
/// file is written to a temporary file in the same directory, flushed to
/// disk, then renamed over `path`, so a failure at any point leaves whatever
/// was at `path` before untouched (and no temporary file behind).
///
/// `camera_toml` is the camera file's text and `origin` its frame origin
/// ([`Camera::frame_origin`]); they become `shorefix.camera` and
/// `shorefix.origin`. Pixels stream from the buffers into exr's block
/// encoder (compressing blocks on all cores): no second copy of the map.
pub fn write_exr(
    path: &Path,
    channels: &Channels,
    camera_toml: &str,
    origin: Geodetic,
    compression: MapCompression,
) -> Result<(), LutError> {
    write_exr_with_progress(
        path,
        channels,
        camera_toml,
        origin,
        compression,
        &mut |_| {},
    )
}

/// [`write_exr`] with `progress` called with the fraction written, 0 … 1.
pub fn write_exr_with_progress(
    path: &Path,
    channels: &Channels,
    camera_toml: &str,
    origin: Geodetic,
    compression: MapCompression,
    progress: &mut dyn FnMut(f64),
) -> Result<(), LutError> {
    channels.check_sizes()?;
    if ![origin.lat_deg, origin.lon_deg, origin.h_m]
        .iter()
        .all(|x| x.is_finite())
    {
        return Err(LutError::Attribute(format!(
            "{ATTR_ORIGIN}: ({}, {}, {}) is not finite",
            origin.lat_deg, origin.lon_deg, origin.h_m
        )));
    }
    write_atomic(path, |w| {
        encode(w, channels, camera_toml, origin, compression, progress)
            .map_err(|e| LutError::Io(format!("{}: {}", path.display(), exr_message(&e))))
    })
}

/// Header attribute of each part of a layered map: the part's water level
/// (`double`, metres) in the height convention the levels were given in —
/// above the camera file's `[surface] datum` when the file gives the surface
/// as `level` + `datum`, ellipsoidal otherwise.
pub const ATTR_LEVEL: &str = "shorefix.level";
/// Header attribute of each part of a layered map: the same water level as
/// an ellipsoidal height (`double`, metres): the surface height the part was
/// made with.
pub const ATTR_LEVEL_H: &str = "shorefix.level_h";

/// The water level of one part of a layered map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLevel {
    /// `shorefix.level`: metres, in the convention the levels were given in.
    pub level: f64,
    /// `shorefix.level_h`: the ellipsoidal height of the surface, metres.
    pub level_h: f64,
}

/// One part of a map file, read and validated ([`crate::read_exr_layers`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MapLayer {
    /// The part's seven channels.
    pub channels: Channels,
    /// The part's header; its camera has the surface at the part's level.
    pub header: MapHeader,
    /// The part's level; `None` for a single-part map without level
    /// attributes (the camera file's own surface height).
    pub level: Option<MapLevel>,
}

/// `camera` with its water surface at ellipsoidal height `h_m` (everything
/// else — lens, pose, surface model, refraction — unchanged): the camera of
/// one layer of a layered map.
pub fn camera_at_height(camera: &Camera, h_m: f64) -> Result<Camera, LutError> {
    let mut config = *camera.config();
    config.surface.height_m = Some(h_m);
    Camera::new(&config).map_err(|e| LutError::Camera(format!("surface height {h_m} m: {e}")))
}

/// Writes a layered map: one part per water level in `levels` (strictly
/// increasing, finite), each part the seven channels of `camera` with its
/// surface at the level's `level_h` ([`camera_at_height`]), atomically like
/// [`write_exr`]. Every part carries the usual `shorefix.version`,
/// `shorefix.camera` (`camera_toml`, the same text in every part) and
/// `shorefix.origin` (that part's camera's frame origin), plus
/// `shorefix.level` and `shorefix.level_h`; parts are named `level <level>`.
///
/// `fill(k, camera_k, channels)` generates part `k` into `channels` (NaN
/// filled beforehand) with whatever backend the caller uses. Parts are
/// generated and written one at a time into the same buffers, so the peak
/// memory is one part's seven planes (28 bytes per pixel) plus a few
/// compressed blocks per thread, whatever the number of levels.
/// `progress(k)` is called after part `k` is written.
pub fn write_exr_levels(
    path: &Path,
    camera: &Camera,
    camera_toml: &str,
    levels: &[MapLevel],
    compression: MapCompression,
    fill: &mut dyn FnMut(usize, &Camera, &mut Channels) -> Result<(), LutError>,
    progress: &mut dyn FnMut(usize),
) -> Result<(), LutError> {
    if levels.is_empty() {
        return Err(LutError::Attribute(
            "a layered map needs at least one level".into(),
        ));
    }
    if levels.len() > crate::MAX_MAP_LEVELS {
        return Err(LutError::Size(format!(
            "{} levels, a layered map has at most {} (each level takes 20 bytes a pixel to open)",
            levels.len(),
            crate::MAX_MAP_LEVELS
        )));
    }
    for (k, l) in levels.iter().enumerate() {
        if !(l.level.is_finite() && l.level_h.is_finite()) {
            return Err(LutError::Attribute(format!(
                "level {k}: ({}, {} m ellipsoidal) is not finite",
                l.level, l.level_h
            )));
        }
        if k > 0 && !(l.level > levels[k - 1].level && l.level_h > levels[k - 1].level_h) {
            return Err(LutError::Attribute(format!(
                "levels must increase strictly: {} follows {}",
                l.level,
                levels[k - 1].level
            )));
        }
    }
    let cameras = levels
        .iter()
        .map(|l| camera_at_height(camera, l.level_h))
        .collect::<Result<Vec<_>, _>>()?;
    let (width, height) = (camera.lens().width, camera.lens().height);
    let mut channels = Channels::new(width, height)?;
    let headers = level_headers(camera_toml, levels, &cameras, width, height, compression);
    let encoders: Vec<Box<BlockEncoder>> = (0..levels.len())
        .map(|k| block_encoder(compression, &headers, k))
        .collect();
    let lines = lines_per_block(compression);
    let mut failed: Option<LutError> = None;
    let mut crcs = Vec::with_capacity(levels.len());
    let r = write_atomic(path, |w| {
        let mut marking = Marking::new(&mut *w, levels.len());
        exr::block::write(&mut marking, headers, true, |_meta, chunks| {
            for (k, (cam, encoder)) in cameras.iter().zip(&encoders).enumerate() {
                for plane in &mut channels.data {
                    plane.fill(f32::NAN);
                }
                channels.sigma = None;
                if let Err(e) = fill(k, cam, &mut channels) {
                    failed = Some(e);
                    return Err(exr::error::Error::Aborted);
                }
                if channels.sigma.is_some() {
                    failed = Some(LutError::Channels(
                        "a layered map has no uncertainty channels (sigma_along, sigma_cross)"
                            .into(),
                    ));
                    return Err(exr::error::Error::Aborted);
                }
                if let Err(e) = channels.check_sizes() {
                    failed = Some(e);
                    return Err(exr::error::Error::Aborted);
                }
                crcs.push(write_blocks(
                    chunks,
                    &channels,
                    k,
                    lines,
                    &**encoder,
                    &mut |_| {},
                )?);
                progress(k);
            }
            Ok(())
        })
        .and_then(|()| marking.positions())
        .and_then(|at| Ok(patch_checksums(w, &at, &crcs)?))
        .map_err(|e| LutError::Io(format!("{}: {}", path.display(), exr_message(&e))))
    });
    match failed {
        Some(e) => Err(e),
        None => r,
    }
}

/// The headers of a layered map: one part per level, each with the base
/// attributes of its camera plus the level's.
fn level_headers(
    camera_toml: &str,
    levels: &[MapLevel],
    cameras: &[Camera],
    width: u32,
    height: u32,
    compression: MapCompression,
) -> exr::meta::Headers {
    let parts = levels
        .iter()
        .zip(cameras)
        .map(|(l, cam)| {
            let mut attributes = base_attributes(camera_toml, cam.frame_origin());
            attributes.layer_name = Some(Text::from(format!("level {}", l.level).as_str()));
            attributes
                .other
                .insert(Text::from(ATTR_LEVEL), AttributeValue::F64(l.level));
            attributes
                .other
                .insert(Text::from(ATTR_LEVEL_H), AttributeValue::F64(l.level_h));
            attributes
        })
        .collect();
    map_headers(width, height, compression, false, parts)
}

/// The headers of a map of the seven channels (and the two σ channels when
/// `sigma`) with one part per entry of `parts` (its attributes), as exr
/// infers them from an image whose pixel functions are never called: the
/// blocks are written by hand.
fn map_headers(
    width: u32,
    height: u32,
    compression: MapCompression,
    sigma: bool,
    parts: Vec<LayerAttributes>,
) -> exr::meta::Headers {
    let size = (width as usize, height as usize);
    let encoding = Encoding {
        compression: compression.to_exr(),
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let seven = || {
        SpecificChannels::build()
            .with_channel(Channel::Lat.name())
            .with_channel(Channel::Lon.name())
            .with_channel(Channel::East.name())
            .with_channel(Channel::North.name())
            .with_channel(Channel::Range.name())
            .with_channel(Channel::FootprintAlong.name())
            .with_channel(Channel::FootprintCross.name())
    };
    let attributes = exr::prelude::ImageAttributes::new(
        exr::meta::attribute::IntegerBounds::from_dimensions(size),
    );
    const NAN: f32 = f32::NAN;
    if sigma {
        type Px = (f32, f32, f32, f32, f32, f32, f32, f32, f32);
        let nan: fn(exr::math::Vec2<usize>) -> Px =
            |_| (NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN);
        let layers: Vec<_> = parts
            .into_iter()
            .map(|a| {
                let pixels = seven()
                    .with_channel(SigmaChannel::Along.name())
                    .with_channel(SigmaChannel::Cross.name())
                    .with_pixel_fn(nan);
                Layer::new(size, a, encoding, pixels)
            })
            .collect();
        Image::from_layers(attributes, layers)
            .write()
            .infer_meta_data()
    } else {
        type Px = (f32, f32, f32, f32, f32, f32, f32);
        let nan: fn(exr::math::Vec2<usize>) -> Px = |_| (NAN, NAN, NAN, NAN, NAN, NAN, NAN);
        let layers: Vec<_> = parts
            .into_iter()
            .map(|a| Layer::new(size, a, encoding, seven().with_pixel_fn(nan)))
            .collect();
        Image::from_layers(attributes, layers)
            .write()
            .infer_meta_data()
    }
}

/// `shorefix.version`, `shorefix.camera`, `shorefix.origin` and
/// `shorefix.checksum` (a placeholder until the blocks are written).
fn base_attributes(camera_toml: &str, origin: Geodetic) -> LayerAttributes {
    let mut attributes = LayerAttributes::default();
    attributes.other.insert(
        Text::from(ATTR_CHECKSUM),
        AttributeValue::Text(Text::from(PLACEHOLDER)),
    );
    attributes.other.insert(
        Text::from(ATTR_VERSION),
        AttributeValue::Text(Text::from_slice_unchecked(
            shorefix_core::VERSION.as_bytes(),
        )),
    );
    // OpenEXR strings are byte strings; the camera text goes in as UTF-8.
    attributes.other.insert(
        Text::from(ATTR_CAMERA),
        AttributeValue::Text(Text::from_slice_unchecked(camera_toml.as_bytes())),
    );
    let mut v3d = SmallVec::<[u8; 16]>::new();
    for x in [origin.lat_deg, origin.lon_deg, origin.h_m] {
        v3d.extend_from_slice(&x.to_le_bytes());
    }
    attributes.other.insert(
        Text::from(ATTR_ORIGIN),
        AttributeValue::Custom {
            kind: Text::from_slice_unchecked(V3D),
            bytes: v3d,
        },
    );
    attributes
}

/// Computes the map of `camera` on the CPU and writes it to `path` in one
/// pass, atomically like [`write_exr`], and returns its [`crate::MapStats`].
///
/// In every compression each worker thread computes one block of scanlines
/// (the row walk of [`crate::generate_cpu`], the same values) and compresses
/// it while it is still in its cache, and the calling thread writes the
/// blocks in order: no phase waits for another, and the map is never whole
/// in memory (a few blocks per thread). The pixel checksum is combined from
/// the blocks' and written into the header last. `progress` gets the number
/// of rows written.
pub fn write_cpu_exr(
    path: &Path,
    camera: &Camera,
    camera_toml: &str,
    compression: MapCompression,
    progress: &mut dyn FnMut(u32),
) -> Result<crate::MapStats, LutError> {
    let (width, height) = (camera.lens().width, camera.lens().height);
    let lines = lines_per_block(compression);
    crate::channels::pixel_count(width, height)?;
    let (w, h) = (width as usize, height as usize);
    let headers = map_headers(
        width,
        height,
        compression,
        false,
        vec![base_attributes(camera_toml, camera.frame_origin())],
    );
    let encoder = block_encoder(compression, &headers, 0);
    // The planes in the file's channel order (OpenEXR sorts names bytewise).
    let mut order: [usize; 7] = [0, 1, 2, 3, 4, 5, 6];
    order.sort_by_key(|&k| Channel::ALL[k].name());
    let range_plane = Channel::ALL
        .iter()
        .position(|c| *c == Channel::Range)
        .unwrap_or(4);
    // Valid pixels, smallest and largest range, over the blocks made.
    let stats = std::sync::Mutex::new((0u64, f32::INFINITY, f32::NEG_INFINITY));
    let walk = crate::generate::MapWalk::new(camera);
    let make = |b: usize| -> Result<EncodedBlock, exr::error::Error> {
        let rows = b * lines..((b + 1) * lines).min(h);
        let n = rows.len();
        let mut planes: [Vec<f32>; 7] = std::array::from_fn(|_| vec![f32::NAN; n * w]);
        {
            let mut slices = planes.each_mut().map(|p| p.chunks_exact_mut(w));
            let mut block_rows = Vec::with_capacity(n);
            for _ in rows.clone() {
                let row = slices.each_mut().map(|it| it.next());
                let Some(row) = crate::generate::all_some(row) else {
                    return Err(exr::error::Error::Invalid("block rows".into()));
                };
                block_rows.push(row);
            }
            // rows.start < height ≤ u32::MAX.
            crate::generate::fill_rows(&walk, rows.start as u32, &mut block_rows);
        }
        let (valid, lo, hi) = planes[range_plane].iter().filter(|r| !r.is_nan()).fold(
            (0u64, f32::INFINITY, f32::NEG_INFINITY),
            |(n, lo, hi), &r| (n + 1, lo.min(r), hi.max(r)),
        );
        {
            let mut g = stats.lock().unwrap_or_else(|e| e.into_inner());
            *g = (g.0 + valid, g.1.min(lo), g.2.max(hi));
        }
        let sorted: Vec<&[f32]> = order.iter().map(|&k| planes[k].as_slice()).collect();
        encoded(&*encoder, &sorted, w, 0..n, rows.start)
    };
    write_atomic(path, |out| {
        let mut crc = 0;
        let mut marking = Marking::new(&mut *out, 1);
        exr::block::write(&mut marking, headers, true, |_meta, chunks| {
            crc = write_block_stream(chunks, 0, h.div_ceil(lines), lines, &make, &mut |done| {
                progress((done * lines).min(h) as u32)
            })?;
            Ok(())
        })
        .and_then(|()| marking.positions())
        .and_then(|at| Ok(patch_checksums(out, &at, &[crc])?))
        .map_err(|e| LutError::Io(format!("{}: {}", path.display(), exr_message(&e))))
    })?;
    let (valid, lo, hi) = stats.into_inner().unwrap_or_else(|e| e.into_inner());
    Ok(crate::MapStats {
        pixels: (w * h) as u64,
        valid,
        range_min_m: if valid > 0 { lo } else { f32::NAN },
        range_max_m: if valid > 0 { hi } else { f32::NAN },
    })
}

/// How often a map being written is pushed to the disk ([`write_atomic`]).
const WRITEBACK_EVERY: std::time::Duration = std::time::Duration::from_millis(100);

/// Runs `body` on a buffered, seekable file and puts it in place at `path`
/// ([`shorefix_io::Output`]: a random exclusive temporary beside the target
/// — beside the file a symlink names — fsynced and renamed over it, the
/// folder fsynced; a character device or FIFO written into from an unnamed
/// spool). On any error the temporary is removed and `path` is not touched.
pub(crate) fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut File>) -> Result<(), LutError>,
) -> Result<(), LutError> {
    let io = |e: shorefix_io::Error| LutError::Io(e.0);
    let mut out = shorefix_io::Output::create(path).map_err(io)?;
    // While the body writes, a second handle pushes what is written so far
    // to the disk every WRITEBACK_EVERY, so that the closing fsync finds
    // little left to do (its errors are the closing fsync's to report).
    let early = out.file().try_clone().ok();
    let (stop, stopped) = std::sync::mpsc::channel::<()>();
    let writeback = early.map(|f| {
        std::thread::spawn(move || {
            while let Err(std::sync::mpsc::RecvTimeoutError::Timeout) =
                stopped.recv_timeout(WRITEBACK_EVERY)
            {
                let _ = f.sync_data();
            }
        })
    });
    let written = (|| {
        let mut w = BufWriter::with_capacity(1 << 20, out.file_mut());
        body(&mut w)?;
        w.flush()
            .map_err(|e| LutError::Io(format!("{}: writing: {e}", path.display())))
    })();
    drop(stop);
    if let Some(t) = writeback {
        let _ = t.join();
    }
    written?;
    out.commit().map_err(io)
}

/// Encodes the map into `w` (any seekable writer): exr writes the header,
/// the offset table and the chunks; the blocks are made here on all cores
/// ([`write_blocks`], the same block pipeline for every compression), and
/// the pixel checksum goes into the header last ([`patch_checksums`]).
fn encode<W: Write + Seek>(
    mut w: W,
    channels: &Channels,
    camera_toml: &str,
    origin: Geodetic,
    compression: MapCompression,
    progress: &mut dyn FnMut(f64),
) -> Result<(), exr::error::Error> {
    let headers = map_headers(
        channels.width,
        channels.height,
        compression,
        channels.sigma.is_some(),
        vec![base_attributes(camera_toml, origin)],
    );
    let encoder = block_encoder(compression, &headers, 0);
    let lines = lines_per_block(compression);
    let mut crc = 0;
    let mut marking = Marking::new(&mut w, 1);
    exr::block::write(&mut marking, headers, true, |_meta, chunks| {
        crc = write_blocks(chunks, channels, 0, lines, &*encoder, progress)?;
        Ok(())
    })?;
    let at = marking.positions()?;
    patch_checksums(&mut w, &at, &[crc])?;
    Ok(())
}

/// Scanlines per block of `compression` (OpenEXR's: 1, 16 or 32).
fn lines_per_block(compression: MapCompression) -> usize {
    compression.to_exr().scan_lines_per_block()
}

/// One block as written: its compressed bytes, and the checksum and length
/// of its uncompressed samples (its share of the part's pixel checksum).
pub(crate) struct EncodedBlock {
    /// The chunk's bytes.
    pub bytes: Vec<u8>,
    /// CRC-32C of the block's little-endian samples (row, channel, sample).
    pub crc: u32,
    /// Their byte count.
    pub raw_len: usize,
}

/// Rows `rows` of the planes (file order), the block starting at map row
/// `y`, through `encoder`, with their checksum.
fn encoded(
    encoder: &BlockEncoder,
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
    y: usize,
) -> Result<EncodedBlock, exr::error::Error> {
    Ok(EncodedBlock {
        crc: block_checksum(planes, w, rows.clone()),
        raw_len: rows.len() * w * 4 * planes.len(),
        bytes: encoder(planes, w, rows, y)?,
    })
}

/// The block encoder of `compression` for part `layer` of `headers`: ZIP
/// and ZIPS blocks made here ([`zip_block`]), uncompressed blocks the
/// little-endian samples, RLE and PIZ blocks by exr's compressors.
fn block_encoder(
    compression: MapCompression,
    headers: &exr::meta::Headers,
    layer: usize,
) -> Box<BlockEncoder> {
    match compression {
        MapCompression::Zip | MapCompression::Zips => {
            Box::new(|planes: &[&[f32]], w: usize, rows, _| zip_block(planes, w, rows))
        }
        MapCompression::None => {
            Box::new(|planes: &[&[f32]], w: usize, rows, _| raw_rows(planes, w, rows, true))
        }
        MapCompression::Rle | MapCompression::Piz => {
            let headers = headers.clone();
            Box::new(
                move |planes: &[&[f32]], w: usize, rows: std::ops::Range<usize>, y: usize| {
                    use exr::block::chunk::CompressedBlock;
                    use exr::block::{BlockIndex, UncompressedBlock};
                    let n = rows.len();
                    let block = UncompressedBlock {
                        index: BlockIndex {
                            layer,
                            pixel_position: exr::math::Vec2(0, y),
                            pixel_size: exr::math::Vec2(w, n),
                            level: exr::math::Vec2(0, 0),
                        },
                        data: raw_rows(planes, w, rows, false)?,
                    };
                    match block.compress_to_chunk(&headers)?.compressed_block {
                        CompressedBlock::ScanLine(b) => Ok(b.compressed_pixels_le),
                        _ => Err(exr::error::Error::Invalid("not a scanline block".into())),
                    }
                },
            )
        }
    }
}

/// The planes in the file's channel order (OpenEXR sorts names bytewise).
fn sorted_planes(channels: &Channels) -> Vec<&[f32]> {
    let mut planes: Vec<(&str, &[f32])> = Channel::ALL
        .iter()
        .map(|c| (c.name(), channels.channel(*c)))
        .collect();
    if let Some(sigma) = &channels.sigma {
        for (c, plane) in SigmaChannel::ALL.iter().zip(sigma) {
            planes.push((c.name(), plane.as_slice()));
        }
    }
    planes.sort_by_key(|(name, _)| *name);
    planes.into_iter().map(|(_, p)| p).collect()
}

/// zlib level for ZIP blocks: level 1 (zlib-rs's `deflate_quick`) is ~4×
/// faster than miniz level 4 here and the map grows by about a tenth.
const ZIP_LEVEL: i32 = 1;
/// Output room beyond `compress_bound` for each deflate segment of a block
/// (the end of a block, a stored block's header, byte alignment).
const ZLIB_SLACK_PER_RUN: usize = 16;
/// A row segment is deflated when at least one byte in this many repeats
/// ([`worth_deflating`]).
const REPEATS_TO_DEFLATE: usize = 8;

/// Rows of the planes (in file order, row width; the block's first row in
/// the map) → one chunk's bytes.
type BlockEncoder = dyn Fn(&[&[f32]], usize, std::ops::Range<usize>, usize) -> Result<Vec<u8>, exr::error::Error>
    + Sync;

/// Compresses the scanline blocks of `lines` rows of part `layer` with
/// `block` (rows of the map's planes → the chunk's compressed bytes) on all
/// cores and hands them to exr's chunk writer in increasing y
/// ([`write_block_stream`]); returns the part's pixel checksum.
fn write_blocks(
    chunks: &mut impl exr::block::writer::ChunksWriter,
    channels: &Channels,
    layer: usize,
    lines: usize,
    block: &BlockEncoder,
    progress: &mut dyn FnMut(f64),
) -> exr::error::Result<u32> {
    let planes = sorted_planes(channels);
    let (w, h) = (channels.width as usize, channels.height as usize);
    write_block_stream(
        chunks,
        layer,
        h.div_ceil(lines),
        lines,
        &|b| {
            encoded(
                block,
                &planes,
                w,
                b * lines..((b + 1) * lines).min(h),
                b * lines,
            )
        },
        &mut |done| progress(done as f64 / h.div_ceil(lines) as f64),
    )
}

/// Blocks a worker may run ahead of the last block written, per worker: the
/// bound on compressed blocks held in memory.
const BLOCKS_AHEAD_PER_WORKER: usize = 4;

/// Makes blocks `0..count` of part `layer` (`lines` scanlines each) with
/// `make` (block index → the chunk's compressed bytes) on
/// `rayon::current_num_threads()` worker threads and writes them with exr's
/// chunk writer in increasing y on the calling thread.
///
/// Workers take the next block from a shared counter, so a cheap block (sky)
/// and a dear one (sea) balance without barriers; a worker waits while its
/// block is more than [`BLOCKS_AHEAD_PER_WORKER`] × workers ahead of the
/// writer, which bounds the memory held to a few blocks per worker.
/// `progress` gets the number of blocks written. Returns the part's pixel
/// checksum, combined from the blocks' in order. The first error stops
/// every worker and is returned.
pub(crate) fn write_block_stream(
    chunks: &mut impl exr::block::writer::ChunksWriter,
    layer: usize,
    count: usize,
    lines: usize,
    make: &(dyn Fn(usize) -> Result<EncodedBlock, exr::error::Error> + Sync),
    progress: &mut dyn FnMut(usize),
) -> exr::error::Result<u32> {
    use exr::block::chunk::{Chunk, CompressedBlock, CompressedScanLineBlock};
    use std::collections::BTreeMap;
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    use std::sync::{mpsc, Condvar, Mutex};

    let workers = rayon::current_num_threads().clamp(1, count.max(1));
    let ahead = BLOCKS_AHEAD_PER_WORKER * workers;
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    // Blocks written so far, and the condition workers wait on.
    let written = (Mutex::new(0usize), Condvar::new());
    let set_written = |n: usize, stopping: bool| {
        if stopping {
            stop.store(true, Ordering::SeqCst);
        }
        let mut g = written.0.lock().unwrap_or_else(|e| e.into_inner());
        *g = n;
        written.1.notify_all();
    };
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<(usize, Result<EncodedBlock, exr::error::Error>)>();
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, stop, written, make) = (&next, &stop, &written, make);
            scope.spawn(move || loop {
                let b = next.fetch_add(1, Ordering::SeqCst);
                if b >= count || stop.load(Ordering::SeqCst) {
                    break;
                }
                {
                    let mut g = written.0.lock().unwrap_or_else(|e| e.into_inner());
                    while b >= *g + ahead && !stop.load(Ordering::SeqCst) {
                        g = written.1.wait(g).unwrap_or_else(|e| e.into_inner());
                    }
                }
                if stop.load(Ordering::SeqCst) {
                    break;
                }
                let bytes = make(b);
                let failed = bytes.is_err();
                if tx.send((b, bytes)).is_err() || failed {
                    break;
                }
            });
        }
        drop(tx);
        let mut pending = BTreeMap::new();
        let mut done = 0usize;
        let mut checksum = crate::integrity::Combined::default();
        let result = (|| {
            for (b, bytes) in rx.iter() {
                pending.insert(b, bytes?);
                while let Some(block) = pending.remove(&done) {
                    checksum.push(block.crc, block.raw_len);
                    let bytes = block.bytes;
                    let y = i32::try_from(done * lines)
                        .map_err(|_| exr::error::Error::Invalid("image too tall".into()))?;
                    chunks.write_chunk(
                        done,
                        Chunk {
                            layer_index: layer,
                            compressed_block: CompressedBlock::ScanLine(CompressedScanLineBlock {
                                y_coordinate: y,
                                compressed_pixels_le: bytes,
                            }),
                        },
                    )?;
                    done += 1;
                    set_written(done, false);
                    progress(done);
                }
            }
            if done < count {
                return Err(exr::error::Error::Invalid(
                    format!("{done} of {count} blocks made").into(),
                ));
            }
            Ok(checksum.value())
        })();
        if result.is_err() {
            set_written(done, true);
        }
        // From here a worker's send fails, so one still making a block
        // stops after it; the scope joins them all.
        drop(rx);
        result
    })
}

/// Rows `rows` of the planes as one block's uncompressed bytes: per row, per
/// channel in file order, the samples (little-endian when `le`, else native
/// order — what exr's own compressors take).
fn raw_rows(
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
    le: bool,
) -> Result<Vec<u8>, exr::error::Error> {
    let mut raw = Vec::with_capacity(rows.len() * w * 4 * planes.len());
    for y in rows {
        for p in planes {
            let row = p
                .get(y * w..(y + 1) * w)
                .ok_or_else(|| exr::error::Error::Invalid("channel buffer too short".into()))?;
            for x in row {
                raw.extend_from_slice(&if le { x.to_le_bytes() } else { x.to_ne_bytes() });
            }
        }
    }
    Ok(raw)
}

/// One OpenEXR ZIP block (rows `rows`): per row, per channel in file order,
/// the little-endian samples; then OpenEXR's predictor (bytes split into
/// even/odd halves, then byte deltas + 128) and zlib. Stored raw when
/// compression does not shrink it, as OpenEXR requires.
///
/// The predictor output is taken in segments — one row of one channel in
/// one half — and the zlib stream has one deflate segment per run of them
/// that [`worth_deflating`] treats alike: the repetitive ones deflated at
/// [`ZIP_LEVEL`], the noise-like ones stored.
fn zip_block(
    planes: &[&[f32]],
    w: usize,
    rows: std::ops::Range<usize>,
) -> Result<Vec<u8>, exr::error::Error> {
    let n = rows.len() * w * 4 * planes.len();
    // The predictor's first half holds the even bytes of the little-endian
    // stream, the second the odd ones. A row's run of samples starts at a
    // multiple of 4, so sample i of a run at byte offset o puts its bytes
    // b0, b2 at even o/2 + 2i, + 1 and b1, b3 at odd o/2 + 2i, + 1. The byte
    // deltas (+ 128) are taken in the same pass: within a half the
    // predecessor of b0 is the previous sample's b2 (of b1, its b3), of b2
    // it is b0 (of b3, b1). The first byte keeps its value (a predecessor of
    // 128 gives that) and the odd half's first byte follows the even half's
    // last, the b2 of the block's last sample.
    fn row_of(p: &[f32], w: usize, y: usize) -> Result<&[f32], exr::error::Error> {
        p.get(y * w..(y + 1) * w)
            .ok_or_else(|| exr::error::Error::Invalid("channel buffer too short".into()))
    }
    let last_b2 = match (rows.clone().last(), planes.last()) {
        (Some(y), Some(p)) => row_of(p, w, y)?.last().map_or(0, |x| x.to_le_bytes()[2]),
        _ => 0,
    };
    let half = n / 2;
    let segments = rows.len() * planes.len();
    let mut t = vec![0u8; n];
    // Per segment, in stream order (the even half's, then the odd half's):
    // deflate it (else store it).
    let mut deflate = vec![false; 2 * segments];
    {
        let (even, odd) = t.split_at_mut(half);
        let (deflate_even, deflate_odd) = deflate.split_at_mut(segments);
        let (mut prev_even, mut prev_odd) = (128u8, last_b2);
        // One row of one channel split into its two halves' bytes, then
        // differenced into `t`: two passes the compiler vectorises (a fused
        // pass carries the previous byte from sample to sample).
        let (mut split_even, mut split_odd) = (vec![0u8; 2 * w], vec![0u8; 2 * w]);
        let mut at = 0;
        let mut s = 0;
        for y in rows.clone() {
            for p in planes {
                let row = row_of(p, w, y)?;
                for ((x, e), o) in row
                    .iter()
                    .zip(split_even.chunks_exact_mut(2))
                    .zip(split_odd.chunks_exact_mut(2))
                {
                    // b0, b2 and b1, b3 of the little-endian sample.
                    let b = x.to_bits();
                    let pair_even = (b & 0xff) | ((b >> 8) & 0xff00);
                    let pair_odd = ((b >> 8) & 0xff) | ((b >> 16) & 0xff00);
                    e.copy_from_slice(&(pair_even as u16).to_le_bytes());
                    o.copy_from_slice(&(pair_odd as u16).to_le_bytes());
                }
                let (e, o) = (&mut even[at..at + 2 * w], &mut odd[at..at + 2 * w]);
                prev_even = differences(&split_even, prev_even, e);
                prev_odd = differences(&split_odd, prev_odd, o);
                if let (Some(de), Some(dodd)) = (deflate_even.get_mut(s), deflate_odd.get_mut(s)) {
                    *de = worth_deflating(e);
                    *dodd = worth_deflating(o);
                }
                at += 2 * w;
                s += 1;
            }
        }
    }
    let zlib_error =
        |e: &dyn std::fmt::Debug| exr::error::Error::Invalid(format!("zlib: {e:?}").into());
    let segment = 2 * w;
    let runs = 1 + deflate.windows(2).filter(|p| p[0] != p[1]).count();
    let mut out = vec![0u8; zlib_rs::compress_bound(n) + ZLIB_SLACK_PER_RUN * runs];
    let level = |d: bool| if d { ZIP_LEVEL } else { 0 };
    let mut z = zlib_rs::Deflate::new(level(deflate.first() == Some(&true)), true, 15);
    let mut current = deflate.first().copied();
    let mut k = 0;
    loop {
        let d = deflate.get(k).copied();
        let end = deflate
            .iter()
            .skip(k)
            .position(|&x| Some(x) != d)
            .map_or(deflate.len(), |m| k + m);
        if d != current {
            z.set_level(level(d == Some(true)))
                .map_err(|e| zlib_error(&e))?;
            current = d;
        }
        let last = end >= deflate.len();
        let input = t
            .get(k * segment..if last { n } else { end * segment })
            .ok_or_else(|| zlib_error(&"segment"))?;
        let used = usize::try_from(z.total_out()).map_err(|e| zlib_error(&e))?;
        let rest = out
            .get_mut(used..)
            .ok_or_else(|| zlib_error(&"output buffer"))?;
        let flush = if last {
            zlib_rs::DeflateFlush::Finish
        } else {
            zlib_rs::DeflateFlush::Block
        };
        let status = z.compress(input, rest, flush).map_err(|e| zlib_error(&e))?;
        if last {
            if status != zlib_rs::Status::StreamEnd {
                return Err(zlib_error(&status));
            }
            break;
        }
        k = end;
    }
    let len = usize::try_from(z.total_out()).map_err(|e| zlib_error(&e))?;
    if len < n {
        out.truncate(len);
        Ok(out)
    } else {
        // Incompressible: OpenEXR stores the raw samples.
        raw_rows(planes, w, rows, true)
    }
}

/// OpenEXR's predictor over one run of bytes: `out[i] = bytes[i] −
/// bytes[i − 1] + 128` (mod 256), the byte before the run being `before`;
/// returns the run's last byte, the next run's `before`.
#[inline]
fn differences(bytes: &[u8], before: u8, out: &mut [u8]) -> u8 {
    let (Some(&first), Some(&last), Some(o0)) = (bytes.first(), bytes.last(), out.first_mut())
    else {
        return before;
    };
    *o0 = first.wrapping_sub(before).wrapping_add(128);
    for ((o, &b), &a) in out.iter_mut().skip(1).zip(bytes.iter().skip(1)).zip(bytes) {
        *o = b.wrapping_sub(a).wrapping_add(128);
    }
    last
}

/// Whether a segment of predictor output — one row of one channel in one
/// half of a block — is deflated rather than stored: when at least one in
/// [`REPEATS_TO_DEFLATE`] of its bytes equals the byte two before (the same
/// delta in the same byte of the previous sample).
///
/// The precise channels' low bytes are noise and their high bytes a slow
/// drift: level 1 shrinks such a row by at most 18 %, the low-byte half not
/// at all (measured on the `cliff200` 4K map), and in the median row at most
/// one byte in twenty repeats. Rows of a channel
/// that hardly changes from pixel to pixel (latitude quantised to f32, the
/// NaN of the sky) repeat in most bytes and deflate to a few per cent.
#[inline]
fn worth_deflating(segment: &[u8]) -> bool {
    // Counted in runs of 255 into a byte, which the compiler keeps sixteen
    // or thirty-two to a register.
    let later = segment.get(2..).unwrap_or_default();
    let repeats = later
        .chunks(255)
        .zip(segment.chunks(255))
        .map(|(b, a)| {
            let run = b.iter().zip(a).fold(0u8, |n, (x, y)| n + u8::from(x == y));
            usize::from(run)
        })
        .sum::<usize>();
    repeats * REPEATS_TO_DEFLATE >= segment.len()
}

pub(crate) fn exr_message(e: &exr::error::Error) -> String {
    match e {
        exr::error::Error::Aborted => "aborted".into(),
        exr::error::Error::NotSupported(m) => format!("not supported: {m}"),
        exr::error::Error::Invalid(m) => format!("invalid: {m}"),
        exr::error::Error::Io(e) => e.to_string(),
    }
}

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use std::io::SeekFrom;

    /// Writes `count` blocks of a 4 × (16 · count) map through
    /// [`write_block_stream`] with `make`, returning the result and the
    /// progress reports.
    fn stream(
        count: usize,
        make: &(dyn Fn(usize) -> Result<Vec<u8>, exr::error::Error> + Sync),
    ) -> (exr::error::UnitResult, Vec<usize>) {
        let headers = map_headers(
            4,
            16 * count as u32,
            MapCompression::Zip,
            false,
            vec![LayerAttributes::default()],
        );
        let mut seen = Vec::new();
        let block = |b: usize| {
            make(b).map(|bytes| EncodedBlock {
                bytes,
                crc: 0,
                raw_len: 0,
            })
        };
        let r = exr::block::write(
            std::io::Cursor::new(Vec::new()),
            headers,
            true,
            |_meta, chunks| {
                write_block_stream(chunks, 0, count, 16, &block, &mut |n| seen.push(n)).map(|_| ())
            },
        );
        (r, seen)
    }

    /// A block whose rows alternate between noise (stored), constants and
    /// NaN (deflated) in every pattern inflates, through OpenEXR's inverse
    /// predictor, to its samples, and is smaller than them.
    #[test]
    fn zip_blocks_mixing_stored_and_deflated_rows_decode_to_the_samples() {
        let (w, rows) = (97usize, 16usize);
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut noise = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            f32::from_bits(0x3f80_0000 | (seed as u32 & 0x007f_ffff)) * 1000.0
        };
        let planes: Vec<Vec<f32>> = (0..7)
            .map(|k| {
                (0..w * rows)
                    .map(|i| match (k + i / w) % 3 {
                        0 => noise(),
                        1 => 54.25,
                        _ => f32::NAN,
                    })
                    .collect()
            })
            .collect();
        let refs: Vec<&[f32]> = planes.iter().map(Vec::as_slice).collect();
        let block = zip_block(&refs, w, 0..rows).expect("block");
        let raw = raw_rows(&refs, w, 0..rows, true).expect("raw");
        assert!(
            block.len() < raw.len() * 3 / 4,
            "{} of {}",
            block.len(),
            raw.len()
        );
        let mut t = vec![0u8; raw.len()];
        let (got, rc) =
            zlib_rs::decompress_slice(&mut t, &block, zlib_rs::InflateConfig::default());
        assert_eq!((rc, got.len()), (zlib_rs::ReturnCode::Ok, raw.len()));
        for i in 1..t.len() {
            t[i] = t[i].wrapping_add(t[i - 1]).wrapping_sub(128);
        }
        let half = t.len() / 2;
        let bytes: Vec<u8> = (0..raw.len())
            .map(|i| t[if i % 2 == 0 { i / 2 } else { half + i / 2 }])
            .collect();
        assert!(bytes == raw, "the block does not decode to its samples");
    }

    #[test]
    fn block_stream_writes_in_order_whatever_order_blocks_finish() {
        let planes: Vec<Vec<f32>> = (0..7).map(|k| vec![k as f32; 4 * 16]).collect();
        let refs: Vec<&[f32]> = planes.iter().map(Vec::as_slice).collect();
        // Even blocks take longer, so odd ones finish first.
        let make = |b: usize| {
            if b.is_multiple_of(2) {
                std::thread::sleep(std::time::Duration::from_millis(5));
            }
            zip_block(&refs, 4, 0..16)
        };
        let (r, seen) = stream(12, &make);
        r.expect("writes");
        assert_eq!(seen, (1..=12).collect::<Vec<_>>());
    }

    #[test]
    fn block_stream_stops_at_the_first_failed_block() {
        let made = std::sync::atomic::AtomicUsize::new(0);
        let make = |b: usize| {
            made.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            if b == 3 {
                Err(exr::error::Error::Invalid("block 3 fails".into()))
            } else {
                Ok(vec![0u8; 8])
            }
        };
        let (r, seen) = stream(1000, &make);
        let e = r.expect_err("the failure comes back");
        assert!(exr_message(&e).contains("block 3 fails"), "{e:?}");
        assert!(seen.iter().all(|&n| n <= 3), "{seen:?}");
        // Workers stop within their look-ahead, far short of all 1000 blocks.
        let n = made.load(std::sync::atomic::Ordering::SeqCst);
        assert!(
            n < 3 + 2 * BLOCKS_AHEAD_PER_WORKER * rayon::current_num_threads().max(1),
            "{n}"
        );
    }

    /// A writer that fails once `left` bytes have gone through: a disk that
    /// fills up in the middle of the pixel data.
    struct FailAfter<W> {
        inner: W,
        left: usize,
    }
    impl<W: Write> Write for FailAfter<W> {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() > self.left {
                return Err(std::io::Error::other("no space left (simulated)"));
            }
            self.left -= buf.len();
            self.inner.write(buf)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.inner.flush()
        }
    }
    impl<W: Seek> Seek for FailAfter<W> {
        fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
            self.inner.seek(pos)
        }
    }

    const TOML: &str = "[camera]\nwidth = 40\nheight = 30\nfx = 50.0\nfy = 50.0\ncx = 19.5\ncy = 14.5\n\
        [pose]\ncamera = { lat = 54.533, lon = 18.563, h = 73.0 }\ntarget = { lat = 54.542, lon = 18.590, h = 31.4 }\n";

    #[test]
    fn a_write_failing_mid_file_leaves_the_old_map_and_no_temporary() {
        let camera = shorefix_config::load_str(TOML).expect("camera");
        let mut ch = Channels::for_camera(&camera);
        crate::generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("map.exr");
        write_exr(
            &path,
            &ch,
            TOML,
            camera.frame_origin(),
            MapCompression::None,
        )
        .expect("good map");
        let good = std::fs::read(&path).expect("read");
        for compression in [
            MapCompression::None,
            MapCompression::Zip,
            MapCompression::Piz,
        ] {
            let mut wrote = 0;
            let r = write_atomic(&path, |w| {
                // A quarter of the uncompressed file: inside every
                // compression's file (ZIP and PIZ take about half).
                let fail = FailAfter {
                    inner: w,
                    left: good.len() / 4,
                };
                wrote = 1;
                encode(
                    fail,
                    &ch,
                    TOML,
                    camera.frame_origin(),
                    compression,
                    &mut |_| {},
                )
                .map_err(|e| LutError::Io(exr_message(&e)))
            });
            assert_eq!(wrote, 1);
            let e = r.expect_err("the write must fail");
            assert!(e.to_string().contains("simulated"), "{compression}: {e}");
            assert_eq!(
                std::fs::read(&path).expect("read"),
                good,
                "{compression}: map changed"
            );
            let n = std::fs::read_dir(dir.path()).expect("dir").count();
            assert_eq!(n, 1, "{compression}: temporary file left behind");
        }
    }
}
