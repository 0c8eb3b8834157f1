"""Bad input: every kind the CLI refuses raises ValueError with the CLI's one-line message
(the text after `error: ` on its stderr), for the same input given the Python way."""

import math

import numpy as np
import pytest

import legsight

P = "0,0,0.3"
G = "-0.1,0.1,0.3"
nan, inf = math.nan, math.inf

# (name, Python call, CLI arguments of the same input).
ROWS = [
    # Leg sets.
    ("unknown leg", lambda: legsight.fk("1,2,7", pose=P), ["fk", "--legs", "1,2,7", "--pose", P]),
    ("leg zero", lambda: legsight.fk([0, 1, 2], pose=P), ["fk", "--legs", "0,1,2", "--pose", P]),
    ("repeated leg", lambda: legsight.fk([1, 1, 2], pose=P), ["fk", "--legs", "1,1,2", "--pose", P]),
    ("leg not a number", lambda: legsight.fk("1,x,3", pose=P), ["fk", "--legs", "1,x,3", "--pose", P]),
    ("legs empty", lambda: legsight.fk("", pose=P), ["fk", "--legs", "", "--pose", P]),
    ("fk four legs", lambda: legsight.fk([1, 2, 3, 4], pose=P), ["fk", "--legs", "1,2,3,4", "--pose", P]),
    ("fk two legs", lambda: legsight.fk([1, 2], pose=P), ["fk", "--legs", "1,2", "--pose", P]),
    ("track four legs", lambda: legsight.track("1,2,3,4", P, G), ["track", "--legs", "1,2,3,4", "--from", P, "--to", G]),
    ("accuracy seven legs", lambda: legsight.accuracy([1, 2, 3, 4, 5, 6, 1], P), ["accuracy", "--legs", "1,2,3,4,5,6,1", "--pose", P]),
    ("map two legs", lambda: legsight.accuracy_map("1,2", 0.4), ["map", "--legs", "1,2", "--z", "0.4"]),
    ("simulate two legs", lambda: legsight.simulate([1, 2], P, G), ["simulate", "--legs", "1,2", "--from", P, "--to", G]),
    ("simulate repeated leg", lambda: legsight.simulate("1,1,2", P, G), ["simulate", "--legs", "1,1,2", "--from", P, "--to", G]),
    # Poses.
    ("pose not a number", lambda: legsight.fk("1,2,4", pose="0,0,abc"), ["fk", "--legs", "1,2,4", "--pose", "0,0,abc"]),
    ("pose NaN", lambda: legsight.fk("1,2,4", pose=[0, 0, nan]), ["fk", "--legs", "1,2,4", "--pose", "0,0,NaN"]),
    ("pose inf", lambda: legsight.fk("1,2,4", pose=(0, 0, inf)), ["fk", "--legs", "1,2,4", "--pose", "0,0,inf"]),
    ("pose overflow", lambda: legsight.fk("1,2,4", pose="0,0,1e400"), ["fk", "--legs", "1,2,4", "--pose", "0,0,1e400"]),
    ("pose too far", lambda: legsight.fk("1,2,4", pose=np.array([0, 0, 1e300])), ["fk", "--legs", "1,2,4", "--pose", "0,0,1e300"]),
    ("pose 2 numbers", lambda: legsight.fk("1,2,4", pose=[1, 2]), ["fk", "--legs", "1,2,4", "--pose", "1,2"]),
    ("pose 6 numbers", lambda: legsight.fk("1,2,4", pose=[0, 0, 0.3, 1, 0, 0]), ["fk", "--legs", "1,2,4", "--pose", "0,0,0.3,1,0,0"]),
    ("pose empty field", lambda: legsight.fk("1,2,4", pose="0,,0.3"), ["fk", "--legs", "1,2,4", "--pose", "0,,0.3"]),
    ("quaternion not unit", lambda: legsight.fk("1,2,4", pose=[0, 0, 0.3, 1, 1, 0, 0]), ["fk", "--legs", "1,2,4", "--pose", "0,0,0.3,1,1,0,0"]),
    ("quaternion zero", lambda: legsight.fk("1,2,4", pose="0,0,0.3,0,0,0,0"), ["fk", "--legs", "1,2,4", "--pose", "0,0,0.3,0,0,0,0"]),
    ("quaternion NaN", lambda: legsight.fk("1,2,4", pose=[0, 0, 0.3, nan, 0, 0, 0]), ["fk", "--legs", "1,2,4", "--pose", "0,0,0.3,NaN,0,0,0"]),
    ("track from malformed", lambda: legsight.track("1,2,4", [0, 0], G), ["track", "--legs", "1,2,4", "--from", "0,0", "--to", G]),
    ("simulate to NaN", lambda: legsight.simulate("1,2,4", P, [0, 0, nan]), ["simulate", "--legs", "1,2,4", "--from", P, "--to", "0,0,NaN"]),
    ("select from not unit", lambda: legsight.select("0,0,0.3,2,0,0,0", G), ["select", "--from", "0,0,0.3,2,0,0,0", "--to", G]),
    ("accuracy pose inf", lambda: legsight.accuracy("1,2,4", [0, 0, inf]), ["accuracy", "--legs", "1,2,4", "--pose", "0,0,inf"]),
    ("map orientation not unit", lambda: legsight.accuracy_map("1,2,4", 0.4, orientation=[2, 0, 0, 0]), ["map", "--legs", "1,2,4", "--z", "0.4", "--orientation", "2,0,0,0"]),
    ("map orientation 3 numbers", lambda: legsight.accuracy_map("1,2,4", 0.4, orientation="1,0,0"), ["map", "--legs", "1,2,4", "--z", "0.4", "--orientation", "1,0,0"]),
    ("map orientation NaN", lambda: legsight.accuracy_map("1,2,4", 0.4, orientation=[1, 0, 0, nan]), ["map", "--legs", "1,2,4", "--z", "0.4", "--orientation", "1,0,0,NaN"]),
    # Directions.
    ("direction zero", lambda: legsight.fk("1,2,4", directions=[[0, 0, 0], [0, 0, 1], [0, 0, 1]]), ["fk", "--legs", "1,2,4", "--directions", "0,0,0;0,0,1;0,0,1"]),
    ("direction tiny", lambda: legsight.fk("1,2,4", directions="1e-200,0,0;0,0,1;0,0,1"), ["fk", "--legs", "1,2,4", "--directions", "1e-200,0,0;0,0,1;0,0,1"]),
    ("direction not unit", lambda: legsight.fk("1,2,4", directions=np.array([[0, 0, 2], [0, 0, 1], [0, 0, 1.0]])), ["fk", "--legs", "1,2,4", "--directions", "0,0,2;0,0,1;0,0,1"]),
    ("direction NaN", lambda: legsight.fk("1,2,4", directions=[[nan, 0, 1], [0, 0, 1], [0, 0, 1]]), ["fk", "--legs", "1,2,4", "--directions", "NaN,0,1;0,0,1;0,0,1"]),
    ("direction inf", lambda: legsight.fk("1,2,4", directions=[[inf, 0, 1], [0, 0, 1], [0, 0, 1]]), ["fk", "--legs", "1,2,4", "--directions", "inf,0,1;0,0,1;0,0,1"]),
    ("direction not a number", lambda: legsight.fk("1,2,4", directions="a,0,1;0,0,1;0,0,1"), ["fk", "--legs", "1,2,4", "--directions", "a,0,1;0,0,1;0,0,1"]),
    ("two directions", lambda: legsight.fk("1,2,4", directions=[[0, 0, 1], [0, 0, 1]]), ["fk", "--legs", "1,2,4", "--directions", "0,0,1;0,0,1"]),
    ("direction 2 components", lambda: legsight.fk("1,2,4", directions=[[0, 0], [0, 0, 1], [0, 0, 1]]), ["fk", "--legs", "1,2,4", "--directions", "0,0;0,0,1;0,0,1"]),
    ("no observation", lambda: legsight.fk("1,2,4"), ["fk", "--legs", "1,2,4"]),
    # Parameters.
    ("phi zero", lambda: legsight.accuracy("1,2,4", P, phi_deg=0), ["accuracy", "--legs", "1,2,4", "--pose", P, "--phi-deg", "0"]),
    ("phi NaN", lambda: legsight.accuracy("1,2,4", P, phi_deg=nan), ["accuracy", "--legs", "1,2,4", "--pose", P, "--phi-deg", "NaN"]),
    ("phi 90", lambda: legsight.accuracy("1,2,4", P, phi_deg=90), ["accuracy", "--legs", "1,2,4", "--pose", P, "--phi-deg", "90"]),
    ("map phi negative", lambda: legsight.accuracy_map("1,2,4", 0.4, phi_deg=-1), ["map", "--legs", "1,2,4", "--z", "0.4", "--phi-deg", "-1"]),
    ("select phi inf", lambda: legsight.select(P, G, phi_deg=inf), ["select", "--from", P, "--to", G, "--phi-deg", "inf"]),
    ("track lambda zero", lambda: legsight.track("1,2,4", P, G, lam=0), ["track", "--legs", "1,2,4", "--from", P, "--to", G, "--lambda", "0"]),
    ("track lambda NaN", lambda: legsight.track("1,2,4", P, G, lam=nan), ["track", "--legs", "1,2,4", "--from", P, "--to", G, "--lambda", "NaN"]),
    ("select lambda negative", lambda: legsight.select(P, G, lam=-5), ["select", "--from", P, "--to", G, "--lambda", "-5"]),
    ("simulate lambda negative", lambda: legsight.simulate("1,2,4", P, G, lam=-1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--lambda", "-1"]),
    ("simulate dt zero", lambda: legsight.simulate("1,2,4", P, G, dt=0), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--dt", "0"]),
    ("simulate dt NaN", lambda: legsight.simulate("1,2,4", P, G, dt=nan), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--dt", "NaN"]),
    ("simulate too many steps", lambda: legsight.simulate("1,2,4", P, G, dt=1e-9), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--dt", "1e-9"]),
    ("simulate t_end negative", lambda: legsight.simulate("1,2,4", P, G, t_end=-1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--t-end", "-1"]),
    ("simulate t_end below dt", lambda: legsight.simulate("1,2,4", P, G, t_end=1e-4), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--t-end", "0.0001"]),
    ("simulate t_end inf", lambda: legsight.simulate("1,2,4", P, G, t_end=inf), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--t-end", "inf"]),
    ("simulate noise negative", lambda: legsight.simulate("1,2,4", P, G, noise_deg=-1), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--noise-deg", "-1"]),
    ("simulate noise 90", lambda: legsight.simulate("1,2,4", P, G, noise_deg=90), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--noise-deg", "90"]),
    ("simulate noise NaN", lambda: legsight.simulate("1,2,4", P, G, noise_deg=nan), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--noise-deg", "NaN"]),
    ("select size 2", lambda: legsight.select(P, G, sizes=[2]), ["select", "--from", P, "--to", G, "--sizes", "2"]),
    ("select size 7", lambda: legsight.select(P, G, sizes=7), ["select", "--from", P, "--to", G, "--sizes", "7"]),
    ("select size negative", lambda: legsight.select(P, G, sizes="-3"), ["select", "--from", P, "--to", G, "--sizes", "-3"]),
    ("select size not a number", lambda: legsight.select(P, G, sizes="3,x"), ["select", "--from", P, "--to", G, "--sizes", "3,x"]),
    ("select sizes empty", lambda: legsight.select(P, G, sizes=""), ["select", "--from", P, "--to", G, "--sizes", ""]),
    # Grids.
    ("range missing n", lambda: legsight.accuracy_map("1,2,4", 0.4, x="0:1"), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1"]),
    ("range four fields", lambda: legsight.accuracy_map("1,2,4", 0.4, x="0:1:3:4"), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:3:4"]),
    ("range not a number", lambda: legsight.accuracy_map("1,2,4", 0.4, x="a:1:3"), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "a:1:3"]),
    ("range empty", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0.1, 0.1, 5)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0.1:0.1:5"]),
    ("range reversed", lambda: legsight.accuracy_map("1,2,4", 0.4, y=(0.2, 0.1, 5)), ["map", "--legs", "1,2,4", "--z", "0.4", "--y", "0.2:0.1:5"]),
    ("range zero points", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0, 1, 0)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:0"]),
    ("range negative points", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0, 1, -3)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:-3"]),
    ("range fractional points", lambda: legsight.accuracy_map("1,2,4", 0.4, x="0:1:2.5"), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:2.5"]),
    ("range NaN", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0, nan, 3)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:NaN:3"]),
    ("range too many points", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0, 1, 10**11)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:100000000000"]),
    ("grid too large", lambda: legsight.accuracy_map("1,2,4", 0.4, x=(0, 1, 100000), y=(0, 1, 100000)), ["map", "--legs", "1,2,4", "--z", "0.4", "--x", "0:1:100000", "--y", "0:1:100000"]),
    ("map z NaN", lambda: legsight.accuracy_map("1,2,4", nan), ["map", "--legs", "1,2,4", "--z", "NaN"]),
    ("map z inf", lambda: legsight.accuracy_map("1,2,4", inf), ["map", "--legs", "1,2,4", "--z", "inf"]),
    # Named values.
    ("unknown path", lambda: legsight.track("1,2,4", P, G, path="zigzag"), ["track", "--legs", "1,2,4", "--from", P, "--to", G, "--path", "zigzag"]),
    ("unknown path case", lambda: legsight.select(P, G, path="Servo"), ["select", "--from", P, "--to", G, "--path", "Servo"]),
    ("unknown joint map", lambda: legsight.simulate("1,2,4", P, G, joint_map="tip"), ["simulate", "--legs", "1,2,4", "--from", P, "--to", G, "--joint-map", "tip"]),
]


@pytest.mark.parametrize("name, call, args", ROWS, ids=[r[0] for r in ROWS])
def test_same_message_as_cli(name, call, args, cli_error):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value) == cli_error(*args)


ROBOT_FILES = [
    ("missing file", None, None),
    ("directory", "dir", None),
    ("malformed TOML", "robot.toml", b"legs = [{ base = [0, 0 0] }]\n"),
    ("malformed JSON", "robot.json", b'{"legs": [1]}'),
    ("not UTF-8", "robot.toml", b"\xff\xfe legs"),
    ("empty file", "robot.toml", b""),
    ("unknown key", "robot.toml", b"foo = 1\n"),
    ("two forms", "robot.toml",
     b"legs = []\n[symmetric]\nbase_radius = 0.2\nplatform_radius = 0.1\n"
     b"base_half_angle_deg = 5\nplatform_half_angle_deg = 5\n"),
    ("collinear platform", "robot.toml",
     b"base = [[0.3,0,0],[0.2,0.2,0],[-0.2,0.2,0],[-0.3,0,0],[-0.2,-0.2,0],[0.2,-0.2,0]]\n"
     b"platform = [[0.1,0,0],[0.1,0,0],[0.2,0,0],[0.3,0,0],[0.4,0,0],[0.5,0,0]]\n"),
]


@pytest.mark.parametrize("name, file, content", ROBOT_FILES, ids=[r[0] for r in ROBOT_FILES])
def test_robot_files(name, file, content, tmp_path, cli_error):
    if file is None:
        path = tmp_path / "missing.toml"
    elif content is None:
        path = tmp_path
    else:
        path = tmp_path / file
        path.write_bytes(content)
    expected = cli_error("fk", "--legs", "1,2,4", "--pose", P, "--robot", path)
    for robot in (str(path), path):  # a str and an os.PathLike
        with pytest.raises(ValueError) as e:
            legsight.fk("1,2,4", pose=P, robot=robot)
        assert str(e.value) == expected


@pytest.mark.parametrize(
    "robot, word",
    [
        ({}, "robot file needs `legs`, `[symmetric]` or `base` + `platform`"),
        ({"base": [[0, 0, 0]] * 6}, "`base` is given without `platform`"),
        ({"legs": 1}, "malformed JSON robot file"),
        ({"base": [[0, 0, 0]] * 5, "platform": [[0, 0, 0]] * 6}, "invalid robot"),
        ({"base": [[0.3, 0, nan]] * 6, "platform": [[0, 0, 0]] * 6}, "non-finite number NaN"),
        ({"symmetric": {"base_radius": 0.2}}, "missing field"),
        ({"leg_range": [0.1, 0.3, 0.5], "symmetric": {}}, "invalid robot"),
    ],
)
def test_robot_dicts(robot, word):
    with pytest.raises(ValueError) as e:
        legsight.fk("1,2,4", pose=P, robot=robot)
    assert word in str(e.value) and str(e.value).startswith("invalid robot: ")


def test_pose_and_directions_together():
    with pytest.raises(ValueError, match="give either pose or directions, not both"):
        legsight.fk("1,2,4", pose=P, directions="0,0,1;0,0,1;0,0,1")


@pytest.mark.parametrize(
    "call",
    [
        lambda: legsight.accuracy("1,2,4", P, phi_deg="abc"),
        lambda: legsight.accuracy_map("1,2,4", "abc"),
        lambda: legsight.simulate("1,2,4", P, G, seed=-1),
        lambda: legsight.fk(1.5, pose=P),
        lambda: legsight.fk("1,2,4", pose=object()),
        lambda: legsight.fk("1,2,4", pose=P, robot=3),
        lambda: legsight.accuracy_map("1,2,4", 0.4, x=[0, 1]),
    ],
)
def test_wrong_python_types_raise_type_error(call):
    """What the CLI refuses as an unparsable flag value is a wrong type in Python."""
    with pytest.raises((TypeError, OverflowError)):
        call()


def test_csv_paths_refused_before_work(tmp_path):
    with pytest.raises(ValueError, match="is a directory, not a file"):
        legsight.accuracy_map("1,2,4", 0.4, csv=tmp_path)
    with pytest.raises(ValueError, match="does not exist"):
        legsight.simulate("1,2,4", P, G, csv=tmp_path / "no" / "x.csv")


def test_random_junk_never_panics():
    """Random junk (odd numbers, strings, shapes) is refused with an exception, never a panic
    (PyO3 would raise PanicException, a BaseException that `except Exception` lets through)."""
    rng = np.random.default_rng(2024)
    specials = [0.0, -0.0, 1e-300, 1e300, -1e308, nan, inf, -inf, 1.0, 0.3, -5.0]

    def number():
        return specials[rng.integers(len(specials))] if rng.random() < 0.5 else rng.normal()

    def junk_pose():
        k = rng.choice([0, 1, 2, 3, 4, 6, 7, 8])
        return [number() for _ in range(k)]

    def junk_legs():
        return [int(v) for v in rng.integers(-2, 9, rng.integers(0, 8))]

    calls = [
        lambda: legsight.fk(junk_legs(), pose=junk_pose()),
        lambda: legsight.fk([1, 2, 4], directions=[[number() for _ in range(3)] for _ in range(3)]),
        lambda: legsight.accuracy(junk_legs(), junk_pose(), phi_deg=abs(number())),
        lambda: legsight.accuracy_map(junk_legs(), number(), x=(number(), number(), 3),
                                      y=(-0.1, 0.1, 3)),
        lambda: legsight.track([1, 2, 4], junk_pose(), junk_pose(), lam=number()),
        lambda: legsight.simulate(junk_legs(), junk_pose(), junk_pose(), t_end=0.05,
                                  dt=abs(number()) + 1e-3),
        lambda: legsight.select(junk_pose(), junk_pose(), sizes=[3], lam=number()),
        lambda: legsight.inverse(junk_pose()),
        lambda: legsight.fk("1,2,4", pose="0,0,0.3",
                            robot={"base": rng.normal(size=(6, 3)) * min(abs(number()), 1e300),
                                   "platform": rng.normal(size=(6, 3)) * 0.1}),
    ]
    refused = 0
    for _ in range(25):
        for call in calls:
            try:
                call()
            except (ValueError, TypeError, OverflowError):
                refused += 1
    assert refused > 50
    # A batch of junk directions, refused instance by instance.
    junk = rng.normal(size=(500, 3, 3))
    junk[::3] /= np.linalg.norm(junk[::3], axis=2, keepdims=True)
    junk.ravel()[rng.integers(0, junk.size, 200)] = rng.choice(specials, 200)
    out = legsight.fk_batch(rng.integers(1, 7, (500, 3)), junk, errors="nan")
    assert len(out["errors"]) == int((out["n_real"] < 0).sum()) > 0
