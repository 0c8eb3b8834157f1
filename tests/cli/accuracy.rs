//! Integration tests of `legsight accuracy` and `legsight map`.

use std::process::Command;

fn legsight(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_legsight"))
        .args(args)
        .output()
        .expect("run legsight")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = legsight(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn accuracy_json_has_the_spec_keys() {
    let v = json(&[
        "accuracy",
        "--legs",
        "1,2,5",
        "--pose",
        "0,-0.06,0.4",
        "--phi-deg",
        "0.01",
        "--json",
    ]);
    let get = |k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("{k} missing in {v}"))
    };
    let (mx, mw) = (
        get("max_position_error_m"),
        get("max_orientation_error_rad"),
    );
    let (bx, bw) = (get("bound_position_m"), get("bound_orientation_rad"));
    assert!(mx > 0.0 && mx <= bx && mw > 0.0 && mw <= bw);
    // Fig. 7 goal: {1,2,5} is more accurate than {1,3,5}.
    let w = json(&[
        "accuracy",
        "--legs",
        "1,3,5",
        "--pose",
        "0,-0.06,0.4",
        "--json",
    ]);
    assert!(mx < w["max_position_error_m"].as_f64().unwrap());
}

#[test]
fn accuracy_table_by_default() {
    let out = legsight(&[
        "accuracy",
        "--legs",
        "1,2,3,4,5,6",
        "--pose",
        "0,0,0.4,1,0,0,0",
    ]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("position error (mm)") && text.contains("upper bound"));
}

#[test]
fn map_writes_csv_and_png() {
    let dir = std::env::temp_dir().join(format!("legsight-cli-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (csv, png) = (dir.join("m.csv"), dir.join("m.png"));
    let out = legsight(&[
        "map",
        "--legs",
        "1,2,5",
        "--z",
        "0.4",
        "--x",
        "-0.1:0.1:7",
        "--y",
        "-0.1:0.05:5",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x,y,max_position_error_m,max_orientation_error_rad,singularity_distance"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 35);
    assert!(rows.iter().all(|r| r.split(',').count() == 5));
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.len() > 1000 && bytes.starts_with(b"\x89PNG"));
    // JSON summary, with an orientation.
    let v = json(&[
        "map",
        "--legs",
        "1,3,5",
        "--z",
        "0.38",
        "--x",
        "0:0.1:3",
        "--y",
        "0:0.1:2",
        "--orientation",
        "0.999,0.02,0.0,0.03",
        "--json",
    ]);
    assert_eq!(v["points"].as_u64(), Some(6));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_one_line_error() {
    let cases: &[&[&str]] = &[
        &[
            "accuracy",
            "--legs",
            "1,2,5",
            "--pose",
            "0,0,0.4",
            "--phi-deg",
            "0",
        ],
        &[
            "accuracy",
            "--legs",
            "1,2,5",
            "--pose",
            "0,0,0.4",
            "--phi-deg",
            "-1",
        ],
        &[
            "accuracy",
            "--legs",
            "1,2,5",
            "--pose",
            "0,0,0.4",
            "--phi-deg",
            "NaN",
        ],
        &[
            "accuracy",
            "--legs",
            "1,2,5",
            "--pose",
            "0,0,0.4",
            "--phi-deg",
            "inf",
        ],
        &["accuracy", "--legs", "1,2", "--pose", "0,0,0.4"],
        &["accuracy", "--legs", "1,2,7", "--pose", "0,0,0.4"],
        &["map", "--legs", "1,2", "--z", "0.4"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:0"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0.1:0.1:5"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--y", "0.2:0.1:5"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "a:1:3"],
        &["map", "--legs", "1,2,5", "--z", "0.4", "--phi-deg", "0"],
        &[
            "map",
            "--legs",
            "1,2,5",
            "--z",
            "0.4",
            "--orientation",
            "1,0,0",
        ],
    ];
    for args in cases {
        let out = legsight(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.starts_with("error:"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    }
}
