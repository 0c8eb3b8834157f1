//! `fk`: the hidden-robot forward geometry of one observation, the document of `fk --json`.

use crate::error::{OrValueError, value_error};
use crate::inputs;
use crate::out::{arr1, complex3, dict, json_f64};
use legsight_solver::hidden::{self, CertifiedFk, HiddenFk};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// What an `fk` call observes.
enum Observation {
    Pose(legsight_solver::Pose),
    Directions([nalgebra::Vector3<f64>; 3]),
}

/// The three-leg refusal of `fk`.
pub fn three_legs(n: usize) -> String {
    format!("fk needs exactly 3 legs for a hidden 3-UPS robot, got {n}")
}

/// All assembly modes of the hidden 3-UPS robot of three observed legs (eq. 14).
///
/// The document of ``legsight fk --json``.
///
/// Parameters
/// ----------
/// legs : three 1-based legs, ``"1,2,4"`` or ``[1, 2, 4]``.
/// pose : the pose at which the legs are observed, ``"x,y,z[,qw,qx,qy,qz]"`` or 3 or 7
///     numbers (m, unit quaternion scalar first).
/// directions : instead of ``pose``: the three observed unit directions, one row per leg in
///     the order of ``legs``, ``"ux,uy,uz;ux,uy,uz;ux,uy,uz"`` or a (3, 3) array.
/// robot : ``"deltalab"``, a robot file path (TOML or JSON) or a dict of its keys.
/// certify : prove each solution with an interval (Krawczyk) certificate and the solution
///     set complete.
///
/// Returns
/// -------
/// dict with keys ``id`` (None), ``legs``, ``n_real``, ``complete`` (None unless certified),
/// ``solutions`` (list of dicts: ``t`` (3, 2) ``[re, im]`` of the leg-length unknowns,
/// ``real``, ``physical``, ``position`` (3,) or None, ``quaternion`` (4,) ``w >= 0`` or None,
/// ``residual``, ``certified``, ``rcond``), ``at_infinity``, ``clustered``.
///
/// Raises
/// ------
/// ValueError : an unknown or repeated leg, not three legs, a bad pose or direction, a bad
///     robot, or neither or both of ``pose`` and ``directions``.
#[pyfunction]
#[pyo3(signature = (legs, pose=None, directions=None, robot=None, certify=false), text_signature = "(legs, pose=None, directions=None, robot='deltalab', certify=False)")]
pub fn fk<'py>(
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    pose: Option<&Bound<'py, PyAny>>,
    directions: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    certify: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = inputs::robot(robot)?;
    let triple = inputs::triple(legs, three_legs)?;
    let given = |o: Option<&Bound<'py, PyAny>>| o.filter(|v| !v.is_none()).cloned();
    let observation = match (given(pose), given(directions)) {
        (Some(p), None) => Observation::Pose(inputs::pose(&p, None)?),
        (None, Some(d)) => Observation::Directions(inputs::directions(&d)?),
        (Some(_), Some(_)) => return Err(value_error("give either pose or directions, not both")),
        (None, None) => return Err(value_error("give one of --pose, --directions and --limbs")),
    };
    let (solved, cert) = py
        .detach(|| {
            let solved = match &observation {
                Observation::Pose(p) => hidden::solve_at_pose(&robot, triple, p),
                Observation::Directions(d) => hidden::solve(&robot, triple, d),
            }?;
            let cert = certify.then(|| hidden::certify(&solved));
            Ok::<_, legsight_solver::SolverError>((solved, cert))
        })
        .or_value_error()?;
    document(py, &solved, cert.as_ref())
}

/// The `fk --json` document of a solve: `id` (None), `legs`, `n_real`, `complete`,
/// `solutions`, `at_infinity`, `clustered`.
pub fn document<'py>(
    py: Python<'py>,
    fk: &HiddenFk,
    cert: Option<&CertifiedFk>,
) -> PyResult<Bound<'py, PyDict>> {
    let flags = cert.map(|c| c.certified_flags());
    let solutions = PyList::empty(py);
    for (i, s) in fk.solutions.iter().enumerate() {
        let d = dict(py);
        d.set_item("t", complex3(py, &s.t)?)?;
        d.set_item("real", s.real)?;
        d.set_item("physical", s.physical)?;
        d.set_item("position", s.pose.map(|p| arr1(py, &p.position_array())))?;
        d.set_item(
            "quaternion",
            s.pose.map(|p| arr1(py, &p.canonical_quaternion())),
        )?;
        d.set_item("residual", json_f64(s.residual))?;
        d.set_item("certified", flags.as_ref().map(|f| f[i]))?;
        d.set_item("rcond", json_f64(s.rcond))?;
        solutions.append(d)?;
    }
    let d = dict(py);
    d.set_item("id", py.None())?;
    d.set_item("legs", fk.legs.one_based().to_vec())?;
    d.set_item("n_real", fk.n_real())?;
    let complete = if fk.degenerate.is_some() {
        Some(false)
    } else {
        cert.map(|c| c.complete)
    };
    d.set_item("complete", complete)?;
    d.set_item("solutions", solutions)?;
    d.set_item("at_infinity", fk.at_infinity)?;
    d.set_item("clustered", fk.clustered)?;
    d.set_item("degenerate", fk.degenerate.clone())?;
    Ok(d)
}
