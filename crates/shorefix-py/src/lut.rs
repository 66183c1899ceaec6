//! `shorefix.Lut` (a lookup map opened and sampled) and `write_lut`.

use std::path::PathBuf;

use pyo3::exceptions::{PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use shorefix_lut::{Channels, LutError, MapCompression, MapStats, Sample};

use crate::arrays::{self, broadcast, fill, In, Named};
use crate::camera::{named_methods, PyCamera};
use crate::status;

/// A map's error: OSError for reading or writing the file, ValueError for
/// a file that is not a valid map (or an argument the writer refuses).
fn lut_error(e: LutError) -> PyErr {
    match e {
        LutError::Io(m) => PyOSError::new_err(m),
        e => PyValueError::new_err(e.to_string()),
    }
}

/// A lookup map (OpenEXR, docs/map.md), validated when opened: sample it
/// at any sub-pixel. Immutable; safe to share between threads.
#[pyclass(name = "Lut", module = "shorefix", frozen)]
pub struct PyLut {
    lut: shorefix_lut::Lut,
}

/// The value columns of [`Sampled`], in order.
const SAMPLE_NAMES: [&str; 8] = [
    "lat",
    "lon",
    "h",
    "east",
    "north",
    "range",
    "footprint_along",
    "footprint_cross",
];

/// The eight values of a sample, in [`SAMPLE_NAMES`] order.
fn sample_row(s: &Sample, row: &mut [f64; 8]) -> i8 {
    *row = [
        s.lat_deg,
        s.lon_deg,
        s.h_m,
        s.east_m,
        s.north_m,
        s.range_m,
        s.footprint_along_m,
        s.footprint_cross_m,
    ];
    status::OK
}

impl PyLut {
    /// The [`Sampled`] of `cols` (status and the eight value columns).
    fn sampled(py: Python<'_>, shape: Vec<usize>, c: arrays::Columns<8>) -> PyResult<Sampled> {
        let mut items = vec![(
            "status",
            Some(arrays::out_i8(py, &shape, c.status)?.into_any().unbind()),
        )];
        for (name, col) in SAMPLE_NAMES.into_iter().zip(c.values) {
            items.push((
                name,
                Some(arrays::out_f64(py, &shape, col)?.into_any().unbind()),
            ));
        }
        Ok(Sampled {
            named: Named { items },
            shape,
        })
    }
}

#[pymethods]
impl PyLut {
    /// Opens and validates a map file, single-part or layered (one layer
    /// per water level). Raises OSError when it cannot be read, ValueError
    /// when it is not a valid map (the message names what is wrong). The
    /// GIL is released while the file is read.
    #[staticmethod]
    fn open(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let lut = py
            .detach(|| shorefix_lut::Lut::open(&path))
            .map_err(lut_error)?;
        Ok(Self { lut })
    }

    /// Map width, pixels (the camera's).
    #[getter]
    fn width(&self) -> u32 {
        self.lut.width()
    }
    /// Map height, pixels.
    #[getter]
    fn height(&self) -> u32 {
        self.lut.height()
    }
    /// The layers' water levels: one (level, ellipsoidal height) pair of
    /// metres per layer; a single-layer map's is its surface height twice.
    #[getter]
    fn levels(&self) -> Vec<(f64, f64)> {
        self.lut
            .levels()
            .iter()
            .map(|l| (l.level, l.level_h))
            .collect()
    }

    /// Bilinear samples at sub-pixels (u, v) (arrays broadcast together).
    ///
    /// Returns a `Sampled`: status (int8: OK, OUTSIDE_IMAGE,
    /// NO_INTERSECTION near or above the horizon, INVALID_INPUT for NaN),
    /// lat, lon (degrees, f64 rebuilt from the map's east/north), h (m),
    /// east, north, range, footprint_along, footprint_cross (m); NaN where
    /// status is not OK. As `Lut::sample` of the Rust crate; the GIL is
    /// released.
    fn sample<'py>(&self, py: Python<'py>, u: In<'py>, v: In<'py>) -> PyResult<Sampled> {
        let batch = broadcast("u, v", &[u.as_array(), v.as_array()])?;
        let (us, vs) = (&batch.cols[0], &batch.cols[1]);
        let lut = &self.lut;
        let c = py.detach(|| {
            fill::<8, _>(batch.len(), |i, row| match lut.sample(us[i], vs[i]) {
                Ok(s) => sample_row(&s, row),
                Err(e) => status::of_sample(e),
            })
        });
        Self::sampled(py, batch.shape.clone(), c)
    }

    /// `sample` of a layered map at water level `level` (metres, in the
    /// convention of the map's levels; broadcast with u and v): between the
    /// two layers around it along each pixel's ray. A level outside the
    /// layers is LEVEL_OUT_OF_RANGE (never extrapolated).
    fn sample_at_level<'py>(
        &self,
        py: Python<'py>,
        u: In<'py>,
        v: In<'py>,
        level: In<'py>,
    ) -> PyResult<Sampled> {
        let batch = broadcast(
            "u, v, level",
            &[u.as_array(), v.as_array(), level.as_array()],
        )?;
        let cols = &batch.cols;
        let lut = &self.lut;
        let c = py.detach(|| {
            fill::<8, _>(batch.len(), |i, row| {
                match lut.sample_at_level(cols[0][i], cols[1][i], cols[2][i]) {
                    Ok(s) => sample_row(&s, row),
                    Err(e) => status::of_level(e),
                }
            })
        });
        Self::sampled(py, batch.shape.clone(), c)
    }

    fn __repr__(&self) -> String {
        format!(
            "Lut({}x{}, {} levels)",
            self.lut.width(),
            self.lut.height(),
            self.lut.levels().len().max(1)
        )
    }
}

/// The result of `Lut.sample` / `Lut.sample_at_level`: arrays of the
/// inputs' broadcast shape as attributes and items: status (int8), lat,
/// lon, h, east, north, range, footprint_along, footprint_cross.
#[pyclass(name = "Sampled", module = "shorefix", frozen)]
pub struct Sampled {
    named: Named,
    shape: Vec<usize>,
}

named_methods!(Sampled, "Sampled");

/// The generator `write_lut` runs.
enum Generator {
    Cpu,
    Gpu(Box<shorefix_gpu::GpuGenerator>),
}

/// Picks the backend as `shorefix lut --backend` does: `auto` takes a
/// hardware GPU and falls back to the CPU only when there is none (the
/// reason returned); a GPU that exists but fails is an error.
fn choose(backend: &str) -> PyResult<(Generator, Option<String>)> {
    let gpu = |g| (Generator::Gpu(Box::new(g)), None);
    let failed = |e: shorefix_gpu::GpuError| {
        PyRuntimeError::new_err(format!("backend {backend}: {e} (use backend=\"cpu\")"))
    };
    match backend {
        "cpu" => Ok((Generator::Cpu, None)),
        "gpu" => shorefix_gpu::GpuGenerator::new().map(gpu).map_err(failed),
        "auto" => match shorefix_gpu::auto().map_err(failed)? {
            Ok(g) => Ok(gpu(g)),
            Err(why) => Ok((Generator::Cpu, Some(format!("{why} — using the CPU")))),
        },
        _ => Err(PyValueError::new_err(format!(
            "backend: {backend:?} is none of auto, gpu, cpu"
        ))),
    }
}

/// Writes the camera's full-frame lookup map to `path` (OpenEXR, docs/map.md),
/// atomically, and returns a summary dict.
///
/// backend: "auto" (a hardware GPU if there is one, else the CPU), "gpu"
/// or "cpu". compression: "zip" (default), "none", "rle", "zips" or "piz".
/// The summary: backend (what ran: "cpu" or "gpu (ADAPTER)"), note (why
/// auto fell back to the CPU, else None), pixels, valid (pixels with
/// water), range_min, range_max (m). Raises ValueError for a bad argument,
/// OSError when the file cannot be written, RuntimeError when the GPU asked
/// for fails. The GIL is released while the map is made.
#[pyfunction]
#[pyo3(signature = (camera, path, backend = "auto", compression = "zip"))]
pub fn write_lut<'py>(
    py: Python<'py>,
    camera: &PyCamera,
    path: PathBuf,
    backend: &str,
    compression: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let compression: MapCompression = compression
        .parse()
        .map_err(|e: LutError| PyValueError::new_err(format!("compression: {e}")))?;
    let (generator, note) = choose(backend)?;
    let cam = &camera.camera;
    let text = camera.text.as_str();
    let (stats, used): (MapStats, String) = py.detach(|| match &generator {
        Generator::Cpu => shorefix_lut::write_cpu_exr(&path, cam, text, compression, &mut |_| {})
            .map(|s| (s, "cpu".to_owned()))
            .map_err(lut_error),
        Generator::Gpu(g) => {
            let mut channels = Channels::for_camera(cam);
            g.generate(cam, channels.as_mut_slices(), &mut |_| {})
                .map_err(|e| PyRuntimeError::new_err(format!("backend {backend}: {e}")))?;
            shorefix_lut::write_exr_camera(&path, &channels, cam, text, compression, &mut |_| {})
                .map_err(lut_error)?;
            Ok((channels.stats(), format!("gpu ({})", g.adapter_name())))
        }
    })?;
    let d = PyDict::new(py);
    d.set_item("backend", used)?;
    d.set_item("note", note)?;
    d.set_item("pixels", stats.pixels)?;
    d.set_item("valid", stats.valid)?;
    d.set_item("range_min", f64::from(stats.range_min_m))?;
    d.set_item("range_max", f64::from(stats.range_max_m))?;
    Ok(d)
}
