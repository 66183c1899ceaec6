//! What the lookup-map benchmarks share: the bundled `cliff200` camera and
//! the sub-pixel points they sample.

/// The text of `examples/cameras/cliff200.toml` (a 4K camera 200 m up).
pub fn camera_text() -> String {
    let p = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/cameras/cliff200.toml"
    );
    std::fs::read_to_string(p).expect("examples/cameras/cliff200.toml")
}

/// Sub-pixel points (u, v), pixels.
pub type Points = Vec<(f64, f64)>;

/// Sub-pixel points on the lower half of a 4K frame: 4096 random over the
/// whole of it (cache-cold), and a tracker's track — eight ships moving a
/// fraction of a pixel per frame, 512 frames (cache-hot).
pub fn random_and_track() -> (Points, Points) {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let random = (0..4096)
        .map(|_| (rnd() * 3839.0, 1300.0 + rnd() * 859.0))
        .collect();
    let track = (0..4096)
        .map(|k| {
            let ship = f64::from(k % 8);
            let t = f64::from(k / 8);
            (
                400.0 + 400.0 * ship + 0.37 * t,
                1500.0 + 60.0 * ship + 0.11 * t,
            )
        })
        .collect();
    (random, track)
}
