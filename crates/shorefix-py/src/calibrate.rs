//! `Camera.calibrate`: the core's solver on points from a points file or
//! from arrays, the calibrated camera file and the report.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use shorefix_config::Points;
use shorefix_core::calibrate::{
    calibrate, CalibrateError, Calibration, ControlPoint, Free, HorizonPoint, Options, PointKey,
    Residual,
};
use shorefix_core::Geodetic;

use crate::arrays::{broadcast, In};
use crate::camera::PyCamera;

/// Where the points came from, for the error messages.
enum Source {
    /// A points file: errors name it and its rows.
    File(PathBuf),
    /// Arrays: errors name `points[i]` / `horizon[i]`.
    Arrays,
}

/// `Camera.calibrate` (see its docstring).
pub fn run<'py>(
    cam: &PyCamera,
    py: Python<'py>,
    points: &Bound<'py, PyAny>,
    free: &[String],
    horizon: Option<&Bound<'py, PyAny>>,
) -> PyResult<(PyCamera, Bound<'py, PyAny>)> {
    let free = free_of(free)?;
    let (pts, source) = if points.is_instance_of::<PyString>() || points.hasattr("__fspath__")? {
        if horizon.is_some() {
            return Err(PyValueError::new_err(
                "horizon: not with a points file (its horizon rows are read from it)",
            ));
        }
        let path: PathBuf = points.extract()?;
        let text =
            shorefix_io::read_text_capped(&path, shorefix_io::POINTS_FILE_CAP, "points file")
                .map_err(|e| PyOSError::new_err(e.0))?;
        let pts = shorefix_config::parse_points(&text)
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
        (pts, Source::File(path))
    } else {
        (from_arrays(points, horizon)?, Source::Arrays)
    };
    let options = Options {
        free,
        ..Options::default()
    };
    let config = *cam.camera.config();
    let (result, residuals) = py.detach(|| {
        let mut residuals = vec![Residual::default(); pts.control.len() + pts.horizon.len()];
        let mut scratch = vec![PointKey::default(); residuals.len()];
        let r = calibrate(
            &config,
            &pts.control,
            &pts.horizon,
            &options,
            &mut residuals,
            &mut scratch,
        );
        (r, residuals)
    });
    let rows: Vec<usize> = match &source {
        Source::File(_) => pts
            .control_rows
            .iter()
            .chain(&pts.horizon_rows)
            .copied()
            .collect(),
        Source::Arrays => (0..pts.control.len()).chain(0..pts.horizon.len()).collect(),
    };
    let cal = result.map_err(|e| error(&e, &source, &rows, pts.control.len()))?;
    let sigmas = shorefix_config::points::calibrated_sigmas(
        &cal,
        &pts,
        options.default_sigma_px,
        cam.sigmas.unwrap_or_default(),
    );
    let comment = format!(
        "Calibrated by shorefix (Python) from {} control points and {} horizon points.\nRMS {:.3} px, s0 {:.3}, {} iterations.",
        pts.control.len(),
        pts.horizon.len(),
        cal.rms_px,
        cal.sigma0,
        cal.iterations
    );
    let toml = shorefix_config::to_toml(&cal.config, Some(&sigmas), &comment);
    let camera = PyCamera::from_text(toml, None, None)
        .map_err(|e| PyValueError::new_err(format!("internal: {e}")))?;
    let report = report(py, &cal, &pts, &residuals, &rows, free)?;
    Ok((camera, report.into_any()))
}

/// The `free` list as the solver's [`Free`].
fn free_of(list: &[String]) -> PyResult<Free> {
    let mut free = Free::default();
    for name in list {
        match name.as_str() {
            "height" => free.height = true,
            "position" => free.position = true,
            "focal" => free.focal = true,
            "k1" => free.k1 = true,
            _ => {
                return Err(PyValueError::new_err(format!(
                    "free: unknown parameter {name:?} (height, position, focal or k1)"
                )))
            }
        }
    }
    Ok(free)
}

/// A field of a dict or a structured array; `None` when it has none.
fn field<'py>(
    table: &Bound<'py, PyAny>,
    name: &str,
    what: &str,
    required: bool,
) -> PyResult<Option<In<'py>>> {
    let has = match table.cast::<PyDict>() {
        Ok(d) => d.contains(name)?,
        Err(_) => {
            // A structured array: its dtype's field names.
            let names = table.getattr("dtype")?.getattr("names")?;
            !names.is_none() && names.contains(name)?
        }
    };
    if !has {
        return if required {
            Err(PyValueError::new_err(format!("{what}: no field {name:?}")))
        } else {
            Ok(None)
        };
    }
    let item = table.get_item(name)?;
    item.extract::<In<'py>>()
        .map(Some)
        .map_err(|e| PyValueError::new_err(format!("{what}.{name}: {e}")))
}

/// The points of `points` (control) and `horizon` arrays.
fn from_arrays(points: &Bound<'_, PyAny>, horizon: Option<&Bound<'_, PyAny>>) -> PyResult<Points> {
    let mut pts = Points::default();
    let names = ["u", "v", "lat", "lon", "h"];
    let mut cols = Vec::new();
    for n in names {
        cols.push(field(points, n, "points", true)?);
    }
    let sigma = field(points, "sigma_px", "points", false)?;
    let mut views: Vec<_> = cols.iter().flatten().map(|c| c.as_array()).collect();
    if let Some(s) = &sigma {
        views.push(s.as_array());
    }
    let b = broadcast("points: u, v, lat, lon, h, sigma_px", &views)?;
    for i in 0..b.len() {
        pts.control.push(ControlPoint {
            u: b.cols[0][i],
            v: b.cols[1][i],
            point: Geodetic::new(b.cols[2][i], b.cols[3][i], b.cols[4][i]),
            sigma_px: b.cols.get(5).map(|s| s[i]).filter(|s| !s.is_nan()),
        });
    }
    if let Some(hz) = horizon {
        let u = field(hz, "u", "horizon", true)?;
        let v = field(hz, "v", "horizon", true)?;
        let s = field(hz, "sigma_px", "horizon", false)?;
        let mut views: Vec<_> = [&u, &v]
            .into_iter()
            .flatten()
            .map(|c| c.as_array())
            .collect();
        if let Some(s) = &s {
            views.push(s.as_array());
        }
        let b = broadcast("horizon: u, v, sigma_px", &views)?;
        for i in 0..b.len() {
            pts.horizon.push(HorizonPoint {
                u: b.cols[0][i],
                v: b.cols[1][i],
                sigma_px: b.cols.get(2).map(|s| s[i]).filter(|s| !s.is_nan()),
            });
        }
    }
    Ok(pts)
}

/// A solver error as one line: for a points file as `shorefix calibrate`
/// words it (the file, its rows), for arrays naming `points[i]` or
/// `horizon[i]`.
fn error(e: &CalibrateError, source: &Source, rows: &[usize], control: usize) -> PyErr {
    use shorefix_core::calibrate::{COINCIDENT_M, COINCIDENT_PX};
    let row = |i: usize| rows.get(i).copied().unwrap_or(0);
    let name = |i: usize| match source {
        Source::File(_) => format!("row {}", row(i)),
        Source::Arrays if i < control => format!("points[{}]", row(i)),
        Source::Arrays => format!("horizon[{}]", row(i)),
    };
    let msg = match *e {
        CalibrateError::InvalidPoint { index } | CalibrateError::PointNotVisible { index } => {
            format!("{}: {e}", name(index))
        }
        CalibrateError::CoincidentPoints { first, second } => {
            let what = if first < control {
                format!("the same position to within {COINCIDENT_M} m")
            } else {
                format!("the same horizon pixel to within {COINCIDENT_PX} px")
            };
            let both = match source {
                Source::File(_) => format!("rows {} and {}", row(first), row(second)),
                Source::Arrays => format!("{} and {}", name(first), name(second)),
            };
            format!("{both}: the points coincide ({what})")
        }
        _ => e.to_string(),
    };
    PyValueError::new_err(match source {
        Source::File(p) => format!("{}: {msg}", Path::display(p)),
        Source::Arrays => msg,
    })
}

/// The report dict (see `Camera.calibrate`).
fn report<'py>(
    py: Python<'py>,
    cal: &Calibration,
    pts: &Points,
    residuals: &[Residual],
    rows: &[usize],
    free: Free,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let c = cal.config;
    let s = cal.sigma;
    d.set_item("yaw", cal.yaw_deg)?;
    d.set_item("sigma_yaw", s.yaw_deg)?;
    d.set_item("pitch", cal.pitch_deg)?;
    d.set_item("sigma_pitch", s.pitch_deg)?;
    d.set_item("roll", cal.roll_deg)?;
    d.set_item("sigma_roll", s.roll_deg)?;
    if free.position {
        d.set_item("lat", c.pose.camera.lat_deg)?;
        d.set_item("sigma_east", s.east_m)?;
        d.set_item("lon", c.pose.camera.lon_deg)?;
        d.set_item("sigma_north", s.north_m)?;
    }
    if let Some(sh) = s.camera_h_m {
        d.set_item("camera_h", c.pose.camera.h_m)?;
        d.set_item("sigma_camera_h", sh)?;
    }
    if let Some(sf) = s.fx_px {
        d.set_item("fx", c.lens.fx)?;
        d.set_item("sigma_fx", sf)?;
    }
    if let Some(sk) = s.k1 {
        d.set_item("k1", c.lens.distortion.0[0])?;
        d.set_item("sigma_k1", sk)?;
    }
    d.set_item("rms_px", cal.rms_px)?;
    d.set_item("sigma0", cal.sigma0)?;
    d.set_item("iterations", cal.iterations)?;
    d.set_item("equations", cal.equations)?;
    d.set_item("parameters", cal.parameters)?;
    let measured: Vec<(&str, f64, f64)> = pts
        .control
        .iter()
        .map(|p| ("control", p.u, p.v))
        .chain(pts.horizon.iter().map(|p| ("horizon", p.u, p.v)))
        .collect();
    let r = PyDict::new(py);
    r.set_item("row", numpy::PyArray1::from_slice(py, rows))?;
    r.set_item("kind", measured.iter().map(|m| m.0).collect::<Vec<_>>())?;
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<f64> { (0..residuals.len()).map(f).collect() };
    for (name, values) in [
        ("u", col(&|i| measured[i].1)),
        ("v", col(&|i| measured[i].2)),
        ("du", col(&|i| residuals[i].du_px)),
        ("dv", col(&|i| residuals[i].dv_px)),
        ("px", col(&|i| residuals[i].px)),
        ("metres", col(&|i| residuals[i].metres.unwrap_or(f64::NAN))),
    ] {
        r.set_item(name, numpy::PyArray1::from_vec(py, values))?;
    }
    d.set_item("residuals", r)?;
    Ok(d)
}
