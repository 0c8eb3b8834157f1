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

#[test]
fn accuracy_through_the_camera() {
    let base = [
        "accuracy",
        "--pose",
        "0,-0.06,0.4",
        "--camera",
        "deltalab",
        "--json",
    ];
    let run = |legs: &str, extra: &[&str]| {
        let mut args = base.to_vec();
        args.extend(["--legs", legs]);
        args.extend(extra);
        json(&args)
    };
    let v = run("1,2,5", &[]);
    let f = |v: &serde_json::Value, k: &str| {
        v[k].as_f64()
            .unwrap_or_else(|| panic!("{k} missing in {v}"))
    };
    let (mx, bx, sx) = (
        f(&v, "max_position_error_m"),
        f(&v, "bound_position_m"),
        f(&v, "position_std_m"),
    );
    assert!(sx > 0.0 && sx < mx && mx <= bx, "{v}");
    assert!(f(&v, "orientation_std_rad") > 0.0);
    // Three legs: no weighted controller.
    assert!(v["weighted_position_std_m"].is_null(), "{v}");
    assert_eq!(v["observable"], true);
    let legs = v["camera_legs"].as_array().unwrap();
    assert_eq!(legs.len(), 3);
    for l in legs {
        assert_eq!(l["observable"], true);
        assert!(l["kappa"].as_f64().unwrap() > 1.0);
        assert!(l["sigma_depth_rad"].as_f64() > l["sigma_in_image_rad"].as_f64());
    }
    // k scales the maximum, not the spread; the noise scales both.
    let k1 = run("1,2,5", &["--k-sigma", "1"]);
    assert!((3.0 * f(&k1, "max_position_error_m") / mx - 1.0).abs() < 1e-9);
    assert_eq!(f(&k1, "position_std_m"), sx);
    let noisy = run("1,2,5", &["--sigma-px", "0.2"]);
    assert!((f(&noisy, "position_std_m") / (2.0 * sx) - 1.0).abs() < 1e-9);
    // Six legs: the weighted controller's spread, never larger.
    let all = run("1,2,3,4,5,6", &["--points", "30"]);
    assert!(f(&all, "weighted_position_std_m") <= f(&all, "position_std_m"));
    assert!(f(&all, "weighted_orientation_std_rad") <= f(&all, "orientation_std_rad"));
    assert_eq!(all["points"], 30);
    let text = ok(&[
        "accuracy", "--legs", "1,2,3,4", "--pose", "0,0,0.4", "--camera", "deltalab",
    ]);
    assert!(
        text.contains("through the camera") && text.contains("weighted"),
        "{text}"
    );
    assert!(text.contains("leg 4: observable, kappa"), "{text}");
}
