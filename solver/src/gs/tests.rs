//! Tests of the whole solve ([`super::solve`]) and its options.

use super::*;
use nalgebra::Vector3;

/// Dietmaier's platform and its lengths.
pub(crate) fn dietmaier() -> (GsPlatform, [f64; 6]) {
    (GsPlatform::dietmaier(), DIETMAIER_LENGTHS)
}

/// A random general platform (base points in a disc of radius 0.3 with |z| <= 0.03, platform
/// points in a disc of radius 0.2, |z| <= 0.02) and a random pose above it.
pub(crate) fn random_instance(rng: &mut rng::SplitMix) -> (GsPlatform, Pose) {
    loop {
        let mut pt = |r: f64, h: f64| {
            let rho = r * rng.uniform().sqrt();
            let t = std::f64::consts::TAU * rng.uniform();
            Vector3::new(rho * t.cos(), rho * t.sin(), h * (rng.uniform() - 0.5))
        };
        let base: [Vector3<f64>; 6] = core::array::from_fn(|_| pt(0.3, 0.06));
        let plat: [Vector3<f64>; 6] = core::array::from_fn(|_| pt(0.2, 0.04));
        let Ok(p) = GsPlatform::new(base, plat) else {
            continue;
        };
        let axis = Vector3::new(
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
            rng.uniform() - 0.5,
        );
        let q = nalgebra::UnitQuaternion::from_scaled_axis(axis * rng.uniform());
        let pos = Vector3::new(
            0.2 * rng.uniform() - 0.1,
            0.2 * rng.uniform() - 0.1,
            0.2 + 0.3 * rng.uniform(),
        );
        return (p, Pose::new(pos, q));
    }
}

#[test]
fn dietmaier_has_40_real_certified_solutions() {
    let (p, l) = dietmaier();
    let fk = solve(&p, &l, &GsOptions::certified()).unwrap();
    assert_eq!(fk.solutions.len(), 40);
    assert_eq!(fk.n_real(), 40);
    assert_eq!(fk.complete, Some(true));
    assert_eq!(fk.at_infinity, 0);
    for s in &fk.solutions {
        assert_eq!(s.certified, Some(true));
        let q = p.lengths(&s.pose.unwrap());
        for n in 0..6 {
            assert!((q[n] - l[n]).abs() < 1e-10, "{q:?}");
        }
    }
    // Uncertified: the same 40 poses, certified flags and completeness left open.
    let un = solve(&p, &l, &GsOptions::default()).unwrap();
    assert_eq!(un.complete, None);
    assert!(un.solutions.iter().all(|s| s.certified.is_none()));
    assert_eq!(un.n_real(), 40);
    for s in un.real_solutions() {
        let (_, d) = fk.nearest_to(&s.pose.unwrap(), p.scale()).unwrap();
        assert!(d < 1e-10);
    }
}

#[test]
fn random_platforms_give_back_their_pose() {
    let mut rng = rng::SplitMix(2024);
    for _ in 0..5 {
        let (p, pose) = random_instance(&mut rng);
        let fk = solve_at_pose(&p, &pose, &GsOptions::certified()).unwrap();
        assert_eq!(fk.complete, Some(true));
        assert_eq!(fk.solutions.len(), ROOT_COUNT);
        let (_, d) = fk.nearest_to(&pose, p.scale()).unwrap();
        assert!(d < 1e-10 * p.scale(), "pose lost ({d:e})");
        // Real solutions first; complex ones come with their conjugates.
        let n_real = fk.n_real();
        assert!(fk.solutions[..n_real].iter().all(|s| s.real));
        for s in &fk.solutions[n_real..] {
            let c = s.position_complex.unwrap().map(|z| z.conj());
            let partner = fk.solutions[n_real..].iter().any(|t| {
                let q = t.position_complex.unwrap();
                (0..3).all(|k| (q[k] - c[k]).norm() < 1e-8 * (1.0 + c[k].norm()))
            });
            assert!(partner, "a complex solution without its conjugate");
        }
    }
}

#[test]
fn the_seed_changes_gamma_not_the_answer() {
    let (p, l) = dietmaier();
    let a = solve(&p, &l, &GsOptions::certified()).unwrap();
    let b = solve(
        &p,
        &l,
        &GsOptions {
            seed: 99,
            ..GsOptions::certified()
        },
    )
    .unwrap();
    assert_eq!(b.complete, Some(true));
    for s in b.real_solutions() {
        let (_, d) = a.nearest_to(&s.pose.unwrap(), p.scale()).unwrap();
        assert!(d < 1e-10);
    }
}

#[test]
fn bad_lengths_are_refused_and_singular_platforms_reported() {
    let (p, _) = dietmaier();
    for bad in [
        [1.0, 1.0, f64::NAN, 1.0, 1.0, 1.0],
        [1.0, 1.0, 0.0, 1.0, 1.0, 1.0],
        [1.0, -1.0, 1.0, 1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0, f64::INFINITY, 1.0, 1.0],
    ] {
        assert!(matches!(
            solve(&p, &bad, &GsOptions::default()),
            Err(GsError::InvalidLengths(_))
        ));
    }
    // Similar planar hexagons with corresponding joints paired: architecturally singular.
    let d = GsPlatform::deltalab();
    let base: [Vector3<f64>; 6] = core::array::from_fn(|n| d.base_point(n));
    let plat = base.map(|a| a * 0.5);
    let sim = GsPlatform::new(base, plat).unwrap();
    let fk = solve(&sim, &[0.3; 6], &GsOptions::certified()).unwrap();
    assert!(fk.singular.unwrap().contains("architecturally singular"));
    assert!(fk.solutions.is_empty());
    assert_eq!(fk.complete, Some(false));
}

#[test]
fn deltalab_loses_solutions_to_infinity_and_says_so() {
    let p = GsPlatform::deltalab();
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let fk = solve_at_pose(&p, &pose, &GsOptions::certified()).unwrap();
    assert!(fk.at_infinity > 0);
    assert!(fk.solutions.len() < ROOT_COUNT);
    assert_eq!(fk.complete, Some(false));
    assert!(fk.solutions.iter().all(|s| s.certified == Some(true)));
    let (_, d) = fk.nearest_to(&pose, p.scale()).unwrap();
    assert!(d < 1e-12);
}
