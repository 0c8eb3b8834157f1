//! `legsight fk` (docs/cli.md, `fk`): the Section V table in JSON and as a table, the
//! `--directions` form, robot files in every form, and one-line errors (exit 2, no panic) for
//! every kind of bad single input. The `--batch` mode is in [`crate::batch`], `--certify` in
//! [`crate::certify`].

use crate::runner::{fails, json, ok};
use legsight_solver::{Pose, Robot, kinematics};
use serde_json::Value;
use std::path::Path;

/// The Section V problem (legs {1,2,4} at the desired pose of the first motion), as JSON.
pub(crate) const SECTION_V: [&str; 5] = ["fk", "--legs", "1,2,4", "--pose=-0.1,0.1,0.3", "--json"];

pub(crate) fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v
        .as_object()
        .expect("a JSON object")
        .keys()
        .cloned()
        .collect();
    k.sort();
    k
}

pub(crate) fn sorted(v: &[&str]) -> Vec<String> {
    let mut k: Vec<String> = v.iter().map(|s| s.to_string()).collect();
    k.sort();
    k
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

/// The keys of the document and of each solution (docs/cli.md, `fk`): the core keys plus the
/// documented diagnostics (`at_infinity`, `clustered`, `degenerate`; per solution `rcond`), and
/// nothing else.
const DOC_KEYS: [&str; 5] = ["id", "legs", "n_real", "complete", "solutions"];
const DOC_EXTRA: [&str; 3] = ["at_infinity", "clustered", "degenerate"];
const SOL_KEYS: [&str; 7] = [
    "t",
    "real",
    "physical",
    "position",
    "quaternion",
    "residual",
    "certified",
];
const SOL_EXTRA: [&str; 1] = ["rcond"];

/// Checks the shape of one `fk` document (docs/cli.md, `fk`).
pub(crate) fn check_doc_shape(doc: &Value) {
    let all: Vec<&str> = DOC_KEYS.iter().chain(DOC_EXTRA.iter()).copied().collect();
    assert_eq!(keys(doc), sorted(&all), "document keys");
    assert!(
        doc["complete"].is_null(),
        "complete is null without --certify"
    );
    let sols = doc["solutions"].as_array().expect("solutions array");
    let all: Vec<&str> = SOL_KEYS.iter().chain(SOL_EXTRA.iter()).copied().collect();
    let mut n_real = 0;
    for s in sols {
        assert_eq!(keys(s), sorted(&all), "solution keys");
        assert!(
            s["certified"].is_null(),
            "certified is null without --certify"
        );
        let t = s["t"].as_array().expect("t");
        assert_eq!(t.len(), 3);
        for c in t {
            assert_eq!(c.as_array().expect("[re, im]").len(), 2);
        }
        let real = s["real"].as_bool().expect("real flag");
        assert!(s["physical"].is_boolean());
        assert!(f(&s["residual"]) >= 0.0);
        if real {
            n_real += 1;
            assert_eq!(s["position"].as_array().expect("position").len(), 3);
            let q = s["quaternion"].as_array().expect("quaternion");
            assert_eq!(q.len(), 4);
            assert!(f(&q[0]) >= 0.0, "printed with w >= 0");
            let norm: f64 = q.iter().map(|v| f(v) * f(v)).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-12);
            assert!(t.iter().all(|c| f(&c[1]) == 0.0));
        } else {
            assert!(s["position"].is_null() && s["quaternion"].is_null());
            assert!(!s["physical"].as_bool().unwrap());
        }
    }
    assert_eq!(doc["n_real"].as_u64().unwrap() as usize, n_real);
}

fn real_poses(doc: &Value) -> Vec<([f64; 3], [f64; 4])> {
    doc["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["real"].as_bool().unwrap())
        .map(|s| {
            let p = s["position"].as_array().unwrap();
            let q = s["quaternion"].as_array().unwrap();
            (
                [f(&p[0]), f(&p[1]), f(&p[2])],
                [f(&q[0]), f(&q[1]), f(&q[2]), f(&q[3])],
            )
        })
        .collect()
}

fn all_t(doc: &Value) -> Vec<f64> {
    doc["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| s["t"].as_array().unwrap().clone())
        .flat_map(|c| c.as_array().unwrap().clone())
        .map(|v| f(&v))
        .collect()
}

/// Asserts that two `fk` documents have the same solutions (line parameters within `tol`) and
/// flags.
pub(crate) fn assert_same_solutions(a: &Value, b: &Value, tol: f64) {
    assert_eq!(a["n_real"], b["n_real"]);
    let (ta, tb) = (all_t(a), all_t(b));
    assert_eq!(ta.len(), tb.len());
    for (x, y) in ta.iter().zip(&tb) {
        assert!((x - y).abs() <= tol, "t differ: {x} vs {y}");
    }
    let flags = |d: &Value| -> Vec<(Value, Value)> {
        d["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| (s["real"].clone(), s["physical"].clone()))
            .collect()
    };
    assert_eq!(flags(a), flags(b));
}

#[test]
fn section_v_json() {
    let doc = json(&SECTION_V);
    check_doc_shape(&doc);
    assert!(doc["id"].is_null());
    assert_eq!(doc["legs"], serde_json::json!([1, 2, 4]));
    assert_eq!(doc["solutions"].as_array().unwrap().len(), 8);
    assert_eq!(doc["n_real"], 2);
    let poses = real_poses(&doc);
    // The desired pose.
    assert!(poses.iter().any(|(p, q)| {
        (p[0] + 0.1).abs() < 1e-12
            && (p[1] - 0.1).abs() < 1e-12
            && (p[2] - 0.3).abs() < 1e-12
            && (q[0] - 1.0).abs() < 1e-12
    }));
    // The second assembly mode of the paper.
    let want_p = [-0.0659, 0.0899, 0.2385];
    let want_q = [0.9313, -0.2896, -0.1008, -0.1967];
    let second = poses
        .iter()
        .find(|(p, _)| (0..3).all(|i| (p[i] - want_p[i]).abs() < 5e-4))
        .unwrap_or_else(|| panic!("second assembly mode missing from {poses:?}"));
    for (got, want) in second.1.iter().zip(want_q) {
        assert!((got - want).abs() < 5e-4, "quaternion {:?}", second.1);
    }
    for s in doc["solutions"].as_array().unwrap() {
        assert!(f(&s["residual"]) < 1e-10);
    }
}

#[test]
fn section_v_table() {
    let out = ok(&["fk", "--legs", "1,2,4", "--pose=-0.1,0.1,0.3"]);
    assert!(
        out.lines()
            .next()
            .unwrap()
            .contains("legs {1,2,4}: 8 solutions, 2 real"),
        "{out}"
    );
    let rows: Vec<&str> = out.lines().skip(2).collect();
    assert_eq!(rows.len(), 8, "{out}");
    assert!(
        rows.iter().any(|r| r.contains("(-0.1000, 0.1000, 0.3000)")
            && r.contains("(1.0000, 0.0000, 0.0000, 0.0000)")),
        "{out}"
    );
    assert!(
        rows.iter().any(|r| r.contains("(-0.0659, 0.0899, 0.2385)")
            && r.contains("(0.9313, -0.2896, -0.1008, -0.1967)")),
        "{out}"
    );
    assert_eq!(
        rows.iter()
            .filter(|r| r.split_whitespace().nth(1) == Some("yes"))
            .count(),
        2
    );
}

/// The `--directions` argument that observes `legs` of DeltaLab at `pose`.
pub(crate) fn directions_arg(pose: &Pose, legs: [usize; 3]) -> String {
    let u = kinematics::inverse(&Robot::deltalab(), pose)
        .unwrap()
        .directions;
    legs.iter()
        .map(|&l| {
            let d = u[l - 1];
            format!("{:e},{:e},{:e}", d.x, d.y, d.z)
        })
        .collect::<Vec<_>>()
        .join(";")
}

#[test]
fn directions_form_agrees_with_pose_form() {
    let by_pose = json(&SECTION_V);
    let dirs = directions_arg(&Pose::from_position(-0.1, 0.1, 0.3), [1, 2, 4]);
    let by_dirs = json(&[
        "fk",
        "--legs",
        "1,2,4",
        &format!("--directions={dirs}"),
        "--json",
    ]);
    check_doc_shape(&by_dirs);
    assert_same_solutions(&by_pose, &by_dirs, 1e-12);
    // A tilted pose and another triple, with the quaternion form of --pose.
    let pose = Pose::try_from_parts([0.03, -0.04, 0.38], [0.99, 0.05, -0.08, 0.1]).unwrap();
    let q = pose.canonical_quaternion();
    let pose_arg = format!(
        "--pose=0.03,-0.04,0.38,{:e},{:e},{:e},{:e}",
        q[0], q[1], q[2], q[3]
    );
    let a = json(&["fk", "--legs", "1,3,5", &pose_arg, "--json"]);
    let dirs = directions_arg(&pose, [1, 3, 5]);
    let b = json(&[
        "fk",
        "--legs",
        "1,3,5",
        &format!("--directions={dirs}"),
        "--json",
    ]);
    assert_same_solutions(&a, &b, 1e-12);
}

/// DeltaLab as a robot object (`base`, `platform` arrays).
pub(crate) fn deltalab_robot_json() -> Value {
    let r = Robot::deltalab();
    serde_json::json!({
        "base": (0..6).map(|i| { let a = r.base_point(i); [a.x, a.y, a.z] }).collect::<Vec<_>>(),
        "platform": (0..6).map(|i| { let p = r.platform_point(i); [p.x, p.y, p.z] }).collect::<Vec<_>>(),
    })
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn robot_files_match_the_preset() {
    let dir = tempfile::tempdir().unwrap();
    let r = Robot::deltalab();
    let legs_toml: Vec<String> = (0..6)
        .map(|i| {
            let (a, p) = (r.base_point(i), r.platform_point(i));
            format!(
                "{{ base = [{:?}, {:?}, {:?}], platform = [{:?}, {:?}, {:?}] }}",
                a.x, a.y, a.z, p.x, p.y, p.z
            )
        })
        .collect();
    let legs_json: Vec<Value> = (0..6)
        .map(|i| {
            let (a, p) = (r.base_point(i), r.platform_point(i));
            serde_json::json!({"base": [a.x, a.y, a.z], "platform": [p.x, p.y, p.z]})
        })
        .collect();
    let sym_toml = "leg_range = [0.345, 0.485]\n\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n";
    let sym_json = serde_json::json!({"leg_range": [0.345, 0.485], "symmetric": {"base_radius": 0.27, "platform_radius": 0.195, "base_half_angle_deg": 4.25, "platform_half_angle_deg": 5.885}});
    let files = [
        write(
            dir.path(),
            "explicit.toml",
            &format!(
                "leg_range = [0.345, 0.485]\nlegs = [\n  {}\n]\n",
                legs_toml.join(",\n  ")
            ),
        ),
        write(dir.path(), "symmetric.toml", sym_toml),
        write(
            dir.path(),
            "explicit.json",
            &serde_json::json!({"legs": legs_json, "leg_range": [0.345, 0.485]}).to_string(),
        ),
        write(dir.path(), "symmetric.json", &sym_json.to_string()),
        // JSON without the extension: recognised by its content.
        write(dir.path(), "symmetric.robot", &sym_json.to_string()),
    ];
    let reference = json(&SECTION_V);
    let preset = json(&[
        "fk",
        "--legs",
        "1,2,4",
        "--pose=-0.1,0.1,0.3",
        "--json",
        "--robot",
        "deltalab",
    ]);
    assert_eq!(preset, reference);
    for file in &files {
        let doc = json(&[
            "fk",
            "--robot",
            file,
            "--legs",
            "1,2,4",
            "--pose=-0.1,0.1,0.3",
            "--json",
        ]);
        assert_eq!(doc, reference, "robot file {file}");
    }
    // Without its leg range the same geometry has the same solutions; the second mode (one leg
    // shorter than 0.345 m) becomes physical.
    let no_range = write(
        dir.path(),
        "norange.toml",
        &sym_toml.replace("leg_range = [0.345, 0.485]\n", ""),
    );
    let doc = json(&[
        "fk",
        "--robot",
        &no_range,
        "--legs",
        "1,2,4",
        "--pose=-0.1,0.1,0.3",
        "--json",
    ]);
    assert_eq!(all_t(&doc), all_t(&reference));
    let physical = doc["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["physical"].as_bool().unwrap())
        .count();
    assert_eq!(physical, 2);
}

#[test]
fn bad_single_inputs_give_one_line_errors() {
    let pose = "--pose=-0.1,0.1,0.3";
    fails(&["fk", "--legs", "1,2,7", pose], "unknown leg 7");
    fails(&["fk", "--legs", "1,1,2", pose], "repeated");
    fails(&["fk", "--legs", "1,2", pose], "got 2");
    fails(&["fk", "--legs", "1,2,3,4", pose], "exactly 3 legs");
    fails(&["fk", "--legs", "1,x,3", pose], "not a leg number");
    let good = directions_arg(&Pose::from_position(-0.1, 0.1, 0.3), [1, 2, 4]);
    let rest: Vec<&str> = good.splitn(2, ';').collect();
    fails(
        &[
            "fk",
            "--legs",
            "1,2,4",
            &format!("--directions=0,0,0;{}", rest[1]),
        ],
        "zero",
    );
    fails(
        &[
            "fk",
            "--legs",
            "1,2,4",
            &format!("--directions=nan,0,1;{}", rest[1]),
        ],
        "not finite",
    );
    fails(
        &[
            "fk",
            "--legs",
            "1,2,4",
            &format!("--directions=0,0,2;{}", rest[1]),
        ],
        "not a unit vector",
    );
    fails(
        &["fk", "--legs", "1,2,4", "--directions=0,0,1;0,0,1"],
        "3 directions",
    );
    fails(
        &["fk", "--legs", "1,2,4", "--directions=0,0;0,0,1;0,0,1"],
        "3 components",
    );
    fails(&["fk", "--legs", "1,2,4", "--pose=1,2"], "got 2");
    fails(&["fk", "--legs", "1,2,4", "--pose=0,0,abc"], "not a number");
    fails(&["fk", "--legs", "1,2,4", "--pose=0,0,nan"], "not finite");
    fails(
        &["fk", "--legs", "1,2,4", "--pose=-0.1,0.1,0.3,1,1,0,0"],
        "not unit",
    );
    fails(
        &["fk", "--legs", "1,2,4"],
        "--pose, --directions and --limbs",
    );
    fails(&["fk", pose], "--legs");
}

#[test]
fn bad_robot_and_batch_files_give_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let pose = "--pose=-0.1,0.1,0.3";
    let missing = dir.path().join("missing.toml");
    fails(
        &[
            "fk",
            "--robot",
            missing.to_str().unwrap(),
            "--legs",
            "1,2,4",
            pose,
        ],
        "cannot read robot file",
    );
    let malformed_toml = write(dir.path(), "bad.toml", "legs = [ { base = [0, 0 }\n");
    fails(
        &["fk", "--robot", &malformed_toml, "--legs", "1,2,4", pose],
        "malformed TOML",
    );
    let malformed_json = write(dir.path(), "bad.json", "{\"legs\": [1, 2,");
    fails(
        &["fk", "--robot", &malformed_json, "--legs", "1,2,4", pose],
        "malformed JSON",
    );
    let five = write(
        dir.path(),
        "five.toml",
        "base = [[0.3,0,0],[0,0.3,0],[-0.3,0,0],[0,-0.3,0],[0.2,0.2,0]]\nplatform = [[0.2,0,0],[0,0.2,0],[-0.2,0,0],[0,-0.2,0],[0.1,0.1,0]]\n",
    );
    fails(&["fk", "--robot", &five, "--legs", "1,2,4", pose], "6 legs");
    let r = Robot::deltalab();
    let mut legs: Vec<String> = (0..6)
        .map(|i| {
            let (a, p) = (r.base_point(i), r.platform_point(i));
            format!(
                "{{ base = [{:?}, {:?}, {:?}], platform = [{:?}, {:?}, {:?}] }}",
                a.x, a.y, a.z, p.x, p.y, p.z
            )
        })
        .collect();
    // Platform points of legs 1, 2, 3 on one line.
    let a = r.base_point(2);
    legs[2] = format!(
        "{{ base = [{:?}, {:?}, {:?}], platform = [{:?}, {:?}, {:?}] }}",
        a.x,
        a.y,
        a.z,
        (r.platform_point(0).x + r.platform_point(1).x) / 2.0,
        (r.platform_point(0).y + r.platform_point(1).y) / 2.0,
        0.0
    );
    let collinear = write(
        dir.path(),
        "collinear.toml",
        &format!("legs = [{}]\n", legs.join(", ")),
    );
    fails(
        &["fk", "--robot", &collinear, "--legs", "4,5,6", pose],
        "collinear",
    );
    fails(
        &[
            "fk",
            "--batch",
            dir.path().join("none.jsonl").to_str().unwrap(),
        ],
        "cannot open batch file",
    );
}

#[test]
fn companion_root_finder_gives_the_same_solutions() {
    for pose in [
        "-0.1,0.1,0.3",
        "0,-0.06,0.4",
        "0.05,0.02,0.35,0.98,0.1,-0.1,0.1",
    ] {
        for legs in ["1,2,4", "1,3,5", "2,4,6"] {
            let p = format!("--pose={pose}");
            let base = ["fk", "--legs", legs, p.as_str(), "--json"];
            let a = json(&base);
            let b = json(&[&base[..], &["--roots", "companion"]].concat());
            check_doc_shape(&b);
            assert_same_solutions(&a, &b, 1e-9);
        }
    }
    fails(
        &[
            "fk",
            "--legs",
            "1,2,4",
            "--pose=-0.1,0.1,0.3",
            "--roots",
            "qr",
        ],
        "root finder",
    );
}

#[test]
fn parallel_directions_are_reported_honestly() {
    let vertical = "0,0,1;0,0,1;0,0,1";
    // DeltaLab's platform triangle does not fit between three vertical lines through its
    // base points: no finite solution, and the observation is not degenerate.
    let doc = json(&["fk", "--legs", "1,2,4", "--directions", vertical, "--json"]);
    assert!(doc["degenerate"].is_null());
    assert_eq!(doc["at_infinity"], 8);
    // A platform equal to its base slides along three vertical lines: a curve of solutions.
    let dir = tempfile::tempdir().unwrap();
    let legs: Vec<String> = (0..6)
        .map(|n| {
            let a = std::f64::consts::TAU * n as f64 / 6.0 + 0.1 * n as f64;
            let p = format!("[{}, {}, 0.0]", 0.27 * a.cos(), 0.27 * a.sin());
            format!("{{ base = {p}, platform = {p} }}")
        })
        .collect();
    let robot = write(
        dir.path(),
        "prism.toml",
        &format!("legs = [{}]\n", legs.join(", ")),
    );
    for extra in [&[][..], &["--certify"][..], &["--roots", "companion"][..]] {
        let args = [
            &[
                "fk",
                "--robot",
                robot.as_str(),
                "--legs",
                "1,3,5",
                "--directions",
                vertical,
            ][..],
            extra,
        ]
        .concat();
        let doc = json(&[&args[..], &["--json"]].concat());
        let why = doc["degenerate"].as_str().expect("degenerate reason");
        assert!(why.contains("parallel") && why.contains("curve"), "{why}");
        assert_eq!(doc["complete"], false);
        assert_eq!(doc["solutions"].as_array().unwrap().len(), 0);
        let table = ok(&args);
        assert_eq!(table.lines().count(), 1, "{table}");
        assert!(table.contains("degenerate observation"), "{table}");
    }
}
