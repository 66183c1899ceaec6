//! numpy arrays in and out: inputs broadcast together and read as f64
//! slices, outputs filled column by column on the rayon pool.

use std::borrow::Cow;

use numpy::ndarray::{ArrayD, ArrayViewD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayDyn, PyArrayLikeDyn};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

/// An input array: anything numpy turns into float64 (arrays of any dtype
/// that converts, lists, scalars), not copied when it already is float64.
pub type In<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// From this many points up a batch is spread over the rayon pool.
pub const PARALLEL_MIN: usize = 8192;
/// Points per rayon task.
const CHUNK: usize = 4096;

/// Inputs broadcast to one shape, each as a row-major (C order) slice of
/// that shape: the array's own memory when it is C-contiguous and of the
/// full shape, else a copy.
pub struct Batch<'a> {
    /// The broadcast shape.
    pub shape: Vec<usize>,
    /// One slice per input, `shape.iter().product()` long.
    pub cols: Vec<Cow<'a, [f64]>>,
}

impl Batch<'_> {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }
}

/// Broadcasts `views` (named by `names` in the error, e.g. `"u, v"`) as
/// numpy does: shapes aligned at the right, each axis equal or 1.
pub fn broadcast<'a>(names: &str, views: &[ArrayViewD<'a, f64>]) -> PyResult<Batch<'a>> {
    let ndim = views.iter().map(|v| v.ndim()).max().unwrap_or(0);
    let mut shape = vec![1usize; ndim];
    for view in views {
        for (k, &d) in view.shape().iter().rev().enumerate() {
            let s = &mut shape[ndim - 1 - k];
            if *s == 1 {
                *s = d;
            } else if d != 1 && d != *s {
                let shapes: Vec<String> =
                    views.iter().map(|v| format!("{:?}", v.shape())).collect();
                return Err(PyValueError::new_err(format!(
                    "{names}: shapes {} do not broadcast together",
                    shapes.join(", ")
                )));
            }
        }
    }
    let mut cols = Vec::with_capacity(views.len());
    for view in views {
        let full = view
            .broadcast(IxDyn(&shape))
            .ok_or_else(|| PyValueError::new_err(format!("{names}: shapes do not broadcast")))?;
        let col = match (view.shape() == shape.as_slice(), view.to_slice()) {
            (true, Some(s)) => Cow::Borrowed(s),
            _ => Cow::Owned(full.iter().copied().collect()),
        };
        cols.push(col);
    }
    Ok(Batch { shape, cols })
}

/// A new float64 array of `shape` holding `data` (row-major), no copy.
pub fn out_f64<'py>(
    py: Python<'py>,
    shape: &[usize],
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A new int8 array of `shape` holding `data` (row-major), no copy.
pub fn out_i8<'py>(
    py: Python<'py>,
    shape: &[usize],
    data: Vec<i8>,
) -> PyResult<Bound<'py, PyArrayDyn<i8>>> {
    let a = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(format!("internal: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// One column per output value: `N` f64 columns (NaN where `f` leaves the
/// row's value unset) and the status column.
pub struct Columns<const N: usize> {
    /// The value columns.
    pub values: [Vec<f64>; N],
    /// The status of each point.
    pub status: Vec<i8>,
}

/// Calls `f(i, row)` for every point i in 0..n: `f` writes the point's
/// values into `row` (NaN on entry) and returns its status. Spread over the
/// rayon pool in chunks of [`CHUNK`] points from [`PARALLEL_MIN`] points up;
/// the result does not depend on the split.
pub fn fill<const N: usize, F>(n: usize, f: F) -> Columns<N>
where
    F: Fn(usize, &mut [f64; N]) -> i8 + Sync,
{
    // Every element is written below; zeroed memory comes from the
    // allocator without a pass over it.
    let mut values: [Vec<f64>; N] = std::array::from_fn(|_| vec![0.0; n]);
    let mut status = vec![0i8; n];
    let run = |start: usize, st: &mut [i8], cols: &mut [&mut [f64]; N]| {
        let mut row = [f64::NAN; N];
        for (k, s) in st.iter_mut().enumerate() {
            row.fill(f64::NAN);
            *s = f(start + k, &mut row);
            for (col, x) in cols.iter_mut().zip(row) {
                col[k] = x;
            }
        }
    };
    if n < PARALLEL_MIN {
        run(
            0,
            &mut status,
            &mut values.each_mut().map(|v| v.as_mut_slice()),
        );
    } else {
        let mut rest: [&mut [f64]; N] = values.each_mut().map(|v| v.as_mut_slice());
        let mut st_rest = status.as_mut_slice();
        let mut jobs = Vec::with_capacity(n.div_ceil(CHUNK));
        let mut start = 0;
        while start < n {
            let len = CHUNK.min(n - start);
            let (st, st_tail) = std::mem::take(&mut st_rest).split_at_mut(len);
            st_rest = st_tail;
            let heads = rest.each_mut().map(|r| {
                let (head, tail) = std::mem::take(r).split_at_mut(len);
                *r = tail;
                head
            });
            jobs.push((start, st, heads));
            start += len;
        }
        jobs.into_par_iter()
            .for_each(|(start, st, mut cols)| run(start, st, &mut cols));
    }
    Columns { values, status }
}

/// A results object's columns as Python attributes: `(name, array)` pairs
/// in a fixed order, `None` for an array that is absent.
pub struct Named {
    /// The names and arrays.
    pub items: Vec<(&'static str, Option<Py<PyAny>>)>,
}

impl Named {
    /// The array called `name`; `None` when it is absent.
    pub fn get(&self, py: Python<'_>, name: &str) -> Option<Option<Py<PyAny>>> {
        self.items
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, a)| a.as_ref().map(|a| a.clone_ref(py)))
    }

    /// The names of the arrays present.
    pub fn keys(&self) -> Vec<&'static str> {
        self.items
            .iter()
            .filter(|(_, a)| a.is_some())
            .map(|(n, _)| *n)
            .collect()
    }
}
