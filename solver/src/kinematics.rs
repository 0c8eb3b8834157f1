//! Kinematics of the real Gough-Stewart platform: inverse geometry (eqs. 1-2), the inverse
//! Jacobians about the platform centre (eqs. 3-4) and about the base origin (eq. 5), the
//! leg-direction Jacobian `M_n^T` (eq. 10), and a local forward kinematics by damped Newton.

use crate::error::{Result, SolverError};
use crate::legs::LEG_COUNT;
use crate::pose::Pose;
use crate::robot::Robot;
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

/// The legs of the robot at one pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegState {
    /// Base-frame platform points `B_n = p + R ^eB_n`.
    pub platform_points: [Vector3<f64>; LEG_COUNT],
    /// Leg lengths `q_n = |B_n - A_n|` (eq. 1).
    pub lengths: [f64; LEG_COUNT],
    /// Unit leg directions `u_n = (B_n - A_n) / q_n` (eq. 2).
    pub directions: [Vector3<f64>; LEG_COUNT],
}

/// `[v]x`, the skew matrix with `[v]x w = v x w`.
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Inverse geometric model (eqs. 1-2): `B_n = p + R ^eB_n`, `q_n = |B_n - A_n|`,
/// `u_n = (B_n - A_n)/q_n`. Fails on a Type 1 configuration (`q_n = 0`, direction undefined).
///
/// ```
/// use legsight_solver::{Pose, Robot, kinematics::inverse};
/// let legs = inverse(&Robot::deltalab(), &Pose::from_position(0.0, 0.0, 0.3)).unwrap();
/// assert!((legs.directions[0].norm() - 1.0).abs() < 1e-15);
/// ```
#[allow(clippy::neg_cmp_op_on_partial_ord)] // `!(x > 0)` on purpose: NaN must be rejected
pub fn inverse(robot: &Robot, pose: &Pose) -> Result<LegState> {
    let mut platform_points = [Vector3::zeros(); LEG_COUNT];
    let mut lengths = [0.0; LEG_COUNT];
    let mut directions = [Vector3::zeros(); LEG_COUNT];
    let r = pose.rotation();
    for n in 0..LEG_COUNT {
        let b = pose.position + r * robot.platform_point(n);
        let l = b - robot.base_point(n);
        let q = l.norm();
        if !q.is_finite() {
            return Err(SolverError::Degenerate(format!(
                "leg {} length is not finite at pose {pose} (coordinates too large)",
                n + 1
            )));
        }
        if q <= 1e-12 * robot.scale() {
            return Err(SolverError::Degenerate(format!(
                "leg {} has zero length at pose {pose} (Type 1 singularity)",
                n + 1
            )));
        }
        platform_points[n] = b;
        lengths[n] = q;
        directions[n] = l / q;
    }
    Ok(LegState {
        platform_points,
        lengths,
        directions,
    })
}

/// GS inverse Jacobian about the platform centre (eqs. 3-4): row `n` is
/// `[u_n^T, (R ^eB_n x u_n)^T]`, mapping the platform twist `(v_C, w)` (velocity of the platform
/// origin `C`, angular velocity, both in the base frame) to `q_dot`.
pub fn inverse_jacobian_centre(robot: &Robot, pose: &Pose, legs: &LegState) -> Matrix6<f64> {
    let r = pose.rotation();
    let mut j = Matrix6::zeros();
    for n in 0..LEG_COUNT {
        let u = legs.directions[n];
        let cb = r * robot.platform_point(n);
        let m = cb.cross(&u);
        for c in 0..3 {
            j[(n, c)] = u[c];
            j[(n, 3 + c)] = m[c];
        }
    }
    j
}

/// Vision-based inverse Jacobian about the base origin (eq. 5), in the dual mode where the base
/// moves with twist `^b tau_b`: row `n` is `-[u_n^T, (A_n x u_n)^T]` (`A_n x u_n = B_n x u_n`).
/// Its negative maps the platform twist taken at the base origin to `q_dot`.
pub fn inverse_jacobian_base(robot: &Robot, legs: &LegState) -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    for n in 0..LEG_COUNT {
        let u = legs.directions[n];
        let m = robot.base_point(n).cross(&u);
        for c in 0..3 {
            j[(n, c)] = -u[c];
            j[(n, 3 + c)] = -m[c];
        }
    }
    j
}

/// `M_n^T` of eq. 10, the 3x6 map from the base twist `^b tau_b` to `u_dot_n`:
/// `M_n^T = -(1/q_n) (I - u_n u_n^T) [ I_3 , -[A_n + q_n u_n]x ]`.
pub fn m_transpose(robot: &Robot, legs: &LegState, leg: usize) -> SMatrix<f64, 3, 6> {
    let u = legs.directions[leg];
    let q = legs.lengths[leg];
    let proj = Matrix3::identity() - u * u.transpose();
    let b = robot.base_point(leg) + u * q;
    let mut block = SMatrix::<f64, 3, 6>::zeros();
    block
        .fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&Matrix3::identity());
    block.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&b)));
    -(proj * block) / q
}

/// Options of the local forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFkOptions {
    /// Iteration cap.
    pub max_iterations: usize,
    /// Convergence threshold on `max_n |q_n(pose) - q_n|` (m).
    pub tolerance: f64,
}

impl Default for LocalFkOptions {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            tolerance: 1e-12,
        }
    }
}

/// Local GS forward kinematics: the pose near `guess` whose leg lengths are `lengths`, by damped
/// Newton (Levenberg-Marquardt) on `r_n = |p + R ^eB_n - A_n| - q_n` with the twist step
/// `(J^T J + mu I) delta = -J^T r`, `J = [u_n^T, (A_n x u_n)^T]` (platform twist at the base
/// origin), applied by [`Pose::apply_twist`]. Fails with [`SolverError::NoConvergence`] when the
/// residual does not fall below the tolerance within the iteration cap.
pub fn forward_local(
    robot: &Robot,
    lengths: &[f64; LEG_COUNT],
    guess: &Pose,
    options: &LocalFkOptions,
) -> Result<Pose> {
    if lengths.iter().any(|q| !q.is_finite() || *q <= 0.0) {
        return Err(SolverError::InvalidParameter(format!(
            "leg lengths must be finite and positive, got {lengths:?}"
        )));
    }
    let residual = |pose: &Pose| -> Result<(Vector6<f64>, LegState)> {
        let legs = inverse(robot, pose)?;
        let r = Vector6::from_fn(|n, _| legs.lengths[n] - lengths[n]);
        Ok((r, legs))
    };
    let mut pose = *guess;
    let (mut r, mut legs) = residual(&pose)?;
    let mut mu = 1e-9;
    let l = robot.scale();
    for _ in 0..options.max_iterations {
        if r.amax() <= options.tolerance {
            return Ok(pose);
        }
        let j = -inverse_jacobian_base(robot, &legs);
        // Scale the angular columns by L so the normal matrix is dimensionally homogeneous.
        let mut js = j;
        for row in 0..6 {
            for c in 3..6 {
                js[(row, c)] *= 1.0 / l;
            }
        }
        let jtj = js.transpose() * js;
        let g = js.transpose() * r;
        let mut accepted = false;
        for _ in 0..20 {
            let a = jtj + Matrix6::identity() * mu;
            let Some(chol) = a.cholesky() else {
                mu = (mu * 10.0).max(1e-12);
                continue;
            };
            let d = -chol.solve(&g);
            let v = Vector3::new(d[0], d[1], d[2]);
            let w = Vector3::new(d[3], d[4], d[5]) / l;
            let trial = pose.apply_twist(&v, &w);
            if let Ok((rt, lt)) = residual(&trial)
                && rt.norm() < r.norm()
            {
                pose = trial;
                r = rt;
                legs = lt;
                mu = (mu * 0.1).max(1e-15);
                accepted = true;
                break;
            }
            mu = (mu * 10.0).max(1e-12);
        }
        if !accepted {
            break;
        }
    }
    if r.amax() <= options.tolerance {
        return Ok(pose);
    }
    Err(SolverError::NoConvergence(format!(
        "local forward kinematics: leg-length residual {:.3e} m after {} iterations",
        r.amax(),
        options.max_iterations
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::UnitQuaternion;

    fn pose() -> Pose {
        Pose::new(
            Vector3::new(0.02, -0.03, 0.35),
            UnitQuaternion::from_euler_angles(0.1, -0.05, 0.2),
        )
    }

    #[test]
    fn jacobians_match_finite_differences() {
        let robot = Robot::deltalab();
        let p0 = pose();
        let legs = inverse(&robot, &p0).unwrap();
        let jb = inverse_jacobian_base(&robot, &legs);
        let jc = inverse_jacobian_centre(&robot, &p0, &legs);
        let h = 1e-7;
        for k in 0..6 {
            let mut tw = Vector6::zeros();
            tw[k] = h;
            // Platform twist at the base origin.
            let v = Vector3::new(tw[0], tw[1], tw[2]);
            let w = Vector3::new(tw[3], tw[4], tw[5]);
            let moved = inverse(&robot, &p0.apply_twist(&v, &w)).unwrap();
            let dq = Vector6::from_fn(|n, _| (moved.lengths[n] - legs.lengths[n]) / h);
            let col = -jb.column(k);
            assert_relative_eq!(dq, col.into_owned(), epsilon = 1e-5);
            // Twist about the centre: velocity of C is v_C, points move by v_C + w x (B - C).
            let moved_c = Pose::new(
                p0.position + v,
                UnitQuaternion::from_scaled_axis(w) * p0.orientation,
            );
            let mc = inverse(&robot, &moved_c).unwrap();
            let dqc = Vector6::from_fn(|n, _| (mc.lengths[n] - legs.lengths[n]) / h);
            assert_relative_eq!(dqc, jc.column(k).into_owned(), epsilon = 1e-5);
            // M^T maps the base twist (the negative of the platform twist) to u_dot.
            for n in 0..6 {
                let mt = m_transpose(&robot, &legs, n);
                let du = (moved.directions[n] - legs.directions[n]) / h;
                assert_relative_eq!(du, -mt.column(k).into_owned(), epsilon = 1e-5);
            }
        }
    }

    #[test]
    fn local_fk_recovers_pose() {
        let robot = Robot::deltalab();
        let p0 = pose();
        let legs = inverse(&robot, &p0).unwrap();
        let guess = Pose::from_position(0.0, 0.0, 0.33);
        let back =
            forward_local(&robot, &legs.lengths, &guess, &LocalFkOptions::default()).unwrap();
        assert!(back.distance_to(&p0) < 1e-10);
        assert!(back.angle_to(&p0) < 1e-10);
    }

    #[test]
    fn local_fk_reports_failure() {
        let robot = Robot::deltalab();
        let lengths = [0.3, 0.3, 0.3, 5.0, 0.3, 0.3];
        let r = forward_local(
            &robot,
            &lengths,
            &Pose::from_position(0.0, 0.0, 0.3),
            &LocalFkOptions::default(),
        );
        assert!(matches!(r, Err(SolverError::NoConvergence(_))));
        assert!(
            forward_local(&robot, &[f64::NAN; 6], &pose(), &LocalFkOptions::default()).is_err()
        );
    }
}
