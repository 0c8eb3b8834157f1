//! `legsight demo` (docs/cli.md, `demo`): the paper's Section V in one run, its summary and the
//! files it writes.

use crate::runner::ok;

#[test]
fn demo_writes_its_figures_and_summary() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("demo");
    let out = ok(&["demo", "--out", dir.to_str().unwrap()]);
    assert!(
        out.contains("8 solutions, 2 real, certified complete: true"),
        "{out}"
    );
    assert!(out.contains("the paper's second mode"), "{out}");
    // The GS platform beside the hidden robots: the desired pose is a mode of every hidden
    // robot; DeltaLab's paths to infinity keep the GS set from being claimed complete.
    assert!(
        out.contains("GS platform at p=(-0.1000, 0.1000, 0.3000)"),
        "{out}"
    );
    assert!(out.contains("hidden robots of the 20 triples"), "{out}");
    assert!(out.contains("(the desired pose: 20 of them)"), "{out}");
    assert!(
        out.contains("not GS modes (a leg length differs by"),
        "{out}"
    );
    assert!(
        out.contains("paths at infinity, so not proved complete"),
        "{out}"
    );
    assert!(out.contains("through the DeltaLab camera"), "{out}");
    assert!(
        out.contains("sim-124-centre           converged_elsewhere"),
        "{out}"
    );
    // Motion 2 with camera noise beside the cone, one row per leg set.
    let table = out
        .split("motion 2 with camera noise")
        .nth(1)
        .unwrap_or_default();
    for legs in ["{1,2,5}", "{1,3,5}", "{1,2,3,4,5,6}"] {
        let row = table.lines().find(|l| l.trim_start().starts_with(legs));
        let row = row.unwrap_or_else(|| panic!("no camera row for {legs}: {out}"));
        assert_eq!(row.matches(" mm ").count(), 4, "{row}");
    }
    for f in [
        "camera-goal2.png",
        "sim-135-camera.png",
        "fig4-125.png",
        "fig4-135.png",
        "fig4-camera-125.png",
        "fig4-camera-135.png",
        "camera-eye-125.png",
        "sim-124-base.png",
        "sim-124-centre-trajectory.png",
        "sim-125-noise-pose-error.png",
        "select-motion1.txt",
        "fk-section-v.txt",
        "gs-section-v.txt",
    ] {
        let meta = std::fs::metadata(dir.join(f)).unwrap_or_else(|_| panic!("{f} missing"));
        assert!(meta.len() > 0, "{f} empty");
    }
}
