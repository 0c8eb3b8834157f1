//! `fk`: the hidden-robot forward geometry of one observation, the document of `fk --json`.

use crate::error::{OrValueError, value_error};
use crate::inputs;
use crate::out::{arr1, complex3, dict, json_f64};
use legsight_solver::camera::Camera;
use legsight_solver::hidden::{self, CertifiedFk, HiddenFk};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// What an `fk` call observes.
enum Observation {
    Pose(legsight_solver::Pose),
    Directions([nalgebra::Vector3<f64>; 3]),
    /// The limbs and the camera that rebuilds them.
    Limbs([[[f64; 3]; 2]; 3], Camera),
    /// The noiseless limbs of the camera at the pose.
    PoseThroughCamera(legsight_solver::Pose, Camera),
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
/// limbs : instead of ``pose`` or ``directions``: the observed limbs, the two pixel lines
///     ``a u + b v + c = 0`` of each leg (any scale and sign) in the order of ``legs``,
///     ``"a,b,c;a,b,c|a,b,c;a,b,c|a,b,c;a,b,c"`` or a (3, 2, 3) array, rebuilt into
///     directions by the camera (docs/camera.md).
/// camera : ``"deltalab"``, a camera file path or a dict of its keys: rebuilds ``limbs``;
///     with ``pose``, the legs are observed through it (its noiseless limbs at the pose,
///     rebuilt). Default for ``limbs``: the camera table of the robot file, else the DeltaLab
///     camera for the DeltaLab robot.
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
/// ValueError : an unknown or repeated leg, not three legs, a bad pose, direction, limb line,
///     camera or robot, ``camera`` with ``directions``, or not exactly one of ``pose``,
///     ``directions`` and ``limbs``.
#[pyfunction]
#[pyo3(signature = (legs, pose=None, directions=None, robot=None, certify=false, limbs=None, camera=None), text_signature = "(legs, pose=None, directions=None, robot='deltalab', certify=False, limbs=None, camera=None)")]
#[allow(clippy::too_many_arguments)]
pub fn fk<'py>(
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    pose: Option<&Bound<'py, PyAny>>,
    directions: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
    certify: bool,
    limbs: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot_given = robot;
    let robot = inputs::robot(robot)?;
    let triple = inputs::triple(legs, three_legs)?;
    let observation = observation(pose, directions, limbs, camera, robot_given)?;
    let (solved, cert) = py
        .detach(|| {
            let solved = match &observation {
                Observation::Pose(p) => hidden::solve_at_pose(&robot, triple, p),
                Observation::Directions(d) => hidden::solve(&robot, triple, d),
                Observation::Limbs(l, c) => c.solve_from_limbs(&robot, triple, l),
                Observation::PoseThroughCamera(p, c) => c.scene(&robot, p).and_then(|scene| {
                    let mut limbs = [[[0.0; 3]; 2]; 3];
                    for (m, &l) in triple.0.iter().enumerate() {
                        limbs[m] = scene.pixel_lines(l)?.map(|x| x.to_array());
                    }
                    c.solve_from_limbs(&robot, triple, &limbs)
                }),
            }?;
            let cert = certify.then(|| hidden::certify(&solved));
            Ok::<_, legsight_solver::SolverError>((solved, cert))
        })
        .or_value_error()?;
    document(py, &solved, cert.as_ref())
}

/// The one observation among `pose`, `directions` and `limbs`, read, with the camera of
/// `camera` and `robot` where it is needed (`limbs`, or `pose` with `camera`).
fn observation<'py>(
    pose: Option<&Bound<'py, PyAny>>,
    directions: Option<&Bound<'py, PyAny>>,
    limbs: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Observation> {
    let given = |o: Option<&Bound<'py, PyAny>>| o.filter(|v| !v.is_none()).cloned();
    let camera = given(camera);
    if camera.is_some() && given(directions).is_some() {
        return Err(value_error(
            "--camera rebuilds --limbs; --directions are leg directions already (drop --camera)",
        ));
    }
    let read_camera = || inputs::robot_and_camera(robot, camera.as_ref()).map(|(_, c)| c);
    match (given(pose), given(directions), given(limbs)) {
        (Some(p), None, None) => {
            let pose = inputs::pose(&p, None)?;
            Ok(match camera {
                Some(_) => Observation::PoseThroughCamera(pose, read_camera()?),
                None => Observation::Pose(pose),
            })
        }
        (None, Some(d), None) => Ok(Observation::Directions(inputs::directions(&d)?)),
        (None, None, Some(l)) => Ok(Observation::Limbs(inputs::limbs(&l)?, read_camera()?)),
        (None, None, None) => Err(value_error("give one of --pose, --directions and --limbs")),
        (p, d, _) => Err(value_error(match (p.is_some(), d.is_some()) {
            (true, true) => "give either pose or directions, not both",
            (true, false) => "give either pose or limbs, not both",
            _ => "give either directions or limbs, not both",
        })),
    }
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
