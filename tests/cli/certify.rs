//! `legsight fk --certify` (docs/cli.md, `fk`; docs/certify.md): certificates and completeness
//! in the JSON output, the table's certificate column, and batch mode.

use crate::runner::{json, json_lines, legsight, ok};
use serde_json::Value;

fn section_v(extra: &[&str]) -> Value {
    let mut args = vec!["fk", "--legs", "1,2,4", "--pose", "-0.1,0.1,0.3", "--json"];
    args.extend_from_slice(extra);
    json(&args)
}

#[test]
fn section_v_all_eight_certified_and_complete() {
    let doc = section_v(&["--certify"]);
    assert_eq!(doc["complete"], Value::Bool(true));
    let sols = doc["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 8);
    assert!(sols.iter().all(|s| s["certified"] == Value::Bool(true)));
    assert_eq!(doc["n_real"], 2);
}

#[test]
fn without_certify_fields_are_null() {
    let doc = section_v(&[]);
    assert!(doc["complete"].is_null());
    let sols = doc["solutions"].as_array().unwrap();
    assert!(sols.iter().all(|s| s["certified"].is_null()));
}

#[test]
fn human_table_has_cert_column_and_completeness_line() {
    let out = ok(&[
        "fk",
        "--legs",
        "1,2,4",
        "--pose",
        "-0.1,0.1,0.3",
        "--certify",
    ]);
    assert!(out.contains("cert"), "{out}");
    assert!(out.contains("solution set proved complete"), "{out}");
    let out = ok(&["fk", "--legs", "1,2,4", "--pose", "-0.1,0.1,0.3"]);
    assert!(!out.contains("proved complete"), "{out}");
}

#[test]
fn batch_with_certify() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("certify.jsonl");
    let lines = [
        r#"{"id": 1, "legs": [1,2,4], "pose": {"position": [-0.1, 0.1, 0.3], "quaternion": [1, 0, 0, 0]}}"#,
        r#"{"id": "bad", "legs": [1,2,9], "pose": {"position": [0, 0, 0.3], "quaternion": [1, 0, 0, 0]}}"#,
        r#"{"id": 3, "legs": [2,3,6], "pose": {"position": [0.02, -0.03, 0.35], "quaternion": [0.99, 0.05, -0.08, 0.1]}}"#,
    ];
    std::fs::write(&path, lines.join("\n")).unwrap();
    let p = path.to_str().unwrap();
    let certified = legsight(&["fk", "--batch", p, "--certify"]);
    let uncertified = legsight(&["fk", "--batch", p]);
    assert!(certified.success(), "{}", certified.stderr);
    assert!(uncertified.success(), "{}", uncertified.stderr);
    let docs = json_lines(&certified);
    assert_eq!(docs.len(), 3);
    assert_eq!(docs[0]["id"], 1);
    assert_eq!(docs[0]["complete"], Value::Bool(true));
    assert!(docs[1]["error"].is_string());
    assert_eq!(docs[2]["id"], 3);
    for d in [&docs[0], &docs[2]] {
        assert!(d["complete"].is_boolean());
        let sols = d["solutions"].as_array().unwrap();
        assert!(sols.iter().all(|s| s["certified"].is_boolean()));
        if d["complete"] == Value::Bool(true) {
            assert!(sols.iter().all(|s| s["certified"] == Value::Bool(true)));
        }
    }
    let plain = json_lines(&uncertified);
    assert!(plain[0]["complete"].is_null());
    assert!(plain[0]["solutions"][0]["certified"].is_null());
}
