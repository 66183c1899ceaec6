//! Cortex-M4F firmware that links the prebuilt `libshorefix_ffi.a` (the C ABI,
//! as a C firmware would) and prints, over semihosting:
//!
//! - the `locate` and `project` lines of the scenario of
//!   `examples/c/example.c`, every f64 as `0x` + its 16 hex digits of IEEE 754
//!   bits (exact), which `scripts/test-ffi.sh` compares with the host's
//!   answers;
//! - the `uncertainty` lines (`sf_locate_with_uncertainty`) of the
//!   same pixels;
//! - `# stack sf_locate <bytes>` and `# stack sf_locate_with_uncertainty
//!   <bytes>`: the peak stack of one call of each, by stack painting;
//! - `# heap none`: nothing here or in the library allocates (there is no
//!   allocator to call).
//!
//! The lines are put together byte by byte ([`Out`]) and written with the
//! semihosting `SYS_WRITE` call: no `core::fmt` (its formatting machinery
//! costs about 2 KiB of flash) is linked.
//!
//! Runs in `qemu-system-arm -machine mps2-an386` (`cargo run --release`).
#![no_std]
#![no_main]

use core::ffi::c_char;
use core::mem::MaybeUninit;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};

// ---- The C ABI, declared as in include/shorefix.h (layouts mirrored) ----

/// `SfStatus`: `SF_STATUS_OK` is 4000.
type SfStatus = u32;
const SF_STATUS_OK: SfStatus = 4000;
const SF_STATUS_OUTSIDE_IMAGE: SfStatus = 4003;
const SF_CAMERA_WORDS: usize = 128;

#[repr(C)]
#[derive(Clone, Copy)]
struct SfGeodetic {
    lat_deg: f64,
    lon_deg: f64,
    h_m: f64,
}
#[repr(C)]
struct SfEllipsoid {
    a_m: f64,
    inv_f: f64,
}
#[repr(C)]
struct SfLens {
    width: u32,
    height: u32,
    fx: f64,
    fy: f64,
    cx: f64,
    cy: f64,
    skew: f64,
    distortion: [f64; 8],
}
#[repr(C)]
struct SfPose {
    kind: u32,
    camera: SfGeodetic,
    target: SfGeodetic,
    yaw_deg: f64,
    pitch_deg: f64,
    roll_deg: f64,
}
#[repr(C)]
struct SfSurface {
    model: u32,
    normal: u32,
    height_given: u32,
    height_m: f64,
    refraction: f64,
}
#[repr(C)]
struct SfCameraConfig {
    ellipsoid: SfEllipsoid,
    lens: SfLens,
    pose: SfPose,
    surface: SfSurface,
}
#[repr(C)]
struct SfFix {
    lat_deg: f64,
    lon_deg: f64,
    h_m: f64,
    range_m: f64,
    east_m: f64,
    north_m: f64,
    footprint_along_m: f64,
    footprint_cross_m: f64,
    d_east_d_level: f64,
    d_north_d_level: f64,
}
#[repr(C)]
struct SfSigmas {
    px: f64,
    yaw_deg: f64,
    pitch_deg: f64,
    roll_deg: f64,
    camera_h_m: f64,
    water_m: f64,
}
#[repr(C)]
struct SfUncertainty {
    sigma_along_m: f64,
    sigma_cross_m: f64,
    covariance_en: [[f64; 2]; 2],
}
#[repr(C)]
struct SfPixel {
    u: f64,
    v: f64,
}
#[repr(C)]
struct SfCamera {
    opaque: [u64; SF_CAMERA_WORDS],
}

extern "C" {
    fn sf_camera_config_default(config: *mut SfCameraConfig) -> SfStatus;
    fn sf_camera_init(camera: *mut SfCamera, config: *const SfCameraConfig) -> SfStatus;
    fn sf_camera_size() -> usize;
    fn sf_locate(camera: *const SfCamera, u: f64, v: f64, fix: *mut SfFix) -> SfStatus;
    fn sf_locate_with_uncertainty(
        camera: *const SfCamera,
        u: f64,
        v: f64,
        sigmas: *const SfSigmas,
        fix: *mut SfFix,
        uncertainty: *mut SfUncertainty,
    ) -> SfStatus;
    fn sf_project(
        camera: *const SfCamera,
        lat_deg: f64,
        lon_deg: f64,
        h_m: f64,
        pixel: *mut SfPixel,
    ) -> SfStatus;
    fn sf_status_str(status: u32) -> *const c_char;
}

// ---- The scenario (the same as examples/c/example.c) ----

const PIXELS: [(f64, f64); 8] = [
    (961.25, 538.75),
    (100.5, 1000.25),
    (1800.75, 700.5),
    (960.0, 620.0),
    (0.0, 1079.0),
    (1919.0, 1079.0),
    (480.5, 560.25),
    (960.0, 10.0),
];
const SIGMAS: SfSigmas = SfSigmas {
    px: 0.5,
    yaw_deg: 0.011,
    pitch_deg: 0.023,
    roll_deg: 0.037,
    camera_h_m: 0.13,
    water_m: 0.29,
};
const POINTS: [(f64, f64, f64); 6] = [
    (54.5420, 18.5900, 31.4),
    (54.5400, 18.5800, 31.4),
    (54.5500, 18.6100, 31.4),
    (54.5250, 18.5400, 31.4),
    (54.5330, 18.6000, 31.4),
    (54.5420, 18.5900, 1.0e8),
];

fn gdynia(c: &mut SfCameraConfig) {
    c.lens.width = 1920;
    c.lens.height = 1080;
    c.lens.fx = 2201.5;
    c.lens.fy = 2198.25;
    c.lens.cx = 961.25;
    c.lens.cy = 538.75;
    c.lens.distortion = [-0.12, 0.03, 1e-4, -2e-4, 0.0, 0.0, 0.0, 0.0];
    c.pose.camera = SfGeodetic {
        lat_deg: 54.5330,
        lon_deg: 18.5630,
        h_m: 73.0,
    };
    c.pose.target = SfGeodetic {
        lat_deg: 54.5420,
        lon_deg: 18.5900,
        h_m: 31.4,
    };
    c.surface.refraction = 0.13;
}

// ---- Output ----

/// Room of a line buffer: the longest line (`locate`, two pixel coordinates,
/// a status word, ten numbers) is about 240 bytes; a longer one is written
/// in pieces.
const LINE_BYTES: usize = 256;

/// Semihosting output, one line buffered at a time.
struct Out {
    stream: Option<hio::HostStream>,
    buf: [u8; LINE_BYTES],
    len: usize,
}

impl Out {
    fn new() -> Self {
        Out {
            stream: hio::hstdout().ok(),
            buf: [0; LINE_BYTES],
            len: 0,
        }
    }

    /// Writes out what is buffered (nothing happens without a host stream).
    fn flush(&mut self) {
        if let Some(s) = self.stream.as_mut() {
            // A failed write has nowhere to be reported; the host then sees
            // the output short and its comparison fails.
            let _ = s.write_all(&self.buf[..self.len]);
        }
        self.len = 0;
    }

    fn bytes(&mut self, b: &[u8]) -> &mut Self {
        for &c in b {
            if self.len == LINE_BYTES {
                self.flush();
            }
            self.buf[self.len] = c;
            self.len += 1;
        }
        self
    }

    /// ` 0x` and the 16 lower-case hex digits of `x`'s IEEE 754 bits.
    fn hex(&mut self, x: f64) -> &mut Self {
        let bits = x.to_bits();
        let mut d = *b" 0x0000000000000000";
        for (i, c) in d[3..].iter_mut().enumerate() {
            *c = b"0123456789abcdef"[((bits >> (60 - 4 * i)) & 0xf) as usize];
        }
        self.bytes(&d)
    }

    /// `n` in decimal.
    fn dec(&mut self, mut n: usize) -> &mut Self {
        let mut d = [0u8; 20];
        let mut i = d.len();
        loop {
            i -= 1;
            d[i] = b'0' + (n % 10) as u8;
            n /= 10;
            if n == 0 {
                break;
            }
        }
        self.bytes(&d[i..])
    }

    /// A space and a NUL-terminated static string from the library.
    fn c_str(&mut self, p: *const c_char) -> &mut Self {
        // SAFETY: sf_status_str returns a static NUL-terminated string.
        let s = unsafe { core::ffi::CStr::from_ptr(p) };
        self.bytes(b" ").bytes(s.to_bytes())
    }

    /// Ends the line and writes it.
    fn end(&mut self) {
        self.bytes(b"\n");
        self.flush();
    }
}

fn fail(out: &mut Out, what: &str) -> ! {
    out.bytes(b"# FAIL ").bytes(what.as_bytes()).end();
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}

// ---- Stack measurement: paint, call, find the deepest overwritten word ----

const PAINT: u32 = 0xA5A5_5A5A;
/// How far below the caller's stack pointer the paint goes (the stack is the
/// top of the 256 KiB RAM, so this much is free below `main`'s frame).
const PAINT_BYTES: usize = 16 * 1024;

/// A call measured by [`stack_bytes`]; the outputs live in its frame.
type Measured = fn(&SfCamera, *mut SfFix, *mut SfUncertainty) -> SfStatus;

/// One `sf_locate` of the stack measurement.
fn one_locate(camera: &SfCamera, fix: *mut SfFix, _: *mut SfUncertainty) -> SfStatus {
    // SAFETY: valid camera and out-pointer.
    unsafe { sf_locate(camera, 100.5, 1000.25, fix) }
}

/// One `sf_locate_with_uncertainty` of the stack measurement.
fn one_uncertainty(camera: &SfCamera, fix: *mut SfFix, unc: *mut SfUncertainty) -> SfStatus {
    // SAFETY: valid camera, σ and out-pointers.
    unsafe { sf_locate_with_uncertainty(camera, 100.5, 1000.25, &SIGMAS, fix, unc) }
}

/// Bytes of stack below this function's frame that one `call` used (its
/// frames — a trampoline of a few bytes, then the library's — and what they
/// call: libm, compiler-builtins' soft f64).
#[inline(never)]
fn stack_bytes(out: &mut Out, camera: &SfCamera, call: Measured) -> usize {
    let mut fix = MaybeUninit::<SfFix>::uninit();
    let mut unc = MaybeUninit::<SfUncertainty>::uninit();
    let sp: usize;
    // SAFETY: reads the stack pointer; no memory access.
    unsafe { core::arch::asm!("mov {}, sp", out(reg) sp) };
    let top = sp - 16; // leave a margin under the live frame
    let bottom = top - PAINT_BYTES;
    let mut p = bottom;
    while p < top {
        // SAFETY: [bottom, top) is unused stack below the live frames, and
        // no interrupts are enabled that could use it meanwhile.
        unsafe { (p as *mut u32).write_volatile(PAINT) };
        p += 4;
    }
    if call(camera, fix.as_mut_ptr(), unc.as_mut_ptr()) != SF_STATUS_OK {
        fail(out, "the call of the stack measurement");
    }
    let mut q = bottom;
    // SAFETY: as above; reading back the painted words.
    while q < top && unsafe { (q as *const u32).read_volatile() } == PAINT {
        q += 4;
    }
    if q == bottom {
        fail(out, "stack paint overrun: raise PAINT_BYTES");
    }
    sp - q
}

#[entry]
fn main() -> ! {
    let out = &mut Out::new();
    // SAFETY: plain calls with valid pointers; outputs read only after OK.
    unsafe {
        if sf_camera_size() != core::mem::size_of::<SfCamera>() {
            fail(out, "sizeof(SfCamera) differs from the library's");
        }
        let mut config = MaybeUninit::<SfCameraConfig>::uninit();
        if sf_camera_config_default(config.as_mut_ptr()) != SF_STATUS_OK {
            fail(out, "sf_camera_config_default");
        }
        let mut config = config.assume_init();
        gdynia(&mut config);
        let mut camera = MaybeUninit::<SfCamera>::uninit();
        let s = sf_camera_init(camera.as_mut_ptr(), &config);
        if s != SF_STATUS_OK {
            out.c_str(sf_status_str(s));
            fail(out, "sf_camera_init");
        }
        let camera = camera.assume_init_ref();

        for (u, v) in PIXELS {
            let mut f = MaybeUninit::<SfFix>::uninit();
            let s = sf_locate(camera, u, v, f.as_mut_ptr());
            out.bytes(b"locate").hex(u).hex(v).c_str(sf_status_str(s));
            if s == SF_STATUS_OK {
                let f = f.assume_init_ref();
                for x in [
                    f.lat_deg,
                    f.lon_deg,
                    f.h_m,
                    f.range_m,
                    f.east_m,
                    f.north_m,
                    f.footprint_along_m,
                    f.footprint_cross_m,
                    f.d_east_d_level,
                    f.d_north_d_level,
                ] {
                    out.hex(x);
                }
            }
            out.end();
        }
        for (u, v) in PIXELS {
            let mut f = MaybeUninit::<SfFix>::uninit();
            let mut e = MaybeUninit::<SfUncertainty>::uninit();
            let s =
                sf_locate_with_uncertainty(camera, u, v, &SIGMAS, f.as_mut_ptr(), e.as_mut_ptr());
            out.bytes(b"uncertainty")
                .hex(u)
                .hex(v)
                .c_str(sf_status_str(s));
            if s == SF_STATUS_OK {
                let e = e.assume_init_ref();
                let [[ee, en], [ne, nn]] = e.covariance_en;
                for x in [e.sigma_along_m, e.sigma_cross_m, ee, en, ne, nn] {
                    out.hex(x);
                }
            }
            out.end();
        }
        for (lat, lon, h) in POINTS {
            let mut p = MaybeUninit::<SfPixel>::uninit();
            let s = sf_project(camera, lat, lon, h, p.as_mut_ptr());
            out.bytes(b"project")
                .hex(lat)
                .hex(lon)
                .hex(h)
                .c_str(sf_status_str(s));
            if s == SF_STATUS_OK || s == SF_STATUS_OUTSIDE_IMAGE {
                let p = p.assume_init_ref();
                out.hex(p.u).hex(p.v);
            }
            out.end();
        }
        let n = stack_bytes(out, camera, one_locate);
        out.bytes(b"# stack sf_locate ").dec(n).end();
        let n = stack_bytes(out, camera, one_uncertainty);
        out.bytes(b"# stack sf_locate_with_uncertainty ")
            .dec(n)
            .end();
        out.bytes(b"# heap none").end();
    }
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(_info: &core::panic::PanicInfo) -> ! {
    if let Ok(mut s) = hio::hstdout() {
        let _ = s.write_all(b"# FAIL panic\n");
    }
    debug::exit(debug::EXIT_FAILURE);
    loop {
        cortex_m::asm::wfi();
    }
}
