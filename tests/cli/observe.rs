//! Integration tests of the camera commands (docs/camera.md, docs/cli.md): `observe` (table, JSON
//! keys, `--png`), `fk --camera --limbs` and the batch key `limbs` fed from `observe --json`,
//! camera files in every form, and a robot file carrying a `[camera]` table.

use crate::runner::{json as ok_json, ok};
use legsight_solver::{Pose, Robot, kinematics};
use serde_json::Value;

fn v3(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap();
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

/// The `--limbs` argument of `legs` from an `observe --json` document.
fn limbs_arg(doc: &Value, legs: &[usize]) -> String {
    legs.iter()
        .map(|&n| {
            doc["legs"][n - 1]["limbs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|l| {
                    v3(&l["line_px"])
                        .iter()
                        .map(|x| format!("{x:?}"))
                        .collect::<Vec<_>>()
                        .join(",")
                })
                .collect::<Vec<_>>()
                .join(";")
        })
        .collect::<Vec<_>>()
        .join("|")
}

/// The smallest `|dp| + |angle|` of a real solution of an `fk --json` document to `pose`.
fn recovery_error(fk: &Value, pose: &Pose) -> f64 {
    fk["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["real"].as_bool().unwrap())
        .map(|s| {
            let p = v3(&s["position"]);
            let q = s["quaternion"].as_array().unwrap();
            let q = [0, 1, 2, 3].map(|i| q[i].as_f64().unwrap());
            let got = Pose::try_from_parts(p, q).unwrap();
            got.distance_to(pose) + got.angle_to(pose)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn observe_json_has_the_spec_keys_and_the_true_directions() {
    let pose = Pose::from_position(-0.1, 0.1, 0.3);
    let doc = ok_json(&["observe", "--pose=-0.1,0.1,0.3", "--json"]);
    let legs = doc["legs"].as_array().unwrap();
    assert_eq!(legs.len(), 6);
    assert_eq!(doc["n_observable"], 6);
    let u = kinematics::inverse(&Robot::deltalab(), &pose)
        .unwrap()
        .directions;
    for (i, l) in legs.iter().enumerate() {
        for key in [
            "leg",
            "observable",
            "visible_fraction",
            "distance_m",
            "kappa",
            "direction",
            "limbs",
            "sigma_in_image_rad",
            "sigma_depth_rad",
            "covariance",
        ] {
            assert!(l.get(key).is_some(), "leg {i}: no {key}");
        }
        assert_eq!(l["leg"], i + 1);
        assert_eq!(l["observable"], true);
        let d = v3(&l["direction"]);
        for c in 0..3 {
            assert!((d[c] - u[i][c]).abs() < 1e-12);
        }
        let limbs = l["limbs"].as_array().unwrap();
        assert_eq!(limbs.len(), 2);
        for limb in limbs {
            for key in ["normal", "line_px", "segment_px"] {
                assert!(limb.get(key).is_some(), "no {key}");
            }
            let [a, b, _] = v3(&limb["line_px"]);
            assert!((a * a + b * b - 1.0).abs() < 1e-12);
            assert_eq!(limb["segment_px"].as_array().unwrap().len(), 2);
        }
        let cov = l["covariance"].as_array().unwrap();
        assert_eq!(cov.len(), 3);
        let sd = l["sigma_depth_rad"].as_f64().unwrap();
        let si = l["sigma_in_image_rad"].as_f64().unwrap();
        assert!(sd > si && si > 0.0);
        assert!(l["kappa"].as_f64().unwrap() > 5.0);
    }
    // Noise scales the standard deviations linearly.
    let doc2 = ok_json(&[
        "observe",
        "--pose=-0.1,0.1,0.3",
        "--json",
        "--sigma-px",
        "0.2",
    ]);
    let r = doc2["legs"][0]["sigma_depth_rad"].as_f64().unwrap()
        / doc["legs"][0]["sigma_depth_rad"].as_f64().unwrap();
    assert!((r - 2.0).abs() < 1e-12, "{r}");
}

#[test]
fn observe_table_and_pictures() {
    let table = ok(&["observe", "--pose=0,-0.06,0.4"]);
    assert!(table.contains("6 of 6 legs observable"), "{table}");
    assert!(table.contains("kappa"));
    let dir = tempfile::tempdir().unwrap();
    for name in ["cam.png", "cam.svg"] {
        let p = dir.path().join(name);
        ok(&[
            "observe",
            "--pose=-0.1,0.1,0.3",
            "--png",
            p.to_str().unwrap(),
        ]);
        assert!(std::fs::metadata(&p).unwrap().len() > 5000, "{name}");
    }
    let png = std::fs::read(dir.path().join("cam.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The synthetic image has the camera's size.
    let w = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
    let h = u32::from_be_bytes([png[20], png[21], png[22], png[23]]);
    assert_eq!((w, h), (1280, 1024));
}

/// Limbs from `observe --json` fed back to `fk --camera` recover the pose, for several triples
/// and poses, on the command line and in a batch.
#[test]
fn observed_limbs_fed_back_to_fk_recover_the_pose() {
    let dir = tempfile::tempdir().unwrap();
    let mut batch = String::new();
    let mut expected = Vec::new();
    let poses = [
        "-0.1,0.1,0.3",
        "0,-0.06,0.4",
        "0.05,0.08,0.35,0.9961947,0.0436194,0.0,0.0766044",
    ];
    for (k, p) in poses.iter().enumerate() {
        let pose = Pose::parse(p).unwrap();
        let doc = ok_json(&["observe", &format!("--pose={p}"), "--json"]);
        for legs in [[1, 2, 4], [2, 3, 6], [1, 3, 5]] {
            let limbs = limbs_arg(&doc, &legs);
            let legs_s = format!("{},{},{}", legs[0], legs[1], legs[2]);
            let fk = ok_json(&[
                "fk",
                "--legs",
                &legs_s,
                "--camera",
                "deltalab",
                &format!("--limbs={limbs}"),
                "--json",
            ]);
            let err = recovery_error(&fk, &pose);
            assert!(err < 1e-9, "{p} {legs:?}: {err:e}");
            // The batch key `limbs`, scaled and with flipped signs (any scale and sign).
            let lines: Vec<Vec<Vec<f64>>> = legs
                .iter()
                .map(|&n| {
                    doc["legs"][n - 1]["limbs"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .enumerate()
                        .map(|(j, l)| {
                            let s = if j == 0 { -3.0 } else { 0.5 };
                            v3(&l["line_px"]).iter().map(|x| x * s).collect()
                        })
                        .collect()
                })
                .collect();
            let line =
                serde_json::json!({"id": format!("{k}-{legs_s}"), "legs": legs, "limbs": lines});
            batch.push_str(&line.to_string());
            batch.push('\n');
            expected.push(pose);
        }
    }
    let path = dir.path().join("limbs.jsonl");
    std::fs::write(&path, &batch).unwrap();
    let out = ok(&["fk", "--batch", path.to_str().unwrap()]);
    let lines: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), expected.len());
    for (line, pose) in lines.iter().zip(&expected) {
        assert!(line.get("error").is_none(), "{line}");
        assert!(recovery_error(line, pose) < 1e-9, "{line}");
    }
    // `fk --pose --camera` goes through the camera: the same solutions.
    let fk = ok_json(&[
        "fk",
        "--legs",
        "1,2,4",
        "--pose=-0.1,0.1,0.3",
        "--camera",
        "deltalab",
        "--json",
    ]);
    assert_eq!(fk["n_real"], 2);
}

const CAMERA_TOML: &str = "width = 1280\nheight = 1024\nfx = 1000.0\neye = [-0.95, 0.0, 0.5]\ntarget = [0.0, 0.0, 0.2]\nleg_radius = 0.015\n";

#[test]
fn camera_files_and_robot_files_with_a_camera() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let top = d.join("cam.toml");
    std::fs::write(&top, CAMERA_TOML).unwrap();
    let nested = d.join("nested.toml");
    std::fs::write(&nested, format!("[camera]\n{CAMERA_TOML}")).unwrap();
    let json = d.join("cam.json");
    std::fs::write(
        &json,
        r#"{"camera": {"width": 1280, "height": 1024, "fx": 1000.0, "eye": [-0.95, 0.0, 0.5], "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}}"#,
    )
    .unwrap();
    let robot = d.join("robot.toml");
    std::fs::write(
        &robot,
        format!("leg_range = [0.345, 0.485]\n[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n[camera]\n{CAMERA_TOML}"),
    )
    .unwrap();
    // The file camera is the DeltaLab default (same numbers): same document.
    let reference = ok_json(&["observe", "--pose=-0.1,0.1,0.3", "--json"]);
    for args in [
        vec!["--camera", top.to_str().unwrap()],
        vec!["--camera", nested.to_str().unwrap()],
        vec!["--camera", json.to_str().unwrap()],
        vec!["--camera", robot.to_str().unwrap()],
        vec!["--robot", robot.to_str().unwrap()],
    ] {
        let mut a = vec!["observe", "--pose=-0.1,0.1,0.3", "--json"];
        a.extend(args.iter());
        let doc = ok_json(&a);
        assert_eq!(doc["legs"], reference["legs"], "{args:?}");
    }
    // fk --limbs with the robot file's camera; other commands still read the robot file.
    let limbs = limbs_arg(&reference, &[1, 2, 4]);
    let fk = ok_json(&[
        "fk",
        "--robot",
        robot.to_str().unwrap(),
        "--legs",
        "1,2,4",
        &format!("--limbs={limbs}"),
        "--json",
    ]);
    assert!(recovery_error(&fk, &Pose::from_position(-0.1, 0.1, 0.3)) < 1e-9);
    ok(&[
        "accuracy",
        "--robot",
        robot.to_str().unwrap(),
        "--legs",
        "1,2,5",
        "--pose=0,0,0.4",
    ]);
}

/// `fk --batch` lines with limbs: rebuilt by the line's own robot camera, refused (and the
/// batch goes on) when neither the line nor `--robot` has a camera.
#[test]
fn batch_lines_with_limbs_use_the_line_camera() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let reference = ok_json(&["observe", "--pose=-0.1,0.1,0.3", "--json"]);
    // A batch line whose robot carries a camera table.
    let base: Vec<[f64; 3]> = Robot::deltalab()
        .base_points()
        .iter()
        .map(|v| [v.x, v.y, v.z])
        .collect();
    let platform: Vec<[f64; 3]> = Robot::deltalab()
        .platform_points()
        .iter()
        .map(|v| [v.x, v.y, v.z])
        .collect();
    let lines: Vec<Vec<[f64; 3]>> = [1, 2, 4]
        .iter()
        .map(|&n| {
            reference["legs"][n - 1]["limbs"]
                .as_array()
                .unwrap()
                .iter()
                .map(|l| v3(&l["line_px"]))
                .collect()
        })
        .collect();
    let line = serde_json::json!({
        "id": 1,
        "robot": {"base": base, "platform": platform, "camera": {"width": 1280, "height": 1024, "fx": 1000.0, "eye": [-0.95, 0.0, 0.5], "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}},
        "legs": [1, 2, 4],
        "limbs": lines,
    });
    let bad_camera = serde_json::json!({
        "id": 2,
        "robot": {"base": base, "platform": platform, "camera": {"width": 0, "height": 1024, "fx": 1000.0, "eye": [-0.95, 0.0, 0.5], "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}},
        "legs": [1, 2, 4],
        "limbs": lines,
    });
    let path = d.join("b.jsonl");
    std::fs::write(&path, format!("{line}\n{bad_camera}\n")).unwrap();
    // --robot names a file without a camera: lines without their own camera cannot use limbs,
    // but this one has its own.
    let plain = d.join("plain.toml");
    std::fs::write(&plain, "[symmetric]\nbase_radius = 0.27\nplatform_radius = 0.195\nbase_half_angle_deg = 4.25\nplatform_half_angle_deg = 5.885\n").unwrap();
    let out = ok(&[
        "fk",
        "--robot",
        plain.to_str().unwrap(),
        "--batch",
        path.to_str().unwrap(),
    ]);
    let outs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(recovery_error(&outs[0], &Pose::from_position(-0.1, 0.1, 0.3)) < 1e-9);
    let err = outs[1]["error"].as_str().unwrap();
    assert!(err.contains("image size must be at least"), "{err}");
    // Without any camera, a limbs line is refused and the batch goes on.
    let no_cam = serde_json::json!({"id": 3, "legs": [1, 2, 4], "limbs": lines});
    let good = r#"{"id": "next", "legs": [1,2,4], "pose": {"position": [-0.1, 0.1, 0.3]}}"#;
    std::fs::write(&path, format!("{no_cam}\n{good}\n")).unwrap();
    let out = ok(&[
        "fk",
        "--robot",
        plain.to_str().unwrap(),
        "--batch",
        path.to_str().unwrap(),
    ]);
    let outs: Vec<Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(
        outs[0]["error"]
            .as_str()
            .unwrap()
            .contains("needs a camera"),
        "{}",
        outs[0]
    );
    assert_eq!(outs[1]["n_real"], 2);
}
