//! `legsight track` (docs/cli.md, `track`): where each assembly mode goes along a motion, and
//! whether the real robot's reaches the goal.

use crate::runner::{fails, json};

/// The start and the goal of the paper's first Section V motion.
pub(crate) const FROM: &str = "0,0,0.3";
pub(crate) const GOAL: &str = "-0.1,0.1,0.3";

#[test]
fn track_json_has_the_documented_keys() {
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
    for (args, needle) in [
        (
            vec!["track", "--legs", "1,2", "--from", FROM, "--to", GOAL],
            "3 to 6 legs",
        ),
        (
            vec![
                "track", "--legs", "1,2,4", "--from", FROM, "--to", GOAL, "--lambda", "0",
            ],
            "--lambda",
        ),
        (
            vec![
                "track", "--legs", "1,2,4", "--from", FROM, "--to", GOAL, "--path", "zigzag",
            ],
            "zigzag",
        ),
        (
            vec![
                "track", "--legs", "1,2,4", "--from", FROM, "--to", "0,0,-0.3",
            ],
            "unreachable",
        ),
        (
            vec![
                "track", "--legs", "1,2,4", "--from", "0,0,nan", "--to", GOAL,
            ],
            "--from",
        ),
    ] {
        fails(&args, needle);
    }
}
