//! Integration tests of `legsight gsfk` (issue 18): the JSON document and the table, the
//! `--lengths` and `--pose` forms, Dietmaier's platform from a robot file (40 real solutions,
//! proved complete), an architecturally singular robot reported as such, batch mode with good
//! and bad lines, the `--compare` output, and one-line errors (exit 2, no panic) for bad input.

use crate::runner::{json, ok};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is not a number"))
}

fn write_temp(dir: &tempfile::TempDir, name: &str, text: &str) -> String {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

const DIETMAIER: &str = r#"{"base": [[0,0,0],[1.107915,0,0],[0.549094,0.756063,0],[0.735077,-0.223935,0.525991],[0.514188,-0.526063,-0.368418],[0.590473,0.094733,-0.205018]],
 "platform": [[0,0,0],[0.542805,0,0],[0.956919,-0.528915,0],[0.665885,-0.353482,1.402538],[0.478359,1.158742,0.107672],[-0.137087,-0.235121,0.353913]]}"#;
const DIETMAIER_LENGTHS: &str = "1,0.645275,1.086284,1.503439,1.281933,0.771071";

/// The keys of the document and of each solution.
fn check_shape(doc: &Value, certified: bool) {
    let mut keys: Vec<&str> = doc
        .as_object()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "at_infinity",
            "attempts",
            "complete",
            "id",
            "lengths",
            "n_real",
            "n_solutions",
            "singular",
            "solutions"
        ]
    );
    let sols = doc["solutions"].as_array().unwrap();
    assert_eq!(sols.len() as u64, doc["n_solutions"].as_u64().unwrap());
    let mut n_real = 0;
    for s in sols {
        let mut k: Vec<&str> = s.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        k.sort();
        assert_eq!(
            k,
            [
                "certified",
                "position",
                "position_complex",
                "quaternion",
                "real",
                "residual"
            ]
        );
        assert_eq!(s["certified"].is_boolean(), certified);
        let pc = s["position_complex"].as_array().unwrap();
        assert_eq!(pc.len(), 3);
        if s["real"].as_bool().unwrap() {
            n_real += 1;
            let q = s["quaternion"].as_array().unwrap();
            assert!(f(&q[0]) >= 0.0);
            let norm: f64 = q.iter().map(|v| f(v) * f(v)).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-12);
            for (i, c) in pc.iter().enumerate() {
                assert_eq!(f(&c[1]), 0.0);
                assert!((f(&c[0]) - f(&s["position"][i])).abs() < 1e-12);
            }
        } else {
            assert!(s["position"].is_null() && s["quaternion"].is_null());
        }
        assert!(f(&s["residual"]) < 1e-10);
    }
    assert_eq!(n_real, doc["n_real"].as_u64().unwrap());
}

#[test]
fn dietmaier_from_a_robot_file_has_40_real_certified_solutions() {
    let dir = tempfile::tempdir().unwrap();
    let robot = write_temp(&dir, "dietmaier.json", DIETMAIER);
    let doc = json(&[
        "gsfk",
        "--robot",
        &robot,
        "--lengths",
        DIETMAIER_LENGTHS,
        "--certify",
        "--json",
    ]);
    check_shape(&doc, true);
    assert_eq!(doc["n_solutions"], 40);
    assert_eq!(doc["n_real"], 40);
    assert_eq!(doc["complete"], true);
    assert!(
        doc["solutions"]
            .as_array()
            .unwrap()
            .iter()
            .all(|s| s["certified"] == true)
    );
    let table = ok(&[
        "gsfk",
        "--robot",
        &robot,
        "--lengths",
        DIETMAIER_LENGTHS,
        "--certify",
    ]);
    assert!(table.contains("40 solutions, 40 real"), "{table}");
    assert!(table.contains("proved complete"), "{table}");
}

#[test]
fn pose_form_finds_the_pose_and_tables_match_json() {
    let doc = json(&["gsfk", "--pose=-0.1,0.1,0.3", "--json"]);
    check_shape(&doc, false);
    assert!(doc["complete"].is_null());
    let found = doc["solutions"].as_array().unwrap().iter().any(|s| {
        s["real"] == true
            && (f(&s["position"][0]) + 0.1).abs() < 1e-9
            && (f(&s["position"][1]) - 0.1).abs() < 1e-9
            && (f(&s["position"][2]) - 0.3).abs() < 1e-9
            && (f(&s["quaternion"][0]) - 1.0).abs() < 1e-9
    });
    assert!(found, "the pose is not among the solutions");
    // The lengths of the pose, given back with --lengths, give the same solution count.
    let l: Vec<String> = doc["lengths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| format!("{}", f(v)))
        .collect();
    let again = json(&["gsfk", "--lengths", &l.join(","), "--json"]);
    assert_eq!(again["n_solutions"], doc["n_solutions"]);
    assert_eq!(again["n_real"], doc["n_real"]);
    let table = ok(&["gsfk", "--pose=-0.1,0.1,0.3"]);
    assert!(table.contains(&format!(
        "{} solutions, {} real",
        doc["n_solutions"], doc["n_real"]
    )));
    assert!(table.contains("(-0.1000, 0.1000, 0.3000)"));
}

#[test]
fn architecturally_singular_robot_is_reported_not_solved() {
    // Griffis-Duffy: joints at the vertices and edge midpoints of two triangles, each vertex
    // paired with a midpoint.
    let v = |r: f64, k: f64, t0: f64| {
        let t = t0 + k * std::f64::consts::TAU / 3.0;
        [r * t.cos(), r * t.sin(), 0.0]
    };
    let mid = |a: [f64; 3], b: [f64; 3]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, 0.0];
    let (b0, b1, b2) = (v(1.0, 0.0, 0.0), v(1.0, 1.0, 0.0), v(1.0, 2.0, 0.0));
    let (p0, p1, p2) = (v(0.5, 0.0, 0.3), v(0.5, 1.0, 0.3), v(0.5, 2.0, 0.3));
    let base = [b0, mid(b0, b1), b1, mid(b1, b2), b2, mid(b2, b0)];
    let plat = [mid(p2, p0), p0, mid(p0, p1), p1, mid(p1, p2), p2];
    let text = serde_json::json!({"base": base, "platform": plat}).to_string();
    let dir = tempfile::tempdir().unwrap();
    let robot = write_temp(&dir, "gd.json", &text);
    let doc = json(&[
        "gsfk",
        "--robot",
        &robot,
        "--lengths",
        "1,1,1,1,1,1",
        "--json",
        "--certify",
    ]);
    assert!(
        doc["singular"]
            .as_str()
            .unwrap()
            .contains("architecturally singular")
    );
    assert_eq!(doc["complete"], false);
    assert_eq!(doc["n_solutions"], 0);
    let table = ok(&["gsfk", "--robot", &robot, "--lengths", "1,1,1,1,1,1"]);
    assert!(
        table.contains("not solved: architecturally singular"),
        "{table}"
    );
}

#[test]
fn batch_lines_in_order_with_errors_inline() {
    let dir = tempfile::tempdir().unwrap();
    let lines = [
        r#"{"id": "a", "pose": {"position": [-0.1, 0.1, 0.3]}}"#.to_string(),
        r#"{"id": "b", "lengths": [0.4, 0.4, 0.4, 0.4, 0.4]}"#.to_string(),
        "not json".to_string(),
        format!(r#"{{"id": 4, "robot": {DIETMAIER}, "lengths": [{DIETMAIER_LENGTHS}]}}"#)
            .replace('\n', " "),
        r#"{"id": 5, "lengths": [0.4, 0.4, -0.4, 0.4, 0.4, 0.4]}"#.to_string(),
    ];
    let path = write_temp(&dir, "in.jsonl", &(lines.join("\n") + "\n"));
    let out = ok(&["gsfk", "--batch", &path, "--certify"]);
    let docs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(docs.len(), 5);
    assert_eq!(docs[0]["id"], "a");
    check_shape(&docs[0], true);
    assert!(docs[1]["error"].as_str().unwrap().contains("6 legs"));
    assert!(
        docs[2]["id"].is_null()
            && docs[2]["error"]
                .as_str()
                .unwrap()
                .contains("malformed JSON")
    );
    assert_eq!(docs[3]["id"], 4);
    assert_eq!(docs[3]["n_real"], 40);
    assert_eq!(docs[3]["complete"], true);
    assert!(docs[4]["error"].as_str().unwrap().contains("positive"));
}

#[test]
fn compare_shows_hidden_modes_that_are_not_gs_modes() {
    let doc = json(&["gsfk", "--pose=-0.1,0.1,0.3", "--compare", "--json"]);
    let triples = doc["triples"].as_array().unwrap();
    assert_eq!(triples.len(), 20);
    let t124 = triples
        .iter()
        .find(|t| t["legs"] == serde_json::json!([1, 2, 4]))
        .unwrap();
    let modes = t124["modes"].as_array().unwrap();
    // The desired pose is a hidden mode and a GS mode; the paper's second assembly mode of
    // {1,2,4} (x=-0.066, y=0.090, z=0.239) is a hidden mode whose leg lengths differ.
    assert!(
        modes
            .iter()
            .any(|m| m["is_given_pose"] == true && m["is_gs_mode"] == true)
    );
    let second = modes
        .iter()
        .find(|m| {
            (f(&m["position"][0]) + 0.066).abs() < 1e-3
                && (f(&m["position"][2]) - 0.239).abs() < 1e-3
        })
        .expect("the second assembly mode of Section V");
    assert_eq!(second["is_gs_mode"], false);
    assert!(f(&second["max_length_difference_m"]) > 0.01);
    for t in triples {
        let n = t["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["is_gs_mode"] == false)
            .count();
        assert_eq!(n as u64, t["not_gs_modes"].as_u64().unwrap());
        for m in t["modes"].as_array().unwrap() {
            let is_gs = m["is_gs_mode"].as_bool().unwrap();
            assert_eq!(is_gs, f(&m["max_length_difference_m"]) < 1e-8);
            assert_eq!(is_gs, !m["gs_mode"].is_null());
        }
    }
    let table = ok(&["gsfk", "--pose=-0.1,0.1,0.3", "--compare"]);
    assert!(table.contains("legs {1,2,4}:"), "{table}");
    assert!(table.contains("not a GS mode: leg lengths differ by up to"));
    assert!(table.contains("(the given pose)"));
}
