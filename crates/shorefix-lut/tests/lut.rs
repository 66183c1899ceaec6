//! Lookup maps end to end: generator vs the core, EXR round trips for every
//! lossless compression, open errors, and the sampler's accuracy.

use std::path::{Path, PathBuf};

use exr::prelude::*;
use shorefix_core::Camera;
use shorefix_lut::*;

/// A Gdynia-like camera shrunk to 192 × 108 with non-round intrinsics (a
/// swapped fx/fy or cx/cy cannot pass), distortion and refraction; the
/// horizon crosses the frame, so maps have sky (NaN) and sea.
const SMALL: &str = r#"
[camera]
width = 192
height = 108
fx = 220.13
fy = 219.71
cx = 95.37
cy = 53.91
distortion = [-0.12, 0.03, 0.0004, -0.0002, 0.0]

[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
roll = 0.7

[surface]
refraction = 0.13
"#;

fn camera(text: &str) -> Camera {
    shorefix_config::load_str(text).expect("valid camera")
}

fn generate(text: &str) -> (Camera, Channels) {
    let cam = camera(text);
    let mut ch = Channels::for_camera(&cam);
    let mut last = 0;
    generate_cpu(&cam, ch.as_mut_slices(), &mut |rows| {
        assert!(rows > last, "progress must advance");
        last = rows;
    })
    .expect("generates");
    assert_eq!(last, cam.lens().height, "progress ends at the height");
    (cam, ch)
}

fn write(dir: &Path, name: &str, text: &str, ch: &Channels, c: MapCompression) -> PathBuf {
    let path = dir.join(name);
    write_exr(&path, ch, text, camera(text).frame_origin(), c).expect("writes");
    path
}

fn open_err(path: &Path) -> LutError {
    match Lut::open(path) {
        Ok(_) => panic!("{} opened but must not", path.display()),
        Err(e) => e,
    }
}

#[test]
fn generator_is_the_core_at_every_pixel_centre_and_nan_together() {
    let (cam, ch) = generate(SMALL);
    let mut valid = 0;
    let (mut exact, mut values) = (0, 0);
    for j in 0..ch.height {
        for i in 0..ch.width {
            let got = ch.pixel(i, j).expect("inside");
            // The generator walks rows with `locate_near` (undistortion
            // started from the previous pixel): the same answer as the cold
            // `locate` up to its 1e-9 px tolerance, so the f32 values agree
            // to within one f32 step where rounding falls differently.
            let want = locate_pixel(&cam, i, j);
            for (k, (g, w)) in got.iter().zip(want).enumerate() {
                values += 1;
                if g.to_bits() == w.to_bits() {
                    exact += 1;
                    continue;
                }
                let step = (f32::from_bits(w.to_bits() + 1) - w).abs();
                assert!(
                    (g - w).abs() <= step,
                    "pixel ({i}, {j}) channel {k}: {g} vs {w}"
                );
            }
            let nans = got.iter().filter(|x| x.is_nan()).count();
            assert!(
                nans == 0 || nans == 7,
                "pixel ({i}, {j}): NaN in some channels only"
            );
            if nans == 0 {
                valid += 1;
                let f = cam.locate(f64::from(i), f64::from(j)).expect("valid pixel");
                assert!((f64::from(got[2]) - f.east_m).abs() <= f.east_m.abs() * 6e-8 + 1e-9);
            } else {
                assert!(cam.locate(f64::from(i), f64::from(j)).is_err());
            }
        }
    }
    assert!(
        exact * 1000 >= values * 999,
        "bit-equal to the cold core in {exact} of {values} values"
    );
    let n = ch.len();
    assert!(
        valid > n / 4 && valid < n,
        "map must hold sea and sky: {valid}/{n}"
    );
    let s = ch.stats();
    assert_eq!((s.pixels, s.valid), (n as u64, valid as u64));
    assert!(s.range_min_m > 40.0 && s.range_max_m > s.range_min_m);
}

#[test]
fn generator_refuses_wrong_buffer_sizes() {
    let cam = camera(SMALL);
    let mut short = Channels::new(191, 108).expect("size");
    let e = generate_cpu(&cam, short.as_mut_slices(), &mut |_| {}).expect_err("refused");
    assert!(e.to_string().contains("channel lat"), "{e}");
}

#[test]
fn round_trip_is_bit_exact_for_every_lossless_compression() {
    let (cam, ch) = generate(SMALL);
    let dir = tempfile::tempdir().expect("tempdir");
    for c in MapCompression::ALL {
        let path = write(dir.path(), &format!("{c}.exr"), SMALL, &ch, c);
        let (back, header) = read_exr(&path).expect("reads");
        assert_eq!((back.width, back.height), (ch.width, ch.height));
        for (k, (a, b)) in ch.data.iter().zip(&back.data).enumerate() {
            assert_eq!(a.len(), b.len());
            let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(
                same,
                "{c}: channel {} not bit-exact",
                Channel::ALL[k].name()
            );
        }
        assert_eq!(header.compression, c);
        assert_eq!(header.camera_toml, SMALL);
        assert_eq!(header.version, shorefix_core::VERSION);
        assert_eq!(header.origin, cam.frame_origin());
    }
}

#[test]
fn one_pass_writer_is_the_generator_and_writer_bit_for_bit() {
    let (cam, ch) = generate(SMALL);
    let want = ch.stats();
    let dir = tempfile::tempdir().expect("tempdir");
    for c in MapCompression::ALL {
        let path = dir.path().join(format!("one-pass-{c}.exr"));
        let mut rows = Vec::new();
        let stats = write_cpu_exr(&path, &cam, SMALL, c, &mut |r| rows.push(r)).expect("writes");
        assert_eq!(stats, want, "{c}: stats");
        assert!(
            rows.windows(2).all(|w| w[0] <= w[1]),
            "{c}: progress {rows:?}"
        );
        assert_eq!(
            rows.last(),
            Some(&ch.height),
            "{c}: progress ends at the height"
        );
        let (back, header) = read_exr(&path).expect("reads");
        assert_eq!(header.compression, c);
        assert_eq!(header.camera_toml, SMALL);
        assert_eq!(header.origin, cam.frame_origin());
        for (k, (a, b)) in ch.data.iter().zip(&back.data).enumerate() {
            let same = a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same, "{c}: channel {} differs", Channel::ALL[k].name());
        }
    }
    let e = write_cpu_exr(
        &dir.path().join("no/such/dir/map.exr"),
        &cam,
        SMALL,
        MapCompression::Zip,
        &mut |_| {},
    )
    .expect_err("no directory");
    assert!(e.to_string().contains("no/such/dir"), "{e}");
}

#[test]
fn rewriting_replaces_the_map_and_leaves_no_temporary_files() {
    let (_, ch) = generate(SMALL);
    let dir = tempfile::tempdir().expect("tempdir");
    write(dir.path(), "m.exr", SMALL, &ch, MapCompression::None);
    write(dir.path(), "m.exr", SMALL, &ch, MapCompression::Zip);
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["m.exr"]);
    let l = Lut::open(dir.path().join("m.exr")).expect("opens");
    assert_eq!(l.header().compression, MapCompression::Zip);
}

#[test]
fn a_failed_write_leaves_the_good_map_intact() {
    let (_, ch) = generate(SMALL);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = write(dir.path(), "m.exr", SMALL, &ch, MapCompression::Zip);
    let before = std::fs::read(&path).expect("read");
    // Buffers that do not match their size: refused before anything is written.
    let mut bad = ch.clone();
    bad.data[4].pop();
    let e = write_exr(
        &path,
        &bad,
        SMALL,
        camera(SMALL).frame_origin(),
        MapCompression::Zip,
    )
    .expect_err("refused");
    assert!(e.to_string().contains("channel range"), "{e}");
    // A target that cannot be replaced (a directory): fails at the rename.
    let blocked = dir.path().join("blocked.exr");
    std::fs::create_dir(&blocked).expect("mkdir");
    assert!(write_exr(
        &blocked,
        &ch,
        SMALL,
        camera(SMALL).frame_origin(),
        MapCompression::Zip
    )
    .is_err());
    assert_eq!(
        std::fs::read(&path).expect("read"),
        before,
        "good map changed"
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["blocked.exr", "m.exr"],
        "temporary files left behind"
    );
}

#[test]
fn corrupt_truncated_and_foreign_files_are_clear_errors() {
    let (_, ch) = generate(SMALL);
    let dir = tempfile::tempdir().expect("tempdir");
    let path = write(dir.path(), "m.exr", SMALL, &ch, MapCompression::Zip);
    let bytes = std::fs::read(&path).expect("read");

    let t = dir.path().join("truncated.exr");
    std::fs::write(&t, &bytes[..bytes.len() * 2 / 3]).expect("write");
    let e = open_err(&t);
    assert!(matches!(e, LutError::Format(_)), "{e:?}");
    assert!(e.to_string().contains("truncated.exr"), "{e}");

    let c = dir.path().join("corrupt.exr");
    let mut flipped = bytes.clone();
    let n = flipped.len();
    for b in &mut flipped[n / 2..n / 2 + 4096] {
        *b ^= 0x5a;
    }
    std::fs::write(&c, &flipped).expect("write");
    let e = open_err(&c);
    assert!(matches!(e, LutError::Format(_)), "{e:?}");
    assert!(e.to_string().contains("corrupt"), "{e}");

    let h = dir.path().join("header_cut.exr");
    std::fs::write(&h, &bytes[..200]).expect("write");
    assert!(matches!(open_err(&h), LutError::Format(_)));

    let x = dir.path().join("text.exr");
    std::fs::write(&x, "not an image\n").expect("write");
    let e = open_err(&x);
    assert!(e.to_string().contains("not a readable OpenEXR file"), "{e}");

    let e = open_err(&dir.path().join("missing.exr"));
    assert!(
        matches!(e, LutError::Io(_)) && e.to_string().contains("missing.exr"),
        "{e}"
    );
}

/// Writes an EXR with arbitrary channels and the shorefix attributes, as a
/// foreign tool might: a map channel of the camera's size holds the
/// camera's map, any other channel 1.0.
fn foreign(
    path: &Path,
    w: usize,
    h: usize,
    names: &[&str],
    half: bool,
    camera: &str,
    c: Compression,
) {
    let (cam, map) = generate(camera);
    let fits = (w, h) == (cam.lens().width as usize, cam.lens().height as usize);
    let list: SmallVec<[AnyChannel<FlatSamples>; 4]> = names
        .iter()
        .map(|n| {
            let values = match Channel::from_name(n) {
                Some(ch) if fits => map.channel(ch).to_vec(),
                _ => vec![1.0; w * h],
            };
            let data = if half {
                FlatSamples::F16(values.into_iter().map(f16::from_f32).collect())
            } else {
                FlatSamples::F32(values)
            };
            AnyChannel::new(*n, data)
        })
        .collect();
    let mut attrs = LayerAttributes::default();
    attrs.other.insert(
        Text::from(ATTR_VERSION),
        AttributeValue::Text(Text::from("0.1.0")),
    );
    attrs.other.insert(
        Text::from(ATTR_CAMERA),
        AttributeValue::Text(Text::from(camera)),
    );
    let o = shorefix_config::load_str(camera)
        .expect("camera")
        .frame_origin();
    let mut bytes = SmallVec::new();
    for x in [o.lat_deg, o.lon_deg, o.h_m] {
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    attrs.other.insert(
        Text::from(ATTR_ORIGIN),
        AttributeValue::Custom {
            kind: Text::from("v3d"),
            bytes,
        },
    );
    let enc = Encoding {
        compression: c,
        blocks: Blocks::ScanLines,
        line_order: LineOrder::Increasing,
    };
    let layer = Layer::new((w, h), attrs, enc, AnyChannels::sort(list));
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .expect("foreign file");
}

const SEVEN: [&str; 7] = [
    "lat",
    "lon",
    "east",
    "north",
    "range",
    "footprint_along",
    "footprint_cross",
];

#[test]
fn wrong_channels_types_sizes_and_compressions_are_named() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("f.exr");
    let z = Compression::ZIP16;

    foreign(&p, 192, 108, &SEVEN, false, SMALL, z);
    assert!(
        Lut::open(&p).is_ok(),
        "the well-formed foreign map must open"
    );

    foreign(&p, 192, 108, &SEVEN[..6], false, SMALL, z);
    let e = open_err(&p);
    assert!(
        matches!(e, LutError::Channels(_)) && e.to_string().contains("footprint_cross"),
        "{e}"
    );

    let mut extra = SEVEN.to_vec();
    extra.push("Z");
    foreign(&p, 192, 108, &extra, false, SMALL, z);
    let e = open_err(&p);
    assert!(e.to_string().contains("unexpected channel \"Z\""), "{e}");

    foreign(&p, 192, 108, &SEVEN, true, SMALL, z);
    let e = open_err(&p);
    assert!(e.to_string().contains("is HALF, expected FLOAT"), "{e}");

    foreign(&p, 190, 108, &SEVEN, false, SMALL, z);
    let e = open_err(&p);
    assert!(
        matches!(e, LutError::Size(_)) && e.to_string().contains("190x108"),
        "{e}"
    );

    foreign(&p, 192, 108, &SEVEN, false, SMALL, Compression::PXR24);
    let e = open_err(&p);
    assert!(
        matches!(e, LutError::Compression(_)) && e.to_string().contains("PXR24"),
        "{e}"
    );

    let other = SMALL.replace("lat = 54.5330", "lat = 54.5331");
    foreign(&p, 192, 108, &SEVEN, false, &other, z);
    assert!(Lut::open(&p).is_ok());
    let broken = SMALL.replace("fx = 220.13", "fx = -1.0");
    // Writing needs a loadable camera for the origin; write the good one, then
    // swap the camera text for a broken one of the same length.
    foreign(
        &p,
        192,
        108,
        &SEVEN,
        false,
        SMALL,
        Compression::Uncompressed,
    );
    let mut bytes = std::fs::read(&p).expect("read");
    let pos = bytes
        .windows(11)
        .position(|w| w == b"fx = 220.13")
        .expect("camera text");
    bytes[pos..pos + 11].copy_from_slice(b"fx = -1.000");
    std::fs::write(&p, bytes).expect("write");
    let e = open_err(&p);
    assert!(
        matches!(e, LutError::Camera(_)) && e.to_string().contains("camera.fx"),
        "{e} ({broken:.0})"
    );
}

#[test]
fn missing_or_mistyped_attributes_are_named() {
    let (_, ch) = generate(SMALL);
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(dir.path(), "m.exr", SMALL, &ch, MapCompression::None);
    let bytes = std::fs::read(&p).expect("read");
    // Rename the attribute in place (same length): "shorefix.origin" → "shorefix.origix".
    let pos = bytes
        .windows(15)
        .position(|w| w == b"shorefix.origin")
        .expect("attr");
    let mut b = bytes.clone();
    b[pos + 14] = b'x';
    std::fs::write(&p, &b).expect("write");
    let e = open_err(&p);
    assert!(
        matches!(e, LutError::Attribute(_)) && e.to_string().contains("shorefix.origin is missing"),
        "{e}"
    );
    // Change the origin's type name "v3d" → "v3f" (the file stays well-formed for exr).
    let mut b = bytes.clone();
    let t = pos + 16;
    assert_eq!(&b[t..t + 3], b"v3d");
    b[t + 2] = b'f';
    std::fs::write(&p, &b).expect("write");
    let e = open_err(&p);
    assert!(e.to_string().contains("expected v3d"), "{e}");
    // An origin that is not the camera's frame origin: bump a byte of lat.
    let mut b = bytes;
    let v = t + 4 + 4; // after "v3d\0" and the i32 size
    b[v + 5] ^= 0x10;
    std::fs::write(&p, &b).expect("write");
    let e = open_err(&p);
    assert!(e.to_string().contains("is not the frame origin"), "{e}");
}

/// Half an f32 ulp of |x|: the rounding of a stored value.
fn half_ulp(x: f64) -> f64 {
    let f = x.abs() as f32;
    f64::from(f32::from_bits(f.to_bits() + 1) - f) / 2.0
}

#[test]
fn samples_at_pixel_centres_are_the_stored_values_and_the_located_position() {
    let (cam, ch) = generate(SMALL);
    let lut = Lut::new(ch.clone(), SMALL).expect("lut");
    let mut checked = 0;
    for j in 0..ch.height {
        for i in 0..ch.width {
            let px = ch.pixel(i, j).expect("inside");
            let r = lut.sample(f64::from(i), f64::from(j));
            let Ok(s) = r else {
                assert!(px[2].is_nan(), "({i}, {j}) valid but {r:?}");
                continue;
            };
            let stored = [
                s.east_m,
                s.north_m,
                s.range_m,
                s.footprint_along_m,
                s.footprint_cross_m,
            ];
            for (k, v) in stored.into_iter().enumerate() {
                assert_eq!(v, f64::from(px[k + 2]), "({i}, {j}) channel {k}");
            }
            let f = cam.locate(f64::from(i), f64::from(j)).expect("valid");
            // Horizontal distance between the sampled and the located point.
            let g = cam
                .ellipsoid()
                .to_ecef(shorefix_core::Geodetic::new(s.lat_deg, s.lon_deg, s.h_m));
            let t = cam
                .ellipsoid()
                .to_ecef(shorefix_core::Geodetic::new(f.lat_deg, f.lon_deg, f.h_m));
            let d = (g - t).length();
            // f32 east/north round to half an ulp each; 1 mm holds while that is
            // ≤ 0.49 mm per axis (|e|, |n| < 16 384 m), the quantisation beyond.
            let bound = (0.001f64).max(1e-6 + half_ulp(f.east_m).hypot(half_ulp(f.north_m)));
            assert!(d <= bound, "({i}, {j}): {d} m from locate, bound {bound}");
            assert!(
                (s.h_m - f.h_m).abs() < 1e-5,
                "height {} vs {}",
                s.h_m,
                f.h_m
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "{checked}");
}

/// Picks one of (east, north, range) from a corner.
type Get = fn(&(f64, f64, f64)) -> f64;

#[test]
fn samples_between_centres_are_within_the_bilinear_bound() {
    let (cam, ch) = generate(SMALL);
    let lut = Lut::new(ch, SMALL).expect("lut");
    let at = |u: f64, v: f64| cam.locate(u, v).ok();
    // Deterministic spread of sub-pixel points (a Weyl sequence).
    let (mut worst, mut n) = (0.0f64, 0);
    for k in 0..4000u32 {
        let u = 1.0 + (f64::from(k) * 0.618_033_988_75).fract() * 189.0;
        let v = 1.0 + (f64::from(k) * 0.754_877_666_25).fract() * 105.0;
        let (i0, j0) = (u.floor(), v.floor());
        // Second differences at the four corners estimate f_uu and f_vv there.
        let mut corners = Vec::new();
        for (di, dj) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let (i, j) = (i0 + di, j0 + dj);
            let c = [
                at(i, j),
                at(i - 1.0, j),
                at(i + 1.0, j),
                at(i, j - 1.0),
                at(i, j + 1.0),
            ];
            if c.iter().any(Option::is_none) {
                break;
            }
            corners.push(c.map(|f| {
                f.map(|f| (f.east_m, f.north_m, f.range_m))
                    .unwrap_or_default()
            }));
        }
        if corners.len() < 4 {
            // Within a pixel of the horizon: the sampler must say so.
            if at(i0, j0).is_none()
                || at(i0 + 1.0, j0 + 1.0).is_none()
                || at(i0, j0 + 1.0).is_none()
                || at(i0 + 1.0, j0).is_none()
            {
                assert_eq!(
                    lut.sample(u, v).err(),
                    Some(SampleError::NoIntersection),
                    "({u}, {v})"
                );
            }
            continue;
        }
        let Some(truth) = at(u, v) else { continue };
        let s = lut.sample_local(u, v).expect("interior sample");
        let comps: [(Get, f64, f64); 3] = [
            (|c| c.0, s.east_m, truth.east_m),
            (|c| c.1, s.north_m, truth.north_m),
            (|c| c.2, s.range_m, truth.range_m),
        ];
        for (get, got, want) in comps {
            let mut d2 = 0.0f64;
            for c in &corners {
                let (f, l, r, up, down) =
                    (get(&c[0]), get(&c[1]), get(&c[2]), get(&c[3]), get(&c[4]));
                d2 = d2.max((l - 2.0 * f + r).abs() + (up - 2.0 * f + down).abs());
            }
            // Bilinear error ≤ (max|f_uu| + max|f_vv|)/8 on a unit cell; the
            // corner second differences estimate the maxima, ×2 for their
            // variation across the cell; plus half an f32 ulp of the stored
            // corners (the weights sum to 1).
            let bound = 2.0 * d2 / 8.0 + half_ulp(want) + 1e-9;
            let err = (got - want).abs();
            assert!(
                err <= bound,
                "({u}, {v}): {got} vs {want}, error {err} > bound {bound}"
            );
            worst = worst.max(err / bound);
        }
        n += 1;
    }
    assert!(n > 1500, "{n} interior samples");
    eprintln!("worst error / bound over {n} samples: {worst:.3}");
}

#[test]
fn sampler_edges_horizon_and_bad_input() {
    let (_, ch) = generate(SMALL);
    let lut = Lut::new(ch.clone(), SMALL).expect("lut");
    let (w, h) = (f64::from(ch.width), f64::from(ch.height));
    assert_eq!(
        lut.sample(f64::NAN, 50.0).err(),
        Some(SampleError::NotFinite)
    );
    assert_eq!(
        lut.sample(10.0, f64::INFINITY).err(),
        Some(SampleError::NotFinite)
    );
    assert_eq!(
        lut.sample(-0.51, h - 1.0).err(),
        Some(SampleError::OutsideImage)
    );
    assert_eq!(
        lut.sample(w - 0.49, h - 1.0).err(),
        Some(SampleError::OutsideImage)
    );
    assert_eq!(
        lut.sample(10.0, h - 0.49).err(),
        Some(SampleError::OutsideImage)
    );
    // The outer half pixel extrapolates the last cell linearly.
    let (a, b) = (
        lut.sample_local(0.0, h - 1.0).expect("a"),
        lut.sample_local(1.0, h - 1.0).expect("b"),
    );
    let e = lut.sample_local(-0.5, h - 1.0).expect("border");
    assert!((e.east_m - (1.5 * a.east_m - 0.5 * b.east_m)).abs() < 1e-6);
    // The horizon: in some column, the first valid row j has a NaN row above;
    // a sample between them is NoIntersection, the centre of j is valid.
    let col = 96;
    let j = (0..ch.height)
        .find(|&j| !ch.pixel(col, j).expect("in")[2].is_nan())
        .expect("sea");
    assert!(j > 0, "the horizon must be inside the frame");
    assert!(lut.sample(f64::from(col), f64::from(j)).is_ok());
    assert_eq!(
        lut.sample(f64::from(col), f64::from(j) - 0.25).err(),
        Some(SampleError::NoIntersection)
    );
    assert_eq!(
        lut.sample(f64::from(col) + 0.5, 0.0).err(),
        Some(SampleError::NoIntersection)
    );
    assert_eq!(
        lut.stored(Channel::Range, col, j),
        Some(ch.pixel(col, j).expect("in")[4])
    );
    assert_eq!(lut.stored(Channel::Lat, col, j), None);
    // A camera file of another size is refused.
    let e = Lut::new(ch, &SMALL.replace("width = 192", "width = 193")).expect_err("refused");
    assert!(e.to_string().contains("192x108"), "{e}");
}
