//! The sampler: a map loaded once, interpolated at any sub-pixel.

use std::fmt;
use std::path::Path;

use rayon::prelude::*;
use shorefix_core::Camera;

use crate::surface_fit::{mad, Extent, SurfaceFit};
use crate::{
    Channel, Channels, LutError, MapCompression, MapHeader, MapLayer, MapLevel, SigmaChannel,
};

/// The five channels a sample interpolates, interleaved per pixel so that
/// the four neighbours of a sample are two short runs of memory:
/// east, north, range, footprint_along, footprint_cross.
type Cell = [f32; 5];

/// A map ready to sample: the precise channels of every pixel and the camera
/// that made it — one layer for a map of one surface height, one layer per
/// water level for a layered map. Owns everything (no borrowed
/// lifetimes), is `Send + Sync`, and is cheap to share between tracker
/// threads behind an `Arc`.
///
/// [`Lut::sample`] and [`Lut::sample_local`] sample the first (lowest)
/// layer — the only one of a single-part map; [`Lut::sample_at_level`]
/// interpolates between the two layers around a water level.
#[derive(Clone, Debug)]
pub struct Lut {
    width: u32,
    height: u32,
    /// The sampler's view of the columns and of the rows.
    axes: [Axis; 2],
    layers: Vec<LayerGrid>,
    /// [`has_fma`], asked once (and a size whose pixel indices are i32):
    /// whether [`Lut::sample`] and [`Lut::sample_local`] call their AVX2 +
    /// FMA build.
    #[cfg(target_arch = "x86_64")]
    fma: bool,
    /// The axes' limits as [`Lut::corners_avx2`] reads them, lanes (u, v):
    /// [`Axis::hi`] and [`Axis::last_cell`].
    #[cfg(target_arch = "x86_64")]
    limits: ([f64; 2], [i32; 2]),
}

/// One image axis of n pixels as the sampler walks it: the coordinates it
/// accepts, [−0.5, n − 0.5], and the cells [i, i + 1] it interpolates in
/// (i ≤ n − 2; one cell [0, 0] when n = 1), computed once.
#[derive(Clone, Copy, Debug)]
struct Axis {
    /// n − 0.5: the largest coordinate in the image.
    hi: f64,
    /// n − 2 (0 when n = 1): the first pixel of the last cell.
    last_cell: u32,
    /// The second pixel of a cell less the first, in the grid's pixels:
    /// `stride` (1 for columns, the width for rows), or 0 when n = 1.
    step: usize,
}

impl Axis {
    /// The axis of `n` pixels `stride` grid pixels apart.
    fn new(n: u32, stride: usize) -> Self {
        Axis {
            hi: f64::from(n) - 0.5,
            last_cell: n.saturating_sub(2),
            step: if n > 1 { stride } else { 0 },
        }
    }

    /// The first pixel of the cell around coordinate `x` and the weight of
    /// its second pixel; an error outside [−0.5, n − 0.5] (and for NaN or
    /// infinite `x`).
    #[inline(always)]
    fn cell(self, x: f64) -> Result<(usize, f64), SampleError> {
        if !(x >= -0.5 && x <= self.hi) {
            return Err(outside(x));
        }
        // x ≥ −0.5: truncation is floor for x ≥ 0 and gives 0 on [−0.5, 0),
        // which is floor clamped to the first cell; clamp to the last full
        // cell (no libm floor call on the hot path).
        let i0 = (x.max(0.0) as u32).min(self.last_cell);
        Ok((i0 as usize, x - f64::from(i0)))
    }
}

/// Why coordinate `x` is not in the image.
#[cold]
fn outside(x: f64) -> SampleError {
    if x.is_finite() {
        SampleError::OutsideImage
    } else {
        SampleError::NotFinite
    }
}

/// One layer: its interleaved cells, header (camera at the layer's level)
/// and level.
#[derive(Clone, Debug)]
struct LayerGrid {
    grid: Vec<Cell>,
    header: MapHeader,
    level: MapLevel,
    /// `sigma_along`, `sigma_cross` as stored, when the map has them.
    sigma: Option<[Vec<f32>; 2]>,
    /// The fitted surface over the valid pixels' east/north box, when it
    /// passed its check ([`SurfaceFit`]).
    fit: Option<SurfaceFit>,
}

impl LayerGrid {
    /// The geodetic position of (east, north) on this layer's surface: the
    /// checked fit inside its box, else [`Camera::surface_point`].
    #[inline(always)]
    fn surface_point<const FMA: bool>(
        &self,
        east_m: f64,
        north_m: f64,
    ) -> Option<shorefix_core::Geodetic> {
        if let Some(fit) = &self.fit {
            if let Some(g) = fit.eval::<FMA>(east_m, north_m) {
                return Some(g);
            }
        }
        self.solve_surface_point(east_m, north_m)
    }

    /// [`LayerGrid::surface_point::<true>`] for the AVX2 + FMA build: the fit
    /// in four-wide registers ([`SurfaceFit::eval_avx2`], the same bits).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn surface_point_avx2(&self, east_m: f64, north_m: f64) -> Option<shorefix_core::Geodetic> {
        if let Some(fit) = &self.fit {
            if let Some(g) = fit.eval_avx2(east_m, north_m) {
                return Some(g);
            }
        }
        self.solve_surface_point(east_m, north_m)
    }

    /// [`Camera::surface_point`] itself, out of the fast path.
    #[cold]
    #[inline(never)]
    fn solve_surface_point(&self, east_m: f64, north_m: f64) -> Option<shorefix_core::Geodetic> {
        self.header.camera.surface_point(east_m, north_m)
    }
}

/// The fit of `camera`'s surface over the east/north box of the valid cells.
/// Makes `layer` into the sampler's grid and appends it to `out`: of the
/// first layer's size, its level above the previous one's.
fn push_layer(out: &mut Vec<LayerGrid>, layer: MapLayer) -> Result<(), LutError> {
    let MapLayer {
        mut channels,
        header,
        level,
    } = layer;
    let level = level.unwrap_or(MapLevel {
        level: header.camera.surface_height(),
        level_h: header.camera.surface_height(),
    });
    if let Some(first) = out.first() {
        let lens = first.header.camera.lens();
        let (width, height) = (lens.width, lens.height);
        if (channels.width, channels.height) != (width, height) {
            return Err(LutError::Size(format!(
                "layer {} is {}x{} pixels, layer 0 is {width}x{height}",
                out.len(),
                channels.width,
                channels.height
            )));
        }
    }
    if let Some(prev) = out.last() {
        if !(level.level > prev.level.level) {
            return Err(LutError::Attribute(format!(
                "layer {}: level {} does not increase from {}",
                out.len(),
                level.level,
                prev.level.level
            )));
        }
    }
    channels.check_sizes()?;
    let sigma = channels.sigma.take();
    let grid = interleave(channels, &header)?;
    let fit = fit_surface(&header.camera, &grid);
    out.push(LayerGrid {
        grid,
        header,
        level,
        sigma,
        fit,
    });
    Ok(())
}

fn fit_surface(camera: &Camera, grid: &[Cell]) -> Option<SurfaceFit> {
    let (e, n) = grid
        .par_chunks(1 << 16)
        .map(|chunk| {
            chunk
                .iter()
                .filter(|c| !c[0].is_nan())
                .fold(Extent::EMPTY, |b, c| {
                    b.with(f64::from(c[0]), f64::from(c[1]))
                })
        })
        .reduce(|| Extent::EMPTY, Extent::union)
        .bounds()?;
    SurfaceFit::new(camera, e, n)
}

/// Why [`Lut::sample_at_level`] has no sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LevelSampleError {
    /// The level is NaN or infinite.
    LevelNotFinite,
    /// The level is outside [lowest, highest] layer level: a layered map is
    /// never extrapolated (nor clamped: a tracker must know that its tide is
    /// outside the map).
    LevelOutOfRange {
        /// The level asked for.
        level: f64,
        /// The lowest layer's level.
        lowest: f64,
        /// The highest layer's level.
        highest: f64,
    },
    /// The sub-pixel has no sample in a layer that carries weight (see
    /// [`SampleError`]); a pixel valid in one bracketing layer and not in
    /// the other is [`SampleError::NoIntersection`].
    Sample(SampleError),
}

impl LevelSampleError {
    /// A short status word, in the style of the command line's statuses:
    /// `not_finite` (the level), `level_out_of_range`, else the sample's
    /// status ([`SampleError::status`]).
    #[must_use]
    pub const fn status(self) -> &'static str {
        match self {
            LevelSampleError::LevelNotFinite => "not_finite",
            LevelSampleError::LevelOutOfRange { .. } => "level_out_of_range",
            LevelSampleError::Sample(e) => e.status(),
        }
    }
}

impl fmt::Display for LevelSampleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LevelSampleError::LevelNotFinite => {
                f.write_str("the water level is not a finite number")
            }
            LevelSampleError::LevelOutOfRange {
                level,
                lowest,
                highest,
            } => write!(
                f,
                "water level {level} m is outside the map's layers ({lowest} … {highest} m)"
            ),
            LevelSampleError::Sample(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for LevelSampleError {}

impl From<SampleError> for LevelSampleError {
    fn from(e: SampleError) -> Self {
        LevelSampleError::Sample(e)
    }
}

/// An interpolated sample at a sub-pixel (u, v) with the f64 position
/// rebuilt on the surface from the f32 east/north and the map's origin
/// (readers get f64 latitude/longitude back, not the f32 `lat`/`lon`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Geodetic latitude, degrees (f64, from east/north).
    pub lat_deg: f64,
    /// Longitude, degrees in (−180, 180] (f64, from east/north).
    pub lon_deg: f64,
    /// Ellipsoidal height of the surface point, metres.
    pub h_m: f64,
    /// East of the frame origin, metres (interpolated).
    pub east_m: f64,
    /// North of the frame origin, metres (interpolated).
    pub north_m: f64,
    /// Slant range from the camera, metres (interpolated).
    pub range_m: f64,
    /// Ground extent of one pixel along the line of sight, metres (interpolated).
    pub footprint_along_m: f64,
    /// Ground extent of one pixel across the line of sight, metres (interpolated).
    pub footprint_cross_m: f64,
}

impl Sample {
    /// A local sample placed at geodetic position `g`.
    fn at(g: shorefix_core::Geodetic, l: LocalSample) -> Self {
        Self {
            lat_deg: g.lat_deg,
            lon_deg: g.lon_deg,
            h_m: g.h_m,
            east_m: l.east_m,
            north_m: l.north_m,
            range_m: l.range_m,
            footprint_along_m: l.footprint_along_m,
            footprint_cross_m: l.footprint_cross_m,
        }
    }
}

/// [`Sample`] without the geodetic position: the interpolation alone, for
/// callers that work in the map's ENU frame (the fast path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalSample {
    /// East of the frame origin, metres.
    pub east_m: f64,
    /// North of the frame origin, metres.
    pub north_m: f64,
    /// Slant range from the camera, metres.
    pub range_m: f64,
    /// Ground extent of one pixel along the line of sight, metres.
    pub footprint_along_m: f64,
    /// Ground extent of one pixel across the line of sight, metres.
    pub footprint_cross_m: f64,
}

/// Why a sub-pixel has no sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SampleError {
    /// u or v is NaN or infinite.
    NotFinite,
    /// (u, v) is outside the image: u outside [−0.5, width − 0.5] or v
    /// outside [−0.5, height − 0.5].
    OutsideImage,
    /// A map pixel that carries weight in the interpolation has no
    /// intersection: the sub-pixel is at or above the horizon, or within one
    /// pixel of it.
    NoIntersection,
    /// The interpolated east/north has no surface point (cannot happen for a
    /// map made by shorefix; guards against hand-edited files).
    NoSurfacePoint,
}

impl SampleError {
    /// A short status word, in the style of the command line's statuses.
    #[must_use]
    pub const fn status(self) -> &'static str {
        match self {
            SampleError::NotFinite => "not_finite",
            SampleError::OutsideImage => "outside_image",
            SampleError::NoIntersection => "no_intersection",
            SampleError::NoSurfacePoint => "no_convergence",
        }
    }
}

impl fmt::Display for SampleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SampleError::NotFinite => "u or v is not a finite number",
            SampleError::OutsideImage => "(u, v) is outside the image",
            SampleError::NoIntersection => {
                "no intersection: a neighbouring map pixel is at or above the horizon"
            }
            SampleError::NoSurfacePoint => "the interpolated east/north has no surface point",
        })
    }
}

impl std::error::Error for SampleError {}

impl Lut {
    /// Opens and validates a map file, single-part or layered (see
    /// [`crate::read_exr`] and [`crate::read_exr_layers`] for every check).
    ///
    /// The parts are read one at a time, each turned into the sampler's grid
    /// before the next is decoded: the memory held is 20 bytes per pixel per
    /// level plus one part's planes while it is read.
    pub fn open(path: impl AsRef<Path>) -> Result<Self, LutError> {
        Self::open_from(crate::read::MapBytes::Path(path.as_ref()))
    }

    /// [`Lut::open`] of a whole map file held in memory (every check the
    /// same; messages name "map in memory").
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, LutError> {
        Self::open_from(crate::read::MapBytes::Bytes(bytes))
    }

    fn open_from(src: crate::read::MapBytes<'_>) -> Result<Self, LutError> {
        let mut grids = Vec::new();
        crate::read::for_each_layer(src, &mut |layer| push_layer(&mut grids, layer))?;
        Self::from_grids(grids)
    }

    /// A sampler over maps held in memory: `camera_toml` is the camera file
    /// the map was made from (validated here; its size must be the map's).
    pub fn new(channels: Channels, camera_toml: &str) -> Result<Self, LutError> {
        let camera = shorefix_config::load_str(camera_toml)
            .map_err(|e| LutError::Camera(format!("camera: {e}")))?;
        let header = MapHeader {
            version: shorefix_core::VERSION.to_owned(),
            camera_toml: camera_toml.to_owned(),
            origin: camera.frame_origin(),
            compression: MapCompression::default(),
            format: crate::MAP_FORMAT,
            resolved: Some(crate::ResolvedCamera::from_camera(&camera, camera_toml)),
            camera,
        };
        Self::from_layers(vec![MapLayer {
            channels,
            header,
            level: None,
        }])
    }

    /// A sampler over the layers of a map (as [`crate::read_exr_layers`] returns
    /// them): one or more, all of one size, levels strictly increasing.
    pub fn from_layers(layers: Vec<MapLayer>) -> Result<Self, LutError> {
        let mut out: Vec<LayerGrid> = Vec::with_capacity(layers.len());
        for layer in layers {
            push_layer(&mut out, layer)?;
        }
        Self::from_grids(out)
    }

    /// The sampler over layers already made into grids ([`push_layer`]).
    fn from_grids(out: Vec<LayerGrid>) -> Result<Self, LutError> {
        let Some(first) = out.first() else {
            return Err(LutError::Size("a map needs at least one layer".into()));
        };
        let lens = first.header.camera.lens();
        let (width, height) = (lens.width, lens.height);
        Ok(Self {
            width,
            height,
            axes: [Axis::new(width, 1), Axis::new(height, width as usize)],
            layers: out,
            // The AVX2 build's cell indices are i32 (a map read from a file
            // always fits: OpenEXR sizes are i32).
            #[cfg(target_arch = "x86_64")]
            fma: has_fma() && i32::try_from(width.max(height)).is_ok(),
            #[cfg(target_arch = "x86_64")]
            limits: (
                [f64::from(width) - 0.5, f64::from(height) - 0.5],
                [width, height].map(|n| i32::try_from(n.saturating_sub(2)).unwrap_or(0)),
            ),
        })
    }

    /// Columns, pixels.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Rows, pixels.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The validated header of the first (lowest) layer: version, camera
    /// text, origin, compression.
    #[must_use]
    pub fn header(&self) -> &MapHeader {
        &self.layers[0].header
    }
    /// The camera of the first layer (built from `shorefix.resolved`, or
    /// from `shorefix.camera` in a map of format 1; with the surface at the
    /// layer's level for a layered map).
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.layers[0].header.camera
    }
    /// The layers' levels, increasing. A single-part map without level
    /// attributes has one: its camera's ellipsoidal surface height (as both
    /// `level` and `level_h`).
    #[must_use]
    pub fn levels(&self) -> Vec<MapLevel> {
        self.layers.iter().map(|l| l.level).collect()
    }
    /// The header of layer `k` (levels increasing), if there is one.
    #[must_use]
    pub fn layer_header(&self, k: usize) -> Option<&MapHeader> {
        self.layers.get(k).map(|l| &l.header)
    }

    /// The stored value of one channel at LUT pixel (i, j) (pixel centre
    /// (u, v) = (i, j)), for the five channels the sampler keeps; `None`
    /// outside the map or for `lat`/`lon` (rebuild those with [`Lut::sample`]).
    #[must_use]
    pub fn stored(&self, c: Channel, i: u32, j: u32) -> Option<f32> {
        if i >= self.width || j >= self.height {
            return None;
        }
        let cell = self.layers[0]
            .grid
            .get(j as usize * self.width as usize + i as usize)?;
        match c {
            Channel::Lat | Channel::Lon => None,
            other => cell.get(other.index() - 2).copied(),
        }
    }

    /// True when the map carries the uncertainty channels (`sigma_along`,
    /// `sigma_cross`; `shorefix lut --uncertainty`).
    #[must_use]
    pub fn has_uncertainty(&self) -> bool {
        self.layers[0].sigma.is_some()
    }

    /// The stored uncertainty value (1σ, metres; NaN where the map has no
    /// water) at LUT pixel (i, j); `None` outside the map or when the map
    /// has no uncertainty channels.
    #[must_use]
    pub fn stored_sigma(&self, c: SigmaChannel, i: u32, j: u32) -> Option<f32> {
        if i >= self.width || j >= self.height {
            return None;
        }
        let plane = &self.layers[0].sigma.as_ref()?[c.index()];
        plane
            .get(j as usize * self.width as usize + i as usize)
            .copied()
    }

    /// Bilinear interpolation of east, north, range and the footprints at
    /// sub-pixel (u, v) (u right, v down, pixel centres at integers).
    ///
    /// The cell is the pair of columns ⌊u⌋, ⌊u⌋ + 1 clamped to the image (and
    /// the same for rows), so in the outer half-pixel border the nearest cell
    /// is extrapolated linearly. A sample is valid when every map pixel that
    /// carries weight is valid; if any of them is NaN the answer is
    /// [`SampleError::NoIntersection`]. Within a pixel of the horizon the
    /// range grows without bound from row to row, so averaging over the
    /// valid neighbours only would return a point up to kilometres short of
    /// the truth dressed as a good fix: a tracker is better told "at the
    /// horizon". At a pixel centre only that pixel carries weight, so every
    /// valid map pixel samples to its stored values exactly.
    #[inline(always)]
    pub fn sample_local(&self, u: f64, v: f64) -> Result<LocalSample, SampleError> {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is `has_fma()`: the CPU has AVX2 and FMA.
            return unsafe { self.sample_local_fma(u, v) };
        }
        self.sample_local_portable(u, v)
    }

    /// [`Lut::sample_local`] in the portable build (one call below the
    /// dispatch, as the AVX2 build is).
    #[inline(never)]
    fn sample_local_portable(&self, u: f64, v: f64) -> Result<LocalSample, SampleError> {
        self.sample_layer::<NATIVE_FMA>(0, u, v)
    }

    /// [`Lut::sample_local`] compiled for AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn sample_local_fma(&self, u: f64, v: f64) -> Result<LocalSample, SampleError> {
        let (cells, tu, tv) = self.corners_avx2(u, v)?;
        bilinear_avx2(cells, tu, tv)
    }

    /// [`Lut::sample_local`] in layer `layer` (< the layer count), with
    /// fused multiply–adds when `FMA` (see [`has_fma`]).
    #[inline(always)]
    fn sample_layer<const FMA: bool>(
        &self,
        layer: usize,
        u: f64,
        v: f64,
    ) -> Result<LocalSample, SampleError> {
        let (cells, tu, tv) = self.corners(layer, u, v)?;
        bilinear::<FMA>(cells, tu, tv)
    }

    /// The four map pixels of layer `layer` around sub-pixel (u, v) — (⌊u⌋,
    /// ⌊v⌋), the next column, the next row, both — and the weights of the
    /// second column and the second row (see [`Lut::sample_local`]).
    #[inline(always)]
    fn corners(&self, layer: usize, u: f64, v: f64) -> Result<([&Cell; 4], f64, f64), SampleError> {
        let Some(grid) = self.layers.get(layer).map(|l| &l.grid) else {
            return Err(SampleError::OutsideImage);
        };
        let [cols, rows] = self.axes;
        let (i0, tu) = cols.cell(u)?;
        let (j0, tv) = rows.cell(v)?;
        let cells = self.cell_at(grid, j0 * self.width as usize + i0)?;
        Ok((cells, tu, tv))
    }

    /// The four pixels of the cell whose first pixel is `grid[k0]`.
    #[inline(always)]
    fn cell_at<'a>(&self, grid: &'a [Cell], k0: usize) -> Result<[&'a Cell; 4], SampleError> {
        // The cell's two rows of two pixels: k0, k0 + du and k1 = k0 + dv,
        // k1 + du; k1 + du is the largest (du, dv ≥ 0) and at most w h − 1
        // by the axes' construction (checked anyway).
        let [cols, rows] = self.axes;
        let (du, dv) = (cols.step, rows.step);
        let k1 = k0 + dv;
        if k1 + du >= grid.len() {
            return Err(SampleError::OutsideImage);
        }
        // SAFETY: k0 ≤ k0 + du ≤ k1 + du and k1 ≤ k1 + du < grid.len(),
        // checked just above (no sum overflows: all are below the length).
        Ok(unsafe {
            [
                grid.get_unchecked(k0),
                grid.get_unchecked(k0 + du),
                grid.get_unchecked(k1),
                grid.get_unchecked(k1 + du),
            ]
        })
    }

    /// [`Lut::sample_local`] plus the f64 geodetic position of the
    /// interpolated east/north on the camera's water surface
    /// ([`Camera::surface_point`]): exact for the stored f32 east/north, so
    /// at a pixel centre within the f32 quantisation of east/north of
    /// [`Camera::locate`] (≤ 0.7 mm horizontally out to 16 km; see the crate
    /// docs).
    ///
    /// The position comes from a polynomial fit of `surface_point` over the
    /// map's east/north box, made and checked against `surface_point` to
    /// 0.1 mm when the map is opened ([`Lut::surface_fit_error_m`]): two
    /// dozen multiply–adds instead of a Newton solve. Where the fit was
    /// refused, or outside its box, `surface_point` itself.
    ///
    /// On an x86-64 CPU with AVX2 and FMA (checked once, at open) this, like
    /// [`Lut::sample_local`], runs a build for them: fused multiply–adds, u
    /// and v side by side in one register, the four pixels' first four
    /// channels and the fit's polynomial four-wide (intrinsics;
    /// `corners_avx2`, `bilinear_avx2`, `SurfaceFit::eval_avx2`).
    /// It is the portable code with fused multiply–adds bit for bit (a unit
    /// test compares them on every kind of map and point); a build without
    /// FMA differs in the last bits (one rounding more per product and sum;
    /// still exact at a pixel centre for the interpolated channels).
    #[inline(always)]
    pub fn sample(&self, u: f64, v: f64) -> Result<Sample, SampleError> {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: `fma` is `has_fma()`: the CPU has AVX2 and FMA.
            return unsafe { self.sample_fma(u, v) };
        }
        self.sample_portable(u, v)
    }

    /// [`Lut::sample`] in the portable build.
    #[inline(never)]
    fn sample_portable(&self, u: f64, v: f64) -> Result<Sample, SampleError> {
        self.sample_with::<NATIVE_FMA>(u, v)
    }

    /// Why (u, v) is not in the image, as [`Lut::corners`] says it: u first.
    #[cold]
    #[inline(never)]
    fn outside(&self, u: f64, v: f64) -> SampleError {
        let [cols, rows] = self.axes;
        match cols.cell(u).and(rows.cell(v)) {
            Err(e) => e,
            Ok(_) => SampleError::OutsideImage,
        }
    }

    /// [`Lut::corners`] of layer 0 with u and v side by side in one register
    /// ([`Lut::limits`]): one test of both ranges, and both cell indices by
    /// one truncating conversion and one integer minimum — a shorter chain
    /// from (u, v) to the loads. The same cells, weights and errors as
    /// `corners` (checked by `the_avx2_build_is_the_fused_portable_build`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    #[inline]
    fn corners_avx2(&self, u: f64, v: f64) -> Result<([&Cell; 4], f64, f64), SampleError> {
        use std::arch::x86_64::{
            _mm_and_pd, _mm_cmpge_pd, _mm_cmple_pd, _mm_cvtepi32_pd, _mm_cvtsd_f64,
            _mm_cvtsi128_si32, _mm_cvttpd_epi32, _mm_extract_epi32, _mm_min_epi32, _mm_movemask_pd,
            _mm_set1_pd, _mm_set_epi32, _mm_set_pd, _mm_sub_pd, _mm_unpackhi_pd,
        };
        let ([hi_u, hi_v], [last_u, last_v]) = self.limits;
        let uv = _mm_set_pd(v, u);
        let inside = _mm_and_pd(
            _mm_cmpge_pd(uv, _mm_set1_pd(-0.5)),
            _mm_cmple_pd(uv, _mm_set_pd(hi_v, hi_u)),
        );
        let Some(grid) = self.layers.first().map(|l| &l.grid) else {
            return Err(SampleError::OutsideImage);
        };
        if _mm_movemask_pd(inside) != 0b11 {
            return Err(self.outside(u, v));
        }
        // On [−0.5, n − 0.5] truncation is ⌊x⌋ for x ≥ 0 and 0 below: the
        // cell's first pixel, clamped to the last cell (integers below
        // 2^31: the map's size is an i32 in its file).
        let first = _mm_min_epi32(_mm_cvttpd_epi32(uv), _mm_set_epi32(0, 0, last_v, last_u));
        let t = _mm_sub_pd(uv, _mm_cvtepi32_pd(first));
        let (tu, tv) = (_mm_cvtsd_f64(t), _mm_cvtsd_f64(_mm_unpackhi_pd(t, t)));
        let (i0, j0) = (
            _mm_cvtsi128_si32(first) as u32 as usize,
            _mm_extract_epi32::<1>(first) as u32 as usize,
        );
        let cells = self.cell_at(grid, j0 * self.width as usize + i0)?;
        Ok((cells, tu, tv))
    }

    /// [`Lut::sample`] compiled for AVX2 and FMA, the interpolation and the
    /// fit in four-wide registers ([`bilinear_avx2`],
    /// [`SurfaceFit::eval_avx2`]; the same bits as `sample_with::<true>`).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn sample_fma(&self, u: f64, v: f64) -> Result<Sample, SampleError> {
        let (cells, tu, tv) = self.corners_avx2(u, v)?;
        let l = bilinear_avx2(cells, tu, tv)?;
        let Some(layer) = self.layers.first() else {
            return Err(SampleError::OutsideImage);
        };
        let g = layer
            .surface_point_avx2(l.east_m, l.north_m)
            .ok_or(SampleError::NoSurfacePoint)?;
        Ok(Sample::at(g, l))
    }

    /// [`Lut::sample`], with fused multiply–adds when `FMA`.
    #[inline(always)]
    fn sample_with<const FMA: bool>(&self, u: f64, v: f64) -> Result<Sample, SampleError> {
        let l = self.sample_layer::<FMA>(0, u, v)?;
        let Some(layer) = self.layers.first() else {
            return Err(SampleError::OutsideImage);
        };
        let g = layer
            .surface_point::<FMA>(l.east_m, l.north_m)
            .ok_or(SampleError::NoSurfacePoint)?;
        Ok(Sample::at(g, l))
    }

    /// The largest disagreement (metres, position and height) between the
    /// fitted surface of layer `layer` and [`Camera::surface_point`] found by
    /// the check made when the map was opened; `None` when that layer's
    /// samples call `surface_point` (the fit was refused) or there is no
    /// such layer.
    pub fn surface_fit_error_m(&self, layer: usize) -> Option<f64> {
        self.layers
            .get(layer)?
            .fit
            .as_ref()
            .map(SurfaceFit::checked_error_m)
    }

    /// The layers around `level` (in the convention of `shorefix.level`) and
    /// the weight of the upper one: (k, k, 0) at a layer's own level.
    #[inline]
    fn bracket(&self, level: f64) -> Result<(usize, usize, f64), LevelSampleError> {
        if !level.is_finite() {
            return Err(LevelSampleError::LevelNotFinite);
        }
        let (Some(lo), Some(hi)) = (self.layers.first(), self.layers.last()) else {
            return Err(LevelSampleError::Sample(SampleError::OutsideImage));
        };
        let (lowest, highest) = (lo.level.level, hi.level.level);
        if !(lowest..=highest).contains(&level) {
            return Err(LevelSampleError::LevelOutOfRange {
                level,
                lowest,
                highest,
            });
        }
        // The first layer at or above the level: k < n since level ≤ highest.
        let k = self.layers.partition_point(|l| l.level.level < level);
        let b = &self.layers[k].level;
        if b.level == level || k == 0 {
            return Ok((k, k, 0.0));
        }
        let a = &self.layers[k - 1].level;
        Ok((k - 1, k, (level - a.level) / (b.level - a.level)))
    }

    /// East, north, range and footprints at sub-pixel (u, v) and water level
    /// `level` (metres, in the convention of the map's `shorefix.level`: the
    /// one `shorefix lut --water-levels` was given): bilinear in each of the
    /// two layers around the level ([`Lut::sample_local`]), then between
    /// them along the pixel's ray. Two bilinear lookups and a square root
    /// (one lookup at a layer's own level).
    ///
    /// Between the layers: plain linear interpolation in the level is not
    /// enough next to the horizon, where a grazing ray's crossing runs away
    /// from the camera as the water rises or falls (at full size, linear
    /// misses the bundled Gdynia camera's last rows below the horizon by
    /// 1.08 % of the footprint for layers 0.5 m apart). So the interpolation
    /// follows the ray: the height of the ray above the ellipsoid at slant
    /// range s is, to second order, z(s) = H − a s + b s² (H the camera's
    /// height; a the sine of the ray's depression; b the curvature of the
    /// earth less refraction along the ray). The two layers' (range, level)
    /// pairs fix a and b for this pixel; the range at the asked level is the
    /// nearer root of z(s) = h, and east, north and the footprints are
    /// interpolated linearly in that range (a ray's east/north are linear in
    /// the distance along it). Where the fit is degenerate (equal ranges, no
    /// real root) it falls back to linear in the level. Measured against maps
    /// made directly at the level: see `tests/levels.rs` and BENCHMARKS.md
    /// (the tide-layer section).
    ///
    /// A level outside the layers is [`LevelSampleError::LevelOutOfRange`]
    /// (never clamped); a pixel that has no intersection in a layer carrying
    /// weight is [`SampleError::NoIntersection`].
    #[inline]
    pub fn sample_local_at_level(
        &self,
        u: f64,
        v: f64,
        level: f64,
    ) -> Result<LocalSample, LevelSampleError> {
        self.interpolate(u, v, level).map(|(l, ..)| l)
    }

    /// The interpolated sample, the two layers, the weight of the upper one
    /// along the ray and its weight in the level.
    #[inline]
    fn interpolate(
        &self,
        u: f64,
        v: f64,
        level: f64,
    ) -> Result<(LocalSample, usize, usize, f64, f64), LevelSampleError> {
        let (a, b, t) = self.bracket(level)?;
        let sa = self.sample_layer::<NATIVE_FMA>(a, u, v)?;
        if t == 0.0 {
            return Ok((sa, a, b, 0.0, 0.0));
        }
        let sb = self.sample_layer::<NATIVE_FMA>(b, u, v)?;
        let (ha, hb) = (self.layers[a].level.level_h, self.layers[b].level.level_h);
        let h = ha + t * (hb - ha);
        let w = along_ray(
            self.camera().config().pose.camera.h_m,
            (sa.range_m, ha),
            (sb.range_m, hb),
            h,
        )
        .unwrap_or(t);
        let mix = |x: f64, y: f64| x + w * (y - x);
        Ok((
            LocalSample {
                east_m: mix(sa.east_m, sb.east_m),
                north_m: mix(sa.north_m, sb.north_m),
                range_m: mix(sa.range_m, sb.range_m),
                footprint_along_m: mix(sa.footprint_along_m, sb.footprint_along_m),
                footprint_cross_m: mix(sa.footprint_cross_m, sb.footprint_cross_m),
            },
            a,
            b,
            w,
            t,
        ))
    }

    /// [`Lut::sample_local_at_level`] plus the f64 geodetic position: the
    /// interpolated east/north's surface point in each of the two layers'
    /// cameras ([`Camera::surface_point`]; all layers share the frame's
    /// east/north axes, their origins differ only in height), latitude and
    /// longitude blended with the same weight as east/north, `h_m` the
    /// level's ellipsoidal height.
    pub fn sample_at_level(&self, u: f64, v: f64, level: f64) -> Result<Sample, LevelSampleError> {
        let (l, a, b, w, t) = self.interpolate(u, v, level)?;
        let point = |k: usize| {
            self.layers[k]
                .surface_point::<NATIVE_FMA>(l.east_m, l.north_m)
                .ok_or(LevelSampleError::Sample(SampleError::NoSurfacePoint))
        };
        let mut g = point(a)?;
        if t != 0.0 {
            let gb = point(b)?;
            // Longitude difference wrapped into (−180, 180].
            let mut dlon = gb.lon_deg - g.lon_deg;
            if dlon > 180.0 {
                dlon -= 360.0;
            } else if dlon <= -180.0 {
                dlon += 360.0;
            }
            g.lat_deg += w * (gb.lat_deg - g.lat_deg);
            g.lon_deg += w * dlon;
            g.h_m += t * (gb.h_m - g.h_m);
        }
        Ok(Sample::at(g, l))
    }
}

/// The weight of the upper layer at ellipsoidal level `h` along a ray from a
/// camera at height `cam_h`, given the ray's slant range at the two layers,
/// `(s0, h0)` and `(s1, h1)`: fits z(s) = H − a s + b s² through both and
/// takes the nearer root of z(s) = h (see [`Lut::sample_local_at_level`]).
/// `None` where the fit is degenerate.
#[inline]
fn along_ray(cam_h: f64, (s0, h0): (f64, f64), (s1, h1): (f64, f64), h: f64) -> Option<f64> {
    let (d0, d1, d) = (cam_h - h0, cam_h - h1, cam_h - h);
    // a s − b s² = H − z, at both layers.
    let det = s0 * s1 * (s1 - s0);
    if !(det.abs() > 0.0) {
        return None;
    }
    let a = (d0 * s1 * s1 - d1 * s0 * s0) / det;
    let b = (d0 * s1 - d1 * s0) / det;
    let disc = a * a - 4.0 * b * d;
    if !(disc >= 0.0) {
        return None;
    }
    // b s² − a s + d = 0, nearer root in the cancellation-free form.
    let s = 2.0 * d / (a + disc.sqrt());
    let w = (s - s0) / (s1 - s0);
    (w.is_finite() && (0.0..=1.0).contains(&w)).then_some(w)
}

/// Whether this CPU runs the sampler's AVX2 + FMA build (asked once per
/// [`Lut`], kept in [`Lut::fma`]).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn has_fma() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// Whether the build itself may fuse multiply–adds (the target has the
/// instruction whatever the CPU: aarch64, or x86-64 built for FMA).
const NATIVE_FMA: bool = cfg!(any(target_arch = "aarch64", target_feature = "fma"));

/// a + t (b − a) for two f32 map values, in f64 (the difference is exact).
#[inline(always)]
fn lerp<const FMA: bool>(a: f32, b: f32, t: f64) -> f64 {
    let (a, b) = (f64::from(a), f64::from(b));
    mad::<FMA>(t, b - a, a)
}

/// The bilinear interpolation of four cells (c00, c01 along u, then c10,
/// c11) at weights (tu, tv): two lerps along u and one along v per channel,
/// exact at a pixel centre (c + 0 · (c′ − c) = c, fused or not, and the f32
/// differences are exact in f64). Plain loops over the channels, no
/// closures, for the AVX2 build to keep them in registers.
///
/// The generator writes NaN into every channel together, so east stands
/// for all five; a NaN among the four easts makes the interpolated east NaN
/// whatever its weight (NaN · 0 is NaN), and finite ones never do: one test
/// after the arithmetic, then [`sample_near_nan`] for the careful answer.
#[inline(always)]
fn bilinear<const FMA: bool>(
    cells: [&Cell; 4],
    tu: f64,
    tv: f64,
) -> Result<LocalSample, SampleError> {
    let [c00, c01, c10, c11] = cells;
    let mut x = [0.0f64; 5];
    for (k, x) in x.iter_mut().enumerate() {
        let top = lerp::<FMA>(c00[k], c01[k], tu);
        let bottom = lerp::<FMA>(c10[k], c11[k], tu);
        *x = mad::<FMA>(tv, bottom - top, top);
    }
    if x[0].is_nan() {
        return sample_near_nan(c00, c01, c10, c11, tu, tv);
    }
    let [east_m, north_m, range_m, footprint_along_m, footprint_cross_m] = x;
    Ok(LocalSample {
        east_m,
        north_m,
        range_m,
        footprint_along_m,
        footprint_cross_m,
    })
}

/// [`bilinear::<true>`] with channels 0–3 in one four-wide register each
/// step (the fifth as `bilinear` does it): the same fused multiply–adds
/// in the same order, so the same bits (checked by
/// `the_avx2_build_is_the_fused_portable_build`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
fn bilinear_avx2(cells: [&Cell; 4], tu: f64, tv: f64) -> Result<LocalSample, SampleError> {
    use std::arch::x86_64::{
        __m256d, _mm256_cmp_pd, _mm256_cvtps_pd, _mm256_fmadd_pd, _mm256_movemask_pd,
        _mm256_set1_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm_loadu_ps, _CMP_UNORD_Q,
    };
    let [c00, c01, c10, c11] = cells;
    // Channels 0–3 of a cell in f64 (a macro, not a closure: the loads stay
    // in this function's AVX build).
    macro_rules! head {
        ($c:expr) => {{
            let cell: &Cell = $c;
            // SAFETY: the pointer is to five f32; four are read, unaligned.
            let v: __m256d = _mm256_cvtps_pd(unsafe { _mm_loadu_ps(cell.as_ptr()) });
            v
        }};
    }
    let (a, b, c, d) = (head!(c00), head!(c01), head!(c10), head!(c11));
    let (vu, vv) = (_mm256_set1_pd(tu), _mm256_set1_pd(tv));
    let top = _mm256_fmadd_pd(vu, _mm256_sub_pd(b, a), a);
    let bottom = _mm256_fmadd_pd(vu, _mm256_sub_pd(d, c), c);
    let head = _mm256_fmadd_pd(vv, _mm256_sub_pd(bottom, top), top);
    // East is NaN (see `bilinear`): tested in the register.
    if _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_UNORD_Q>(head, head)) & 1 != 0 {
        return sample_near_nan(c00, c01, c10, c11, tu, tv);
    }
    let mut lanes = [0.0f64; 4];
    // SAFETY: `lanes` holds four f64.
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), head) };
    let top = lerp::<true>(c00[4], c01[4], tu);
    let bottom = lerp::<true>(c10[4], c11[4], tu);
    let [east_m, north_m, range_m, footprint_along_m] = lanes;
    Ok(LocalSample {
        east_m,
        north_m,
        range_m,
        footprint_along_m,
        footprint_cross_m: mad::<true>(tv, bottom - top, top),
    })
}

/// The bilinear sample of four cells of which at least one is NaN: only a
/// NaN that carries weight matters (at a pixel centre, or on the edge of a
/// cell, the zero-weight neighbours are ignored).
///
/// (The cells one by one, not as an array: passed in registers, so the
/// fast path never writes them out for this call.)
#[cold]
fn sample_near_nan(
    c00: &Cell,
    c01: &Cell,
    c10: &Cell,
    c11: &Cell,
    tu: f64,
    tv: f64,
) -> Result<LocalSample, SampleError> {
    let cells = [c00, c01, c10, c11];
    let weights = [
        (1.0 - tu) * (1.0 - tv),
        tu * (1.0 - tv),
        (1.0 - tu) * tv,
        tu * tv,
    ];
    if cells
        .iter()
        .zip(weights)
        .any(|(c, wt)| wt != 0.0 && c[0].is_nan())
    {
        return Err(SampleError::NoIntersection);
    }
    let mut acc = [0.0f64; 5];
    for (c, wt) in cells.into_iter().zip(weights) {
        if wt != 0.0 {
            for (a, &x) in acc.iter_mut().zip(c) {
                *a += wt * f64::from(x);
            }
        }
    }
    Ok(LocalSample {
        east_m: acc[0],
        north_m: acc[1],
        range_m: acc[2],
        footprint_along_m: acc[3],
        footprint_cross_m: acc[4],
    })
}

/// The five sampled channels of a layer, interleaved per pixel (checked
/// against the layer's camera size).
fn interleave(channels: Channels, header: &MapHeader) -> Result<Vec<Cell>, LutError> {
    channels.check_sizes()?;
    let lens = header.camera.lens();
    if (channels.width, channels.height) != (lens.width, lens.height) {
        return Err(LutError::Size(format!(
            "map is {}x{} pixels, its camera is {}x{}",
            channels.width, channels.height, lens.width, lens.height
        )));
    }
    let [_lat, _lon, east, north, range, along, cross] = channels.data;
    drop((_lat, _lon));
    let mut grid: Vec<Cell> = vec![[f32::NAN; 5]; east.len()];
    grid.par_chunks_mut(1 << 14)
        .enumerate()
        .for_each(|(k, chunk)| {
            let o = k << 14;
            for (n, cell) in chunk.iter_mut().enumerate() {
                let i = o + n;
                *cell = [east[i], north[i], range[i], along[i], cross[i]];
            }
        });
    Ok(grid)
}

#[cfg(all(test, target_arch = "x86_64"))]
#[allow(clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;
    use crate::{generate_cpu, uniform, Channels};

    /// A strong lens with refraction and a horizon (sea, sky and the NaN
    /// border), the paper's plane (a fitted height), and maps one pixel
    /// wide and one pixel high (cells of one column, one row).
    fn cameras() -> Vec<String> {
        let cliff = |w: u32, h: u32| {
            format!(
                "[camera]\nwidth = {w}\nheight = {h}\nfx = 176.0\nfy = 175.9\ncx = {:.1}\ncy = {:.1}\n\
                 distortion = [-0.28, 0.09, 0.0006, -0.0004, -0.012]\n\
                 [pose]\ncamera = {{ lat = 50.7361, lon = -1.9792, h = 248.0 }}\nyaw = 215.0\npitch = -9.0\nroll = 0.3\n\
                 [surface]\nheight = 48.2\nrefraction = 0.13\n",
                f64::from(w) / 2.0 - 0.4,
                f64::from(h) / 2.0 - 0.3,
            )
        };
        let plane =
            "[camera]\nwidth = 200\nheight = 120\nfx = 170.0\nfy = 170.0\ncx = 99.5\ncy = 59.5\n\
                     [pose]\ncamera = { lat = 54.5330, lon = 18.5630, h = 73.0 }\n\
                     target = { lat = 54.5420, lon = 18.5900, h = 31.4 }\n\
                     [surface]\nmodel = \"plane\"\n";
        // 3 km up: a 200 km box, fitted on several tiles.
        let mountain = "[camera]\nwidth = 240\nheight = 135\nfx = 300.0\nfy = 300.0\ncx = 119.5\ncy = 67.5\n\
                        [pose]\ncamera = { lat = 43.0, lon = 7.0, h = 3000.0 }\nyaw = 180.0\npitch = -2.0\nroll = 0.0\n\
                        [surface]\nheight = 0.0\n";
        // Over the pole: the fit is refused, `surface_point` answers.
        let pole = "[camera]\nwidth = 160\nheight = 90\nfx = 120.0\nfy = 120.0\ncx = 79.5\ncy = 44.5\n\
                    [pose]\ncamera = { lat = 89.995, lon = 10.0, h = 300.0 }\nyaw = 0.0\npitch = -20.0\nroll = 0.0\n\
                    [surface]\nheight = 0.0\n";
        vec![
            cliff(321, 183),
            plane.to_owned(),
            mountain.to_owned(),
            pole.to_owned(),
            cliff(1, 40),
            cliff(40, 1),
        ]
    }

    /// Random sub-pixels over the image and half a pixel past it, every
    /// pixel centre and corner of the border, the edges exactly, and
    /// coordinates that are not numbers.
    fn points(w: u32, h: u32) -> Vec<(f64, f64)> {
        let (w, h) = (f64::from(w), f64::from(h));
        let mut rnd = uniform(0x9e37_79b9_7f4a_7c15);
        let mut pts: Vec<(f64, f64)> = (0..20_000)
            .map(|_| (rnd() * (w + 1.0) - 1.0, rnd() * (h + 1.0) - 1.0))
            .collect();
        for j in 0..h as u32 {
            for i in 0..w as u32 {
                pts.push((f64::from(i), f64::from(j)));
            }
        }
        let edges = [-0.5, -0.5 - 1e-12, 0.0, w - 0.5, w - 0.5 + 1e-12, w - 1.0];
        for &u in &edges {
            for &v in &[-0.5, 0.0, h - 0.5, h - 0.5 + 1e-12, h - 1.0, 0.5 * h] {
                pts.push((u, v));
            }
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            pts.extend([(bad, 1.0), (1.0, bad), (bad, bad), (1e300, bad)]);
        }
        pts
    }

    /// The portable build without fused multiply–adds (x86-64 CPUs without
    /// FMA) is the fused one but for last-bit roundings: the same answers
    /// and errors, positions within a micrometre (the fit's 0.1 µm aim, in
    /// case a point on the fit's edge falls inside in one and outside in the
    /// other), the interpolated channels within 1e-9 m.
    #[test]
    fn the_unfused_build_is_the_fused_build_to_the_last_bits() {
        for text in cameras() {
            let camera = shorefix_config::load_str(&text).expect("camera");
            let mut ch = Channels::for_camera(&camera);
            generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
            let lut = Lut::new(ch, &text).expect("opens");
            for (u, v) in points(lut.width(), lut.height()) {
                match (
                    lut.sample_with::<false>(u, v),
                    lut.sample_with::<true>(u, v),
                ) {
                    (Ok(a), Ok(b)) => {
                        let m = 1e-6 / 111_000.0 / b.lat_deg.to_radians().cos().max(1e-3);
                        let near = |x: f64, y: f64, tol: f64| (x - y).abs() <= tol;
                        assert!(
                            near(a.lat_deg, b.lat_deg, m)
                                && near(a.lon_deg, b.lon_deg, m)
                                && near(a.h_m, b.h_m, 1e-6)
                                && near(a.east_m, b.east_m, 1e-9)
                                && near(a.north_m, b.north_m, 1e-9)
                                && near(a.range_m, b.range_m, 1e-9)
                                && near(a.footprint_along_m, b.footprint_along_m, 1e-9)
                                && near(a.footprint_cross_m, b.footprint_cross_m, 1e-9),
                            "({u}, {v}): {a:?} vs {b:?}"
                        );
                    }
                    (Err(a), Err(b)) => assert_eq!(a, b, "({u}, {v})"),
                    (a, b) => panic!("({u}, {v}): {a:?} vs {b:?}"),
                }
            }
        }
    }

    /// The AVX2 + FMA build of `sample` and `sample_local` (four-wide
    /// registers, written with intrinsics) is the portable code with fused
    /// multiply–adds, bit for bit and error for error, on every kind of
    /// point and map.
    #[test]
    fn the_avx2_build_is_the_fused_portable_build() {
        if !crate::avx2_fma_or_skip("the_avx2_build_is_the_fused_portable_build") {
            return;
        }
        let (mut tiled, mut refused) = (false, false);
        for text in cameras() {
            let camera = shorefix_config::load_str(&text).expect("camera");
            let mut ch = Channels::for_camera(&camera);
            generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
            let lut = Lut::new(ch, &text).expect("opens");
            assert!(lut.fma, "the AVX2 build is chosen");
            let (mut valid, mut near_nan) = (0, 0);
            for (u, v) in points(lut.width(), lut.height()) {
                // Debug prints each f64 as the shortest text that reads
                // back to it: equal texts are equal bits (and equal errors).
                // SAFETY: the CPU has AVX2 and FMA, checked above.
                let wide = unsafe { lut.sample_fma(u, v) };
                let plain = lut.sample_with::<true>(u, v);
                assert_eq!(format!("{wide:?}"), format!("{plain:?}"), "({u}, {v})");
                // SAFETY: as above.
                let wide = unsafe { lut.sample_local_fma(u, v) };
                let plain = lut.sample_layer::<true>(0, u, v);
                assert_eq!(format!("{wide:?}"), format!("{plain:?}"), "({u}, {v})");
                valid += usize::from(wide.is_ok());
                near_nan += usize::from(wide == Err(SampleError::NoIntersection));
            }
            let tiles = lut.layers[0].fit.as_ref().map(SurfaceFit::tiles);
            tiled |= tiles.is_some_and(|[c, r]| c * r > 1);
            refused |= tiles.is_none();
            eprintln!(
                "{}x{}, fit tiles {tiles:?}: {valid} valid samples, {near_nan} at the horizon, \
                 all the same bits",
                lut.width(),
                lut.height()
            );
            assert!(valid > 0, "some samples are valid");
        }
        assert!(
            tiled && refused,
            "a tiled fit and a refused one are among the maps"
        );
    }
}
