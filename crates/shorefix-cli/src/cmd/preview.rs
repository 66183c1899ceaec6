//! `shorefix preview CAMERA.toml [--frame IMAGE] [--points POINTS.csv] -o OUT.png`.
//!
//! Draws what the camera model predicts over the camera's own frame (or over a
//! blank canvas of the camera's size: sea below the predicted horizon, sky
//! above), so a person sees at once whether the model fits the picture:
//!
//! | overlay | colour (RGB) | how it is found |
//! |---|---|---|
//! | sea / sky (blank canvas only) | (24, 70, 110) / (150, 180, 205) | below / above the horizon |
//! | lat/lon graticule, labelled | (235, 235, 235) | `project` of points along each line on the water surface, kept where `locate` of the pixel gives the point back (not hidden behind the horizon) |
//! | range rings, labelled | (0, 220, 220) | horizontal distance from the camera's nadir, through `Camera::surface_point` and `project` |
//! | predicted sea horizon | (255, 140, 0) | per column, the row where `locate` starts to find water (bisection), drawn on that row and the one above |
//! | the target P_H (two-point pose) | (255, 0, 255) | `project` of the target |
//! | control points | measured (255, 230, 0) circle, predicted (0, 255, 0) cross, residual (255, 60, 60) line and label | `project` of the point's position; for horizon points, the nearest point of the predicted horizon |
//!
//! With `--sensitivity`, every sea pixel is first painted (over the frame or
//! the canvas, opaque) with the colour of its water-level sensitivity
//! S = |∂(east, north)/∂level| = hypot(`d_east_d_level`, `d_north_d_level`)
//! of `Camera::locate`, metres of horizontal shift per metre of water level,
//! on a log scale ([`sensitivity_colour`]): x = log10(S) clamped to [0, 3]
//! (1 … 1000 m/m), linear in x between the stops 1 m/m (49, 54, 149),
//! 10 m/m (33, 145, 140), 100 m/m (253, 231, 37), 1000 m/m (220, 50, 32),
//! each channel rounded to the nearest integer; a legend bar with those
//! ticks sits in the top-right corner. The other overlays are drawn on top.
//!
//! Drawing and text are `imageproc` and `ab_glyph` with the bundled DejaVu
//! Sans Mono (`assets/fonts`, Bitstream Vera licence).

use std::path::PathBuf;

use ab_glyph::{FontRef, PxScale};
use image::{Rgb, RgbImage};
use imageproc::drawing::{
    draw_filled_rect_mut, draw_hollow_circle_mut, draw_line_segment_mut, draw_text_mut, text_size,
};
use imageproc::rect::Rect;
use shorefix_config::Points;
use shorefix_core::calibrate::horizon_residual;
use shorefix_core::{Attitude, Camera, Fix, ProjectError};

use crate::CliError;

/// The sea of a blank canvas.
pub const SEA: Rgb<u8> = Rgb([24, 70, 110]);
/// The sky of a blank canvas.
pub const SKY: Rgb<u8> = Rgb([150, 180, 205]);
/// Graticule lines and labels.
pub const GRATICULE: Rgb<u8> = Rgb([235, 235, 235]);
/// Range rings and labels.
pub const RINGS: Rgb<u8> = Rgb([0, 220, 220]);
/// The predicted horizon.
pub const HORIZON: Rgb<u8> = Rgb([255, 140, 0]);
/// The target P_H.
pub const TARGET: Rgb<u8> = Rgb([255, 0, 255]);
/// A control point's measured pixel.
pub const MEASURED: Rgb<u8> = Rgb([255, 230, 0]);
/// A control point's predicted pixel.
pub const PREDICTED: Rgb<u8> = Rgb([0, 255, 0]);
/// The residual line and label.
pub const RESIDUAL: Rgb<u8> = Rgb([255, 60, 60]);

const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSansMono.ttf");
/// Columns between horizon samples, pixels.
const HORIZON_STEP_PX: u32 = 4;
/// Bisection steps for the horizon row (2⁻⁴⁰ of the image height).
const HORIZON_BISECTIONS: u32 = 40;
/// Samples along each graticule line.
const LINE_SAMPLES: usize = 400;
/// Graticule lines closer than this (pixels) to their neighbours are not drawn.
const MIN_LINE_GAP_PX: f64 = 12.0;
/// Samples around each range ring.
const RING_SAMPLES: usize = 1440;

/// Arguments of `preview`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// The camera's frame (PNG or JPEG, exactly the camera's width × height);
    /// default: a blank sea-and-sky canvas.
    #[arg(long, value_name = "IMAGE")]
    pub frame: Option<PathBuf>,
    /// Control points and horizon points to mark (the `calibrate` CSV).
    #[arg(long, value_name = "POINTS.csv")]
    pub points: Option<PathBuf>,
    /// Graticule spacing, degrees (default: chosen from the visible area).
    #[arg(long, value_name = "DEG")]
    pub graticule: Option<f64>,
    /// Where to write the PNG: a file is replaced atomically, a device or
    /// FIFO written into, an input never overwritten (docs/files.md).
    #[arg(short = 'o', long = "output", value_name = "OUT.png")]
    pub output: PathBuf,
    /// Colour the sea by its water-level sensitivity |∂(east,north)/∂level|
    /// (m per m, log scale 1 … 1000), with a legend.
    #[arg(long)]
    pub sensitivity: bool,
}

/// The sensitivity colour stops: (log10 of m/m, RGB).
const SENSITIVITY_STOPS: [(f64, [f64; 3]); 4] = [
    (0.0, [49.0, 54.0, 149.0]),
    (1.0, [33.0, 145.0, 140.0]),
    (2.0, [253.0, 231.0, 37.0]),
    (3.0, [220.0, 50.0, 32.0]),
];

/// The colour of a water-level sensitivity of `m_per_m` metres per metre:
/// log10 clamped to [0, 3], linear between [`SENSITIVITY_STOPS`].
pub fn sensitivity_colour(m_per_m: f64) -> Rgb<u8> {
    let x = if m_per_m > 0.0 {
        m_per_m.log10().clamp(0.0, 3.0)
    } else {
        0.0
    };
    let k = (x.floor() as usize).min(2);
    let (x0, c0) = SENSITIVITY_STOPS[k];
    let (_, c1) = SENSITIVITY_STOPS[k + 1];
    let t = x - x0;
    Rgb(std::array::from_fn(|i| {
        (c0[i] + t * (c1[i] - c0[i])).round().clamp(0.0, 255.0) as u8
    }))
}

/// Paints every sea pixel with its sensitivity colour (rows on all cores);
/// returns the smallest and largest sensitivity, m/m.
fn paint_sensitivity(img: &mut RgbImage, cam: &Camera) -> Option<(f64, f64)> {
    use rayon::prelude::*;
    let w = img.width() as usize;
    let rows: Vec<(u32, Vec<Option<f64>>)> = (0..img.height())
        .into_par_iter()
        .map(|v| {
            let row = (0..w as u32)
                .map(|u| {
                    cam.locate(f64::from(u), f64::from(v))
                        .ok()
                        .map(|f| f.d_east_d_level.hypot(f.d_north_d_level))
                })
                .collect();
            (v, row)
        })
        .collect();
    let mut range: Option<(f64, f64)> = None;
    for (v, row) in rows {
        for (u, s) in row.into_iter().enumerate() {
            if let Some(s) = s {
                img.put_pixel(u as u32, v, sensitivity_colour(s));
                range = Some(range.map_or((s, s), |(a, b)| (a.min(s), b.max(s))));
            }
        }
    }
    range
}

/// The sensitivity legend: a colour bar 1 … 1000 m/m, top right.
fn sensitivity_legend(img: &mut RgbImage, font: &FontRef) {
    let (bar_w, bar_h) = (180u32, 10u32);
    let x0 = img.width().saturating_sub(bar_w + 24) as i32;
    draw_filled_rect_mut(
        img,
        Rect::at(x0 - 8, 4).of_size(bar_w + 28, 56),
        Rgb([0, 0, 0]),
    );
    draw_text_mut(
        img,
        Rgb([235, 235, 235]),
        x0,
        6,
        PxScale::from(13.0),
        font,
        "tide sensitivity, m/m",
    );
    for i in 0..bar_w {
        let x = 3.0 * f64::from(i) / f64::from(bar_w - 1);
        let c = sensitivity_colour(10f64.powf(x));
        draw_filled_rect_mut(img, Rect::at(x0 + i as i32, 24).of_size(1, bar_h), c);
    }
    for (k, text) in ["1", "10", "100", "1000"].iter().enumerate() {
        let x = x0 + (k as u32 * (bar_w - 1) / 3) as i32;
        draw_filled_rect_mut(
            img,
            Rect::at(x, 24 + bar_h as i32).of_size(1, 4),
            Rgb([235, 235, 235]),
        );
        draw_text_mut(
            img,
            Rgb([235, 235, 235]),
            x - 3 * text.len() as i32,
            40,
            PxScale::from(12.0),
            font,
            text,
        );
    }
}

/// Pixel (u, v) → image coordinates: pixel centre (0, 0) is image pixel (0, 0).
fn pt(u: f64, v: f64) -> (f32, f32) {
    (u as f32, v as f32)
}

/// A "nice" step (1, 2 or 5 × 10ⁿ) near `x`.
fn nice(x: f64) -> f64 {
    let e = x.log10().floor();
    let base = 10f64.powf(e);
    let m = x / base;
    let n = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    n * base
}

fn polyline(img: &mut RgbImage, pts: &[Option<(f64, f64)>], color: Rgb<u8>, max_jump: f64) {
    for w in pts.windows(2) {
        if let [Some(a), Some(b)] = w {
            if (a.0 - b.0).hypot(a.1 - b.1) <= max_jump {
                draw_line_segment_mut(img, pt(a.0, a.1), pt(b.0, b.1), color);
            }
        }
    }
}

fn label(img: &mut RgbImage, font: &FontRef, x: f64, y: f64, text: &str, color: Rgb<u8>) {
    let scale = PxScale::from(15.0);
    let (w, h) = text_size(scale, font, text);
    let (w, h) = (w as i32, h as i32);
    // Keep the label inside the image.
    let xi = (x as i32).clamp(0, (img.width() as i32 - w - 2).max(0));
    let yi = (y as i32).clamp(0, (img.height() as i32 - h - 4).max(0));
    draw_text_mut(img, color, xi, yi, scale, font, text);
}

/// Formats a coordinate with as many decimals as the step needs.
fn coord(x: f64, step: f64, pos: char, neg: char) -> String {
    let decimals = (0..10)
        .find(|&d| {
            let s = step * 10f64.powi(d);
            (s - s.round()).abs() < 1e-6 * s.max(1.0)
        })
        .unwrap_or(10) as usize;
    let hemi = if x >= 0.0 { pos } else { neg };
    format!("{:.*}°{hemi}", decimals, x.abs())
}

/// Runs `preview`: checks the arguments, draws the canvas (the frame or
/// sea and sky), the overlays in order (sensitivity, graticule and range
/// rings, horizon, target, control points, legends) and writes the PNG.
pub fn run(args: Args) -> Result<(), CliError> {
    let (cam, _, parsed) = super::load_camera_parsed(&args.camera)?;
    check_args(&args, &parsed)?;
    let points = args
        .points
        .as_deref()
        .map(|p| super::calibrate::read_points(p, None, &super::calibrate::heights_of(&parsed)))
        .transpose()?;
    check_size(&cam)?;
    let font = FontRef::try_from_slice(FONT).map_err(|e| CliError(format!("font: {e}")))?;
    let horizon = horizon_samples(&cam);
    let mut img = canvas(&args, &cam, &horizon)?;

    let mut summary = Vec::new();
    if args.sensitivity {
        match paint_sensitivity(&mut img, &cam) {
            Some((lo, hi)) => summary.push(format!("tide sensitivity {lo:.2} … {hi:.1} m/m")),
            None => summary.push("tide sensitivity: no sea in view".to_owned()),
        }
    }
    let seen = seen_water(&cam);
    if !seen.is_empty() {
        let mut labels = Vec::new();
        summary.push(draw_graticule(
            &mut img,
            &cam,
            &seen,
            args.graticule,
            &mut labels,
        ));
        summary.push(draw_range_rings(&mut img, &cam, &seen, &mut labels));
        for (x, y, text, color) in &labels {
            label(&mut img, &font, *x, *y, text, *color);
        }
    }
    summary.push(draw_horizon(&mut img, &horizon));
    summary.extend(draw_target(&mut img, &font, &cam));
    if let Some(pts) = &points {
        summary.push(draw_points(&mut img, &font, &cam, pts));
    }
    draw_legend(&mut img, &font);
    if args.sensitivity {
        sensitivity_legend(&mut img, &font);
    }
    write_png(&args.output, &img)?;
    let (w, h) = img.dimensions();
    crate::output::emit_report(
        &format!(
            "wrote {} ({w}x{h}): {}\n",
            args.output.display(),
            summary.join("; ")
        ),
        &args.output,
    )
}

/// Checks the arguments before anything is read or drawn: `-o` is not an
/// input (the camera file, `--frame`, `--points`, the geoid grid) and
/// `--graticule` is a positive number of degrees.
fn check_args(args: &Args, parsed: &shorefix_config::Parsed) -> Result<(), CliError> {
    let mut inputs = vec![("camera file", args.camera.as_path())];
    inputs.extend(args.frame.as_deref().map(|f| ("--frame image", f)));
    inputs.extend(args.points.as_deref().map(|p| ("--points file", p)));
    inputs.extend(super::grid_input(parsed).map(|g| ("geoid grid", g)));
    super::check_output(&args.output, &inputs)?;
    if let Some(g) = args.graticule {
        if !(g.is_finite() && g > 0.0) {
            return Err(CliError(format!(
                "--graticule: must be a positive number of degrees, got {g}"
            )));
        }
    }
    Ok(())
}

/// The preview is drawn at the camera's size, 3 bytes a pixel: bounded like
/// a lookup map (at most [`shorefix_lut::MAX_MAP_PIXELS`], 16384 x 16384,
/// 805 MB), before anything is drawn.
fn check_size(cam: &Camera) -> Result<(), CliError> {
    let (w, h) = (cam.lens().width, cam.lens().height);
    let pixels = u64::from(w) * u64::from(h);
    if pixels > shorefix_lut::MAX_MAP_PIXELS {
        return Err(CliError(format!(
            "camera.width: a {w} x {h} preview has {pixels} pixels, more than a preview may have ({}, 16384 x 16384)",
            shorefix_lut::MAX_MAP_PIXELS
        )));
    }
    Ok(())
}

/// The horizon sampled every [`HORIZON_STEP_PX`] columns and at the last
/// one: (column, [`Camera::horizon_row`] with [`HORIZON_BISECTIONS`] steps).
fn horizon_samples(cam: &Camera) -> Vec<(u32, Option<f64>)> {
    let w = cam.lens().width;
    let mut columns: Vec<u32> = (0..w).step_by(HORIZON_STEP_PX as usize).collect();
    if columns.last() != Some(&(w - 1)) {
        columns.push(w - 1);
    }
    columns
        .into_iter()
        .map(|u| (u, cam.horizon_row(f64::from(u), HORIZON_BISECTIONS)))
        .collect()
}

/// The horizon samples as image points (column, row), `None` where a column
/// has no horizon.
fn horizon_points(horizon: &[(u32, Option<f64>)]) -> Vec<Option<(f64, f64)>> {
    horizon
        .iter()
        .map(|&(u, v)| v.map(|v| (f64::from(u), v)))
        .collect()
}

/// What the overlays are drawn on: the `--frame` image (which must be the
/// camera's size), or a blank canvas: sea, with sky above the horizon
/// column by column ([`Camera::horizon_row_between`] the samples; a column
/// without a horizon is all sky when its bottom pixel sees no water).
fn canvas(args: &Args, cam: &Camera, horizon: &[(u32, Option<f64>)]) -> Result<RgbImage, CliError> {
    let (w, h) = (cam.lens().width, cam.lens().height);
    if let Some(path) = &args.frame {
        let frame = read_frame(path)?;
        if frame.dimensions() != (w, h) {
            return Err(CliError(format!(
                "--frame {}: the image is {}x{}, the camera is {w}x{h}",
                path.display(),
                frame.width(),
                frame.height()
            )));
        }
        return Ok(frame);
    }
    let mut img = RgbImage::from_pixel(w, h, SEA);
    for u in 0..w {
        let top = match cam.horizon_row_between(horizon, u, HORIZON_BISECTIONS) {
            Some(v) => v.ceil().clamp(0.0, f64::from(h)) as u32,
            None if cam.locate(f64::from(u), f64::from(h) - 0.5).is_err() => h,
            None => 0,
        };
        for v in 0..top {
            img.put_pixel(u, v, SKY);
        }
    }
    Ok(img)
}

/// What the camera sees: the water under every 16th pixel of every 16th
/// row.
fn seen_water(cam: &Camera) -> Vec<Fix> {
    let (w, h) = (cam.lens().width, cam.lens().height);
    let mut seen = Vec::new();
    for v in (0..h).step_by(16) {
        for u in (0..w).step_by(16) {
            if let Ok(f) = cam.locate(f64::from(u), f64::from(v)) {
                seen.push(f);
            }
        }
    }
    seen
}

/// A label to draw after every line: (x, y, text, colour).
type Label = (f64, f64, String, Rgb<u8>);

/// Draws the lat/lon graticule over the `seen` water (not empty) and queues
/// each line's label; returns the summary ("graticule every …").
///
/// The step (`--graticule`, else a nice sixth of the extent of the nearest
/// 90 % of the seen samples: the last rows below the horizon stretch to its
/// distance and would make the grid too coarse to read). Perspective crowds
/// the lines toward the horizon: lines Δ metres apart are f·H·Δ/r² pixels
/// apart at range r (H: the camera's height above the water), so a line is
/// drawn out to the range where its neighbours of its own rank come within
/// [`MIN_LINE_GAP_PX`], r = √(f H Δ / gap). Every 5th and 10th line ranks 5×
/// and 10× and reaches √5, √10 times as far.
fn draw_graticule(
    img: &mut RgbImage,
    cam: &Camera,
    seen: &[Fix],
    graticule: Option<f64>,
    labels: &mut Vec<Label>,
) -> String {
    let w = img.width();
    let ranges = sorted_ranges(seen);
    let extent = |q: f64| {
        let cap = ranges[((ranges.len() as f64 * q) as usize).min(ranges.len() - 1)];
        extent_within(seen, cap)
    };
    let (a0, a1, o0, o1) = extent(0.9);
    let step = graticule.unwrap_or_else(|| nice(((a1 - a0).max(o1 - o0) / 6.0).max(1e-6)));
    let fh = cam.lens().fy * (cam.config().pose.camera.h_m - cam.surface_height());
    let reach = |spacing_m: f64| (fh * spacing_m / MIN_LINE_GAP_PX).sqrt();
    let rank = |k: i64| [10i64, 5].into_iter().find(|m| k % m == 0).unwrap_or(1) as f64;
    let metres_per_deg = 111_320.0;
    let cap = reach(10.0 * step * metres_per_deg * (a0.to_radians().cos()));
    let (lat0, lat1, lon0, lon1) = extent_within(seen, cap);
    let mut lines = 0;
    // Parallels (constant latitude), then meridians (constant longitude).
    for meridians in [false, true] {
        let (lo, hi) = if meridians {
            (lon0, lon1)
        } else {
            (lat0, lat1)
        };
        let (alo, ahi) = if meridians {
            (lat0, lat1)
        } else {
            (lon0, lon1)
        };
        let mut k = (lo / step).floor() as i64;
        while (k as f64) * step <= hi && lines < 400 {
            let x = k as f64 * step;
            let spacing = rank(k)
                * step
                * metres_per_deg
                * if meridians {
                    a0.to_radians().cos()
                } else {
                    1.0
                };
            let limit = reach(spacing);
            let pts: Vec<_> = (0..=LINE_SAMPLES)
                .map(|i| {
                    let y = alo + (ahi - alo) * i as f64 / LINE_SAMPLES as f64;
                    let (lat, lon) = if meridians { (y, x) } else { (x, y) };
                    cam.visible_pixel_at(lat, lon)
                        .filter(|p| p.1 <= limit)
                        .map(|(px, _)| (px.u, px.v))
                })
                .collect();
            polyline(img, &pts, GRATICULE, f64::from(w) / 8.0);
            let end = if meridians {
                pts.iter().flatten().max_by(|a, b| a.1.total_cmp(&b.1))
            } else {
                pts.iter().flatten().min_by(|a, b| a.0.total_cmp(&b.0))
            };
            if let Some(&(u, v)) = end {
                let text = if meridians {
                    coord(x, step, 'E', 'W')
                } else {
                    coord(x, step, 'N', 'S')
                };
                labels.push((u + 4.0, v - 19.0, text, GRATICULE));
                lines += 1;
            }
            k += 1;
        }
    }
    format!("graticule every {step}° ({lines} lines)")
}

/// The seen samples' horizontal distances from the nadir, metres, ascending.
fn sorted_ranges(seen: &[Fix]) -> Vec<f64> {
    let mut ranges: Vec<f64> = seen.iter().map(|f| f.east_m.hypot(f.north_m)).collect();
    ranges.sort_by(f64::total_cmp);
    ranges
}

/// Draws the range rings — nice distances from the nadir between the nearest
/// and the farthest `seen` water (not empty), through
/// [`Camera::surface_point`] and [`Camera::visible_pixel`] — and queues
/// their labels; returns the summary ("range rings … m").
fn draw_range_rings(
    img: &mut RgbImage,
    cam: &Camera,
    seen: &[Fix],
    labels: &mut Vec<Label>,
) -> String {
    let w = img.width();
    let ranges = sorted_ranges(seen);
    let (near, far) = (ranges[0], ranges[ranges.len() - 1]);
    let mut rings = Vec::new();
    for r in [50.0, 100.0, 200.0, 500.0, 1e3, 2e3, 5e3, 1e4, 2e4, 5e4, 1e5] {
        if r < near || r > far {
            continue;
        }
        let pts: Vec<_> = (0..RING_SAMPLES)
            .map(|i| {
                let a = (i as f64 / RING_SAMPLES as f64) * std::f64::consts::TAU;
                let g = cam.surface_point(r * a.sin(), r * a.cos())?;
                cam.visible_pixel(g.lat_deg, g.lon_deg)
                    .map(|px| (px.u, px.v))
            })
            .collect();
        polyline(img, &pts, RINGS, f64::from(w) / 8.0);
        let target_u = 0.12 * f64::from(w);
        if let Some(&(u, v)) = pts
            .iter()
            .flatten()
            .min_by(|a, b| (a.0 - target_u).abs().total_cmp(&(b.0 - target_u).abs()))
        {
            let text = if r >= 1e3 {
                format!("{} km", r / 1e3)
            } else {
                format!("{r} m")
            };
            labels.push((u + 4.0, v + 3.0, text, RINGS));
            rings.push(r);
        }
    }
    format!(
        "range rings {} m",
        rings
            .iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// Draws the predicted horizon two pixels thick (its row and the one above)
/// through the samples; returns the summary ("horizon in … columns").
fn draw_horizon(img: &mut RgbImage, horizon: &[(u32, Option<f64>)]) -> String {
    let pts = horizon_points(horizon);
    let drawn = pts.iter().flatten().count();
    let max_jump = f64::from(HORIZON_STEP_PX) * 4.0;
    polyline(img, &pts, HORIZON, max_jump);
    let above: Vec<_> = pts.iter().map(|p| p.map(|(u, v)| (u, v - 1.0))).collect();
    polyline(img, &above, HORIZON, max_jump);
    format!("horizon in {drawn} of {} sampled columns", pts.len())
}

/// Marks the target P_H of a two-point pose (a cross in a circle, labelled)
/// where it projects; returns the summary ("P_H at (u, v)"), `None` for an
/// explicit pose or a target that does not project.
fn draw_target(img: &mut RgbImage, font: &FontRef, cam: &Camera) -> Option<String> {
    let Attitude::TwoPoint { target, .. } = cam.config().pose.attitude else {
        return None;
    };
    let p = cam
        .project(target.lat_deg, target.lon_deg, target.h_m)
        .ok()?;
    let (u, v) = (p.u, p.v);
    draw_line_segment_mut(img, pt(u - 12.0, v), pt(u + 12.0, v), TARGET);
    draw_line_segment_mut(img, pt(u, v - 12.0), pt(u, v + 12.0), TARGET);
    draw_hollow_circle_mut(img, (u.round() as i32, v.round() as i32), 7, TARGET);
    label(img, font, u + 10.0, v + 8.0, "P_H", TARGET);
    Some(format!("P_H at ({u:.1}, {v:.1})"))
}

/// Marks the control points (measured circle, predicted cross: `project`
/// of the position, also outside the image) and horizon points (the nearest
/// point of the predicted horizon), with residual lines and labels under the
/// marks; returns the summary ("… control and … horizon points").
fn draw_points(img: &mut RgbImage, font: &FontRef, cam: &Camera, pts: &Points) -> String {
    let mut marks = Vec::new();
    for cp in &pts.control {
        let g = cp.point;
        let pred = match cam.project(g.lat_deg, g.lon_deg, g.h_m) {
            Ok(p) => Some((p.u, p.v)),
            Err(ProjectError::OutsideImage { u, v }) => Some((u, v)),
            Err(_) => None,
        };
        marks.push(((cp.u, cp.v), pred));
    }
    for hp in &pts.horizon {
        let pred = horizon_residual(cam, hp.u, hp.v).map(|(du, dv)| (hp.u + du, hp.v + dv));
        marks.push(((hp.u, hp.v), pred));
    }
    // Labels and residual lines first, the marks on top of them.
    for &((u, v), pred) in &marks {
        let text = match pred {
            Some((pu, pv)) => {
                draw_line_segment_mut(img, pt(u, v), pt(pu, pv), RESIDUAL);
                format!("{:.1} px", (pu - u).hypot(pv - v))
            }
            None => "not visible".to_owned(),
        };
        label(img, font, u + 9.0, v + 6.0, &text, RESIDUAL);
    }
    for &((u, v), pred) in &marks {
        let c = (u.round() as i32, v.round() as i32);
        draw_hollow_circle_mut(img, c, 6, MEASURED);
        draw_hollow_circle_mut(img, c, 7, MEASURED);
        if let Some((pu, pv)) = pred {
            draw_line_segment_mut(img, pt(pu - 6.0, pv), pt(pu + 6.0, pv), PREDICTED);
            draw_line_segment_mut(img, pt(pu, pv - 6.0), pt(pu, pv + 6.0), PREDICTED);
        }
    }
    format!(
        "{} control and {} horizon points",
        pts.control.len(),
        pts.horizon.len()
    )
}

/// The overlays' legend, top left on black.
fn draw_legend(img: &mut RgbImage, font: &FontRef) {
    let legend = [
        ("graticule (lat/lon)", GRATICULE),
        ("range rings (from the nadir)", RINGS),
        ("predicted horizon", HORIZON),
        ("P_H (two-point target)", TARGET),
        ("measured point", MEASURED),
        ("predicted point", PREDICTED),
    ];
    draw_filled_rect_mut(
        img,
        Rect::at(4, 4).of_size(250, 6 + 17 * legend.len() as u32),
        Rgb([0, 0, 0]),
    );
    for (i, (text, color)) in legend.iter().enumerate() {
        let y = 8 + 17 * i as i32;
        draw_filled_rect_mut(img, Rect::at(10, y + 4).of_size(12, 8), *color);
        draw_text_mut(img, *color, 28, y, PxScale::from(14.0), font, text);
    }
}

/// Encodes the image as PNG and writes it through [`shorefix_io::write_file`]
/// (atomic for a file, docs/files.md).
fn write_png(output: &std::path::Path, img: &RgbImage) -> Result<(), CliError> {
    let mut png = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| CliError(format!("PNG: {e}")))?;
    shorefix_io::write_file(output, &png).map_err(|e| CliError(e.0))
}

/// Reads the `--frame` image (PNG or JPEG) whole, at most
/// [`shorefix_io::FRAME_CAP`] bytes, and decodes it to RGB.
fn read_frame(path: &std::path::Path) -> Result<RgbImage, CliError> {
    let bad = |e: &dyn std::fmt::Display| CliError(format!("--frame {}: {e}", path.display()));
    let bytes = shorefix_io::read_capped(path, shorefix_io::FRAME_CAP, "frame")
        .map_err(|e| CliError(format!("--frame {e}")))?;
    let reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| bad(&e))?;
    Ok(reader.decode().map_err(|e| bad(&e))?.to_rgb8())
}

/// The lat/lon bounds of the located samples within `cap` metres of the nadir.
fn extent_within(seen: &[Fix], cap: f64) -> (f64, f64, f64, f64) {
    let (mut lat0, mut lat1, mut lon0, mut lon1) = (90.0f64, -90.0f64, 180.0f64, -180.0f64);
    for f in seen.iter().filter(|f| f.east_m.hypot(f.north_m) <= cap) {
        lat0 = lat0.min(f.lat_deg);
        lat1 = lat1.max(f.lat_deg);
        lon0 = lon0.min(f.lon_deg);
        lon1 = lon1.max(f.lon_deg);
    }
    (lat0, lat1, lon0, lon1)
}
