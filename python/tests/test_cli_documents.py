"""Every function's dict is the CLI's `--json` document: identical keys at every level and
equal values, plus only the documented numpy extras."""

import numpy as np

import legsight
from conftest import same_document

START = "0,0,0.3"
GOAL_1 = "-0.1,0.1,0.3"
GOAL_2 = "0,-0.06,0.4"


def test_fk_by_pose(cli_json):
    same_document(
        legsight.fk("1,2,4", pose=GOAL_1), cli_json("fk", "--legs", "1,2,4", "--pose", GOAL_1)
    )


def test_fk_by_directions_certified(cli_json):
    u = legsight.inverse("0.02,-0.03,0.35,0.9987502603949663,0.04997916927067833,0,0")
    dirs = u["directions"][[1, 2, 5]]
    text = ";".join(",".join(repr(float(c)) for c in row) for row in dirs)
    py = legsight.fk([2, 3, 6], directions=dirs, certify=True)
    same_document(py, cli_json("fk", "--legs", "2,3,6", "--directions", text, "--certify"))
    assert py["complete"] is True


def test_accuracy(cli_json):
    for legs, pose in [("1,2,5", "0,-0.06,0.4"), ("1,3,5", "0.05,0.02,0.38"), ("1,2,3,4,5,6", GOAL_2)]:
        same_document(
            legsight.accuracy(legs, pose, phi_deg=0.02),
            cli_json("accuracy", "--legs", legs, "--pose", pose, "--phi-deg", "0.02"),
        )


def test_accuracy_map(cli_json, tmp_path):
    csv = tmp_path / "py.csv"
    py = legsight.accuracy_map(
        "1,2,5", 0.4, x=(-0.15, 0.15, 31), y="-0.1:0.12:17", orientation="1,0,0,0", csv=csv
    )
    js = cli_json(
        "map", "--legs", "1,2,5", "--z", "0.4", "--x=-0.15:0.15:31", "--y=-0.1:0.12:17",
        "--orientation", "1,0,0,0", "--csv", tmp_path / "cli.csv",
    )
    js["csv"] = str(csv)
    same_document(py, js, extra=["grid"])
    assert (tmp_path / "cli.csv").read_text() == csv.read_text()
    g = py["grid"]
    assert g["max_position_error_m"].shape == (17, 31) and g["x"].shape == (31,)
    assert g["locus"].sum() == py["locus_cells"]
    # The grid is the CSV, row by row (y outer, x inner).
    rows = np.genfromtxt(csv, delimiter=",", skip_header=1)
    np.testing.assert_array_equal(rows[:, 2], g["max_position_error_m"].ravel())
    np.testing.assert_array_equal(rows[:, 4], g["singularity_distance"].ravel())
    np.testing.assert_array_equal(rows[:31, 0], g["x"])


def test_track(cli_json):
    for legs, path in [("1,2,4", "servo"), ("2,3,6", "pose-line")]:
        py = legsight.track(legs, START, GOAL_1, path=path, lam=4.0)
        js = cli_json("track", "--legs", legs, "--from", START, "--to", GOAL_1, "--path", path,
                      "--lambda", "4")
        same_document(py, js, extra=["branch_arrays"])
        b = py["branch_arrays"]
        assert b["start"].shape == (len(js["branches"]), 3) and b["start"].dtype == complex
        for i, br in enumerate(js["branches"]):
            np.testing.assert_array_equal(b["start"][i].real, [t[0] for t in br["start"]])
            assert b["end_index"][i] == (-1 if br["end_index"] is None else br["end_index"])


def test_simulate(cli_json, tmp_path):
    py = legsight.simulate("2,3,6", START, GOAL_1, t_end=3.0, noise_deg=0.01, seed=3,
                           ignore_leg_range=True, csv=tmp_path / "py.csv")
    js = cli_json("simulate", "--legs", "2,3,6", "--from", START, "--to", GOAL_1, "--t-end", "3",
                  "--noise-deg", "0.01", "--seed", "3", "--ignore-leg-range",
                  "--csv", tmp_path / "cli.csv")
    same_document(py, js, extra=["series"])
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    s = py["series"]
    rows = np.genfromtxt(tmp_path / "py.csv", delimiter=",", names=True)
    assert len(rows) == len(s["t"]) == 3001
    np.testing.assert_allclose(rows["x"], s["position"][:, 0], rtol=1e-15)
    np.testing.assert_allclose(rows["e6"], s["leg_errors"][:, 5], rtol=1e-15)
    np.testing.assert_allclose(rows["q2"], s["lengths"][:, 1], rtol=1e-15)


def test_simulate_centre_and_leg_range(cli_json):
    py = legsight.simulate("1,2,4", START, GOAL_1, t_end=2.0, joint_map="centre")
    js = cli_json("simulate", "--legs", "1,2,4", "--from", START, "--to", GOAL_1, "--t-end", "2",
                  "--joint-map", "centre")
    same_document(py, js, extra=["series"])


def test_select(cli_json):
    py = legsight.select(START, GOAL_1)
    same_document(py, cli_json("select", "--from", START, "--to", GOAL_1))
    py = legsight.select(START, GOAL_2, sizes=[3, 6], path="pose-line", phi_deg=0.02)
    js = cli_json("select", "--from", START, "--to", GOAL_2, "--sizes", "3,6", "--path",
                  "pose-line", "--phi-deg", "0.02")
    same_document(py, js)


def test_select_simulated(cli_json):
    py = legsight.select(START, GOAL_1, sizes="6", simulate=True)
    same_document(py, cli_json("select", "--from", START, "--to", GOAL_1, "--sizes", "6",
                               "--simulate"))
    assert py["sets"][0]["simulated"]["verdict"] == "converged_to_goal"
