//! CLI integration tests of `plan` and of `simulate --trajectory` / `--plan`, and their
//! bad-input rows (docs/bad-input.md): exit 2 with exactly one stderr line `error: ...` naming
//! the problem.

use crate::runner::legsight_in;
use std::path::Path;

const FROM: &str = "--from=0,0,0.3";
const TO: &str = "--to=-0.1,0.1,0.3";

fn json_in(dir: &Path, args: &[&str]) -> serde_json::Value {
    let out = legsight_in(dir, args);
    assert!(out.success(), "{args:?}: {}", out.stderr);
    serde_json::from_str(&out.stdout).expect("one JSON document")
}

/// Writes `legsight plan --json` of Section V motion 1 to `dir/plan.json`.
fn write_plan(dir: &Path) -> serde_json::Value {
    let v = json_in(dir, &["plan", FROM, TO, "--json"]);
    std::fs::write(dir.join("plan.json"), v.to_string()).unwrap();
    v
}

#[test]
fn plan_json_has_exactly_the_documented_keys() {
    let dir = tempfile::tempdir().unwrap();
    let v = write_plan(dir.path());
    let mut keys: Vec<&str> = v.as_object().unwrap().keys().map(|k| k.as_str()).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "duration", "feasible", "from", "reason", "segments", "switches", "to", "via"
        ]
    );
    assert_eq!(v["feasible"], true);
    assert!(v["reason"].is_null());
    let segments = v["segments"].as_array().unwrap();
    assert_eq!(v["switches"].as_u64().unwrap() as usize + 1, segments.len());
    let mut seg_keys: Vec<&str> = segments[0]
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    seg_keys.sort();
    assert_eq!(
        seg_keys,
        [
            "legs",
            "max_position_error_m",
            "min_separation",
            "min_singularity_distance",
            "s_end",
            "s_start",
            "t_end",
            "t_start"
        ]
    );
    assert_eq!(segments[0]["s_start"], 0.0);
    assert_eq!(segments.last().unwrap()["s_end"], 1.0);
    assert!(segments[0]["min_singularity_distance"].as_f64().unwrap() >= 0.01);
    assert_eq!(v["duration"], 2.0);
    assert_eq!(v["from"].as_array().unwrap().len(), 7);
}

#[test]
fn simulate_plan_reaches_the_goal_and_reports_tracking() {
    let dir = tempfile::tempdir().unwrap();
    write_plan(dir.path());
    let v = json_in(
        dir.path(),
        &[
            "simulate",
            "--plan",
            "plan.json",
            TO,
            "--t-end",
            "4",
            "--ignore-leg-range",
            "--csv",
            "run.csv",
            "--png",
            "run.png",
            "--json",
        ],
    );
    assert_eq!(v["verdict"], "converged_to_goal");
    let e = v["max_tracking_error_m"].as_f64().unwrap();
    assert!(e > 0.0 && e < 1e-4, "{e}");
    assert!(v["switches"].is_array());
    let csv = std::fs::read_to_string(dir.path().join("run.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with(",tracking_error_m,tracking_orientation_error_rad,legs"));
    assert!(dir.path().join("run-tracking-error.png").is_file());
    // A set-point run has no tracking keys.
    let s = json_in(
        dir.path(),
        &[
            "simulate", "--legs", "2,3,6", FROM, TO, "--t-end", "0.1", "--json",
        ],
    );
    assert!(s.get("max_tracking_error_m").is_none() && s.get("switches").is_none());
}

#[test]
fn simulate_trajectory_tracks_with_the_given_legs() {
    let dir = tempfile::tempdir().unwrap();
    let v = json_in(
        dir.path(),
        &[
            "simulate",
            "--trajectory",
            "--legs",
            "1,3,5",
            FROM,
            "--via=-0.05,0.02,0.32",
            TO,
            "--duration",
            "3",
            "--t-end",
            "5",
            "--ignore-leg-range",
            "--json",
        ],
    );
    assert_eq!(v["verdict"], "converged_to_goal");
    assert!(v["max_tracking_error_m"].as_f64().unwrap() < 1e-4);
    assert!(v.get("switches").is_none());
}

#[test]
fn plan_table_and_schedule_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = legsight_in(dir.path(), &["plan", FROM, TO, "--png", "schedule.png"]);
    assert!(out.success());
    let text = &out.stdout;
    assert!(
        text.contains("switch(es)") && text.contains("wrote schedule.png"),
        "{text}"
    );
    assert!(dir.path().join("schedule.png").is_file());
    // No plan is a result, not an error: exit 0 with the reason.
    let v = json_in(
        dir.path(),
        &["plan", FROM, TO, "--min-singularity", "0.9", "--json"],
    );
    assert_eq!(v["feasible"], false);
    assert!(
        v["reason"]
            .as_str()
            .unwrap()
            .contains("no leg set is safe between s =")
    );
    assert_eq!(v["segments"].as_array().unwrap().len(), 0);
}

/// A camera file looking at DeltaLab from `eye`.
fn camera_file(dir: &Path, name: &str, eye: [f64; 3]) {
    let text = format!(
        "width = 1280\nheight = 1024\nfx = 1000.0\neye = {eye:?}\ntarget = [0.0, 0.0, 0.15]\n\
         leg_radius = 0.015\n"
    );
    std::fs::write(dir.join(name), text).unwrap();
}

fn legs_of(segment: &serde_json::Value) -> Vec<u64> {
    segment["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_u64().unwrap())
        .collect()
}

#[test]
fn plan_through_a_camera_uses_only_the_legs_it_sees() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The DeltaLab camera sees every leg along motion 1: the plan without a camera.
    let free = write_plan(d);
    let seen = json_in(d, &["plan", FROM, TO, "--camera", "deltalab", "--json"]);
    assert_eq!(seen["segments"], free["segments"]);
    assert!(legs_of(&free["segments"][0]).contains(&1));
    // This camera loses leg 1 along the motion: a switch away from it, and it flies.
    camera_file(d, "side.toml", [-0.9, -0.6, 0.15]);
    let v = json_in(d, &["plan", FROM, TO, "--camera", "side.toml", "--json"]);
    assert_eq!(v["feasible"], true);
    assert!(v["switches"].as_u64().unwrap() >= 1, "{v}");
    let last = v["segments"].as_array().unwrap().last().unwrap();
    assert!(!legs_of(last).contains(&1), "{v}");
    std::fs::write(d.join("side.json"), v.to_string()).unwrap();
    let sim = json_in(
        d,
        &[
            "simulate",
            "--plan",
            "side.json",
            "--t-end",
            "3",
            "--ignore-leg-range",
            "--json",
        ],
    );
    assert_eq!(sim["verdict"], "converged_to_goal");
    // This one hides legs 4 and 5 midway: no plan, and the reason says which leg, when, why.
    camera_file(d, "hide.toml", [0.6, 0.6, 0.3]);
    let v = json_in(d, &["plan", FROM, TO, "--camera", "hide.toml", "--json"]);
    assert_eq!(v["feasible"], false);
    let r = v["reason"].as_str().unwrap();
    assert!(
        r.contains("not observable at s = ") && r.contains("leg 4 (limb 1 is hidden by leg 3"),
        "{r}"
    );
}

const HEX: &str = "legs = [{ base = [0.3, 0.0, 0.0], platform = [0.1, 0.0, 0.0] }, { base = [0.15, 0.259808, 0.0], platform = [0.0866, 0.05, 0.0] }, { base = [-0.15, 0.259808, 0.0], platform = [0.0, 0.1, 0.0] }, { base = [-0.3, 0.0, 0.0], platform = [-0.0866, -0.05, 0.0] }, { base = [-0.15, -0.259808, 0.0], platform = [0.0, -0.1, 0.0] }, { base = [0.15, -0.259808, 0.0], platform = [0.05, -0.0866, 0.0] }]\n";

/// `(test name, arguments, a word the message must contain)`; `plan.json` is Section V
/// motion 1's plan, `bad.json`, `extra.json`, `gap.json`, `infeasible.json`, `legs.json`,
/// `count.json`, `negative.json` broken ones, `bad.toml` a malformed camera file.
const ROWS: &[(&str, &[&str], &str)] = &[
    (
        "plan_via_unreachable",
        &[
            "plan",
            "--robot",
            "hex.toml",
            "--from=0,0,0.3",
            "--to=0.05,0,0.3",
            "--via=0.2,0,0",
        ],
        "via point 1",
    ),
    (
        "plan_via_malformed",
        &["plan", FROM, TO, "--via", "0,0"],
        "--via 1",
    ),
    (
        "plan_duration_zero",
        &["plan", FROM, TO, "--duration", "0"],
        "--duration",
    ),
    (
        "plan_duration_negative",
        &["plan", FROM, TO, "--duration", "-1"],
        "--duration",
    ),
    (
        "plan_duration_nan",
        &["plan", FROM, TO, "--duration", "nan"],
        "--duration",
    ),
    (
        "plan_min_singularity_zero",
        &["plan", FROM, TO, "--min-singularity", "0"],
        "singularity distance",
    ),
    (
        "plan_min_singularity_above_one",
        &["plan", FROM, TO, "--min-singularity", "1.5"],
        "singularity distance",
    ),
    (
        "plan_min_separation_negative",
        &["plan", FROM, TO, "--min-separation", "-0.01"],
        "separation",
    ),
    (
        "plan_sizes_seven",
        &["plan", FROM, TO, "--sizes", "7"],
        "--sizes",
    ),
    (
        "plan_samples_one",
        &["plan", FROM, TO, "--samples", "1"],
        "samples",
    ),
    (
        "simulate_plan_not_json",
        &["simulate", "--plan", "bad.json"],
        "plan file",
    ),
    (
        "simulate_plan_unknown_field",
        &["simulate", "--plan", "extra.json"],
        "unknown field",
    ),
    (
        "simulate_plan_gap",
        &["simulate", "--plan", "gap.json"],
        "segment 2",
    ),
    (
        "simulate_plan_infeasible",
        &["simulate", "--plan", "infeasible.json"],
        "not feasible",
    ),
    (
        "simulate_plan_missing_file",
        &["simulate", "--plan", "nosuch.json"],
        "nosuch.json",
    ),
    (
        "simulate_plan_with_legs",
        &["simulate", "--plan", "plan.json", "--legs", "1,2,4"],
        "--legs",
    ),
    (
        "simulate_plan_other_start",
        &["simulate", "--plan", "plan.json", "--from=0,0,0.31"],
        "does not match",
    ),
    (
        "simulate_trajectory_duration_zero",
        &[
            "simulate",
            "--trajectory",
            "--legs",
            "1,3,5",
            FROM,
            TO,
            "--duration",
            "0",
        ],
        "--duration",
    ),
    (
        "simulate_trajectory_longer_than_t_end",
        &[
            "simulate",
            "--trajectory",
            "--legs",
            "1,3,5",
            FROM,
            TO,
            "--duration",
            "20",
        ],
        "t_end",
    ),
    (
        "simulate_via_without_trajectory",
        &["simulate", "--legs", "1,3,5", FROM, TO, "--via=0,0,0.3"],
        "--trajectory",
    ),
    ("simulate_no_legs", &["simulate", FROM, TO], "--legs"),
    (
        "plan_min_separation_zero",
        &["plan", FROM, TO, "--min-separation", "0"],
        "separation",
    ),
    (
        "plan_phi_zero",
        &["plan", FROM, TO, "--phi-deg", "0"],
        "phi",
    ),
    (
        "simulate_trajectory_via_unreachable",
        &[
            "simulate",
            "--trajectory",
            "--robot",
            "hex.toml",
            "--legs",
            "1,3,5",
            "--from=0,0,0.3",
            "--to=0.05,0,0.3",
            "--via=0.2,0,0",
        ],
        "via point 1",
    ),
    (
        "simulate_plan_bad_legs",
        &["simulate", "--plan", "legs.json"],
        "segment 1",
    ),
    (
        "simulate_plan_switch_count",
        &["simulate", "--plan", "count.json"],
        "switches",
    ),
    (
        "simulate_plan_negative_duration",
        &["simulate", "--plan", "negative.json"],
        "duration",
    ),
    (
        "plan_camera_missing_file",
        &["plan", FROM, TO, "--camera", "nosuch.toml"],
        "nosuch.toml",
    ),
    (
        "plan_camera_malformed",
        &["plan", FROM, TO, "--camera", "bad.toml"],
        "camera file",
    ),
];

/// Writes the files the rows use into `d`.
fn setup(d: &Path) {
    let plan = write_plan(d);
    std::fs::write(d.join("hex.toml"), HEX).unwrap();
    std::fs::write(d.join("bad.json"), "{").unwrap();
    std::fs::write(d.join("bad.toml"), "width = [1280\n").unwrap();
    let edit = |name: &str, f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = plan.clone();
        f(&mut v);
        std::fs::write(d.join(name), v.to_string()).unwrap();
    };
    edit("extra.json", &|v| v["extra"] = 1.into());
    edit("legs.json", &|v| v["segments"][0]["legs"] = serde_json::json!([1, 2, 9]));
    edit("count.json", &|v| v["switches"] = 3.into());
    edit("negative.json", &|v| v["duration"] = (-2.0).into());
    edit("infeasible.json", &|v| {
        v["feasible"] = false.into();
        v["reason"] = "no leg set is safe".into();
    });
    edit("gap.json", &|v| {
        let g = v["segments"][0].clone();
        let mut second = g.clone();
        second["s_start"] = 0.6.into();
        second["t_start"] = 1.2.into();
        let mut first = g;
        first["s_end"] = 0.5.into();
        first["t_end"] = 1.0.into();
        v["segments"] = serde_json::json!([first, second]);
        v["switches"] = 1.into();
    });
}

#[test]
fn bad_input_gives_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    for (name, args, key) in ROWS {
        let out = legsight_in(d, args);
        let err = &out.stderr;
        assert_eq!(out.code, Some(2), "{name}: {err}");
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(err.starts_with("error: "), "{name}: {err}");
        assert!(err.contains(key), "{name}: '{key}' not in {err}");
        assert!(out.stdout.is_empty(), "{name}");
    }
}

/// Prints the rows of docs/bad-input.md from the messages as printed
/// (`cargo test --test cli plan::print_rows -- --ignored --nocapture`).
#[test]
#[ignore]
fn print_rows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    setup(d);
    for (name, args, _) in ROWS {
        let out = legsight_in(d, args);
        let err = out.stderr.trim().to_string();
        println!(
            "| `{}` | `{}` | stderr `{err}` | 2 | `{name}` |",
            args[0],
            args[1..].join(" ")
        );
    }
}
