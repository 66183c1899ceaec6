//! The map writers: from channel buffers ([`write_exr`]), generated and
//! written in one pass on the CPU ([`write_cpu_exr`]); the layered one
//! is [`crate::write_exr_levels`]. Every one is atomic ([`write_atomic`]).

use std::io::{Seek, Write};
use std::path::Path;

use exr::prelude::LayerAttributes;
use shorefix_core::{Camera, Geodetic};

use super::atomic::write_atomic;
use super::blocks::{
    block_encoder, encoded, exr_message, lines_per_block, write_block_stream, write_blocks,
    EncodedBlock,
};
use super::schema::{
    base_attributes, map_headers, ATTR_CAMERA, ATTR_ORIGIN, ORIGIN_TOL_DEG, ORIGIN_TOL_M,
};
use super::zip::ZipCodec;
use crate::integrity::{patch_checksums, Marking};
use crate::resolved::{ResolvedCamera, ATTR_RESOLVED};
use crate::{Channel, Channels, LutError, MapCompression};

/// Writes `channels` as a map file (`docs/map.md`) at `path`, atomically: the
/// file is written to a temporary file in the same directory, flushed to
/// disk, then renamed over `path`, so a failure at any point leaves whatever
/// was at `path` before untouched (and no temporary file behind).
///
/// `camera_toml` is the camera file's text and `origin` its frame origin
/// ([`Camera::frame_origin`]); they become `shorefix.camera` and
/// `shorefix.origin`. The resolved camera (`shorefix.resolved`) is the
/// text's camera, a relative `datum.geoid_grid` looked for from the working
/// directory ([`shorefix_config::parse`]); it must have `origin` as its frame
/// origin. [`write_exr_camera`] takes the camera itself. Pixels stream from
/// the buffers into exr's block encoder (compressing blocks on all cores):
/// no second copy of the map.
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
    let parsed = shorefix_config::parse_file(camera_toml, None)
        .map_err(|e| LutError::Camera(format!("{ATTR_CAMERA}: {e}")))?;
    let camera =
        Camera::new(&parsed.config).map_err(|e| LutError::Camera(format!("{ATTR_CAMERA}: {e}")))?;
    let fo = camera.frame_origin();
    if !((origin.lat_deg - fo.lat_deg).abs() <= ORIGIN_TOL_DEG
        && (origin.lon_deg - fo.lon_deg).abs() <= ORIGIN_TOL_DEG
        && (origin.h_m - fo.h_m).abs() <= ORIGIN_TOL_M)
    {
        return Err(LutError::Attribute(format!(
            "{ATTR_ORIGIN}: ({}, {}, {}) is not the frame origin of the camera in the camera text ({}, {}, {})",
            origin.lat_deg, origin.lon_deg, origin.h_m, fo.lat_deg, fo.lon_deg, fo.h_m
        )));
    }
    write_exr_camera(path, channels, &camera, camera_toml, compression, progress)
}

/// [`write_exr_with_progress`] of the map of `camera` (the camera the
/// channels were made with; its configuration becomes `shorefix.resolved`,
/// its frame origin `shorefix.origin`), `camera_toml` the camera file's
/// text it was loaded from (`shorefix.camera`).
pub fn write_exr_camera(
    path: &Path,
    channels: &Channels,
    camera: &Camera,
    camera_toml: &str,
    compression: MapCompression,
    progress: &mut dyn FnMut(f64),
) -> Result<(), LutError> {
    channels.check_sizes()?;
    let (cw, ch) = (camera.lens().width, camera.lens().height);
    if (channels.width, channels.height) != (cw, ch) {
        return Err(LutError::Size(format!(
            "the channels are {}x{} pixels, the camera's image {cw}x{ch}",
            channels.width, channels.height
        )));
    }
    write_exr_codec(
        path,
        channels,
        camera,
        camera_toml,
        compression,
        ZipCodec::Hand,
        progress,
    )
}

/// [`write_exr_camera`] with ZIP blocks made by `codec` (a measurement
/// hook: `examples/zip_codecs.rs`).
#[doc(hidden)]
pub fn write_exr_codec(
    path: &Path,
    channels: &Channels,
    camera: &Camera,
    camera_toml: &str,
    compression: MapCompression,
    codec: ZipCodec,
    progress: &mut dyn FnMut(f64),
) -> Result<(), LutError> {
    let attributes = base_attributes(
        camera_toml,
        &resolved_text(camera, camera_toml)?,
        camera.frame_origin(),
    );
    write_atomic(path, |w| {
        encode(w, channels, attributes, compression, codec, progress)
            .map_err(|e| LutError::Io(format!("{}: {}", path.display(), exr_message(&e))))
    })
}

/// `shorefix.resolved` of `camera`, checked to read back to its very
/// configuration.
pub(crate) fn resolved_text(camera: &Camera, camera_toml: &str) -> Result<String, LutError> {
    let bad = |m: String| LutError::Attribute(format!("{ATTR_RESOLVED}: {m}"));
    let text = ResolvedCamera::from_camera(camera, camera_toml)
        .to_text()
        .map_err(bad)?;
    let back = ResolvedCamera::parse(&text).map_err(bad)?;
    if back.config != *camera.config() {
        return Err(bad("does not read back to the camera's numbers".into()));
    }
    Ok(text)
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
        vec![base_attributes(
            camera_toml,
            &resolved_text(camera, camera_toml)?,
            camera.frame_origin(),
        )],
    );
    let encoder = block_encoder(compression, &headers, 0, ZipCodec::Hand);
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

/// Encodes the map into `w` (any seekable writer): exr writes the header,
/// the offset table and the chunks; the blocks are made here on all cores
/// ([`write_blocks`], the same block pipeline for every compression), and
/// the pixel checksum goes into the header last ([`patch_checksums`]).
fn encode<W: Write + Seek>(
    mut w: W,
    channels: &Channels,
    attributes: LayerAttributes,
    compression: MapCompression,
    codec: ZipCodec,
    progress: &mut dyn FnMut(f64),
) -> Result<(), exr::error::Error> {
    let headers = map_headers(
        channels.width,
        channels.height,
        compression,
        channels.sigma.is_some(),
        vec![attributes],
    );
    let encoder = block_encoder(compression, &headers, 0, codec);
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

#[cfg(test)]
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
mod tests {
    use super::*;
    use std::io::SeekFrom;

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
                let attributes = base_attributes(
                    TOML,
                    &resolved_text(&camera, TOML).expect("resolved"),
                    camera.frame_origin(),
                );
                encode(
                    fail,
                    &ch,
                    attributes,
                    compression,
                    ZipCodec::Hand,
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
