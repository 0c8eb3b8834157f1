use legsight_solver::camera::*;
use legsight_solver::{Pose, Robot};

fn score(robot: &Robot, cam: &Camera) -> (f64, f64, usize) {
    let mut worst = f64::INFINITY;
    let mut kmax: f64 = 0.0;
    let mut bad = 0;
    let mut poses = vec![];
    for i in 0..7 { for j in 0..7 { for z in [0.25, 0.3, 0.35, 0.4, 0.45] {
        poses.push(Pose::from_position(-0.15 + 0.05 * i as f64, -0.15 + 0.05 * j as f64, z));
    }}}
    poses.push(Pose::from_position(0.0, -0.06, 0.4));
    poses.push(Pose::from_position(-0.1, 0.1, 0.3));
    for p in &poses {
        let Ok(scene) = cam.scene(robot, p) else { return (-1.0, 0.0, 999) };
        for leg in 0..6 {
            let v = scene.visibility(leg);
            let m = v.limbs[0].longest_px.min(v.limbs[1].longest_px);
            for l in &v.limbs { match l.in_image { Some((a, b)) if a.abs() < 1e-9 && (b - scene.projection(leg).length).abs() < 1e-9 => {}, _ => { bad += 1; } } }
            if !v.observable { bad += 1; }
            worst = worst.min(m);
            kmax = kmax.max(scene.projection(leg).kappa());
        }
    }
    (worst, kmax, bad)
}

fn main() {
    let robot = Robot::deltalab();
    let mut best = vec![];
    for r in [0.9, 1.0, 1.1] {
        for azd in [180] {
            for h in [0.6, 0.65, 0.7, 0.75] {
              for tz in [0.2] {
                let az = (azd as f64).to_radians();
                let eye = [r * az.cos(), r * az.sin(), h];
                let cam = Camera::new(
                    Intrinsics::new(1280, 1024, 1000.0, 1000.0, 639.5, 511.5).unwrap(),
                    CameraPose::look_at(eye, [0.0, 0.0, tz], [0.0, 0.0, 1.0]).unwrap(),
                    [0.015; 6], (0.0, 1.0), 20.0).unwrap();
                let (w, k, bad) = score(&robot, &cam);
                best.push((w, k, bad, r, azd, h, tz));
              }
            }
        }
    }
    best.sort_by(|a, b| b.0.total_cmp(&a.0));
    for b in best.iter().take(25) { println!("{:?}", b); }
}
