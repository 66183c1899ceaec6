//! `shorefix lut CAMERA.toml -o MAP.exr [--backend auto|gpu|cpu] [--compression …]
//! [--water-levels L1,L2,…] [--uncertainty]`: the full-frame lookup map
//! (`docs/map.md`).
//!
//! stderr: which backend ran (and why, for `auto`), and a progress bar when
//! stderr is a terminal. stdout: one summary line (pixels, valid fraction,
//! range min/max, time); with `--water-levels`, one line per level and then
//! the summary line.
//!
//! ## Maps that follow the tide
//!
//! `--water-levels L1,L2,…` writes one multi-part EXR with one part per level
//! (same seven channels each), each part made with the camera's surface at
//! that level ([`shorefix_lut::write_exr_levels`]; parts are generated and
//! written one at a time, so memory stays one level's map). The levels are
//! in the camera file's own convention for the surface height:
//!
//! * the file gives `[surface] level = … datum = "D"` (D defaults to
//!   `geoid`): the levels are levels above datum D, and level L is the
//!   ellipsoidal height h = L + Z_D + N (`ellipsoid`: h = L; `geoid`:
//!   h = L + N; a `[datum] vertical` name with offset Z_D above the geoid:
//!   h = L + Z_D + N; N is the file's geoid undulation) —
//!   [`shorefix_core::HeightRef`];
//! * the file gives `[surface] height` or no surface height: the levels are
//!   ellipsoidal heights, h = L.
//!
//! Each part carries `shorefix.level` (L as given) and `shorefix.level_h`
//! (h). Levels must be finite, strictly increasing and below the camera.
//!
//! ## Uncertainty channels
//!
//! `--uncertainty` adds two FLOAT channels, `sigma_along` and `sigma_cross`
//! (metres, 1σ), from [`shorefix_core::Camera::locate_with_uncertainty`] at
//! every pixel centre with the σ of the camera file's `[uncertainty]` table
//! (NaN where the seven channels are NaN). They are computed on the CPU
//! (rayon, f64) after the seven channels, whichever backend made those: with
//! `--backend gpu` the seven channels come from the GPU and the σ from the
//! CPU. The flag needs an `[uncertainty]` table and does not combine with
//! `--water-levels` (a layered map has the seven channels per part only).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use shorefix_core::{Camera, HeightRef};
use shorefix_lut::{
    generate_cpu, generate_uncertainty_cpu, write_cpu_exr, write_exr_camera, write_exr_levels,
    Channels, MapCompression, MapLevel, MapStats,
};

use crate::CliError;

/// Which generator fills the map.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    /// The GPU if an adapter exists, else the CPU.
    Auto,
    /// The GPU (wgpu compute); an error if there is no adapter.
    Gpu,
    /// The CPU: the f64 core on all cores.
    Cpu,
}

/// Arguments of `lut`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Camera file (TOML).
    pub camera: PathBuf,
    /// The map to write (OpenEXR): a file is replaced atomically, a device
    /// or FIFO written into, an input never overwritten (docs/files.md).
    #[arg(short = 'o', long = "output", value_name = "MAP.exr")]
    pub output: PathBuf,
    /// Generator: auto (GPU if an adapter exists, else CPU), gpu or cpu.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Lossless compression: zip (default), none, rle, zips or piz.
    #[arg(long, default_value_t = MapCompression::Zip)]
    pub compression: MapCompression,
    /// Water levels, metres, comma-separated and strictly increasing: one
    /// map layer (EXR part) per level, at most 64. In the camera file's
    /// convention for the surface: above its `[surface] datum` when the file
    /// gives `level` + `datum`, else ellipsoidal heights.
    #[arg(long, value_name = "L1,L2,…", allow_hyphen_values = true)]
    pub water_levels: Option<String>,
    /// Also write `sigma_along` and `sigma_cross` (metres, 1σ) from the
    /// camera file's `[uncertainty]` table, computed on the CPU.
    #[arg(long)]
    pub uncertainty: bool,
}

/// Refuses an output that cannot be written or is an input (the camera
/// file, its geoid grid) before the map is computed.
fn check_output(args: &Args, parsed: &shorefix_config::Parsed) -> Result<(), CliError> {
    let mut inputs = vec![("camera file", args.camera.as_path())];
    inputs.extend(super::grid_input(parsed).map(|g| ("geoid grid", g)));
    super::check_output(&args.output, &inputs)
}

/// Runs `lut`.
pub fn run(args: Args) -> Result<(), CliError> {
    if let Some(levels) = args.water_levels.as_deref() {
        if args.uncertainty {
            return Err(CliError(
                "--uncertainty: not available with --water-levels (a layered map has no uncertainty channels)"
                    .into(),
            ));
        }
        return run_levels(&args, levels);
    }
    let (camera, toml_text, parsed) = super::load_camera_parsed(&args.camera)?;
    check_output(&args, &parsed)?;
    let sigmas = if args.uncertainty {
        let s = shorefix_config::uncertainty(&toml_text)
            .map_err(|e| CliError(format!("--uncertainty: {}: {e}", args.camera.display())))?;
        Some(s.ok_or_else(|| {
            CliError(format!(
                "--uncertainty: {} has no [uncertainty] table (give the σ to propagate there)",
                args.camera.display()
            ))
        })?)
    } else {
        None
    };
    let bar = progress_bar(u64::from(camera.lens().height));
    let g = bar.suspend(|| Generator::choose(args.backend))?;
    if matches!(g, Generator::Cpu) && sigmas.is_none() {
        return run_cpu_one_pass(&args, &camera, &toml_text, &bar);
    }
    let mut channels = Channels::new(camera.lens().width, camera.lens().height)?;
    bar.set_message("computing");
    let start = Instant::now();
    g.fill(&camera, &mut channels, &bar)?;
    let used = g.name();
    if let Some(sigmas) = &sigmas {
        bar.set_message("sigma");
        generate_uncertainty_cpu(&camera, sigmas, &mut channels)?;
    }
    let compute_time = start.elapsed();

    let write_start = Instant::now();
    bar.reset();
    bar.set_length(1000);
    bar.set_message("writing");
    write_exr_camera(
        &args.output,
        &channels,
        &camera,
        &toml_text,
        args.compression,
        &mut |f| bar.set_position((f * 1000.0) as u64),
    )?;
    bar.finish_and_clear();
    let write_time = write_start.elapsed();

    crate::output::emit_report(
        &format!(
            "{}, {} backend{}, compute {}, write {} ({}), total {}\n",
            map_summary(
                &args.output,
                channels.width,
                channels.height,
                &channels.stats()
            ),
            used,
            if sigmas.is_some() {
                ", sigma_along/sigma_cross on cpu"
            } else {
                ""
            },
            secs(compute_time),
            secs(write_time),
            args.compression,
            secs(start.elapsed()),
        ),
        &args.output,
    )
}

/// The CPU backend's map without uncertainty channels: computed and written
/// in one pass ([`write_cpu_exr`]), so the summary has one time for both.
fn run_cpu_one_pass(
    args: &Args,
    camera: &Camera,
    toml_text: &str,
    bar: &ProgressBar,
) -> Result<(), CliError> {
    bar.set_message("mapping");
    let start = Instant::now();
    let s = write_cpu_exr(
        &args.output,
        camera,
        toml_text,
        args.compression,
        &mut |rows| bar.set_position(u64::from(rows)),
    )?;
    bar.finish_and_clear();
    let lens = camera.lens();
    crate::output::emit_report(
        &format!(
            "{}, cpu backend, compute + write in one pass ({}), total {}\n",
            map_summary(&args.output, lens.width, lens.height, &s),
            args.compression,
            secs(start.elapsed()),
        ),
        &args.output,
    )
}

/// "MAP: W×H = N pixels, V % valid, range LO … HI m" of a summary line.
fn map_summary(path: &std::path::Path, width: u32, height: u32, s: &MapStats) -> String {
    format!(
        "{}: {width}x{height} = {} pixels, {:.2} % valid, range {} m",
        path.display(),
        s.pixels,
        100.0 * s.valid_fraction(),
        range_text(s)
    )
}

/// "LO … HI" of the valid pixels' slant range, or "none".
fn range_text(s: &MapStats) -> String {
    if s.valid > 0 {
        format!("{:.1} … {:.1}", s.range_min_m, s.range_max_m)
    } else {
        "none".to_owned()
    }
}

fn secs(d: Duration) -> String {
    format!("{:.3} s", d.as_secs_f64())
}

/// A bar on stderr when it is a terminal; hidden otherwise (logs and pipes
/// get only the summary).
fn progress_bar(rows: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(rows), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{msg:>9} [{bar:40}] {percent:>3}% {elapsed_precise}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

/// A generator chosen once for the whole run.
enum Generator {
    Cpu,
    Gpu(Box<shorefix_gpu::GpuGenerator>),
}

impl Generator {
    /// Picks the backend. Quiet when it runs what was asked for (the summary
    /// on stdout names the backend); `auto` falling back to the CPU says so
    /// in one short line on stderr.
    fn choose(backend: Backend) -> Result<Self, CliError> {
        let gpu = |g: shorefix_gpu::GpuGenerator| Generator::Gpu(Box::new(g));
        match backend {
            Backend::Cpu => Ok(Generator::Cpu),
            Backend::Gpu => match shorefix_gpu::GpuGenerator::new() {
                Ok(g) => Ok(gpu(g)),
                Err(e) => Err(CliError(format!("--backend gpu: {e}"))),
            },
            Backend::Auto => {
                // Only "there is no GPU" falls back; a GPU that exists but
                // fails is an error, never a silent switch.
                match shorefix_gpu::auto() {
                    Ok(Ok(g)) => Ok(gpu(g)),
                    Ok(Err(why)) => {
                        crate::output::warn(&format!("{why} — using the CPU"));
                        Ok(Generator::Cpu)
                    }
                    Err(e) => Err(CliError(format!("--backend auto: {e} (use --backend cpu)"))),
                }
            }
        }
    }

    /// The backend's name for the summary.
    fn name(&self) -> String {
        match self {
            Generator::Cpu => "cpu".to_owned(),
            Generator::Gpu(g) => format!("gpu ({})", g.adapter_name()),
        }
    }

    /// Fills `channels` with the map of `camera`.
    fn fill(
        &self,
        camera: &Camera,
        channels: &mut Channels,
        bar: &ProgressBar,
    ) -> Result<(), CliError> {
        let progress = &mut |rows: u32| bar.set_position(u64::from(rows));
        match self {
            Generator::Cpu => Ok(generate_cpu(camera, channels.as_mut_slices(), progress)?),
            Generator::Gpu(g) => g
                .generate(camera, channels.as_mut_slices(), progress)
                .map_err(|e| CliError(format!("--backend gpu: {e}"))),
        }
    }
}

/// The `--water-levels` list as map levels: each level L in the camera
/// file's surface reference, converted to an ellipsoidal height with the
/// file's geoid undulation where the reference needs it.
fn parse_levels(
    list: &str,
    reference: HeightRef,
    undulation_m: Option<f64>,
    camera_h_m: f64,
) -> Result<Vec<MapLevel>, CliError> {
    let bad = |m: String| CliError(format!("--water-levels: {m}"));
    let n = if reference.needs_undulation() {
        undulation_m.ok_or_else(|| {
            bad("the camera file's surface datum needs the geoid undulation ([datum] geoid_undulation or geoid_grid)".into())
        })?
    } else {
        0.0
    };
    let count = list.split(',').count();
    if count > shorefix_lut::MAX_MAP_LEVELS {
        return Err(bad(format!(
            "{count} levels, at most {} (opening a map holds 20 bytes per pixel per level: 166 MB a level at 3840x2160)",
            shorefix_lut::MAX_MAP_LEVELS
        )));
    }
    let mut out: Vec<MapLevel> = Vec::new();
    for tok in list.split(',') {
        let tok = tok.trim();
        if tok.is_empty() {
            return Err(bad(format!(
                "empty entry in {list:?}: give metres separated by commas, e.g. -0.5,0,0.5"
            )));
        }
        let level: f64 = tok
            .parse()
            .map_err(|_| bad(format!("{tok:?} is not a number of metres")))?;
        if !level.is_finite() {
            return Err(bad(format!("{tok:?} is not a finite number")));
        }
        if let Some(prev) = out.last() {
            if level <= prev.level {
                return Err(bad(format!(
                    "levels must increase strictly: {level} follows {}",
                    prev.level
                )));
            }
        }
        let level_h = reference.to_ellipsoidal(level, n);
        if level_h >= camera_h_m {
            return Err(bad(format!(
                "level {level} m ({level_h} m ellipsoidal) is at or above the camera ({camera_h_m} m ellipsoidal)"
            )));
        }
        out.push(MapLevel { level, level_h });
    }
    Ok(out)
}

/// `lut --water-levels`: one part per level.
fn run_levels(args: &Args, list: &str) -> Result<(), CliError> {
    let (camera, toml_text, parsed) = super::load_camera_parsed(&args.camera)?;
    check_output(args, &parsed)?;
    let reference = parsed.surface_reference;
    let undulation = parsed.undulation;
    let levels = parse_levels(
        list,
        reference,
        undulation.as_ref().map(|u| u.n_m),
        camera.config().pose.camera.h_m,
    )?;
    let bar = progress_bar(u64::from(camera.lens().height));
    let g = bar.suspend(|| Generator::choose(args.backend))?;
    let start = Instant::now();
    let mut lines = Vec::with_capacity(levels.len());
    let mut pixels = 0;
    write_exr_levels(
        &args.output,
        &camera,
        &toml_text,
        &levels,
        args.compression,
        &mut |k, cam, channels| {
            bar.reset();
            bar.set_message(format!("level {}", levels[k].level));
            g.fill(cam, channels, &bar)
                .map_err(|e| shorefix_lut::LutError::Io(e.0))?;
            let s = channels.stats();
            pixels = s.pixels;
            lines.push(format!(
                "{}: level {} m ({} m ellipsoidal): {:.2} % valid, range {} m",
                args.output.display(),
                levels[k].level,
                levels[k].level_h,
                100.0 * s.valid_fraction(),
                range_text(&s),
            ));
            Ok(())
        },
        &mut |_| {},
    )?;
    bar.finish_and_clear();
    let lens = camera.lens();
    lines.push(format!(
        "{}: {} levels, {}x{} = {pixels} pixels each, {} backend, {}, total {}",
        args.output.display(),
        levels.len(),
        lens.width,
        lens.height,
        g.name(),
        args.compression,
        secs(start.elapsed()),
    ));
    crate::output::emit_report(&(lines.join("\n") + "\n"), &args.output)
}
