//! `plan`: which legs to observe along a trajectory, and where to switch
//! (docs/trajectory.md); the document of `plan --json` and the planned set's margins at every
//! sample as arrays.

use crate::error::{OrValueError, type_error, value_error};
use crate::inputs::{self, text};
use crate::out::{arr1, array, dict, json_f64, pose7};
use crate::trajectory;
use legsight_solver::plan::{Plan, PlanOptions, plan_with_camera};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Which legs to observe along a trajectory, and where to switch (docs/trajectory.md).
///
/// The document of ``legsight plan --json`` and the schedule as arrays. The returned dict is
/// itself a ``plan=`` argument of ``simulate``.
///
/// Parameters
/// ----------
/// from_, to : start and goal poses.
/// via : waypoints between them, in order: one pose, or a sequence of poses (an (k, 3) or
///     (k, 7) array).
/// duration : duration of the trajectory (s).
/// sizes : leg-set sizes to consider (3 to 6), ``3``, ``"3,4"`` or ``[3, 4]``.
/// min_singularity : smallest singularity distance allowed, in (0, 1).
/// min_separation : smallest distance (m) from the actual pose to another real solution.
/// samples : sampling intervals along the trajectory.
/// phi_deg : observation cone half angle (degrees) of the accuracy figures.
/// robot : ``"deltalab"``, a robot file path or a dict of its keys.
/// camera : observe only the legs this camera sees at each instant (``"deltalab"``, a camera
///     file path or a dict of its keys); without it every leg is observable.
///
/// Returns
/// -------
/// dict with keys ``feasible``, ``reason`` (None when feasible), ``segments`` (list of
/// dicts: ``s_start``, ``s_end``, ``t_start``, ``t_end``, ``legs``,
/// ``min_singularity_distance``, ``min_separation`` (None: no other real solution),
/// ``max_position_error_m``), ``switches``, ``from``, ``to`` (7,), ``via`` (k, 7),
/// ``duration``, and ``schedule``: the planned set at every sample, ``s``, ``t`` (m,),
/// ``segment`` int (m,) (index into ``segments``), ``singularity_distance``, ``separation``
/// (inf: no other real solution), ``max_position_error_m`` (m,) (empty when infeasible).
///
/// Raises
/// ------
/// ValueError : a bad pose, waypoint, duration, size, setting, ``phi_deg``, robot or camera.
#[pyfunction]
#[pyo3(signature = (from_, to, via=None, duration=2.0, sizes=None, min_singularity=1e-2,
                    min_separation=0.02, samples=200, phi_deg=0.01, robot=None, camera=None), text_signature = "(from_, to, via=None, duration=2.0, sizes=3, min_singularity=0.01, min_separation=0.02, samples=200, phi_deg=0.01, robot='deltalab', camera=None)")]
#[allow(clippy::too_many_arguments)]
pub fn plan<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    from_: &Bound<'py, PyAny>,
    to: &Bound<'py, PyAny>,
    via: Option<&Bound<'py, PyAny>>,
    duration: f64,
    sizes: Option<&Bound<'py, PyAny>>,
    min_singularity: f64,
    min_separation: f64,
    samples: usize,
    phi_deg: f64,
    robot: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (robot, camera) = match inputs::given(camera) {
        Some(c) => {
            let (robot, camera) = inputs::robot_and_camera(robot, Some(c))?;
            (robot, Some(camera))
        }
        None => (inputs::robot(robot)?, None),
    };
    let trajectory = trajectory::trajectory(&robot, from_, via, to, duration)?;
    let options = PlanOptions {
        sizes: plan_sizes(sizes)?,
        samples,
        min_singularity,
        min_separation,
        phi: inputs::phi(phi_deg)?,
    };
    let planned = py
        .detach(|| match &camera {
            Some(c) => plan_with_camera(&robot, &trajectory, &options, c),
            None => legsight_solver::plan::plan(&robot, &trajectory, &options),
        })
        .or_value_error()?;
    let d = document(py, &planned)?;
    d.set_item("schedule", schedule(py, &planned)?)?;
    Ok(d)
}

/// Leg-set sizes as `plan --sizes` reads them: `"3,4"`, an int or a sequence of ints, each
/// 3 to 6 (repeats kept).
fn plan_sizes(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<usize>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(vec![3]);
    };
    let words: Vec<String> = if let Some(s) = text(obj) {
        s.split(',').map(str::to_string).collect()
    } else if let Ok(k) = obj.extract::<i64>() {
        vec![k.to_string()]
    } else {
        let v: Vec<i64> = obj
            .extract()
            .map_err(|_| type_error("sizes", "a str '3,4' or a sequence of ints", obj))?;
        v.iter().map(i64::to_string).collect()
    };
    words
        .iter()
        .map(|w| {
            w.trim()
                .parse::<usize>()
                .ok()
                .filter(|k| (3..=6).contains(k))
                .ok_or_else(|| value_error(format!("--sizes: '{w}' is not a leg-set size 3 to 6")))
        })
        .collect()
}

/// The `plan --json` document of a plan.
fn document<'py>(py: Python<'py>, plan: &Plan) -> PyResult<Bound<'py, PyDict>> {
    let segments = PyList::empty(py);
    for g in &plan.segments {
        let s = dict(py);
        s.set_item("s_start", g.s_start)?;
        s.set_item("s_end", g.s_end)?;
        s.set_item("t_start", g.t_start)?;
        s.set_item("t_end", g.t_end)?;
        s.set_item("legs", g.legs.one_based())?;
        s.set_item("min_singularity_distance", g.min_singularity_distance)?;
        s.set_item("min_separation", json_f64(g.min_separation))?;
        s.set_item("max_position_error_m", g.max_position_error)?;
        segments.append(s)?;
    }
    let w = plan.trajectory.waypoints();
    let via: Vec<[f64; 7]> = w[1..w.len() - 1].iter().map(pose7).collect();
    let d = dict(py);
    d.set_item("feasible", plan.feasible)?;
    d.set_item("reason", plan.reason.clone())?;
    d.set_item("segments", segments)?;
    d.set_item("switches", plan.switches)?;
    d.set_item("from", arr1(py, &pose7(&plan.trajectory.from())))?;
    d.set_item("to", arr1(py, &pose7(&plan.trajectory.to())))?;
    d.set_item("via", crate::out::rows(py, &via)?)?;
    d.set_item("duration", plan.trajectory.duration())?;
    Ok(d)
}

/// The planned set's margins at every sample: `s`, `t`, `segment`, `singularity_distance`,
/// `separation`, `max_position_error_m`.
fn schedule<'py>(py: Python<'py>, plan: &Plan) -> PyResult<Bound<'py, PyDict>> {
    let s = &plan.samples;
    let n = s.len();
    let d = dict(py);
    d.set_item("s", array(py, n, s.iter().map(|x| x.s).collect())?)?;
    d.set_item("t", array(py, n, s.iter().map(|x| x.t).collect())?)?;
    d.set_item(
        "segment",
        array(py, n, s.iter().map(|x| x.segment as i64).collect())?,
    )?;
    d.set_item(
        "singularity_distance",
        array(py, n, s.iter().map(|x| x.singularity_distance).collect())?,
    )?;
    d.set_item(
        "separation",
        array(py, n, s.iter().map(|x| x.separation).collect())?,
    )?;
    d.set_item(
        "max_position_error_m",
        array(py, n, s.iter().map(|x| x.max_position_error).collect())?,
    )?;
    Ok(d)
}
