//! `simulate`: the visual servo of the real robot under leg observation, with its time series.

use crate::error::{OrValueError, value_error};
use crate::files::{check_output, write_csv};
use crate::inputs;
use crate::out::{arr1, array, dict, json_f64};
use crate::trajectory;
use legsight_solver::Robot;
use legsight_solver::camera::EdgeNoise;
use legsight_solver::servo::{
    JointMap, PlanConflict, Sensor, SimOptions, Simulation, SimulationMode, Verdict,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Visual-servo simulation of the real robot under leg observation: to a set-point, along a
/// trajectory (``trajectory=True``) or along a plan (``plan=``), docs/trajectory.md.
///
/// The document of ``legsight simulate --json`` and the time series.
///
/// Parameters
/// ----------
/// legs : 3 to 6 observed legs (not with ``plan``, which chooses them).
/// from_, to : start and desired poses (with ``plan``: optional, must match the plan's).
/// lam : controller gain (1/s). dt : control period and integration step (s).
/// t_end : simulated duration (s). noise_deg : half angle of the leg-direction noise cone
///     (degrees). seed : seed of the noise generator.
/// joint_map : ``"base"`` (eq. 5) or ``"centre"`` (eq. 4).
/// ignore_leg_range : keep going when a leg leaves the robot's leg range.
/// record_every : record one sample every this many steps (0: first and last only).
/// csv : also write the time series as CSV here.
/// robot : ``"deltalab"``, a robot file path or a dict of its keys.
/// trajectory : track the quintic pose trajectory from ``from_`` through ``via`` to ``to``
///     instead of servoing to the set-point ``to``.
/// duration : duration (s) of the trajectory (default 2; with ``plan``: optional, must
///     match). via : waypoints of the trajectory, one pose or a sequence of poses.
/// plan : execute a plan, switching the observed legs at its instants: the dict ``plan``
///     returns or a plan file path (the JSON of ``legsight plan --json``).
/// camera : measure the directions from the noisy limbs of this camera (``"deltalab"``, a
///     camera file path or a dict of its keys) instead of the noise cone; sigma_px : its
///     edge noise (px, default 0.1); points : edge points per limb (default 50).
/// weighted : with ``camera``, weight the control law by the camera's direction covariances
///     (docs/camera.md; with three legs the law is the same).
///
/// Returns
/// -------
/// dict with keys ``legs``, ``joint_map``, ``verdict`` (``converged_to_goal``,
/// ``converged_elsewhere``, ``not_converged``, ``diverged``, ``left_leg_range``,
/// ``unobservable``), ``verdict_detail``, ``final_position`` (3,), ``final_quaternion`` (4,),
/// ``final_leg_errors`` (6,) (``e_n^T e_n``), ``final_position_error_m``,
/// ``final_orientation_error_rad``, ``t_final``, ``steps``, ``leg_range_exit`` (dict ``t``,
/// ``leg``, ``length_m``, or None), ``min_rcond``, ``weighted``, ``figures`` (empty), and
/// ``series``: ``t`` (n,), ``position`` (n, 3), ``quaternion`` (n, 4), ``leg_errors``,
/// ``joint_rates``, ``lengths`` (n, 6), ``position_error_m``, ``orientation_error_rad``
/// (n,). Along a trajectory also ``max_tracking_error_m`` and, in ``series``,
/// ``tracking_error_m``, ``tracking_orientation_error_rad`` (n,), ``segment`` int (n,) and
/// ``schedule`` (dicts ``t``, ``legs``); along a plan also ``switches`` (dicts ``t``,
/// ``from_legs``, ``to_legs``, ``rate_jump_m_s``, ``law_difference_m_s``); with ``camera``
/// also ``sigma_px``, ``points`` and ``unobservable`` (dict ``t``, ``leg``, ``reason`` when
/// the camera lost an observed leg and the run stopped, verdict ``unobservable``; else None).
///
/// Raises
/// ------
/// ValueError : a bad leg set, pose, waypoint, gain, step, duration, noise, joint map, robot,
///     plan or CSV path; a missing ``legs``, ``from_`` or ``to``; ``via`` or ``duration``
///     without ``trajectory``; ``legs`` or ``via`` with ``plan``; a bad camera or camera
///     setting, ``camera`` with ``noise_deg``, or ``weighted`` without ``camera``.
#[pyfunction]
#[pyo3(signature = (legs=None, from_=None, to=None, lam=5.0, dt=1e-3, t_end=10.0, noise_deg=0.0,
                    seed=0, joint_map="base", ignore_leg_range=false, record_every=1, csv=None,
                    robot=None, trajectory=false, duration=None, via=None, plan=None, camera=None,
                    sigma_px=None, points=None, weighted=false), text_signature = "(legs=None, from_=None, to=None, lam=5.0, dt=0.001, t_end=10.0, noise_deg=0.0, seed=0, joint_map='base', ignore_leg_range=False, record_every=1, csv=None, robot='deltalab', trajectory=False, duration=None, via=None, plan=None, camera=None, sigma_px=None, points=None, weighted=False)")]
#[allow(clippy::too_many_arguments)]
pub fn simulate<'py>(
    // One parameter per keyword, as PyO3 takes them: functions sharing keywords (robot,
    // camera, ...) have headers of the same shape.
    py: Python<'py>,
    legs: Option<&Bound<'py, PyAny>>,
    from_: Option<&Bound<'py, PyAny>>,
    to: Option<&Bound<'py, PyAny>>,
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
    trajectory: bool,
    duration: Option<f64>,
    via: Option<&Bound<'py, PyAny>>,
    plan: Option<&Bound<'py, PyAny>>,
    camera: Option<&Bound<'py, PyAny>>,
    sigma_px: Option<f64>,
    points: Option<i64>,
    weighted: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let robot_given = robot;
    let robot = inputs::robot(robot)?;
    let motion = Motion {
        legs: inputs::given(legs),
        from: inputs::given(from_),
        to: inputs::given(to),
        trajectory,
        duration,
        via: inputs::given(via),
        plan: inputs::given(plan),
    };
    let mode = motion.mode(&robot)?;
    let joint_map: JointMap = joint_map.parse().or_value_error()?;
    if !noise_deg.is_finite() {
        return Err(value_error(format!(
            "--noise-deg must be finite, got {noise_deg}"
        )));
    }
    let camera = inputs::camera_noise(robot_given, camera, sigma_px, points)?;
    if camera.is_some() && noise_deg != 0.0 {
        return Err(value_error(
            "--noise-deg and --camera are two noise models: give one of them",
        ));
    }
    if weighted && camera.is_none() {
        return Err(value_error(
            "--weighted needs --camera (the weights are the camera's direction covariances)",
        ));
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
        weighted,
        ..Default::default()
    };
    let sim = py
        .detach(|| {
            // Measured with the camera's noisy limbs, the noise cone or exactly.
            let mut sensor = Sensor::new(&robot, &options, camera.as_ref().map(|(c, n)| (c, *n)));
            mode.run(&robot, &options, &mut sensor)
        })
        .or_value_error()?;
    if let Some(path) = &csv {
        write_csv(path, |w| sim.write_csv(w))?;
    }
    let d = document(py, &sim, joint_map, mode.is_plan(), weighted)?;
    if let Some((_, noise)) = &camera {
        camera_keys(py, &d, &sim, noise)?;
    }
    d.set_item("series", series(py, &sim)?)?;
    Ok(d)
}

/// The keys `simulate --camera` adds: `sigma_px`, `points` and `unobservable` (dict `t`,
/// `leg`, `reason` of the loss of an observed leg that stopped the run, or None).
fn camera_keys(
    py: Python<'_>,
    d: &Bound<'_, PyDict>,
    sim: &Simulation,
    noise: &EdgeNoise,
) -> PyResult<()> {
    d.set_item("sigma_px", noise.sigma_px)?;
    d.set_item("points", noise.points)?;
    let unobservable = match &sim.verdict {
        Verdict::Unobservable { t, leg, reason } => {
            let x = dict(py);
            x.set_item("t", t)?;
            x.set_item("leg", leg)?;
            x.set_item("reason", reason)?;
            Some(x)
        }
        _ => None,
    };
    d.set_item("unobservable", unobservable)
}

/// The motion arguments of a `simulate` call, as given.
struct Motion<'a, 'py> {
    legs: Option<&'a Bound<'py, PyAny>>,
    from: Option<&'a Bound<'py, PyAny>>,
    to: Option<&'a Bound<'py, PyAny>>,
    trajectory: bool,
    duration: Option<f64>,
    via: Option<&'a Bound<'py, PyAny>>,
    plan: Option<&'a Bound<'py, PyAny>>,
}

/// `obj`, or the command line's refusal of a missing `flag`.
fn required<'a, 'py>(
    obj: Option<&'a Bound<'py, PyAny>>,
    flag: &str,
) -> PyResult<&'a Bound<'py, PyAny>> {
    obj.ok_or_else(|| value_error(format!("{flag} is required (or --plan FILE)")))
}

impl Motion<'_, '_> {
    /// The motion asked for, checked as the command line checks its flags.
    fn mode(&self, robot: &Robot) -> PyResult<SimulationMode> {
        if let Some(plan) = self.plan {
            return self.plan_mode(robot, plan);
        }
        let legs = inputs::legs(required(self.legs, "--legs")?)?;
        let (from, to) = (required(self.from, "--from")?, required(self.to, "--to")?);
        if !self.trajectory {
            if self.via.is_some() || self.duration.is_some() {
                return Err(value_error("--via and --duration need --trajectory"));
            }
            return Ok(SimulationMode::SetPoint {
                legs,
                from: inputs::pose(from, Some("--from"))?,
                to: inputs::pose(to, Some("--to"))?,
            });
        }
        let duration = self.duration.unwrap_or(2.0);
        let trajectory = trajectory::trajectory(robot, from, self.via, to, duration)?;
        Ok(SimulationMode::Schedule {
            trajectory,
            schedule: vec![(0.0, legs)],
            plan: false,
        })
    }

    /// The plan's motion, with the arguments given beside it checked against it.
    fn plan_mode(&self, robot: &Robot, plan: &Bound<'_, PyAny>) -> PyResult<SimulationMode> {
        PlanConflict::refuse_choices(self.legs.is_some(), self.via.is_some()).or_value_error()?;
        let (trajectory, schedule) = trajectory::plan_schedule(robot, plan)?;
        let pose = |given: Option<&Bound<'_, PyAny>>, flag| {
            given.map(|obj| inputs::pose(obj, Some(flag))).transpose()
        };
        let (from, to) = (pose(self.from, "--from")?, pose(self.to, "--to")?);
        SimulationMode::from_plan(
            trajectory,
            schedule,
            from.as_ref(),
            to.as_ref(),
            self.duration,
        )
        .or_value_error()
    }
}

/// The `simulate --json` document (`figures` empty: figures are drawn with matplotlib here).
fn document<'py>(
    py: Python<'py>,
    sim: &Simulation,
    joint_map: JointMap,
    is_plan: bool,
    weighted: bool,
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
    d.set_item("weighted", weighted)?;
    d.set_item("figures", Vec::<String>::new())?;
    if let Some(e) = sim.max_tracking_error {
        d.set_item("max_tracking_error_m", e)?;
    }
    if is_plan {
        let switches = PyList::empty(py);
        for e in &sim.switches {
            let x = dict(py);
            x.set_item("t", e.t)?;
            x.set_item("from_legs", e.from.one_based())?;
            x.set_item("to_legs", e.to.one_based())?;
            x.set_item("rate_jump_m_s", e.rate_jump)?;
            x.set_item("law_difference_m_s", e.law_difference)?;
            switches.append(x)?;
        }
        d.set_item("switches", switches)?;
    }
    Ok(d)
}

/// The recorded samples as arrays (the columns of the CSV time series): `t` (n,),
/// `position` (n, 3), `quaternion` (n, 4) (`w >= 0`), `leg_errors` (n, 6) (`e_n^T e_n`, all six
/// legs), `joint_rates` (n, 6), `lengths` (n, 6), `position_error_m` and
/// `orientation_error_rad` (n,); along a trajectory also `tracking_error_m` and
/// `tracking_orientation_error_rad` (n,) (to the desired pose at `t`), `segment` (n,) (index
/// into `schedule`) and `schedule` (dicts `t`, `legs`: the legs observed from `t` on).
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
    if sim.max_tracking_error.is_some() {
        d.set_item(
            "tracking_error_m",
            array(py, n, s.iter().map(|x| x.tracking_error).collect())?,
        )?;
        d.set_item(
            "tracking_orientation_error_rad",
            array(
                py,
                n,
                s.iter().map(|x| x.tracking_orientation_error).collect(),
            )?,
        )?;
        d.set_item(
            "segment",
            array(py, n, s.iter().map(|x| x.segment as i64).collect())?,
        )?;
        let schedule = PyList::empty(py);
        for (t, legs) in &sim.schedule {
            let x = dict(py);
            x.set_item("t", t)?;
            x.set_item("legs", legs.one_based())?;
            schedule.append(x)?;
        }
        d.set_item("schedule", schedule)?;
    }
    Ok(d)
}
