//! The layered map writer: one part per water level, generated and written
//! one at a time into one set of buffers.

use std::path::Path;

use shorefix_core::Camera;

use super::atomic::write_atomic;
use super::blocks::{block_encoder, exr_message, lines_per_block, write_blocks, BlockEncoder};
use super::schema::{camera_at_height, level_headers, MapLevel};
use super::write::resolved_text;
use super::zip::ZipCodec;
use crate::integrity::{patch_checksums, Marking};
use crate::{Channels, LutError, MapCompression};

/// Writes a layered map: one part per water level in `levels` (strictly
/// increasing, finite), each part the seven channels of `camera` with its
/// surface at the level's `level_h` ([`camera_at_height`]), atomically like
/// [`crate::write_exr`]. Every part carries the usual `shorefix.version`,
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
    let resolved = resolved_text(camera, camera_toml)?;
    let headers = level_headers(
        camera_toml,
        &resolved,
        levels,
        &cameras,
        width,
        height,
        compression,
    );
    let encoders: Vec<Box<BlockEncoder>> = (0..levels.len())
        .map(|k| block_encoder(compression, &headers, k, ZipCodec::Hand))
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
