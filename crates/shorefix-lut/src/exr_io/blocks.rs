//! The block pipeline: a part's scanline blocks made on every core, each
//! through its compression's encoder, and handed to exr's chunk writer in
//! increasing y with the pixel checksum combined on the way.

#[cfg(feature = "zip-codecs")]
use super::zip::libdeflate_block;
use super::zip::{zip_block, ZipCodec};
use crate::integrity::block_checksum;
use crate::{Channel, Channels, MapCompression, SigmaChannel};

/// Scanlines per block of `compression` (OpenEXR's: 1, 16 or 32).
pub(crate) fn lines_per_block(compression: MapCompression) -> usize {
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
pub(crate) fn encoded(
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
pub(crate) fn block_encoder(
    compression: MapCompression,
    headers: &exr::meta::Headers,
    layer: usize,
    codec: ZipCodec,
) -> Box<BlockEncoder> {
    let zip = matches!(compression, MapCompression::Zip | MapCompression::Zips);
    match compression {
        _ if zip && codec == ZipCodec::Hand => {
            Box::new(|planes: &[&[f32]], w: usize, rows, _| zip_block(planes, w, rows))
        }
        #[cfg(feature = "zip-codecs")]
        _ if zip && codec == ZipCodec::Libdeflate => {
            Box::new(|planes: &[&[f32]], w: usize, rows, _| libdeflate_block(planes, w, rows))
        }
        MapCompression::None => {
            Box::new(|planes: &[&[f32]], w: usize, rows, _| raw_rows(planes, w, rows, true))
        }
        MapCompression::Rle | MapCompression::Piz | MapCompression::Zip | MapCompression::Zips => {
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

/// Rows of the planes (in file order, row width; the block's first row in
/// the map) → one chunk's bytes.
pub(crate) type BlockEncoder = dyn Fn(&[&[f32]], usize, std::ops::Range<usize>, usize) -> Result<Vec<u8>, exr::error::Error>
    + Sync;

/// Compresses the scanline blocks of `lines` rows of part `layer` with
/// `block` (rows of the map's planes → the chunk's compressed bytes) on all
/// cores and hands them to exr's chunk writer in increasing y
/// ([`write_block_stream`]); returns the part's pixel checksum.
pub(crate) fn write_blocks(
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
pub(crate) fn raw_rows(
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
    use crate::exr_io::schema::map_headers;
    use exr::prelude::LayerAttributes;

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
}
