//! `simulate`: the visual servo of the real robot under leg observation, with its time series.

use crate::error::{OrValueError, value_error};
use crate::files::{check_output, write_csv};
use crate::inputs;
use crate::out::{arr1, array, dict, json_f64};
use legsight_solver::servo::{self, JointMap, SimOptions, Simulation};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Visual-servo simulation of the real robot under leg observation.
///
/// The document of ``legsight simulate --json`` and the time series.
///
/// Parameters
/// ----------
/// legs : 3 to 6 observed legs.
/// from_, to : start and desired poses.
/// lam : controller gain (1/s). dt : control period and integration step (s).
/// t_end : simulated duration (s). noise_deg : half angle of the leg-direction noise cone
///     (degrees). seed : seed of the noise generator.
/// joint_map : ``"base"`` (eq. 5) or ``"centre"`` (eq. 4).
/// ignore_leg_range : keep going when a leg leaves the robot's leg range.
/// record_every : record one sample every this many steps (0: first and last only).
/// csv : also write the time series as CSV here.
///
/// Returns
/// -------
/// dict with keys ``legs``, ``joint_map``, ``verdict`` (``converged_to_goal``,
/// ``converged_elsewhere``, ``not_converged``, ``diverged``, ``left_leg_range``),
/// ``verdict_detail``, ``final_position`` (3,), ``final_quaternion`` (4,),
/// ``final_leg_errors`` (6,) (``e_n^T e_n``), ``final_position_error_m``,
/// ``final_orientation_error_rad``, ``t_final``, ``steps``, ``leg_range_exit`` (dict ``t``,
/// ``leg``, ``length_m``, or None), ``min_rcond``, ``figures`` (empty), and ``series``:
/// ``t`` (n,), ``position`` (n, 3), ``quaternion`` (n, 4), ``leg_errors``,
/// ``joint_rates``, ``lengths`` (n, 6), ``position_error_m``, ``orientation_error_rad``
/// (n,).
///
/// Raises
/// ------
/// ValueError : a bad leg set, pose, gain, step, duration, noise, joint map, robot or CSV
///     path.
#[pyfunction]
#[pyo3(signature = (legs, from_, to, lam=5.0, dt=1e-3, t_end=10.0, noise_deg=0.0, seed=0,
                    joint_map="base", ignore_leg_range=false, record_every=1, csv=None,
                    robot=None), text_signature = "(legs, from_, to, lam=5.0, dt=0.001, t_end=10.0, noise_deg=0.0, seed=0, joint_map='base', ignore_leg_range=False, record_every=1, csv=None, robot='deltalab')")]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    py: Python<'py>,
    legs: &Bound<'py, PyAny>,
    from_: &Bound<'py, PyAny>,
    to: &Bound<'py, PyAny>,
    lam: f64,
    dt: f64,
    t_end: f64,
    noise_deg: f64,
    seed: u64,
    joint_map: &str,
    ignore_leg_range: bool,
    record_every: usize,
    csv: Option<std::path::PathBuf>,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = inputs::robot(robot)?;
    let legs = inputs::legs(legs)?;
    let from = inputs::pose(from_, Some("--from"))?;
    let to = inputs::pose(to, Some("--to"))?;
    let joint_map: JointMap = joint_map.parse().or_value_error()?;
    if !noise_deg.is_finite() {
        return Err(value_error(format!(
            "--noise-deg must be finite, got {noise_deg}"
        )));
    }
    if let Some(path) = &csv {
        check_output(path)?;
    }
    let options = SimOptions {
        lambda: lam,
        dt,
        t_end,
        noise: noise_deg.to_radians(),
        seed,
        joint_map,
        ignore_leg_range,
        record_every,
        ..Default::default()
    };
    let sim = py
        .detach(|| servo::simulate(&robot, &legs, &from, &to, &options))
        .or_value_error()?;
    if let Some(path) = &csv {
        write_csv(path, |w| sim.write_csv(w))?;
    }
    let d = document(py, &sim, joint_map)?;
    d.set_item("series", series(py, &sim)?)?;
    Ok(d)
}

/// The `simulate --json` document (`figures` empty: figures are drawn with matplotlib here).
fn document<'py>(
    py: Python<'py>,
    sim: &Simulation,
    joint_map: JointMap,
) -> PyResult<Bound<'py, PyDict>> {
    let detail = sim.verdict_detail();
    let end = sim.final_pose();
    let d = dict(py);
    d.set_item("legs", sim.legs.one_based())?;
    d.set_item(
        "joint_map",
        match joint_map {
            JointMap::Base => "base",
            JointMap::Centre => "centre",
        },
    )?;
    d.set_item("verdict", sim.verdict.name())?;
    d.set_item("verdict_detail", detail)?;
    d.set_item("final_position", arr1(py, &end.position_array()))?;
    d.set_item("final_quaternion", arr1(py, &end.canonical_quaternion()))?;
    d.set_item("final_leg_errors", arr1(py, &sim.last.leg_errors))?;
    d.set_item("final_position_error_m", json_f64(sim.last.position_error))?;
    d.set_item(
        "final_orientation_error_rad",
        json_f64(sim.last.orientation_error),
    )?;
    d.set_item("t_final", json_f64(sim.last.t))?;
    d.set_item("steps", sim.steps)?;
    let exit = match sim.leg_range_exit {
        Some(e) => {
            let x = dict(py);
            x.set_item("t", e.t)?;
            x.set_item("leg", e.leg)?;
            x.set_item("length_m", e.length)?;
            Some(x)
        }
        None => None,
    };
    d.set_item("leg_range_exit", exit)?;
    d.set_item("min_rcond", json_f64(sim.min_rcond))?;
    d.set_item("figures", Vec::<String>::new())?;
    Ok(d)
}

/// The recorded samples as arrays (the columns of the CSV time series): `t` (n,),
/// `position` (n, 3), `quaternion` (n, 4) (`w >= 0`), `leg_errors` (n, 6) (`e_n^T e_n`, all six
/// legs), `joint_rates` (n, 6), `lengths` (n, 6), `position_error_m` and
/// `orientation_error_rad` (n,).
fn series<'py>(py: Python<'py>, sim: &Simulation) -> PyResult<Bound<'py, PyDict>> {
    let s = &sim.samples;
    let n = s.len();
    let d = dict(py);
    d.set_item("t", array(py, n, s.iter().map(|x| x.t).collect())?)?;
    d.set_item(
        "position",
        array(
            py,
            (n, 3),
            s.iter().flat_map(|x| x.pose.position_array()).collect(),
        )?,
    )?;
    d.set_item(
        "quaternion",
        array(
            py,
            (n, 4),
            s.iter()
                .flat_map(|x| x.pose.canonical_quaternion())
                .collect(),
        )?,
    )?;
    d.set_item(
        "leg_errors",
        array(py, (n, 6), s.iter().flat_map(|x| x.leg_errors).collect())?,
    )?;
    d.set_item(
        "joint_rates",
        array(py, (n, 6), s.iter().flat_map(|x| x.joint_rates).collect())?,
    )?;
    d.set_item(
        "lengths",
        array(py, (n, 6), s.iter().flat_map(|x| x.lengths).collect())?,
    )?;
    d.set_item(
        "position_error_m",
        array(py, n, s.iter().map(|x| x.position_error).collect())?,
    )?;
    d.set_item(
        "orientation_error_rad",
        array(py, n, s.iter().map(|x| x.orientation_error).collect())?,
    )?;
    Ok(d)
}
