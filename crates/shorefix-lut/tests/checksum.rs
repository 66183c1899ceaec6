//! Corrupt maps are refused at open: the pixel checksum in
//! `shorefix.checksum` (CRC-32C of the decoded samples, row by row, channel
//! by channel in file order, little-endian), recomputed here straight from
//! the file's bytes or from the exr crate's own decoding, and the sparse
//! check of stored pixels against the map's camera.

use std::path::{Path, PathBuf};

use shorefix_lut::*;

mod support;
use support::scaled;

const NAME: &[u8] = b"shorefix.checksum\0";

/// An uncompressed single-part map of the Gdynia camera at 1/20 size.
fn uncompressed(dir: &Path) -> (PathBuf, Vec<u8>, shorefix_core::Camera) {
    let text = scaled("gdynia.toml", 20.0);
    let cam = shorefix_config::load_str(&text).expect("camera");
    let mut ch = Channels::for_camera(&cam);
    generate_cpu(&cam, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let path = dir.join("plain.exr");
    write_exr(&path, &ch, &text, cam.frame_origin(), MapCompression::None).expect("writes");
    let bytes = std::fs::read(&path).expect("read");
    (path, bytes, cam)
}

/// The offsets of an uncompressed single-part map's chunks (from its offset
/// table, which follows the header's closing zero byte).
fn chunk_offsets(bytes: &[u8], rows: usize) -> Vec<usize> {
    let mut at = 8;
    // Attributes: name\0 type\0 size(i32) data, until an empty name.
    while bytes[at] != 0 {
        let name_end = at + bytes[at..].iter().position(|&b| b == 0).expect("name");
        let type_end = name_end
            + 1
            + bytes[name_end + 1..]
                .iter()
                .position(|&b| b == 0)
                .expect("type");
        let size = i32::from_le_bytes(bytes[type_end + 1..type_end + 5].try_into().expect("size"));
        at = type_end + 5 + size as usize;
    }
    at += 1;
    (0..rows)
        .map(|k| {
            let o = at + 8 * k;
            u64::from_le_bytes(bytes[o..o + 8].try_into().expect("offset")) as usize
        })
        .collect()
}

/// The stored checksum text's digits: (position, value).
fn stored_checksum(bytes: &[u8]) -> (usize, String) {
    let at = bytes
        .windows(NAME.len())
        .position(|w| w == NAME)
        .expect("a checksum attribute");
    // name, "string\0", size (4 bytes), then "crc32c:" and 8 digits.
    let value = at + NAME.len() + 7 + 4;
    let text = String::from_utf8(bytes[value..value + 15].to_vec()).expect("text");
    assert!(text.starts_with("crc32c:"), "{text}");
    (value + 7, text[7..].to_owned())
}

/// The documented checksum of an uncompressed map, from its bytes: every
/// chunk's samples (each chunk: y, byte count, the row's channels in file
/// order, little-endian) in increasing y.
fn checksum_of_uncompressed(bytes: &[u8], rows: usize) -> u32 {
    let mut crc = 0;
    for o in chunk_offsets(bytes, rows) {
        let n = i32::from_le_bytes(bytes[o + 4..o + 8].try_into().expect("size")) as usize;
        crc = crc32c::crc32c_append(crc, &bytes[o + 8..o + 8 + n]);
    }
    crc
}

fn open_message(path: &Path) -> String {
    match Lut::open(path) {
        Ok(_) => panic!("{} opened but must not", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_stored_checksum_is_the_crc32c_of_the_uncompressed_samples() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, bytes, cam) = uncompressed(dir.path());
    let (_, digits) = stored_checksum(&bytes);
    let rows = cam.lens().height as usize;
    assert_eq!(
        digits,
        format!("{:08x}", checksum_of_uncompressed(&bytes, rows))
    );
}

/// The checksum of every compression and writer is the one of the samples
/// as the exr crate decodes them (row, channel in file order, sample).
#[test]
fn every_writer_and_compression_stores_the_checksum_of_its_samples() {
    use exr::prelude::*;
    let dir = tempfile::tempdir().expect("tempdir");
    let text = scaled("cliff200.toml", 40.0);
    let cam = shorefix_config::load_str(&text).expect("camera");
    let mut ch = Channels::for_camera(&cam);
    generate_cpu(&cam, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let mut files = Vec::new();
    for c in MapCompression::ALL {
        let a = dir.path().join(format!("cpu-{c}.exr"));
        write_cpu_exr(&a, &cam, &text, c, &mut |_| {}).expect("writes");
        let b = dir.path().join(format!("buffers-{c}.exr"));
        write_exr(&b, &ch, &text, cam.frame_origin(), c).expect("writes");
        let l = dir.path().join(format!("levels-{c}.exr"));
        let levels: Vec<MapLevel> = [40.0, 48.2, 55.0]
            .iter()
            .map(|&h| MapLevel {
                level: h,
                level_h: h,
            })
            .collect();
        write_exr_levels(
            &l,
            &cam,
            &text,
            &levels,
            c,
            &mut |_, cam_k, out| generate_cpu(cam_k, out.as_mut_slices(), &mut |_| {}),
            &mut |_| {},
        )
        .expect("writes");
        files.extend([a, b, l]);
    }
    for f in &files {
        let image = read_all_flat_layers_from_file(f).expect("exr reads");
        for (k, layer) in image.layer_data.iter().enumerate() {
            let w = layer.size.width();
            let mut crc = 0;
            for y in 0..layer.size.height() {
                // exr keeps the channel list sorted by name, as the file does.
                for c in &layer.channel_data.list {
                    let FlatSamples::F32(v) = &c.sample_data else {
                        panic!("not FLOAT")
                    };
                    let row: Vec<u8> = v[y * w..(y + 1) * w]
                        .iter()
                        .flat_map(|x| x.to_le_bytes())
                        .collect();
                    crc = crc32c::crc32c_append(crc, &row);
                }
            }
            let stored = layer
                .attributes
                .other
                .get(&Text::from("shorefix.checksum"))
                .unwrap_or_else(|| panic!("{}: part {k} has no checksum", f.display()));
            let AttributeValue::Text(t) = stored else {
                panic!("{}: not a string", f.display())
            };
            assert_eq!(
                t.to_string(),
                format!("crc32c:{crc:08x}"),
                "{} part {k}",
                f.display()
            );
        }
        Lut::open(f).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn a_flipped_bit_in_any_channel_is_a_checksum_mismatch() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, bytes, cam) = uncompressed(dir.path());
    let (w, h) = (cam.lens().width as usize, cam.lens().height as usize);
    let offsets = chunk_offsets(&bytes, h);
    let bad = dir.path().join("flipped.exr");
    // Pixels in the sky, on the sea near the camera and far off; bits in the
    // mantissa's foot, its top and the sign; every one of the 7 channels.
    for c in 0..7 {
        for (x, y) in [(3, 2), (w / 2, h - 1), (w - 1, h / 2 + 3)] {
            for bit in [0u32, 22, 31] {
                let mut b = bytes.clone();
                let at = offsets[y] + 8 + (c * w + x) * 4 + bit as usize / 8;
                b[at] ^= 1 << (bit % 8);
                std::fs::write(&bad, &b).expect("write");
                let m = open_message(&bad);
                assert!(
                    m.contains("map checksum mismatch") && m.contains("flipped.exr"),
                    "channel {c} ({x}, {y}) bit {bit}: {m}"
                );
            }
        }
    }
}

/// The map's pixel data zeroed (every chunk's samples, the chunk headers
/// kept): refused by the checksum, and — with the attribute gone, as in a
/// map written before it existed — by the sparse check.
#[test]
fn an_all_zero_map_is_refused_with_or_without_its_checksum() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, bytes, cam) = uncompressed(dir.path());
    let h = cam.lens().height as usize;
    let mut zero = bytes.clone();
    for o in chunk_offsets(&bytes, h) {
        let n = i32::from_le_bytes(bytes[o + 4..o + 8].try_into().expect("size")) as usize;
        zero[o + 8..o + 8 + n].fill(0);
    }
    let p = dir.path().join("zero.exr");
    std::fs::write(&p, &zero).expect("write");
    let m = open_message(&p);
    assert!(m.contains("map checksum mismatch"), "{m}");

    let at = zero
        .windows(NAME.len())
        .position(|w| w == NAME)
        .expect("attribute");
    // Renamed to an attribute nobody reads: a map without a checksum.
    zero[at + NAME.len() - 2] = b'M';
    std::fs::write(&p, &zero).expect("write");
    let m = open_message(&p);
    assert!(
        m.contains("zero.exr: pixel (") && m.contains("camera"),
        "{m}"
    );
}

/// Maps written before the checksum existed still open (the sparse check
/// only).
#[test]
fn a_map_without_a_checksum_attribute_opens() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, mut bytes, _) = uncompressed(dir.path());
    let at = bytes
        .windows(NAME.len())
        .position(|w| w == NAME)
        .expect("attribute");
    bytes[at + NAME.len() - 2] = b'M';
    let p = dir.path().join("old.exr");
    std::fs::write(&p, &bytes).expect("write");
    Lut::open(&p).unwrap_or_else(|e| panic!("{e}"));
}

/// East moved 10 m at every water pixel and the checksum recomputed: the
/// checksum passes and the sparse check refuses the map, naming a pixel.
#[test]
fn a_tampered_map_with_a_recomputed_checksum_fails_the_sparse_check() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (_, bytes, cam) = uncompressed(dir.path());
    let (w, h) = (cam.lens().width as usize, cam.lens().height as usize);
    // File channel order: east, footprint_along, footprint_cross, lat, lon,
    // north, range.
    let east = 0;
    let mut b = bytes.clone();
    for o in chunk_offsets(&bytes, h) {
        for x in 0..w {
            let at = o + 8 + (east * w + x) * 4;
            let v = f32::from_le_bytes(b[at..at + 4].try_into().expect("sample"));
            b[at..at + 4].copy_from_slice(&(v + 10.0).to_le_bytes());
        }
    }
    let crc = checksum_of_uncompressed(&b, h);
    let (digits, _) = stored_checksum(&b);
    b[digits..digits + 8].copy_from_slice(format!("{crc:08x}").as_bytes());
    let p = dir.path().join("resigned.exr");
    std::fs::write(&p, &b).expect("write");
    let m = open_message(&p);
    let by: f64 = m
        .split("disagrees with the map's camera by ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{m}"));
    assert!((by - 10.0).abs() < 0.01, "{m}");
}

/// The bundled cameras' maps (at reduced size, the same lens and pose) open.
#[test]
fn the_maps_of_the_bundled_cameras_open() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (name, s) in [
        ("gdynia.toml", 8.0),
        ("paper.toml", 8.0),
        ("cliff200.toml", 16.0),
    ] {
        let text = scaled(name, s);
        let cam = shorefix_config::load_str(&text).expect("camera");
        for c in [
            MapCompression::Zip,
            MapCompression::None,
            MapCompression::Piz,
        ] {
            let p = dir.path().join(format!("{name}-{c}.exr"));
            write_cpu_exr(&p, &cam, &text, c, &mut |_| {}).expect("writes");
            Lut::open(&p).unwrap_or_else(|e| panic!("{name} {c}: {e}"));
        }
    }
}
