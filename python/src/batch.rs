//! `fk_batch`: many hidden-robot solves from numpy arrays, in parallel with the GIL released.
//!
//! The instances are split into chunks of [`CHUNK`]; each chunk writes every element of its
//! rows of every output array (disjoint slices, so no locking), and rayon spreads the chunks
//! over the cores. The outputs are numpy arrays from the start, allocated zeroed by numpy (huge
//! pages for large arrays, where the kernel allows them), so nothing is copied or filled twice.

use crate::error::value_error;
use crate::inputs;
use crate::out::array;
use legsight_solver::hidden::{self, HiddenFk};
use legsight_solver::{LegTriple, Robot};
use nalgebra::Vector3;
use num_complex::Complex64;
use numpy::ndarray::{Dimension, Ix1, Ix2, Ix3};
use numpy::{
    AllowTypeChange, Element, PyArray, PyArray1, PyArray2, PyArray3, PyArrayLikeDyn,
    PyArrayMethods, PyReadwriteArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;

/// Solutions per instance (Bezout's bound of the three quadrics).
const N_SOL: usize = 8;

/// Instances per parallel task.
const CHUNK: usize = 256;

/// Observed legs of the instances: one triple for all, or one per instance (refused ones
/// carry their message, reported as the instance's error).
enum Legs {
    One(LegTriple),
    Each(Vec<Result<LegTriple, String>>),
}

impl Legs {
    fn get(&self, i: usize) -> Result<LegTriple, String> {
        match self {
            Legs::One(t) => Ok(*t),
            Legs::Each(v) => v[i].clone(),
        }
    }
}

/// The output arrays of `n` instances, allocated zeroed by numpy (whose allocator asks the
/// kernel for huge pages for large arrays: far fewer page faults than 4 KiB pages); every
/// element is then written by the chunk that owns its row.
struct Outputs<'py> {
    t: Bound<'py, PyArray3<Complex64>>,
    real: Bound<'py, PyArray2<bool>>,
    physical: Bound<'py, PyArray2<bool>>,
    position: Bound<'py, PyArray3<f64>>,
    quaternion: Bound<'py, PyArray3<f64>>,
    residual: Bound<'py, PyArray2<f64>>,
    rcond: Bound<'py, PyArray2<f64>>,
    n_real: Bound<'py, PyArray1<i64>>,
    at_infinity: Bound<'py, PyArray1<i64>>,
    clustered: Bound<'py, PyArray1<bool>>,
    certified: Option<Bound<'py, PyArray2<bool>>>,
    complete: Option<Bound<'py, PyArray1<bool>>>,
}

/// Write access to every output array (held while the chunks fill them).
struct Guards<'py> {
    t: PyReadwriteArray<'py, Complex64, Ix3>,
    real: PyReadwriteArray<'py, bool, Ix2>,
    physical: PyReadwriteArray<'py, bool, Ix2>,
    position: PyReadwriteArray<'py, f64, Ix3>,
    quaternion: PyReadwriteArray<'py, f64, Ix3>,
    residual: PyReadwriteArray<'py, f64, Ix2>,
    rcond: PyReadwriteArray<'py, f64, Ix2>,
    n_real: PyReadwriteArray<'py, i64, Ix1>,
    at_infinity: PyReadwriteArray<'py, i64, Ix1>,
    clustered: PyReadwriteArray<'py, bool, Ix1>,
    certified: Option<PyReadwriteArray<'py, bool, Ix2>>,
    complete: Option<PyReadwriteArray<'py, bool, Ix1>>,
}

/// The rows of the output arrays of one chunk of instances.
struct Rows<'a> {
    t: &'a mut [Complex64],
    real: &'a mut [bool],
    physical: &'a mut [bool],
    position: &'a mut [f64],
    quaternion: &'a mut [f64],
    residual: &'a mut [f64],
    rcond: &'a mut [f64],
    n_real: &'a mut [i64],
    at_infinity: &'a mut [i64],
    clustered: &'a mut [bool],
    certified: &'a mut [bool],
    complete: &'a mut [bool],
}

/// Write access to a fresh array.
fn guard<'py, T: Element, D: Dimension>(
    a: &Bound<'py, PyArray<T, D>>,
) -> PyResult<PyReadwriteArray<'py, T, D>> {
    a.try_readwrite()
        .map_err(|e| PyRuntimeError::new_err(format!("output array: {e}")))
}

/// The elements of a fresh (contiguous) array.
fn elements<'a, T: Element, D: Dimension>(
    g: &'a mut PyReadwriteArray<'_, T, D>,
) -> PyResult<&'a mut [T]> {
    g.as_slice_mut()
        .map_err(|e| PyRuntimeError::new_err(format!("output array: {e}")))
}

impl<'py> Outputs<'py> {
    /// Zeroed outputs for `n` instances.
    fn new(py: Python<'py>, n: usize, certify: bool) -> Self {
        let s = N_SOL;
        Self {
            t: PyArray3::zeros(py, (n, s, 3), false),
            real: PyArray2::zeros(py, (n, s), false),
            physical: PyArray2::zeros(py, (n, s), false),
            position: PyArray3::zeros(py, (n, s, 3), false),
            quaternion: PyArray3::zeros(py, (n, s, 4), false),
            residual: PyArray2::zeros(py, (n, s), false),
            rcond: PyArray2::zeros(py, (n, s), false),
            n_real: PyArray1::zeros(py, n, false),
            at_infinity: PyArray1::zeros(py, n, false),
            clustered: PyArray1::zeros(py, n, false),
            certified: certify.then(|| PyArray2::zeros(py, (n, s), false)),
            complete: certify.then(|| PyArray1::zeros(py, n, false)),
        }
    }

    /// Write access to every array.
    fn guards(&self) -> PyResult<Guards<'py>> {
        Ok(Guards {
            t: guard(&self.t)?,
            real: guard(&self.real)?,
            physical: guard(&self.physical)?,
            position: guard(&self.position)?,
            quaternion: guard(&self.quaternion)?,
            residual: guard(&self.residual)?,
            rcond: guard(&self.rcond)?,
            n_real: guard(&self.n_real)?,
            at_infinity: guard(&self.at_infinity)?,
            clustered: guard(&self.clustered)?,
            certified: self.certified.as_ref().map(guard).transpose()?,
            complete: self.complete.as_ref().map(guard).transpose()?,
        })
    }
}

impl Guards<'_> {
    /// The rows of each chunk of `CHUNK` instances, in order.
    fn chunks(&mut self) -> PyResult<Vec<Rows<'_>>> {
        let s = N_SOL;
        let c = CHUNK;
        let mut t = elements(&mut self.t)?.chunks_mut(c * s * 3);
        let mut real = elements(&mut self.real)?.chunks_mut(c * s);
        let mut physical = elements(&mut self.physical)?.chunks_mut(c * s);
        let mut position = elements(&mut self.position)?.chunks_mut(c * s * 3);
        let mut quaternion = elements(&mut self.quaternion)?.chunks_mut(c * s * 4);
        let mut residual = elements(&mut self.residual)?.chunks_mut(c * s);
        let mut rcond = elements(&mut self.rcond)?.chunks_mut(c * s);
        let n_real = elements(&mut self.n_real)?.chunks_mut(c);
        let mut at_infinity = elements(&mut self.at_infinity)?.chunks_mut(c);
        let mut clustered = elements(&mut self.clustered)?.chunks_mut(c);
        // Empty without certification: no chunks, empty rows.
        let mut certified = match &mut self.certified {
            Some(g) => elements(g)?,
            None => &mut [],
        }
        .chunks_mut(c * s);
        let mut complete = match &mut self.complete {
            Some(g) => elements(g)?,
            None => &mut [],
        }
        .chunks_mut(c);
        let mut out = Vec::new();
        for n_real in n_real {
            out.push(Rows {
                t: t.next().unwrap_or_default(),
                real: real.next().unwrap_or_default(),
                physical: physical.next().unwrap_or_default(),
                position: position.next().unwrap_or_default(),
                quaternion: quaternion.next().unwrap_or_default(),
                residual: residual.next().unwrap_or_default(),
                rcond: rcond.next().unwrap_or_default(),
                n_real,
                at_infinity: at_infinity.next().unwrap_or_default(),
                clustered: clustered.next().unwrap_or_default(),
                certified: certified.next().unwrap_or_default(),
                complete: complete.next().unwrap_or_default(),
            });
        }
        Ok(out)
    }
}

impl Rows<'_> {
    /// Writes instance `k` of the chunk: its solutions, then NaN (numbers) and false (flags)
    /// in the slots it does not fill; `None` (a refused instance): all slots so, `n_real = -1`.
    fn write(&mut self, k: usize, fk: Option<&HiddenFk>, certified: Option<(&[bool], bool)>) {
        let nan = f64::NAN;
        let solutions = fk.map_or(&[][..], |f| &f.solutions[..]);
        for j in 0..N_SOL {
            let r = k * N_SOL + j;
            let s = solutions.get(j);
            let t = s.map_or([Complex64::new(nan, nan); 3], |s| s.t);
            self.t[3 * r..3 * r + 3].copy_from_slice(&t);
            self.real[r] = s.is_some_and(|s| s.real);
            self.physical[r] = s.is_some_and(|s| s.physical);
            self.residual[r] = s.map_or(nan, |s| s.residual);
            self.rcond[r] = s.map_or(nan, |s| s.rcond);
            let pose = s.and_then(|s| s.pose);
            self.position[3 * r..3 * r + 3]
                .copy_from_slice(&pose.map_or([nan; 3], |p| p.position_array()));
            self.quaternion[4 * r..4 * r + 4]
                .copy_from_slice(&pose.map_or([nan; 4], |p| p.canonical_quaternion()));
        }
        self.n_real[k] = fk.map_or(-1, |f| f.n_real() as i64);
        self.at_infinity[k] = fk.map_or(0, |f| f.at_infinity as i64);
        self.clustered[k] = fk.is_some_and(|f| f.clustered);
        if !self.complete.is_empty() {
            let (flags, complete) = certified.unwrap_or((&[], false));
            for j in 0..N_SOL {
                self.certified[k * N_SOL + j] = flags.get(j).copied().unwrap_or(false);
            }
            self.complete[k] = complete;
        }
    }
}

/// Solves the instances `first..` of one chunk into `rows`; returns the refused instances.
fn solve_chunk(
    robot: &Robot,
    legs: &Legs,
    directions: &[[Vector3<f64>; 3]],
    first: usize,
    mut rows: Rows<'_>,
    certify: bool,
) -> Vec<(usize, String)> {
    let mut errors = Vec::new();
    for (k, d) in directions.iter().enumerate() {
        let i = first + k;
        let solved = legs
            .get(i)
            .and_then(|l| hidden::solve(robot, l, d).map_err(|e| e.to_string()));
        match solved {
            Ok(fk) => {
                if certify {
                    let c = hidden::certify(&fk);
                    rows.write(k, Some(&fk), Some((&c.certified_flags(), c.complete)));
                } else {
                    rows.write(k, Some(&fk), None);
                }
            }
            Err(e) => {
                rows.write(k, None, None);
                errors.push((i, e));
            }
        }
    }
    errors
}

/// Reads the legs argument: a triple for all instances, or an `(n, 3)` array of triples.
fn read_legs(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Legs> {
    if obj.cast::<PyString>().is_ok() {
        return Ok(Legs::One(inputs::triple(obj, crate::fk::three_legs)?));
    }
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "legs must be a triple such as '1,2,4' or [1, 2, 4], or an (n, 3) array of triples",
        )
    })?;
    let view = a.as_array();
    match view.shape() {
        [_] => Ok(Legs::One(inputs::triple(obj, crate::fk::three_legs)?)),
        [rows, 3] if *rows == n => {
            let each = view
                .outer_iter()
                .map(|r| {
                    let v = [r[0], r[1], r[2]];
                    if v.iter().any(|x| x.fract() != 0.0 || !x.is_finite()) {
                        return Err(format!(
                            "invalid leg set: legs {v:?} are not whole leg numbers"
                        ));
                    }
                    LegTriple::from_one_based(v.map(|x| x as i64)).map_err(|e| e.to_string())
                })
                .collect();
            Ok(Legs::Each(each))
        }
        shape => Err(value_error(format!(
            "legs must be one triple or an ({n}, 3) array of triples (one per instance), got shape {shape:?}"
        ))),
    }
}

/// Reads the `(n, 3, 3)` directions.
fn read_directions(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[Vector3<f64>; 3]>> {
    let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = obj.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "directions must be an (n, 3, 3) array of numbers (n instances, 3 legs, x y z)",
        )
    })?;
    if !matches!(a.shape(), [_, 3, 3]) {
        return Err(value_error(format!(
            "directions must have shape (n, 3, 3) (n instances, 3 legs, x y z), got {:?}",
            a.shape()
        )));
    }
    let view = a.as_array();
    Ok(view
        .outer_iter()
        .map(|m| std::array::from_fn(|l| Vector3::new(m[[l, 0]], m[[l, 1]], m[[l, 2]])))
        .collect())
}

/// The hidden-robot forward geometry (eq. 14) of n observations at once, in parallel.
///
/// The solves run on all cores with the GIL released; the results are numpy arrays, one row
/// per instance, 8 solution slots per instance in the order of ``fk`` (unused slots NaN).
///
/// Parameters
/// ----------
/// legs : one triple for every instance (``"1,2,4"``, ``[1, 2, 4]``) or an (n, 3) array of
///     1-based triples, one per instance.
/// directions : (n, 3, 3) array: per instance, the unit direction of each observed leg in
///     the order of its legs (x, y, z last).
/// robot : ``"deltalab"``, a robot file path or a dict (one robot for all instances).
/// certify : also prove each solution and each instance's solution set (``certified``,
///     ``complete``).
/// errors : ``"raise"`` (a refused instance raises ValueError ``instance i: ...``, the first
///     one in index order) or ``"nan"`` (refused instances get ``n_real = -1`` and NaN rows;
///     their messages are in ``errors``).
///
/// Returns
/// -------
/// dict of arrays: ``legs`` int (n, 3); ``t`` complex (n, 8, 3); ``real``, ``physical`` bool
/// (n, 8); ``position`` (n, 8, 3) and ``quaternion`` (n, 8, 4), NaN where not real;
/// ``residual``, ``rcond`` (n, 8); ``n_real``, ``at_infinity`` int (n,); ``clustered`` bool
/// (n,); ``certified`` bool (n, 8) and ``complete`` bool (n,), or None without ``certify``;
/// ``errors`` dict {instance index: message}.
///
/// Raises
/// ------
/// ValueError : a wrong shape, a bad robot, or (``errors="raise"``) a refused instance.
#[pyfunction]
#[pyo3(signature = (legs, directions, robot=None, certify=false, errors="raise"), text_signature = "(legs, directions, robot='deltalab', certify=False, errors='raise')")]
pub fn fk_batch<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    directions: &Bound<'py, PyAny>,
    robot: Option<&Bound<'py, PyAny>>,
    certify: bool,
    errors: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = inputs::robot(robot)?;
    let raise = match errors {
        "raise" => true,
        "nan" => false,
        other => {
            return Err(value_error(format!(
                "unknown errors mode '{other}' (expected raise or nan)"
            )));
        }
    };
    let dirs = read_directions(directions)?;
    let n = dirs.len();
    let legs = read_legs(legs, n)?;
    let legs_out: Vec<i64> = (0..n)
        .flat_map(|i| match legs.get(i) {
            Ok(t) => t.one_based().map(|v| v as i64),
            Err(_) => [0; 3],
        })
        .collect();
    let out = Outputs::new(py, n, certify);
    let mut guards = out.guards()?;
    let chunks = guards.chunks()?;
    let mut refused: Vec<(usize, String)> = py.detach(|| {
        chunks
            .into_par_iter()
            .enumerate()
            .flat_map_iter(|(c, rows)| {
                let first = c * CHUNK;
                let last = (first + CHUNK).min(n);
                solve_chunk(&robot, &legs, &dirs[first..last], first, rows, certify)
            })
            .collect()
    });
    drop(guards);
    refused.sort_by_key(|(i, _)| *i);
    if raise && let Some((i, e)) = refused.first() {
        return Err(value_error(format!("instance {i}: {e}")));
    }
    documents(py, n, out, legs_out, &refused)
}

/// The returned dict of arrays.
fn documents<'py>(
    py: Python<'py>,
    n: usize,
    out: Outputs<'py>,
    legs: Vec<i64>,
    refused: &[(usize, String)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("legs", array(py, (n, 3), legs)?)?;
    d.set_item("t", out.t)?;
    d.set_item("real", out.real)?;
    d.set_item("physical", out.physical)?;
    d.set_item("position", out.position)?;
    d.set_item("quaternion", out.quaternion)?;
    d.set_item("residual", out.residual)?;
    d.set_item("rcond", out.rcond)?;
    d.set_item("n_real", out.n_real)?;
    d.set_item("at_infinity", out.at_infinity)?;
    d.set_item("clustered", out.clustered)?;
    d.set_item("certified", out.certified)?;
    d.set_item("complete", out.complete)?;
    let errors = PyDict::new(py);
    for (i, e) in refused {
        errors.set_item(i, e)?;
    }
    d.set_item("errors", errors)?;
    Ok(d)
}
