//! Building the returned dicts: the JSON documents of the command line with Python values.
//!
//! The rules, the same for every function:
//! - a JSON key is a dict key, with the same name and nesting;
//! - a scalar number the JSON prints as `null` because it is not finite (an error bound at a
//!   singularity) is `None`, as `json.loads` of the command line's output would give;
//! - a JSON array of floats (a position, a quaternion, `t` as `[[re, im] x3]`) is a numpy
//!   float64 array of the same shape; leg numbers stay lists of ints;
//! - series and grids that the JSON does not carry (simulation samples, map grids, branch
//!   tables) come as numpy arrays under one extra key per function (`series`, `grid`,
//!   `branch_arrays`).

use numpy::ndarray::{Array, Dimension, IntoDimension};
use numpy::{Element, PyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `v`, or `None` where JSON would print `null` (NaN, +-inf).
pub fn json_f64(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// A 1-D float64 array.
pub fn arr1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// An array of the given shape from its row-major elements (moved, not copied).
pub fn array<'py, T: Element, D: IntoDimension>(
    py: Python<'py>,
    shape: D,
    data: Vec<T>,
) -> PyResult<Bound<'py, PyArray<T, D::Dim>>>
where
    D::Dim: Dimension,
{
    let a = Array::from_shape_vec(shape, data)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("array shape: {e}")))?;
    Ok(PyArray::from_owned_array(py, a))
}

/// A 2-D float64 array from fixed-size rows.
pub fn rows<'py, const N: usize>(
    py: Python<'py>,
    rows: &[[f64; N]],
) -> PyResult<Bound<'py, PyArray<f64, numpy::Ix2>>> {
    array(
        py,
        (rows.len(), N),
        rows.iter().flatten().copied().collect(),
    )
}

/// `[[re, im] x3]` of three complex numbers, as a (3, 2) float64 array.
pub fn complex3<'py>(
    py: Python<'py>,
    t: &[num_complex::Complex64; 3],
) -> PyResult<Bound<'py, PyArray<f64, numpy::Ix2>>> {
    rows(py, &t.map(|v| [v.re, v.im]))
}

/// A new, empty dict (keys are then set in the order of the JSON document).
pub fn dict<'py>(py: Python<'py>) -> Bound<'py, PyDict> {
    PyDict::new(py)
}

/// The pose as `[x, y, z, qw, qx, qy, qz]` with `qw >= 0`.
pub fn pose7(p: &legsight_solver::Pose) -> [f64; 7] {
    let x = p.position_array();
    let q = p.canonical_quaternion();
    [x[0], x[1], x[2], q[0], q[1], q[2], q[3]]
}

/// A named column of a map's points, as one float per point.
pub type Column<'a, P> = (&'a str, fn(&P) -> f64);

/// The `grid` dict of a map document: the axes `x` (nx,) and `y` (ny,), then each of
/// `columns` over `points` (row-major, `y` outer) as an (ny, nx) array, in order.
pub fn grid_dict<'py, P>(
    py: Python<'py>,
    x: &[f64],
    y: &[f64],
    points: &[P],
    columns: &[Column<'_, P>],
) -> PyResult<Bound<'py, PyDict>> {
    let g = dict(py);
    g.set_item("x", arr1(py, x))?;
    g.set_item("y", arr1(py, y))?;
    for (name, f) in columns {
        g.set_item(
            *name,
            array(py, (y.len(), x.len()), points.iter().map(f).collect())?,
        )?;
    }
    Ok(g)
}

/// Sets `locus` in a `grid` dict of `nx` by `ny` cells: an (ny, nx) bool array, true on the
/// `cells` `(ix, iy)`.
pub fn set_locus(
    grid: &Bound<'_, PyDict>,
    (nx, ny): (usize, usize),
    cells: &[(usize, usize)],
) -> PyResult<()> {
    let mut on_locus = vec![false; nx * ny];
    for (ix, iy) in cells {
        on_locus[iy * nx + ix] = true;
    }
    grid.set_item("locus", array(grid.py(), (ny, nx), on_locus)?)
}
