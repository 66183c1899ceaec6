//! Random bytes as camera descriptions, pixel arrays and points, through the
//! C ABI exactly as C would call it.
//!
//! Input layout: one mode byte, then either (mode even) a whole
//! `SfCameraConfig` from raw bytes — any bytes are a valid value of it, the
//! library must validate — or (mode odd) a valid base camera with up to eight
//! fields overwritten by (field index, value) records, values either raw f64
//! bits or small perturbations, which reaches the deep code. The bytes left
//! are pixels (two f64 from raw bits, or two u16 spread over the image).
//!
//! Checked: nothing panics or crashes (fuzz builds have debug assertions and
//! ASan), every returned code is a status, a failed call writes nothing, an ok
//! fix is finite with |lat| ≤ 90 and lon in (−180, 180], batches agree with
//! single calls bit for bit, and geodesy on any input is safe.
#![no_main]

use std::mem::{size_of, MaybeUninit};

use libfuzzer_sys::fuzz_target;
use shorefix_ffi::*;

fn base() -> SfCameraConfig {
    let mut c = SfCameraConfig::default();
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
    c.pose.yaw_deg = 63.0;
    c.pose.pitch_deg = -1.2;
    c.surface.refraction = 0.13;
    c
}

/// Overwrites field `i` (26 f64 fields, then the u32 ones) with raw `bits`
/// or a perturbation derived from them.
fn field(c: &mut SfCameraConfig, i: u8, bits: u64, raw: bool) {
    let [d0, d1, d2, d3, d4, d5, d6, d7] = &mut c.lens.distortion;
    let f64s: [&mut f64; 26] = [
        &mut c.ellipsoid.a_m,
        &mut c.ellipsoid.inv_f,
        &mut c.lens.fx,
        &mut c.lens.fy,
        &mut c.lens.cx,
        &mut c.lens.cy,
        &mut c.lens.skew,
        &mut c.pose.camera.lat_deg,
        &mut c.pose.camera.lon_deg,
        &mut c.pose.camera.h_m,
        &mut c.pose.target.lat_deg,
        &mut c.pose.target.lon_deg,
        &mut c.pose.target.h_m,
        &mut c.pose.yaw_deg,
        &mut c.pose.pitch_deg,
        &mut c.pose.roll_deg,
        &mut c.surface.height_m,
        &mut c.surface.refraction,
        d0,
        d1,
        d2,
        d3,
        d4,
        d5,
        d6,
        d7,
    ];
    let n = f64s.len() as u8;
    let k = i % (n + 5);
    if k < n {
        let Some(slot) = f64s.into_iter().nth(usize::from(k)) else {
            return;
        };
        *slot = if raw {
            f64::from_bits(bits)
        } else {
            // A perturbation of up to ±100 % (and an offset for zeros).
            let t = (bits as i64 as f64) / (i64::MAX as f64);
            *slot * (1.0 + t) + t * 0.01
        };
        return;
    }
    let v = if raw { bits as u32 } else { (bits % 3) as u32 };
    match k - n {
        0 => c.pose.kind = v,
        1 => c.surface.model = v,
        2 => c.surface.normal = v,
        3 => c.surface.height_given = v,
        _ => {
            c.lens.width = if raw { v } else { 1 + (bits % 4000) as u32 };
            c.lens.height = if raw {
                (bits >> 32) as u32
            } else {
                1 + ((bits >> 16) % 4000) as u32
            };
        }
    }
}

fn known(s: SfStatus) -> bool {
    SfStatus::from_code(s as u32) == Some(s)
}

fuzz_target!(|data: &[u8]| {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let (config, rest) = if mode % 2 == 0 {
        let n = size_of::<SfCameraConfig>();
        if rest.len() < n {
            return;
        }
        let (head, rest) = rest.split_at(n);
        let mut c = MaybeUninit::<SfCameraConfig>::uninit();
        // SAFETY: n bytes into a struct of n bytes; every byte pattern is a
        // valid SfCameraConfig (u32 and f64 fields; padding included).
        let c = unsafe {
            std::ptr::copy_nonoverlapping(head.as_ptr(), c.as_mut_ptr().cast::<u8>(), n);
            c.assume_init()
        };
        (c, rest)
    } else {
        let mut c = base();
        let records = usize::from((mode >> 1) % 9);
        let mut rest = rest;
        for _ in 0..records {
            let Some((rec, tail)) = rest.split_first_chunk::<9>() else {
                break;
            };
            let bits = u64::from_le_bytes([
                rec[1], rec[2], rec[3], rec[4], rec[5], rec[6], rec[7], rec[8],
            ]);
            field(&mut c, rec[0] & 0x7f, bits, rec[0] & 0x80 != 0);
            rest = tail;
        }
        (c, rest)
    };

    let mut cam = Box::new(SfCamera {
        opaque: [0x5a; SF_CAMERA_WORDS],
    });
    // SAFETY: valid pointers.
    let s = unsafe { sf_camera_init(&mut *cam, &config) };
    assert!(known(s), "unknown init status {}", s as u32);
    assert_eq!(
        sf_status_field(s as u32).is_null(),
        !(4200..4300).contains(&(s as u32))
    );
    if s != SfStatus::Ok {
        assert!(
            cam.opaque.iter().all(|w| *w == 0x5a),
            "camera written on {s:?}"
        );
        // The uninitialized object is refused.
        let mut f = MaybeUninit::<SfFix>::uninit();
        // SAFETY: valid pointers.
        assert_eq!(
            unsafe { sf_locate(&*cam, 1.0, 1.0, f.as_mut_ptr()) },
            SfStatus::CameraNotInitialized
        );
        return;
    }

    let (w, h) = (f64::from(config.lens.width), f64::from(config.lens.height));
    let mut pixels = Vec::new();
    for chunk in rest.chunks_exact(16) {
        let a = u64::from_le_bytes(chunk[..8].try_into().unwrap_or([0; 8]));
        let b = u64::from_le_bytes(chunk[8..].try_into().unwrap_or([0; 8]));
        if a & 1 == 0 {
            pixels.push(SfPixel {
                u: f64::from_bits(a),
                v: f64::from_bits(b),
            });
        } else {
            pixels.push(SfPixel {
                u: (a >> 48) as f64 / 65535.0 * (w + 200.0) - 100.0,
                v: (b >> 48) as f64 / 65535.0 * (h + 200.0) - 100.0,
            });
        }
    }
    if pixels.is_empty() {
        pixels.push(SfPixel {
            u: config.lens.cx,
            v: config.lens.cy,
        });
    }
    let n = pixels.len();
    let sentinel = SfFix {
        lat_deg: -1234.5,
        lon_deg: -1234.5,
        h_m: -1234.5,
        range_m: -1234.5,
        east_m: -1234.5,
        north_m: -1234.5,
        footprint_along_m: -1234.5,
        footprint_cross_m: -1234.5,
        d_east_d_level: -1234.5,
        d_north_d_level: -1234.5,
    };
    let mut fixes = vec![sentinel; n];
    let mut statuses = vec![SfStatus::InvalidConfig; n];
    // SAFETY: valid slices with their lengths.
    let s = unsafe {
        sf_locate_batch(
            &*cam,
            pixels.as_ptr(),
            n,
            fixes.as_mut_ptr(),
            n,
            statuses.as_mut_ptr(),
            n,
        )
    };
    assert_eq!(s, SfStatus::Ok);
    let mut points = Vec::new();
    for (k, p) in pixels.iter().enumerate() {
        let mut one = sentinel;
        // SAFETY: valid pointers.
        let st = unsafe { sf_locate(&*cam, p.u, p.v, &mut one) };
        assert!(known(st) && st == statuses[k]);
        assert!(
            matches!(
                st,
                SfStatus::Ok
                    | SfStatus::AboveHorizon
                    | SfStatus::NoConvergence
                    | SfStatus::InvalidInput
            ),
            "locate returned {st:?}"
        );
        let f = fixes[k];
        if st == SfStatus::Ok {
            assert_eq!(
                format!("{one:?}"),
                format!("{f:?}"),
                "batch and single differ"
            );
            for x in [
                f.lat_deg,
                f.lon_deg,
                f.h_m,
                f.range_m,
                f.east_m,
                f.north_m,
                f.footprint_along_m,
                f.footprint_cross_m,
            ] {
                assert!(x.is_finite(), "non-finite ok fix {f:?}");
            }
            assert!(
                f.lat_deg.abs() <= 90.0 && f.lon_deg > -180.0 && f.lon_deg <= 180.0,
                "{f:?}"
            );
            points.push(SfGeodetic {
                lat_deg: f.lat_deg,
                lon_deg: f.lon_deg,
                h_m: f.h_m,
            });
        } else {
            assert_eq!(one, sentinel, "fix written on {st:?}");
            assert_eq!(f, sentinel, "batch fix written on {st:?}");
            points.push(SfGeodetic {
                lat_deg: p.u,
                lon_deg: p.v,
                h_m: p.u - p.v,
            });
        }
    }

    let psent = SfPixel {
        u: -4321.0,
        v: -4321.0,
    };
    let m = points.len();
    let mut pxs = vec![psent; m];
    let mut pst = vec![SfStatus::InvalidConfig; m];
    // SAFETY: valid slices with their lengths.
    let s = unsafe {
        sf_project_batch(
            &*cam,
            points.as_ptr(),
            m,
            pxs.as_mut_ptr(),
            m,
            pst.as_mut_ptr(),
            m,
        )
    };
    assert_eq!(s, SfStatus::Ok);
    for (k, g) in points.iter().enumerate() {
        let mut one = psent;
        // SAFETY: valid pointers.
        let st = unsafe { sf_project(&*cam, g.lat_deg, g.lon_deg, g.h_m, &mut one) };
        assert!(known(st) && st == pst[k]);
        match st {
            SfStatus::Ok | SfStatus::OutsideImage => {
                assert_eq!(format!("{one:?}"), format!("{:?}", pxs[k]));
                assert!(one.u.is_finite() && one.v.is_finite(), "{st:?} {one:?}");
            }
            SfStatus::BehindCamera | SfStatus::NoConvergence | SfStatus::InvalidInput => {
                assert_eq!((one, pxs[k]), (psent, psent), "pixel written on {st:?}");
            }
            other => panic!("project returned {other:?}"),
        }
    }

    // Geodesy on the description's ellipsoid and the raw pixel numbers.
    for p in &pixels {
        let mut e = MaybeUninit::<SfEcef>::uninit();
        let mut g = MaybeUninit::<SfGeodetic>::uninit();
        // SAFETY: valid pointers; outputs read only after Ok.
        unsafe {
            let st = sf_geodetic_to_ecef(&config.ellipsoid, p.u, p.v, p.u * p.v, e.as_mut_ptr());
            assert!(known(st));
            let st = sf_ecef_to_geodetic(&config.ellipsoid, p.u, p.v, p.u - p.v, g.as_mut_ptr());
            assert!(known(st));
            if st == SfStatus::Ok {
                let g = g.assume_init();
                assert!(
                    g.lon_deg > -180.0 && g.lon_deg <= 180.0 || g.lon_deg.is_nan(),
                    "{g:?}"
                );
            }
            let st =
                sf_ecef_to_geodetic_bowring_1976(&config.ellipsoid, p.v, p.u, p.u, g.as_mut_ptr());
            assert!(known(st));
            let st = sf_camera_surface_point(&*cam, p.u, p.v, g.as_mut_ptr());
            assert!(matches!(
                st,
                SfStatus::Ok | SfStatus::InvalidInput | SfStatus::NoConvergence
            ));
        }
    }
});
