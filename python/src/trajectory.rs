//! Trajectory arguments (docs/trajectory.md): `from_`, `via`, `to` and `duration` to the
//! quintic pose trajectory, and a plan (a file path or the dict `plan` returns) to its
//! trajectory and schedule. Refusals carry the command line's messages.

use crate::error::{OrValueError, type_error, value_error};
use crate::inputs::{self, text};
use crate::pyjson;
use legsight_solver::plan::PlanDocument;
use legsight_solver::trajectory::Trajectory;
use legsight_solver::{LegSet, Pose, Robot};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;

/// A pose as the command line would have been given it: the text, or the numbers joined by
/// commas.
fn pose_text(obj: &Bound<'_, PyAny>, flag: &str) -> PyResult<String> {
    if let Some(s) = text(obj) {
        return Ok(s);
    }
    let v: Vec<f64> = obj.extract().map_err(|_| {
        type_error(
            flag,
            "a str 'x,y,z[,qw,qx,qy,qz]' or a sequence of 3 or 7 numbers",
            obj,
        )
    })?;
    Ok(v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(","))
}

/// The via points: `None` (none), one pose (`str`), or a sequence of poses (each a `str` or
/// 3 or 7 numbers; an (k, 3) or (k, 7) array), in order.
pub fn via(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Pose>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Vec::new());
    };
    let items: Vec<Bound<'_, PyAny>> = if text(obj).is_some() {
        vec![obj.clone()]
    } else {
        obj.try_iter()
            .map_err(|_| type_error("via", "a pose or a sequence of poses", obj))?
            .collect::<PyResult<_>>()?
    };
    items
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let t = pose_text(v, "via")?;
            Pose::parse(&t).context(&format!("--via {} ('{t}')", k + 1))
        })
        .collect()
}

/// The quintic trajectory from `from_` through `via` to `to` in `duration` seconds.
pub fn trajectory(
    robot: &Robot,
    from_: &Bound<'_, PyAny>,
    via_points: Option<&Bound<'_, PyAny>>,
    to: &Bound<'_, PyAny>,
    duration: f64,
) -> PyResult<Trajectory> {
    let from = inputs::pose(from_, Some("--from"))?;
    let to = inputs::pose(to, Some("--to"))?;
    let via = via(via_points)?;
    if !(duration.is_finite() && duration > 0.0) {
        return Err(value_error(format!(
            "--duration must be finite and positive, got {duration}"
        )));
    }
    Trajectory::new(robot, &from, &via, &to, duration).or_value_error()
}

/// A plan's trajectory and schedule `(s_k, legs)`: `plan` is a plan file path (the JSON of
/// `legsight plan --json`) or the dict `plan` returns (its extra key `schedule` ignored).
pub fn plan_schedule(
    robot: &Robot,
    plan: &Bound<'_, PyAny>,
) -> PyResult<(Trajectory, Vec<(f64, LegSet)>)> {
    let (doc, context) = if let Ok(d) = plan.cast::<PyDict>() {
        let d = d.copy()?;
        if d.contains("schedule")? {
            d.del_item("schedule")?;
        }
        let json = pyjson::to_json(d.as_any(), "plan")?;
        let doc = serde_json::from_value::<PlanDocument>(json)
            .map_err(|e| value_error(format!("--plan: plan file: {e}")))?;
        (doc, "--plan".to_string())
    } else {
        let path = match text(plan) {
            Some(s) => s,
            None if plan.hasattr("__fspath__")? => {
                plan.call_method0("__fspath__")?.extract::<String>()?
            }
            None => {
                return Err(type_error(
                    "plan",
                    "a plan file path or the dict returned by plan",
                    plan,
                ));
            }
        };
        let context = format!("--plan {path}");
        let doc = PlanDocument::read(Path::new(&path)).context(&context)?;
        (doc, context)
    };
    doc.schedule(robot).context(&context)
}
