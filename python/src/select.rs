//! `select`: which legs to observe for a motion (the paper's Section IV.B).

use crate::error::OrValueError;
use crate::inputs;
use crate::out::{arr1, dict, json_f64, pose7};
use legsight_solver::select::{CameraSelect, SelectOptions, SetReport, select_with_camera};
use legsight_solver::servo::SimOptions;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Leg-set selection for a motion (the paper's Section IV.B).
///
/// The document of ``legsight select --json``: every leg set of the sizes ``sizes``, feasible
/// sets first, best accuracy first. ``feasible`` is the assembly-mode test along ``path``
/// alone; leg range and singularity margin are reported beside it.
///
/// Parameters
/// ----------
/// from_, to : start and desired poses.
/// sizes : leg-set sizes to consider (3 to 6), ``3``, ``"3,4"`` or ``[3, 6]``.
/// path : ``"servo"`` or ``"pose-line"``, the path of the assembly-mode test; ``lam`` is the
///     gain of the servo path and of the simulations.
/// phi_deg : observation cone half angle (degrees) for the accuracy at the goal.
/// simulate : confirm every set by a 10 s simulation at 1 kHz (leg range reported, not
///     stopping the run).
/// robot : ``"deltalab"``, a robot file path or a dict of its keys.
/// camera : rank by the accuracy at the goal through this camera (``"deltalab"``, a camera
///     file path or a dict of its keys); a set whose leg the camera loses along the path is
///     not feasible. sigma_px, points, k_sigma : its error model, as in ``accuracy``.
///
/// Returns
/// -------
/// dict with keys ``from``, ``to`` (7,) ``[x, y, z, qw, qx, qy, qz]``, ``path``, ``sets``
/// (list of dicts: ``legs``, ``feasible``, ``reason``, ``goal_max_position_error_m``,
/// ``goal_max_orientation_error_rad``, ``min_singularity_distance``,
/// ``within_leg_range``, ``simulated`` (None unless ``simulate``), ``n_real_start``,
/// ``n_real_goal``, ``start_branch_end_pose`` (7,) or None; with ``camera`` also the camera
/// keys of ``accuracy`` at the goal and ``lost_leg``: dict ``leg``, ``s``, ``pose`` (7,) of
/// the first place along the path where an observed leg is lost, or None).
///
/// Raises
/// ------
/// ValueError : a bad pose, size, path, ``lam``, ``phi_deg``, robot, camera or camera
///     setting.
#[pyfunction]
#[pyo3(signature = (from_, to, sizes=None, path="servo", lam=5.0, phi_deg=0.01, simulate=false,
                    robot=None, camera=None, sigma_px=None, points=None, k_sigma=None), text_signature = "(from_, to, sizes=3, path='servo', lam=5.0, phi_deg=0.01, simulate=False, robot='deltalab', camera=None, sigma_px=None, points=None, k_sigma=None)")]
#[allow(clippy::too_many_arguments)]
pub fn select<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    from_: &Bound<'py, PyAny>,
    to: &Bound<'py, PyAny>,
    sizes: Option<&Bound<'py, PyAny>>,
    path: &str,
    lam: f64,
    phi_deg: f64,
    simulate: bool,
    robot: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
    k_sigma: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot_given = robot;
    let robot = inputs::robot(robot)?;
    let from = inputs::pose(from_, Some("--from"))?;
    let to = inputs::pose(to, Some("--to"))?;
    let options = SelectOptions {
        sizes: match sizes.filter(|s| !s.is_none()) {
            Some(s) => inputs::sizes(s)?,
            None => vec![3],
        },
        path: inputs::path(path, lam)?,
        phi: inputs::phi(phi_deg)?,
        simulate: simulate.then(|| SimOptions {
            lambda: lam,
            ignore_leg_range: true,
            ..SimOptions::default()
        }),
    };
    let camera = inputs::camera_model(robot_given, camera, sigma_px, points, k_sigma)?
        .map(|(camera, model)| CameraSelect { camera, model });
    let reports = py
        .detach(|| select_with_camera(&robot, &from, &to, &options, camera.as_ref()))
        .or_value_error()?;
    let points = camera.as_ref().map_or(0, |c| c.model.noise().points);
    let sets = PyList::empty(py);
    for r in &reports {
        sets.append(set_document(py, r, points)?)?;
    }
    let d = dict(py);
    d.set_item("from", arr1(py, &pose7(&from)))?;
    d.set_item("to", arr1(py, &pose7(&to)))?;
    d.set_item("path", path)?;
    d.set_item("sets", sets)?;
    Ok(d)
}

/// One set of the `select --json` document.
fn set_document<'py>(
    py: Python<'py>,
    r: &SetReport,
    points: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = dict(py);
    d.set_item("legs", r.legs.one_based())?;
    d.set_item("feasible", r.feasible)?;
    d.set_item("reason", r.reason.clone())?;
    let errors = r.ranking_errors();
    d.set_item(
        "goal_max_position_error_m",
        errors.and_then(|e| json_f64(e.0)),
    )?;
    d.set_item(
        "goal_max_orientation_error_rad",
        errors.and_then(|e| json_f64(e.1)),
    )?;
    d.set_item(
        "min_singularity_distance",
        json_f64(r.min_singularity_distance),
    )?;
    d.set_item("within_leg_range", r.within_leg_range)?;
    let simulated = match &r.simulated {
        Some(s) => {
            let x = dict(py);
            x.set_item("verdict", s.verdict.name())?;
            x.set_item("converged_to_goal", s.converged_to_goal)?;
            x.set_item("final_position_error_m", json_f64(s.final_position_error))?;
            x.set_item(
                "final_orientation_error_rad",
                json_f64(s.final_orientation_error),
            )?;
            x.set_item("agrees_with_feasibility", s.agrees)?;
            Some(x)
        }
        None => None,
    };
    d.set_item("simulated", simulated)?;
    d.set_item("n_real_start", r.n_real.0)?;
    d.set_item("n_real_goal", r.n_real.1)?;
    d.set_item(
        "start_branch_end_pose",
        r.end_pose.as_ref().map(|p| arr1(py, &pose7(p))),
    )?;
    if let Some(c) = &r.camera {
        if let Some(goal) = &c.goal {
            crate::accuracy::camera_keys(py, &d, goal, points)?;
        }
        let lost = match &c.lost {
            Some(l) => {
                let x = dict(py);
                x.set_item("leg", l.leg + 1)?;
                x.set_item("s", l.s)?;
                x.set_item("pose", arr1(py, &pose7(&l.pose)))?;
                Some(x)
            }
            None => None,
        };
        d.set_item("lost_leg", lost)?;
    }
    Ok(d)
}
