//! `track`: the 8 hidden-robot assembly modes followed along a motion.

use crate::error::OrValueError;
use crate::inputs;
use crate::out::{array, complex3, dict};
use legsight_solver::track::{CollisionKind, Destination, Track, TrackOptions, predict_motion};
use num_complex::Complex64;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn kind_name(k: CollisionKind) -> &'static str {
    match k {
        CollisionKind::RealToComplex => "real_to_complex",
        CollisionKind::ComplexToReal => "complex_to_real",
        CollisionKind::Crossing => "crossing",
    }
}

/// The 8 assembly modes of the hidden robot followed along a motion (continuation).
///
/// The document of ``legsight track --json`` and the branches as arrays.
///
/// Parameters
/// ----------
/// legs : three observed legs.
/// from_, to : start and desired poses.
/// path : ``"servo"`` (the path of the ideal controller, gain ``lam`` in 1/s) or
///     ``"pose-line"`` (the straight pose line).
///
/// Returns
/// -------
/// dict with keys ``legs``, ``path``, ``branches`` (list of dicts: ``start``, ``end``
/// (3, 2) ``[re, im]`` or None, ``end_index``, ``start_real``, ``stayed_real``,
/// ``end_real``, ``collision_s``, ``lost_s``), ``start_branch``,
/// ``start_branch_end_position``, ``start_branch_end_quaternion`` (None unless that branch
/// ended real), ``reaches_goal``, ``destination`` (``goal``, ``other_assembly_mode`` or
/// ``singularity``), ``start_branch_collision_s``, ``start_branch_collision_time``,
/// ``collisions``, ``agrees_with_end_solve``, ``steps``, ``rejected_steps``, and
/// ``branch_arrays``: ``start``, ``end`` complex (nb, 3) (NaN where lost), ``end_index``
/// int (nb,) (-1 where lost), ``collision_s``, ``lost_s`` (nb,) (NaN where none),
/// ``start_real``, ``stayed_real``, ``end_real`` bool (nb,).
///
/// Raises
/// ------
/// ValueError : a bad leg set (not three legs), pose, path, ``lam`` or robot, or a motion
///     that cannot be followed.
#[pyfunction]
#[pyo3(signature = (legs, from_, to, path="servo", lam=5.0, robot=None), text_signature = "(legs, from_, to, path='servo', lam=5.0, robot='deltalab')")]
pub fn track<'py>(
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    from_: &Bound<'py, PyAny>,
    to: &Bound<'py, PyAny>,
    path: &str,
    lam: f64,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = inputs::robot(robot)?;
    let triple = inputs::triple(legs, |n| {
        format!("track needs exactly 3 legs (a hidden 3-UPS robot), got {n}")
    })?;
    let from = inputs::pose(from_, Some("--from"))?;
    let to = inputs::pose(to, Some("--to"))?;
    let kind = inputs::path(path, lam)?;
    let p = py
        .detach(|| predict_motion(&robot, triple, &from, &to, kind, &TrackOptions::default()))
        .or_value_error()?;
    let tr = &p.track;
    let branches = PyList::empty(py);
    for b in &tr.branches {
        let d = dict(py);
        d.set_item("start", complex3(py, &b.start)?)?;
        d.set_item("end", b.end.as_ref().map(|e| complex3(py, e)).transpose()?)?;
        d.set_item("end_index", b.end_index)?;
        d.set_item("start_real", b.start_real)?;
        d.set_item("stayed_real", b.stayed_real)?;
        d.set_item("end_real", b.end_real)?;
        d.set_item("collision_s", b.collision_s)?;
        d.set_item("lost_s", b.lost_s)?;
        branches.append(d)?;
    }
    let collisions = PyList::empty(py);
    for c in &tr.collisions {
        let d = dict(py);
        d.set_item("s", c.s)?;
        d.set_item("branches", c.branches.to_vec())?;
        d.set_item("kind", kind_name(c.kind))?;
        collisions.append(d)?;
    }
    let d = dict(py);
    d.set_item("legs", tr.legs.one_based().to_vec())?;
    d.set_item("path", path)?;
    d.set_item("branches", branches)?;
    d.set_item("start_branch", p.start_branch)?;
    d.set_item(
        "start_branch_end_position",
        p.end_pose
            .map(|q| crate::out::arr1(py, &q.position_array())),
    )?;
    d.set_item(
        "start_branch_end_quaternion",
        p.end_pose
            .map(|q| crate::out::arr1(py, &q.canonical_quaternion())),
    )?;
    d.set_item("reaches_goal", p.reaches_goal)?;
    d.set_item(
        "destination",
        match p.destination {
            Destination::Goal => "goal",
            Destination::OtherAssemblyMode { .. } => "other_assembly_mode",
            Destination::Singularity { .. } => "singularity",
        },
    )?;
    d.set_item(
        "start_branch_collision_s",
        tr.branches[p.start_branch].collision_s,
    )?;
    d.set_item("start_branch_collision_time", p.collision_time)?;
    d.set_item("collisions", collisions)?;
    d.set_item("agrees_with_end_solve", tr.agrees_with_end_solve())?;
    d.set_item("steps", tr.steps)?;
    d.set_item("rejected_steps", tr.rejected_steps)?;
    d.set_item("branch_arrays", branch_arrays(py, tr)?)?;
    Ok(d)
}

/// The branches as arrays, one row per branch: `start` and `end` complex (nb, 3) (`end` NaN
/// where the branch was lost), `end_index` (-1 where lost), `collision_s` and `lost_s` (NaN
/// where none), `start_real`, `stayed_real`, `end_real`.
fn branch_arrays<'py>(py: Python<'py>, tr: &Track) -> PyResult<Bound<'py, PyDict>> {
    let nb = tr.branches.len();
    let nan = Complex64::new(f64::NAN, f64::NAN);
    let b = &tr.branches;
    let d = dict(py);
    d.set_item(
        "start",
        array(py, (nb, 3), b.iter().flat_map(|b| b.start).collect())?,
    )?;
    d.set_item(
        "end",
        array(
            py,
            (nb, 3),
            b.iter().flat_map(|b| b.end.unwrap_or([nan; 3])).collect(),
        )?,
    )?;
    let index = |v: Option<usize>| v.map_or(-1, |i| i as i64);
    d.set_item(
        "end_index",
        array(py, nb, b.iter().map(|b| index(b.end_index)).collect())?,
    )?;
    let or_nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    d.set_item(
        "collision_s",
        array(py, nb, b.iter().map(|b| or_nan(b.collision_s)).collect())?,
    )?;
    d.set_item(
        "lost_s",
        array(py, nb, b.iter().map(|b| or_nan(b.lost_s)).collect())?,
    )?;
    d.set_item(
        "start_real",
        array(py, nb, b.iter().map(|b| b.start_real).collect())?,
    )?;
    d.set_item(
        "stayed_real",
        array(py, nb, b.iter().map(|b| b.stayed_real).collect())?,
    )?;
    d.set_item(
        "end_real",
        array(py, nb, b.iter().map(|b| b.end_real).collect())?,
    )?;
    Ok(d)
}
