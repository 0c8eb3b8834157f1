//! Helpers shared by the integration tests: random robots, poses and leg triples from plain
//! numbers (so that proptest strategies and deterministic generators can both use them).
#![allow(dead_code)]

use legsight_solver::{LegSet, LegTriple, Pose, Robot, hidden::HiddenFk};
use nalgebra::{UnitQuaternion, Vector3};

/// The 20 leg triples, in lexicographic order.
pub fn triples() -> Vec<LegTriple> {
    LegSet::all_of_size(3)
        .expect("size 3")
        .iter()
        .map(|s| s.as_triple().expect("triple"))
        .collect()
}

/// A point of the disc of radius `r` in the plane `z`, from `(radius fraction, angle)`.
pub fn disc_point(r: f64, fr: f64, angle: f64, z: f64) -> Vector3<f64> {
    let rho = r * fr.sqrt();
    Vector3::new(rho * angle.cos(), rho * angle.sin(), z)
}

/// A general six-leg robot from 36 numbers in `[0, 1)` and a scale factor: base points in a
/// disc of radius `0.3 s` (`|z| <= 0.03 s`), platform points in a disc of radius `0.2 s`
/// (`|z| <= 0.02 s`). `None` when `Robot::new` refuses the geometry (degenerate).
pub fn random_robot(u: &[f64; 36], s: f64) -> Option<Robot> {
    let tau = std::f64::consts::TAU;
    let base: [Vector3<f64>; 6] = std::array::from_fn(|n| {
        let v = &u[6 * n..6 * n + 3];
        disc_point(0.3 * s, v[0], tau * v[1], 0.06 * s * (v[2] - 0.5))
    });
    let platform: [Vector3<f64>; 6] = std::array::from_fn(|n| {
        let v = &u[6 * n + 3..6 * n + 6];
        disc_point(0.2 * s, v[0], tau * v[1], 0.04 * s * (v[2] - 0.5))
    });
    Robot::new(base, platform, None).ok()
}

/// A pose above the base: `x, y` in `[-0.1, 0.1] s`, height `z` in `[0.2, 0.5] s`, a rotation
/// of at most `max_angle` rad about a random axis, all from 6 numbers in `[0, 1)`.
pub fn random_pose(u: &[f64; 6], s: f64, max_angle: f64) -> Pose {
    let p = Vector3::new(
        s * (0.2 * u[0] - 0.1),
        s * (0.2 * u[1] - 0.1),
        s * (0.2 + 0.3 * u[2]),
    );
    // Uniform axis on the sphere, angle uniform in [0, max_angle].
    let zc = 2.0 * u[3] - 1.0;
    let phi = std::f64::consts::TAU * u[4];
    let rxy = (1.0 - zc * zc).max(0.0).sqrt();
    let axis = Vector3::new(rxy * phi.cos(), rxy * phi.sin(), zc);
    let q = UnitQuaternion::from_scaled_axis(axis * (max_angle * u[5]));
    Pose::new(p, q)
}

/// A pose in the DeltaLab workspace (the region the paper's robot works in): `x, y` in
/// `[-0.1, 0.1]`, `z` in `[0.25, 0.45]`, roll and pitch up to 20 deg, yaw up to 30 deg.
pub fn deltalab_pose(u: &[f64; 6]) -> Pose {
    let d = std::f64::consts::PI / 180.0;
    Pose::new(
        Vector3::new(0.2 * u[0] - 0.1, 0.2 * u[1] - 0.1, 0.25 + 0.2 * u[2]),
        UnitQuaternion::from_euler_angles(
            40.0 * d * (u[3] - 0.5),
            40.0 * d * (u[4] - 0.5),
            60.0 * d * (u[5] - 0.5),
        ),
    )
}

/// Distance between two solutions' `t` (normalised units, relative to their size).
pub fn t_distance(fk: &HiddenFk, a: usize, b: usize) -> f64 {
    let (sa, sb) = (&fk.solutions[a], &fk.solutions[b]);
    let size = fk.system.scale
        + sa.t
            .iter()
            .chain(sb.t.iter())
            .fold(0.0f64, |m, v| m.max(v.norm()));
    (0..3)
        .map(|m| (sa.t[m] - sb.t[m]).norm())
        .fold(0.0, f64::max)
        / size
}
