//! `legsight fk --batch` (docs/cli.md, `fk`, batch input): good and bad lines answered in input
//! order whatever the chunk size, stdin as input, bounded line length, unreadable lines answered
//! with an error line while the batch goes on.

use crate::fk::{
    SECTION_V, assert_same_solutions, check_doc_shape, deltalab_robot_json, keys, sorted,
};
use crate::runner::{json, json_lines, legsight, legsight_with_stdin, ok};
use legsight_solver::{Pose, Robot, kinematics};
use serde_json::Value;

/// Runs `fk --batch` on `input` (written to a file) with `extra` flags; returns the output lines.
fn batch(input: &[u8], extra: &[&str]) -> Vec<Value> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("in.jsonl");
    std::fs::write(&path, input).unwrap();
    let mut args = vec!["fk", "--batch", path.to_str().unwrap()];
    args.extend_from_slice(extra);
    let r = legsight(&args);
    assert!(r.success(), "{}", r.stderr);
    json_lines(&r)
}

const GOOD: &str = r#"{"id": 1, "legs": [1, 2, 4], "pose": {"position": [-0.1, 0.1, 0.3]}}"#;

#[test]
fn overlong_and_non_utf8_lines_get_an_error_and_the_batch_goes_on() {
    let mut input = Vec::new();
    input.extend_from_slice(GOOD.as_bytes());
    input.push(b'\n');
    // A 3 MiB line (over the 1 MiB limit), never held in memory whole.
    input.extend_from_slice(br#"{"id": 2, "legs": [1, 2, 4], "pad": ""#);
    input.extend(std::iter::repeat_n(b'x', 3 << 20));
    input.extend_from_slice(b"\"}\n");
    input.extend_from_slice(b"{\"id\": \"\xff\xfe\"}\r\n");
    input.extend_from_slice(GOOD.replace("\"id\": 1", "\"id\": 4").as_bytes()); // no final newline
    let out = batch(&input, &[]);
    assert_eq!(out.len(), 4, "{out:?}");
    assert_eq!(out[0]["id"], 1);
    assert_eq!(out[0]["n_real"], 2);
    assert_eq!(out[1]["id"], Value::Null);
    assert!(
        out[1]["error"]
            .as_str()
            .unwrap()
            .contains("line 2 is longer than"),
        "{}",
        out[1]
    );
    assert!(
        out[2]["error"]
            .as_str()
            .unwrap()
            .contains("line 3 is not valid UTF-8"),
        "{}",
        out[2]
    );
    assert_eq!(out[3]["id"], 4);
    assert_eq!(out[3]["n_real"], 2);
}

#[test]
fn output_keeps_input_order_across_chunks() {
    let mut input = String::new();
    for i in 0..50 {
        if i % 7 == 3 {
            input.push_str(&format!("{{\"id\": {i}, \"legs\": [1, 2, 9]}}\n\n"));
        } else {
            input.push_str(&GOOD.replace("\"id\": 1", &format!("\"id\": {i}")));
            input.push('\n');
        }
    }
    let out = batch(input.as_bytes(), &["--chunk", "4"]);
    let ids: Vec<i64> = out.iter().map(|v| v["id"].as_i64().unwrap()).collect();
    assert_eq!(ids, (0..50).collect::<Vec<_>>());
    assert!(out[3]["error"].is_string());
}

#[test]
fn batch_good_and_bad_lines_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let mut collinear = deltalab_robot_json();
    collinear["platform"][2] = serde_json::json!([0.0, 0.0, 0.0]);
    collinear["platform"][0] = serde_json::json!([0.1, 0.0, 0.0]);
    collinear["platform"][1] = serde_json::json!([-0.1, 0.0, 0.0]);
    let u = kinematics::inverse(&Robot::deltalab(), &Pose::from_position(-0.1, 0.1, 0.3))
        .unwrap()
        .directions;
    let d = |n: usize| [u[n - 1].x, u[n - 1].y, u[n - 1].z];
    let pose =
        serde_json::json!({"position": [-0.1, 0.1, 0.3], "quaternion": [1.0, 0.0, 0.0, 0.0]});
    let mut deltalab_with_range = deltalab_robot_json();
    deltalab_with_range["leg_range"] = serde_json::json!([0.345, 0.485]);
    let lines: Vec<(Value, String, Option<&str>)> = vec![
        (
            serde_json::json!(1),
            serde_json::json!({"id": 1, "legs": [1, 2, 4], "pose": pose}).to_string(),
            None,
        ),
        (
            Value::Null,
            "{\"id\": 2, \"legs\": [1, 2, 4], \"pose\": ".into(),
            Some("malformed JSON"),
        ),
        (
            serde_json::json!("dirs"),
            serde_json::json!({"id": "dirs", "legs": [1, 2, 4], "directions": [d(1), d(2), d(4)]})
                .to_string(),
            None,
        ),
        (
            serde_json::json!(3),
            serde_json::json!({"id": 3, "legs": [1, 2, 7], "pose": pose}).to_string(),
            Some("unknown leg 7"),
        ),
        (
            serde_json::json!(4),
            serde_json::json!({"id": 4, "legs": [1, 1, 2], "pose": pose}).to_string(),
            Some("repeated"),
        ),
        (
            serde_json::json!(5),
            serde_json::json!({"id": 5, "legs": [1, 2], "pose": pose}).to_string(),
            Some("3 legs"),
        ),
        (
            serde_json::json!(6),
            serde_json::json!({"id": 6, "legs": [1, 2, 4], "directions": [[0.0, 0.0, 2.0], d(2), d(4)]})
                .to_string(),
            Some("not a unit vector"),
        ),
        (
            serde_json::json!(7),
            serde_json::json!({"id": 7, "legs": [1, 2, 4], "directions": [d(1), [0.0, 0.0, 0.0], d(4)]})
                .to_string(),
            Some("zero"),
        ),
        (
            serde_json::json!(8),
            serde_json::json!({"id": 8, "legs": [1, 2, 4]}).to_string(),
            Some("directions"),
        ),
        (
            serde_json::json!({"k": [9]}),
            serde_json::json!({"id": {"k": [9]}, "robot": collinear, "legs": [1, 2, 4], "pose": pose})
                .to_string(),
            Some("collinear"),
        ),
        (
            serde_json::json!("robot"),
            serde_json::json!({"id": "robot", "robot": deltalab_with_range, "legs": [1, 2, 4], "pose": pose})
                .to_string(),
            None,
        ),
        (
            serde_json::json!(10),
            serde_json::json!({"id": 10, "legs": [1, 2, 4], "pose": {"position": [-0.1, 0.1, 0.3], "quaternion": [1.0, 1.0, 0.0, 0.0]}})
                .to_string(),
            Some("not unit"),
        ),
        (
            serde_json::json!(11),
            serde_json::json!({"id": 11, "legs": [1, 2, 4], "pose": pose}).to_string(),
            None,
        ),
    ];
    let path = dir.path().join("batch.jsonl");
    let mut text: String = lines.iter().map(|l| format!("{}\n", l.1)).collect();
    text.push('\n'); // a blank line is no input
    std::fs::write(&path, text).unwrap();
    let reference = json(&SECTION_V);
    for chunk in ["4096", "1", "3"] {
        let out = ok(&["fk", "--batch", path.to_str().unwrap(), "--chunk", chunk]);
        let got: Vec<Value> = out
            .lines()
            .map(|l| serde_json::from_str(l).expect("each output line is JSON"))
            .collect();
        assert_eq!(got.len(), lines.len(), "one output line per input line");
        for ((id, input, err), g) in lines.iter().zip(&got) {
            assert_eq!(&g["id"], id, "order or id of {input}");
            match err {
                Some(needle) => {
                    assert_eq!(keys(g), sorted(&["id", "error"]), "{g}");
                    let e = g["error"].as_str().unwrap();
                    assert!(
                        e.to_lowercase().contains(&needle.to_lowercase()),
                        "error {e:?} for {input} does not name {needle:?}"
                    );
                    assert!(!e.contains('\n'));
                }
                None => {
                    check_doc_shape(g);
                    assert_same_solutions(g, &reference, 1e-12);
                }
            }
        }
    }
}

#[test]
fn batch_reads_stdin() {
    let line =
        serde_json::json!({"id": "s", "legs": [1, 2, 4], "pose": {"position": [-0.1, 0.1, 0.3]}});
    let r = legsight_with_stdin(
        &["fk", "--batch", "/dev/stdin"],
        format!("{line}\n{line}\n").as_bytes(),
    );
    assert!(r.success(), "{}", r.stderr);
    let out = json_lines(&r);
    assert_eq!(out.len(), 2);
    for v in out {
        assert_eq!(v["n_real"], 2);
        assert_eq!(v["id"], "s");
    }
}
