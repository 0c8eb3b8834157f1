//! `legsight map` (docs/cli.md, `map`; the paper's Fig. 4): the accuracy over an (x, y) grid with
//! the singularity locus, its CSV, PNG and JSON outputs written through temporary files, and its
//! bad input.

use crate::runner::{fails, json, ok};

#[test]
fn map_writes_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("m.csv"), dir.path().join("m.png"));
    ok(&[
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
}

#[test]
fn map_writes_its_files_without_leaving_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("map.csv");
    let png = dir.path().join("map.png");
    json(&[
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
    ]);
    let names = || {
        let mut n: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        n.sort();
        n
    };
    assert_eq!(names(), vec!["map.csv", "map.png"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 1 + 9);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // A failed write (the CSV's directory does not exist) leaves nothing and fails in one line.
    let missing = dir.path().join("no-such-dir").join("map.csv");
    fails(
        &[
            "map",
            "--legs",
            "1,2,4",
            "--z",
            "0.3",
            "--x=-0.05:0.05:2",
            "--y=-0.05:0.05:2",
            "--csv",
            missing.to_str().unwrap(),
        ],
        "map.csv",
    );
    assert_eq!(names(), vec!["map.csv", "map.png"]);
}

#[test]
fn bad_input_is_one_line_error() {
    for (args, needle) in [
        (&["map", "--legs", "1,2", "--z", "0.4"][..], "3 to 6 legs"),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1:0"],
            "at least one point",
        ),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0.1:0.1:5"],
            "--x",
        ),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--y", "0.2:0.1:5"],
            "--y",
        ),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "0:1"],
            "min:max:n",
        ),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--x", "a:1:3"],
            "not a number",
        ),
        (
            &["map", "--legs", "1,2,5", "--z", "0.4", "--phi-deg", "0"],
            "--phi-deg",
        ),
        (
            &[
                "map",
                "--legs",
                "1,2,5",
                "--z",
                "0.4",
                "--orientation",
                "1,0,0",
            ],
            "qw,qx,qy,qz",
        ),
    ] {
        fails(args, needle);
    }
}

#[test]
fn camera_maps_over_the_platform_and_the_eye() {
    let dir = tempfile::tempdir().unwrap();
    let (csv, png) = (dir.path().join("c.csv"), dir.path().join("c.png"));
    let v = json(&[
        "map",
        "--legs",
        "1,2,5",
        "--z",
        "0.4",
        "--x",
        "-0.1:0.1:5",
        "--y",
        "-0.1:0.1:4",
        "--camera",
        "deltalab",
        "--csv",
        csv.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["over"], "platform");
    assert_eq!(v["points"], 20);
    assert_eq!(v["unobservable_points"], 0, "{v}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x,y,max_position_error_m,max_orientation_error_rad,singularity_distance,position_std_m,kappa_max,observable"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 20);
    for r in &rows {
        assert_eq!(r.len(), 8);
        assert_eq!(r[7], "1");
        let (m, s): (f64, f64) = (r[2].parse().unwrap(), r[5].parse().unwrap());
        assert!(s > 0.0 && s < m, "{r:?}");
    }
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // Where should the camera stand: the eye over a line away from the robot; the error grows
    // with the distance and the best point is the nearest eye that sees every leg.
    let e = json(&[
        "map",
        "--legs",
        "1,2,3,4,5,6",
        "--over",
        "camera",
        "--pose",
        "0,-0.06,0.4",
        "--camera",
        "deltalab",
        "--x",
        "-3:-1:3",
        "--y",
        "0:0.5:2",
        "--json",
    ]);
    assert_eq!(e["over"], "camera");
    assert_eq!(e["eye_z"], 0.5);
    let best = &e["best"];
    assert_eq!(best["x"], -1.0, "{e}");
    assert!(e["max_max_position_error_m"].as_f64() > best["max_position_error_m"].as_f64());
    assert!(e["target"].as_array().unwrap().len() == 3);
}
