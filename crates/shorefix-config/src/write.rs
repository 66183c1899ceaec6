//! Writing a camera file from a configuration: what `shorefix
//! calibrate` saves. Every height is written ellipsoidal (`h`), the surface
//! height explicitly, numbers in Rust's shortest round-trip form, so
//! [`crate::parse`] of the text gives the same configuration back bit for bit.

use std::fmt::Write as _;

use shorefix_core::{Attitude, CameraConfig, Ellipsoid, Normal, Sigmas, SurfaceModel};

/// f64 as TOML: shortest round-trip digits, always with a decimal point or an
/// exponent so TOML reads a float.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) || !x.is_finite() {
        s
    } else {
        format!("{s}.0")
    }
}

/// The camera file for `config`, with a leading `# comment` block (each line
/// of `comment` prefixed with `# `) and, when given, an `[uncertainty]` table.
#[must_use]
pub fn to_toml(config: &CameraConfig, uncertainty: Option<&Sigmas>, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    if !comment.is_empty() {
        s.push('\n');
    }
    let e = config.ellipsoid;
    if e == Ellipsoid::WGS84 {
        s.push_str("[ellipsoid]\nname = \"WGS84\"\n\n");
    } else if e == Ellipsoid::GRS80 {
        s.push_str("[ellipsoid]\nname = \"GRS80\"\n\n");
    } else {
        let _ = writeln!(
            s,
            "[ellipsoid]\na = {}\ninv_f = {}\n",
            num(e.a()),
            num(e.inv_f())
        );
    }
    let l = config.lens;
    let _ = writeln!(
        s,
        "[camera]\nwidth = {}\nheight = {}\nfx = {}\nfy = {}\ncx = {}\ncy = {}\nskew = {}",
        l.width,
        l.height,
        num(l.fx),
        num(l.fy),
        num(l.cx),
        num(l.cy),
        num(l.skew)
    );
    // Trailing zero coefficients are left out (OpenCV zero-pads).
    let k = l.distortion.0;
    let used = k.iter().rposition(|&c| c != 0.0).map_or(0, |i| i + 1);
    let list: Vec<String> = k.iter().take(used).map(|&c| num(c)).collect();
    let _ = writeln!(s, "distortion = [{}]\n", list.join(", "));
    let p = config.pose;
    let c = p.camera;
    let _ = writeln!(
        s,
        "[pose]\ncamera = {{ lat = {}, lon = {}, h = {} }}",
        num(c.lat_deg),
        num(c.lon_deg),
        num(c.h_m)
    );
    match p.attitude {
        Attitude::Explicit {
            yaw_deg,
            pitch_deg,
            roll_deg,
        } => {
            let _ = writeln!(
                s,
                "yaw = {}\npitch = {}\nroll = {}\n",
                num(yaw_deg),
                num(pitch_deg),
                num(roll_deg)
            );
        }
        Attitude::TwoPoint { target, roll_deg } => {
            let _ = writeln!(
                s,
                "target = {{ lat = {}, lon = {}, h = {} }}\nroll = {}\n",
                num(target.lat_deg),
                num(target.lon_deg),
                num(target.h_m),
                num(roll_deg)
            );
        }
    }
    let sf = config.surface;
    s.push_str("[surface]\n");
    let _ = writeln!(
        s,
        "model = \"{}\"",
        match sf.model {
            SurfaceModel::Ellipsoid => "ellipsoid",
            SurfaceModel::Plane => "plane",
        }
    );
    if let Some(h) = sf.height_m {
        let _ = writeln!(s, "height = {}", num(h));
    }
    let _ = writeln!(
        s,
        "normal = \"{}\"\nrefraction = {}",
        match sf.normal {
            Normal::Geodetic => "geodetic",
            Normal::Geocentric => "geocentric",
        },
        num(sf.refraction)
    );
    if let Some(u) = uncertainty {
        let _ = write!(
            s,
            "\n[uncertainty]\nsigma_px = {}\nsigma_yaw = {}\nsigma_pitch = {}\nsigma_roll = {}\nsigma_camera_h = {}\nsigma_water = {}\n",
            num(u.px),
            num(u.yaw_deg),
            num(u.pitch_deg),
            num(u.roll_deg),
            num(u.camera_h_m),
            num(u.water_m)
        );
    }
    s
}
