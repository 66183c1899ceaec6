//! `shorefix.Camera`: a camera file loaded and validated, `locate` and
//! `project` over arrays.

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyOSError, PyValueError};
use pyo3::prelude::*;
use shorefix_core::{Camera, Fix, ProjectError, Sigmas};

use crate::arrays::{self, broadcast, fill, In, Named};
use crate::status;

/// A validated camera (the camera file's `[camera]`, `[pose]`, `[surface]`,
/// `[datum]` and `[uncertainty]` tables).
///
/// Make one with `Camera.from_file(path)` or `Camera.from_toml(text)`.
/// Immutable; safe to share between threads.
#[pyclass(name = "Camera", module = "shorefix", frozen)]
pub struct PyCamera {
    /// The camera.
    pub camera: Camera,
    /// The `[uncertainty]` table's σ, when the file has one.
    pub sigmas: Option<Sigmas>,
    /// The camera file's text (what a lookup map embeds).
    pub text: String,
}

impl PyCamera {
    /// Parses and validates camera-file text: a relative geoid grid is looked
    /// for in `base` first; messages start with `file` when given (as the
    /// command line's).
    pub fn from_text(text: String, base: Option<&Path>, file: Option<&Path>) -> PyResult<Self> {
        let in_file = |e: String| {
            PyValueError::new_err(match file {
                Some(p) => format!("{}: {e}", p.display()),
                None => e,
            })
        };
        let parsed = shorefix_config::parse_file(&text, base).map_err(|e| in_file(e.0))?;
        let camera = Camera::new(&parsed.config).map_err(|e| in_file(e.to_string()))?;
        let sigmas = shorefix_config::uncertainty(&text).map_err(|e| in_file(e.0))?;
        Ok(Self {
            camera,
            sigmas,
            text,
        })
    }
}

/// The ten values of a fix, in [`LOCATE_NAMES`] order.
fn fix_row(f: &Fix, row: &mut [f64]) {
    let vals = [
        f.lat_deg,
        f.lon_deg,
        f.h_m,
        f.east_m,
        f.north_m,
        f.range_m,
        f.footprint_along_m,
        f.footprint_cross_m,
        f.d_east_d_level,
        f.d_north_d_level,
    ];
    for (r, x) in row.iter_mut().zip(vals) {
        *r = x;
    }
}

/// The value columns of [`Located`], in order.
const LOCATE_NAMES: [&str; 12] = [
    "lat",
    "lon",
    "h",
    "east",
    "north",
    "range",
    "footprint_along",
    "footprint_cross",
    "d_east_d_level",
    "d_north_d_level",
    "sigma_along",
    "sigma_cross",
];

#[pymethods]
impl PyCamera {
    /// Loads a camera file (TOML; every key: docs/camera-file.md).
    ///
    /// A relative `datum.geoid_grid` is looked for beside the file first.
    /// Raises OSError when the file cannot be read, ValueError (the message
    /// starts with the path and names the key) when it is not a valid camera.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text =
            shorefix_io::read_text_capped(&path, shorefix_io::CAMERA_FILE_CAP, "camera file")
                .map_err(|e| PyOSError::new_err(e.0))?;
        Self::from_text(text, path.parent(), Some(&path))
    }

    /// A camera from camera-file text (TOML). Raises ValueError naming the key.
    #[staticmethod]
    fn from_toml(text: String) -> PyResult<Self> {
        Self::from_text(text, None, None)
    }

    /// The camera file's text this camera was made from.
    #[getter]
    fn toml(&self) -> &str {
        &self.text
    }
    /// Image width, pixels.
    #[getter]
    fn width(&self) -> u32 {
        self.camera.lens().width
    }
    /// Image height, pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.camera.lens().height
    }
    /// Focal length in u, pixels.
    #[getter]
    fn fx(&self) -> f64 {
        self.camera.lens().fx
    }
    /// Focal length in v, pixels.
    #[getter]
    fn fy(&self) -> f64 {
        self.camera.lens().fy
    }
    /// Principal point, column (pixels).
    #[getter]
    fn cx(&self) -> f64 {
        self.camera.lens().cx
    }
    /// Principal point, row (pixels).
    #[getter]
    fn cy(&self) -> f64 {
        self.camera.lens().cy
    }
    /// Skew, pixels.
    #[getter]
    fn skew(&self) -> f64 {
        self.camera.lens().skew
    }
    /// OpenCV distortion k1 k2 p1 p2 k3 k4 k5 k6.
    #[getter]
    fn distortion(&self) -> [f64; 8] {
        self.camera.lens().distortion.0
    }
    /// The projection centre: (lat, lon degrees, ellipsoidal h metres).
    #[getter]
    fn position(&self) -> (f64, f64, f64) {
        let c = self.camera.config().pose.camera;
        (c.lat_deg, c.lon_deg, c.h_m)
    }
    /// The water's ellipsoidal height, metres (`project`'s default h).
    #[getter]
    fn surface_height(&self) -> f64 {
        self.camera.surface_height()
    }
    /// The origin of east/north: (lat, lon degrees, h metres), the camera's
    /// nadir at the surface height.
    #[getter]
    fn frame_origin(&self) -> (f64, f64, f64) {
        let o = self.camera.frame_origin();
        (o.lat_deg, o.lon_deg, o.h_m)
    }
    /// The `[uncertainty]` table's σ as a dict (sigma_px, sigma_yaw,
    /// sigma_pitch, sigma_roll, sigma_camera_h, sigma_water), or None.
    #[getter]
    fn uncertainty(&self) -> Option<Vec<(&'static str, f64)>> {
        self.sigmas.map(|s| {
            vec![
                ("sigma_px", s.px),
                ("sigma_yaw", s.yaw_deg),
                ("sigma_pitch", s.pitch_deg),
                ("sigma_roll", s.roll_deg),
                ("sigma_camera_h", s.camera_h_m),
                ("sigma_water", s.water_m),
            ]
        })
    }

    /// Pixels → positions on the water.
    ///
    /// u, v: pixel column and row (u right, v down, top-left pixel centre
    /// (0, 0)), arrays of any shape broadcast together (numpy's rules), or
    /// scalars. Returns a `Located` of arrays of the broadcast shape:
    /// `status` (int8, `shorefix.Status`), lat, lon (degrees), h
    /// (ellipsoidal, m), east, north (m, in the ENU frame at
    /// `frame_origin`), range (m), footprint_along, footprint_cross (m),
    /// d_east_d_level, d_north_d_level (m per m of water level), and
    /// sigma_along, sigma_cross (1σ, m) when the camera file has an
    /// `[uncertainty]` table (else None). NaN where status is not OK; a NaN
    /// or infinite u or v is status INVALID_INPUT. The same numbers, bit for
    /// bit, as `shorefix locate --json`. The GIL is released.
    fn locate<'py>(&self, py: Python<'py>, u: In<'py>, v: In<'py>) -> PyResult<Located> {
        let (uv, vv) = (u.as_array(), v.as_array());
        let batch = broadcast("u, v", &[uv, vv])?;
        let (us, vs) = (&batch.cols[0], &batch.cols[1]);
        let n = batch.len();
        let cam = &self.camera;
        let (values, st): (Vec<Vec<f64>>, Vec<i8>) = match &self.sigmas {
            None => {
                let c = py.detach(|| {
                    fill::<10, _>(n, |i, row| match cam.locate(us[i], vs[i]) {
                        Ok(f) => {
                            fix_row(&f, row);
                            status::OK
                        }
                        Err(e) => status::of_locate(e),
                    })
                });
                (c.values.into(), c.status)
            }
            Some(s) => {
                let c = py.detach(|| {
                    fill::<12, _>(n, |i, row| match cam.locate(us[i], vs[i]) {
                        Ok(f) => {
                            fix_row(&f, row);
                            // As the command line: no σ where the propagation fails.
                            if let Ok((_, unc)) = cam.locate_with_uncertainty(us[i], vs[i], s) {
                                row[10] = unc.sigma_along_m;
                                row[11] = unc.sigma_cross_m;
                            }
                            status::OK
                        }
                        Err(e) => status::of_locate(e),
                    })
                });
                (c.values.into(), c.status)
            }
        };
        let shape = batch.shape.clone();
        let mut items = vec![(
            "status",
            Some(arrays::out_i8(py, &shape, st)?.into_any().unbind()),
        )];
        let mut values = values.into_iter();
        for name in LOCATE_NAMES {
            let a = match values.next() {
                Some(col) => Some(arrays::out_f64(py, &shape, col)?.into_any().unbind()),
                None => None,
            };
            items.push((name, a));
        }
        Ok(Located {
            named: Named { items },
            shape,
        })
    }

    /// Positions → pixels (the inverse of `locate`).
    ///
    /// lat, lon: degrees (geodetic; south and west negative); h: ellipsoidal
    /// height in metres, default (None) the camera's water surface height
    /// (`surface_height`). Arrays of any shape broadcast together, or
    /// scalars. Returns `(u, v, status)`: float64 pixel arrays and an int8
    /// status array of the broadcast shape. u, v are NaN where status is not
    /// OK, except OUTSIDE_IMAGE, which keeps the pixel the lens model gives;
    /// NaN, infinite or |lat| > 90 is INVALID_INPUT. The GIL is released.
    #[pyo3(signature = (lat, lon, h = None))]
    #[allow(clippy::type_complexity)]
    fn project<'py>(
        &self,
        py: Python<'py>,
        lat: In<'py>,
        lon: In<'py>,
        h: Option<In<'py>>,
    ) -> PyResult<(
        Bound<'py, numpy::PyArrayDyn<f64>>,
        Bound<'py, numpy::PyArrayDyn<f64>>,
        Bound<'py, numpy::PyArrayDyn<i8>>,
    )> {
        let mut views = vec![lat.as_array(), lon.as_array()];
        let names = if let Some(h) = &h {
            views.push(h.as_array());
            "lat, lon, h"
        } else {
            "lat, lon"
        };
        let batch = broadcast(names, &views)?;
        let n = batch.len();
        let cam = &self.camera;
        let h0 = cam.surface_height();
        let cols = &batch.cols;
        let c = py.detach(|| {
            fill::<2, _>(n, |i, row| {
                let hh = cols.get(2).map_or(h0, |c| c[i]);
                match cam.project(cols[0][i], cols[1][i], hh) {
                    Ok(p) => {
                        *row = [p.u, p.v];
                        status::OK
                    }
                    Err(e) => {
                        if let ProjectError::OutsideImage { u, v } = e {
                            *row = [u, v];
                        }
                        status::of_project(e)
                    }
                }
            })
        });
        let [u, v] = c.values;
        Ok((
            arrays::out_f64(py, &batch.shape, u)?,
            arrays::out_f64(py, &batch.shape, v)?,
            arrays::out_i8(py, &batch.shape, c.status)?,
        ))
    }

    /// Calibrates the camera from control points and sea-horizon points
    /// (docs/calibration.md); returns `(camera, report)`.
    ///
    /// points: a points file (str or path: CSV, as `shorefix calibrate`
    /// reads), or a dict of arrays / a numpy structured array with fields
    /// u, v, lat, lon, h (control points: pixel, geodetic degrees,
    /// ellipsoidal metres) and optionally sigma_px (1σ, pixels; NaN or
    /// absent: 1 px). horizon: None, or a dict / structured array with u, v
    /// and optionally sigma_px (pixels on the visible sea horizon); not
    /// with a points file, which holds its own. free: parameters solved
    /// besides yaw, pitch and roll: any of "height", "position", "focal",
    /// "k1".
    ///
    /// The camera is the calibrated camera file (its text: `.toml`) with the
    /// `[uncertainty]` table `shorefix calibrate -o` writes. The report is a
    /// dict with the keys of `shorefix calibrate --json`'s last line (yaw,
    /// sigma_yaw, …, rms_px, sigma0, iterations; no output) plus equations,
    /// parameters and "residuals": a dict of arrays (row, kind, u, v, du, dv,
    /// px, metres; metres NaN for horizon points), control points first.
    /// Raises ValueError naming the row or point and what is wrong, OSError
    /// when the points file cannot be read.
    #[pyo3(signature = (points, free = Vec::new(), horizon = None))]
    fn calibrate<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        free: Vec<String>,
        horizon: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(PyCamera, Bound<'py, PyAny>)> {
        crate::calibrate::run(self, py, points, &free, horizon)
    }

    fn __repr__(&self) -> String {
        let l = self.camera.lens();
        let c = self.camera.config().pose.camera;
        format!(
            "Camera({}x{}, fx={}, at lat={} lon={} h={} m, water at {} m)",
            l.width,
            l.height,
            l.fx,
            c.lat_deg,
            c.lon_deg,
            c.h_m,
            self.camera.surface_height()
        )
    }
}

/// Defines the attribute, item and repr methods of a result class over its
/// [`Named`] columns.
macro_rules! named_methods {
    ($ty:ident, $what:literal) => {
        #[pymethods]
        impl $ty {
            fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Option<Py<PyAny>>> {
                self.named.get(py, name).ok_or_else(|| {
                    pyo3::exceptions::PyAttributeError::new_err(format!(
                        "{}: no attribute {name:?}",
                        $what
                    ))
                })
            }
            fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
                self.named
                    .get(py, name)
                    .flatten()
                    .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_owned()))
            }
            fn __contains__(&self, name: &str) -> bool {
                self.named.keys().contains(&name)
            }
            /// The names of the arrays present (status first), as `dict(result)` uses.
            fn keys(&self) -> Vec<&'static str> {
                self.named.keys()
            }
            /// The broadcast shape of the inputs, which every array has.
            #[getter]
            fn shape(&self) -> Vec<usize> {
                self.shape.clone()
            }
            fn __repr__(&self) -> String {
                format!(
                    "{}(shape={:?}, keys={:?})",
                    $what,
                    self.shape,
                    self.named.keys()
                )
            }
        }
    };
}
pub(crate) use named_methods;

/// The result of `Camera.locate`: arrays of the inputs' broadcast shape as
/// attributes (and items: `res["lat"]`, `dict(res)`): status (int8), lat,
/// lon, h, east, north, range, footprint_along, footprint_cross,
/// d_east_d_level, d_north_d_level, sigma_along, sigma_cross (None without
/// an `[uncertainty]` table).
#[pyclass(name = "Located", module = "shorefix", frozen)]
pub struct Located {
    pub(crate) named: Named,
    pub(crate) shape: Vec<usize>,
}

named_methods!(Located, "Located");
