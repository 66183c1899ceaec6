//! `sf_camera_from_toml`: a camera file's text through the C ABI gives the
//! camera the command line builds from that file (every fix bit for bit), and
//! a bad file gives its status and a one-line message naming the key, the
//! caller's camera untouched.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use std::ffi::{c_char, CStr};
use std::path::Path;

use shorefix_ffi::*;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn zeroed() -> Box<SfCamera> {
    Box::new(SfCamera {
        opaque: [0; SF_CAMERA_WORDS],
    })
}

/// Runs `sf_camera_from_toml` on `text`: the status, the message, the camera.
fn from_toml(text: &[u8]) -> (SfStatus, String, Box<SfCamera>) {
    let mut cam = zeroed();
    let mut msg = [0x55 as c_char; 256];
    // SAFETY: every pointer valid for its length.
    let s = unsafe {
        sf_camera_from_toml(
            text.as_ptr().cast(),
            text.len(),
            msg.as_mut_ptr(),
            msg.len(),
            &mut *cam,
        )
    };
    // SAFETY: NUL-terminated on every status but a call error (none here).
    let m = unsafe { CStr::from_ptr(msg.as_ptr()) }
        .to_str()
        .unwrap()
        .to_owned();
    (s, m, cam)
}

#[test]
fn example_cameras_locate_as_the_command_lines_camera() {
    // gdynia-datum names its geoid grid (egm96_15.gtx) relative to nothing:
    // the working directory, PROJ_DATA, then /usr/share/proj (proj-data,
    // which scripts/test installs) resolve it, as for the command line.
    for name in ["gdynia", "paper", "cliff200", "gdynia-datum"] {
        let path = root().join(format!("examples/cameras/{name}.toml"));
        let text = std::fs::read(&path).unwrap();
        let (s, m, cam) = from_toml(&text);
        assert_eq!(s, SfStatus::Ok, "{name}: {m}");
        assert_eq!(m, "", "{name}");
        let (core, _) = shorefix_config::load(&path).unwrap();
        let (w, h) = (core.lens().width, core.lens().height);
        for (u, v) in [
            (0.3, 0.7),
            (w as f64 / 2.0, h as f64 * 0.8),
            (w as f64 - 1.0, h as f64 - 1.0),
        ] {
            let mut fix = std::mem::MaybeUninit::<SfFix>::uninit();
            // SAFETY: valid camera and out-pointer.
            let got = unsafe { sf_locate(&*cam, u, v, fix.as_mut_ptr()) };
            match core.locate(u, v) {
                Ok(want) => {
                    assert_eq!(got, SfStatus::Ok, "{name} ({u}, {v})");
                    // SAFETY: written on Ok.
                    let fix = unsafe { fix.assume_init() };
                    assert_eq!(fix.lat_deg.to_bits(), want.lat_deg.to_bits());
                    assert_eq!(fix.lon_deg.to_bits(), want.lon_deg.to_bits());
                    assert_eq!(fix.h_m.to_bits(), want.h_m.to_bits());
                }
                Err(e) => assert_eq!(got, locate_status(e), "{name} ({u}, {v})"),
            }
        }
    }
}

/// (what is wrong, the text, the status, how the message starts)
fn bad_files() -> Vec<(&'static str, String, SfStatus, &'static str)> {
    let good = std::fs::read_to_string(root().join("examples/cameras/gdynia.toml")).unwrap();
    let swap = |from: &str, to: &str| {
        assert!(good.contains(from), "{from}");
        good.replacen(from, to, 1)
    };
    vec![
        (
            "fx zero",
            swap("fx = 2200.0", "fx = 0.0"),
            SfStatus::CameraFxNotPositive,
            "camera.fx: must be greater than 0",
        ),
        (
            "fx a string",
            swap("fx = 2200.0", "fx = \"wide\""),
            SfStatus::CameraFile,
            "camera.fx: invalid type",
        ),
        (
            "cx missing",
            swap("cx = 959.5", ""),
            SfStatus::CameraFile,
            "camera: missing field `cx`",
        ),
        (
            "an unknown key",
            swap("fx = 2200.0", "fx = 2200.0\nfz = 1.0"),
            SfStatus::CameraFile,
            "camera.fz: unknown field `fz`",
        ),
        (
            "refraction too strong",
            swap("refraction = 0.13", "refraction = 0.95"),
            SfStatus::SurfaceRefractionOutOfRange,
            "surface.refraction: must be in [0, 0.9]",
        ),
        (
            "a bad sigma",
            format!("{good}\n[uncertainty]\nsigma_px = -1.0\n"),
            SfStatus::CameraFile,
            "uncertainty.sigma_px:",
        ),
        ("not TOML", "[camera\n".into(), SfStatus::CameraFile, ""),
    ]
}

#[test]
fn bad_files_name_the_key_and_leave_the_camera_untouched() {
    for (what, text, want, starts) in bad_files() {
        let (s, m, cam) = from_toml(text.as_bytes());
        assert_eq!(s, want, "{what}: {m}");
        assert!(m.starts_with(starts), "{what}: {m}");
        assert!(!m.is_empty() && !m.contains('\n'), "{what}: {m:?}");
        assert!(cam.opaque.iter().all(|w| *w == 0), "{what}: camera written");
        if (4200..4300).contains(&(s as u32)) {
            // SAFETY: a static string.
            let field = unsafe { CStr::from_ptr(sf_status_field(s as u32)) };
            assert!(
                m.starts_with(&format!("{}: ", field.to_str().unwrap())),
                "{what}"
            );
        }
    }
}

#[test]
fn not_utf8_and_call_errors() {
    let (s, m, _) = from_toml(b"[camera]\nwidth = \xff\n");
    assert_eq!(s, SfStatus::CameraFile);
    assert_eq!(m, "the camera file is not UTF-8 (byte 17)");

    let text = b"[camera]";
    let mut cam = zeroed();
    let mut msg = [0x55 as c_char; 8];
    // SAFETY: every pointer valid for its length, or NULL.
    unsafe {
        assert_eq!(
            sf_camera_from_toml(std::ptr::null(), 8, msg.as_mut_ptr(), 8, &mut *cam),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_camera_from_toml(text.as_ptr().cast(), 0, msg.as_mut_ptr(), 8, &mut *cam),
            SfStatus::BadLength
        );
        assert_eq!(
            sf_camera_from_toml(
                text.as_ptr().cast(),
                8,
                msg.as_mut_ptr(),
                8,
                std::ptr::null_mut()
            ),
            SfStatus::NullPointer
        );
        let odd = (cam.opaque.as_mut_ptr() as *mut u8)
            .add(4)
            .cast::<SfCamera>();
        assert_eq!(
            sf_camera_from_toml(text.as_ptr().cast(), 8, msg.as_mut_ptr(), 8, odd),
            SfStatus::Misaligned
        );
        // The message is untouched on a call error.
        assert!(msg.iter().all(|b| *b == 0x55 as c_char));
        // A short buffer gets the start of the line, NUL-terminated; NULL is allowed.
        assert_eq!(
            sf_camera_from_toml(text.as_ptr().cast(), 8, msg.as_mut_ptr(), 8, &mut *cam),
            SfStatus::CameraFile
        );
        assert_eq!(CStr::from_ptr(msg.as_ptr()).to_bytes(), b"camera:");
        assert_eq!(
            sf_camera_from_toml(text.as_ptr().cast(), 8, std::ptr::null_mut(), 0, &mut *cam),
            SfStatus::CameraFile
        );
    }
    assert!(cam.opaque.iter().all(|w| *w == 0));
}

#[test]
fn the_version_constants_are_the_crates() {
    let want = env!("CARGO_PKG_VERSION");
    assert_eq!(
        format!("{SF_VERSION_MAJOR}.{SF_VERSION_MINOR}.{SF_VERSION_PATCH}"),
        want
    );
    // SAFETY: a static string.
    let s = unsafe { CStr::from_ptr(sf_version()) };
    assert_eq!(s.to_str().unwrap(), want);
    let parts: Vec<u32> = want.split('.').map(|p| p.parse().unwrap()).collect();
    assert_eq!(
        sf_version_number(),
        parts[0] * 10000 + parts[1] * 100 + parts[2]
    );
}
