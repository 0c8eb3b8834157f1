//! Properties of the hidden 3-UPS forward model (the paper's eq. 14; the `fk` section of
//! docs/cli.md) over random robots, poses and leg triples, and over the DeltaLab robot in its
//! workspace:
//!
//! (a) inverse kinematics then hidden FK contains the original pose;
//! (b) every solution satisfies the three quadrics to 1e-10 (relative residual);
//! (c) complex solutions come in conjugate pairs;
//! (d) the number of real solutions is even (when no solution is at infinity);
//! (e) no two solutions coincide.
//!
//! Besides: 8 solutions counted with those at infinity, every real solution has a pose whose
//! three platform points lie on the observed lines at the reported `t`, and `physical` agrees
//! with the signs of `t` and the leg range.
//!
//! **Flagged clusters.** When the three observed directions are nearly coplanar some solutions
//! lie near infinity (`|t| ~ L / det`), and near a multiple root two solutions nearly coincide in
//! every projection. The solver computes the octic in double-double there, refines its roots on
//! it and polishes large solutions in projective coordinates, but it may still fail to separate
//! two solutions; it must then flag `clustered`. Only on such flagged instances is the full check
//! relaxed to (a); `hidden::tests::random_deltalab_instances_lose_no_solution` asserts that no
//! DeltaLab instance of its 3000 is flagged. The reproducer that once lost solutions near
//! infinity and duplicated real ones is kept as `near_coplanar_directions_regression`.
//!
//! Case counts are moderate by default; set `PROPTEST_CASES` to run more (it replaces both
//! counts, e.g. `PROPTEST_CASES=20000 cargo test --test solver properties`).

use crate::common::{deltalab_pose, random_pose, random_robot, t_distance, triples};
use legsight_solver::hidden::{self, HiddenFk};
use legsight_solver::{LegTriple, Pose, Robot, kinematics};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

/// Position and angle tolerances of property (a).
const POSE_TOL_M: f64 = 1e-8;
const POSE_TOL_RAD: f64 = 1e-8;
/// Relative residual of property (b).
const RESIDUAL_TOL: f64 = 1e-10;
/// Relative distance under which two solutions count as one (e), or as conjugates (c).
const SAME_TOL: f64 = 1e-8;

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Checks (a)-(e) and the consistency of poses for one instance.
fn check(robot: &Robot, legs: LegTriple, pose: &Pose) -> Result<(), TestCaseError> {
    let state = kinematics::inverse(robot, pose).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let dirs = legs.0.map(|i| state.directions[i]);
    let fk = hidden::solve(robot, legs, &dirs)
        .map_err(|e| TestCaseError::fail(format!("solve failed: {e}")))?;
    let ctx = || {
        format!(
            "legs {legs}, pose {:?} {:?}, robot {robot:?}",
            pose.position_array(),
            pose.canonical_quaternion()
        )
    };
    let det = nalgebra::Matrix3::from_columns(&fk.system.directions)
        .determinant()
        .abs();
    // Where the solver cannot separate two solutions (near infinity for nearly coplanar
    // directions, or a near-multiple root) it must say so (`clustered`); such flagged instances
    // are only checked for (a) and reported. Everything else gets the full check.
    if fk.clustered {
        eprintln!("flagged clustered: |det u| = {det:e}; {}", ctx());
    } else {
        check_solution_set(&fk, robot)
            .map_err(|e| TestCaseError::fail(format!("{e}; |det u| = {det:e}; {}", ctx())))?;
    }

    // (a) The original pose is among the real solutions.
    let t_true = legs.0.map(|i| state.lengths[i]);
    let best = fk
        .real_solutions()
        .filter_map(|s| {
            let dt = (0..3).fold(0.0f64, |m, k| m.max((s.t[k].re - t_true[k]).abs()));
            s.pose
                .map(|p| (p.distance_to(pose), p.angle_to(pose), dt, s.rcond))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((d, a, dt, rcond)) = best else {
        return Err(TestCaseError::fail(format!(
            "no real solution at all; {}",
            ctx()
        )));
    };
    // The orientation of a rigid fit through three points that are off by `dt` is off by up to
    // about `dt / h` (`h` the smallest height of the platform triangle, `2 area / longest edge`):
    // a nearly degenerate (thin) triangle amplifies the (otherwise checked) error of the line
    // parameters. The position `p = mean(B) - R mean(P)` is then off by up to about
    // `dt + angle * |mean(P)|` (the lever of the platform points about the platform origin).
    let pts = fk.system.platform.map(|v| v * fk.system.scale);
    let longest = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(m, n)| (pts[m] - pts[n]).norm())
        .fold(0.0f64, f64::max);
    let height = (pts[1] - pts[0]).cross(&(pts[2] - pts[0])).norm() / longest;
    let lever = ((pts[0] + pts[1] + pts[2]) / 3.0).norm();
    // Near a double root (a Type 2 singularity, small `rcond`) accuracy degrades as eps / rcond,
    // as in the solver's unit test `random_deltalab_instances_lose_no_solution`.
    let angle_tol = POSE_TOL_RAD
        .max(10.0 * dt / height)
        .max(1e-14 / (rcond * height));
    let pos_tol = POSE_TOL_M
        .max(1e-14 / rcond)
        .max(10.0 * dt + angle_tol * lever);
    prop_assert!(
        d <= pos_tol && a <= angle_tol,
        "original pose lost: nearest real solution at {d:e} m, {a:e} rad (tolerances {pos_tol:e} \
         m, {angle_tol:e} rad; line parameters off by {dt:e} m, rcond {rcond:e}); {}",
        ctx()
    );
    Ok(())
}

/// The properties that do not need the original pose: (b)-(e) and pose consistency.
fn check_solution_set(fk: &HiddenFk, robot: &Robot) -> Result<(), String> {
    if fk.solutions.len() + fk.at_infinity != hidden::BEZOUT_BOUND {
        return Err(format!(
            "{} finite + {} at infinity != 8",
            fk.solutions.len(),
            fk.at_infinity
        ));
    }
    // (b) residuals.
    for (i, s) in fk.solutions.iter().enumerate() {
        if s.residual.is_nan() || s.residual > RESIDUAL_TOL {
            return Err(format!("solution {i}: residual {:e}", s.residual));
        }
    }
    // (c) conjugate pairs: each complex solution's conjugate is another complex solution, and
    // the pairing is one to one.
    let complex: Vec<usize> = (0..fk.solutions.len())
        .filter(|&i| !fk.solutions[i].real)
        .collect();
    let mut used = vec![false; fk.solutions.len()];
    for &i in &complex {
        if used[i] {
            continue;
        }
        let si = &fk.solutions[i];
        let size = fk.system.scale + si.t.iter().fold(0.0f64, |m, v| m.max(v.norm()));
        let partner = complex.iter().copied().find(|&j| {
            j != i
                && !used[j]
                && (0..3).all(|m| (fk.solutions[j].t[m] - si.t[m].conj()).norm() <= SAME_TOL * size)
        });
        match partner {
            Some(j) => {
                used[i] = true;
                used[j] = true;
            }
            None => return Err(format!("complex solution {i} {:?} has no conjugate", si.t)),
        }
        if si.t.iter().all(|v| v.im == 0.0) {
            return Err(format!("solution {i} is flagged complex with a real t"));
        }
    }
    // (d) real count even.
    if fk.at_infinity == 0 && !fk.n_real().is_multiple_of(2) {
        return Err(format!("odd number of real solutions: {}", fk.n_real()));
    }
    // (e) distinct.
    if fk.clustered {
        return Err("solver flagged coincident solutions (clustered)".into());
    }
    for i in 0..fk.solutions.len() {
        for j in i + 1..fk.solutions.len() {
            let d = t_distance(fk, i, j);
            if d <= SAME_TOL {
                return Err(format!("solutions {i} and {j} coincide (distance {d:e})"));
            }
        }
    }
    // Real solutions: imaginary parts exactly zero, a pose that puts the platform points on
    // the observed lines at the reported t, and `physical` as defined in docs/cli.md (real, every
    // t > 0, within the leg range).
    let l = fk.system.scale;
    for (i, s) in fk.solutions.iter().enumerate() {
        if !s.real {
            if s.pose.is_some() || s.physical {
                return Err(format!("complex solution {i} has a pose or is physical"));
            }
            continue;
        }
        if s.t.iter().any(|v| v.im != 0.0) {
            return Err(format!("real solution {i} has an imaginary part"));
        }
        let Some(p) = s.pose else {
            return Err(format!("real solution {i} has no pose"));
        };
        for m in 0..3 {
            let leg = fk.legs.0[m];
            let on_line = robot.base_point(leg) + fk.system.directions[m] * s.t[m].re;
            let from_pose = p.transform_point(&robot.platform_point(leg));
            let err = (on_line - from_pose).norm();
            if err > 1e-9 * (l + s.t[m].re.abs()) {
                return Err(format!(
                    "real solution {i}: pose misplaces point of leg {} by {err:e} m",
                    leg + 1
                ));
            }
        }
        let physical =
            s.t.iter()
                .all(|v| v.re > 0.0 && robot.length_in_range(v.re));
        if physical != s.physical {
            return Err(format!("real solution {i}: physical flag {}", s.physical));
        }
    }
    Ok(())
}

fn unit_array<const N: usize>() -> impl Strategy<Value = [f64; N]> {
    proptest::array::uniform(0.0f64..1.0)
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(2000),
        max_global_rejects: 100_000,
        ..ProptestConfig::default()
    })]

    /// The DeltaLab robot at random poses of its workspace, random triples.
    #[test]
    fn deltalab_random_poses(u in unit_array::<6>(), triple in 0usize..20) {
        let robot = Robot::deltalab();
        let pose = deltalab_pose(&u);
        check(&robot, triples()[triple], &pose)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: cases(500),
        max_global_rejects: 100_000,
        ..ProptestConfig::default()
    })]

    /// Random general robots (any size), random poses above the base with rotations up to
    /// 40 deg, random triples.
    #[test]
    fn random_robots(
        geometry in unit_array::<36>(),
        pose_u in unit_array::<6>(),
        scale in 0.2f64..5.0,
        triple in 0usize..20,
    ) {
        let robot = random_robot(&geometry, scale);
        prop_assume!(robot.is_some(), "degenerate robot refused by Robot::new");
        let robot = robot.unwrap();
        let pose = random_pose(&pose_u, scale, 40f64.to_radians());
        check(&robot, triples()[triple], &pose)?;
    }
}

/// The Section V problem passes the same checks (a fixed anchor for the random properties).
#[test]
fn section_v_passes_the_checks() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    check(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
}

/// A hard instance: DeltaLab, legs {1,3,4}, observed at a workspace pose where the three
/// directions are nearly coplanar (`|det u| = 6.3e-5`). PHCpack finds 4 real solutions
/// (t_1 = 0.4692, 0.4745, 0.4986, 0.5031 m) and 4 complex ones near infinity (|t| ~ 6e3 m). The
/// octic's top coefficients are at the rounding level (3e-16, 9e-12, 5e-8 next to 1e2), so in
/// plain double precision its large roots are noise, and back-substituted and polished they fall
/// into the basin of a finite solution (duplicating real solutions and losing those near
/// infinity); the double-double octic and the projective polish (module docs) must recover the
/// full set.
#[test]
fn near_coplanar_directions_regression() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 3, 4]).unwrap();
    let pose = Pose::try_from_parts(
        [
            -0.014100076416242183,
            0.06652183243370582,
            0.4269192841589793,
        ],
        [
            0.9763430859239667,
            0.11460386425986295,
            -0.07170812535144491,
            -0.1687544891958562,
        ],
    )
    .unwrap();
    let fk = hidden::solve_at_pose(&robot, legs, &pose).unwrap();
    for s in &fk.solutions {
        eprintln!("{:?} real {} residual {:e}", s.t, s.real, s.residual);
    }
    assert_eq!(fk.n_real(), 4, "PHCpack: 4 real solutions");
    check_solution_set(&fk, &robot).unwrap();
}
