//! # shorefix-gpu
//!
//! Documentation: `docs/map.md` (the map), `docs/accuracy.md` (its bound against the core).
//!
//! Full-frame lookup maps (`docs/map.md`) on the GPU: a wgpu compute pipeline over
//! `shaders/lut.wgsl` that evaluates the whole `locate` pipeline for every
//! pixel — distortion inverse, rotation, surface crossing with curvature and
//! refraction, geodetic result, range, footprint — and fills the seven map
//! channels, f32, in this order: [`CHANNELS`] = lat, lon (degrees), east,
//! north (metres in the ENU of [`Camera::frame`]), range, footprint_along,
//! footprint_cross (metres). A pixel with no crossing (or no convergence) is
//! NaN in every channel. LUT pixel (i, j) is pixel centre (u, v) = (i, j).
//!
//! ```no_run
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let camera: shorefix_core::Camera = unimplemented!();
//! let gpu = shorefix_gpu::GpuGenerator::new()?; // GpuError::NoAdapter → use the CPU
//! let n = (camera.lens().width * camera.lens().height) as usize;
//! let mut planes = vec![vec![0.0f32; n]; 7];
//! let [lat, lon, e, nn, r, fa, fc] = planes.as_mut_slice() else { unreachable!() };
//! gpu.generate(&camera, [lat, lon, e, nn, r, fa, fc], &mut |rows| eprintln!("{rows} rows"))?;
//! # Ok(()) }
//! ```
//!
//! ## Precision
//!
//! GPUs are f32 machines and f32 ECEF is 0.5 m coarse, so the kernel works in
//! the camera's local frame with every step in a well-conditioned local form
//! ([`uniform`] has the derivation; the shader's header the pipeline). No f64
//! is used on the device, so every adapter runs the same code: measured on
//! lavapipe over every pixel of the test cameras, east/north and range are
//! within max(1 cm, 1 % of the pixel's along-range footprint) of the f64 core
//! ([`Camera::locate`]) with a wide margin (`tests/precision.rs` prints the
//! worst case per camera; `BENCHMARKS.md` records it). lat/lon are f32 in
//! a map; east/north are the precise channels.
//!
//! ## Large frames and memory
//!
//! The frame is cut into tiles of whole rows (and, past the device's
//! `max_compute_workgroups_per_dimension`, of columns) of at most
//! [`TILE_BYTES_MAX`] of output each. Two tiles are in flight: while the
//! device computes one, the host copies the other's mapped staging buffer
//! straight into the caller's slices. Host memory beyond the caller's
//! channels is four tile buffers (two storage, two staging), bounded whatever
//! the frame size. Buffer-to-buffer copies need only
//! [`wgpu::COPY_BUFFER_ALIGNMENT`] (4 bytes, which f32 rows satisfy);
//! `COPY_BYTES_PER_ROW_ALIGNMENT` applies to texture copies, which are not
//! used.

pub mod uniform;

use std::fmt;
use std::sync::mpsc;

use shorefix_core::Camera;
use uniform::{CameraUniform, TileUniform};

/// The kernel's WGSL source (`shaders/lut.wgsl`: the file lives in this
/// crate, `crates/shorefix-gpu/shaders/`, so that the published package
/// carries it; `shaders/` at the repository root is a link to that folder).
pub const SHADER_SOURCE: &str = include_str!("../shaders/lut.wgsl");

/// The output channels in the map file's order.
pub const CHANNELS: [&str; 7] = [
    "lat",
    "lon",
    "east",
    "north",
    "range",
    "footprint_along",
    "footprint_cross",
];

/// Upper bound of one tile's output, bytes (each of the two storage and two
/// staging buffers is at most this). 16 MiB: 78 rows of an 8K frame, small
/// against any device's `max_storage_buffer_binding_size` (128 MiB in
/// wgpu's downlevel limits) and against host memory.
pub const TILE_BYTES_MAX: u64 = 16 << 20;

/// The kernel's `@workgroup_size(8, 8, 1)`.
const WORKGROUP: u32 = 8;
/// Bytes of output per pixel: seven f32 channels.
const BYTES_PER_PIXEL: u64 = 7 * 4;

/// Why a GPU map could not be made.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum GpuError {
    /// No GPU adapter (no driver, no device): fall back to the CPU generator.
    NoAdapter(String),
    /// The adapter would not give a device with the required limits.
    Device(String),
    /// The shader or pipeline was rejected by the device.
    Pipeline(String),
    /// A tiling that the device's limits do not allow.
    Plan(String),
    /// An output slice does not hold width × height values.
    OutputLength {
        /// The channel (its name in the map file).
        channel: &'static str,
        /// width × height.
        expected: usize,
        /// The slice's length.
        actual: usize,
    },
    /// The device failed while computing or reading back (out of memory,
    /// device lost, mapping failed).
    Readback(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(why) => write!(f, "no GPU adapter: {why}"),
            GpuError::Device(why) => write!(f, "GPU device: {why}"),
            GpuError::Pipeline(why) => write!(f, "GPU pipeline: {why}"),
            GpuError::Plan(why) => write!(f, "GPU tiling: {why}"),
            GpuError::OutputLength {
                channel,
                expected,
                actual,
            } => write!(
                f,
                "output channel {channel}: {actual} values, expected width × height = {expected}"
            ),
            GpuError::Readback(why) => write!(f, "GPU readback: {why}"),
        }
    }
}

impl std::error::Error for GpuError {}

/// How a frame is cut into dispatches.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TilePlan {
    /// Columns per tile (the frame width unless that exceeds the device's
    /// workgroup-count limit).
    pub cols: u32,
    /// Rows per tile.
    pub rows: u32,
}

impl TilePlan {
    /// The plan for a `width` × `height` frame under `limits`: tiles of at
    /// most [`TILE_BYTES_MAX`] (and the device's buffer limits) of output,
    /// with ⌈cols/8⌉ and ⌈rows/8⌉ workgroups within
    /// `max_compute_workgroups_per_dimension`.
    #[must_use]
    pub fn new(width: u32, height: u32, limits: &wgpu::Limits) -> Self {
        let max_groups = limits.max_compute_workgroups_per_dimension.max(1);
        let max_extent = max_groups.saturating_mul(WORKGROUP);
        let budget = TILE_BYTES_MAX
            .min(limits.max_storage_buffer_binding_size)
            .min(limits.max_buffer_size);
        let max_pixels = (budget / BYTES_PER_PIXEL).max(1);
        let cols = width.min(max_extent).max(1);
        let rows = (max_pixels / u64::from(cols)).clamp(1, u64::from(height.max(1)));
        let rows = (rows as u32).min(max_extent);
        Self { cols, rows }
    }

    /// Bytes of one tile's output.
    #[must_use]
    pub fn tile_bytes(&self) -> u64 {
        u64::from(self.cols) * u64::from(self.rows) * BYTES_PER_PIXEL
    }
}

/// A headless GPU lookup-map generator: one device, one compiled pipeline.
pub struct GpuGenerator {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::ComputePipeline,
    layout: wgpu::BindGroupLayout,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    shader_f64: bool,
}

impl fmt::Debug for GpuGenerator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GpuGenerator")
            .field("adapter", &self.describe())
            .finish()
    }
}

/// One of the two in-flight tile slots.
struct Slot {
    tile: wgpu::Buffer,
    storage: wgpu::Buffer,
    staging: wgpu::Buffer,
    bind: wgpu::BindGroup,
}

/// A submitted tile waiting for readback.
struct Pending {
    slot: usize,
    col0: u32,
    row0: u32,
    cols: u32,
    rows: u32,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
}

/// The adapter [`GpuGenerator::new`] takes (wgpu's environment options apply).
fn request_adapter() -> Result<wgpu::Adapter, GpuError> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::HighPerformance,
        force_fallback_adapter: false,
        compatible_surface: None,
        apply_limit_buckets: false,
    }))
    .map_err(|e| GpuError::NoAdapter(e.to_string()))
}

/// The adapter [`GpuGenerator::new`] would use, without creating a device or
/// compiling the kernel: a cheap look before choosing a backend.
/// [`GpuError::NoAdapter`] when there is none.
pub fn probe() -> Result<wgpu::AdapterInfo, GpuError> {
    Ok(request_adapter()?.get_info())
}

/// The `auto` backend's rule, shared by every front end: a hardware GPU
/// when there is one (`Ok(Ok(generator))`); the CPU when there is no adapter
/// or only a software one (`Ok(Err(reason))`, e.g. "no GPU adapter" or
/// "only a software GPU (llvmpipe …)", to be said in one line); an error when
/// a GPU exists but fails — never a silent switch to the CPU.
pub fn auto() -> Result<Result<GpuGenerator, String>, GpuError> {
    match probe() {
        Ok(info) if is_software(&info) => Ok(Err(format!("only a software GPU ({})", info.name))),
        Ok(_) => match GpuGenerator::new() {
            Ok(g) => Ok(Ok(g)),
            Err(GpuError::NoAdapter(_)) => Ok(Err("no GPU adapter".to_owned())),
            Err(e) => Err(e),
        },
        Err(GpuError::NoAdapter(_)) => Ok(Err("no GPU adapter".to_owned())),
        Err(e) => Err(e),
    }
}

/// True for an adapter that is a software rasterizer on the host's CPU
/// (`wgpu::DeviceType::Cpu`: Mesa's lavapipe/llvmpipe, SwiftShader), which
/// makes maps slower than the CPU backend on the same cores.
#[must_use]
pub fn is_software(info: &wgpu::AdapterInfo) -> bool {
    info.device_type == wgpu::DeviceType::Cpu
}

impl GpuGenerator {
    /// The first high-performance adapter wgpu finds (Vulkan, Metal or
    /// DX12; wgpu's environment options such as `WGPU_BACKEND` apply), a
    /// device with wgpu's downlevel limits, and the compiled kernel. [`GpuError::NoAdapter`] when there is
    /// no adapter at all, so a caller can fall back to the CPU.
    pub fn new() -> Result<Self, GpuError> {
        let adapter = request_adapter()?;
        let info = adapter.get_info();
        let shader_f64 = adapter.features().contains(wgpu::Features::SHADER_F64);
        let required_limits = wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("shorefix-gpu"),
            required_features: wgpu::Features::empty(),
            required_limits: required_limits.clone(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::MemoryUsage,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lut.wgsl"),
            source: wgpu::ShaderSource::Wgsl(SHADER_SOURCE.into()),
        });
        let uniform_entry = |binding| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lut"),
            entries: &[
                uniform_entry(0),
                uniform_entry(1),
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: false },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lut"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("lut"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions::default(),
            cache: None,
        });
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Pipeline(err.to_string()));
        }
        Ok(Self {
            device,
            queue,
            pipeline,
            layout,
            info,
            limits: required_limits,
            shader_f64,
        })
    }

    /// The adapter (name, backend, driver).
    #[must_use]
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// The adapter's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    #[must_use]
    pub fn adapter_name(&self) -> &str {
        &self.info.name
    }

    /// The backend in use (Vulkan, Metal, Dx12).
    #[must_use]
    pub fn backend(&self) -> wgpu::Backend {
        self.info.backend
    }

    /// One line for logs and the CLI: name, backend, driver.
    #[must_use]
    pub fn describe(&self) -> String {
        let i = &self.info;
        let mut s = format!("{} ({:?}", i.name, i.backend);
        if !i.driver_info.is_empty() {
            s.push_str(", ");
            s.push_str(&i.driver_info);
        }
        s.push(')');
        s
    }

    /// Whether the adapter offers `SHADER_F64`. Informational: the kernel is
    /// f32-only and meets the precision requirement without it.
    #[must_use]
    pub fn has_shader_f64(&self) -> bool {
        self.shader_f64
    }

    /// The device limits the generator asked for (wgpu's downlevel limits).
    #[must_use]
    pub fn limits(&self) -> &wgpu::Limits {
        &self.limits
    }

    /// The tiling [`GpuGenerator::generate`] uses for a `width` × `height` frame.
    #[must_use]
    pub fn plan(&self, width: u32, height: u32) -> TilePlan {
        TilePlan::new(width, height, &self.limits)
    }

    /// Fills the seven channels of `camera`'s lookup map (order
    /// [`CHANNELS`]; each row-major, width × height values, pixel (i, j) at
    /// index j · width + i). `progress` is called with the number of rows
    /// finished (monotonic, ending at height; with column tiles, a row
    /// counts when its last tile is in).
    pub fn generate(
        &self,
        camera: &Camera,
        out: [&mut [f32]; 7],
        progress: &mut dyn FnMut(u32),
    ) -> Result<(), GpuError> {
        let lens = camera.lens();
        let plan = self.plan(lens.width, lens.height);
        self.generate_tiled(camera, plan, out, progress)
    }

    /// [`GpuGenerator::generate`] with an explicit tiling (the result is the
    /// same for every plan; tests use small tiles to exercise column tiles).
    /// [`GpuError::Plan`] when the plan exceeds the device's limits.
    pub fn generate_tiled(
        &self,
        camera: &Camera,
        plan: TilePlan,
        out: [&mut [f32]; 7],
        progress: &mut dyn FnMut(u32),
    ) -> Result<(), GpuError> {
        let lens = camera.lens();
        let max_extent = self
            .limits
            .max_compute_workgroups_per_dimension
            .saturating_mul(WORKGROUP);
        if plan.cols == 0
            || plan.rows == 0
            || plan.cols > max_extent
            || plan.rows > max_extent
            || plan.tile_bytes()
                > self
                    .limits
                    .max_storage_buffer_binding_size
                    .min(self.limits.max_buffer_size)
        {
            return Err(GpuError::Plan(format!(
                "{}x{} tiles exceed the device limits",
                plan.cols, plan.rows
            )));
        }
        let (width, height) = (lens.width, lens.height);
        let expected = width as usize * height as usize;
        for (ch, o) in out.iter().enumerate() {
            if o.len() != expected {
                return Err(GpuError::OutputLength {
                    channel: CHANNELS[ch],
                    expected,
                    actual: o.len(),
                });
            }
        }
        let mut out = out;
        let tile_bytes = plan.tile_bytes();

        let scope = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let camera_buf =
            self.uniform_buffer("camera", bytemuck::bytes_of(&CameraUniform::new(camera)));
        let slots: Vec<Slot> = (0..2).map(|_| self.slot(&camera_buf, tile_bytes)).collect();
        if let Some(err) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Readback(err.to_string()));
        }

        let mut tiles = Vec::new();
        for row0 in (0..height).step_by(plan.rows as usize) {
            for col0 in (0..width).step_by(plan.cols as usize) {
                tiles.push((
                    col0,
                    row0,
                    plan.cols.min(width - col0),
                    plan.rows.min(height - row0),
                ));
            }
        }

        let mut pending: Option<Pending> = None;
        for (k, &(col0, row0, cols, rows)) in tiles.iter().enumerate() {
            let slot = k % 2;
            let next = self.submit(&slots[slot], slot, col0, row0, cols, rows);
            if let Some(p) = pending.take() {
                self.read_back(&slots[p.slot], p, width, &mut out, progress)?;
            }
            pending = Some(next);
        }
        if let Some(p) = pending.take() {
            self.read_back(&slots[p.slot], p, width, &mut out, progress)?;
        }
        Ok(())
    }

    fn uniform_buffer(&self, label: &str, bytes: &[u8]) -> wgpu::Buffer {
        let buf = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: bytes.len() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&buf, 0, bytes);
        buf
    }

    fn slot(&self, camera_buf: &wgpu::Buffer, tile_bytes: u64) -> Slot {
        let tile = self.uniform_buffer("tile", bytemuck::bytes_of(&TileUniform { origin: [0; 4] }));
        let storage = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lut tile"),
            size: tile_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("lut staging"),
            size: tile_bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("lut"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: camera_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: tile.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: storage.as_entire_binding(),
                },
            ],
        });
        Slot {
            tile,
            storage,
            staging,
            bind,
        }
    }

    /// Encodes and submits one tile: dispatch, copy to staging, map request.
    fn submit(
        &self,
        slot: &Slot,
        index: usize,
        col0: u32,
        row0: u32,
        cols: u32,
        rows: u32,
    ) -> Pending {
        self.queue.write_buffer(
            &slot.tile,
            0,
            bytemuck::bytes_of(&TileUniform {
                origin: [col0, row0, cols, rows],
            }),
        );
        let bytes = u64::from(cols) * u64::from(rows) * BYTES_PER_PIXEL;
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("lut") });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("lut"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &slot.bind, &[]);
            pass.dispatch_workgroups(cols.div_ceil(WORKGROUP), rows.div_ceil(WORKGROUP), 1);
        }
        encoder.copy_buffer_to_buffer(&slot.storage, 0, &slot.staging, 0, bytes);
        let submission = self.queue.submit([encoder.finish()]);
        let (tx, rx) = mpsc::channel();
        slot.staging
            .slice(..bytes)
            .map_async(wgpu::MapMode::Read, move |r| {
                // The receiver lives until the readback; a send error only
                // means the generation was abandoned.
                let _ = tx.send(r);
            });
        Pending {
            slot: index,
            col0,
            row0,
            cols,
            rows,
            submission,
            mapped: rx,
        }
    }

    /// Waits for one tile and copies it into the caller's channels.
    fn read_back(
        &self,
        slot: &Slot,
        p: Pending,
        width: u32,
        out: &mut [&mut [f32]; 7],
        progress: &mut dyn FnMut(u32),
    ) -> Result<(), GpuError> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(p.submission),
                timeout: None,
            })
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        p.mapped
            .recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        let tile_px = p.cols as usize * p.rows as usize;
        let bytes = tile_px as u64 * BYTES_PER_PIXEL;
        {
            let view = slot
                .staging
                .slice(..bytes)
                .get_mapped_range()
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            // Mapped ranges start at MAP_ALIGNMENT (8 bytes) in the buffer,
            // and the mapping itself is at least that aligned in practice;
            // should a backend hand out a misaligned view, decode it instead.
            let decoded: Vec<f32>;
            let data: &[f32] = match bytemuck::try_cast_slice(&view) {
                Ok(d) => d,
                Err(_) => {
                    decoded = view
                        .chunks_exact(4)
                        .map(|b| f32::from_ne_bytes([b[0], b[1], b[2], b[3]]))
                        .collect();
                    &decoded
                }
            };
            let (cols, w) = (p.cols as usize, width as usize);
            for (ch, plane) in out.iter_mut().enumerate() {
                let src = &data[ch * tile_px..(ch + 1) * tile_px];
                for r in 0..p.rows as usize {
                    let dst0 = (p.row0 as usize + r) * w + p.col0 as usize;
                    plane[dst0..dst0 + cols].copy_from_slice(&src[r * cols..(r + 1) * cols]);
                }
            }
        }
        slot.staging.unmap();
        if p.col0 + p.cols == width {
            progress(p.row0 + p.rows);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu::naga;

    fn shader_dir() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
    }

    fn validate(name: &str, source: &str) -> (naga::Module, naga::valid::ModuleInfo) {
        let module = naga::front::wgsl::parse_str(source)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
        // No optional capabilities: the kernel must run on every adapter.
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(source)));
        (module, info)
    }

    /// Every shader in `shaders/` parses and validates (no device needed).
    #[test]
    fn every_shader_validates() {
        let mut n = 0;
        for entry in std::fs::read_dir(shader_dir()).expect("shaders/ exists") {
            let path = entry.expect("readable entry").path();
            if path.extension().and_then(|e| e.to_str()) == Some("wgsl") {
                let src = std::fs::read_to_string(&path).expect("readable shader");
                validate(&path.display().to_string(), &src);
                n += 1;
            }
        }
        assert!(n >= 1, "no .wgsl file in shaders/");
    }

    /// The compiled-in source is the file in `shaders/`.
    #[test]
    fn embedded_source_is_the_file() {
        let file = std::fs::read_to_string(shader_dir().join("lut.wgsl")).expect("lut.wgsl");
        assert_eq!(file, SHADER_SOURCE);
    }

    /// The WGSL structs and the Rust uniforms have the same size and field
    /// offsets ("must be kept in sync", checked).
    #[test]
    fn uniform_layout_matches_wgsl() {
        let (module, _) = validate("lut.wgsl", SHADER_SOURCE);
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).expect("layout");
        let find = |name: &str| {
            module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(name))
                .unwrap_or_else(|| panic!("struct {name} in lut.wgsl"))
        };
        for (name, size, fields) in [
            ("Camera", core::mem::size_of::<CameraUniform>(), 21),
            ("Tile", core::mem::size_of::<TileUniform>(), 1),
        ] {
            let (handle, ty) = find(name);
            assert_eq!(layouter[handle].size as usize, size, "{name} size");
            let naga::TypeInner::Struct { members, .. } = &ty.inner else {
                panic!("{name} is a struct")
            };
            assert_eq!(members.len(), fields, "{name} fields");
            for (i, m) in members.iter().enumerate() {
                assert_eq!(m.offset as usize, 16 * i, "{name}.{:?}", m.name);
            }
        }
    }

    #[test]
    fn tile_plan_respects_limits() {
        let limits = wgpu::Limits::downlevel_defaults();
        let p = TilePlan::new(7680, 4320, &limits);
        assert_eq!(p.cols, 7680);
        assert!(p.tile_bytes() <= TILE_BYTES_MAX);
        assert!(p.rows >= 1 && p.rows.div_ceil(8) <= limits.max_compute_workgroups_per_dimension);
        // A device with a tiny workgroup-count limit gets column tiles.
        let small = wgpu::Limits {
            max_compute_workgroups_per_dimension: 16,
            ..limits
        };
        let q = TilePlan::new(7680, 4320, &small);
        assert_eq!((q.cols, q.rows), (128, 128));
    }
}
