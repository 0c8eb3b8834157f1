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
