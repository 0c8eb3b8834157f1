//! CLI integration tests of `select` and `demo`.

use std::process::Command;

fn legsight(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_legsight"))
        .args(args)
        .output()
        .expect("run legsight");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn select_json_section_v_first_motion() {
    let (code, out, err) =
        legsight(&["select", "--from", "0,0,0.3", "--to=-0.1,0.1,0.3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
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
    let (code, out, err) = legsight(&[
        "select",
        "--from",
        "0,0,0.4",
        "--to=0,-0.06,0.4",
        "--sizes",
        "6",
        "--simulate",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("{1,2,3,4,5,6}"), "{out}");
    assert!(out.contains("simulated: converged_to_goal"), "{out}");
}

#[test]
fn select_bad_input() {
    for args in [
        vec!["select", "--from", "0,0,0.3", "--to", "1,2"],
        vec![
            "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--sizes", "2",
        ],
        vec![
            "select",
            "--from",
            "0,0,0.3",
            "--to",
            "0,0,0.35",
            "--phi-deg",
            "0",
        ],
        vec![
            "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--path", "zigzag",
        ],
        vec![
            "select", "--from", "0,0,0.3", "--to", "0,0,0.35", "--lambda", "-1",
        ],
    ] {
        let (code, _, err) = legsight(&args);
        assert_ne!(code, 0, "{args:?}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.starts_with("error:") && !err.contains("panicked"),
            "{err}"
        );
    }
}

#[test]
fn demo_writes_its_figures_and_summary() {
    let dir = std::env::temp_dir().join(format!("legsight-demo-test-{}", std::process::id()));
    let (code, out, err) = legsight(&["demo", "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("8 solutions, 2 real, certified complete: true"),
        "{out}"
    );
    assert!(out.contains("the paper's second mode"), "{out}");
    assert!(
        out.contains("sim-124-centre           converged_elsewhere"),
        "{out}"
    );
    for f in [
        "fig4-125.png",
        "fig4-135.png",
        "sim-124-base.png",
        "sim-124-centre-trajectory.png",
        "sim-125-noise-pose-error.png",
        "select-motion1.txt",
        "fk-section-v.txt",
    ] {
        let meta = std::fs::metadata(dir.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 0, "{f} empty");
    }
    std::fs::remove_dir_all(&dir).ok();
}
