//! Plan views written as GeoTIFF and read back by GDAL's own tools:
//! `gdalinfo -json` (the CRS's EPSG code, the geotransform, the bands'
//! types and colours) and Python GDAL (every sample equal to the plan's).
//! Grey and RGB, 8 and 16 bit; a projected and a compound CRS.

mod common;

use std::process::Command;

use common::{camera, python_gdal, uniform, utm};
use shorefix_plan::{cell_points, geotiff, rectify, Format, Frame, Grid, View};

/// A frame whose samples vary with the pixel and the channel, so that any
/// mix-up of bands, rows or columns shows.
fn pattern(format: Format) -> Frame {
    let (w, h, ch) = (640, 360, format.channels);
    let scale = format.max_value() / 1000.0;
    let samples = (0..w * h * ch)
        .map(|k| {
            let (p, c) = (k / ch, k % ch);
            let (u, v) = ((p % w) as f32, (p / w) as f32);
            ((u + 2.0 * v + 300.0 * c as f32) % 1000.0 * scale).round()
        })
        .collect();
    Frame::new(w, h, format, samples).unwrap()
}

fn gdalinfo(path: &std::path::Path) -> serde_json::Value {
    let out = Command::new("gdalinfo")
        .arg("-json")
        .arg(path)
        .output()
        .expect("gdalinfo (gdal-bin) runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn gdal_reads_the_crs_geotransform_bands_and_samples() {
    let Some(python) = python_gdal("gdal_reads_the_crs_geotransform_bands_and_samples") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let grid = Grid::new([342_400.0, 6_045_500.0, 343_800.0, 6_046_500.0], 10.0).unwrap();
    let crs = utm();
    let points = cell_points(&grid, &crs, None).unwrap();
    // (CRS, the horizontal and vertical EPSG codes and whether compound,
    // as Python GDAL reports them.)
    for (crs_def, ids, format) in [
        (
            "EPSG:32634",
            "32634 None 0",
            Format {
                channels: 1,
                bits: 8,
            },
        ),
        (
            "EPSG:32634",
            "32634 None 0",
            Format {
                channels: 3,
                bits: 8,
            },
        ),
        (
            "EPSG:32634",
            "32634 None 0",
            Format {
                channels: 3,
                bits: 16,
            },
        ),
        (
            "EPSG:32634+5773",
            "32634 5773 1",
            Format {
                channels: 1,
                bits: 16,
            },
        ),
    ] {
        let views = [View::new(camera(60.0), pattern(format)).unwrap()];
        let plan = rectify(&grid, &points, &views, 2).unwrap();
        let name = format!(
            "plan-{}-{}-{}.tif",
            format.channels,
            format.bits,
            crs_def.len()
        );
        let path = dir.path().join(&name);
        geotiff::write(&path, &plan, &grid, crs_def).unwrap();
        let info = gdalinfo(&path);
        assert_eq!(info["size"], serde_json::json!([grid.cols, grid.rows]));
        let gt: Vec<f64> = info["geoTransform"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(
            gt,
            [342_400.0, 10.0, 0.0, 6_046_500.0, 0.0, -10.0],
            "{name}"
        );
        let wkt = info["coordinateSystem"]["wkt"].as_str().unwrap();
        assert!(wkt.contains("ID[\"EPSG\",32634]"), "{name}: {wkt}");
        let bands = info["bands"].as_array().unwrap();
        let colours: Vec<&str> = bands
            .iter()
            .map(|b| b["colorInterpretation"].as_str().unwrap())
            .collect();
        let want: &[&str] = if format.channels == 3 {
            &["Red", "Green", "Blue", "Alpha"]
        } else {
            &["Gray", "Alpha"]
        };
        assert_eq!(colours, want, "{name}");
        let ty = if format.bits == 8 { "Byte" } else { "UInt16" };
        assert!(bands.iter().all(|b| b["type"] == ty), "{name}: {bands:?}");
        // Python GDAL's samples, band by band, against the plan's.
        let script = "import sys\nfrom osgeo import gdal\nd = gdal.Open(sys.argv[1])\n\
                      for b in range(1, d.RasterCount + 1):\n    \
                      a = d.GetRasterBand(b).ReadAsArray()\n    \
                      print(' '.join(str(int(x)) for x in a.flatten()))\n\
                      s = d.GetSpatialRef()\n\
                      print(s.GetAuthorityCode('PROJCS'), s.GetAuthorityCode('VERT_CS'), s.IsCompound())\n";
        let out = Command::new(&python)
            .args(["-c", script])
            .arg(&path)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), plan.bands.len() + 2, "{name}");
        for (k, band) in plan.bands.iter().chain([&plan.alpha]).enumerate() {
            let read: Vec<u16> = lines[k].split(' ').map(|x| x.parse().unwrap()).collect();
            assert_eq!(&read, band, "{name}: band {}", k + 1);
        }
        assert_eq!(lines[lines.len() - 1], ids, "{name}");
        assert!(plan.alpha.iter().any(|&a| a > 0) && plan.alpha.contains(&0));
    }
}

#[test]
fn a_plan_view_written_twice_replaces_the_first_and_a_bad_crs_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let grid = Grid::new([342_400.0, 6_045_500.0, 342_500.0, 6_045_600.0], 10.0).unwrap();
    let points = cell_points(&grid, &utm(), None).unwrap();
    let format = Format {
        channels: 1,
        bits: 8,
    };
    let views = [View::new(camera(60.0), uniform(&camera(60.0), 7.0, format)).unwrap()];
    let plan = rectify(&grid, &points, &views, 1).unwrap();
    let path = dir.path().join("p.tif");
    geotiff::write(&path, &plan, &grid, "EPSG:32634").unwrap();
    let before = std::fs::read(&path).unwrap();
    let e = geotiff::write(&path, &plan, &grid, "EPSG:99999999").expect_err("refused");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert_eq!(std::fs::read(&path).unwrap(), before);
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(names.len(), 1, "a temporary left behind");
}

#[test]
fn frames_read_through_gdal_keep_channels_depth_and_samples() {
    let dir = tempfile::tempdir().unwrap();
    for format in [
        Format {
            channels: 1,
            bits: 8,
        },
        Format {
            channels: 3,
            bits: 8,
        },
        Format {
            channels: 1,
            bits: 16,
        },
        Format {
            channels: 3,
            bits: 16,
        },
    ] {
        let frame = pattern(format);
        let path = dir
            .path()
            .join(format!("f{}-{}.png", format.channels, format.bits));
        common::write_png(&path, &frame);
        let back = Frame::read(&path).unwrap();
        assert_eq!(back, frame, "{}", format.describe());
    }
    let e = Frame::read(&dir.path().join("missing.png")).expect_err("refused");
    assert!(e.contains("missing.png: cannot read the image"), "{e}");
}
