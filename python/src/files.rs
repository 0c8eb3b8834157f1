//! Output files: CSV paths checked before any work, then written buffered.

use crate::error::value_error;
use pyo3::prelude::*;
use std::io::Write;

/// Refuses, before any work, an output path that cannot be written (a directory, or a file
/// in a directory that does not exist).
pub fn check_output(path: &std::path::Path) -> PyResult<()> {
    let shown = path.display();
    if path.as_os_str().is_empty() {
        return Err(value_error("--csv needs a file name"));
    }
    if path.is_dir() {
        return Err(value_error(format!(
            "--csv {shown} is a directory, not a file"
        )));
    }
    let parent = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return Err(value_error(format!(
            "--csv {shown}: directory {} does not exist",
            parent.display()
        )));
    }
    Ok(())
}

/// Writes a CSV file through `write` (buffered).
pub fn write_csv(
    path: &std::path::Path,
    write: impl FnOnce(&mut dyn Write) -> legsight_solver::Result<()>,
) -> PyResult<()> {
    let fail =
        |e: &dyn std::fmt::Display| value_error(format!("cannot write {}: {e}", path.display()));
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut w = std::io::BufWriter::new(file);
    write(&mut w).map_err(|e| fail(&e))?;
    w.flush().map_err(|e| fail(&e))
}
