//! `legsight._legsight`: the Python extension module of legsight (PyO3 + numpy).
//!
//! One function per command of the `legsight` command line, with its flags as keyword
//! arguments and its `--json` document as the returned dict (same keys, same nesting; arrays of
//! floats as numpy float64 arrays; see [`out`] for the rules), plus `fk_batch` over numpy
//! arrays and two helpers (`inverse`, `load_robot`). Every computation runs with the GIL
//! released; `fk_batch` and `accuracy_map` run on all cores (rayon). A refused input raises
//! `ValueError` with the command line's one-line message; a wrong Python type raises
//! `TypeError`.
//!
//! Adding a function: a module with a `#[pyfunction]` that reads its arguments with [`inputs`],
//! calls the library inside `py.detach` and builds its dict with [`out`]; one line in
//! [`_legsight`] below; its stub and docstring in `legsight/_legsight.pyi`.

mod accuracy;
mod batch;
mod error;
mod files;
mod fk;
mod geometry;
mod gsfk;
mod inputs;
mod observe;
mod out;
mod plan;
mod pyjson;
mod select;
mod simulate;
mod track;
mod trajectory;

use pyo3::prelude::*;

/// The extension module: every function of the package.
#[pymodule]
fn _legsight(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(fk::fk, m)?)?;
    m.add_function(wrap_pyfunction!(batch::fk_batch, m)?)?;
    m.add_function(wrap_pyfunction!(accuracy::accuracy, m)?)?;
    m.add_function(wrap_pyfunction!(accuracy::accuracy_map, m)?)?;
    m.add_function(wrap_pyfunction!(track::track, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(select::select, m)?)?;
    m.add_function(wrap_pyfunction!(observe::observe, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(gsfk::gsfk, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::inverse, m)?)?;
    m.add_function(wrap_pyfunction!(geometry::load_robot, m)?)?;
    Ok(())
}
