//! Helpers of the plan-view tests: small cameras over Gdynia, frames
//! rendered through the camera model, PNGs written through GDAL, and the
//! system's Python GDAL.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use gdal::raster::Buffer;
use gdal::DriverManager;
use shorefix_core::Camera;
use shorefix_geo::{Crs, CrsPoint, Geodetic};
use shorefix_plan::{Format, Frame};

/// UTM 34N, the Gdynia cameras' zone.
pub const UTM34N: &str = "EPSG:32634";

/// A 640 × 360 Gdynia camera 42 m above the sea looking `yaw_deg` from
/// north, 3° down: the sea from about 300 m to the horizon.
pub fn camera(yaw_deg: f64) -> Camera {
    shorefix_config::load_str(&camera_toml(yaw_deg)).expect("camera")
}

/// The camera file of [`camera`].
pub fn camera_toml(yaw_deg: f64) -> String {
    format!(
        "[camera]\nwidth = 640\nheight = 360\nfx = 733.0\nfy = 733.0\ncx = 319.5\ncy = 179.5\n\
         distortion = [-0.12, 0.03, 0.0, 0.0, 0.0]\n\n[pose]\n\
         camera = {{ lat = 54.5330, lon = 18.5630, h = 73.0 }}\n\
         yaw = {yaw_deg}\npitch = -3.0\nroll = 0.0\n\n[surface]\nheight = 31.4\nrefraction = 0.13\n"
    )
}

/// A grey 8-bit frame of `camera` whose pixel (u, v) is `scene(x, y)` of
/// the water point it sees (x, y in `crs`), or `sky` where it sees none.
pub fn render(camera: &Camera, crs: &Crs, scene: impl Fn(f64, f64) -> f32, sky: f32) -> Frame {
    let lens = camera.lens();
    let (w, h) = (lens.width as usize, lens.height as usize);
    let mut samples = Vec::with_capacity(w * h);
    for v in 0..h {
        for u in 0..w {
            let value = camera.locate(u as f64, v as f64).ok().map_or(sky, |f| {
                let p = crs
                    .from_geodetic(Geodetic {
                        lat_deg: f.lat_deg,
                        lon_deg: f.lon_deg,
                        h_m: 0.0,
                    })
                    .expect("x, y");
                scene(p.x, p.y)
            });
            samples.push(value);
        }
    }
    Frame::new(
        w,
        h,
        Format {
            channels: 1,
            bits: 8,
        },
        samples,
    )
    .expect("frame")
}

/// Writes a frame as PNG (GDAL's PNG driver, through an in-memory copy).
pub fn write_png(path: &Path, frame: &Frame) {
    let (w, h, ch) = (frame.width, frame.height, frame.format.channels);
    let mem = DriverManager::get_driver_by_name("MEM").expect("MEM");
    let write = |ds: &mut gdal::Dataset| {
        for c in 0..ch {
            let plane: Vec<u16> = (0..w * h)
                .map(|k| frame.samples[k * ch + c] as u16)
                .collect();
            let mut band = ds.rasterband(c + 1).expect("band");
            if frame.format.bits == 8 {
                let mut b = Buffer::new((w, h), plane.iter().map(|&s| s as u8).collect());
                band.write((0, 0), (w, h), &mut b).expect("write");
            } else {
                let mut b = Buffer::new((w, h), plane);
                band.write((0, 0), (w, h), &mut b).expect("write");
            }
        }
    };
    let mut ds = if frame.format.bits == 8 {
        mem.create_with_band_type::<u8, _>("", w, h, ch)
            .expect("MEM")
    } else {
        mem.create_with_band_type::<u16, _>("", w, h, ch)
            .expect("MEM")
    };
    write(&mut ds);
    let png = DriverManager::get_driver_by_name("PNG").expect("PNG");
    ds.create_copy(&png, path, &gdal::cpl::CslStringList::new())
        .expect("PNG written");
}

/// A uniform frame of `camera`'s size.
pub fn uniform(camera: &Camera, value: f32, format: Format) -> Frame {
    let lens = camera.lens();
    let (w, h) = (lens.width as usize, lens.height as usize);
    Frame::new(w, h, format, vec![value; w * h * format.channels]).expect("frame")
}

/// The UTM 34N CRS.
pub fn utm() -> Crs {
    Crs::new(UTM34N).expect("UTM 34N")
}

/// (x, y) of a latitude/longitude in `crs`.
pub fn xy(crs: &Crs, lat: f64, lon: f64) -> (f64, f64) {
    let p: CrsPoint = crs
        .from_geodetic(Geodetic {
            lat_deg: lat,
            lon_deg: lon,
            h_m: 0.0,
        })
        .expect("x, y");
    (p.x, p.y)
}

/// The system's Python with GDAL's bindings (Debian's python3-gdal, as
/// scripts/test installs it), or `None` after printing "skipped"; under
/// CI=true a missing one fails the test.
pub fn python_gdal(test: &str) -> Option<PathBuf> {
    let python = PathBuf::from("/usr/bin/python3");
    let works = std::process::Command::new(&python)
        .args(["-c", "from osgeo import gdal"])
        .output()
        .is_ok_and(|o| o.status.success());
    if works {
        return Some(python);
    }
    let msg = format!(
        "{test}: skipped: no /usr/bin/python3 with osgeo.gdal (apt-get install python3-gdal)"
    );
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{msg}; CI=true needs it");
    }
    eprintln!("{msg}");
    println!("skipped");
    None
}
