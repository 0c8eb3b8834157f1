//! Helpers beside the commands: a robot's geometry and the inverse geometry of poses (the
//! directions to feed `fk_batch`).

use crate::error::{OrValueError, value_error};
use crate::inputs;
use crate::out::{array, dict};
use legsight_solver::{Pose, kinematics};
use numpy::{AllowTypeChange, PyArrayLikeDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// The attachment points of a robot.
///
/// Returns
/// -------
/// dict: ``base`` (6, 3) base points (base frame), ``platform`` (6, 3) platform points
/// (platform frame), ``leg_range`` (2,) or None. The dict is itself a valid ``robot``.
///
/// Raises
/// ------
/// ValueError : a missing, malformed or degenerate robot.
#[pyfunction]
#[pyo3(signature = (robot=None), text_signature = "(robot='deltalab')")]
pub fn load_robot<'py>(
    py: Python<'py>,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = inputs::robot(robot)?;
    let d = dict(py);
    let points = |p: &[nalgebra::Vector3<f64>; 6]| -> Vec<f64> {
        p.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
    };
    d.set_item("base", array(py, (6, 3), points(r.base_points()))?)?;
    d.set_item("platform", array(py, (6, 3), points(r.platform_points()))?)?;
    d.set_item(
        "leg_range",
        r.leg_range().map(|(a, b)| crate::out::arr1(py, &[a, b])),
    )?;
    Ok(d)
}

/// Reads one pose row of 3 or 7 numbers.
fn pose_row(v: &[f64]) -> legsight_solver::Result<Pose> {
    match v {
        [x, y, z] => Pose::try_from_parts([*x, *y, *z], [1.0, 0.0, 0.0, 0.0]),
        [x, y, z, w, a, b, c] => Pose::try_from_parts([*x, *y, *z], [*w, *a, *b, *c]),
        _ => unreachable!("rows of 3 or 7 numbers only"),
    }
}

/// Inverse geometry (eqs. 1-2): leg directions and lengths at one pose or n poses.
///
/// Parameters
/// ----------
/// pose : one pose (``"x,y,z[,qw,qx,qy,qz]"``, 3 or 7 numbers) or an (n, 3) or (n, 7)
///     array of poses.
///
/// Returns
/// -------
/// dict: ``directions`` (6, 3) or (n, 6, 3), the unit leg directions
/// ``u_n = (B_n - A_n) / q_n`` of all six legs, and ``lengths`` (6,) or (n, 6).
/// ``directions[..., [i-1, j-1, k-1], :]`` is the ``fk_batch`` input of legs i, j, k.
///
/// Raises
/// ------
/// ValueError : a bad pose (``pose i: ...`` for row i) or robot, or a leg of zero length.
#[pyfunction]
#[pyo3(signature = (pose, robot=None), text_signature = "(pose, robot='deltalab')")]
pub fn inverse<'py>(
    py: Python<'py>,
    pose: &Bound<'py, PyAny>,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let robot = inputs::robot(robot)?;
    let (poses, single): (Vec<Pose>, bool) = if pose.cast::<PyString>().is_ok() {
        (vec![inputs::pose(pose, None)?], true)
    } else {
        let a: PyArrayLikeDyn<'_, f64, AllowTypeChange> = pose.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(
                "pose must be 'x,y,z[,qw,qx,qy,qz]', 3 or 7 numbers, or an (n, 3) or (n, 7) array",
            )
        })?;
        match a.shape() {
            [_] => (vec![inputs::pose(pose, None)?], true),
            [_, 3] | [_, 7] => {
                let rows = a.as_array();
                let poses = rows
                    .outer_iter()
                    .enumerate()
                    .map(|(i, r)| {
                        pose_row(&r.iter().copied().collect::<Vec<f64>>())
                            .map_err(|e| value_error(format!("pose {i}: {e}")))
                    })
                    .collect::<PyResult<Vec<_>>>()?;
                (poses, false)
            }
            s => {
                return Err(value_error(format!(
                    "poses must have shape (n, 3) or (n, 7), got {s:?}"
                )));
            }
        }
    };
    let n = poses.len();
    let legs = py
        .detach(|| {
            poses
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    kinematics::inverse(&robot, p).map_err(|e| {
                        if single {
                            e.to_string()
                        } else {
                            format!("pose {i}: {e}")
                        }
                    })
                })
                .collect::<Result<Vec<_>, String>>()
        })
        .or_value_error()?;
    let dirs: Vec<f64> = legs
        .iter()
        .flat_map(|l| l.directions.iter().flat_map(|u| [u.x, u.y, u.z]))
        .collect();
    let lengths: Vec<f64> = legs.iter().flat_map(|l| l.lengths).collect();
    let d = dict(py);
    if single {
        d.set_item("directions", array(py, (6, 3), dirs)?)?;
        d.set_item("lengths", array(py, 6, lengths)?)?;
    } else {
        d.set_item("directions", array(py, (n, 6, 3), dirs)?)?;
        d.set_item("lengths", array(py, (n, 6), lengths)?)?;
    }
    Ok(d)
}
