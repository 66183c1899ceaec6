//! `Lut::sample`'s f64 position comes from a Chebyshev fit of
//! `Camera::surface_point` checked when the map opens: here, independently
//! of that check, random sub-pixel samples of several cameras (the sea
//! ellipsoid with refraction, the paper's plane, the antimeridian, 70° N, a
//! 250 m cliff with a 39 km horizon) against `surface_point` itself.

use shorefix_lut::{generate_cpu, Channels, Lut};

const CAMERAS: [(&str, &str); 4] = [
    (
        "cliff 250 m, strong distortion",
        r#"
[camera]
width = 480
height = 270
fx = 262.4
fy = 262.0
cx = 240.3
cy = 134.2
distortion = [-0.31, 0.11, 0.0012, -0.0009, -0.018]
[pose]
camera = { lat = 43.2961, lon = 5.3699, h = 250.0 }
yaw = 181.3
pitch = -9.5
roll = -1.2
[surface]
height = 50.0
refraction = 0.13
"#,
    ),
    (
        "antimeridian, GRS80",
        include_str!("../../../tests/data/cameras/antimeridian-grs80.toml"),
    ),
    (
        "70 N, geocentric frame",
        include_str!("../../../tests/data/cameras/lat70-geocentric.toml"),
    ),
    (
        "the paper's plane",
        r#"
[camera]
width = 480
height = 270
fx = 400.0
fy = 400.0
cx = 239.5
cy = 134.5
[pose]
camera = { lat = 54.5330, lon = 18.5630, h = 73.0 }
target = { lat = 54.5420, lon = 18.5900, h = 31.4 }
[surface]
model = "plane"
"#,
    ),
];

/// Uniform numbers in [0, 1) from a xorshift generator seeded with `seed`.
fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Metres per degree on the equatorial radius (an upper bound).
const M_PER_DEG: f64 = 6_378_137.0 * std::f64::consts::PI / 180.0;

#[test]
fn fitted_positions_are_surface_point_to_a_tenth_of_a_millimetre() {
    for (name, text) in CAMERAS {
        let camera = shorefix_config::load_str(text).expect(name);
        let mut ch = Channels::for_camera(&camera);
        generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect(name);
        let lut = Lut::new(ch, text).expect(name);
        let checked = lut
            .surface_fit_error_m(0)
            .unwrap_or_else(|| panic!("{name}: the fit was refused"));
        assert!(checked <= 1e-4, "{name}: check found {checked} m");
        let mut rnd = uniform(0x2545_f491_4f6c_dd1d);
        let (mut n, mut worst) = (0, 0.0f64);
        while n < 2000 {
            let (u, v) = (rnd() * 479.0, rnd() * 269.0);
            let Ok(got) = lut.sample(u, v) else { continue };
            let want = camera
                .surface_point(got.east_m, got.north_m)
                .expect("a surface point");
            let d_lat = (got.lat_deg - want.lat_deg) * M_PER_DEG;
            let mut d_lon = got.lon_deg - want.lon_deg;
            if d_lon > 180.0 {
                d_lon -= 360.0;
            } else if d_lon <= -180.0 {
                d_lon += 360.0;
            }
            let d_lon = d_lon * M_PER_DEG * want.lat_deg.to_radians().cos();
            let err = d_lat.hypot(d_lon).max((got.h_m - want.h_m).abs());
            worst = worst.max(err);
            assert!(
                got.lon_deg > -180.0 && got.lon_deg <= 180.0,
                "{name}: longitude {}",
                got.lon_deg
            );
            n += 1;
        }
        assert!(worst <= 1e-4, "{name}: fitted position off by {worst} m");
        eprintln!("{name}: check {checked:.2e} m, 2000 samples within {worst:.2e} m");
    }
}

/// Over the pole longitude is not a smooth function of east/north: the fit
/// is refused at open and `sample` falls back to `surface_point` itself.
#[test]
fn a_map_over_the_pole_samples_through_surface_point() {
    let text = r#"
[camera]
width = 160
height = 90
fx = 120.0
fy = 120.0
cx = 79.5
cy = 44.5
[pose]
camera = { lat = 89.995, lon = 10.0, h = 300.0 }
yaw = 0.0
pitch = -20.0
roll = 0.0
[surface]
height = 0.0
"#;
    let camera = shorefix_config::load_str(text).expect("camera");
    let mut ch = Channels::for_camera(&camera);
    generate_cpu(&camera, ch.as_mut_slices(), &mut |_| {}).expect("generates");
    let lut = Lut::new(ch, text).expect("opens");
    assert_eq!(lut.surface_fit_error_m(0), None, "the fit must be refused");
    let mut n = 0;
    for j in 0..90 {
        for i in 0..160 {
            let (u, v) = (f64::from(i) + 0.25, f64::from(j) + 0.5);
            let Ok(s) = lut.sample(u, v) else { continue };
            let want = camera
                .surface_point(s.east_m, s.north_m)
                .expect("a surface point");
            assert_eq!((s.lat_deg, s.lon_deg), (want.lat_deg, want.lon_deg));
            n += 1;
        }
    }
    assert!(n > 1000, "only {n} samples on the water");
}
