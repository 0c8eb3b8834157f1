"""`gsfk` (the GS platform's own forward geometry), `accuracy` and `select` through a camera,
against the CLI; their refusals carry the CLI's one-line messages."""

import json
import math

import numpy as np
import pytest

import legsight
from conftest import same_document

GOAL_1 = "-0.1,0.1,0.3"
# Dietmaier's platform: 40 real assembly modes for these lengths (docs/gs.md).
DIETMAIER = {
    "base": [[0, 0, 0], [1.107915, 0, 0], [0.549094, 0.756063, 0], [0.735077, -0.223935, 0.525991],
             [0.514188, -0.526063, -0.368418], [0.590473, 0.094733, -0.205018]],
    "platform": [[0, 0, 0], [0.542805, 0, 0], [0.956919, -0.528915, 0],
                 [0.665885, -0.353482, 1.402538], [0.478359, 1.158742, 0.107672],
                 [-0.137087, -0.235121, 0.353913]],
}
DIETMAIER_LENGTHS = [1, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071]
SIDE = {"width": 1280, "height": 1024, "fx": 1200.0, "eye": [0.0, -1.4, 0.3],
        "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}


def test_gsfk_at_a_pose(cli_json):
    py = legsight.gsfk(pose=GOAL_1)
    same_document(py, cli_json("gsfk", "--pose", GOAL_1), extra=["solution_arrays"])
    a = py["solution_arrays"]
    assert a["real"].sum() == py["n_real"] and a["position"].shape == (py["n_solutions"], 3)
    # The pose observed is among the real solutions.
    assert np.nanmin(np.linalg.norm(a["position"] - [-0.1, 0.1, 0.3], axis=1)) < 1e-9
    for s, p, q in zip(py["solutions"], a["position"], a["position_complex"]):
        if s["real"]:
            np.testing.assert_array_equal(s["position"], p)
        else:
            assert np.isnan(p).all()
        if s["position_complex"] is not None:
            np.testing.assert_array_equal(s["position_complex"][:, 0], q.real)


def test_gsfk_dietmaier_certified(cli_json, tmp_path):
    path = tmp_path / "dietmaier.json"
    path.write_text(json.dumps(DIETMAIER))
    js = cli_json("gsfk", "--robot", path, "--lengths", ",".join(map(str, DIETMAIER_LENGTHS)),
                  "--certify")
    for robot, lengths in [(DIETMAIER, DIETMAIER_LENGTHS), (path, np.array(DIETMAIER_LENGTHS)),
                           (str(path), ",".join(map(str, DIETMAIER_LENGTHS)))]:
        py = legsight.gsfk(lengths=lengths, robot=robot, certify=True)
        same_document(py, js, extra=["solution_arrays"])
    assert py["n_real"] == 40 and py["complete"] is True


@pytest.mark.parametrize("legs, pose, extra, flags", [
    ("1,2,5", "0,-0.06,0.4", {}, []),
    ("1,2,3,4,5,6", GOAL_1, {"sigma_px": 0.3, "points": 80, "k_sigma": 2.0},
     ["--sigma-px", "0.3", "--points", "80", "--k-sigma", "2"]),
])
def test_accuracy_through_the_deltalab_camera(cli_json, legs, pose, extra, flags):
    py = legsight.accuracy(legs, pose, camera="deltalab", **extra)
    same_document(py, cli_json("accuracy", "--legs", legs, "--pose", pose, "--camera",
                               "deltalab", *flags))
    assert py["phi_deg"] is None and len(py["camera_legs"]) == len(py["legs"])
    if len(py["legs"]) > 3:
        assert py["weighted_position_std_m"] <= py["position_std_m"] * (1 + 1e-12)


def test_accuracy_through_an_own_camera(cli_json, tmp_path):
    path = tmp_path / "side.json"
    path.write_text(json.dumps(SIDE))
    js = cli_json("accuracy", "--legs", "1,3,5", "--pose", GOAL_1, "--camera", path)
    for camera in (SIDE, path):
        same_document(legsight.accuracy("1,3,5", GOAL_1, camera=camera), js)


def test_select_through_cameras(cli_json, tmp_path):
    js = cli_json("select", "--from", "0,0,0.3", "--to", GOAL_1, "--camera", "deltalab",
                  "--k-sigma", "2")
    py = legsight.select("0,0,0.3", GOAL_1, camera="deltalab", k_sigma=2)
    same_document(py, js)
    assert all("lost_leg" in s and "camera_legs" in s for s in py["sets"])
    # A camera low on the side loses legs along the way: those sets are not feasible.
    path = tmp_path / "side.json"
    path.write_text(json.dumps(SIDE))
    js = cli_json("select", "--from", "0,0,0.3", "--to", GOAL_1, "--camera", path)
    py = legsight.select("0,0,0.3", GOAL_1, camera=SIDE)
    same_document(py, js)
    lost = [s for s in py["sets"] if s["lost_leg"] is not None]
    assert lost and not any(s["feasible"] for s in lost)
    assert all(s["lost_leg"]["pose"].shape == (7,) for s in lost)


P = "0,0,0.3"
G = GOAL_1
L = "0.4,0.4,0.4,0.4,0.4,0.4"
BAD = [
    ("gsfk five lengths", lambda: legsight.gsfk(lengths=[0.4] * 5), ["gsfk", "--lengths", "0.4,0.4,0.4,0.4,0.4"]),
    ("gsfk length zero", lambda: legsight.gsfk(lengths="0.4,0.4,0,0.4,0.4,0.4"), ["gsfk", "--lengths", "0.4,0.4,0,0.4,0.4,0.4"]),
    ("gsfk length negative", lambda: legsight.gsfk(lengths=[0.4, 0.4, -1, 0.4, 0.4, 0.4]), ["gsfk", "--lengths", "0.4,0.4,-1,0.4,0.4,0.4"]),
    ("gsfk length NaN", lambda: legsight.gsfk(lengths=[0.4, 0.4, math.nan, 0.4, 0.4, 0.4]), ["gsfk", "--lengths", "0.4,0.4,NaN,0.4,0.4,0.4"]),
    ("gsfk length not a number", lambda: legsight.gsfk(lengths="0.4,a,0.4,0.4,0.4,0.4"), ["gsfk", "--lengths", "0.4,a,0.4,0.4,0.4,0.4"]),
    ("gsfk pose NaN", lambda: legsight.gsfk(pose=[0, 0, math.nan]), ["gsfk", "--pose", "0,0,NaN"]),
    ("gsfk no input", lambda: legsight.gsfk(), ["gsfk"]),
    ("gsfk missing robot", lambda: legsight.gsfk(lengths=L, robot="/nonexistent/r.toml"), ["gsfk", "--lengths", L, "--robot", "/nonexistent/r.toml"]),
    ("accuracy sigma without camera", lambda: legsight.accuracy("1,2,4", P, sigma_px=0.2), ["accuracy", "--legs", "1,2,4", "--pose", P, "--sigma-px", "0.2"]),
    ("accuracy points without camera", lambda: legsight.accuracy("1,2,4", P, points=10), ["accuracy", "--legs", "1,2,4", "--pose", P, "--points", "10"]),
    ("accuracy k without camera", lambda: legsight.accuracy("1,2,4", P, k_sigma=2), ["accuracy", "--legs", "1,2,4", "--pose", P, "--k-sigma", "2"]),
    ("accuracy one point", lambda: legsight.accuracy("1,2,4", P, camera="deltalab", points=1), ["accuracy", "--legs", "1,2,4", "--pose", P, "--camera", "deltalab", "--points", "1"]),
    ("accuracy sigma negative", lambda: legsight.accuracy("1,2,4", P, camera="deltalab", sigma_px=-1), ["accuracy", "--legs", "1,2,4", "--pose", P, "--camera", "deltalab", "--sigma-px", "-1"]),
    ("accuracy k zero", lambda: legsight.accuracy("1,2,4", P, camera="deltalab", k_sigma=0), ["accuracy", "--legs", "1,2,4", "--pose", P, "--camera", "deltalab", "--k-sigma", "0"]),
    ("accuracy k huge", lambda: legsight.accuracy("1,2,4", P, camera="deltalab", k_sigma=1e4), ["accuracy", "--legs", "1,2,4", "--pose", P, "--camera", "deltalab", "--k-sigma", "10000"]),
    ("select sigma without camera", lambda: legsight.select(P, G, sigma_px=0.2), ["select", "--from", P, "--to", G, "--sigma-px", "0.2"]),
    ("select k NaN", lambda: legsight.select(P, G, camera="deltalab", k_sigma=math.nan), ["select", "--from", P, "--to", G, "--camera", "deltalab", "--k-sigma", "NaN"]),
    ("accuracy missing camera", lambda: legsight.accuracy("1,2,4", P, camera="/nonexistent/c.toml"), ["accuracy", "--legs", "1,2,4", "--pose", P, "--camera", "/nonexistent/c.toml"]),
]


@pytest.mark.parametrize("name, call, args", BAD, ids=[r[0] for r in BAD])
def test_same_message_as_cli(name, call, args, cli_error):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == cli_error(*args)


def test_gsfk_lengths_and_pose_together():
    with pytest.raises(ValueError, match="give either lengths or pose, not both"):
        legsight.gsfk(lengths=[0.4] * 6, pose=P)


def test_simulate_measuring_through_a_camera(cli_json, tmp_path):
    args = ["simulate", "--legs", "1,3,5", "--from", "0,0,0.3", "--to", "0,-0.06,0.4",
            "--t-end", "3", "--ignore-leg-range", "--camera", "deltalab", "--sigma-px", "0.2",
            "--points", "30", "--seed", "4"]
    py = legsight.simulate("1,3,5", "0,0,0.3", "0,-0.06,0.4", t_end=3, ignore_leg_range=True,
                           camera="deltalab", sigma_px=0.2, points=30, seed=4)
    same_document(py, cli_json(*args), extra=["series"])
    assert (py["sigma_px"], py["points"], py["unobservable"]) == (0.2, 30, None)
    # The side camera loses leg 2 behind leg 1 (docs/camera.md): the run stops, as the CLI's.
    path = tmp_path / "side.json"
    path.write_text(json.dumps(SIDE))
    js = cli_json("simulate", "--legs", "1,2,4", "--from=0.05,0,0.3", "--to", GOAL_1,
                  "--t-end", "3", "--ignore-leg-range", "--camera", path, "--sigma-px", "0")
    py = legsight.simulate("1,2,4", "0.05,0,0.3", GOAL_1, t_end=3, ignore_leg_range=True,
                           camera=SIDE, sigma_px=0)
    same_document(py, js, extra=["series"])
    assert py["verdict"] == "unobservable" and py["unobservable"]["leg"] == 2


def test_simulate_weighted_by_the_camera(cli_json):
    args = ["simulate", "--legs", "1,2,3,5,6", "--from", "0,0,0.3", "--to", GOAL_1,
            "--t-end", "1", "--ignore-leg-range", "--camera", "deltalab", "--seed", "2"]
    weighted = legsight.simulate("1,2,3,5,6", "0,0,0.3", GOAL_1, t_end=1,
                                 ignore_leg_range=True, camera="deltalab", seed=2, weighted=True)
    same_document(weighted, cli_json(*args, "--weighted"), extra=["series"])
    plain = legsight.simulate("1,2,3,5,6", "0,0,0.3", GOAL_1, t_end=1, ignore_leg_range=True,
                              camera="deltalab", seed=2)
    assert weighted["weighted"] is True and plain["weighted"] is False
    assert not np.array_equal(weighted["series"]["position"], plain["series"]["position"])


def test_plan_through_a_camera(cli_json, tmp_path):
    side = {"width": 1280, "height": 1024, "fx": 1000.0, "eye": [-0.9, -0.6, 0.15],
            "target": [0.0, 0.0, 0.15], "leg_radius": 0.015}
    path = tmp_path / "side.json"
    path.write_text(json.dumps(side))
    js = cli_json("plan", "--from", "0,0,0.3", "--to", GOAL_1, "--camera", path)
    py = legsight.plan("0,0,0.3", GOAL_1, camera=side)
    same_document(py, js, extra=["schedule"])
    assert py["switches"] >= 1 and 1 not in py["segments"][-1]["legs"]
    same_document(legsight.plan("0,0,0.3", GOAL_1, camera=path), js, extra=["schedule"])


CAMERA_BAD = [
    ("simulate sigma without camera", lambda: legsight.simulate("1,2,4", P, G, sigma_px=0.2), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--sigma-px", "0.2"]),
    ("simulate camera and noise cone", lambda: legsight.simulate("1,2,4", P, G, camera="deltalab", noise_deg=0.1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--camera", "deltalab", "--noise-deg", "0.1"]),
    ("simulate one point", lambda: legsight.simulate("1,2,4", P, G, camera="deltalab", points=1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--camera", "deltalab", "--points", "1"]),
    ("simulate weighted without camera", lambda: legsight.simulate("1,2,3,4", P, G, weighted=True), ["simulate", "--legs", "1,2,3,4", "--from", P, "--to", G, "--weighted"]),
    ("plan missing camera", lambda: legsight.plan(P, G, camera="/nonexistent/c.toml"), ["plan", "--from", P, "--to", G, "--camera", "/nonexistent/c.toml"]),
]


@pytest.mark.parametrize("name, call, args", CAMERA_BAD, ids=[r[0] for r in CAMERA_BAD])
def test_camera_refusals_as_cli(name, call, args, cli_error):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == cli_error(*args)
