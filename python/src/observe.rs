//! `observe`: the six legs as the camera sees them at one pose (docs/camera.md), the document
//! of `observe --json` and its per-leg figures as arrays.

use crate::error::OrValueError;
use crate::inputs;
use crate::out::{arr1, array, dict, rows};
use legsight_solver::Pose;
use legsight_solver::camera::visibility::piece_pixels;
use legsight_solver::camera::{Camera, EdgeNoise, LegObservation, rho_theta};
use legsight_solver::legs::LEG_COUNT;
use nalgebra::Matrix3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// The legs as a camera sees them at one pose (docs/camera.md).
///
/// The document of ``legsight observe --json`` and the per-leg figures as arrays.
///
/// Parameters
/// ----------
/// pose : the platform pose, ``"x,y,z[,qw,qx,qy,qz]"`` or 3 or 7 numbers.
/// camera : ``"deltalab"``, a camera file path (TOML or JSON) or a dict of its keys; default:
///     the camera table of the robot file, else the DeltaLab camera for the DeltaLab robot.
/// sigma_px : edge noise of each edge point across its limb (px).
/// points : edge points per limb.
/// robot : ``"deltalab"``, a robot file path or a dict of its keys.
///
/// Returns
/// -------
/// dict with keys ``legs`` (six dicts: ``leg``, ``observable``, ``visible_fraction``,
/// ``distance_m``, ``kappa``, ``direction`` (3,) or None, ``limbs`` (two dicts: ``normal``
/// (3,), ``line_px`` (3,) ``[a, b, c]`` or None, ``rho``, ``theta``, ``segment_px`` (2, 2) or
/// None, ``visible_segments_px`` (k, 2, 2), ``visible_length_px``, ``hidden_by``),
/// ``sigma_in_image_rad``, ``sigma_depth_rad``, ``covariance`` (3, 3) or None),
/// ``n_observable``, ``position`` (3,), ``quaternion`` (4,), ``sigma_px``, ``points``,
/// ``camera`` (dict ``width``, ``height``, ``fx``, ``fy``, ``cx``, ``cy``, ``position``,
/// ``quaternion``, ``leg_radii`` (6,), ``visible_extent`` (2,), ``min_segment_px``), and
/// ``leg_arrays``: ``observable`` bool (6,), ``visible_fraction``, ``distance_m``, ``kappa``,
/// ``sigma_in_image_rad``, ``sigma_depth_rad`` (6,), ``direction`` (6, 3), ``line_px``
/// (6, 2, 3), ``covariance`` (6, 3, 3) (NaN where the document has None).
///
/// Raises
/// ------
/// ValueError : a bad pose (or one outside the robot's reach), camera, edge noise or robot.
#[pyfunction]
#[pyo3(signature = (pose, camera=None, sigma_px=0.1, points=50, robot=None), text_signature = "(pose, camera=None, sigma_px=0.1, points=50, robot='deltalab')")]
pub fn observe<'py>(
    py: Python<'py>,
    pose: &Bound<'py, PyAny>,
    camera: Option<&Bound<'py, PyAny>>,
    sigma_px: f64,
    points: usize,
    robot: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let pose = inputs::pose(pose, None)?;
    let noise = inputs::edge_noise(sigma_px, points)?;
    let (robot, camera) = inputs::robot_and_camera(robot, camera)?;
    let obs = py
        .detach(|| {
            camera
                .scene(&robot, &pose)
                .map(|scene| scene.observe(&noise))
        })
        .or_value_error()?;
    let d = document(py, &camera, &pose, &noise, &obs)?;
    d.set_item("leg_arrays", leg_arrays(py, &obs)?)?;
    Ok(d)
}

/// A 3x3 matrix as rows.
fn mat(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The `observe --json` document: `legs`, `n_observable`, `position`, `quaternion`,
/// `sigma_px`, `points`, `camera`.
fn document<'py>(
    py: Python<'py>,
    camera: &Camera,
    pose: &Pose,
    noise: &EdgeNoise,
    obs: &[LegObservation],
) -> PyResult<Bound<'py, PyDict>> {
    let legs = PyList::empty(py);
    for o in obs {
        legs.append(leg(py, camera, o)?)?;
    }
    let k = camera.intrinsics();
    let c = dict(py);
    c.set_item("width", k.width)?;
    c.set_item("height", k.height)?;
    c.set_item("fx", k.fx)?;
    c.set_item("fy", k.fy)?;
    c.set_item("cx", k.cx)?;
    c.set_item("cy", k.cy)?;
    let at = camera.pose().position;
    c.set_item("position", arr1(py, &[at.x, at.y, at.z]))?;
    c.set_item("quaternion", arr1(py, &camera.pose().quaternion()))?;
    c.set_item("leg_radii", arr1(py, camera.leg_radii()))?;
    let (a, b) = camera.visible_extent();
    c.set_item("visible_extent", arr1(py, &[a, b]))?;
    c.set_item("min_segment_px", camera.min_segment_px())?;
    let d = dict(py);
    d.set_item("legs", legs)?;
    d.set_item(
        "n_observable",
        obs.iter().filter(|o| o.stats.observable).count(),
    )?;
    d.set_item("position", arr1(py, &pose.position_array()))?;
    d.set_item("quaternion", arr1(py, &pose.canonical_quaternion()))?;
    d.set_item("sigma_px", noise.sigma_px)?;
    d.set_item("points", noise.points)?;
    d.set_item("camera", c)?;
    Ok(d)
}

/// One leg of the document, its two limbs included.
fn leg<'py>(py: Python<'py>, camera: &Camera, o: &LegObservation) -> PyResult<Bound<'py, PyDict>> {
    let k = camera.intrinsics();
    let p = &o.projection;
    let limbs = PyList::empty(py);
    for j in 0..2 {
        let v = &o.visibility.limbs[j];
        let (rho, theta) = rho_theta(&p.normals[j]);
        let pixels = |r: (f64, f64)| piece_pixels(k, p, j, r).map(|x| [x.x, x.y]);
        let visible: Vec<[[f64; 2]; 2]> = v.visible.as_slice().iter().map(|&r| pixels(r)).collect();
        let l = dict(py);
        let n = p.normals[j];
        l.set_item("normal", arr1(py, &[n.x, n.y, n.z]))?;
        l.set_item("line_px", o.lines[j].map(|x| arr1(py, &x.to_array())))?;
        l.set_item("rho", rho)?;
        l.set_item("theta", theta)?;
        l.set_item(
            "segment_px",
            v.in_image.map(|r| rows(py, &pixels(r))).transpose()?,
        )?;
        l.set_item(
            "visible_segments_px",
            array(
                py,
                (visible.len(), 2, 2),
                visible.iter().flatten().flatten().copied().collect(),
            )?,
        )?;
        l.set_item("visible_length_px", v.visible_px)?;
        let hidden_by: Vec<usize> = (0..LEG_COUNT)
            .filter(|b| v.occluded_by & (1 << b) != 0)
            .map(|b| b + 1)
            .collect();
        l.set_item("hidden_by", hidden_by)?;
        limbs.append(l)?;
    }
    let s = &o.stats;
    let d = dict(py);
    d.set_item("leg", p.leg + 1)?;
    d.set_item("observable", s.observable)?;
    d.set_item("visible_fraction", o.visibility.visible_fraction)?;
    d.set_item("distance_m", p.distance)?;
    d.set_item("kappa", s.kappa)?;
    d.set_item("direction", o.direction.map(|u| arr1(py, &[u.x, u.y, u.z])))?;
    d.set_item("limbs", limbs)?;
    d.set_item("sigma_in_image_rad", s.sigma_in_image)?;
    d.set_item("sigma_depth_rad", s.sigma_depth)?;
    d.set_item(
        "covariance",
        s.covariance.map(|c| rows(py, &mat(&c))).transpose()?,
    )?;
    Ok(d)
}

/// The per-leg figures stacked over the six legs (NaN where the document has None).
fn leg_arrays<'py>(py: Python<'py>, obs: &[LegObservation]) -> PyResult<Bound<'py, PyDict>> {
    let n = obs.len();
    let or_nan = |v: Option<f64>| v.unwrap_or(f64::NAN);
    let column = |f: &dyn Fn(&LegObservation) -> f64| obs.iter().map(f).collect::<Vec<_>>();
    let d = dict(py);
    d.set_item(
        "observable",
        array(py, n, obs.iter().map(|o| o.stats.observable).collect())?,
    )?;
    d.set_item(
        "visible_fraction",
        array(py, n, column(&|o| o.visibility.visible_fraction))?,
    )?;
    d.set_item(
        "distance_m",
        array(py, n, column(&|o| o.projection.distance))?,
    )?;
    d.set_item("kappa", array(py, n, column(&|o| o.stats.kappa))?)?;
    d.set_item(
        "sigma_in_image_rad",
        array(py, n, column(&|o| or_nan(o.stats.sigma_in_image)))?,
    )?;
    d.set_item(
        "sigma_depth_rad",
        array(py, n, column(&|o| or_nan(o.stats.sigma_depth)))?,
    )?;
    let direction = obs
        .iter()
        .flat_map(|o| o.direction.map_or([f64::NAN; 3], |u| [u.x, u.y, u.z]))
        .collect();
    d.set_item("direction", array(py, (n, 3), direction)?)?;
    let lines = obs
        .iter()
        .flat_map(|o| o.lines.map(|l| l.map_or([f64::NAN; 3], |x| x.to_array())))
        .flatten()
        .collect();
    d.set_item("line_px", array(py, (n, 2, 3), lines)?)?;
    let covariance = obs
        .iter()
        .flat_map(|o| o.stats.covariance.map_or([[f64::NAN; 3]; 3], |c| mat(&c)))
        .flatten()
        .collect();
    d.set_item("covariance", array(py, (n, 3, 3), covariance)?)?;
    Ok(d)
}
