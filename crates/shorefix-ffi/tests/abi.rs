//! The C ABI called as C calls it (through the `extern "C"` functions), checked
//! against the Rust core: same numbers to the bit, every status reachable and
//! distinct, outputs untouched on failure.
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use std::ffi::CStr;
use std::mem::MaybeUninit;

use shorefix_core::{Camera, ConfigError, ProjectError, Sigmas};
use shorefix_ffi::*;

/// A Gdynia-like two-point camera with non-round intrinsics (a swapped fx/fy
/// cannot pass), a real lens and standard refraction.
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
    c.surface.refraction = 0.13;
    c
}

fn init(c: &SfCameraConfig) -> (SfStatus, Box<SfCamera>) {
    let mut cam = Box::new(SfCamera {
        opaque: [0; SF_CAMERA_WORDS],
    });
    // SAFETY: both pointers valid.
    let s = unsafe { sf_camera_init(&mut *cam, c) };
    (s, cam)
}

fn text(p: *const std::ffi::c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: the library returns static NUL-terminated strings.
    Some(unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned())
}

type Mutation = (&'static str, fn(&mut SfCameraConfig), SfStatus);

/// One description fault per invalid-description status (the same list as
/// `examples/c/status_test.c`).
fn mutations() -> Vec<Mutation> {
    use SfStatus as S;
    vec![
        (
            "a nan",
            |c| c.ellipsoid.a_m = f64::NAN,
            S::EllipsoidANotFinite,
        ),
        (
            "a neg",
            |c| c.ellipsoid.a_m = -1.0,
            S::EllipsoidANotPositive,
        ),
        (
            "inv_f inf",
            |c| c.ellipsoid.inv_f = f64::INFINITY,
            S::EllipsoidInvFNotFinite,
        ),
        (
            "inv_f 0.5",
            |c| c.ellipsoid.inv_f = 0.5,
            S::EllipsoidInvFOutOfRange,
        ),
        (
            "a 1e-265",
            |c| c.ellipsoid.a_m = 2.468e-265,
            S::EllipsoidAOutOfRange,
        ),
        ("width 0", |c| c.lens.width = 0, S::CameraWidthNotPositive),
        (
            "width 65537",
            |c| c.lens.width = 65_537,
            S::CameraWidthOutOfRange,
        ),
        (
            "height 1e9",
            |c| c.lens.height = 1_000_000_000,
            S::CameraHeightOutOfRange,
        ),
        (
            "height 0",
            |c| c.lens.height = 0,
            S::CameraHeightNotPositive,
        ),
        ("fx nan", |c| c.lens.fx = f64::NAN, S::CameraFxNotFinite),
        ("fx 0", |c| c.lens.fx = 0.0, S::CameraFxNotPositive),
        (
            "fy inf",
            |c| c.lens.fy = f64::INFINITY,
            S::CameraFyNotFinite,
        ),
        ("fy neg", |c| c.lens.fy = -1.0, S::CameraFyNotPositive),
        ("cx nan", |c| c.lens.cx = f64::NAN, S::CameraCxNotFinite),
        ("cy nan", |c| c.lens.cy = f64::NAN, S::CameraCyNotFinite),
        (
            "skew nan",
            |c| c.lens.skew = f64::NAN,
            S::CameraSkewNotFinite,
        ),
        (
            "k6 nan",
            |c| c.lens.distortion[7] = f64::NAN,
            S::CameraDistortionNotFinite,
        ),
        ("kind 0", |c| c.pose.kind = 0, S::PoseKindInvalid),
        (
            "cam lat nan",
            |c| c.pose.camera.lat_deg = f64::NAN,
            S::PoseCameraLatNotFinite,
        ),
        (
            "cam lat 91",
            |c| c.pose.camera.lat_deg = 91.0,
            S::PoseCameraLatOutOfRange,
        ),
        (
            "cam lon inf",
            |c| c.pose.camera.lon_deg = f64::INFINITY,
            S::PoseCameraLonNotFinite,
        ),
        (
            "cam h nan",
            |c| c.pose.camera.h_m = f64::NAN,
            S::PoseCameraHNotFinite,
        ),
        (
            "water above camera",
            |c| {
                c.surface.height_given = 1;
                c.surface.height_m = 80.0;
            },
            S::PoseCameraHNotAboveSurface,
        ),
        (
            "yaw nan",
            |c| {
                c.pose.kind = SfPoseKind::Explicit as u32;
                c.pose.pitch_deg = -1.0;
            },
            S::PoseYawNotFinite,
        ),
        (
            "pitch nan",
            |c| {
                c.pose.kind = SfPoseKind::Explicit as u32;
                c.pose.yaw_deg = 63.0;
            },
            S::PosePitchNotFinite,
        ),
        (
            "pitch 91",
            |c| {
                c.pose.kind = SfPoseKind::Explicit as u32;
                c.pose.yaw_deg = 63.0;
                c.pose.pitch_deg = 91.0;
            },
            S::PosePitchOutOfRange,
        ),
        (
            "roll nan",
            |c| c.pose.roll_deg = f64::NAN,
            S::PoseRollNotFinite,
        ),
        (
            "tgt lat nan",
            |c| c.pose.target.lat_deg = f64::NAN,
            S::PoseTargetLatNotFinite,
        ),
        (
            "tgt lat -91",
            |c| c.pose.target.lat_deg = -91.0,
            S::PoseTargetLatOutOfRange,
        ),
        (
            "tgt lon nan",
            |c| c.pose.target.lon_deg = f64::NAN,
            S::PoseTargetLonNotFinite,
        ),
        (
            "tgt h nan",
            |c| c.pose.target.h_m = f64::NAN,
            S::PoseTargetHNotFinite,
        ),
        (
            "tgt h 80",
            |c| c.pose.target.h_m = 80.0,
            S::PoseTargetHNotBelowCamera,
        ),
        (
            "tgt = cam",
            |c| c.pose.target = c.pose.camera,
            S::PoseTargetAtCamera,
        ),
        (
            "straight down",
            |c| {
                c.pose.target.lat_deg = c.pose.camera.lat_deg;
                c.pose.target.lon_deg = c.pose.camera.lon_deg;
            },
            S::PoseTargetLooksStraightDown,
        ),
        ("model 7", |c| c.surface.model = 7, S::SurfaceModelInvalid),
        (
            "normal 0",
            |c| c.surface.normal = 0,
            S::SurfaceNormalInvalid,
        ),
        (
            "height_given 2",
            |c| c.surface.height_given = 2,
            S::SurfaceHeightGivenInvalid,
        ),
        (
            "height nan",
            |c| {
                c.surface.height_given = 1;
                c.surface.height_m = f64::NAN;
            },
            S::SurfaceHeightNotFinite,
        ),
        (
            "k nan",
            |c| c.surface.refraction = f64::NAN,
            S::SurfaceRefractionNotFinite,
        ),
        (
            "k 1",
            |c| c.surface.refraction = 1.0,
            S::SurfaceRefractionOutOfRange,
        ),
        (
            "plane with k",
            |c| c.surface.model = SfSurfaceModel::Plane as u32,
            S::SurfaceRefractionNeedsEllipsoid,
        ),
        (
            "cam lon 1e20",
            |c| c.pose.camera.lon_deg = 1e20,
            S::PoseCameraLonOutOfRange,
        ),
        (
            "cam h 1e5 + 1",
            |c| c.pose.camera.h_m = 100_001.0,
            S::PoseCameraHOutOfRange,
        ),
        (
            "yaw 1e300",
            |c| {
                c.pose.kind = SfPoseKind::Explicit as u32;
                c.pose.yaw_deg = 1e300;
                c.pose.pitch_deg = -1.0;
            },
            S::PoseYawOutOfRange,
        ),
        (
            "roll 361",
            |c| c.pose.roll_deg = 361.0,
            S::PoseRollOutOfRange,
        ),
        (
            "tgt lon -400",
            |c| c.pose.target.lon_deg = -400.0,
            S::PoseTargetLonOutOfRange,
        ),
        (
            "tgt h -1e20",
            |c| c.pose.target.h_m = -1e20,
            S::PoseTargetHOutOfRange,
        ),
        (
            "height -1e6",
            |c| {
                c.surface.height_given = 1;
                c.surface.height_m = -1e6;
            },
            S::SurfaceHeightOutOfRange,
        ),
        (
            "k 0.9 on f = 0.1",
            |c| {
                c.ellipsoid.inv_f = 10.0;
                c.surface.refraction = 0.9;
            },
            S::SurfaceRefractionAboveFlatteningBound,
        ),
        (
            "explicit pose, no height",
            |c| {
                c.pose.kind = SfPoseKind::Explicit as u32;
                c.pose.yaw_deg = 63.0;
                c.pose.pitch_deg = -1.2;
            },
            S::SurfaceHeightMissing,
        ),
    ]
}

#[test]
fn status_codes_are_distinct_and_far_from_zero_and_errno() {
    let all = SfStatus::all();
    assert_eq!(all.len(), 84);
    for (i, a) in all.iter().enumerate() {
        assert!(*a as u32 >= 4000 && (*a as u32) < 4500, "{a:?}");
        assert_eq!(SfStatus::from_code(*a as u32), Some(*a));
        for b in &all[i + 1..] {
            assert_ne!(*a as u32, *b as u32);
        }
        let t = text(sf_status_str(*a as u32)).unwrap();
        assert!(!t.is_empty() && t != "unknown status", "{a:?}");
        let is_config = (4200..4299).contains(&(*a as u32));
        assert_eq!(
            text(sf_status_field(*a as u32)).is_some(),
            is_config,
            "{a:?}"
        );
        if let Some(f) = text(sf_status_field(*a as u32)) {
            assert!(
                t.starts_with(&format!("{f}: ")),
                "{t} does not start with {f}"
            );
        }
    }
    assert_eq!(text(sf_status_str(0)).unwrap(), "unknown status");
    assert_eq!(text(sf_status_str(u32::MAX)).unwrap(), "unknown status");
    assert!(text(sf_status_field(4299)).is_none());
    assert!(text(sf_status_field(0)).is_none());
}

#[test]
fn every_description_fault_has_its_own_code_and_the_core_text() {
    let muts = mutations();
    let mut seen = Vec::new();
    let (ok, _) = init(&base());
    assert_eq!(ok, SfStatus::Ok);
    for (name, m, want) in &muts {
        let mut c = base();
        m(&mut c);
        let (got, cam) = init(&c);
        assert_eq!(got, *want, "{name}");
        // Written only on success: the object stays zeroed.
        assert!(cam.opaque.iter().all(|w| *w == 0), "{name}: camera written");
        assert!(!seen.contains(&got), "{name}: {got:?} twice");
        seen.push(got);
        // Where the core finds the fault, the code's text and field are the core's.
        if let Ok(core) = c.to_core() {
            let e: ConfigError = Camera::new(&core).unwrap_err();
            assert_eq!(config_status(&e), *want, "{name}");
            assert_eq!(
                text(sf_status_str(got as u32)).unwrap(),
                e.to_string(),
                "{name}"
            );
            assert_eq!(
                text(sf_status_field(got as u32)).unwrap(),
                e.field,
                "{name}"
            );
        }
    }
    // Every invalid-description code but the reserved fallback is provoked
    // (the σ codes, 4270–4281, by `each_bad_sigma_has_its_own_code_and_the_core_text`).
    for s in SfStatus::all() {
        let code = *s as u32;
        if (4200..4299).contains(&code) && !(4270..4282).contains(&code) {
            assert!(seen.contains(s), "{s:?} not provoked");
        }
    }
}

#[test]
fn defaults_are_documented_values_and_name_what_is_missing() {
    let mut c = MaybeUninit::<SfCameraConfig>::uninit();
    assert_eq!(
        // SAFETY: valid out-pointer.
        unsafe { sf_camera_config_default(c.as_mut_ptr()) },
        SfStatus::Ok
    );
    // SAFETY: written on Ok.
    let c = unsafe { c.assume_init() };
    assert_eq!(c.ellipsoid.a_m, 6_378_137.0);
    assert_eq!(c.ellipsoid.inv_f, 298.257_223_563);
    assert_eq!(c.pose.kind, SfPoseKind::TwoPoint as u32);
    assert_eq!(c.surface.model, SfSurfaceModel::Ellipsoid as u32);
    assert_eq!(c.surface.normal, SfNormal::Geodetic as u32);
    assert_eq!((c.surface.height_given, c.surface.refraction), (0, 0.0));
    assert!(c.lens.distortion.iter().all(|k| *k == 0.0));
    assert_eq!((c.lens.skew, c.pose.roll_deg), (0.0, 0.0));
    // Untouched defaults: the first missing field is named.
    let (s, _) = init(&c);
    assert_eq!(s, SfStatus::CameraWidthNotPositive);
    let mut d = c;
    d.lens.width = 10;
    d.lens.height = 10;
    d.lens.fx = 10.0;
    d.lens.fy = 10.0;
    assert_eq!(init(&d).0, SfStatus::CameraCxNotFinite);
    d.lens.cx = 4.5;
    d.lens.cy = 4.5;
    assert_eq!(init(&d).0, SfStatus::PoseCameraLatNotFinite);
    assert_eq!(
        // SAFETY: NULL is allowed and rejected.
        unsafe { sf_camera_config_default(std::ptr::null_mut()) },
        SfStatus::NullPointer
    );
}

fn core_camera() -> Camera {
    Camera::new(&base().to_core().unwrap()).unwrap()
}

fn pixel_grid() -> Vec<SfPixel> {
    let mut px = Vec::new();
    for j in 0..12 {
        for i in 0..16 {
            px.push(SfPixel {
                u: -40.0 + 133.37 * f64::from(i),
                v: -20.0 + 101.13 * f64::from(j),
            });
        }
    }
    px.push(SfPixel {
        u: f64::NAN,
        v: 0.0,
    });
    px
}

#[test]
fn locate_matches_the_core_to_the_bit_single_and_batch() {
    let (s, cam) = init(&base());
    assert_eq!(s, SfStatus::Ok);
    let core = core_camera();
    let px = pixel_grid();
    let sentinel = SfFix {
        lat_deg: -7.0,
        lon_deg: -7.0,
        h_m: -7.0,
        range_m: -7.0,
        east_m: -7.0,
        north_m: -7.0,
        footprint_along_m: -7.0,
        footprint_cross_m: -7.0,
        d_east_d_level: -7.0,
        d_north_d_level: -7.0,
    };
    let mut fixes = vec![sentinel; px.len()];
    let mut statuses = vec![SfStatus::InvalidConfig; px.len()];
    // SAFETY: all slices valid with their lengths.
    let s = unsafe {
        sf_locate_batch(
            &*cam,
            px.as_ptr(),
            px.len(),
            fixes.as_mut_ptr(),
            fixes.len(),
            statuses.as_mut_ptr(),
            statuses.len(),
        )
    };
    assert_eq!(s, SfStatus::Ok);
    let (mut ok, mut sky) = (0, 0);
    for (k, p) in px.iter().enumerate() {
        let mut one = sentinel;
        // SAFETY: valid camera and out-pointer.
        let st = unsafe { sf_locate(&*cam, p.u, p.v, &mut one) };
        assert_eq!(st, statuses[k]);
        match core.locate(p.u, p.v) {
            Ok(f) => {
                assert_eq!(st, SfStatus::Ok);
                assert_eq!(one, SfFix::from(f));
                assert_eq!(fixes[k], SfFix::from(f));
                assert_eq!(one.lat_deg.to_bits(), f.lat_deg.to_bits());
                ok += 1;
            }
            Err(e) => {
                assert_eq!(st, locate_status(e));
                assert_eq!(one, sentinel, "written on {st:?}");
                assert_eq!(fixes[k], sentinel, "batch wrote on {st:?}");
                sky += usize::from(st == SfStatus::AboveHorizon);
            }
        }
    }
    assert!(ok > 60 && sky > 60, "ok {ok}, sky {sky}");
    assert_eq!(statuses.last(), Some(&SfStatus::InvalidInput));
}

#[test]
fn project_matches_the_core_and_keeps_the_pixel_outside_the_image() {
    let (_, cam) = init(&base());
    let core = core_camera();
    let mut pts = Vec::new();
    for i in 0..20 {
        for j in 0..10 {
            pts.push(SfGeodetic {
                lat_deg: 54.520 + 0.0031 * f64::from(i),
                lon_deg: 18.540 + 0.0073 * f64::from(j),
                h_m: 31.4,
            });
        }
    }
    pts.push(SfGeodetic {
        lat_deg: 91.0,
        lon_deg: 0.0,
        h_m: 0.0,
    });
    let sentinel = SfPixel { u: -9.0, v: -9.0 };
    let mut pixels = vec![sentinel; pts.len()];
    let mut statuses = vec![SfStatus::InvalidConfig; pts.len()];
    // SAFETY: all slices valid with their lengths.
    let s = unsafe {
        sf_project_batch(
            &*cam,
            pts.as_ptr(),
            pts.len(),
            pixels.as_mut_ptr(),
            pixels.len(),
            statuses.as_mut_ptr(),
            statuses.len(),
        )
    };
    assert_eq!(s, SfStatus::Ok);
    let mut seen = std::collections::HashSet::new();
    for (k, g) in pts.iter().enumerate() {
        let mut one = sentinel;
        // SAFETY: valid camera and out-pointer.
        let st = unsafe { sf_project(&*cam, g.lat_deg, g.lon_deg, g.h_m, &mut one) };
        assert_eq!(st, statuses[k]);
        seen.insert(st as u32);
        match core.project(g.lat_deg, g.lon_deg, g.h_m) {
            Ok(p) => assert_eq!((one, pixels[k]), (SfPixel::from(p), SfPixel::from(p))),
            Err(ProjectError::OutsideImage { u, v }) => {
                assert_eq!(st, SfStatus::OutsideImage);
                assert_eq!((one, pixels[k]), (SfPixel { u, v }, SfPixel { u, v }));
            }
            Err(e) => {
                assert_eq!(st, project_status(e));
                assert_eq!((one, pixels[k]), (sentinel, sentinel));
            }
        }
    }
    for s in [
        SfStatus::Ok,
        SfStatus::OutsideImage,
        SfStatus::BehindCamera,
        SfStatus::InvalidInput,
    ] {
        assert!(seen.contains(&(s as u32)), "{s:?} not reached");
    }
}

#[test]
fn bad_calls_are_refused_and_write_nothing() {
    let (_, cam) = init(&base());
    let zero = SfCamera {
        opaque: [0; SF_CAMERA_WORDS],
    };
    let mut fix = MaybeUninit::<SfFix>::uninit();
    let null_cam: *const SfCamera = std::ptr::null();
    // SAFETY: every pointer is NULL, misaligned (never dereferenced: refused
    // first) or valid.
    unsafe {
        assert_eq!(
            sf_locate(null_cam, 1.0, 1.0, fix.as_mut_ptr()),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_locate(&*cam, 1.0, 1.0, std::ptr::null_mut()),
            SfStatus::NullPointer
        );
        assert_eq!(
            sf_locate(&zero, 960.0, 900.0, fix.as_mut_ptr()),
            SfStatus::CameraNotInitialized
        );
        let mis = (&*cam as *const SfCamera)
            .cast::<u8>()
            .add(4)
            .cast::<SfCamera>();
        assert_eq!(
            sf_locate(mis, 1.0, 1.0, fix.as_mut_ptr()),
            SfStatus::Misaligned
        );
        let mis_fix = fix.as_mut_ptr().cast::<u8>().add(1).cast::<SfFix>();
        assert_eq!(sf_locate(&*cam, 1.0, 1.0, mis_fix), SfStatus::Misaligned);
        let px = [SfPixel { u: 960.0, v: 900.0 }; 2];
        let mut f = [MaybeUninit::<SfFix>::uninit(); 2];
        let mut st = [SfStatus::InvalidConfig; 2];
        let fp = f.as_mut_ptr().cast::<SfFix>();
        let sp = st.as_mut_ptr();
        let batch =
            |n: usize, nf: usize, ns: usize| sf_locate_batch(&*cam, px.as_ptr(), n, fp, nf, sp, ns);
        assert_eq!(batch(0, 2, 2), SfStatus::BadLength);
        assert_eq!(batch(2, 1, 2), SfStatus::BadLength);
        assert_eq!(batch(2, 2, 1), SfStatus::BadLength);
        assert_eq!(
            batch(usize::MAX, usize::MAX, usize::MAX),
            SfStatus::BadLength
        );
        assert_eq!(sp.read(), SfStatus::InvalidConfig);
        assert_eq!(batch(2, 2, 2), SfStatus::Ok);
        assert_eq!((sp.read(), sp.add(1).read()), (SfStatus::Ok, SfStatus::Ok));
        let g = SfEllipsoid {
            a_m: SF_WGS84_A_M,
            inv_f: SF_WGS84_INV_F,
        };
        let mut e = MaybeUninit::<SfEcef>::uninit();
        assert_eq!(
            sf_geodetic_to_ecef(&g, f64::NAN, 0.0, 0.0, e.as_mut_ptr()),
            SfStatus::InvalidInput
        );
        assert_eq!(
            sf_geodetic_to_ecef(std::ptr::null(), 0.0, 0.0, 0.0, e.as_mut_ptr()),
            SfStatus::NullPointer
        );
        let bad = SfEllipsoid {
            a_m: 0.0,
            inv_f: 300.0,
        };
        assert_eq!(
            sf_geodetic_to_ecef(&bad, 0.0, 0.0, 0.0, e.as_mut_ptr()),
            SfStatus::EllipsoidANotPositive
        );
    }
}

#[test]
fn geodesy_matches_the_core() {
    let g = SfEllipsoid {
        a_m: SF_GRS80_A_M,
        inv_f: SF_GRS80_INV_F,
    };
    let ell = g.to_core().unwrap();
    for (lat, lon, h) in [
        (54.533, 18.563, 73.0),
        (-33.9, -151.2, -10.0),
        (90.0, 0.0, 1e6),
        (0.0, 180.0, 0.0),
    ] {
        let mut e = MaybeUninit::<SfEcef>::uninit();
        let mut back = MaybeUninit::<SfGeodetic>::uninit();
        let mut bow = MaybeUninit::<SfGeodetic>::uninit();
        // SAFETY: valid pointers; outputs read only after Ok.
        unsafe {
            assert_eq!(
                sf_geodetic_to_ecef(&g, lat, lon, h, e.as_mut_ptr()),
                SfStatus::Ok
            );
            let e = e.assume_init();
            let p = ell.to_ecef(shorefix_core::Geodetic::new(lat, lon, h));
            assert_eq!((e.x_m, e.y_m, e.z_m), (p.x, p.y, p.z));
            assert_eq!(
                sf_ecef_to_geodetic(&g, e.x_m, e.y_m, e.z_m, back.as_mut_ptr()),
                SfStatus::Ok
            );
            assert_eq!(back.assume_init(), SfGeodetic::from(ell.to_geodetic(p)));
            assert_eq!(
                sf_ecef_to_geodetic_bowring_1976(&g, e.x_m, e.y_m, e.z_m, bow.as_mut_ptr()),
                SfStatus::Ok
            );
            assert_eq!(bow.assume_init(), SfGeodetic::from(ell.bowring_1976(p)));
        }
    }
}

/// ECEF → geodetic with huge, tiny, NaN and infinite coordinates: a finite,
/// right answer (the core's, which `numeric_edges.rs` checks against a
/// bisection) or `SF_STATUS_INVALID_INPUT` with the output untouched — never
/// OK with NaN (1e155 m gave that).
#[test]
fn ecef_to_geodetic_refuses_what_it_cannot_convert() {
    let g = SfEllipsoid {
        a_m: SF_WGS84_A_M,
        inv_f: SF_WGS84_INV_F,
    };
    let ell = g.to_core().unwrap();
    type Reverse =
        unsafe extern "C" fn(*const SfEllipsoid, f64, f64, f64, *mut SfGeodetic) -> SfStatus;
    let both: [Reverse; 2] = [sf_ecef_to_geodetic, sf_ecef_to_geodetic_bowring_1976];
    for f in both {
        for p in [
            [1e155, 5e154, 3e154],
            [1.5e12, 0.0, 0.0],
            [0.0, -1e300, 0.0],
            [f64::MAX, f64::MAX, f64::MAX],
            [f64::NAN, 0.0, 0.0],
            [0.0, f64::INFINITY, 0.0],
            [0.0, 0.0, f64::NEG_INFINITY],
        ] {
            let sentinel = SfGeodetic {
                lat_deg: 1.5,
                lon_deg: 2.5,
                h_m: 3.5,
            };
            let mut out = sentinel;
            // SAFETY: valid pointers.
            let st = unsafe { f(&g, p[0], p[1], p[2], &mut out) };
            assert_eq!(st, SfStatus::InvalidInput, "{p:?}");
            assert_eq!(out, sentinel, "{p:?}: written on failure");
        }
    }
    for p in [
        [1e12, 5e11, 3e11],
        [4e6, 3e6, 3.5e6],
        [1e-200, 1e-200, 1e-200],
        [5e-324, 0.0, -5e-324],
        [0.0, 0.0, 0.0],
    ] {
        let mut out = MaybeUninit::<SfGeodetic>::uninit();
        // SAFETY: valid pointers; read only after Ok.
        unsafe {
            assert_eq!(
                sf_ecef_to_geodetic(&g, p[0], p[1], p[2], out.as_mut_ptr()),
                SfStatus::Ok,
                "{p:?}"
            );
            let got = out.assume_init();
            assert!(
                got.lat_deg.is_finite() && got.lon_deg.is_finite() && got.h_m.is_finite(),
                "{p:?} -> {got:?}"
            );
            let want = ell.to_geodetic(shorefix_core::DVec3::new(p[0], p[1], p[2]));
            assert_eq!(got, SfGeodetic::from(want), "{p:?}");
        }
    }
}

#[test]
fn frame_origin_and_surface_point_invert_a_fix() {
    let (_, cam) = init(&base());
    let mut fix = MaybeUninit::<SfFix>::uninit();
    let mut o = MaybeUninit::<SfGeodetic>::uninit();
    let mut p = MaybeUninit::<SfGeodetic>::uninit();
    // SAFETY: valid pointers; outputs read only after Ok.
    unsafe {
        assert_eq!(
            sf_locate(&*cam, 700.25, 800.5, fix.as_mut_ptr()),
            SfStatus::Ok
        );
        let f = fix.assume_init();
        assert_eq!(sf_camera_frame_origin(&*cam, o.as_mut_ptr()), SfStatus::Ok);
        let o = o.assume_init();
        assert_eq!((o.lat_deg, o.lon_deg, o.h_m), (54.5330, 18.5630, 31.4));
        assert_eq!(
            sf_camera_surface_point(&*cam, f.east_m, f.north_m, p.as_mut_ptr()),
            SfStatus::Ok
        );
        let p = p.assume_init();
        assert!((p.lat_deg - f.lat_deg).abs() < 1e-10 && (p.lon_deg - f.lon_deg).abs() < 1e-10);
        assert_eq!(
            sf_camera_surface_point(&*cam, f64::NAN, 0.0, std::ptr::null_mut()),
            SfStatus::NullPointer
        );
        let mut q = MaybeUninit::<SfGeodetic>::uninit();
        assert_eq!(
            sf_camera_surface_point(&*cam, f64::NAN, 0.0, q.as_mut_ptr()),
            SfStatus::InvalidInput
        );
        assert_eq!(
            sf_camera_surface_point(&*cam, 4e7, 0.0, q.as_mut_ptr()),
            SfStatus::NoConvergence
        );
    }
}

#[test]
fn version_and_size() {
    assert_eq!(text(sf_version()).unwrap(), shorefix_core::VERSION);
    assert_eq!(sf_camera_size(), std::mem::size_of::<SfCamera>());
    assert_eq!(std::mem::align_of::<SfCamera>(), SF_CAMERA_ALIGN);
}

/// Non-round σ (a swapped pair cannot pass).
fn sigmas() -> SfSigmas {
    SfSigmas {
        px: 0.5,
        yaw_deg: 0.011,
        pitch_deg: 0.023,
        roll_deg: 0.037,
        camera_h_m: 0.13,
        water_m: 0.29,
    }
}

#[test]
fn fix_carries_the_water_level_sensitivity() {
    let (_, cam) = init(&base());
    let core = core_camera();
    let mut fix = MaybeUninit::<SfFix>::uninit();
    assert_eq!(
        // SAFETY: valid camera and out-pointer.
        unsafe { sf_locate(&*cam, 960.0, 700.0, fix.as_mut_ptr()) },
        SfStatus::Ok
    );
    // SAFETY: written on Ok.
    let fix = unsafe { fix.assume_init() };
    let f = core.locate(960.0, 700.0).unwrap();
    assert_eq!(fix.d_east_d_level.to_bits(), f.d_east_d_level.to_bits());
    assert_eq!(fix.d_north_d_level.to_bits(), f.d_north_d_level.to_bits());
    // The water rising moves the fix toward the camera (the origin).
    let out = fix.east_m * fix.d_east_d_level + fix.north_m * fix.d_north_d_level;
    assert!(out < 0.0, "{fix:?}");
}

#[test]
fn uncertainty_matches_the_core_to_the_bit_single_and_batch() {
    let (_, cam) = init(&base());
    let core = core_camera();
    let sg = sigmas();
    let core_sg = Sigmas {
        px: 0.5,
        yaw_deg: 0.011,
        pitch_deg: 0.023,
        roll_deg: 0.037,
        camera_h_m: 0.13,
        water_m: 0.29,
    };
    assert_eq!(sg.to_core(), core_sg);
    let px = pixel_grid();
    let fs = SfFix {
        lat_deg: -7.0,
        lon_deg: -7.0,
        h_m: -7.0,
        range_m: -7.0,
        east_m: -7.0,
        north_m: -7.0,
        footprint_along_m: -7.0,
        footprint_cross_m: -7.0,
        d_east_d_level: -7.0,
        d_north_d_level: -7.0,
    };
    let us = SfUncertainty {
        sigma_along_m: -7.0,
        sigma_cross_m: -7.0,
        covariance_en: [[-7.0; 2]; 2],
    };
    let n = px.len();
    let (mut fixes, mut uncs, mut statuses) =
        (vec![fs; n], vec![us; n], vec![SfStatus::InvalidConfig; n]);
    // SAFETY: all slices valid with their lengths.
    let s = unsafe {
        sf_locate_with_uncertainty_batch(
            &*cam,
            &sg,
            px.as_ptr(),
            n,
            fixes.as_mut_ptr(),
            n,
            uncs.as_mut_ptr(),
            n,
            statuses.as_mut_ptr(),
            n,
        )
    };
    assert_eq!(s, SfStatus::Ok);
    let mut ok = 0;
    for (k, p) in px.iter().enumerate() {
        let (mut f1, mut u1) = (fs, us);
        // SAFETY: valid pointers.
        let st = unsafe { sf_locate_with_uncertainty(&*cam, p.u, p.v, &sg, &mut f1, &mut u1) };
        assert_eq!(st, statuses[k]);
        match core.locate_with_uncertainty(p.u, p.v, &core_sg) {
            Ok((f, u)) => {
                assert_eq!(st, SfStatus::Ok);
                assert_eq!((f1, u1), (SfFix::from(f), SfUncertainty::from(u)));
                assert_eq!((fixes[k], uncs[k]), (f1, u1));
                assert_eq!(u1.sigma_along_m.to_bits(), u.sigma_along_m.to_bits());
                assert_eq!(f1, SfFix::from(core.locate(p.u, p.v).unwrap()));
                assert!(u1.sigma_along_m > 0.0 && u1.sigma_cross_m > 0.0);
                ok += 1;
            }
            Err(e) => {
                assert_eq!(st, locate_status(e));
                assert_eq!((f1, u1), (fs, us), "written on {st:?}");
                assert_eq!((fixes[k], uncs[k]), (fs, us), "batch wrote on {st:?}");
            }
        }
    }
    assert!(ok > 60, "ok {ok}");
    assert_eq!(statuses.last(), Some(&SfStatus::InvalidInput));
}

#[test]
fn each_bad_sigma_has_its_own_code_and_the_core_text() {
    let (_, cam) = init(&base());
    type SigmaField = fn(&mut SfSigmas) -> &mut f64;
    let fields: [(&str, SigmaField, SfStatus, SfStatus); 6] = [
        (
            "uncertainty.sigma_px",
            |s| &mut s.px,
            SfStatus::UncertaintySigmaPxNotFinite,
            SfStatus::UncertaintySigmaPxNegative,
        ),
        (
            "uncertainty.sigma_yaw",
            |s| &mut s.yaw_deg,
            SfStatus::UncertaintySigmaYawNotFinite,
            SfStatus::UncertaintySigmaYawNegative,
        ),
        (
            "uncertainty.sigma_pitch",
            |s| &mut s.pitch_deg,
            SfStatus::UncertaintySigmaPitchNotFinite,
            SfStatus::UncertaintySigmaPitchNegative,
        ),
        (
            "uncertainty.sigma_roll",
            |s| &mut s.roll_deg,
            SfStatus::UncertaintySigmaRollNotFinite,
            SfStatus::UncertaintySigmaRollNegative,
        ),
        (
            "uncertainty.sigma_camera_h",
            |s| &mut s.camera_h_m,
            SfStatus::UncertaintySigmaCameraHNotFinite,
            SfStatus::UncertaintySigmaCameraHNegative,
        ),
        (
            "uncertainty.sigma_water",
            |s| &mut s.water_m,
            SfStatus::UncertaintySigmaWaterNotFinite,
            SfStatus::UncertaintySigmaWaterNegative,
        ),
    ];
    for (field, get, not_finite, negative) in fields {
        for (value, want) in [
            (f64::NAN, not_finite),
            (f64::INFINITY, not_finite),
            (-1e-9, negative),
        ] {
            let mut sg = sigmas();
            *get(&mut sg) = value;
            let core_err = sg.to_core().validate().unwrap_err();
            assert_eq!(core_err.field, field);
            let mut fix = MaybeUninit::<SfFix>::uninit();
            let mut unc = MaybeUninit::<SfUncertainty>::uninit();
            // SAFETY: valid pointers.
            let s = unsafe {
                sf_locate_with_uncertainty(
                    &*cam,
                    960.0,
                    700.0,
                    &sg,
                    fix.as_mut_ptr(),
                    unc.as_mut_ptr(),
                )
            };
            assert_eq!(s, want, "{field} = {value}");
            assert_eq!(config_status(&core_err), want);
            assert_eq!(text(sf_status_field(s as u32)).unwrap(), field);
            assert_eq!(text(sf_status_str(s as u32)).unwrap(), core_err.to_string());
        }
    }
    // Zero σ is allowed (that input is left out); all zero is a zero ellipse.
    let zero = SfSigmas::default();
    let mut fix = MaybeUninit::<SfFix>::uninit();
    let mut unc = MaybeUninit::<SfUncertainty>::uninit();
    // SAFETY: valid pointers.
    let s = unsafe {
        sf_locate_with_uncertainty(
            &*cam,
            960.0,
            700.0,
            &zero,
            fix.as_mut_ptr(),
            unc.as_mut_ptr(),
        )
    };
    assert_eq!(s, SfStatus::Ok);
    // SAFETY: written on Ok.
    let unc = unsafe { unc.assume_init() };
    assert_eq!(unc.sigma_along_m, 0.0);
    assert_eq!(unc.covariance_en, [[0.0; 2]; 2]);
}
