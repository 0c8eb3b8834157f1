//! `legsight fk --certify`: certificates and completeness in the JSON output (SPEC 4).

use serde_json::Value;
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

fn section_v(extra: &[&str]) -> Value {
    let mut args = vec!["fk", "--legs", "1,2,4", "--pose", "-0.1,0.1,0.3", "--json"];
    args.extend_from_slice(extra);
    let (ok, out, err) = legsight(&args);
    assert!(ok, "{err}");
    serde_json::from_str(&out).expect("one JSON document")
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
    let (ok, out, err) = legsight(&[
        "fk",
        "--legs",
        "1,2,4",
        "--pose",
        "-0.1,0.1,0.3",
        "--certify",
    ]);
    assert!(ok, "{err}");
    assert!(out.contains("cert"), "{out}");
    assert!(out.contains("solution set proved complete"), "{out}");
    let (ok, out, _) = legsight(&["fk", "--legs", "1,2,4", "--pose", "-0.1,0.1,0.3"]);
    assert!(ok);
    assert!(!out.contains("proved complete"));
}

#[test]
fn batch_with_certify() {
    let path =
        std::env::temp_dir().join(format!("legsight_cli_certify_{}.jsonl", std::process::id()));
    let lines = [
        r#"{"id": 1, "legs": [1,2,4], "pose": {"position": [-0.1, 0.1, 0.3], "quaternion": [1, 0, 0, 0]}}"#,
        r#"{"id": "bad", "legs": [1,2,9], "pose": {"position": [0, 0, 0.3], "quaternion": [1, 0, 0, 0]}}"#,
        r#"{"id": 3, "legs": [2,3,6], "pose": {"position": [0.02, -0.03, 0.35], "quaternion": [0.99, 0.05, -0.08, 0.1]}}"#,
    ];
    std::fs::write(&path, lines.join("\n")).unwrap();
    let p = path.to_str().unwrap();
    let (ok, out, err) = legsight(&["fk", "--batch", p, "--certify"]);
    let (ok2, out2, _) = legsight(&["fk", "--batch", p]);
    std::fs::remove_file(&path).ok();
    assert!(ok && ok2, "{err}");
    let docs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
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
    let plain: Vec<Value> = out2
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(plain[0]["complete"].is_null());
    assert!(plain[0]["solutions"][0]["certified"].is_null());
}
