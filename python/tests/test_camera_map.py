"""`accuracy_map` through a camera (`map --camera`), over the platform and over the camera's
eye (`--over camera`), against the CLI: the same keys and values, the grids equal to the
CLI's CSV, and the CLI's one-line messages for refused camera inputs."""

import csv
import json
import math

import numpy as np
import pytest

import legsight
from conftest import same_document

SIDE = {"width": 1280, "height": 1024, "fx": 1200.0, "eye": [0.0, -1.4, 0.3],
        "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}
GRID_KEYS = ["x", "y", "max_position_error_m", "max_orientation_error_rad",
             "singularity_distance", "position_std_m", "kappa_max", "observable", "det_sign"]


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def assert_grid_is_csv(grid, path):
    """The (ny, nx) arrays, row-major, equal the CLI's CSV columns (printed with `{:e}`,
    so to the shortest round trip)."""
    c = read_csv(path)
    ny, nx = grid["max_position_error_m"].shape
    np.testing.assert_array_equal(np.tile(grid["x"], ny), c["x"])
    np.testing.assert_array_equal(np.repeat(grid["y"], nx), c["y"])
    for k in ["max_position_error_m", "max_orientation_error_rad", "singularity_distance",
              "position_std_m", "kappa_max"]:
        np.testing.assert_array_equal(grid[k].ravel(), c[k], err_msg=k)
    np.testing.assert_array_equal(grid["observable"].ravel(), c["observable"] == 1)


def test_platform_map_through_the_deltalab_camera(cli_json, tmp_path):
    path = tmp_path / "cli.csv"
    js = cli_json("map", "--legs", "1,2,5", "--z", "0.4", "--x", "-0.1:0.1:9", "--y",
                  "-0.12:0.08:7", "--camera", "deltalab", "--sigma-px", "0.2", "--points", "30",
                  "--k-sigma", "2", "--csv", path)
    py = legsight.accuracy_map("1,2,5", 0.4, x=(-0.1, 0.1, 9), y="-0.12:0.08:7",
                               camera="deltalab", sigma_px=0.2, points=30, k_sigma=2,
                               csv=path)
    same_document(py, js, extra=["grid"])
    g = py["grid"]
    assert sorted(g) == sorted(GRID_KEYS + ["locus"])
    assert all(g[k].shape == (7, 9) for k in GRID_KEYS[2:] + ["locus"])
    assert g["observable"].dtype == bool and g["locus"].sum() == py["locus_cells"]
    assert_grid_is_csv(g, path)
    b = py["best"]
    assert b["max_position_error_m"] == np.nanmin(g["max_position_error_m"])
    # The 1-sigma spread is below the 2-sigma maximum everywhere.
    assert (g["position_std_m"] < g["max_position_error_m"]).all()


def test_platform_map_through_a_side_camera_loses_legs(cli_json, tmp_path):
    cam = tmp_path / "side.json"
    cam.write_text(json.dumps(SIDE))
    js = cli_json("map", "--legs", "1,2,3,4,5,6", "--z", "0.35", "--x", "-0.15:0.15:7",
                  "--y", "-0.15:0.15:5", "--camera", cam, "--orientation", "1,0,0,0")
    for camera in (SIDE, cam, str(cam)):
        py = legsight.accuracy_map([1, 2, 3, 4, 5, 6], 0.35, x="-0.15:0.15:7",
                                   y=(-0.15, 0.15, 5), camera=camera, orientation=[1, 0, 0, 0])
        same_document(py, js, extra=["grid"])
    g = py["grid"]
    # Where a leg is not observable the errors are inf, and the CLI counts those points.
    assert (~g["observable"]).sum() >= py["unobservable_points"]
    assert np.isinf(g["max_position_error_m"][~g["observable"] & ~np.isnan(g["kappa_max"])]).all()


@pytest.mark.parametrize("extra, flags", [
    ({}, []),
    ({"eye_z": 0.8, "target": "0,0,0.2", "x": (-3, 0, 13), "y": (-0.5, 0.5, 3)},
     ["--eye-z", "0.8", "--target", "0,0,0.2", "--x=-3:0:13", "--y=-0.5:0.5:3"]),
    ({"target": [0.0, 0.05, 0.2], "x": "-8:0:41", "y": "0:0.1:2", "k_sigma": 1.5},
     ["--target", "0,0.05,0.2", "--x=-8:0:41", "--y", "0:0.1:2", "--k-sigma", "1.5"]),
])
def test_eye_map(cli_json, tmp_path, extra, flags):
    path = tmp_path / "cli.csv"
    pose = "0,0,0.35"
    js = cli_json("map", "--legs", "1,2,3,4,5,6", "--over", "camera", "--pose", pose,
                  "--camera", "deltalab", "--csv", path, *flags)
    py = legsight.accuracy_map("1,2,3,4,5,6", over="camera", pose=(0, 0, 0.35),
                               camera="deltalab", csv=path, **extra)
    same_document(py, js, extra=["grid"])
    g = py["grid"]
    assert sorted(g) == sorted(GRID_KEYS)
    assert py["z"] is None and py["locus_cells"] is None and py["over"] == "camera"
    assert py["pose"].shape == (7,) and py["target"].shape == (3,)
    assert_grid_is_csv(g, path)
    if not extra:
        assert g["x"].shape == (41,) and g["y"].shape == (41,)


P = "0,0,0.35"
CAM = ["--camera", "deltalab"]
M = ["map", "--legs", "1,2,4"]
BAD = [
    ("over without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, over="camera"), M + ["--z", "0.4", "--over", "camera"]),
    ("pose without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, pose=P), M + ["--z", "0.4", "--pose", P]),
    ("eye-z without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, eye_z=1), M + ["--z", "0.4", "--eye-z", "1"]),
    ("target without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, target="0,0,0"), M + ["--z", "0.4", "--target", "0,0,0"]),
    ("sigma without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, sigma_px=0.2), M + ["--z", "0.4", "--sigma-px", "0.2"]),
    ("points without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, points=10), M + ["--z", "0.4", "--points", "10"]),
    ("k without camera", lambda: legsight.accuracy_map("1,2,4", 0.4, k_sigma=2), M + ["--z", "0.4", "--k-sigma", "2"]),
    ("no z", lambda: legsight.accuracy_map("1,2,4"), M),
    ("no z with camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab"), M + CAM),
    ("z NaN with camera", lambda: legsight.accuracy_map("1,2,4", math.nan, camera="deltalab"), M + ["--z", "NaN"] + CAM),
    ("one point", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", points=1), M + ["--z", "0.4", "--points", "1"] + CAM),
    ("sigma negative", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", sigma_px=-1), M + ["--z", "0.4", "--sigma-px", "-1"] + CAM),
    ("k zero", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", k_sigma=0), M + ["--z", "0.4", "--k-sigma", "0"] + CAM),
    ("k NaN", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", k_sigma=math.nan), M + ["--z", "0.4", "--k-sigma", "NaN"] + CAM),
    ("missing camera", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="/nonexistent/c.toml"), M + ["--z", "0.4", "--camera", "/nonexistent/c.toml"]),
    ("unknown over", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", over="eye"), M + ["--z", "0.4", "--over", "eye"] + CAM),
    ("pose over platform", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", pose=P), M + ["--z", "0.4", "--pose", P] + CAM),
    ("eye-z over platform", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", eye_z=1), M + ["--z", "0.4", "--eye-z", "1"] + CAM),
    ("target over platform", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", target=[0, 0, 0]), M + ["--z", "0.4", "--target", "0,0,0"] + CAM),
    ("z over camera", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", over="camera", pose=P), M + ["--z", "0.4", "--over", "camera", "--pose", P] + CAM),
    ("orientation over camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, orientation="1,0,0,0"), M + ["--orientation", "1,0,0,0", "--over", "camera", "--pose", P] + CAM),
    ("no pose over camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera"), M + ["--over", "camera"] + CAM),
    ("bad pose over camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=[0, 0, math.nan]), M + ["--over", "camera", "--pose", "0,0,NaN"] + CAM),
    ("pose not unit over camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose="0,0,0.35,2,0,0,0"), M + ["--over", "camera", "--pose", "0,0,0.35,2,0,0,0"] + CAM),
    ("eye-z NaN", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, eye_z=math.nan), M + ["--over", "camera", "--pose", P, "--eye-z", "NaN"] + CAM),
    ("target two numbers", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, target=[0, 0]), M + ["--over", "camera", "--pose", P, "--target", "0,0"] + CAM),
    ("target text two numbers", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, target="0,0"), M + ["--over", "camera", "--pose", P, "--target", "0,0"] + CAM),
    ("target not a number", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, target="0,a,0"), M + ["--over", "camera", "--pose", P, "--target", "0,a,0"] + CAM),
    ("target NaN", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, target="0,0,NaN"), M + ["--over", "camera", "--pose", P, "--target", "0,0,NaN"] + CAM),
    ("target inf", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, target=[0, math.inf, 0]), M + ["--over", "camera", "--pose", P, "--target", "0,inf,0"] + CAM),
    ("legs bad with camera", lambda: legsight.accuracy_map("1,2", 0.4, camera="deltalab"), ["map", "--legs", "1,2", "--z", "0.4"] + CAM),
    ("grid too large with camera", lambda: legsight.accuracy_map("1,2,4", camera="deltalab", over="camera", pose=P, x=(0, 1, 100000), y=(0, 1, 101)), M + ["--over", "camera", "--pose", P, "--x", "0:1:100000", "--y", "0:1:101"] + CAM),
    ("csv directory with camera", lambda: legsight.accuracy_map("1,2,4", 0.4, camera="deltalab", csv="/"), M + ["--z", "0.4", "--csv", "/"] + CAM),
]


@pytest.mark.parametrize("name, call, args", BAD, ids=[r[0] for r in BAD])
def test_same_message_as_cli(name, call, args, cli_error):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == cli_error(*args)


def test_cone_map_unchanged_by_the_new_keywords(cli_json):
    js = cli_json("map", "--legs", "1,3,5", "--z", "0.4", "--x", "-0.1:0.1:5", "--y",
                  "-0.1:0.1:5")
    py = legsight.accuracy_map("1,3,5", 0.4, x=(-0.1, 0.1, 5), y=(-0.1, 0.1, 5),
                               over="platform")
    same_document(py, js, extra=["grid"])
    assert "kappa_max" not in py["grid"]
