//! Tests of the accuracy through the camera: the cone limit, Monte-Carlo of the linear model
//! and of the full noisy reconstruction, the k-sigma maximum, the weighted spread.

use super::*;
use crate::accuracy::accuracy;
use crate::camera::{Gaussian, NoiseMode};
use crate::testutil::{Lcg, RandomPose};
use nalgebra::Vector2;
use proptest::prelude::*;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn set(s: &str) -> LegSet {
    LegSet::parse(s).unwrap()
}

/// The tangent covariances of `legs` at `pose` for an edge noise of `sigma_px`.
fn covariances(camera: &Camera, legs: &LegSet, pose: &Pose, sigma_px: f64) -> Vec<Matrix2<f64>> {
    let robot = Robot::deltalab();
    let scene = camera.scene(&robot, pose).unwrap();
    let noise = EdgeNoise::new(sigma_px, 50).unwrap();
    legs.indices()
        .iter()
        .map(|&l| {
            let c = scene.stats(l, &noise).covariance.unwrap();
            tangent_covariance(&c, &scene.state().directions[l])
        })
        .collect()
}

/// The rows `Jc_n / q_n` of leg slot `n` (tangent coordinates from the scaled twist).
fn jc(jac: &ObservedJacobian) -> nalgebra::DMatrix<f64> {
    nalgebra::DMatrix::from_fn(2 * jac.k, 6, |r, c| jac.h[(r, c)] / jac.lengths[r / 2])
}

#[test]
fn isotropic_covariance_gives_the_cone() {
    let robot = Robot::deltalab();
    let phi = 0.01f64.to_radians();
    let k = 3.0;
    let s = phi.sin() / k;
    for (legs, pose) in [
        ("1,2,5", Pose::from_position(0.0, -0.06, 0.4)),
        ("1,3,5", Pose::from_position(0.03, 0.02, 0.35)),
        ("2,3,4,6", Pose::from_position(-0.05, 0.04, 0.38)),
        ("1,2,3,4,5,6", Pose::from_position(0.01, 0.08, 0.33)),
    ] {
        let legs = set(legs);
        let state = crate::kinematics::inverse(&robot, &pose).unwrap();
        let covs: Vec<Matrix2<f64>> = legs
            .indices()
            .iter()
            .map(|&l| {
                let u = state.directions[l];
                let sigma = (Matrix3::identity() - u * u.transpose()) * (s * s);
                tangent_covariance(&sigma, &u)
            })
            .collect();
        let b = error_blocks(&robot, &legs, &pose).unwrap().unwrap();
        let f = ellipse_figures(&b, &covs, k);
        let cone = accuracy(&robot, &legs, &pose, phi).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b;
        assert!(
            close(f.max_position_error, cone.max_position_error),
            "{legs}"
        );
        assert!(close(f.max_orientation_error, cone.max_orientation_error));
        assert!(close(f.bound_position, cone.bound_position));
        assert!(close(f.bound_orientation, cone.bound_orientation));
    }
}

/// Monte-Carlo of the linear model `c_n = L_n z_n`, `z_n ~ N(0, I)`: the rms position and
/// orientation errors of the unweighted and weighted estimates against the closed forms.
#[test]
fn spreads_match_monte_carlo_of_the_linear_model() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let pose = Pose::from_position(0.0, -0.06, 0.4);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut g = Gaussian::new();
    for legs in ["1,2,5", "1,3,5", "1,2,4,6", "1,2,3,4,5,6"] {
        let legs = set(legs);
        let covs = covariances(&camera, &legs, &pose, 1.0);
        let b = error_blocks(&robot, &legs, &pose).unwrap().unwrap();
        let f = ellipse_figures(&b, &covs, 3.0);
        let jac = ObservedJacobian::new(&robot, &legs, &pose).unwrap();
        let j = jc(&jac);
        let w = nalgebra::DMatrix::from_fn(2 * jac.k, 2 * jac.k, |r, c| {
            if r / 2 == c / 2 {
                covs[r / 2].try_inverse().unwrap()[(r % 2, c % 2)]
            } else {
                0.0
            }
        });
        let normal = (j.transpose() * &w * &j).try_inverse().unwrap();
        let (mut sx, mut sw, mut wx, mut ww) = (0.0, 0.0, 0.0, 0.0);
        let n = 20_000;
        for _ in 0..n {
            let c: Vec<Vector2<f64>> = covs
                .iter()
                .map(|cv| sqrt2(cv) * Vector2::new(g.sample(&mut rng), g.sample(&mut rng)))
                .collect();
            let dx: Vector3<f64> = (0..b.k).map(|i| b.position[i] * c[i]).sum();
            let dw: Vector3<f64> = (0..b.k).map(|i| b.orientation[i] * c[i]).sum();
            sx += dx.norm_squared();
            sw += dw.norm_squared();
            let cv = nalgebra::DVector::from_iterator(2 * b.k, c.iter().flat_map(|v| [v.x, v.y]));
            let tau = &normal * j.transpose() * &w * cv;
            wx += tau.rows(0, 3).norm_squared();
            ww += tau.rows(3, 3).norm_squared() / (jac.scale * jac.scale);
        }
        let rms = |v: f64| (v / n as f64).sqrt();
        let within = |mc: f64, want: f64| (mc / want - 1.0).abs() < 0.05;
        assert!(
            within(rms(sx), f.position_std),
            "{legs}: {} vs {}",
            rms(sx),
            f.position_std
        );
        assert!(within(rms(sw), f.orientation_std), "{legs}");
        let (px, pw) = weighted_spread(&jac, &covs).unwrap();
        assert!(within(rms(wx), px), "{legs}: {} vs {px}", rms(wx));
        assert!(within(rms(ww), pw), "{legs}");
    }
}

/// Monte-Carlo of the full noisy reconstruction at 0.1 px: project, perturb the edge points of
/// both limbs, fit, rebuild `u`, and take the first-order pose error of the rebuilt directions.
#[test]
fn spreads_match_monte_carlo_of_noisy_reconstruction() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let model = CameraErrorModel::new(EdgeNoise::new(0.1, 50).unwrap(), 3.0).unwrap();
    let scene = camera.scene(&robot, &pose).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for legs in ["1,2,4", "1,2,3,4,5,6"] {
        let legs = set(legs);
        let a = accuracy_in_scene(&scene, &legs, &pose, &model).unwrap();
        let b = error_blocks(&robot, &legs, &pose).unwrap().unwrap();
        let (mut sx, mut sw) = (0.0, 0.0);
        let n = 4000;
        for _ in 0..n {
            let (mut dx, mut dw) = (Vector3::zeros(), Vector3::zeros());
            for (i, &l) in legs.indices().iter().enumerate() {
                let u = scene.state().directions[l];
                let m = scene
                    .measure_direction(l, model.noise(), NoiseMode::EdgePoints, &mut rng)
                    .unwrap();
                let (e1, e2) = tangent_basis(&u);
                let c = Vector2::new(e1.dot(&m), e2.dot(&m));
                dx += b.position[i] * c;
                dw += b.orientation[i] * c;
            }
            sx += dx.norm_squared();
            sw += dw.norm_squared();
        }
        let rms = |v: f64| (v / n as f64).sqrt();
        let f = a.figures;
        assert!(
            (rms(sx) / f.position_std - 1.0).abs() < 0.1,
            "{legs}: {} vs {}",
            rms(sx),
            f.position_std
        );
        assert!(
            (rms(sw) / f.orientation_std - 1.0).abs() < 0.1,
            "{legs}: {} vs {}",
            rms(sw),
            f.orientation_std
        );
    }
}

#[test]
fn three_legs_weighted_equals_unweighted() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let pose = Pose::from_position(0.02, -0.03, 0.37);
    let legs = set("2,3,6");
    let covs = covariances(&camera, &legs, &pose, 0.1);
    let b = error_blocks(&robot, &legs, &pose).unwrap().unwrap();
    let f = ellipse_figures(&b, &covs, 3.0);
    let jac = ObservedJacobian::new(&robot, &legs, &pose).unwrap();
    let (wx, ww) = weighted_spread(&jac, &covs).unwrap();
    assert!(
        (wx / f.position_std - 1.0).abs() < 1e-9,
        "{wx} {}",
        f.position_std
    );
    assert!((ww / f.orientation_std - 1.0).abs() < 1e-9);
}

#[test]
fn hidden_legs_make_the_figures_infinite() {
    let robot = Robot::deltalab();
    let blind = Camera::deltalab().with_min_segment_px(1e5).unwrap();
    let pose = Pose::from_position(0.0, 0.0, 0.35);
    let a = camera_accuracy(&robot, &blind, &set("1,2,3,4"), &pose, &Default::default()).unwrap();
    assert!(!a.observable && a.legs.iter().all(|l| !l.observable));
    assert!(a.figures.max_position_error.is_infinite() && a.weighted.is_none());
    let seen = camera_accuracy(
        &robot,
        &Camera::deltalab(),
        &set("1,2,3,4"),
        &pose,
        &Default::default(),
    )
    .unwrap();
    assert!(seen.observable && seen.figures.max_position_error.is_finite());
    assert!(seen.kappa_max > 10.0 && seen.legs.len() == 4);
    // The figures are linear in the edge noise, and zero without it.
    let half = CameraErrorModel::new(EdgeNoise::new(0.05, 50).unwrap(), 3.0).unwrap();
    let h = camera_accuracy(&robot, &Camera::deltalab(), &set("1,2,3,4"), &pose, &half).unwrap();
    assert!(
        (2.0 * h.figures.max_position_error / seen.figures.max_position_error - 1.0).abs() < 1e-12
    );
    let zero = CameraErrorModel::new(EdgeNoise::new(0.0, 50).unwrap(), 3.0).unwrap();
    let z = camera_accuracy(&robot, &Camera::deltalab(), &set("1,2,3,4"), &pose, &zero).unwrap();
    assert_eq!(z.figures.max_position_error, 0.0);
    assert_eq!(z.weighted, Some((0.0, 0.0)));
    assert!(CameraErrorModel::new(EdgeNoise::default(), 0.0).is_err());
    assert!(CameraErrorModel::new(EdgeNoise::default(), f64::NAN).is_err());
}

fn all_sets() -> Vec<LegSet> {
    (3..=6)
        .flat_map(|k| LegSet::all_of_size(k).unwrap())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// No linear-model sample drawn inside the k-sigma ellipses (interior and boundary) exceeds
    /// the k-sigma maximum, and the maximum is below the bound.
    #[test]
    fn k_sigma_maximum_is_never_exceeded(seed in 0u64..1_000_000, set_index in 0usize..42) {
        let robot = Robot::deltalab();
        let camera = Camera::deltalab();
        let mut g = Lcg(seed);
        let pose = g.pose_within(0.1, (0.3, 0.42), 0.1, 0.2);
        let legs = &all_sets()[set_index];
        let covs = covariances(&camera, legs, &pose, 0.1);
        let b = error_blocks(&robot, legs, &pose).unwrap().unwrap();
        let k = 3.0;
        let f = ellipse_figures(&b, &covs, k);
        prop_assert!(f.max_position_error <= f.bound_position * (1.0 + 1e-12));
        prop_assert!(f.max_orientation_error <= f.bound_orientation * (1.0 + 1e-12));
        let ls: Vec<Matrix2<f64>> = covs.iter().map(sqrt2).collect();
        for _ in 0..200 {
            let (mut dx, mut dw) = (Vector3::zeros(), Vector3::zeros());
            let boundary = g.next_f64() < 0.5;
            for (i, l) in ls.iter().enumerate().take(b.k) {
                let t = g.range(0.0, std::f64::consts::TAU);
                let r = if boundary { k } else { k * g.next_f64().sqrt() };
                let c = l * Vector2::new(t.cos(), t.sin()) * r;
                dx += b.position[i] * c;
                dw += b.orientation[i] * c;
            }
            prop_assert!(dx.norm() <= f.max_position_error * (1.0 + 1e-9));
            prop_assert!(dw.norm() <= f.max_orientation_error * (1.0 + 1e-9));
        }
    }

    /// The weighted controller's spread is never larger than the unweighted one (Gauss-Markov).
    #[test]
    fn weighted_spread_is_never_larger(seed in 0u64..1_000_000, set_index in 20usize..42) {
        let robot = Robot::deltalab();
        let mut g = Lcg(seed);
        let pose = g.pose_within(0.1, (0.3, 0.42), 0.1, 0.2);
        let legs = &all_sets()[set_index];
        let a = camera_accuracy(&robot, &Camera::deltalab(), legs, &pose, &Default::default()).unwrap();
        let (wx, ww) = a.weighted.unwrap();
        prop_assert!(wx <= a.figures.position_std * (1.0 + 1e-12));
        prop_assert!(ww <= a.figures.orientation_std * (1.0 + 1e-12));
    }
}
