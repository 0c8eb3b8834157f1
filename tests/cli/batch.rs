//! `fk --batch` streams (issue 7, part 3): bounded line length, unreadable lines answered with an
//! error line while the batch goes on, output in input order across chunks; and `map` writes its
//! CSV and PNG through temporary files (no temporary file left behind on success).

use serde_json::Value;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_legsight");

fn batch(input: &[u8], extra: &[&str]) -> Vec<Value> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("in.jsonl");
    std::fs::write(&path, input).unwrap();
    let out = Command::new(BIN)
        .args(["fk", "--batch", path.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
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
fn map_writes_its_files_without_leaving_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("map.csv");
    let png = dir.path().join("map.png");
    let out = Command::new(BIN)
        .args([
            "map",
            "--legs",
            "1,2,4",
            "--z",
            "0.3",
            "--x=-0.05:0.05:3",
            "--y=-0.05:0.05:3",
            "--csv",
            csv.to_str().unwrap(),
            "--png",
            png.to_str().unwrap(),
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, vec!["map.csv", "map.png"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 9);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // A failed write (the CSV's directory does not exist) leaves nothing and fails in one line.
    let missing = dir.path().join("no-such-dir").join("map.csv");
    let out = Command::new(BIN)
        .args([
            "map",
            "--legs",
            "1,2,4",
            "--z",
            "0.3",
            "--x=-0.05:0.05:2",
            "--y=-0.05:0.05:2",
            "--csv",
            missing.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("map.csv"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}
