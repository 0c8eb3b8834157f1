//! Certified hidden FK on random instances: soundness of every certificate, completeness rate,
//! and a constructed near-double root.

use legsight_certify::{ComplexInterval, Realness, complex_boxes_disjoint};
use legsight_solver::hidden::{self, CertifiedFk, HiddenFk, NotCertified};
use legsight_solver::{LegSet, LegTriple, Pose, Robot, kinematics};
use legsight_testkit::Lcg;
use nalgebra::{UnitQuaternion, Vector3};
use num_complex::Complex64;

fn random_pose(g: &mut Lcg, z: (f64, f64)) -> Pose {
    Pose::new(
        Vector3::new(g.range(-0.1, 0.1), g.range(-0.1, 0.1), g.range(z.0, z.1)),
        UnitQuaternion::from_euler_angles(
            g.range(-0.35, 0.35),
            g.range(-0.35, 0.35),
            g.range(-0.5, 0.5),
        ),
    )
}

/// A random non-symmetric robot: base points on a perturbed circle of radius ~0.3, platform
/// points on one of radius ~0.2, heights up to a few centimetres.
fn random_robot(g: &mut Lcg) -> Robot {
    loop {
        let base = std::array::from_fn(|i| {
            let a = (i as f64) * std::f64::consts::PI / 3.0 + g.range(-0.4, 0.4);
            let r = g.range(0.22, 0.35);
            Vector3::new(r * a.cos(), r * a.sin(), g.range(-0.03, 0.03))
        });
        let platform = std::array::from_fn(|i| {
            let a = (i as f64) * std::f64::consts::PI / 3.0 + g.range(-0.4, 0.4) + 0.5;
            let r = g.range(0.12, 0.24);
            Vector3::new(r * a.cos(), r * a.sin(), g.range(-0.03, 0.03))
        });
        if let Ok(r) = Robot::new(base, platform, None) {
            return r;
        }
    }
}

fn contains(b: &[ComplexInterval; 3], t: &[Complex64; 3]) -> bool {
    (0..3).all(|m| b[m].contains(t[m]))
}

/// Soundness checks shared by all tests; returns whether the set was proved complete.
fn check(fk: &HiddenFk, cert: &CertifiedFk, what: &str) -> bool {
    assert_eq!(cert.per_solution.len(), fk.solutions.len(), "{what}");
    for (i, (s, c)) in fk.solutions.iter().zip(&cert.per_solution).enumerate() {
        assert_eq!(c.certified, c.reason.is_none(), "{what} #{i}");
        if c.certified {
            let b = c.enclosure.expect("a certified solution has a box");
            assert!(
                contains(&b, &s.t),
                "{what} #{i}: box {b:?} misses the polished solution {:?}",
                s.t
            );
            if s.real {
                assert_eq!(c.realness, Realness::ProvedReal, "{what} #{i}");
                assert!(b.iter().all(|z| z.im.lo() == 0.0 && z.im.hi() == 0.0));
            } else {
                assert_eq!(c.realness, Realness::ProvedNonReal, "{what} #{i}");
            }
        }
    }
    for i in 0..cert.per_solution.len() {
        for j in i + 1..cert.per_solution.len() {
            let (a, b) = (&cert.per_solution[i], &cert.per_solution[j]);
            if a.certified && b.certified {
                assert!(
                    complex_boxes_disjoint(&a.enclosure.unwrap(), &b.enclosure.unwrap()),
                    "{what}: certified boxes {i} and {j} overlap"
                );
            }
        }
    }
    if cert.complete {
        assert_eq!(fk.solutions.len(), 8, "{what}");
        assert_eq!(cert.n_certified(), 8, "{what}");
        assert!(cert.report.complete && cert.incomplete.is_none());
    } else {
        assert!(cert.incomplete.is_some());
    }
    cert.complete
}

#[test]
fn random_deltalab_instances_are_sound_and_mostly_complete() {
    let robot = Robot::deltalab();
    let triples = LegSet::all_of_size(3).unwrap();
    let mut g = Lcg(2024);
    let n = 2000;
    let mut complete = 0;
    for case in 0..n {
        let pose = random_pose(&mut g, (0.25, 0.45));
        let legs = triples[case % 20].as_triple().unwrap();
        let fk = hidden::solve_at_pose(&robot, legs, &pose).unwrap();
        let cert = hidden::certify(&fk);
        let ok = check(&fk, &cert, &format!("deltalab case {case}"));
        if !ok {
            let why: Vec<String> = cert
                .per_solution
                .iter()
                .zip(&fk.solutions)
                .filter_map(|(c, s)| c.reason.map(|r| format!("{r} (rcond {:.1e})", s.rcond)))
                .collect();
            eprintln!("deltalab case {case} not complete: {why:?}");
        }
        complete += ok as usize;
    }
    let rate = complete as f64 / n as f64;
    eprintln!(
        "DeltaLab: {complete}/{n} proved complete ({:.2}%)",
        100.0 * rate
    );
    assert!(rate >= 0.95, "completeness rate {rate}");
}

#[test]
fn random_general_robots_are_sound_and_mostly_complete() {
    let mut g = Lcg(99);
    let triples = LegSet::all_of_size(3).unwrap();
    let n = 2000;
    let (mut complete, mut solved) = (0, 0);
    for case in 0..n {
        let robot = random_robot(&mut g);
        let pose = random_pose(&mut g, (0.3, 0.5));
        let legs = triples[case % 20].as_triple().unwrap();
        let Ok(fk) = hidden::solve_at_pose(&robot, legs, &pose) else {
            continue;
        };
        solved += 1;
        let cert = hidden::certify(&fk);
        complete += check(&fk, &cert, &format!("general case {case}")) as usize;
    }
    let rate = complete as f64 / solved as f64;
    eprintln!(
        "general robots: {complete}/{solved} proved complete ({:.2}%)",
        100.0 * rate
    );
    assert!(solved >= n * 9 / 10);
    assert!(rate >= 0.95, "completeness rate {rate}");
}

/// Directions along a path between two observations, normalised.
fn directions_at(u0: &[Vector3<f64>; 3], u1: &[Vector3<f64>; 3], s: f64) -> [Vector3<f64>; 3] {
    std::array::from_fn(|m| (u0[m] * (1.0 - s) + u1[m] * s).normalize())
}

/// Smallest distance (metres, max-norm over the three t_m) between two real solutions.
fn closest_real_pair(fk: &HiddenFk) -> Option<(usize, usize, f64)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for i in 0..fk.solutions.len() {
        for j in i + 1..fk.solutions.len() {
            let (a, b) = (&fk.solutions[i], &fk.solutions[j]);
            if a.real && b.real {
                let d = (0..3).map(|m| (a.t[m] - b.t[m]).norm()).fold(0.0, f64::max);
                if best.is_none_or(|x| d < x.2) {
                    best = Some((i, j, d));
                }
            }
        }
    }
    best
}

#[test]
fn near_double_root_is_never_falsely_certified() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let mut g = Lcg(5);
    let mut found = 0;
    let mut attempts = 0;
    let mut closest = f64::INFINITY;
    while found < 3 && attempts < 400 {
        attempts += 1;
        let p0 = random_pose(&mut g, (0.25, 0.45));
        let p1 = random_pose(&mut g, (0.25, 0.45));
        let d0 = kinematics::inverse(&robot, &p0).unwrap().directions;
        let d1 = kinematics::inverse(&robot, &p1).unwrap().directions;
        let u0 = legs.0.map(|i| d0[i]);
        let u1 = legs.0.map(|i| d1[i]);
        let count =
            |s: f64| hidden::solve(&robot, legs, &directions_at(&u0, &u1, s)).map(|fk| fk.n_real());
        let (Ok(n0), Ok(n1)) = (count(0.0), count(1.0)) else {
            continue;
        };
        if n0 == n1 {
            continue;
        }
        // Bisect on the change of the real count until the two parameters are adjacent floats.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let nlo = n0;
        for _ in 0..80 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            match count(mid) {
                Ok(n) if n == nlo => lo = mid,
                Ok(_) => hi = mid,
                Err(_) => break,
            }
        }
        found += 1;
        // Both sides of the transition, and points just beside it.
        for s in [lo, hi, lo - (hi - lo) * 4.0, hi + (hi - lo) * 4.0] {
            let Ok(fk) = hidden::solve(&robot, legs, &directions_at(&u0, &u1, s)) else {
                continue;
            };
            let cert = hidden::certify(&fk);
            check(&fk, &cert, &format!("near-double s={s}"));
            if let Some((i, j, d)) = closest_real_pair(&fk) {
                if d > 0.0 {
                    closest = closest.min(d);
                }
                let (a, b) = (&cert.per_solution[i], &cert.per_solution[j]);
                eprintln!(
                    "s={s:.17}: n_real={} closest real pair {d:.2e} m, certified {}/{}, complete {}",
                    fk.n_real(),
                    a.certified,
                    b.certified,
                    cert.complete
                );
                if a.certified && b.certified {
                    // Only if the proof separates them: disjoint boxes narrower than their gap.
                    let (ba, bb) = (a.enclosure.unwrap(), b.enclosure.unwrap());
                    assert!(complex_boxes_disjoint(&ba, &bb));
                    let w = ba
                        .iter()
                        .chain(&bb)
                        .map(|z| z.re.width().max(z.im.width()))
                        .fold(0.0, f64::max);
                    assert!(w < d, "boxes ({w:.1e}) wider than the gap ({d:.1e})");
                }
            }
        }
    }
    assert!(found >= 1, "no transition of the real count found");
    eprintln!("closest distinct real pair reached: {closest:.2e} m");
    assert!(
        closest < 1e-6,
        "the bisection did not reach a near-double root"
    );
}

#[test]
fn duplicated_solution_is_not_certified_twice() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let mut fk = hidden::solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
    assert!(hidden::certify(&fk).complete);
    // The solver "loses" solution 2 and reports solution 1 twice (slightly moved).
    let mut dup = fk.solutions[0];
    dup.t[0] += Complex64::new(1e-13, 0.0);
    fk.solutions[1] = dup;
    let cert = hidden::certify(&fk);
    assert!(!cert.complete);
    assert!(!cert.per_solution[0].certified && !cert.per_solution[1].certified);
    assert_eq!(
        cert.per_solution[1].reason,
        Some(NotCertified::Overlaps { other: 0 })
    );
    assert!(cert.per_solution[2..].iter().all(|c| c.certified));
    check(&fk, &cert, "duplicate");
}

#[test]
fn wrong_realness_flag_is_not_certified() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let mut fk = hidden::solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
    let last = fk.solutions.len() - 1;
    assert!(!fk.solutions[last].real);
    fk.solutions[0].real = false;
    fk.solutions[last].real = true;
    let cert = hidden::certify(&fk);
    assert!(!cert.complete);
    assert_eq!(
        cert.per_solution[0].reason,
        Some(NotCertified::RealnessDisagrees {
            reported_real: false
        })
    );
    assert_eq!(
        cert.per_solution[last].reason,
        Some(NotCertified::RealnessDisagrees {
            reported_real: true
        })
    );
}

#[test]
fn section_v_boxes_are_tight_in_metres() {
    let robot = Robot::deltalab();
    let legs = LegTriple::from_one_based([1, 2, 4]).unwrap();
    let fk = hidden::solve_at_pose(&robot, legs, &Pose::from_position(-0.1, 0.1, 0.3)).unwrap();
    let cert = hidden::certify(&fk);
    assert!(cert.complete);
    for c in &cert.per_solution {
        let b = c.enclosure.unwrap();
        assert!(
            b.iter()
                .all(|z| z.re.width() < 1e-12 && z.im.width() < 1e-12)
        );
    }
}
