//! Helpers shared by the lookup-map integration tests.

use std::path::{Path, PathBuf};

/// The repository's root folder.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A bundled camera file with its intrinsics divided by `s` (same field of
/// view, same lens model in normalised coordinates, same pose and surface):
/// the full frame at a size the tests run through quickly.
pub fn scaled(name: &str, s: f64) -> String {
    let path = root().join("examples/cameras").join(name);
    let text = std::fs::read_to_string(&path).expect("camera file");
    let mut t: toml::Table = text.parse().expect("toml");
    let cam = t
        .get_mut("camera")
        .and_then(|c| c.as_table_mut())
        .expect("[camera]");
    let num = |c: &toml::Table, k: &str| match c.get(k) {
        Some(toml::Value::Float(x)) => *x,
        Some(toml::Value::Integer(x)) => *x as f64,
        other => panic!("camera.{k}: {other:?}"),
    };
    let (w, h) = (num(cam, "width"), num(cam, "height"));
    let (fx, fy, cx, cy) = (
        num(cam, "fx"),
        num(cam, "fy"),
        num(cam, "cx"),
        num(cam, "cy"),
    );
    cam.insert("width".into(), toml::Value::Integer((w / s).round() as i64));
    cam.insert(
        "height".into(),
        toml::Value::Integer((h / s).round() as i64),
    );
    cam.insert("fx".into(), toml::Value::Float(fx / s));
    cam.insert("fy".into(), toml::Value::Float(fy / s));
    cam.insert("cx".into(), toml::Value::Float((cx + 0.5) / s - 0.5));
    cam.insert("cy".into(), toml::Value::Float((cy + 0.5) / s - 0.5));
    toml::to_string(&t).expect("serialise")
}
