//! Tests of the camera as a whole: the DeltaLab default camera, occlusion, the covariance
//! against Monte-Carlo, camera files.

use super::*;
use crate::kinematics;
use crate::testutil::{Lcg, RandomPose};
use approx::assert_relative_eq;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn camera_at(eye: [f64; 3], target: [f64; 3], r: f64) -> Camera {
    Camera::new(
        Intrinsics::new(1280, 1024, 1000.0, 1000.0, 639.5, 511.5).unwrap(),
        CameraPose::look_at(eye, target, [0.0, 0.0, 1.0]).unwrap(),
        [r; 6],
        (0.0, 1.0),
        20.0,
    )
    .unwrap()
}

/// A camera 1.3 m from the axis at a random azimuth and height, looking at the workspace, with
/// leg radii of 10 to 30 mm, and a random workspace pose (legs often hidden).
fn random_view(rng: &mut Lcg) -> (Camera, Pose) {
    let az = rng.range(0.0, std::f64::consts::TAU);
    let eye = [1.3 * az.cos(), 1.3 * az.sin(), rng.range(0.1, 0.9)];
    let camera = camera_at(eye, [0.0, 0.0, 0.2], rng.range(0.01, 0.03));
    (camera, rng.pose_within(0.12, (0.27, 0.43), 0.15, 0.25))
}

/// The Section V workspace: `x, y` in `[-0.15, 0.15]` (step 0.025), `z` in `[0.25, 0.45]`
/// (step 0.025), identity orientation, and the Section V poses.
fn section_v_workspace() -> Vec<Pose> {
    let mut poses = Vec::new();
    for i in 0..=12 {
        for j in 0..=12 {
            for k in 0..=8 {
                poses.push(Pose::from_position(
                    -0.15 + 0.025 * i as f64,
                    -0.15 + 0.025 * j as f64,
                    0.25 + 0.025 * k as f64,
                ));
            }
        }
    }
    poses.push(Pose::from_position(0.0, 0.0, 0.3));
    poses.push(Pose::from_position(-0.1, 0.1, 0.3));
    poses.push(Pose::from_position(0.0, -0.06, 0.4));
    poses
}

#[test]
fn deltalab_camera_sees_all_legs_over_the_workspace() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let mut worst = f64::INFINITY;
    for pose in section_v_workspace() {
        let scene = camera.scene(&robot, &pose).unwrap();
        for leg in 0..6 {
            let v = scene.visibility(leg);
            assert!(v.observable, "leg {} at {pose}: {v:?}", leg + 1);
            worst = worst.min(v.limbs[0].longest_px.min(v.limbs[1].longest_px));
            // The whole robot is in the image: only occlusion shortens a limb.
            for l in &v.limbs {
                let (a, b) = l.in_image.unwrap();
                assert!(a.abs() < 1e-12 && (b - scene.projection(leg).length).abs() < 1e-12);
            }
        }
    }
    // A margin over min_segment_px = 20 px.
    assert!(worst > 60.0, "{worst}");
}

/// Legs 1 and 4 parallel (vertical) and in line with the camera: leg 4 hides leg 1 wholly.
#[test]
fn a_limb_hidden_by_another_leg_is_reported_hidden() {
    let hex: [Vector3<f64>; 6] = std::array::from_fn(|n| {
        let a = std::f64::consts::PI / 3.0 * n as f64;
        Vector3::new(0.3 * a.cos(), 0.3 * a.sin(), 0.0)
    });
    let robot = Robot::new(hex, hex, None).unwrap();
    let pose = Pose::from_position(0.0, 0.0, 0.4);
    let camera = camera_at([-1.5, 0.0, 0.2], [0.0, 0.0, 0.2], 0.015);
    let scene = camera.scene(&robot, &pose).unwrap();
    let v1 = scene.visibility(0);
    assert!(!v1.observable);
    for l in &v1.limbs {
        assert!(l.in_image.is_some());
        assert!(l.visible.is_empty(), "{l:?}");
        assert_eq!(l.occluded_by, 1 << 3);
    }
    assert_eq!(v1.visible_fraction, 0.0);
    let v4 = scene.visibility(3);
    assert!(v4.observable && v4.visible_fraction == 1.0);
    let stats = scene.stats(0, &EdgeNoise::default());
    assert!(!stats.observable && stats.covariance.is_none());
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let e = scene
        .measure_direction(0, &EdgeNoise::default(), NoiseMode::EdgePoints, &mut rng)
        .unwrap_err();
    assert!(e.to_string().contains("not observable: leg 1"), "{e}");
    // Moved sideways by 4 cm the camera sees both again, each limb partly hidden.
    let camera = camera_at([-1.5, 0.04, 0.2], [0.0, 0.04, 0.2], 0.015);
    let scene = camera.scene(&robot, &pose).unwrap();
    let v1 = scene.visibility(0);
    assert!(v1.limbs.iter().any(|l| l.occluded_by == 1 << 3));
}

/// `measure_direction_and_stats` gives what `measure_direction` then `stats` give (the same
/// draws, the same stats, the same error), on random cameras and poses with hidden legs.
#[test]
fn measure_direction_and_stats_is_the_two_calls() {
    let robot = Robot::deltalab();
    let noise = EdgeNoise::default();
    let mut rng = Lcg(21);
    let (mut both, mut refused) = (0, 0);
    for _ in 0..60 {
        let (camera, pose) = random_view(&mut rng);
        let scene = camera.scene(&robot, &pose).unwrap();
        for leg in 0..6 {
            for mode in [NoiseMode::EdgePoints, NoiseMode::Linearised] {
                let mut r1 = ChaCha8Rng::seed_from_u64(leg as u64);
                let mut r2 = ChaCha8Rng::seed_from_u64(leg as u64);
                let one = scene.measure_direction(leg, &noise, mode, &mut r1);
                let two = scene.measure_direction_and_stats(leg, &noise, mode, &mut r2);
                match (one, two) {
                    (Ok(u), Ok((v, stats))) => {
                        assert_eq!(u, v);
                        assert_eq!(stats, scene.stats(leg, &noise));
                        both += 1;
                    }
                    (Err(a), Err(b)) => {
                        assert_eq!(a.to_string(), b.to_string());
                        refused += 1;
                    }
                    (a, b) => panic!("{a:?} vs {b:?}"),
                }
            }
        }
    }
    assert!(both > 100 && refused > 0, "{both} {refused}");
}

/// The occluded pieces agree with a dense brute-force check of every limb point.
#[test]
fn occlusion_intervals_match_brute_force() {
    let robot = Robot::deltalab();
    let mut rng = Lcg(4);
    let mut checked = 0;
    for _ in 0..150 {
        let (camera, pose) = random_view(&mut rng);
        let scene = camera.scene(&robot, &pose).unwrap();
        for leg in 0..6 {
            let v = scene.visibility(leg);
            let p = scene.projection(leg);
            for (j, l) in v.limbs.iter().enumerate() {
                let Some((a, b)) = l.in_image else { continue };
                if l.occluded_by == 0 {
                    continue;
                }
                checked += 1;
                let m = 20_000;
                let mut hidden_len = 0.0;
                for i in 0..m {
                    let s = a + (b - a) * (i as f64 + 0.5) / m as f64;
                    let x = p.limb_point(j, s);
                    let hidden = (0..6)
                        .filter(|&o| o != leg)
                        .any(|o| visibility::ray_hits_cylinder(&x, scene.projection(o)));
                    if hidden {
                        hidden_len += (b - a) / m as f64;
                    }
                }
                let computed = (b - a) - l.visible.total();
                // Within one brute-force step per interval boundary.
                assert!(
                    (computed - hidden_len).abs() < 4.0 * (b - a) / m as f64,
                    "leg {} limb {}: {computed} vs {hidden_len}",
                    leg + 1,
                    j + 1
                );
            }
        }
    }
    assert!(checked > 20, "{checked}");
}

/// `observe` directions are the true ones; kappa, d and the limbs agree with the geometry.
#[test]
fn observe_matches_the_geometry() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let state = kinematics::inverse(&robot, &pose).unwrap();
    let scene = camera.scene(&robot, &pose).unwrap();
    for obs in scene.observe(&EdgeNoise::default()) {
        let leg = obs.projection.leg;
        assert_relative_eq!(
            obs.direction.unwrap(),
            state.directions[leg],
            epsilon = 1e-12
        );
        let a = camera.pose().point_to_camera(&robot.base_point(leg));
        let u = camera.pose().vector_to_camera(&state.directions[leg]);
        assert_relative_eq!(obs.stats.distance, a.cross(&u).norm(), epsilon = 1e-12);
        assert_relative_eq!(obs.stats.kappa, a.cross(&u).norm() / 0.03, epsilon = 1e-12);
        let cov = obs.stats.covariance.unwrap();
        // Rank 2, orthogonal to u, symmetric positive semi-definite.
        assert!((cov * state.directions[leg]).norm() < 1e-12 * cov.norm());
        let eig = cov.symmetric_eigenvalues();
        let mut e: Vec<f64> = eig.iter().copied().collect();
        e.sort_by(f64::total_cmp);
        assert!(e[0].abs() < 1e-12 * e[2] && e[1] > 0.0);
        let (si, sd) = (
            obs.stats.sigma_in_image.unwrap(),
            obs.stats.sigma_depth.unwrap(),
        );
        assert_relative_eq!(si * si + sd * sd, cov.trace(), max_relative = 1e-10);
        assert!(sd > 10.0 * si, "{sd} {si}");
        // Limb end pixels lie on the lines.
        for j in 0..2 {
            let line = obs.lines[j].unwrap();
            for &(s0, s1) in obs.visibility.limbs[j].visible.as_slice() {
                let [p0, p1] =
                    visibility::piece_pixels(camera.intrinsics(), &obs.projection, j, (s0, s1));
                assert!(line.distance(&p0).abs() < 1e-9 && line.distance(&p1).abs() < 1e-9);
            }
        }
    }
}

/// The numpy reference of docs/camera.md: camera 1.75 m away, f = 1000 px, r = 15 mm, 0.1 px on 50
/// points: about 10 mrad, almost all in depth; in the image about 1/(2 kappa cos th) of it.
#[test]
fn numpy_reference_magnitudes() {
    let robot = Robot::deltalab();
    let pose = Pose::from_position(0.0, 0.0, 0.3);
    let state = kinematics::inverse(&robot, &pose).unwrap();
    let leg = 0;
    let mid = (robot.base_point(leg) + state.platform_points[leg]) * 0.5;
    let u = state.directions[leg];
    let side = u.cross(&Vector3::z()).normalize();
    let eye = mid + side * 1.75;
    let camera = camera_at(eye.into(), mid.into(), 0.015);
    let scene = camera.scene(&robot, &pose).unwrap();
    let st = scene.stats(leg, &EdgeNoise::default());
    let sd = st.sigma_depth.unwrap();
    let si = st.sigma_in_image.unwrap();
    assert_relative_eq!(st.kappa, 1.75 / 0.03, max_relative = 1e-9);
    assert!(sd > 5e-3 && sd < 2e-2, "depth {sd}");
    assert!(si < sd / 50.0, "image {si}");
}

/// Monte-Carlo spread of the rebuilt direction against the linearised covariance, 0.1 px:
/// within 5 % on both principal standard deviations, with both samplers.
#[test]
fn monte_carlo_spread_matches_the_covariance() {
    let robot = Robot::deltalab();
    let camera = Camera::deltalab();
    let noise = EdgeNoise::default();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for pose in [
        Pose::from_position(-0.1, 0.1, 0.3),
        Pose::from_position(0.12, -0.05, 0.42),
    ] {
        let scene = camera.scene(&robot, &pose).unwrap();
        for leg in 0..6 {
            let st = scene.stats(leg, &noise);
            let p = scene.projection(leg);
            let r = &camera.pose().rotation;
            let (ed, ei) = (r * p.w, r * p.h_hat);
            let u0 = scene.state().directions[leg];
            let fits = scene.limb_fits(leg, &noise).unwrap();
            for mode in [NoiseMode::EdgePoints, NoiseMode::Linearised] {
                let m = 20_000;
                let (mut sd2, mut si2, mut sdi) = (0.0, 0.0, 0.0);
                for _ in 0..m {
                    let lines = measure_fits(&fits, &noise, mode, &mut rng);
                    let u = camera
                        .rebuild(&robot, leg, &[lines[0].to_array(), lines[1].to_array()])
                        .unwrap()
                        .direction;
                    let du = u - u0;
                    sd2 += du.dot(&ed).powi(2);
                    si2 += du.dot(&ei).powi(2);
                    sdi += du.dot(&ed) * du.dot(&ei);
                }
                let (sd, si) = ((sd2 / m as f64).sqrt(), (si2 / m as f64).sqrt());
                let cov = st.covariance.unwrap();
                let want_d = ed.dot(&(cov * ed)).sqrt();
                let want_i = ei.dot(&(cov * ei)).sqrt();
                let ctx = format!("leg {} at {pose}, {mode:?}", leg + 1);
                assert!(
                    (sd / want_d - 1.0).abs() < 0.05,
                    "{ctx}: depth {sd} vs {want_d}"
                );
                assert!(
                    (si / want_i - 1.0).abs() < 0.05,
                    "{ctx}: image {si} vs {want_i}"
                );
                let want_di = ed.dot(&(cov * ei));
                assert!(
                    (sdi / m as f64 - want_di).abs() < 0.05 * want_d * want_i,
                    "{ctx}: cross"
                );
                assert_relative_eq!(
                    st.sigma_depth.unwrap().powi(2) + st.sigma_in_image.unwrap().powi(2),
                    want_d * want_d + want_i * want_i,
                    max_relative = 1e-9
                );
            }
        }
    }
}

#[test]
fn camera_inside_a_leg_cylinder_is_an_error() {
    let robot = Robot::deltalab();
    let pose = Pose::from_position(0.0, 0.0, 0.3);
    let state = kinematics::inverse(&robot, &pose).unwrap();
    // The camera on the axis of leg 2, 1 m below its base joint, looking at the platform.
    let eye = robot.base_point(1) - state.directions[1] * 1.0;
    let camera = camera_at(eye.into(), [0.0, 0.0, 0.3], 0.015);
    let e = camera.scene(&robot, &pose).unwrap_err();
    assert!(
        e.to_string().contains("inside the cylinder of leg 2"),
        "{e}"
    );
}

const TOP: &str = "width = 640\nheight = 480\nfx = 500.0\neye = [-1.0, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.02\n";

#[test]
fn camera_files_in_all_forms() {
    let top = Camera::from_str_with_format(TOP, None).unwrap();
    assert_eq!(top.intrinsics().fy, 500.0);
    assert_eq!(top.intrinsics().cx, 319.5);
    assert_eq!(top.intrinsics().cy, 239.5);
    assert_eq!(top.min_segment_px(), 20.0);
    assert_eq!(top.visible_extent(), (0.0, 1.0));
    let nested = Camera::from_str_with_format(&format!("[camera]\n{TOP}"), None).unwrap();
    assert_eq!(nested, top);
    let json = r#"{"width": 640, "height": 480, "fx": 500.0, "eye": [-1.0, 0.0, 0.5], "target": [0.0, 0.0, 0.2], "leg_radius": 0.02}"#;
    assert_eq!(Camera::from_str_with_format(json, None).unwrap(), top);
    let json_nested = format!("{{\"camera\": {json}}}");
    assert_eq!(
        Camera::from_str_with_format(&json_nested, None).unwrap(),
        top
    );
    // A robot file with a [camera] table: a robot file and a camera file at once.
    let robot_file = format!(
        "leg_range = [0.345, 0.485]\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n[camera]\n{TOP}"
    );
    assert_eq!(
        Camera::from_str_with_format(&robot_file, None).unwrap(),
        top
    );
    assert_eq!(
        Robot::from_str_with_format(&robot_file, None).unwrap(),
        Robot::deltalab()
    );
    // Position + quaternion: the same pose.
    let q = top.pose().quaternion();
    let p = top.pose().position;
    let pq = format!(
        "width = 640\nheight = 480\nfx = 500.0\nposition = [{}, {}, {}]\nquaternion = [{}, {}, {}, {}]\nleg_radii = [0.02, 0.02, 0.02, 0.02, 0.02, 0.02]\n",
        p.x, p.y, p.z, q[0], q[1], q[2], q[3]
    );
    let c = Camera::from_str_with_format(&pq, None).unwrap();
    assert_relative_eq!(c.pose().rotation, top.pose().rotation, epsilon = 1e-12);
    // The DeltaLab default parses from its documented text.
    let d = Camera::from_spec("deltalab").unwrap();
    assert_eq!(
        d,
        Camera::from_str_with_format(DELTALAB_CAMERA_TOML, None).unwrap()
    );
    let rel = "width = 100\nheight = 100\nfx = 100.0\nfy = 90.0\ncx = 10.0\ncy = 20.0\neye = [0.0, -1.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\nup = [0.0, 0.0, 1.0]\nleg_radius = 0.01\nvisible_extent = [0.1, 0.9]\nmin_segment_px = 5.0\n";
    let c = Camera::from_str_with_format(rel, None).unwrap();
    assert_eq!(c.visible_extent(), (0.1, 0.9));
    assert_eq!(
        (c.intrinsics().fy, c.intrinsics().cx, c.intrinsics().cy),
        (90.0, 10.0, 20.0)
    );
}

#[test]
fn bad_camera_files_are_refused() {
    let with = |from: &str, to: &str| TOP.replace(from, to);
    let cases: Vec<(String, &str)> = vec![
        (with("fx = 500.0", "fx = 0.0"), "focal length fx must be finite and positive"),
        (with("fx = 500.0", "fx = -3.0"), "focal length fx"),
        (with("fx = 500.0", "fx = 500.0\nfy = -1.0"), "focal length fy"),
        (with("width = 640", "width = 0"), "image size must be at least 1 x 1 px"),
        (with("height = 480", "height = -5"), "malformed TOML camera file"),
        (with("target = [0.0, 0.0, 0.2]", "target = [-1.0, 0.0, 0.5]"), "coincide"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nup = [1.0, 0.0, -0.3]"), "parallel to the optical axis"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nup = [0.0, 0.0, 0.0]"), "up vector is zero"),
        (with("leg_radius = 0.02", "leg_radius = -0.02"), "radius of leg 1 must be finite and positive"),
        (with("leg_radius = 0.02", "leg_radius = 0.0"), "radius of leg 1"),
        (with("leg_radius = 0.02", "leg_radii = [0.02, 0.02, 0.0, 0.02, 0.02, 0.02]"), "radius of leg 3"),
        (with("leg_radius = 0.02", "leg_radii = [0.02, 0.02]"), "invalid length 2"),
        (with("leg_radius = 0.02\n", ""), "needs `leg_radius` or `leg_radii`"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nleg_radii = [1, 1, 1, 1, 1, 1]"), "only one of"),
        (with("eye = [-1.0, 0.0, 0.5]\n", ""), "needs `eye`"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nposition = [0.0, 0.0, 0.0]"), "not both"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nvisible_extent = [0.5, 0.2]"), "visible_extent"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nmin_segment_px = -1.0"), "min_segment_px"),
        (with("leg_radius = 0.02", "leg_radius = 0.02\nfoo = 1"), "unknown field"),
        (with("fx = 500.0", "fx = nan"), "focal length fx"),
        (with("eye = [-1.0, 0.0, 0.5]", "eye = [-1.0, 0.0, inf]"), "not finite"),
        ("width = 10\nheight = 10\nfx = 1.0\nposition = [0.0, 0.0, 0.0]\nquaternion = [2.0, 0.0, 0.0, 0.0]\nleg_radius = 0.1\n".into(), "not unit"),
        ("".into(), "needs `width`"),
        ("[camera]\nwidth = 3\n".into(), "needs `height`"),
        ("{\"camera\": 3}".into(), "malformed JSON camera file"),
        ("[1, 2]".into(), "malformed TOML"),
    ];
    for (text, key) in cases {
        let e = Camera::from_str_with_format(&text, None)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("invalid camera: "), "{e}");
        assert!(e.contains(key), "{key:?} not in {e:?} for {text:?}");
        assert!(!e.contains('\n'), "{e}");
    }
    let e = Camera::from_spec("/nonexistent/cam.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("cannot read camera file"), "{e}");
}

/// The camera pose conventions: look-at axes, position + quaternion, frames.
#[test]
fn pose_conventions() {
    let c = camera_at([-1.2, 0.0, 0.55], [0.0, 0.0, 0.2], 0.015);
    let r = c.pose().rotation;
    assert_relative_eq!(r.transpose() * r, Matrix3::identity(), epsilon = 1e-15);
    assert_relative_eq!(r.determinant(), 1.0, epsilon = 1e-15);
    // The target projects to the principal point; a point above it appears higher (smaller v).
    let k = c.intrinsics();
    let t = c.pose().point_to_camera(&Vector3::new(0.0, 0.0, 0.2));
    let px = k.pixel(&t);
    assert_relative_eq!(px.x, 639.5, epsilon = 1e-9);
    assert_relative_eq!(px.y, 511.5, epsilon = 1e-9);
    let above = k.pixel(&c.pose().point_to_camera(&Vector3::new(0.0, 0.0, 0.3)));
    assert!(above.y < px.y);
    // Seen from -x looking at +x with z up, the base +y axis is to the left (smaller u).
    let left = k.pixel(&c.pose().point_to_camera(&Vector3::new(0.0, 0.1, 0.2)));
    assert!(left.x < px.x);
    // Round trip through position + quaternion.
    let pq = CameraPose::from_position_quaternion(c.pose().position.into(), c.pose().quaternion())
        .unwrap();
    assert_relative_eq!(pq.rotation, r, epsilon = 1e-12);
}
