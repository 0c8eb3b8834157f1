//! Output files that are either complete or absent: write to a temporary file in the
//! destination's directory, then rename it over the destination on success.
//!
//! A rename within one directory (one file system) is atomic, so a reader, a crash or a
//! Ctrl-C never sees a half-written destination: the destination keeps its old content (or
//! stays absent) until the new content is complete and flushed. A failed write removes the
//! temporary file. A process killed mid-write (SIGINT/SIGKILL run no destructors) can leave
//! the hidden temporary file `.NAME.tmp-PID-N.EXT` behind, never a partial `NAME`.
//!
//! Two entry points:
//! - [`write_atomic`] for anything written through [`std::io::Write`] (CSV, JSON ...);
//! - [`with_temp_path`] for libraries that want a path to write to themselves, such as
//!   plotters' `BitMapBackend::new(path, ..)` / `SVGBackend::new(path, ..)`: the temporary path
//!   keeps the destination's extension, so format detection by extension still works.
//!
//! ```text
//! use std::io::Write;
//! let dir = std::env::temp_dir().join(format!("legsight-atomic-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let dest = dir.join("map.csv");
//! crate::atomic_file::write_atomic(&dest, |w| writeln!(w, "x,y")).unwrap();
//! assert_eq!(std::fs::read_to_string(&dest).unwrap(), "x,y\n");
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::fs::{File, OpenOptions};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh temporary path beside `dest`: `DIR/.NAME.tmp-PID-N[.EXT]`.
fn temp_path_for(dest: &Path) -> io::Result<PathBuf> {
    let name = dest.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("output path {} has no file name", dest.display()),
        )
    })?;
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp = std::ffi::OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".tmp-{}-{n}", std::process::id()));
    if let Some(ext) = dest.extension() {
        tmp.push(".");
        tmp.push(ext);
    }
    Ok(dest.with_file_name(tmp))
}

/// Creates a new temporary file beside `dest` (never clobbering an existing file).
fn create_temp(dest: &Path) -> io::Result<(PathBuf, File)> {
    loop {
        let path = temp_path_for(dest)?;
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(f) => return Ok((path, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => {
                return Err(io::Error::new(
                    e.kind(),
                    format!(
                        "cannot create a temporary file beside {}: {e}",
                        dest.display()
                    ),
                ));
            }
        }
    }
}

/// Removes the temporary file when dropped, unless disarmed (after the rename).
struct TempGuard(Option<PathBuf>);

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

fn rename_into_place(tmp: &Path, dest: &Path) -> io::Result<()> {
    std::fs::rename(tmp, dest).map_err(|e| {
        io::Error::new(
            e.kind(),
            format!("cannot move the finished output to {}: {e}", dest.display()),
        )
    })
}

/// Writes `dest` atomically: `write` fills a buffered temporary file beside `dest`; when it
/// returns `Ok`, the file is flushed, synced and renamed to `dest`. When `write` (or the flush)
/// fails, the temporary file is removed, `dest` is left as it was, and the error is returned.
///
/// The error type is the caller's (anything an [`io::Error`] converts into, e.g.
/// `anyhow::Error`, `io::Error` or `legsight_solver::SolverError`).
///
/// # Errors
/// The error of `write`, or an I/O error creating, flushing or renaming the temporary file.
pub fn write_atomic<T, E, F>(dest: impl AsRef<Path>, write: F) -> Result<T, E>
where
    E: From<io::Error>,
    F: FnOnce(&mut BufWriter<File>) -> Result<T, E>,
{
    let dest = dest.as_ref();
    let (tmp, file) = create_temp(dest)?;
    let mut guard = TempGuard(Some(tmp.clone()));
    let mut w = BufWriter::new(file);
    let value = write(&mut w)?;
    let file = w.into_inner().map_err(|e| e.into_error())?;
    file.sync_all()?;
    drop(file);
    rename_into_place(&tmp, dest)?;
    guard.0 = None;
    Ok(value)
}

/// Runs `write` with a temporary path beside `dest` (same extension) for writers that open the
/// file themselves; renames the temporary file to `dest` when `write` returns `Ok` (the file
/// must exist then), removes it otherwise.
///
/// ```text
/// // plotters
/// with_temp_path(path, |tmp| {
///     let root = BitMapBackend::new(tmp, size).into_drawing_area();
///     draw_on(map, &root)?;
///     root.present().map_err(draw_err)
/// })?;
/// ```
///
/// # Errors
/// The error of `write`, or an I/O error creating or renaming the temporary file.
pub fn with_temp_path<T, E, F>(dest: impl AsRef<Path>, write: F) -> Result<T, E>
where
    E: From<io::Error>,
    F: FnOnce(&Path) -> Result<T, E>,
{
    let dest = dest.as_ref();
    // Reserve the name (created empty; the writer truncates or replaces it).
    let (tmp, file) = create_temp(dest)?;
    drop(file);
    let mut guard = TempGuard(Some(tmp.clone()));
    let value = write(&tmp)?;
    rename_into_place(&tmp, dest)?;
    guard.0 = None;
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "legsight-atomic-{tag}-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    /// A writer that accepts `ok` bytes, then fails (a full disk, a broken pipe ...).
    struct Failing<'a, W: Write> {
        inner: &'a mut W,
        ok: usize,
    }

    impl<W: Write> Write for Failing<'_, W> {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.ok == 0 {
                return Err(io::Error::other("simulated write failure"));
            }
            let n = buf.len().min(self.ok);
            self.ok -= n;
            self.inner.write(&buf[..n])
        }
        fn flush(&mut self) -> io::Result<()> {
            self.inner.flush()
        }
    }

    #[test]
    fn success_leaves_only_the_destination() {
        let dir = scratch("ok");
        let dest = dir.join("out.csv");
        let n = write_atomic(&dest, |w| -> io::Result<usize> {
            for i in 0..10_000 {
                writeln!(w, "{i},{}", i * i)?;
            }
            Ok(10_000)
        })
        .unwrap();
        assert_eq!(n, 10_000);
        assert_eq!(entries(&dir), vec!["out.csv"]);
        let text = std::fs::read_to_string(&dest).unwrap();
        assert_eq!(text.lines().count(), 10_000);
        // Replacing an existing file works the same way.
        write_atomic(&dest, |w| writeln!(w, "new")).unwrap();
        assert_eq!(std::fs::read_to_string(&dest).unwrap(), "new\n");
        assert_eq!(entries(&dir), vec!["out.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failure_midway_leaves_no_destination_and_no_temp_file() {
        let dir = scratch("fail");
        let dest = dir.join("out.csv");
        let err = write_atomic(&dest, |w| -> io::Result<()> {
            let mut f = Failing {
                inner: w,
                ok: 100_000,
            };
            for i in 0..1_000_000 {
                writeln!(f, "{i},{}", i * i)?;
            }
            Ok(())
        })
        .unwrap_err();
        assert_eq!(err.to_string(), "simulated write failure");
        assert!(!dest.exists());
        assert!(entries(&dir).is_empty(), "left {:?}", entries(&dir));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failure_keeps_the_old_destination() {
        let dir = scratch("keep");
        let dest = dir.join("fig.png");
        std::fs::write(&dest, b"old").unwrap();
        let r: Result<(), io::Error> = write_atomic(&dest, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("interrupted"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&dest).unwrap(), b"old");
        assert_eq!(entries(&dir), vec!["fig.png"]);
        // The same through a path-taking writer (as plotters does).
        let r: Result<(), io::Error> = with_temp_path(&dest, |tmp| {
            assert_eq!(tmp.extension().unwrap(), "png");
            assert_eq!(tmp.parent(), dest.parent());
            std::fs::write(tmp, b"half")?;
            Err(io::Error::other("drawing failed"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read(&dest).unwrap(), b"old");
        assert_eq!(entries(&dir), vec!["fig.png"]);
        with_temp_path(&dest, |tmp| std::fs::write(tmp, b"new")).unwrap();
        assert_eq!(std::fs::read(&dest).unwrap(), b"new");
        assert_eq!(entries(&dir), vec!["fig.png"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn other_error_types_and_relative_paths() {
        let dir = scratch("rel");
        let dest = dir.join("plain");
        let r: legsight_solver::Result<()> = write_atomic(&dest, |_| {
            Err(legsight_solver::SolverError::InvalidParameter(
                "bad grid".into(),
            ))
        });
        assert!(matches!(
            r,
            Err(legsight_solver::SolverError::InvalidParameter(_))
        ));
        assert!(entries(&dir).is_empty());
        let tmp = temp_path_for(Path::new("out.csv")).unwrap();
        assert_eq!(tmp.parent(), Some(Path::new("")));
        assert!(tmp.to_string_lossy().starts_with(".out.csv.tmp-"));
        assert!(temp_path_for(Path::new("/")).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
