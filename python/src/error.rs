//! Errors across the boundary: every refusal of the library becomes a Python `ValueError` whose
//! message is the one line the command-line tool prints after `error: `.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use std::fmt::Display;

/// A `ValueError` carrying `e`'s one-line message.
pub fn value_error(e: impl Display) -> PyErr {
    PyValueError::new_err(e.to_string().replace('\n', " "))
}

/// A `ValueError` carrying `context: e`, as the command line prints an error of a named flag
/// (e.g. `--from: invalid pose: ...`).
pub fn with_context(context: &str, e: impl Display) -> PyErr {
    value_error(format!("{context}: {e}"))
}

/// Maps a library result to a Python result.
pub trait OrValueError<T> {
    /// `Err(e)` becomes a `ValueError` with `e`'s message.
    fn or_value_error(self) -> pyo3::PyResult<T>;
    /// `Err(e)` becomes a `ValueError` with `context: e`.
    fn context(self, context: &str) -> pyo3::PyResult<T>;
}

impl<T, E: Display> OrValueError<T> for Result<T, E> {
    fn or_value_error(self) -> pyo3::PyResult<T> {
        self.map_err(value_error)
    }
    fn context(self, context: &str) -> pyo3::PyResult<T> {
        self.map_err(|e| with_context(context, e))
    }
}

/// A `TypeError` naming what an argument accepts and what it got.
pub fn type_error(what: &str, accepts: &str, obj: &Bound<'_, PyAny>) -> PyErr {
    let got = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    PyTypeError::new_err(format!("{what} must be {accepts}, got {got}"))
}
