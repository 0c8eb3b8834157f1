//! `fk_batch`: many hidden-robot solves from numpy arrays, in parallel with the GIL released.
//!
//! The instances are split into chunks of [`CHUNK`]; each chunk writes its rows of every output
//! array (disjoint slices, so no locking), and rayon spreads the chunks over the cores. The
//! outputs are allocated once and handed to numpy without a copy.

use crate::error::value_error;
use crate::inputs;
use crate::out::array;
use legsight_solver::hidden::{self, HiddenFk};
use legsight_solver::{LegTriple, Robot};
use nalgebra::Vector3;
use num_complex::Complex64;
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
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

/// The output arrays, row-major, `n` instances.
struct Outputs {
    t: Vec<Complex64>,
    real: Vec<bool>,
    physical: Vec<bool>,
    position: Vec<f64>,
    quaternion: Vec<f64>,
    residual: Vec<f64>,
    rcond: Vec<f64>,
    n_real: Vec<i64>,
    at_infinity: Vec<i64>,
    clustered: Vec<bool>,
    certified: Vec<bool>,
    complete: Vec<bool>,
}

/// The rows of [`Outputs`] of one chunk of instances.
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

impl Outputs {
    /// Outputs for `n` instances: NaN numbers, false flags, `n_real = -1` (not solved).
    fn new(n: usize, certify: bool) -> Self {
        let nan = f64::NAN;
        Self {
            t: vec![Complex64::new(nan, nan); n * N_SOL * 3],
            real: vec![false; n * N_SOL],
            physical: vec![false; n * N_SOL],
            position: vec![nan; n * N_SOL * 3],
            quaternion: vec![nan; n * N_SOL * 4],
            residual: vec![nan; n * N_SOL],
            rcond: vec![nan; n * N_SOL],
            n_real: vec![-1; n],
            at_infinity: vec![0; n],
            clustered: vec![false; n],
            certified: vec![false; if certify { n * N_SOL } else { 0 }],
            complete: vec![false; if certify { n } else { 0 }],
        }
    }

    /// The rows of each chunk of `CHUNK` instances, in order.
    fn chunks(&mut self) -> Vec<Rows<'_>> {
        let s = N_SOL;
        let c = CHUNK;
        let mut t = self.t.chunks_mut(c * s * 3);
        let mut real = self.real.chunks_mut(c * s);
        let mut physical = self.physical.chunks_mut(c * s);
        let mut position = self.position.chunks_mut(c * s * 3);
        let mut quaternion = self.quaternion.chunks_mut(c * s * 4);
        let mut residual = self.residual.chunks_mut(c * s);
        let mut rcond = self.rcond.chunks_mut(c * s);
        let n_real = self.n_real.chunks_mut(c);
        let mut at_infinity = self.at_infinity.chunks_mut(c);
        let mut clustered = self.clustered.chunks_mut(c);
        let mut certified = self.certified.chunks_mut(c * s);
        let mut complete = self.complete.chunks_mut(c);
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
                // Empty without certification: no chunks, empty rows.
                certified: certified.next().unwrap_or_default(),
                complete: complete.next().unwrap_or_default(),
            });
        }
        out
    }
}

impl Rows<'_> {
    /// Writes instance `k` of the chunk.
    fn write(&mut self, k: usize, fk: &HiddenFk, certified: Option<(&[bool], bool)>) {
        for (j, s) in fk.solutions.iter().take(N_SOL).enumerate() {
            let r = k * N_SOL + j;
            self.t[3 * r..3 * r + 3].copy_from_slice(&s.t);
            self.real[r] = s.real;
            self.physical[r] = s.physical;
            self.residual[r] = s.residual;
            self.rcond[r] = s.rcond;
            if let Some(p) = s.pose {
                self.position[3 * r..3 * r + 3].copy_from_slice(&p.position_array());
                self.quaternion[4 * r..4 * r + 4].copy_from_slice(&p.canonical_quaternion());
            }
        }
        self.n_real[k] = fk.n_real() as i64;
        self.at_infinity[k] = fk.at_infinity as i64;
        self.clustered[k] = fk.clustered;
        if let Some((flags, complete)) = certified {
            for (j, f) in flags.iter().take(N_SOL).enumerate() {
                self.certified[k * N_SOL + j] = *f;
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
                    rows.write(k, &fk, Some((&c.certified_flags(), c.complete)));
                } else {
                    rows.write(k, &fk, None);
                }
            }
            Err(e) => errors.push((i, e)),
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
    let mut out = Outputs::new(n, certify);
    let mut refused: Vec<(usize, String)> = py.detach(|| {
        let chunks = out.chunks();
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
    refused.sort_by_key(|(i, _)| *i);
    if raise && let Some((i, e)) = refused.first() {
        return Err(value_error(format!("instance {i}: {e}")));
    }
    documents(py, n, out, legs_out, certify, &refused)
}

/// The returned dict of arrays.
fn documents<'py>(
    py: Python<'py>,
    n: usize,
    out: Outputs,
    legs: Vec<i64>,
    certify: bool,
    refused: &[(usize, String)],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let s = N_SOL;
    d.set_item("legs", array(py, (n, 3), legs)?)?;
    d.set_item("t", array(py, (n, s, 3), out.t)?)?;
    d.set_item("real", array(py, (n, s), out.real)?)?;
    d.set_item("physical", array(py, (n, s), out.physical)?)?;
    d.set_item("position", array(py, (n, s, 3), out.position)?)?;
    d.set_item("quaternion", array(py, (n, s, 4), out.quaternion)?)?;
    d.set_item("residual", array(py, (n, s), out.residual)?)?;
    d.set_item("rcond", array(py, (n, s), out.rcond)?)?;
    d.set_item("n_real", array(py, n, out.n_real)?)?;
    d.set_item("at_infinity", array(py, n, out.at_infinity)?)?;
    d.set_item("clustered", array(py, n, out.clustered)?)?;
    if certify {
        d.set_item("certified", array(py, (n, s), out.certified)?)?;
        d.set_item("complete", array(py, n, out.complete)?)?;
    } else {
        d.set_item("certified", py.None())?;
        d.set_item("complete", py.None())?;
    }
    let errors = PyDict::new(py);
    for (i, e) in refused {
        errors.set_item(i, e)?;
    }
    d.set_item("errors", errors)?;
    Ok(d)
}
