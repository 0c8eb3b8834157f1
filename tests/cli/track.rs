//! CLI integration tests of `track` and `simulate`.

use std::process::Command;

fn legsight(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_legsight"))
        .args(args)
        .output()
        .expect("run legsight");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = legsight(args);
    assert!(ok, "{args:?}: {err}");
    serde_json::from_str(&out).expect("one JSON document")
}

const FROM: &str = "0,0,0.3";
const GOAL: &str = "-0.1,0.1,0.3";

#[test]
fn track_json_has_the_spec_keys() {
    let v = json(&[
        "track", "--legs", "2,3,6", "--from", FROM, "--to", GOAL, "--path", "servo", "--json",
    ]);
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 8);
    for b in branches {
        assert_eq!(b["start"].as_array().unwrap().len(), 3);
        assert!(b["end"].is_array());
        assert!(b["end_index"].is_u64());
        assert!(b["stayed_real"].is_boolean());
        assert!(b.get("collision_s").is_some());
    }
    assert_eq!(v["reaches_goal"], true);
    let p = v["start_branch_end_position"].as_array().unwrap();
    assert!((p[0].as_f64().unwrap() + 0.1).abs() < 1e-9);
    assert_eq!(
        v["start_branch_end_quaternion"].as_array().unwrap().len(),
        4
    );
    assert_eq!(v["agrees_with_end_solve"], true);
}

#[test]
fn track_reports_the_singularity_of_legs_124() {
    let v = json(&[
        "track", "--legs", "1,2,4", "--from", FROM, "--to", GOAL, "--json",
    ]);
    assert_eq!(v["destination"], "singularity");
    assert_eq!(v["reaches_goal"], false);
    let s = v["start_branch_collision_s"].as_f64().unwrap();
    assert!((s - 0.005256).abs() < 1e-5, "{s}");
    let line = json(&[
        "track",
        "--legs",
        "1,2,4",
        "--from",
        FROM,
        "--to",
        GOAL,
        "--path",
        "pose-line",
        "--json",
    ]);
    assert_eq!(line["reaches_goal"], true);
}

#[test]
fn track_refuses_bad_input() {
    for args in [
        vec!["track", "--legs", "1,2", "--from", FROM, "--to", GOAL],
        vec![
            "track", "--legs", "1,2,4", "--from", FROM, "--to", GOAL, "--lambda", "0",
        ],
        vec![
            "track", "--legs", "1,2,4", "--from", FROM, "--to", GOAL, "--path", "zigzag",
        ],
        vec![
            "track", "--legs", "1,2,4", "--from", FROM, "--to", "0,0,-0.3",
        ],
        vec![
            "track", "--legs", "1,2,4", "--from", "0,0,nan", "--to", GOAL,
        ],
    ] {
        let (ok, _, err) = legsight(&args);
        assert!(!ok, "{args:?}");
        assert!(
            err.starts_with("error: ") && err.trim().lines().count() == 1,
            "{err}"
        );
    }
}

#[test]
fn simulate_json_csv_and_figures() {
    let dir = std::env::temp_dir().join(format!("legsight-cli-servo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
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
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn simulate_summary_and_leg_range() {
    let (ok, out, _) = legsight(&["simulate", "--legs", "1,2,4", "--from", FROM, "--to", GOAL]);
    assert!(ok);
    assert!(out.contains("left leg range"), "{out}");
    assert!(out.contains("leg 4 left the leg range"), "{out}");
}

#[test]
fn simulate_refuses_bad_input_and_never_prints_nan() {
    for args in [
        vec!["--lambda", "0"],
        vec!["--lambda", "-1"],
        vec!["--dt", "0"],
        vec!["--dt", "nan"],
        vec!["--dt", "-0.001"],
        vec!["--t-end", "0.0001"],
        vec!["--noise-deg", "-1"],
        vec!["--joint-map", "tip"],
        vec!["--legs", "1,1,2"],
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
        let (ok, _, err) = legsight(&full);
        assert!(!ok, "{args:?}");
        assert!(
            err.starts_with("error: ") && err.trim().lines().count() == 1,
            "{err}"
        );
    }
    // A diverging run: lambda dt = 3.
    let (ok, out, err) = legsight(&[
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
    assert!(ok, "{err}");
    assert!(!out.contains("NaN") && !out.contains("nan") && !out.contains("inf"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(
        v["verdict"] == "diverged" || v["verdict"] == "not_converged",
        "{v}"
    );
}
