//! `gsfk`: the Gough-Stewart platform's own forward geometry (all 40 assembly modes for six
//! leg lengths, docs/gs.md), the document of `gsfk --json` and its solutions as arrays.

use crate::error::{OrValueError, type_error, value_error};
use crate::inputs::{self, text};
use crate::out::{arr1, array, complex3, dict, json_f64};
use legsight_solver::gs::{self, GsFk, GsOptions};
use num_complex::Complex64;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// All assembly modes of the Gough-Stewart platform for six leg lengths (docs/gs.md).
///
/// The document of ``legsight gsfk --json`` and the solutions as arrays.
///
/// Parameters
/// ----------
/// lengths : the six leg lengths (m), ``"l1,l2,l3,l4,l5,l6"`` or 6 numbers.
/// pose : instead of ``lengths``: solve for the leg lengths the robot has at this pose
///     (then the pose is one of the real solutions).
/// robot : ``"deltalab"``, a robot file path (TOML or JSON) or a dict of its keys.
/// certify : prove each solution with a Krawczyk certificate (and its realness) and the set
///     complete (40 disjoint certified solutions).
///
/// Returns
/// -------
/// dict with keys ``id`` (None), ``lengths`` (6,), ``n_solutions``, ``n_real``,
/// ``complete`` (None unless certified), ``singular`` (why an architecturally singular
/// platform was not solved, or None), ``attempts``, ``at_infinity``, ``solutions`` (list of
/// dicts, real first: ``real``, ``position`` (3,) or None, ``quaternion`` (4,) ``w >= 0`` or
/// None, ``position_complex`` (3, 2) ``[re, im]`` or None, ``residual``, ``certified``), and
/// ``solution_arrays``: ``real`` bool (k,), ``position`` (k, 3) and ``quaternion`` (k, 4)
/// (NaN where not real), ``position_complex`` complex (k, 3) (NaN where None),
/// ``residual`` (k,).
///
/// Raises
/// ------
/// ValueError : lengths that are not six finite positive numbers, a bad pose or robot, or
///     not exactly one of ``lengths`` and ``pose``.
#[pyfunction]
#[pyo3(signature = (lengths=None, pose=None, robot=None, certify=false), text_signature = "(lengths=None, pose=None, robot='deltalab', certify=False)")]
pub fn gsfk<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    lengths: Option<&Bound<'py, PyAny>>,
    pose: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    certify: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let platform = inputs::gs_platform(robot)?;
    let lengths = match (inputs::given(lengths), inputs::given(pose)) {
        (Some(l), None) => read_lengths(l)?,
        (None, Some(p)) => platform.lengths(&inputs::pose(p, None)?),
        (Some(_), Some(_)) => return Err(value_error("give either lengths or pose, not both")),
        (None, None) => {
            return Err(value_error(
                "give --lengths l1,..,l6 or --pose P (or --batch FILE)",
            ));
        }
    };
    let options = GsOptions {
        certify,
        ..GsOptions::default()
    };
    let fk = py
        .detach(|| gs::solve(&platform, &lengths, &options))
        .or_value_error()?;
    let d = document(py, &fk)?;
    d.set_item("solution_arrays", solution_arrays(py, &fk)?)?;
    Ok(d)
}

/// Six leg lengths: `"l1,..,l6"` or 6 numbers, finite and positive.
fn read_lengths(obj: &Bound<'_, PyAny>) -> PyResult<[f64; 6]> {
    let values: Vec<f64> = match text(obj) {
        Some(t) => t
            .split(',')
            .map(|s| {
                let s = s.trim();
                s.parse::<f64>().map_err(|_| {
                    value_error(format!(
                        "invalid leg lengths: '{s}' is not a number in '{t}'"
                    ))
                })
            })
            .collect::<PyResult<_>>()?,
        None => obj.extract().map_err(|_| {
            type_error(
                "lengths",
                "a str 'l1,..,l6' or a sequence of 6 numbers",
                obj,
            )
        })?,
    };
    gs::check_lengths(&values).or_value_error()
}

/// The `gsfk --json` document of a solve.
fn document<'py>(py: Python<'py>, fk: &GsFk) -> PyResult<Bound<'py, PyDict>> {
    let solutions = PyList::empty(py);
    for s in &fk.solutions {
        let x = dict(py);
        x.set_item("real", s.real)?;
        x.set_item("position", s.pose.map(|p| arr1(py, &p.position_array())))?;
        x.set_item(
            "quaternion",
            s.pose.map(|p| arr1(py, &p.canonical_quaternion())),
        )?;
        x.set_item(
            "position_complex",
            s.position_complex.map(|p| complex3(py, &p)).transpose()?,
        )?;
        x.set_item("residual", json_f64(s.residual))?;
        x.set_item("certified", s.certified)?;
        solutions.append(x)?;
    }
    let d = dict(py);
    d.set_item("id", py.None())?;
    d.set_item("lengths", arr1(py, &fk.lengths))?;
    d.set_item("n_solutions", fk.solutions.len())?;
    d.set_item("n_real", fk.n_real())?;
    d.set_item("complete", fk.complete)?;
    d.set_item("singular", fk.singular.clone())?;
    d.set_item("attempts", fk.attempts)?;
    d.set_item("at_infinity", fk.at_infinity)?;
    d.set_item("solutions", solutions)?;
    Ok(d)
}

/// The solutions stacked: `real`, `position`, `quaternion`, `position_complex`, `residual`.
fn solution_arrays<'py>(py: Python<'py>, fk: &GsFk) -> PyResult<Bound<'py, PyDict>> {
    let s = &fk.solutions;
    let k = s.len();
    let nan = Complex64::new(f64::NAN, f64::NAN);
    let d = dict(py);
    d.set_item("real", array(py, k, s.iter().map(|x| x.real).collect())?)?;
    let position = s
        .iter()
        .flat_map(|x| x.pose.map_or([f64::NAN; 3], |p| p.position_array()))
        .collect();
    d.set_item("position", array(py, (k, 3), position)?)?;
    let quaternion = s
        .iter()
        .flat_map(|x| x.pose.map_or([f64::NAN; 4], |p| p.canonical_quaternion()))
        .collect();
    d.set_item("quaternion", array(py, (k, 4), quaternion)?)?;
    let complex = s
        .iter()
        .flat_map(|x| x.position_complex.map_or([nan; 3], |p| p))
        .collect();
    d.set_item("position_complex", array(py, (k, 3), complex)?)?;
    d.set_item(
        "residual",
        array(py, k, s.iter().map(|x| x.residual).collect())?,
    )?;
    Ok(d)
}
