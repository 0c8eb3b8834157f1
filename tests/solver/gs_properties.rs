//! Properties of the GS platform's forward geometry (`legsight_solver::gs`, issue 18): on seeded
//! random general platforms the pose the lengths came from is found among 40 distinct
//! solutions, proved complete; the results do not depend on the base and platform frames;
//! DeltaLab at random poses; planar three-fold symmetric platforms lose paths to infinity; the
//! 1,000-platform run behind docs/gs.md (ignored: run with
//! `cargo test --test solver gs_properties:: -- --ignored --nocapture`).

use crate::common::{deltalab_pose, random_pose, random_robot};
use legsight_solver::gs::{self, GsOptions, GsPlatform};
use legsight_solver::{Pose, Robot};
use legsight_testkit::Lcg;
use nalgebra::{UnitQuaternion, Vector3};

/// A random general platform (see `common::random_robot`) and a random pose above it.
fn instance(rng: &mut Lcg) -> (GsPlatform, Pose) {
    loop {
        if let Some(robot) = random_robot(&rng.array::<36>(), 1.0) {
            let pose = random_pose(&rng.array::<6>(), 1.0, 0.8);
            return (GsPlatform::from_robot(&robot), pose);
        }
    }
}

/// Outcome of one certified solve from a pose.
struct Outcome {
    complete: bool,
    found_pose: bool,
    distinct_40: bool,
}

fn check(platform: &GsPlatform, pose: &Pose) -> Outcome {
    let fk = gs::solve_at_pose(platform, pose, &GsOptions::certified()).expect("valid input");
    let l = platform.scale();
    let found_pose = fk.nearest_to(pose, l).is_some_and(|(_, d)| d < 1e-9 * l);
    // Every reported real solution is a pose with the given leg lengths.
    for s in fk.real_solutions() {
        let q = platform.lengths(&s.pose.expect("real solutions have a pose"));
        for n in 0..6 {
            assert!(
                (q[n] - fk.lengths[n]).abs() < 1e-9 * l,
                "leg {n}: {q:?} vs {:?}",
                fk.lengths
            );
        }
    }
    Outcome {
        complete: fk.complete == Some(true),
        found_pose,
        distinct_40: fk.solutions.len() == gs::ROOT_COUNT,
    }
}

/// Runs `n` seeded random instances; returns (complete, pose found, 40 distinct) counts.
fn run_random(n: usize, seed: u64) -> (usize, usize, usize) {
    let mut rng = Lcg(seed);
    let mut counts = (0, 0, 0);
    for i in 0..n {
        let (p, pose) = instance(&mut rng);
        let o = check(&p, &pose);
        if !(o.complete && o.found_pose && o.distinct_40) {
            eprintln!(
                "instance {i} (seed {seed:#x}): complete {}, pose found {}, 40 distinct {}",
                o.complete, o.found_pose, o.distinct_40
            );
        }
        counts.0 += usize::from(o.complete);
        counts.1 += usize::from(o.found_pose);
        counts.2 += usize::from(o.distinct_40);
    }
    counts
}

#[test]
fn random_platforms_are_solved_completely() {
    let n = 50;
    let (complete, found, forty) = run_random(n, 0x5eed_0018);
    eprintln!(
        "{n} random platforms: {complete} proved complete, pose found {found}, 40 distinct {forty}"
    );
    assert_eq!(
        found, n,
        "the pose the lengths came from must always be found"
    );
    // The requirement is 99 % over 1,000 platforms (docs/gs.md); 50 allow one miss.
    assert!(complete >= n - 1, "only {complete} of {n} proved complete");
    assert!(forty >= n - 1);
}

/// `T_b P T_p^-1` for frame changes `T_b` (base) and `T_p` (platform).
fn moved_pose(tb: &Pose, tp: &Pose, p: &Pose) -> Pose {
    let tp_inv_q = tp.orientation.inverse();
    let tp_inv_p = -(tp_inv_q * tp.position);
    // P T_p^-1: x -> p + R (Rp^-1 x + tp_inv_p)
    let q1 = p.orientation * tp_inv_q;
    let p1 = p.position + p.orientation * tp_inv_p;
    Pose::new(tb.position + tb.orientation * p1, tb.orientation * q1)
}

#[test]
fn results_do_not_depend_on_the_frames() {
    let mut rng = Lcg(77);
    for _ in 0..8 {
        let (p, pose) = instance(&mut rng);
        let tb = Pose::new(
            Vector3::new(rng.next_f64() - 0.5, 2.0 * rng.next_f64(), rng.next_f64()),
            UnitQuaternion::from_euler_angles(
                3.0 * rng.next_f64(),
                rng.next_f64(),
                6.0 * rng.next_f64(),
            ),
        );
        let tp = Pose::new(
            Vector3::new(rng.next_f64(), rng.next_f64() - 0.5, 0.3 * rng.next_f64()),
            UnitQuaternion::from_euler_angles(rng.next_f64(), 2.0 * rng.next_f64(), rng.next_f64()),
        );
        let q = p
            .transformed(&tb, &tp)
            .expect("a rigid change keeps the platform valid");
        let lengths = p.lengths(&pose);
        let a = gs::solve(&p, &lengths, &GsOptions::certified()).unwrap();
        let b = gs::solve(&q, &lengths, &GsOptions::certified()).unwrap();
        assert_eq!(a.solutions.len(), b.solutions.len());
        assert_eq!(a.n_real(), b.n_real());
        assert_eq!(a.complete, b.complete);
        let l = p.scale();
        for s in a.real_solutions() {
            let m = moved_pose(&tb, &tp, &s.pose.unwrap());
            let (_, d) = b.nearest_to(&m, l).expect("real solutions");
            assert!(
                d < 1e-8 * l,
                "a real solution has no image in the moved frames: {d:e}"
            );
        }
        // The moved pose has the same leg lengths in the new description.
        let mp = moved_pose(&tb, &tp, &pose);
        let lq = q.lengths(&mp);
        for n in 0..6 {
            assert!((lq[n] - lengths[n]).abs() < 1e-12);
        }
    }
}

#[test]
fn deltalab_at_random_poses() {
    let robot = Robot::deltalab();
    let platform = GsPlatform::from_robot(&robot);
    let mut rng = Lcg(1234);
    for _ in 0..8 {
        let pose = deltalab_pose(&rng.array::<6>());
        let fk = gs::solve_at_pose(&platform, &pose, &GsOptions::certified()).unwrap();
        let (_, d) = fk
            .nearest_to(&pose, platform.scale())
            .expect("real solutions");
        assert!(d < 1e-9, "the pose is not among the solutions ({d:e})");
        assert!(fk.solutions.len() <= gs::ROOT_COUNT);
        assert!(fk.singular.is_none());
        // The planar, three-fold symmetric DeltaLab robot loses solutions to infinity: the
        // set cannot be proved complete by the root count, and the result must say so.
        if fk.solutions.len() < gs::ROOT_COUNT {
            assert_eq!(fk.complete, Some(false));
        }
        // Planar base and platform: every real pose has its mirror image in the base plane.
        for s in fk.real_solutions() {
            let p = s.pose.unwrap();
            let q = p.orientation.quaternion();
            let mirror = Pose::new(
                Vector3::new(p.position.x, p.position.y, -p.position.z),
                UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q.w, -q.i, -q.j, q.k)),
            );
            let (_, dm) = fk.nearest_to(&mirror, platform.scale()).unwrap();
            assert!(dm < 1e-8, "no mirror image ({dm:e})");
        }
    }
}

/// A planar hexagon of three joint pairs: radius `r`, pair centres at `offset + 120 k` deg, the
/// two joints of a pair `half` deg either side (DeltaLab's layout, other angles).
fn three_fold_hexagon(r: f64, half: f64, offset: f64) -> [Vector3<f64>; 6] {
    core::array::from_fn(|n| {
        let side = if n % 2 == 0 { -half } else { half };
        let t = (offset + 120.0 * (n / 2) as f64 + side).to_radians();
        Vector3::new(r * t.cos(), r * t.sin(), 0.0)
    })
}

/// Where paths go to infinity is set by the joint positions alone (docs/gs.md, "DeltaLab: fewer
/// than 40 finite solutions"): two planar hexagons with the same three-fold symmetry lose paths
/// at every pose and are never claimed complete; moving the platform points off their plane, or
/// the base points in it, gives a general platform again (40 finite solutions, proved complete).
#[test]
fn planar_three_fold_platforms_lose_paths_to_infinity() {
    let base = three_fold_hexagon(0.27, 20.0, 0.0);
    let p = three_fold_hexagon(0.195, 35.0, 60.0);
    // Leg n joins base joint n to the platform joint n - 1 (the DeltaLab pairing).
    let platform: [Vector3<f64>; 6] = core::array::from_fn(|n| p[(n + 5) % 6]);
    let symmetric = GsPlatform::new(base, platform).unwrap();
    let mut rng = Lcg(0x3f01d);
    let mut lost = Vec::new();
    for _ in 0..2 {
        let pose = random_pose(&rng.array::<6>(), 0.3, 0.3);
        let pose = Pose::new(
            pose.position + Vector3::new(0.0, 0.0, 0.35),
            pose.orientation,
        );
        let fk = gs::solve_at_pose(&symmetric, &pose, &GsOptions::certified()).unwrap();
        assert!(fk.at_infinity > 0, "no path at infinity");
        assert_eq!(fk.solutions.len() + fk.at_infinity, gs::ROOT_COUNT);
        assert_eq!(fk.complete, Some(false));
        assert!(fk.nearest_to(&pose, symmetric.scale()).unwrap().1 < 1e-9);
        lost.push(fk.at_infinity);
    }
    assert_eq!(
        lost[0], lost[1],
        "the count at infinity depends on the pose"
    );
    let off_plane: [Vector3<f64>; 6] = core::array::from_fn(|n| {
        platform[n] + Vector3::new(0.0, 0.0, if n % 2 == 0 { 0.03 } else { -0.03 })
    });
    let moved: [Vector3<f64>; 6] = core::array::from_fn(|n| {
        base[n]
            + Vector3::new(
                0.02 * (rng.next_f64() - 0.5),
                0.02 * (rng.next_f64() - 0.5),
                0.0,
            )
    });
    for general in [
        GsPlatform::new(base, off_plane).unwrap(),
        GsPlatform::new(moved, platform).unwrap(),
    ] {
        let pose = Pose::from_position(0.01, 0.02, 0.35);
        let fk = gs::solve_at_pose(&general, &pose, &GsOptions::certified()).unwrap();
        assert_eq!((fk.at_infinity, fk.complete), (0, Some(true)));
    }
}

/// The 1,000-platform run reported in docs/gs.md.
#[test]
#[ignore]
fn thousand_random_platforms() {
    let n = 1000;
    let t = std::time::Instant::now();
    let (complete, found, forty) = run_random(n, 0x5eed_1000);
    let dt = t.elapsed();
    eprintln!(
        "{n} random platforms: proved complete {complete} ({:.1} %), pose found {found}, 40 distinct {forty}, {:.2} ms per certified solve",
        100.0 * complete as f64 / n as f64,
        dt.as_secs_f64() * 1e3 / n as f64
    );
    assert_eq!(found, n);
    assert!(complete * 100 >= 99 * n);
}
