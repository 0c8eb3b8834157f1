//! Accuracy maps through the camera (docs/camera.md): the k-sigma maximal pose errors of
//! [`super::accuracy`] over a grid, with the camera's own failure modes marked.
//!
//! Two kinds of grid ([`MapOver`]):
//!
//! - **over the platform** (the paper's Fig. 4 through the camera): the platform origin moves
//!   over an `(x, y)` grid at fixed `z` and orientation, the camera stays;
//! - **over the camera's eye** ("where should the camera stand"): the platform pose is fixed
//!   and the camera's optical centre moves over an `(x, y)` grid at fixed height, always
//!   looking at the same target with the same `up` ([`super::CameraPose::look_at`]).
//!
//! Each grid point carries the k-sigma maxima, the unweighted 1-sigma position spread, the
//! largest `kappa` of the observed legs (a large one is a near-singular mapping,
//! [`super::accuracy::LARGE_KAPPA`]), whether every observed leg is observable (if not, the
//! errors are `+inf`), and the singularity distance of the hidden robot with the sign of
//! `det H` for the locus ([`crate::map::locus_cells`]). Points where the scene cannot be built
//! (a Type 1 pose, the eye inside a leg cylinder or on the target) are `NaN`. The grid is
//! computed in parallel (rayon, one task per grid row).

use super::accuracy::{CameraErrorModel, LARGE_KAPPA, accuracy_in_scene};
use super::{Camera, CameraPose};
use crate::error::{Result, SolverError};
use crate::legs::{LEG_COUNT, LegSet};
use crate::map::{GridAxis, LOCUS_THRESHOLD, MapSpec, locus_cells, write_grid_csv};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::singularity::analyse;
use nalgebra::{UnitQuaternion, Vector3};
use rayon::prelude::*;
use std::io::Write;

/// What moves over the grid.
#[derive(Debug, Clone, PartialEq)]
pub enum MapOver {
    /// The platform origin at `(x, y, z)` with a fixed orientation.
    Platform {
        /// Height of the platform origin (m).
        z: f64,
        /// Fixed platform orientation.
        orientation: UnitQuaternion<f64>,
    },
    /// The camera's eye at `(x, y, eye_z)`, looking at `target` with `up`, the platform at
    /// `pose`.
    Eye {
        /// The platform pose.
        pose: Pose,
        /// Height of the eye (m).
        eye_z: f64,
        /// The point the camera looks at (m, base frame).
        target: Vector3<f64>,
        /// The camera's up vector.
        up: Vector3<f64>,
    },
}

/// What to map.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraMapSpec {
    /// Observed legs (3 to 6).
    pub legs: LegSet,
    /// Platform grid or eye grid.
    pub over: MapOver,
    /// `x` axis of the grid (m).
    pub x: GridAxis,
    /// `y` axis of the grid (m).
    pub y: GridAxis,
    /// Edge noise and `k`.
    pub model: CameraErrorModel,
}

impl CameraMapSpec {
    /// The Fig. 4 setting of [`MapSpec::fig4`] seen through the camera, for `legs`: the
    /// platform at `z = 0.4` with the identity orientation, `x, y` in `-0.15:0.15:101`, the
    /// default [`CameraErrorModel`] (0.1 px on 50 points per limb, 3 sigma).
    pub fn fig4(legs: LegSet) -> Self {
        let cone = MapSpec::fig4(legs);
        Self {
            legs: cone.legs,
            over: MapOver::Platform {
                z: cone.z,
                orientation: cone.orientation,
            },
            x: cone.x,
            y: cone.y,
            model: CameraErrorModel::default(),
        }
    }
}

/// One grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMapPoint {
    /// `x` (m) of the platform origin or of the eye.
    pub x: f64,
    /// `y` (m).
    pub y: f64,
    /// k-sigma maximal position error (m): `+inf` when a leg is not observable or at a Type 2
    /// singularity, `NaN` where the scene cannot be built.
    pub max_position_error: f64,
    /// k-sigma maximal orientation error (rad), same conventions.
    pub max_orientation_error: f64,
    /// Unweighted 1-sigma position spread (m), same conventions.
    pub position_std: f64,
    /// Largest `kappa` of the observed legs (`NaN` where the scene cannot be built).
    pub kappa_max: f64,
    /// Every observed leg is observable.
    pub observable: bool,
    /// Singularity distance of the hidden robot (`NaN` where undefined).
    pub singularity_distance: f64,
    /// Sign of `det H` for three legs (0 when undefined or for more legs).
    pub det_sign: f64,
}

/// A computed map: points in row-major order (`y` outer, `x` inner).
#[derive(Debug, Clone, PartialEq)]
pub struct CameraMap {
    /// What was mapped.
    pub spec: CameraMapSpec,
    /// `spec.x.n * spec.y.n` points, index `iy * nx + ix`.
    pub points: Vec<CameraMapPoint>,
}

/// The figures a map is summarised by (the `map --camera --json` document of the command line).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraMapSummary {
    /// Smallest and largest finite k-sigma maximal position error over the observable points.
    pub range: Option<(f64, f64)>,
    /// The observable point of the smallest finite maximal position error.
    pub best: Option<CameraMapPoint>,
    /// Points where some observed leg is not observable ([`CameraMap::unobservable`]).
    pub unobservable: usize,
    /// Observable points with `kappa_max` above [`LARGE_KAPPA`].
    pub large_kappa: usize,
    /// Observable points with an infinite error (a Type 2 singularity).
    pub singular: usize,
    /// Points where the scene cannot be built (`kappa_max` is `NaN`).
    pub undefined: usize,
    /// Cells on the singularity locus ([`LOCUS_THRESHOLD`]); `None` for an eye grid.
    pub locus_cells: Option<usize>,
}

/// The centre of the six legs' midpoints at `pose`: the default target of an eye grid.
pub fn legs_centre(robot: &Robot, pose: &Pose) -> Result<Vector3<f64>> {
    let state = crate::kinematics::inverse(robot, pose)?;
    let mut c = Vector3::zeros();
    for n in 0..LEG_COUNT {
        c += (robot.base_point(n) + state.platform_points[n]) * 0.5;
    }
    Ok(c / LEG_COUNT as f64)
}

fn undefined(x: f64, y: f64) -> CameraMapPoint {
    CameraMapPoint {
        x,
        y,
        max_position_error: f64::NAN,
        max_orientation_error: f64::NAN,
        position_std: f64::NAN,
        kappa_max: f64::NAN,
        observable: false,
        singularity_distance: f64::NAN,
        det_sign: 0.0,
    }
}

/// One grid point: the camera accuracy of `legs` at `pose` seen by `camera`.
fn point(
    robot: &Robot,
    camera: &Camera,
    spec: &CameraMapSpec,
    pose: &Pose,
    (x, y): (f64, f64),
) -> CameraMapPoint {
    let Ok(scene) = camera.scene(robot, pose) else {
        return undefined(x, y);
    };
    let Ok(a) = accuracy_in_scene(&scene, &spec.legs, pose, &spec.model) else {
        return undefined(x, y);
    };
    let det_sign = if spec.legs.len() == 3 {
        analyse(robot, &spec.legs, pose)
            .ok()
            .and_then(|r| r.det_h)
            .map_or(0.0, f64::signum)
    } else {
        0.0
    };
    CameraMapPoint {
        x,
        y,
        max_position_error: a.figures.max_position_error,
        max_orientation_error: a.figures.max_orientation_error,
        position_std: a.figures.position_std,
        kappa_max: a.kappa_max,
        observable: a.observable,
        singularity_distance: a.singularity_distance,
        det_sign,
    }
}

/// Computes the map of `spec` seen by `camera` (for an eye grid, `camera` gives the
/// intrinsics, radii and extent; its pose is replaced at every point) in parallel.
/// `progress`, when given, is called once per finished grid row with 1.
///
/// ```
/// use legsight_solver::camera::Camera;
/// use legsight_solver::camera::map::{CameraMapSpec, MapOver, camera_map};
/// use legsight_solver::map::GridAxis;
/// use legsight_solver::{LegSet, Robot};
/// let spec = CameraMapSpec {
///     legs: LegSet::parse("1,2,5").unwrap(),
///     over: MapOver::Platform { z: 0.4, orientation: Default::default() },
///     x: GridAxis::new(-0.1, 0.1, 3).unwrap(),
///     y: GridAxis::new(-0.1, 0.1, 3).unwrap(),
///     model: Default::default(),
/// };
/// let map = camera_map(&Robot::deltalab(), &Camera::deltalab(), &spec, None).unwrap();
/// assert!(map.points.iter().all(|p| p.observable && p.max_position_error > p.position_std));
/// ```
pub fn camera_map(
    robot: &Robot,
    camera: &Camera,
    spec: &CameraMapSpec,
    progress: Option<&(dyn Fn(usize) + Sync)>,
) -> Result<CameraMap> {
    let xa = GridAxis::new(spec.x.min, spec.x.max, spec.x.n)?;
    let ya = GridAxis::new(spec.y.min, spec.y.max, spec.y.n)?;
    check_over(&spec.over)?;
    let xs = xa.values();
    let rows: Vec<Vec<CameraMapPoint>> = (0..ya.n)
        .into_par_iter()
        .map(|iy| {
            let y = ya.value(iy);
            let row = xs
                .iter()
                .map(|&x| match &spec.over {
                    MapOver::Platform { z, orientation } => {
                        let pose = Pose::new(Vector3::new(x, y, *z), *orientation);
                        point(robot, camera, spec, &pose, (x, y))
                    }
                    MapOver::Eye {
                        pose,
                        eye_z,
                        target,
                        up,
                    } => {
                        match CameraPose::look_at([x, y, *eye_z], (*target).into(), (*up).into()) {
                            Ok(p) => point(robot, &camera.clone().with_pose(p), spec, pose, (x, y)),
                            Err(_) => undefined(x, y),
                        }
                    }
                })
                .collect();
            if let Some(p) = progress {
                p(1);
            }
            row
        })
        .collect();
    Ok(CameraMap {
        spec: spec.clone(),
        points: rows.into_iter().flatten().collect(),
    })
}

fn check_over(over: &MapOver) -> Result<()> {
    let bad = |what: &str| {
        Err(SolverError::InvalidParameter(format!(
            "{what} must be finite"
        )))
    };
    match over {
        MapOver::Platform { z, .. } if !z.is_finite() => bad("map height z"),
        MapOver::Eye {
            eye_z, target, up, ..
        } if !(eye_z.is_finite() && target.iter().chain(up.iter()).all(|v| v.is_finite())) => {
            bad("eye height, target and up")
        }
        MapOver::Eye { up, .. } if up.norm() == 0.0 => Err(SolverError::InvalidParameter(
            "the camera's up vector is zero".into(),
        )),
        _ => Ok(()),
    }
}

impl CameraMap {
    /// The point at grid indices `(ix, iy)`.
    pub fn at(&self, ix: usize, iy: usize) -> &CameraMapPoint {
        &self.points[iy * self.spec.x.n + ix]
    }

    /// Writes the CSV: header `x,y,max_position_error_m,max_orientation_error_rad,
    /// singularity_distance,position_std_m,kappa_max,observable` (`observable` 1 or 0; `x, y`
    /// of the eye for an eye grid), then one row per grid point (`y` outer, `x` inner).
    pub fn write_csv<W: Write>(&self, w: W) -> Result<()> {
        write_grid_csv(
            w,
            "x,y,max_position_error_m,max_orientation_error_rad,singularity_distance,position_std_m,kappa_max,observable",
            &self.points,
            |w, p| {
                writeln!(
                    w,
                    "{},{},{:e},{:e},{:e},{:e},{:e},{}",
                    p.x,
                    p.y,
                    p.max_position_error,
                    p.max_orientation_error,
                    p.singularity_distance,
                    p.position_std,
                    p.kappa_max,
                    u8::from(p.observable)
                )
            },
        )
    }

    /// Grid cells on the singularity locus of the hidden robot ([`locus_cells`]; an eye grid
    /// has one pose, so its cells are all on it or none is).
    pub fn locus(&self, threshold: f64) -> Vec<(usize, usize)> {
        locus_cells(
            (self.spec.x.n, self.spec.y.n),
            |ix, iy| {
                let p = self.at(ix, iy);
                // Unobservable points have infinite errors for another reason.
                let e = if p.observable {
                    p.max_position_error
                } else {
                    0.0
                };
                (p.singularity_distance, p.det_sign, e)
            },
            threshold,
        )
    }

    /// Grid points where some observed leg is not observable (the scene defined).
    pub fn unobservable(&self) -> impl Iterator<Item = &CameraMapPoint> {
        self.points
            .iter()
            .filter(|p| !p.observable && !p.kappa_max.is_nan())
    }

    /// The summary of the map: error range and best point over the observable points, the
    /// counts of unobservable, large-`kappa`, singular and undefined points, the locus cells.
    pub fn summary(&self) -> CameraMapSummary {
        let seen = || self.points.iter().filter(|p| p.observable);
        let range = seen()
            .map(|p| p.max_position_error)
            .filter(|v| v.is_finite())
            .fold(None, |r: Option<(f64, f64)>, v| match r {
                None => Some((v, v)),
                Some((a, b)) => Some((a.min(v), b.max(v))),
            });
        let best = seen()
            .filter(|p| p.max_position_error.is_finite())
            .min_by(|p, q| p.max_position_error.total_cmp(&q.max_position_error))
            .copied();
        CameraMapSummary {
            range,
            best,
            unobservable: self.unobservable().count(),
            large_kappa: self.large_kappa(LARGE_KAPPA).count(),
            singular: seen()
                .filter(|p| p.max_position_error.is_infinite())
                .count(),
            undefined: self.points.iter().filter(|p| p.kappa_max.is_nan()).count(),
            locus_cells: match self.spec.over {
                MapOver::Platform { .. } => Some(self.locus(LOCUS_THRESHOLD).len()),
                MapOver::Eye { .. } => None,
            },
        }
    }

    /// Observable grid points whose largest `kappa` exceeds `threshold`.
    pub fn large_kappa(&self, threshold: f64) -> impl Iterator<Item = &CameraMapPoint> {
        self.points
            .iter()
            .filter(move |p| p.observable && p.kappa_max > threshold)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::accuracy::camera_accuracy;

    fn spec(legs: &str, over: MapOver, n: usize) -> CameraMapSpec {
        CameraMapSpec {
            legs: LegSet::parse(legs).unwrap(),
            over,
            x: GridAxis::new(-0.1, 0.1, n).unwrap(),
            y: GridAxis::new(-0.12, 0.08, n).unwrap(),
            model: CameraErrorModel::default(),
        }
    }

    #[test]
    fn platform_map_matches_pointwise_accuracy() {
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let over = MapOver::Platform {
            z: 0.4,
            orientation: UnitQuaternion::identity(),
        };
        let s = spec("1,2,5", over, 5);
        let map = camera_map(&robot, &camera, &s, None).unwrap();
        let p = map.at(3, 1);
        let pose = Pose::from_position(p.x, p.y, 0.4);
        let a = camera_accuracy(&robot, &camera, &s.legs, &pose, &s.model).unwrap();
        assert_eq!(p.max_position_error, a.figures.max_position_error);
        assert_eq!(p.position_std, a.figures.position_std);
        assert_eq!(p.kappa_max, a.kappa_max);
        let mut csv = Vec::new();
        map.write_csv(&mut csv).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert_eq!(text.lines().count(), 26);
        assert!(
            text.lines()
                .next()
                .unwrap()
                .ends_with("position_std_m,kappa_max,observable")
        );
    }

    #[test]
    fn eye_map_marks_hidden_legs_and_far_eyes() {
        // Eyes on a line through the robot's centre at its own height: the eyes inside the
        // robot see legs end on or from behind others; far eyes have a large kappa.
        let (robot, camera) = (Robot::deltalab(), Camera::deltalab());
        let pose = Pose::from_position(0.0, 0.0, 0.35);
        let over = MapOver::Eye {
            pose,
            eye_z: 0.5,
            target: legs_centre(&robot, &pose).unwrap(),
            up: Vector3::z(),
        };
        let mut s = spec("1,2,3,4,5,6", over, 2);
        s.x = GridAxis::new(-8.0, 0.0, 41).unwrap();
        s.y = GridAxis::new(0.0, 0.1, 2).unwrap();
        let map = camera_map(&robot, &camera, &s, None).unwrap();
        assert!(map.unobservable().count() > 0);
        assert!(map.large_kappa(super::super::accuracy::LARGE_KAPPA).count() > 0);
        let sum = map.summary();
        assert_eq!(sum.unobservable, map.unobservable().count());
        assert_eq!(sum.locus_cells, None);
        let best = sum.best.unwrap();
        assert!(best.observable && Some(best.max_position_error) == sum.range.map(|r| r.0));
        // Where every leg is seen, the error grows with the distance (kappa ~ d / 2r).
        let at = |x: f64| {
            map.points
                .iter()
                .find(|p| (p.x - x).abs() < 1e-9 && p.y == 0.0)
                .unwrap()
        };
        assert!(at(-1.0).observable && at(-4.0).observable);
        assert!(at(-4.0).max_position_error > 2.0 * at(-1.0).max_position_error);
        assert!(at(-4.0).kappa_max > 3.0 * at(-1.0).kappa_max);
    }
}
