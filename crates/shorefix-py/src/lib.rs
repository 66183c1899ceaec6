//! # shorefix-py
//!
//! The Python package `shorefix` (`docs/python.md`): the extension module
//! `shorefix._shorefix`, which `python/shorefix/__init__.py` re-exports.
//!
//! Every batch call takes numpy arrays of any shape (broadcast together as
//! numpy does), iterates over them here in Rust, with the GIL released and
//! on the rayon pool's threads from 8192 points up (`arrays::PARALLEL_MIN`), and
//! returns new arrays of the broadcast shape. Conventions are the core's
//! (`docs/conventions.md`): degrees and metres, ellipsoidal heights, pixel
//! (u right, v down, top-left pixel centre (0, 0)).
//!
//! Errors are Python exceptions carrying the command line's one-line
//! messages: `ValueError` for a bad value (a camera-file key, an argument,
//! shapes that do not broadcast), `OSError` for a file that cannot be read
//! or written.

mod arrays;
mod calibrate;
mod camera;
mod lut;
mod status;

use pyo3::prelude::*;

/// The extension module: the classes, `write_lut`, the status codes.
#[pymodule]
fn _shorefix(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<camera::PyCamera>()?;
    m.add_class::<camera::Located>()?;
    m.add_class::<lut::PyLut>()?;
    m.add_class::<lut::Sampled>()?;
    m.add_function(wrap_pyfunction!(lut::write_lut, m)?)?;
    m.add_function(wrap_pyfunction!(status::status_name, m)?)?;
    for (name, code) in status::ALL {
        m.add(
            format!("STATUS_{}", name.to_ascii_uppercase()).as_str(),
            code,
        )?;
    }
    m.add("__version__", shorefix_core::VERSION)?;
    Ok(())
}
