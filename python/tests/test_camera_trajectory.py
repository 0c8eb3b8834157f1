"""The camera and trajectory functions against the CLI: `observe`, `fk` through a camera or
from limbs, `plan`, `simulate` along a trajectory and along a plan; their refusals carry the
CLI's one-line messages."""

import json
import math
import re

import numpy as np
import pytest

import legsight
from conftest import same_document

START = "0,0,0.3"
GOAL_1 = "-0.1,0.1,0.3"
GOAL_2 = "0,-0.06,0.4"
# A camera of one's own, low on the side (docs/camera.md): legs hide one another.
SIDE = {"width": 1280, "height": 1024, "fx": 1200.0, "eye": [0.0, -1.4, 0.3],
        "target": [0.0, 0.0, 0.2], "leg_radius": 0.015}


def toml_camera(tmp_path, camera):
    path = tmp_path / "camera.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in camera.items()))
    return path


def limb_text(lines):
    """(3, 2, 3) pixel lines as `--limbs` text."""
    return "|".join(";".join(",".join(repr(float(c)) for c in l) for l in leg) for leg in lines)


@pytest.mark.parametrize("pose, extra", [
    (GOAL_1, {}),
    ("0.03,-0.02,0.35,0.9961946980917455,0.08715574274765817,0,0", {"sigma_px": 0.25, "points": 80}),
])
def test_observe(cli_json, pose, extra):
    py = legsight.observe(pose, **extra)
    flags = [a for k, v in extra.items() for a in (f"--{k.replace('_', '-')}", v)]
    same_document(py, cli_json("observe", "--pose", pose, *flags), extra=["leg_arrays"])
    a = py["leg_arrays"]
    for i, leg in enumerate(py["legs"]):
        assert a["observable"][i] == leg["observable"]
        np.testing.assert_array_equal(a["line_px"][i], [l["line_px"] for l in leg["limbs"]])
        np.testing.assert_array_equal(a["covariance"][i], leg["covariance"])
        assert a["sigma_depth_rad"][i] == leg["sigma_depth_rad"]


def test_observe_own_camera_occludes(cli_json, tmp_path):
    path = toml_camera(tmp_path, SIDE)
    js = cli_json("observe", "--pose", GOAL_1, "--camera", path)
    for camera in (path, str(path), SIDE):
        same_document(legsight.observe(GOAL_1, camera=camera), js, extra=["leg_arrays"])
    py = legsight.observe(GOAL_1, camera=SIDE)
    assert py["n_observable"] < 6
    assert any(l["hidden_by"] for leg in py["legs"] for l in leg["limbs"])
    unseen = ~py["leg_arrays"]["observable"]
    assert np.isnan(py["leg_arrays"]["sigma_depth_rad"][unseen]).all()


def test_observe_camera_of_robot_dict(cli_json, tmp_path):
    robot = legsight.load_robot()
    robot = {"base": robot["base"], "platform": robot["platform"],
             "leg_range": robot["leg_range"], "camera": SIDE}
    file = tmp_path / "robot.json"
    file.write_text(json.dumps({k: np.asarray(v).tolist() for k, v in robot.items()
                                if k != "camera"} | {"camera": SIDE}))
    js = cli_json("observe", "--pose", GOAL_1, "--robot", file)
    same_document(legsight.observe(GOAL_1, robot=robot), js, extra=["leg_arrays"])
    same_document(legsight.observe(GOAL_1, robot=file), js, extra=["leg_arrays"])


def test_fk_through_camera_and_from_limbs(cli_json, tmp_path):
    js = cli_json("fk", "--legs", "1,2,4", "--pose", GOAL_1, "--camera", "deltalab")
    same_document(legsight.fk("1,2,4", pose=GOAL_1, camera="deltalab"), js)
    obs = legsight.observe(GOAL_1, camera=SIDE)
    lines = obs["leg_arrays"]["line_px"][[1, 2, 5]] * np.array([2.0, -3.0])[None, :, None]
    path = toml_camera(tmp_path, SIDE)
    js = cli_json("fk", "--legs", "2,3,6", "--limbs", limb_text(lines), "--camera", path,
                  "--certify")
    for limbs in (lines, limb_text(lines), lines.tolist()):
        py = legsight.fk([2, 3, 6], limbs=limbs, camera=SIDE, certify=True)
        same_document(py, js)
    # The rebuilt directions hold the observed pose among the solutions.
    real = [s["position"] for s in py["solutions"] if s["real"]]
    assert min(np.linalg.norm(p - [-0.1, 0.1, 0.3]) for p in real) < 1e-9


def test_plan(cli_json):
    via = [[-0.05, 0.08, 0.33], "-0.08,0.12,0.31,0.9998476951563913,0,0.01745240643728351,0"]
    py = legsight.plan(START, GOAL_1, via=via, duration=3.0, sizes="3,4", samples=60,
                       min_separation=0.015, phi_deg=0.02)
    js = cli_json("plan", "--from", START, "--to", GOAL_1, "--via", "-0.05,0.08,0.33",
                  "--via", via[1], "--duration", "3", "--sizes", "3,4", "--samples", "60",
                  "--min-separation", "0.015", "--phi-deg", "0.02")
    same_document(py, js, extra=["schedule"])
    sch = py["schedule"]
    assert sch["s"].shape == (61,) and sch["segment"].dtype == np.int64
    np.testing.assert_allclose(sch["t"], 3.0 * sch["s"], rtol=0, atol=1e-12)
    for k, g in enumerate(py["segments"]):
        on = sch["segment"] == k
        assert on.any()
        assert math.isclose(sch["singularity_distance"][on].min(), g["min_singularity_distance"])
        assert math.isclose(sch["max_position_error_m"][on].max(), g["max_position_error_m"])


def test_plan_infeasible(cli_json):
    args = dict(min_singularity=0.9)
    py = legsight.plan(START, GOAL_2, **args)
    same_document(py, cli_json("plan", "--from", START, "--to", GOAL_2, "--min-singularity",
                               "0.9"), extra=["schedule"])
    assert py["feasible"] is False and py["schedule"]["s"].shape == (0,)


def test_simulate_trajectory(cli_json, tmp_path):
    py = legsight.simulate("1,3,5", START, GOAL_1, trajectory=True, duration=1.5,
                           via="-0.05,0.06,0.31", t_end=2.0, ignore_leg_range=True,
                           csv=tmp_path / "py.csv")
    js = cli_json("simulate", "--legs", "1,3,5", "--from", START, "--to", GOAL_1,
                  "--trajectory", "--duration", "1.5", "--via", "-0.05,0.06,0.31",
                  "--t-end", "2", "--ignore-leg-range", "--csv", tmp_path / "cli.csv")
    same_document(py, js, extra=["series"])
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    s = py["series"]
    assert math.isclose(s["tracking_error_m"].max(), py["max_tracking_error_m"])
    assert (s["segment"] == 0).all() and s["schedule"] == [{"t": 0.0, "legs": [1, 3, 5]}]


def test_simulate_plan(cli_json, cli, tmp_path):
    code, out, err = cli("plan", "--from", START, "--to", GOAL_1, "--min-singularity", "0.05",
                         "--samples", "80", "--json")
    assert code == 0, err
    file = tmp_path / "plan.json"
    file.write_text(out)
    js = cli_json("simulate", "--plan", file, "--t-end", "2.5", "--ignore-leg-range")
    planned = legsight.plan(START, GOAL_1, min_singularity=0.05, samples=80)
    assert planned["switches"] >= 1
    for plan in (planned, file, str(file), json.loads(out)):
        py = legsight.simulate(plan=plan, t_end=2.5, ignore_leg_range=True, from_=START)
        same_document(py, js, extra=["series"])
    assert len(py["switches"]) == planned["switches"]
    assert py["switches"][0]["from_legs"] == planned["segments"][0]["legs"]
    starts = [g["t_start"] for g in planned["segments"]]
    assert [x["legs"] for x in py["series"]["schedule"]] == [g["legs"] for g in planned["segments"]]
    np.testing.assert_allclose([x["t"] for x in py["series"]["schedule"]], starts)


P = START
G = GOAL_1
BAD = [
    # observe
    ("observe sigma negative", lambda: legsight.observe(G, sigma_px=-1), ["observe", "--pose", G, "--sigma-px", "-1"]),
    ("observe sigma NaN", lambda: legsight.observe(G, sigma_px=math.nan), ["observe", "--pose", G, "--sigma-px", "NaN"]),
    ("observe one point", lambda: legsight.observe(G, points=1), ["observe", "--pose", G, "--points", "1"]),
    ("observe pose", lambda: legsight.observe("0,0"), ["observe", "--pose", "0,0"]),
    ("observe out of reach", lambda: legsight.observe([0, 0, 1e300]), ["observe", "--pose", "0,0,1e300"]),
    ("observe missing camera", lambda: legsight.observe(G, camera="/nonexistent/c.toml"), ["observe", "--pose", G, "--camera", "/nonexistent/c.toml"]),
    # fk through a camera
    ("fk camera and directions", lambda: legsight.fk("1,2,4", directions="0,0,1;0,0,1;0,0,1", camera="deltalab"), ["fk", "--legs", "1,2,4", "--directions", "0,0,1;0,0,1;0,0,1", "--camera", "deltalab"]),
    ("fk limbs two legs", lambda: legsight.fk("1,2,4", limbs="1,0,-5;1,0,-9|0,1,-3;0,1,-8"), ["fk", "--legs", "1,2,4", "--limbs", "1,0,-5;1,0,-9|0,1,-3;0,1,-8"]),
    ("fk limbs one line", lambda: legsight.fk("1,2,4", limbs=[[[1, 0, -5]], [[0, 1, -3], [0, 1, -8]], [[1, 1, 0], [1, -1, 0]]]), ["fk", "--legs", "1,2,4", "--limbs", "1,0,-5|0,1,-3;0,1,-8|1,1,0;1,-1,0"]),
    ("fk limbs not a number", lambda: legsight.fk("1,2,4", limbs="1,0,x;1,0,-9|0,1,-3;0,1,-8|1,1,0;1,-1,0"), ["fk", "--legs", "1,2,4", "--limbs", "1,0,x;1,0,-9|0,1,-3;0,1,-8|1,1,0;1,-1,0"]),
    ("fk limbs parallel", lambda: legsight.fk("1,2,4", limbs="1,0,-5;1,0,-5|0,1,-3;0,1,-8|1,1,0;1,-1,0"), ["fk", "--legs", "1,2,4", "--limbs", "1,0,-5;1,0,-5|0,1,-3;0,1,-8|1,1,0;1,-1,0"]),
    # plan
    ("plan size 7", lambda: legsight.plan(P, G, sizes=7), ["plan", "--from", P, "--to", G, "--sizes", "7"]),
    ("plan size word", lambda: legsight.plan(P, G, sizes="3,x"), ["plan", "--from", P, "--to", G, "--sizes", "3,x"]),
    ("plan duration zero", lambda: legsight.plan(P, G, duration=0), ["plan", "--from", P, "--to", G, "--duration", "0"]),
    ("plan duration NaN", lambda: legsight.plan(P, G, duration=math.nan), ["plan", "--from", P, "--to", G, "--duration", "NaN"]),
    ("plan via bad", lambda: legsight.plan(P, G, via=[[0, 0, 0.3], [0, 0]]), ["plan", "--from", P, "--to", G, "--via", "0,0,0.3", "--via", "0,0"]),
    ("plan via NaN", lambda: legsight.plan(P, G, via=np.array([[0, 0, math.nan]])), ["plan", "--from", P, "--to", G, "--via", "0,0,NaN"]),
    ("plan from bad", lambda: legsight.plan("0,0,x", G), ["plan", "--from", "0,0,x", "--to", G]),
    ("plan min singularity", lambda: legsight.plan(P, G, min_singularity=1.5), ["plan", "--from", P, "--to", G, "--min-singularity", "1.5"]),
    ("plan min separation", lambda: legsight.plan(P, G, min_separation=-1), ["plan", "--from", P, "--to", G, "--min-separation", "-1"]),
    ("plan one sample", lambda: legsight.plan(P, G, samples=1), ["plan", "--from", P, "--to", G, "--samples", "1"]),
    ("plan phi", lambda: legsight.plan(P, G, phi_deg=0), ["plan", "--from", P, "--to", G, "--phi-deg", "0"]),
    # simulate along a trajectory or a plan
    ("simulate no legs", lambda: legsight.simulate(from_=P, to=G), ["simulate", "--from", P, "--to", G]),
    ("simulate no goal", lambda: legsight.simulate("1,2,4", P), ["simulate", "--legs", "1,2,4", "--from", P]),
    ("simulate via without trajectory", lambda: legsight.simulate("1,2,4", P, G, via=P), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--via", P]),
    ("simulate duration without trajectory", lambda: legsight.simulate("1,2,4", P, G, duration=2), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--duration", "2"]),
    ("simulate trajectory duration", lambda: legsight.simulate("1,2,4", P, G, trajectory=True, duration=-1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--trajectory", "--duration", "-1"]),
    ("simulate t_end before trajectory end", lambda: legsight.simulate("1,2,4", P, G, trajectory=True, duration=3, t_end=2), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--trajectory", "--duration", "3", "--t-end", "2"]),
    ("simulate missing plan", lambda: legsight.simulate(plan="/nonexistent/plan.json"), ["simulate", "--plan", "/nonexistent/plan.json"]),
]


@pytest.mark.parametrize("name, call, args", BAD, ids=[r[0] for r in BAD])
def test_same_message_as_cli(name, call, args, cli_error):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == cli_error(*args)


@pytest.mark.parametrize("name, camera", [
    ("zero width", dict(SIDE, width=0)),
    ("no leg radius", {k: v for k, v in SIDE.items() if k != "leg_radius"}),
    ("unknown key", dict(SIDE, zoom=2)),
    ("eye at target", dict(SIDE, eye=[0.0, 0.0, 0.2])),
    ("five radii", dict({k: v for k, v in SIDE.items() if k != "leg_radius"}, leg_radii=[0.01] * 5)),
])
def test_bad_camera_dicts(name, camera, tmp_path, cli_error):
    """A camera dict is refused as the same keys in a JSON camera file."""
    path = tmp_path / "camera.json"
    path.write_text(json.dumps(camera))
    expected = cli_error("observe", "--pose", G, "--camera", path)
    for given in (camera, path):
        with pytest.raises(ValueError) as e:
            legsight.observe(G, camera=given)
        assert str(e.value) == expected


@pytest.fixture(scope="module")
def plan_file(tmp_path_factory, cli):
    code, out, err = cli("plan", "--from", START, "--to", GOAL_1, "--json")
    assert code == 0, err
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    path.write_text(out)
    return path


def edited_plan(plan_file, tmp_path, edit):
    doc = json.loads(plan_file.read_text())
    edit(doc)
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(doc))
    return doc, path


@pytest.mark.parametrize("name, edit", [
    ("unknown key", lambda d: d.update(extra=1)),
    ("infeasible", lambda d: d.update(feasible=False, reason="none left")),
    ("gap", lambda d: d["segments"][0].update(s_start=0.1)),
    ("switch count", lambda d: d.update(switches=3)),
    ("bad legs", lambda d: d["segments"][0].update(legs=[1, 2, 9])),
    ("pose length", lambda d: d.update(to=[0, 0])),
    ("missing key", lambda d: d.pop("duration")),
])
def test_bad_plans(name, edit, plan_file, tmp_path, cli_error):
    doc, path = edited_plan(plan_file, tmp_path, edit)
    expected = cli_error("simulate", "--plan", path)
    with pytest.raises(ValueError) as e:
        legsight.simulate(plan=path)
    assert str(e.value) == expected
    # The same document as a dict: the message after the `--plan` context (a dict has no
    # line and column to name).
    with pytest.raises(ValueError) as e:
        legsight.simulate(plan=doc)
    message = re.sub(r" at line \d+ column \d+$", "", expected.split(": ", 1)[1])
    assert str(e.value) == "--plan: " + message


@pytest.mark.parametrize("kwargs, args", [
    (dict(legs="1,2,4"), ["--legs", "1,2,4"]),
    (dict(via=P), ["--via", P]),
    (dict(from_=G), ["--from", G]),
    (dict(to=P), ["--to", P]),
    (dict(duration=5.0), ["--duration", "5"]),
])
def test_plan_with_conflicting_arguments(kwargs, args, plan_file, cli_error):
    expected = cli_error("simulate", "--plan", plan_file, *args)
    with pytest.raises(ValueError) as e:
        legsight.simulate(plan=plan_file, **kwargs)
    assert str(e.value) == expected
