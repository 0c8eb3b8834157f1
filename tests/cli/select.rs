//! `legsight select` (docs/cli.md, `select`; the paper's Section IV.B): which leg sets can do a
//! motion, best first, with the reason for each discarded one.

use crate::runner::{fails, json, ok};

#[test]
fn select_json_section_v_first_motion() {
    let doc = json(&["select", "--from", "0,0,0.3", "--to=-0.1,0.1,0.3", "--json"]);
    let sets = doc["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 20);
    for key in [
        "legs",
        "feasible",
        "reason",
        "goal_max_position_error_m",
        "goal_max_orientation_error_rad",
        "min_singularity_distance",
        "within_leg_range",
        "simulated",
    ] {
        assert!(sets[0].get(key).is_some(), "missing key {key}");
    }
    let s236 = sets
        .iter()
        .find(|s| s["legs"] == serde_json::json!([2, 3, 6]))
        .unwrap();
    assert_eq!(s236["feasible"], true);
    assert!(s236["simulated"].is_null());
    // Feasible first, and every discarded set has a reason.
    let mut seen_infeasible = false;
    for s in sets {
        let feasible = s["feasible"].as_bool().unwrap();
        assert!(
            !(feasible && seen_infeasible),
            "feasible sets must come first"
        );
        seen_infeasible |= !feasible;
        assert_eq!(feasible, s["reason"].is_null());
    }
}

#[test]
fn select_table_sizes_and_simulation() {
    let out = ok(&[
        "select",
        "--from",
        "0,0,0.4",
        "--to=0,-0.06,0.4",
        "--sizes",
        "6",
        "--simulate",
    ]);
    assert!(out.contains("{1,2,3,4,5,6}"), "{out}");
    assert!(out.contains("simulated: converged_to_goal"), "{out}");
}

#[test]
fn select_bad_input() {
    for (args, needle) in [
        (vec!["select", "--from", "0,0,0.3", "--to", "1,2"], "--to"),
        (
            vec![
                "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--sizes", "2",
            ],
            "3 to 6",
        ),
        (
            vec![
                "select",
                "--from",
                "0,0,0.3",
                "--to",
                "0,0,0.35",
                "--phi-deg",
                "0",
            ],
            "--phi-deg",
        ),
        (
            vec![
                "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--path", "zigzag",
            ],
            "zigzag",
        ),
        (
            vec![
                "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--lambda", "-1",
            ],
            "--lambda",
        ),
    ] {
        fails(&args, needle);
    }
}

#[test]
fn select_through_the_camera() {
    let v = json(&[
        "select",
        "--from",
        "0,0,0.4",
        "--to",
        "0,-0.06,0.4",
        "--camera",
        "deltalab",
        "--json",
    ]);
    let sets = v["sets"].as_array().unwrap();
    assert_eq!(sets.len(), 20);
    let find = |l: [u64; 3]| {
        sets.iter()
            .find(|s| {
                s["legs"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_u64().unwrap())
                    .eq(l)
            })
            .unwrap()
    };
    let (a, b) = (find([1, 2, 5]), find([1, 3, 5]));
    assert_eq!(a["feasible"], true);
    assert!(a["lost_leg"].is_null() && a["observable"] == true, "{a}");
    assert!(a["position_std_m"].as_f64().unwrap() > 0.0);
    // Ranked by the camera accuracy: {1,2,5} before {1,3,5}, the figure the camera's.
    let pos = |s: &serde_json::Value| sets.iter().position(|t| t == s).unwrap();
    assert!(pos(a) < pos(b));
    let cone = json(&[
        "select",
        "--from",
        "0,0,0.4",
        "--to",
        "0,-0.06,0.4",
        "--json",
    ]);
    let cone_a = cone["sets"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["legs"] == a["legs"])
        .unwrap();
    assert_ne!(
        cone_a["goal_max_position_error_m"],
        a["goal_max_position_error_m"]
    );
    assert!(cone_a.get("lost_leg").is_none());
}
