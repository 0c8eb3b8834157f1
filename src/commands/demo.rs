//! `legsight demo`: the main job. The paper's Section V analyses on the DeltaLab default: FK
//! tables at the Section V poses, selection tables for both motions, the simulations, Fig. 4-7
//! style figures in `--out DIR`, and a short printed summary to check against the paper.

use crate::args::{Common, robot_and_camera};
use crate::atomic_file::write_atomic;
use crate::commands::{fk, gsfk, select as select_cmd, simulate as simulate_cmd};
use crate::output::emit;
use crate::plot::servo::write_figures;
use anyhow::{Context, Result};
use legsight_solver::camera::{Camera, EdgeNoise};
use legsight_solver::gs::{self, GsOptions};
use legsight_solver::map::{MapSpec, accuracy_map};
use legsight_solver::select::{self, SelectOptions};
use legsight_solver::servo::{
    CameraNoise, JointMap, SimOptions, Simulation, simulate, simulate_with,
};
use legsight_solver::track::PathKind;
use legsight_solver::{LegSet, Pose, Robot, hidden};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Directory for the figures, CSV files and tables.
    #[arg(long, default_value = "legsight-demo")]
    pub out: PathBuf,
    #[command(flatten)]
    pub common: Common,
}

/// The Section V poses.
fn start() -> Pose {
    Pose::from_position(0.0, 0.0, 0.3)
}
fn goal_1() -> Pose {
    Pose::from_position(-0.1, 0.1, 0.3)
}
fn goal_2() -> Pose {
    Pose::from_position(0.0, -0.06, 0.4)
}

/// Writes `text` to `dir/name` atomically.
fn write_text(dir: &Path, name: &str, text: &str) -> Result<PathBuf> {
    let path = dir.join(name);
    write_atomic(&path, |w| -> Result<()> {
        Ok(w.write_all(text.as_bytes())?)
    })
    .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(path)
}

/// One simulation of the demo, its CSV and figures.
fn run_sim(
    robot: &Robot,
    dir: &Path,
    name: &str,
    legs: &str,
    to: &Pose,
    joint_map: JointMap,
    noise_deg: f64,
) -> Result<Simulation> {
    let legs = LegSet::parse(legs)?;
    let options = SimOptions {
        joint_map,
        noise: noise_deg.to_radians(),
        seed: 1,
        // The paper's Section V does not consider the leg ranges.
        ignore_leg_range: true,
        ..SimOptions::default()
    };
    let sim = simulate(robot, &legs, &start(), to, &options)?;
    simulate_cmd::write_csv(&sim, &dir.join(format!("{name}.csv")))?;
    write_figures(&sim, &dir.join(format!("{name}.png")))?;
    Ok(sim)
}

/// Motion 1 with legs {1,2,4} as a set-point at four sampling periods, against the planned
/// trajectory at the same periods; writes the plan document and its schedule figure.
fn trajectory_demo(robot: &Robot, dir: &Path, summary: &mut String) -> Result<()> {
    use legsight_solver::plan::{PlanDocument, PlanOptions, plan};
    use legsight_solver::servo::{Switching, execute_schedule};
    use legsight_solver::trajectory::Trajectory;
    let trajectory = Trajectory::new(robot, &start(), &[], &goal_1(), 2.0)?;
    let p = plan(robot, &trajectory, &PlanOptions::default())?;
    write_text(
        dir,
        "plan-motion1.json",
        &serde_json::to_string_pretty(&PlanDocument::from_plan(&p))?,
    )?;
    if p.feasible {
        crate::plot::plan::schedule_figure(&p, &dir.join("plan-motion1.png"))?;
    }
    let _ = writeln!(
        summary,
        "\nmotion 1, set-point with legs {{1,2,4}} against the planned 2 s trajectory \
         (lambda 5, 4 s, leg ranges ignored):\n{}",
        crate::commands::plan::table(&p).trim_end()
    );
    let schedule: Vec<(f64, LegSet)> = p
        .segments
        .iter()
        .map(|g| (g.s_start, g.legs.clone()))
        .collect();
    let legs = LegSet::parse("1,2,4")?;
    for dt in [1e-3, 1e-4, 5e-5, 2e-5] {
        let o = SimOptions {
            dt,
            t_end: 4.0,
            ignore_leg_range: true,
            record_every: 0,
            ..SimOptions::default()
        };
        let set = simulate(robot, &legs, &start(), &goal_1(), &o)?;
        let planned = if p.feasible {
            let sim = execute_schedule(robot, &trajectory, &schedule, &o, Switching::Blend)?;
            format!(
                "{} (tracking error up to {:.4} mm)",
                sim.verdict.name(),
                1e3 * sim.max_tracking_error.unwrap_or(f64::NAN)
            )
        } else {
            "no plan".into()
        };
        let _ = writeln!(
            summary,
            "  dt {dt:<7e} set-point {:<19} final {}  |  planned trajectory {planned}",
            set.verdict.name(),
            set.final_pose()
        );
    }
    Ok(())
}

fn sim_line(name: &str, sim: &Simulation) -> String {
    let end = sim.final_pose();
    format!(
        "  {name:<24} {:<20} final {end}  error {:.3} mm / {:.4} deg",
        sim.verdict.name(),
        1e3 * sim.last.position_error,
        sim.last.orientation_error.to_degrees()
    )
}

/// Runs `demo`: each section writes its files into `--out` and adds to the printed summary.
pub fn run(a: &DemoArgs) -> Result<()> {
    let t0 = Instant::now();
    let robot = a.common.robot()?;
    let dir = &a.out;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut summary = String::new();
    let _ = writeln!(
        summary,
        "legsight demo: the paper's Section V on {} (outputs in {})",
        a.common.robot,
        dir.display()
    );
    fk_section(&robot, dir, &mut summary)?;
    gs_section(&robot, dir, &mut summary)?;
    selection_section(&robot, dir, &mut summary)?;
    let noisy = simulation_section(&robot, dir, &mut summary)?;
    camera_section(a, &robot, dir, &noisy, &mut summary)?;
    // A planned trajectory against the set-point (docs/trajectory.md).
    trajectory_demo(&robot, dir, &mut summary)?;
    map_section(&robot, dir)?;
    if let Ok((_, camera)) = robot_and_camera(&a.common, None) {
        camera_accuracy_section(&robot, &camera, dir, &mut summary)?;
    }
    let _ = writeln!(
        summary,
        "\nfigures: fig4-125.png, fig4-135.png (Fig. 4), sim-*.png (Fig. 5), \
         sim-*-trajectory.png (Fig. 6), sim-*-pose-error.png (Fig. 7), plan-motion1.png \
         (schedule), camera-goal2.png (the camera at the goal of motion 2), fig4-camera-125.png, \
         fig4-camera-135.png and camera-eye-125.png (through the camera); tables: \
         fk-section-v.txt, gs-section-v.txt, select-motion1.txt, select-motion2.txt, \
         plan-motion1.json; done in {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    emit(&summary)
}

/// The forward model at the Section V poses (certified), and the paper's second assembly mode.
fn fk_section(robot: &Robot, dir: &Path, summary: &mut String) -> Result<()> {
    let legs_124 = LegSet::parse("1,2,4")?.as_triple().expect("three legs");
    let fk_goal = hidden::solve_at_pose(robot, legs_124, &goal_1())?;
    let cert = hidden::certify(&fk_goal);
    let fk_start = hidden::solve_at_pose(robot, legs_124, &start())?;
    let mut fk_text = String::new();
    let _ = writeln!(fk_text, "Legs {{1,2,4}} at the desired pose {}:", goal_1());
    fk_text.push_str(&fk::table(&fk_goal, Some(&cert)));
    fk_text.push('\n');
    let _ = writeln!(fk_text, "Legs {{1,2,4}} at the start pose {}:", start());
    fk_text.push_str(&fk::table(&fk_start, Some(&hidden::certify(&fk_start))));
    write_text(dir, "fk-section-v.txt", &fk_text)?;
    let _ = writeln!(
        summary,
        "\nFK, legs {{1,2,4}} at {}: {} solutions, {} real, certified complete: {}",
        goal_1(),
        fk_goal.solutions.len(),
        fk_goal.n_real(),
        cert.complete
    );
    // The paper's second assembly mode, as printed (its quaternion is the same rotation as
    // (-0.931, 0.290, 0.101, 0.197)).
    let paper = Pose::try_from_parts([-0.066, 0.090, 0.239], [0.931, -0.290, -0.101, -0.197])?;
    for s in fk_goal.real_solutions() {
        if let Some(p) = s.pose {
            let note = if p.distance_to(&goal_1()) < 1e-9 {
                "the desired pose".to_string()
            } else {
                format!(
                    "the paper's second mode within {:.2} mm and {:.3} deg of its printed digits",
                    1e3 * p.distance_to(&paper),
                    p.angle_to(&paper).to_degrees()
                )
            };
            let _ = writeln!(summary, "  real assembly mode {p}  ({note})");
        }
    }
    Ok(())
}

/// The GS platform's own assembly modes at the desired pose beside the hidden robots' of every
/// leg triple (certified): which hidden modes are not GS modes, and by how much their leg
/// lengths differ (docs/gs.md, docs/paper.md).
fn gs_section(robot: &Robot, dir: &Path, summary: &mut String) -> Result<()> {
    let c = gs::compare_at_pose(robot, &goal_1(), &GsOptions::certified())?;
    write_text(dir, "gs-section-v.txt", &gsfk::compare_table(&c))?;
    let certified =
        c.gs.solutions
            .iter()
            .filter(|s| s.certified == Some(true))
            .count();
    let completeness = match c.gs.complete {
        Some(true) => "proved complete".to_string(),
        _ if c.gs.at_infinity > 0 => format!(
            "{} of the {} paths at infinity, so not proved complete",
            c.gs.at_infinity,
            gs::ROOT_COUNT
        ),
        _ => "not proved complete".to_string(),
    };
    let _ = writeln!(
        summary,
        "
GS platform at {}: {} real assembly modes of {} solutions, {certified} certified \
         ({completeness})",
        goal_1(),
        c.gs.n_real(),
        c.gs.solutions.len()
    );
    let modes: Vec<&gs::HiddenMode> = c.triples.iter().flat_map(|t| &t.modes).collect();
    let differ: Vec<f64> = modes
        .iter()
        .filter(|m| !m.is_gs_mode)
        .map(|m| 1e3 * m.max_length_difference)
        .collect();
    let (lo, hi) = differ.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &d| {
        (lo.min(d), hi.max(d))
    });
    let shared = modes.iter().filter(|m| m.is_gs_mode).count();
    let _ = writeln!(
        summary,
        "  hidden robots of the {} triples: {} real assembly modes, {shared} of them GS modes \
         (the desired pose: {} of them), {} not GS modes (a leg length differs by {lo:.1} to \
         {hi:.1} mm: the encoders tell them apart)",
        c.triples.len(),
        modes.len(),
        modes.iter().filter(|m| m.is_given_pose).count(),
        differ.len()
    );
    Ok(())
}

/// The leg selection for both motions, and the accuracy of {1,2,5} and {1,3,5} at the goal of
/// motion 2.
fn selection_section(robot: &Robot, dir: &Path, summary: &mut String) -> Result<()> {
    for (k, goal) in [(1, goal_1()), (2, goal_2())] {
        let reports = select::select(robot, &start(), &goal, &SelectOptions::default())?;
        let table = select_cmd::table(&reports);
        write_text(
            dir,
            &format!("select-motion{k}.txt"),
            &format!("motion {k}: {} -> {} (servo path)\n{table}", start(), goal),
        )?;
        let feasible: Vec<String> = reports
            .iter()
            .filter(|r| r.feasible)
            .map(|r| r.legs.to_string())
            .collect();
        let _ = writeln!(
            summary,
            "\nselection, motion {k} {} -> {}: {} of 20 triples feasible, best first: {}",
            start(),
            goal,
            feasible.len(),
            feasible.join(" ")
        );
    }
    let motion2_pose_line = select::select(
        robot,
        &start(),
        &goal_2(),
        &SelectOptions {
            path: PathKind::PoseLine,
            ..SelectOptions::default()
        },
    )?;
    let rank = |legs: &str| {
        motion2_pose_line
            .iter()
            .position(|r| r.legs.to_string() == legs)
            .map(|i| i + 1)
            .unwrap_or(0)
    };
    let acc = |legs: &str| {
        motion2_pose_line
            .iter()
            .find(|r| r.legs.to_string() == legs)
            .and_then(|r| r.goal_accuracy)
            .map(|a| a.max_position_error * 1e3)
            .unwrap_or(f64::NAN)
    };
    let _ = writeln!(
        summary,
        "  accuracy at {} (phi = 0.01 deg): {{1,2,5}} {:.3} mm (rank {}), {{1,3,5}} {:.3} mm (rank {})",
        goal_2(),
        acc("{1,2,5}"),
        rank("{1,2,5}"),
        acc("{1,3,5}"),
        rank("{1,3,5}")
    );
    Ok(())
}

/// The six simulations of Section V (leg ranges ignored, as in the paper); returns the three
/// with cone noise (the second simulation).
fn simulation_section(
    robot: &Robot,
    dir: &Path,
    summary: &mut String,
) -> Result<Vec<(&'static str, Simulation)>> {
    let _ = writeln!(
        summary,
        "\nsimulations (lambda 5, dt 1 ms, 10 s, leg ranges ignored):"
    );
    let runs: [(&str, &str, Pose, JointMap, f64); 6] = [
        ("sim-124-base", "1,2,4", goal_1(), JointMap::Base, 0.0),
        ("sim-124-centre", "1,2,4", goal_1(), JointMap::Centre, 0.0),
        ("sim-236-base", "2,3,6", goal_1(), JointMap::Base, 0.0),
        ("sim-125-noise", "1,2,5", goal_2(), JointMap::Base, 0.01),
        ("sim-135-noise", "1,3,5", goal_2(), JointMap::Base, 0.01),
        (
            "sim-all-noise",
            "1,2,3,4,5,6",
            goal_2(),
            JointMap::Base,
            0.01,
        ),
    ];
    let mut noisy = Vec::new();
    for (name, legs, goal, map, noise) in runs {
        let sim = run_sim(robot, dir, name, legs, &goal, map, noise)?;
        let _ = writeln!(summary, "{}", sim_line(name, &sim));
        if noise > 0.0 {
            noisy.push((legs, sim));
        }
    }
    Ok(noisy)
}

/// Standard deviations of the position (mm) and orientation (deg) errors over the last
/// `window` seconds of a run: the spread the noise leaves once the run has converged.
fn spread(sim: &Simulation, window: f64) -> (f64, f64) {
    let tail: Vec<_> = sim
        .samples
        .iter()
        .filter(|s| s.t >= sim.last.t - window)
        .collect();
    let std = |f: &dyn Fn(&legsight_solver::servo::Sample) -> f64| {
        let n = tail.len().max(1) as f64;
        let mean = tail.iter().map(|s| f(s)).sum::<f64>() / n;
        (tail.iter().map(|s| (f(s) - mean).powi(2)).sum::<f64>() / n).sqrt()
    };
    (
        1e3 * std(&|s| s.position_error),
        std(&|s| s.orientation_error).to_degrees(),
    )
}

/// The second simulation again with the directions rebuilt from the noisy limbs of the
/// DeltaLab camera (0.1 px on 50 edge points per limb), beside the cone noise, and the camera
/// image at the goal.
fn camera_section(
    a: &DemoArgs,
    robot: &Robot,
    dir: &Path,
    cone: &[(&str, Simulation)],
    summary: &mut String,
) -> Result<()> {
    let Ok((_, camera)) = robot_and_camera(&a.common, None) else {
        let _ = writeln!(
            summary,
            "
no camera for this robot: the camera runs are skipped"
        );
        return Ok(());
    };
    crate::commands::observe::write_png(
        robot,
        &camera,
        &goal_2(),
        "deltalab",
        &dir.join("camera-goal2.png"),
    )?;
    let _ = writeln!(
        summary,
        "
motion 2 with camera noise (0.1 px on 50 edge points per limb, seed 1) beside the \
         cone (0.01 deg); spread: standard deviation over the last 2 s\n  {:<14}{:<42}| {:<42}",
        "legs", "cone: final error, spread", "camera: final error, spread"
    );
    let cell = |s: &Simulation| {
        let (sp, so) = spread(s, 2.0);
        format!(
            "{:.3} mm {:.4} deg, {:.3} mm {:.4} deg",
            1e3 * s.last.position_error,
            s.last.orientation_error.to_degrees(),
            sp,
            so
        )
    };
    for (legs, cone_sim) in cone {
        let sim = camera_sim(robot, &camera, dir, legs, false)?;
        let _ = writeln!(
            summary,
            "  {:<14}{:<42}| {:<42}{}",
            format!("{{{legs}}}"),
            cell(cone_sim),
            cell(&sim),
            sim.verdict.name()
        );
    }
    // The weighted law on all six legs (docs/camera.md).
    let sim = camera_sim(robot, &camera, dir, "1,2,3,4,5,6", true)?;
    let _ = writeln!(
        summary,
        "  {:<14}{:<42}| {:<42}{}",
        "six, weighted",
        "",
        cell(&sim),
        sim.verdict.name()
    );
    Ok(())
}

/// One camera-noise run of motion 2 observing `legs`, its CSV and figures.
fn camera_sim(
    robot: &Robot,
    camera: &Camera,
    dir: &Path,
    legs: &str,
    weighted: bool,
) -> Result<Simulation> {
    let options = SimOptions {
        ignore_leg_range: true,
        weighted,
        ..SimOptions::default()
    };
    let mut sensor = CameraNoise::new(camera, robot, EdgeNoise::default(), 1);
    if weighted {
        sensor = sensor.with_covariances();
    }
    let set = LegSet::parse(legs)?;
    let sim = simulate_with(robot, &set, &start(), &goal_2(), &options, &mut sensor)?;
    let name = format!(
        "sim-{}-camera{}",
        legs.replace(',', ""),
        if weighted { "-weighted" } else { "" }
    );
    simulate_cmd::write_csv(&sim, &dir.join(format!("{name}.csv")))?;
    write_figures(&sim, &dir.join(format!("{name}.png")))?;
    Ok(sim)
}

/// The Fig. 4 maps of {1,2,5} and {1,3,5}.
fn map_section(robot: &Robot, dir: &Path) -> Result<()> {
    for legs in ["1,2,5", "1,3,5"] {
        let spec = MapSpec::fig4(LegSet::parse(legs)?);
        let map = accuracy_map(robot, &spec, None)?;
        let stem = format!("fig4-{}", legs.replace(',', ""));
        let csv = dir.join(format!("{stem}.csv"));
        write_atomic(&csv, |w| -> Result<()> { Ok(map.write_csv(w)?) })
            .with_context(|| format!("cannot write {}", csv.display()))?;
        crate::plot::map::draw_position_heatmap(&map, &dir.join(format!("{stem}.png")))?;
    }
    Ok(())
}

/// The median of the finite values.
fn median(mut v: Vec<f64>) -> f64 {
    v.retain(|x| x.is_finite());
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Fig. 4 and Fig. 7 through the default DeltaLab camera: the maps of {1,2,5} and {1,3,5} (51 x
/// 51), their medians over the central window against the cone's, the accuracy at the goal of
/// motion 2, and where the camera should stand for {1,2,5} there.
fn camera_accuracy_section(
    robot: &Robot,
    camera: &Camera,
    dir: &Path,
    summary: &mut String,
) -> Result<()> {
    use legsight_solver::camera::accuracy::{CameraErrorModel, LARGE_KAPPA, camera_accuracy};
    use legsight_solver::camera::map::{CameraMapSpec, MapOver, camera_map, legs_centre};
    use legsight_solver::map::GridAxis;
    let model = CameraErrorModel::default();
    let axis = GridAxis::new(-0.15, 0.15, 51)?;
    let _ = writeln!(
        summary,
        "\nthrough the DeltaLab camera (3-sigma ellipses, 0.1 px, 50 points per limb), z = 0.4, \
         |x|, |y| <= 0.1: median max position error (mm), camera / cone of 0.01 deg:"
    );
    let central = |x: f64, y: f64| x.abs() <= 0.1 + 1e-12 && y.abs() <= 0.1 + 1e-12;
    for legs in ["1,2,5", "1,3,5"] {
        let set = LegSet::parse(legs)?;
        let spec = CameraMapSpec {
            x: axis,
            y: axis,
            ..CameraMapSpec::fig4(set.clone())
        };
        let map = camera_map(robot, camera, &spec, None)?;
        let stem = format!("fig4-camera-{}", legs.replace(',', ""));
        let csv = dir.join(format!("{stem}.csv"));
        write_atomic(&csv, |w| -> Result<()> { Ok(map.write_csv(w)?) })
            .with_context(|| format!("cannot write {}", csv.display()))?;
        crate::plot::map::draw_camera_heatmap(&map, LARGE_KAPPA, &dir.join(format!("{stem}.png")))?;
        let mut cone = MapSpec::fig4(set.clone());
        (cone.x, cone.y) = (axis, axis);
        let cone = accuracy_map(robot, &cone, None)?;
        let cam_median = median(
            map.points
                .iter()
                .filter(|p| central(p.x, p.y))
                .map(|p| p.max_position_error)
                .collect(),
        );
        let cone_median = median(
            cone.points
                .iter()
                .filter(|p| central(p.x, p.y))
                .map(|p| p.max_position_error)
                .collect(),
        );
        let goal = camera_accuracy(robot, camera, &set, &goal_2(), &model)?;
        let _ = writeln!(
            summary,
            "  {{{legs}}}: map median {:.2} / {:.4} mm, {} points with a leg not observable; at {}: \
             {:.2} mm (1-sigma {:.2} mm, kappa max {:.1})",
            cam_median * 1e3,
            cone_median * 1e3,
            map.unobservable().count(),
            goal_2(),
            goal.figures.max_position_error * 1e3,
            goal.figures.position_std * 1e3,
            goal.kappa_max
        );
    }
    let pose = goal_2();
    let eye_axis = GridAxis::new(-2.0, 2.0, 31)?;
    let spec = CameraMapSpec {
        legs: LegSet::parse("1,2,5")?,
        over: MapOver::Eye {
            pose,
            eye_z: camera.pose().position.z,
            target: legs_centre(robot, &pose)?,
            up: nalgebra::Vector3::z(),
        },
        x: eye_axis,
        y: eye_axis,
        model,
    };
    let eye = camera_map(robot, camera, &spec, None)?;
    crate::plot::map::draw_camera_heatmap(&eye, LARGE_KAPPA, &dir.join("camera-eye-125.png"))?;
    if let Some(b) = eye
        .points
        .iter()
        .filter(|p| p.observable && p.max_position_error.is_finite())
        .min_by(|p, q| p.max_position_error.total_cmp(&q.max_position_error))
    {
        let _ = writeln!(
            summary,
            "  where the camera should stand for {{1,2,5}} at {pose} (eye at z = {}): best eye \
             ({:.2}, {:.2}) with {:.2} mm; {} of {} eyes lose a leg",
            camera.pose().position.z,
            b.x,
            b.y,
            b.max_position_error * 1e3,
            eye.unobservable().count(),
            eye.points.len()
        );
    }
    Ok(())
}
