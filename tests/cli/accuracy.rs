//! `legsight accuracy` (docs/cli.md, `accuracy`; the paper's Section IV.A): the largest pose
//! error when each observed direction is off by `phi`, in JSON and as a table, and its bad input.

use crate::runner::{fails, json, ok};

#[test]
fn accuracy_json_has_the_documented_keys() {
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
    let text = ok(&[
        "accuracy",
        "--legs",
        "1,2,3,4,5,6",
        "--pose",
        "0,0,0.4,1,0,0,0",
    ]);
    assert!(text.contains("position error (mm)") && text.contains("upper bound"));
}

#[test]
fn bad_input_is_one_line_error() {
    for (args, needle) in [
        (
            &[
                "accuracy",
                "--legs",
                "1,2,5",
                "--pose",
                "0,0,0.4",
                "--phi-deg",
                "0",
            ][..],
            "--phi-deg",
        ),
        (
            &[
                "accuracy",
                "--legs",
                "1,2,5",
                "--pose",
                "0,0,0.4",
                "--phi-deg",
                "-1",
            ],
            "--phi-deg",
        ),
        (
            &[
                "accuracy",
                "--legs",
                "1,2,5",
                "--pose",
                "0,0,0.4",
                "--phi-deg",
                "NaN",
            ],
            "--phi-deg",
        ),
        (
            &[
                "accuracy",
                "--legs",
                "1,2,5",
                "--pose",
                "0,0,0.4",
                "--phi-deg",
                "inf",
            ],
            "--phi-deg",
        ),
        (
            &["accuracy", "--legs", "1,2", "--pose", "0,0,0.4"],
            "3 to 6 legs",
        ),
        (
            &["accuracy", "--legs", "1,2,7", "--pose", "0,0,0.4"],
            "unknown leg 7",
        ),
    ] {
        fails(args, needle);
    }
}
