//! Camera frames, read through GDAL (PNG, JPEG, TIFF and whatever else the
//! system's GDAL reads): grey (1 band) or RGB (3 bands; a 4th alpha band is
//! left out), 8 or 16 bits.

use std::path::Path;

use gdal::raster::GdalDataType;
use gdal::Dataset;

/// A frame's channels and depth: every frame of a plan view shares them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Format {
    /// 1 (grey) or 3 (RGB).
    pub channels: usize,
    /// 8 or 16 bits per sample.
    pub bits: u32,
}

impl Format {
    /// The largest sample value: 255 or 65 535.
    #[must_use]
    pub fn max_value(&self) -> f32 {
        if self.bits == 8 {
            255.0
        } else {
            65_535.0
        }
    }

    /// "grey 8-bit", "RGB 16-bit".
    #[must_use]
    pub fn describe(&self) -> String {
        let kind = if self.channels == 1 { "grey" } else { "RGB" };
        format!("{kind} {}-bit", self.bits)
    }
}

/// A frame: `width` × `height` pixels, samples interleaved by pixel, row by
/// row from the top (pixel (u, v) channel c at `(v·width + u)·channels + c`).
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Channels and depth.
    pub format: Format,
    /// The samples, as read (0..=255 or 0..=65 535).
    pub samples: Vec<f32>,
}

impl Frame {
    /// A frame from its samples; `Err` when their count is not
    /// width × height × channels or the format is not grey/RGB 8/16-bit.
    pub fn new(
        width: usize,
        height: usize,
        format: Format,
        samples: Vec<f32>,
    ) -> Result<Self, String> {
        if !matches!(format.channels, 1 | 3) || !matches!(format.bits, 8 | 16) {
            return Err(format!(
                "{} channels of {} bits: not grey or RGB of 8 or 16 bits",
                format.channels, format.bits
            ));
        }
        let want = width
            .checked_mul(height)
            .and_then(|n| n.checked_mul(format.channels));
        if want != Some(samples.len()) || width == 0 || height == 0 {
            return Err(format!(
                "{} samples for {width} x {height} pixels of {} channels",
                samples.len(),
                format.channels
            ));
        }
        Ok(Self {
            width,
            height,
            format,
            samples,
        })
    }

    /// Reads `path` through GDAL; `Err` (naming the file) when GDAL cannot
    /// open it or it is not grey or RGB of 8 or 16 bits.
    pub fn read(path: &Path) -> Result<Self, String> {
        crate::quiet();
        let shown = path.display();
        if let Err(e) = std::fs::File::open(path) {
            return Err(format!("{shown}: cannot read the image: {e}"));
        }
        let ds = Dataset::open(path).map_err(|_| {
            format!("{shown}: cannot read the image: not in a raster format GDAL reads")
        })?;
        let bands = ds.raster_count();
        let channels = match bands {
            1 | 2 => 1,
            3 | 4 => 3,
            n => return Err(format!("{shown}: {n} bands: not a grey or RGB image")),
        };
        let (width, height) = ds.raster_size();
        let mut bits = None;
        let mut planes = Vec::with_capacity(channels);
        for b in 1..=channels {
            let band = ds
                .rasterband(b)
                .map_err(|e| format!("{shown}: band {b}: {e}"))?;
            let this = match band.band_type() {
                GdalDataType::UInt8 => 8,
                GdalDataType::UInt16 => 16,
                t => {
                    return Err(format!(
                        "{shown}: band {b} holds {t:?} samples: not 8- or 16-bit"
                    ))
                }
            };
            if bits.is_some_and(|x| x != this) {
                return Err(format!("{shown}: bands of different depths"));
            }
            bits = Some(this);
            let buf = band
                .read_band_as::<f32>()
                .map_err(|e| format!("{shown}: band {b}: {e}"))?;
            planes.push(buf.into_shape_and_vec().1);
        }
        let n = width * height;
        let mut samples = vec![0.0; n * channels];
        for (c, plane) in planes.iter().enumerate() {
            for (k, &s) in plane.iter().enumerate().take(n) {
                samples[k * channels + c] = s;
            }
        }
        Self::new(
            width,
            height,
            Format {
                channels,
                bits: bits.unwrap_or(8),
            },
            samples,
        )
        .map_err(|e| format!("{shown}: {e}"))
    }

    /// Bilinear sample of channel `c` at (`u`, `v`) (pixel centres at whole
    /// numbers, the top-left one at (0, 0)), for (u, v) inside the frame:
    /// u in [−½, width − ½), v in [−½, height − ½); the half pixel at the
    /// border takes the border pixels' values.
    #[must_use]
    pub fn bilinear(&self, u: f64, v: f64, c: usize) -> f32 {
        let (w, h) = (self.width, self.height);
        let x = u.clamp(0.0, (w - 1) as f64);
        let y = v.clamp(0.0, (h - 1) as f64);
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (fx, fy) = ((x - x0 as f64) as f32, (y - y0 as f64) as f32);
        let ch = self.format.channels;
        let at = |xx: usize, yy: usize| self.samples[(yy * w + xx) * ch + c];
        let top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * fx;
        let bottom = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * fx;
        top + (bottom - top) * fy
    }
}
