//! The lookup-map part of the C ABI (`sf_lut_*`, feature `lut`) called as C
//! calls it, checked against `shorefix_lut::Lut`: the same samples to the
//! bit, one status per open fault with its message, nothing written on
//! failure, and no panic on truncated or byte-flipped maps.
#![cfg(feature = "lut")]
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

mod support;

use std::ffi::{c_char, CStr, CString};
use std::mem::MaybeUninit;
use std::path::Path;

use shorefix_ffi::*;
use shorefix_lut::{Lut, LutError};
use support::fixtures;

fn open(path: &Path) -> (SfStatus, *mut SfLut, String) {
    let c = CString::new(path.to_str().unwrap()).unwrap();
    let mut lut: *mut SfLut = std::ptr::null_mut();
    let mut msg = [0x55 as c_char; 512];
    // SAFETY: valid path, buffer and out-pointer.
    let s = unsafe { sf_lut_open(c.as_ptr(), msg.as_mut_ptr(), msg.len(), &mut lut) };
    // SAFETY: NUL-terminated by sf_lut_open (on every status of this test).
    let m = unsafe { CStr::from_ptr(msg.as_ptr()) }
        .to_str()
        .unwrap()
        .to_owned();
    (s, lut, m)
}

fn status_of(variant: &str) -> SfStatus {
    match variant {
        "Io" => SfStatus::LutIo,
        "Format" => SfStatus::LutFormat,
        "Channels" => SfStatus::LutChannels,
        "Size" => SfStatus::LutSize,
        "Attribute" => SfStatus::LutAttribute,
        "Compression" => SfStatus::LutCompression,
        "Camera" => SfStatus::LutCamera,
        _ => unreachable!(),
    }
}

#[test]
fn samples_are_the_rust_samplers_to_the_bit() {
    let dir = tempfile::tempdir().unwrap();
    let good = fixtures::write_all(dir.path()).unwrap();
    let (s, lut, msg) = open(&good);
    assert_eq!(s, SfStatus::Ok, "{msg}");
    assert_eq!(msg, "");
    let rust = Lut::open(&good).unwrap();
    let (mut w, mut h) = (0u32, 0u32);
    assert_eq!(
        // SAFETY: live handle, valid out-pointers.
        unsafe { sf_lut_dimensions(lut, &mut w, &mut h) },
        SfStatus::Ok
    );
    assert_eq!((w, h), (192, 108));
    let mut px = Vec::new();
    for j in 0..108 {
        for i in 0..192 {
            px.push(SfPixel {
                u: f64::from(i),
                v: f64::from(j),
            });
            px.push(SfPixel {
                u: f64::from(i) + 0.3125,
                v: f64::from(j) - 0.4375,
            });
        }
    }
    px.extend([
        SfPixel { u: -0.6, v: 0.0 },
        SfPixel {
            u: f64::NAN,
            v: 0.0,
        },
    ]);
    let sentinel = SfLutSample {
        lat_deg: -7.0,
        lon_deg: -7.0,
        h_m: -7.0,
        east_m: -7.0,
        north_m: -7.0,
        range_m: -7.0,
        footprint_along_m: -7.0,
        footprint_cross_m: -7.0,
    };
    let n = px.len();
    let (mut out, mut st) = (vec![sentinel; n], vec![SfStatus::InvalidConfig; n]);
    // SAFETY: valid slices with their lengths.
    let s = unsafe {
        sf_lut_sample_batch(lut, px.as_ptr(), n, out.as_mut_ptr(), n, st.as_mut_ptr(), n)
    };
    assert_eq!(s, SfStatus::Ok);
    let (mut ok, mut nan) = (0, 0);
    for (k, p) in px.iter().enumerate() {
        let mut one = sentinel;
        // SAFETY: live handle, valid out-pointer.
        let s1 = unsafe { sf_lut_sample(lut, p.u, p.v, &mut one) };
        assert_eq!(s1, st[k]);
        match rust.sample(p.u, p.v) {
            Ok(r) => {
                assert_eq!(s1, SfStatus::Ok);
                assert_eq!(one, SfLutSample::from(r));
                assert_eq!(one.lat_deg.to_bits(), r.lat_deg.to_bits());
                assert_eq!(one.lon_deg.to_bits(), r.lon_deg.to_bits());
                assert_eq!(out[k], one);
                ok += 1;
            }
            Err(e) => {
                assert_eq!(s1, sample_status(e));
                assert_eq!((one, out[k]), (sentinel, sentinel), "written on {s1:?}");
                nan += usize::from(s1 == SfStatus::NoIntersection);
            }
        }
    }
    assert!(ok > 5000 && nan > 5000, "ok {ok}, no intersection {nan}");
    assert_eq!(st[n - 2], SfStatus::OutsideImage);
    assert_eq!(st[n - 1], SfStatus::InvalidInput);

    // The map's own camera and origin.
    let mut cam = Box::new(SfCamera {
        opaque: [0; SF_CAMERA_WORDS],
    });
    let mut origin = MaybeUninit::<SfGeodetic>::uninit();
    // SAFETY: live handle, valid out-pointers.
    unsafe {
        assert_eq!(sf_lut_camera(lut, &mut *cam), SfStatus::Ok);
        assert_eq!(sf_lut_frame_origin(lut, origin.as_mut_ptr()), SfStatus::Ok);
        let mut o2 = MaybeUninit::<SfGeodetic>::uninit();
        assert_eq!(sf_camera_frame_origin(&*cam, o2.as_mut_ptr()), SfStatus::Ok);
        assert_eq!(origin.assume_init(), o2.assume_init());
        let mut f = MaybeUninit::<SfFix>::uninit();
        assert_eq!(sf_locate(&*cam, 96.0, 100.0, f.as_mut_ptr()), SfStatus::Ok);
        let f = f.assume_init();
        let mut x = MaybeUninit::<SfLutSample>::uninit();
        assert_eq!(
            sf_lut_sample(lut, 96.0, 100.0, x.as_mut_ptr()),
            SfStatus::Ok
        );
        let x = x.assume_init();
        assert!((f.east_m - x.east_m).hypot(f.north_m - x.north_m) < 1e-3);
        sf_lut_close(lut);
        sf_lut_close(std::ptr::null_mut());
    }
}

#[test]
fn each_open_fault_has_its_status_and_message() {
    let dir = tempfile::tempdir().unwrap();
    fixtures::write_all(dir.path()).unwrap();
    for (name, variant) in fixtures::BROKEN {
        let p = dir.path().join(name);
        let want = status_of(variant);
        let (s, lut, msg) = open(&p);
        assert_eq!(s, want, "{name}: {msg}");
        assert!(lut.is_null(), "{name}: handle written on failure");
        let e: LutError = Lut::open(&p).unwrap_err();
        assert_eq!(lut_open_status(&e), want);
        assert_eq!(msg, e.to_string(), "{name}");
        assert!(msg.contains(name), "{name}: {msg}");
    }
    // The message is cut at a character boundary and NUL-terminated.
    let c = CString::new(dir.path().join("missing.exr").to_str().unwrap()).unwrap();
    let mut lut: *mut SfLut = std::ptr::null_mut();
    let mut small = [0x55 as c_char; 8];
    // SAFETY: valid pointers and length.
    let s = unsafe { sf_lut_open(c.as_ptr(), small.as_mut_ptr(), small.len(), &mut lut) };
    assert_eq!(s, SfStatus::LutIo);
    assert_eq!(small[7], 0);
    assert_eq!(
        // SAFETY: NUL-terminated.
        unsafe { CStr::from_ptr(small.as_ptr()) }.to_bytes().len(),
        7
    );
    // No message buffer at all is fine.
    // SAFETY: valid pointers.
    let s = unsafe { sf_lut_open(c.as_ptr(), std::ptr::null_mut(), 99, &mut lut) };
    assert_eq!(s, SfStatus::LutIo);
    // Not UTF-8.
    let bad = CString::new(vec![b'm', 0xff, b'.', b'e']).unwrap();
    // SAFETY: valid pointers.
    let s = unsafe { sf_lut_open(bad.as_ptr(), small.as_mut_ptr(), small.len(), &mut lut) };
    assert_eq!(s, SfStatus::LutPathNotUtf8);
    assert!(lut.is_null());
    // NULL path, NULL out-pointer.
    // SAFETY: NULL is allowed and refused.
    unsafe {
        assert_eq!(
            sf_lut_open(std::ptr::null(), std::ptr::null_mut(), 0, &mut lut),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_lut_open(c.as_ptr(), std::ptr::null_mut(), 0, std::ptr::null_mut()),
            SfStatus::NullPointer
        );
    }
}

/// Every prefix length on a coarse grid and byte flips across the file: the
/// reader returns an error (or, for flips in pixel data it cannot detect, a
/// map) and never panics — `Lut::open` is called outside `catch_unwind` here,
/// so a panic fails the test.
#[test]
fn truncated_and_flipped_maps_are_errors_not_panics() {
    let dir = tempfile::tempdir().unwrap();
    let good = fixtures::write_all(dir.path()).unwrap();
    let bytes = std::fs::read(&good).unwrap();
    let p = dir.path().join("cut.exr");
    let n = bytes.len();
    let mut cuts: Vec<usize> = (0..400).collect();
    cuts.extend((400..n).step_by((n / 150).max(1)));
    for k in cuts {
        std::fs::write(&p, &bytes[..k]).unwrap();
        let e = Lut::open(&p).unwrap_err();
        assert!(matches!(e, LutError::Format(_)), "cut at {k}: {e:?}");
    }
    let mut flips: Vec<usize> = (0..600).step_by(3).collect();
    flips.extend((600..n).step_by((n / 150).max(1)));
    for k in flips {
        let mut b = bytes.clone();
        b[k] ^= 0xA5;
        std::fs::write(&p, &b).unwrap();
        let _ = Lut::open(&p);
        let (s, lut, _) = open(&p);
        // SAFETY: NULL or a live handle.
        unsafe { sf_lut_close(lut) };
        assert!(
            s == SfStatus::Ok || (4300..4400).contains(&(s as u32)),
            "flip at {k}: {s:?}"
        );
    }
}

/// The layered fixture map (three water levels) through the ABI: its levels
/// in the file's convention, and every sample at, between and outside the
/// levels `Lut::sample_at_level`'s to the bit, single and batch, with nothing
/// written on failure.
#[test]
fn level_samples_are_the_rust_samplers_to_the_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(fixtures::LAYERED);
    fixtures::write_levels(&path).unwrap();
    let (s, lut, msg) = open(&path);
    assert_eq!(s, SfStatus::Ok, "{msg}");
    let rust = Lut::open(&path).unwrap();

    let mut n = 0usize;
    // SAFETY: live handle, valid out-pointer.
    assert_eq!(unsafe { sf_lut_level_count(lut, &mut n) }, SfStatus::Ok);
    assert_eq!(n, fixtures::LEVELS.len());
    let mut levels = [f64::NAN; 4];
    // SAFETY: live handle, buffer of the stated length.
    unsafe {
        assert_eq!(
            sf_lut_levels(lut, levels.as_mut_ptr(), n - 1),
            SfStatus::BadLength
        );
        assert!(levels.iter().all(|l| l.is_nan()), "written on bad length");
        assert_eq!(
            sf_lut_levels(lut, levels.as_mut_ptr(), levels.len()),
            SfStatus::Ok
        );
    }
    let want: Vec<f64> = fixtures::LEVELS.iter().map(|l| l.0).collect();
    assert_eq!(&levels[..n], &want[..]);
    assert!(levels[n].is_nan(), "written past n");
    let rl: Vec<f64> = rust.levels().iter().map(|l| l.level).collect();
    assert_eq!(rl, want);

    let mut px = Vec::new();
    for j in (0..108).step_by(3) {
        for i in (0..192).step_by(2) {
            px.push(SfPixel {
                u: f64::from(i),
                v: f64::from(j),
            });
            px.push(SfPixel {
                u: f64::from(i) + 0.3125,
                v: f64::from(j) - 0.4375,
            });
        }
    }
    px.push(SfPixel {
        u: f64::NAN,
        v: 0.0,
    });
    let sentinel = SfLutSample {
        lat_deg: -7.0,
        lon_deg: -7.0,
        h_m: -7.0,
        east_m: -7.0,
        north_m: -7.0,
        range_m: -7.0,
        footprint_along_m: -7.0,
        footprint_cross_m: -7.0,
    };
    let bits = |s: &SfLutSample| {
        [
            s.lat_deg,
            s.lon_deg,
            s.h_m,
            s.east_m,
            s.north_m,
            s.range_m,
            s.footprint_along_m,
            s.footprint_cross_m,
        ]
        .map(f64::to_bits)
    };
    let np = px.len();
    let (mut ok, mut between) = (0, 0);
    for level in [
        -0.5,
        -0.375,
        -0.25,
        -0.0625,
        0.0,
        0.1,
        0.25,
        0.4999,
        0.5,
        -0.5000001,
        0.75,
        31.4,
        f64::NAN,
        f64::INFINITY,
    ] {
        let (mut out, mut st) = (vec![sentinel; np], vec![SfStatus::InvalidConfig; np]);
        // SAFETY: valid slices with their lengths.
        let s = unsafe {
            sf_lut_sample_at_level_batch(
                lut,
                px.as_ptr(),
                np,
                level,
                out.as_mut_ptr(),
                np,
                st.as_mut_ptr(),
                np,
            )
        };
        assert_eq!(s, SfStatus::Ok);
        for (k, p) in px.iter().enumerate() {
            let mut one = sentinel;
            // SAFETY: live handle, valid out-pointer.
            let s1 = unsafe { sf_lut_sample_at_level(lut, p.u, p.v, level, &mut one) };
            assert_eq!(s1, st[k], "{level} {p:?}");
            match rust.sample_at_level(p.u, p.v, level) {
                Ok(r) => {
                    assert_eq!(s1, SfStatus::Ok);
                    assert_eq!(bits(&one), bits(&SfLutSample::from(r)), "{level} {p:?}");
                    assert_eq!(bits(&out[k]), bits(&one));
                    ok += 1;
                    between += usize::from(!want.contains(&level));
                }
                Err(e) => {
                    assert_eq!(s1, level_sample_status(e), "{level} {p:?}");
                    assert_eq!((one, out[k]), (sentinel, sentinel), "written on {s1:?}");
                }
            }
        }
        let expect_all = if level.is_nan() || level.is_infinite() {
            Some(SfStatus::InvalidInput)
        } else if !(-0.5..=0.5).contains(&level) {
            Some(SfStatus::LevelOutOfRange)
        } else {
            None
        };
        if let Some(want_status) = expect_all {
            assert!(st.iter().all(|s| *s == want_status), "{level}");
        } else {
            assert_eq!(st[np - 1], SfStatus::InvalidInput);
        }
    }
    assert!(ok > 10000 && between > 5000, "ok {ok}, between {between}");

    // At a layer's own level, the layer alone: the middle layer is the
    // camera file's own surface, the map of `good.exr`.
    let single = Lut::open(fixtures::write_all(dir.path()).unwrap()).unwrap();
    let (a, b) = (
        rust.sample_at_level(96.0, 100.0, 0.0).unwrap(),
        single.sample(96.0, 100.0).unwrap(),
    );
    assert!((a.east_m - b.east_m).hypot(a.north_m - b.north_m) < 1e-3);
    assert!((a.h_m - 31.4).abs() < 1e-6);

    // Call errors.
    let mut x = MaybeUninit::<SfLutSample>::uninit();
    // SAFETY: NULL is allowed and refused; valid pointers otherwise.
    unsafe {
        assert_eq!(
            sf_lut_level_count(std::ptr::null(), &mut n),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_lut_level_count(lut, std::ptr::null_mut()),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_lut_levels(lut, std::ptr::null_mut(), 3),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_lut_levels(lut, levels.as_mut_ptr(), usize::MAX),
            SfStatus::BadLength
        );
        assert_eq!(
            sf_lut_sample_at_level(std::ptr::null(), 96.0, 100.0, 0.0, x.as_mut_ptr()),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_lut_sample_at_level(lut, 96.0, 100.0, 0.0, std::ptr::null_mut()),
            SfStatus::NullPointer
        );
        let mut out = [sentinel; 2];
        let mut st = [SfStatus::InvalidConfig; 2];
        assert_eq!(
            sf_lut_sample_at_level_batch(
                lut,
                px.as_ptr(),
                2,
                0.0,
                out.as_mut_ptr(),
                1,
                st.as_mut_ptr(),
                2
            ),
            SfStatus::BadLength
        );
        assert_eq!(st, [SfStatus::InvalidConfig; 2]);
        sf_lut_close(lut);
    }
    assert_eq!(
        text(sf_status_str(SfStatus::LevelOutOfRange as u32)),
        "level_out_of_range"
    );
}

fn text(p: *const c_char) -> String {
    // SAFETY: sf_status_str returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned()
}

/// One OpenEXR attribute: name, type name, size, bytes.
fn attr(out: &mut Vec<u8>, name: &str, ty: &str, data: &[u8]) {
    out.extend_from_slice(name.as_bytes());
    out.push(0);
    out.extend_from_slice(ty.as_bytes());
    out.push(0);
    out.extend_from_slice(&(data.len() as i32).to_le_bytes());
    out.extend_from_slice(data);
}

/// The review's 1 180-byte map: a ZIP scanline header declaring 100 000 ×
/// 100 000 pixels of the seven channels, its camera of that size, and no
/// pixel data. Opening it used to make the EXR reader allocate tens of
/// gigabytes and abort the calling program.
#[test]
fn a_header_declaring_a_huge_map_is_a_size_status_not_an_abort() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let camera = std::fs::read_to_string(root.join("examples/cameras/gdynia.toml"))
        .unwrap()
        .replace("width = 1920", "width = 100000")
        .replace("height = 1080", "height = 100000");
    let mut names = [
        "lat",
        "lon",
        "east",
        "north",
        "range",
        "footprint_along",
        "footprint_cross",
    ];
    names.sort_unstable();
    let mut ch = Vec::new();
    for n in names {
        ch.extend_from_slice(n.as_bytes());
        ch.push(0);
        for v in [2i32, 0, 1, 1] {
            ch.extend_from_slice(&v.to_le_bytes());
        }
    }
    ch.push(0);
    let b: Vec<u8> = [0i32, 0, 99_999, 99_999]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let origin: Vec<u8> = [54.533f64, 18.563, 31.4]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let mut f = vec![0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0];
    attr(&mut f, "channels", "chlist", &ch);
    attr(&mut f, "compression", "compression", &[3]);
    attr(&mut f, "dataWindow", "box2i", &b);
    attr(&mut f, "displayWindow", "box2i", &b);
    attr(&mut f, "lineOrder", "lineOrder", &[0]);
    attr(&mut f, "pixelAspectRatio", "float", &1f32.to_le_bytes());
    attr(&mut f, "screenWindowCenter", "v2f", &[0; 8]);
    attr(&mut f, "screenWindowWidth", "float", &1f32.to_le_bytes());
    attr(&mut f, "shorefix.version", "string", b"0.1.0");
    attr(&mut f, "shorefix.camera", "string", camera.as_bytes());
    attr(&mut f, "shorefix.origin", "v3d", &origin);
    f.push(0);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bomb.exr");
    std::fs::write(&p, &f).unwrap();
    let (s, lut, m) = open(&p);
    assert!(lut.is_null());
    assert_eq!(s, SfStatus::LutSize, "{m}");
    assert!(m.contains("bomb.exr") && m.contains("100000x100000"), "{m}");
    assert!(!m.contains('\n'), "{m}");
}

/// Set in the child process of
/// `a_datum_map_opens_without_its_geoid_grid`: the map to open.
const GRID_CHILD_ENV: &str = "SHOREFIX_FFI_NO_GRID_CHILD_MAP";

/// `examples/cameras/gdynia-datum.toml` (a `[datum]` with a relative
/// `geoid_grid = "egm96_15.gtx"`) with its image and intrinsics divided by
/// 10: the same view at 192 × 108 pixels.
fn datum_camera_text() -> String {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/cameras/gdynia-datum.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let mut in_camera = false;
    let mut out = String::new();
    for line in text.lines() {
        if line.starts_with('[') {
            in_camera = line.trim() == "[camera]";
        }
        let key = line.split('=').next().unwrap_or("").trim();
        let value = line.split_once('=').map(|(_, v)| v.trim());
        let scaled = match (in_camera, key, value.and_then(|v| v.parse::<f64>().ok())) {
            (true, "width" | "height", Some(x)) => format!("{key} = {}", (x / 10.0).round()),
            (true, "fx" | "fy", Some(x)) => format!("{key} = {:?}", x / 10.0),
            (true, "cx" | "cy", Some(x)) => format!("{key} = {:?}", (x + 0.5) / 10.0 - 0.5),
            _ => line.to_owned(),
        };
        out.push_str(&scaled);
        out.push('\n');
    }
    out
}

/// Opens the map named by [`GRID_CHILD_ENV`] with `sf_lut_open` and prints
/// the bits of its samples at a grid of pixels (or the status and message)
/// between `<<<` and `>>>`.
fn print_c_samples(map: &Path) {
    let (s, lut, msg) = open(map);
    let mut body = String::new();
    if s != SfStatus::Ok {
        body = format!("status {s:?}: {msg}\n");
    } else {
        for j in 0..=10 {
            for i in 0..=10 {
                let (u, v) = (f64::from(i) * 19.1, f64::from(j) * 10.7);
                let mut x = MaybeUninit::<SfLutSample>::uninit();
                // SAFETY: live handle, valid out-pointer.
                let st = unsafe { sf_lut_sample(lut, u, v, x.as_mut_ptr()) };
                if st == SfStatus::Ok {
                    // SAFETY: written on Ok.
                    let x = unsafe { x.assume_init() };
                    body += &format!(
                        "{u} {v} {:x} {:x} {:x} {:x}\n",
                        x.lat_deg.to_bits(),
                        x.lon_deg.to_bits(),
                        x.east_m.to_bits(),
                        x.north_m.to_bits()
                    );
                } else {
                    body += &format!("{u} {v} {st:?}\n");
                }
            }
        }
        // SAFETY: live handle.
        unsafe { sf_lut_close(lut) };
    }
    println!("<<<\n{body}>>>");
}

/// A map of the datum example camera opens through `sf_lut_open` with
/// PROJ_DATA and PROJ_LIB naming an empty folder and a bogus
/// `egm96_15.gtx` (N = 5 m everywhere, the real N is 29 m) in the working
/// directory, and samples as it does with the real grid: the map records
/// its resolved camera and reads no grid.
#[test]
fn a_datum_map_opens_without_its_geoid_grid() {
    if let Some(map) = std::env::var_os(GRID_CHILD_ENV) {
        print_c_samples(Path::new(&map));
        return;
    }
    let text = datum_camera_text();
    let camera = match shorefix_config::load_str(&text) {
        Ok(c) => c,
        Err(e) if e.to_string().contains("not found") => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "PROJ's egm96_15.gtx is needed (Debian's proj-data): {e}"
            );
            println!("skipped: {e}");
            return;
        }
        Err(e) => panic!("camera: {e}"),
    };
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("datum.exr");
    shorefix_lut::write_cpu_exr(
        &map,
        &camera,
        &text,
        shorefix_lut::MapCompression::Zip,
        &mut |_| {},
    )
    .unwrap();
    let run = |cwd: Option<&Path>| {
        let mut c = std::process::Command::new(std::env::current_exe().unwrap());
        c.args([
            "a_datum_map_opens_without_its_geoid_grid",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env(GRID_CHILD_ENV, &map);
        if let Some(cwd) = cwd {
            let empty = dir.path().join("empty");
            std::fs::create_dir_all(&empty).unwrap();
            c.current_dir(cwd)
                .env("PROJ_DATA", &empty)
                .env("PROJ_LIB", &empty);
        }
        let out = c.output().unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(out.status.success(), "child failed: {stdout}");
        let start = stdout.find("<<<").unwrap() + 4;
        stdout[start..stdout.find(">>>").unwrap()].to_owned()
    };
    let with_grid = run(None);
    assert!(
        with_grid
            .lines()
            .filter(|l| l.split(' ').count() == 6)
            .count()
            > 30,
        "{with_grid}"
    );
    let cwd = dir.path().join("cwd");
    std::fs::create_dir_all(&cwd).unwrap();
    let mut gtx = Vec::new();
    for x in [-90.0f64, -180.0, 90.0, 90.0] {
        gtx.extend_from_slice(&x.to_be_bytes());
    }
    for n in [3i32, 5] {
        gtx.extend_from_slice(&n.to_be_bytes());
    }
    for _ in 0..15 {
        gtx.extend_from_slice(&5.0f32.to_be_bytes());
    }
    std::fs::write(cwd.join("egm96_15.gtx"), gtx).unwrap();
    assert_eq!(run(Some(&cwd)), with_grid);
}
