//! The seven f32 planes of a lookup map (`docs/map.md`).

use rayon::prelude::*;
use shorefix_core::Camera;

use crate::LutError;

/// One channel of a map, in file order (the index into [`Channels::data`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Channel {
    /// Geodetic latitude, degrees (f32 convenience).
    Lat = 0,
    /// Longitude, degrees in (−180, 180] (f32 convenience: ≤ 1.7 m steps).
    Lon = 1,
    /// East of the frame origin in its ENU, metres (precise channel).
    East = 2,
    /// North of the frame origin in its ENU, metres (precise channel).
    North = 3,
    /// Straight-line distance from the camera's projection centre, metres.
    Range = 4,
    /// The pixel's ground extent along the line of sight, metres.
    FootprintAlong = 5,
    /// The pixel's ground extent across the line of sight, metres.
    FootprintCross = 6,
}

impl Channel {
    /// All channels, in file order.
    pub const ALL: [Channel; 7] = [
        Channel::Lat,
        Channel::Lon,
        Channel::East,
        Channel::North,
        Channel::Range,
        Channel::FootprintAlong,
        Channel::FootprintCross,
    ];

    /// The channel's name in the EXR file.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Channel::Lat => "lat",
            Channel::Lon => "lon",
            Channel::East => "east",
            Channel::North => "north",
            Channel::Range => "range",
            Channel::FootprintAlong => "footprint_along",
            Channel::FootprintCross => "footprint_cross",
        }
    }

    /// The channel of an EXR channel name, if it is one of ours.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Channel> {
        Channel::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Index into [`Channels::data`].
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// One of the two optional uncertainty channels of a map
/// (`shorefix lut --uncertainty`): the 1σ error ellipse of the pixel's
/// surface point ([`shorefix_core::Camera::locate_with_uncertainty`]),
/// metres. Index into [`Channels::sigma`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SigmaChannel {
    /// 1σ along the line of sight, metres.
    Along = 0,
    /// 1σ across the line of sight, metres.
    Cross = 1,
}

impl SigmaChannel {
    /// Both, in index order.
    pub const ALL: [SigmaChannel; 2] = [SigmaChannel::Along, SigmaChannel::Cross];

    /// The channel's name in the EXR file.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            SigmaChannel::Along => "sigma_along",
            SigmaChannel::Cross => "sigma_cross",
        }
    }

    /// The channel of an EXR channel name, if it is one of these two.
    #[must_use]
    pub fn from_name(name: &str) -> Option<SigmaChannel> {
        SigmaChannel::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Index into [`Channels::sigma`].
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }
}

/// The channel buffers of a `width` × `height` map: `data[c][j · width + i]`
/// is channel `c` ([`Channel::index`]) at LUT pixel (i, j) = pixel centre
/// (u, v) = (i, j). NaN in every channel where the pixel has no intersection.
#[derive(Clone, Debug, PartialEq)]
pub struct Channels {
    /// Columns, pixels.
    pub width: u32,
    /// Rows, pixels.
    pub height: u32,
    /// The seven planes in [`Channel::ALL`] order, each `width · height` long.
    pub data: [Vec<f32>; 7],
    /// The optional uncertainty planes `sigma_along`, `sigma_cross`
    /// ([`SigmaChannel`] order, each `width · height` long, NaN where the
    /// seven channels are NaN); `None` for a map of the seven channels only.
    /// Filled by [`crate::generate_uncertainty_cpu`]; written by
    /// [`crate::write_exr`] when present and read back by [`crate::read_exr`].
    pub sigma: Option<[Vec<f32>; 2]>,
}

/// Summary of a generated map (for the CLI's summary line).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapStats {
    /// width × height.
    pub pixels: u64,
    /// Pixels with an intersection (non-NaN `range`).
    pub valid: u64,
    /// Smallest slant range over the valid pixels, metres (NaN when none).
    pub range_min_m: f32,
    /// Largest slant range over the valid pixels, metres (NaN when none).
    pub range_max_m: f32,
}

impl MapStats {
    /// valid / pixels, in [0, 1].
    #[must_use]
    pub fn valid_fraction(&self) -> f64 {
        if self.pixels == 0 {
            0.0
        } else {
            self.valid as f64 / self.pixels as f64
        }
    }
}

impl Channels {
    /// NaN-filled buffers for a `width` × `height` map. Errors when the pixel
    /// count does not fit in memory indices.
    pub fn new(width: u32, height: u32) -> Result<Self, LutError> {
        let n = pixel_count(width, height)?;
        Ok(Self {
            width,
            height,
            data: std::array::from_fn(|_| vec![f32::NAN; n]),
            sigma: None,
        })
    }

    /// NaN-filled buffers of the camera's image size.
    #[must_use]
    pub fn for_camera(camera: &Camera) -> Self {
        let lens = camera.lens();
        // A validated camera has width, height ≥ 1 and u32 × u32 fits in
        // usize on every 64-bit target; on a 32-bit target an absurd size
        // would abort in the allocator, as any Vec would.
        let n = lens.width as usize * lens.height as usize;
        Self {
            width: lens.width,
            height: lens.height,
            data: std::array::from_fn(|_| vec![f32::NAN; n]),
            sigma: None,
        }
    }

    /// width · height.
    #[must_use]
    pub fn len(&self) -> usize {
        self.width as usize * self.height as usize
    }

    /// True for a map with no pixels.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One channel's plane.
    #[must_use]
    pub fn channel(&self, c: Channel) -> &[f32] {
        &self.data[c.index()]
    }

    /// One uncertainty plane, when the map has them.
    #[must_use]
    pub fn sigma(&self, c: SigmaChannel) -> Option<&[f32]> {
        self.sigma.as_ref().map(|s| s[c.index()].as_slice())
    }

    /// Mutable views of the seven planes in [`Channel::ALL`] order — what a
    /// generator (CPU or GPU) fills.
    pub fn as_mut_slices(&mut self) -> [&mut [f32]; 7] {
        let [a, b, c, d, e, f, g] = &mut self.data;
        [a, b, c, d, e, f, g]
    }

    /// The seven values at LUT pixel (i, j), in [`Channel::ALL`] order; `None` outside the map.
    #[must_use]
    pub fn pixel(&self, i: u32, j: u32) -> Option<[f32; 7]> {
        if i >= self.width || j >= self.height {
            return None;
        }
        let k = j as usize * self.width as usize + i as usize;
        let mut out = [0.0; 7];
        for (o, plane) in out.iter_mut().zip(&self.data) {
            *o = *plane.get(k)?;
        }
        Some(out)
    }

    /// Checks that every plane holds width · height values.
    pub fn check_sizes(&self) -> Result<(), LutError> {
        let n = pixel_count(self.width, self.height)?;
        check_slices(&self.data.each_ref().map(|v| v.as_slice()), n)?;
        if let Some(sigma) = &self.sigma {
            for (c, s) in SigmaChannel::ALL.iter().zip(sigma) {
                if s.len() != n {
                    return Err(LutError::Size(format!(
                        "channel {}: buffer holds {} values, the map has {n} pixels",
                        c.name(),
                        s.len()
                    )));
                }
            }
        }
        Ok(())
    }

    /// Pixel count, valid count and the range extremes (all cores).
    #[must_use]
    pub fn stats(&self) -> MapStats {
        let range = self.channel(Channel::Range);
        let (valid, lo, hi) = range
            .par_chunks(1 << 16)
            .map(|chunk| {
                chunk.iter().filter(|r| !r.is_nan()).fold(
                    (0u64, f32::INFINITY, f32::NEG_INFINITY),
                    |(n, lo, hi), &r| (n + 1, lo.min(r), hi.max(r)),
                )
            })
            .reduce(
                || (0, f32::INFINITY, f32::NEG_INFINITY),
                |a, b| (a.0 + b.0, a.1.min(b.1), a.2.max(b.2)),
            );
        MapStats {
            pixels: self.len() as u64,
            valid,
            range_min_m: if valid > 0 { lo } else { f32::NAN },
            range_max_m: if valid > 0 { hi } else { f32::NAN },
        }
    }
}

/// width · height as usize, or an error naming the size.
pub(crate) fn pixel_count(width: u32, height: u32) -> Result<usize, LutError> {
    if width == 0 || height == 0 {
        return Err(LutError::Size(format!(
            "map size {width}x{height}: width and height must be at least 1"
        )));
    }
    let n = u64::from(width) * u64::from(height);
    if n > MAX_MAP_PIXELS {
        return Err(LutError::Size(format!(
            "camera.width: a {width} x {height} map has {n} pixels, more than a map may have \
             ({MAX_MAP_PIXELS}, 16384 x 16384)"
        )));
    }
    usize::try_from(n)
        .map_err(|_| LutError::Size(format!("map size {width}x{height} is too large")))
}

/// Most pixels a lookup map may have: 16384 × 16384. Its seven f32
/// channels are 7.5 GB in memory (the GPU backend and the uncompressed
/// files hold the whole map), 9.7 GB with the two uncertainty channels, so
/// every map made can be opened within the readers' decoded-size bound.
pub const MAX_MAP_PIXELS: u64 = 1 << 28;

/// Every slice holds exactly `n` values, else an error naming the channel.
pub(crate) fn check_slices(slices: &[&[f32]; 7], n: usize) -> Result<(), LutError> {
    for (c, s) in Channel::ALL.iter().zip(slices) {
        if s.len() != n {
            return Err(LutError::Size(format!(
                "channel {}: buffer holds {} values, the map has {n} pixels",
                c.name(),
                s.len()
            )));
        }
    }
    Ok(())
}
