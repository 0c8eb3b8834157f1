//! `legsight simulate` (docs/cli.md, `simulate`): the visual servo on the real six-leg robot
//! (the paper's Figs. 5-7), its JSON, CSV and figures, its summary, and its bad input.

use crate::runner::{fails, json, legsight, ok};
use crate::track::{FROM, GOAL};

#[test]
fn simulate_json_csv_and_figures() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let csv = dir.join("sim.csv");
    let png = dir.join("sim.png");
    let v = json(&[
        "simulate",
        "--legs",
        "1,2,4",
        "--from",
        FROM,
        "--to",
        GOAL,
        "--joint-map",
        "centre",
        "--t-end",
        "4",
        "--ignore-leg-range",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["verdict"], "converged_elsewhere");
    let p: Vec<f64> = v["final_position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!((p[0] + 0.0659).abs() < 1e-3 && (p[1] - 0.0899).abs() < 1e-3);
    assert!((p[2] - 0.2385).abs() < 1e-3);
    assert_eq!(v["final_quaternion"].as_array().unwrap().len(), 4);
    assert_eq!(v["final_leg_errors"].as_array().unwrap().len(), 6);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("t,x,y,z,qw,qx,qy,qz,e1"));
    assert_eq!(lines.count(), 4001);
    for f in ["sim.png", "sim-trajectory.png", "sim-pose-error.png"] {
        let bytes = std::fs::read(dir.join(f)).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() < 300_000,
            "{f}"
        );
    }
    let base = json(&[
        "simulate",
        "--legs",
        "1,2,4",
        "--from",
        FROM,
        "--to",
        GOAL,
        "--t-end",
        "4",
        "--ignore-leg-range",
        "--json",
    ]);
    assert_eq!(base["verdict"], "converged_to_goal");
}

#[test]
fn simulate_summary_and_leg_range() {
    let out = ok(&["simulate", "--legs", "1,2,4", "--from", FROM, "--to", GOAL]);
    assert!(out.contains("left leg range"), "{out}");
    assert!(out.contains("leg 4 left the leg range"), "{out}");
}

#[test]
fn simulate_refuses_bad_input_and_never_prints_nan() {
    for (args, needle) in [
        (vec!["--lambda", "0"], "lambda"),
        (vec!["--lambda", "-1"], "lambda"),
        (vec!["--dt", "0"], "dt"),
        (vec!["--dt", "nan"], "dt"),
        (vec!["--dt", "-0.001"], "dt"),
        (vec!["--t-end", "0.0001"], "t_end"),
        (vec!["--noise-deg", "-1"], "noise"),
        (vec!["--joint-map", "tip"], "joint map"),
        (vec!["--legs", "1,1,2"], "repeated"),
    ] {
        let legs = if args[0] == "--legs" {
            args[1]
        } else {
            "2,3,6"
        };
        let mut full = vec!["simulate", "--legs", legs, "--from", FROM, "--to", GOAL];
        if args[0] != "--legs" {
            full.extend(args.iter());
        }
        fails(&full, needle);
    }
    // A diverging run: lambda dt = 3.
    let r = legsight(&[
        "simulate",
        "--legs",
        "2,3,6",
        "--from",
        FROM,
        "--to",
        GOAL,
        "--lambda",
        "30",
        "--dt",
        "0.1",
        "--t-end",
        "20",
        "--ignore-leg-range",
        "--json",
    ]);
    assert!(r.success(), "{}", r.stderr);
    let out = &r.stdout;
    assert!(!out.contains("NaN") && !out.contains("nan") && !out.contains("inf"));
    let v: serde_json::Value = serde_json::from_str(out).unwrap();
    assert!(
        v["verdict"] == "diverged" || v["verdict"] == "not_converged",
        "{v}"
    );
}

/// The second motion of Section V.
const GOAL_2: &str = "0,-0.06,0.4";

/// docs/camera.md's camera low on the side: leg 2 passes behind leg 1.
const SIDE_CAMERA: &str = "width = 1280\nheight = 1024\nfx = 1200.0\nfy = 1200.0\ncx = 639.5\n\
    cy = 511.5\neye = [0.0, -1.4, 0.3]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n";

fn camera_run(extra: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "simulate",
        "--legs",
        "1,3,5",
        "--from",
        FROM,
        "--to",
        GOAL_2,
        "--t-end",
        "3",
        "--ignore-leg-range",
        "--camera",
        "deltalab",
        "--json",
    ];
    args.extend(extra);
    json(&args)
}

#[test]
fn simulate_with_camera_noise() {
    let v = camera_run(&["--sigma-px", "0.2", "--points", "30", "--seed", "4"]);
    assert_eq!(v["verdict"], "converged_to_goal", "{v}");
    assert_eq!(v["sigma_px"], 0.2);
    assert_eq!(v["points"], 30);
    assert!(v["unobservable"].is_null());
    let err = v["final_position_error_m"].as_f64().unwrap();
    assert!(err > 0.0 && err < 1e-2, "{err}");
    // Seeded: the same seed gives the same run, another seed another.
    let again = camera_run(&["--sigma-px", "0.2", "--points", "30", "--seed", "4"]);
    assert_eq!(again["final_position"], v["final_position"]);
    let other = camera_run(&["--sigma-px", "0.2", "--points", "30", "--seed", "5"]);
    assert_ne!(other["final_position"], v["final_position"]);
    // Noiseless limbs: the exact run; the defaults are 0.1 px and 50 points.
    let exact = camera_run(&["--sigma-px", "0"]);
    assert!(exact["final_position_error_m"].as_f64().unwrap() < 1e-6);
    let default = camera_run(&[]);
    assert_eq!(
        (default["sigma_px"].as_f64(), default["points"].as_u64()),
        (Some(0.1), Some(50))
    );
    // Without a camera the keys are absent.
    let cone = json(&[
        "simulate",
        "--legs",
        "1,3,5",
        "--from",
        FROM,
        "--to",
        GOAL_2,
        "--t-end",
        "1",
        "--ignore-leg-range",
        "--noise-deg",
        "0.01",
        "--json",
    ]);
    assert!(cone.get("sigma_px").is_none() && cone.get("unobservable").is_none());
    // Along a trajectory, and the summary.
    let out = ok(&[
        "simulate",
        "--legs",
        "1,3,5",
        "--from",
        FROM,
        "--to",
        GOAL_2,
        "--trajectory",
        "--t-end",
        "3",
        "--ignore-leg-range",
        "--camera",
        "deltalab",
    ]);
    assert!(
        out.contains("measured by the camera: edge noise 0.1 px on 50 points"),
        "{out}"
    );
    assert!(out.contains("converged to goal"), "{out}");
    assert!(out.contains("largest tracking error"), "{out}");
}

#[test]
fn simulate_camera_loses_sight_of_a_leg() {
    let tmp = tempfile::tempdir().unwrap();
    let cam = tmp.path().join("side.toml");
    std::fs::write(&cam, SIDE_CAMERA).unwrap();
    let args = [
        "simulate",
        "--legs",
        "1,2,4",
        "--from=0.05,0,0.3",
        "--to",
        GOAL,
        "--t-end",
        "3",
        "--ignore-leg-range",
        "--camera",
        cam.to_str().unwrap(),
        "--sigma-px",
        "0",
    ];
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let v = json(&with_json);
    assert_eq!(v["verdict"], "unobservable", "{v}");
    let lost = &v["unobservable"];
    assert_eq!(lost["leg"], 2);
    let t = lost["t"].as_f64().unwrap();
    assert!(
        t > 0.0 && t < 3.0 && t == v["t_final"].as_f64().unwrap(),
        "{v}"
    );
    assert!(lost["reason"].as_str().unwrap().contains("px"), "{v}");
    let out = ok(&args);
    assert!(
        out.contains("unobservable (leg 2 lost from sight at t = "),
        "{out}"
    );
}

#[test]
fn simulate_weighted_by_the_camera() {
    let run = |weighted: bool| {
        let mut args = vec![
            "simulate",
            "--legs",
            "1,2,3,4,5,6",
            "--from",
            "0,0,0.3",
            "--to",
            "0,-0.06,0.4",
            "--camera",
            "deltalab",
            "--t-end",
            "2",
            "--seed",
            "3",
            "--json",
        ];
        if weighted {
            args.push("--weighted");
        }
        json(&args)
    };
    let (plain, weighted) = (run(false), run(true));
    assert_eq!(plain["weighted"], false);
    assert_eq!(weighted["weighted"], true);
    for v in [&plain, &weighted] {
        assert!(v["final_position_error_m"].as_f64().unwrap() < 1e-3, "{v}");
    }
    // Same seed, other law: another end point.
    assert_ne!(plain["final_position"], weighted["final_position"]);
}
