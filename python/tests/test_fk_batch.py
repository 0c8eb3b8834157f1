"""`fk_batch` equals the CLI's `fk --batch` on random instances, runs with the GIL released,
and reports refused instances as the CLI does."""

import json
import threading

import numpy as np
import pytest

import legsight

TRIPLES = [
    [i, j, k] for i in range(1, 7) for j in range(i + 1, 7) for k in range(j + 1, 7)
]


def random_poses(rng, n):
    """Poses in the DeltaLab workspace: |x|, |y| <= 0.1, z in [0.25, 0.45], tilts to 20 deg."""
    axis = rng.normal(size=(n, 3))
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    half = np.radians(20.0) * rng.random(n) / 2
    q = np.column_stack([np.cos(half), axis * np.sin(half)[:, None]])
    p = np.column_stack(
        [rng.uniform(-0.1, 0.1, n), rng.uniform(-0.1, 0.1, n), rng.uniform(0.25, 0.45, n)]
    )
    return np.hstack([p, q])


def instances(rng, n, robot="deltalab"):
    legs = np.array([TRIPLES[i] for i in rng.integers(0, 20, n)])
    u = legsight.inverse(random_poses(rng, n), robot=robot)["directions"]
    dirs = np.take_along_axis(u, (legs - 1)[:, :, None], axis=1)
    return legs, dirs


def batch_lines(legs, dirs):
    return "".join(
        json.dumps({"id": i, "legs": legs[i].tolist(), "directions": dirs[i].tolist()}) + "\n"
        for i in range(len(legs))
    )


def compare(py, out_lines, certify=False):
    for i, line in enumerate(out_lines):
        doc = json.loads(line)
        assert doc["id"] == i and "error" not in doc, doc
        assert py["n_real"][i] == doc["n_real"]
        assert py["legs"][i].tolist() == doc["legs"]
        assert py["at_infinity"][i] == doc["at_infinity"]
        assert py["clustered"][i] == doc["clustered"]
        sols = doc["solutions"]
        for j, s in enumerate(sols):
            t = py["t"][i, j]
            np.testing.assert_array_equal(t.real, [v[0] for v in s["t"]])
            np.testing.assert_array_equal(t.imag, [v[1] for v in s["t"]])
            assert py["real"][i, j] == s["real"] and py["physical"][i, j] == s["physical"]
            assert py["residual"][i, j] == s["residual"] and py["rcond"][i, j] == s["rcond"]
            if s["real"]:
                np.testing.assert_array_equal(py["position"][i, j], s["position"])
                np.testing.assert_array_equal(py["quaternion"][i, j], s["quaternion"])
            else:
                assert np.isnan(py["position"][i, j]).all() and s["position"] is None
            if certify:
                assert py["certified"][i, j] == s["certified"]
        # Unused slots (solutions at infinity) are NaN.
        assert np.isnan(py["residual"][i, len(sols):]).all()
        if certify:
            assert py["complete"][i] == doc["complete"]


def test_equals_cli_batch_on_random_deltalab_instances(cli, tmp_path):
    legs, dirs = instances(np.random.default_rng(17), 400)
    path = tmp_path / "batch.jsonl"
    path.write_text(batch_lines(legs, dirs))
    code, out, err = cli("fk", "--batch", path)
    assert code == 0, err
    py = legsight.fk_batch(legs, dirs)
    assert py["t"].shape == (400, 8, 3) and py["t"].dtype == np.complex128
    assert py["position"].shape == (400, 8, 3) and py["quaternion"].shape == (400, 8, 4)
    assert py["real"].dtype == bool and py["n_real"].shape == (400,)
    assert py["certified"] is None and py["errors"] == {}
    compare(py, out.splitlines())
    # Every instance holds its own pose among its real solutions.
    assert (py["n_real"] >= 1).all()


def test_equals_cli_batch_certified_on_another_robot(cli, tmp_path):
    # A robot given as a dict in Python and as a JSON file to the CLI.
    robot = legsight.load_robot({"symmetric": {
        "base_radius": 0.3, "platform_radius": 0.15,
        "base_half_angle_deg": 10.0, "platform_half_angle_deg": 20.0}})
    robot_dict = {"base": robot["base"], "platform": robot["platform"]}
    robot_file = tmp_path / "robot.json"
    robot_file.write_text(json.dumps({k: v.tolist() for k, v in robot_dict.items()}))
    legs, dirs = instances(np.random.default_rng(5), 60, robot=robot_dict)
    path = tmp_path / "batch.jsonl"
    path.write_text(batch_lines(legs, dirs))
    code, out, err = cli("fk", "--batch", path, "--certify", "--robot", robot_file)
    assert code == 0, err
    py = legsight.fk_batch(legs, dirs, robot=robot_dict, certify=True)
    compare(py, out.splitlines(), certify=True)
    # The same from the file path.
    again = legsight.fk_batch(legs, dirs, robot=str(robot_file), certify=True)
    np.testing.assert_array_equal(again["t"], py["t"])


def test_one_triple_for_all_and_lists():
    legs, dirs = instances(np.random.default_rng(8), 20)
    one = legsight.fk_batch("1,2,4", dirs)
    each = legsight.fk_batch(np.tile([1, 2, 4], (20, 1)), dirs)
    np.testing.assert_array_equal(one["t"], each["t"])
    from_lists = legsight.fk_batch([1, 2, 4], dirs.tolist())
    np.testing.assert_array_equal(one["t"], from_lists["t"])
    empty = legsight.fk_batch([1, 2, 4], np.zeros((0, 3, 3)))
    assert empty["t"].shape == (0, 8, 3)


def test_refused_instances(cli, tmp_path):
    legs, dirs = instances(np.random.default_rng(9), 6)
    dirs[2, 1] = [0.0, 0.0, 0.0]
    legs[4] = [1, 1, 2]
    path = tmp_path / "batch.jsonl"
    path.write_text(batch_lines(legs, dirs))
    code, out, _ = cli("fk", "--batch", path)
    docs = [json.loads(line) for line in out.splitlines()]
    with pytest.raises(ValueError) as e:
        legsight.fk_batch(legs, dirs)
    assert str(e.value) == f"instance 2: {docs[2]['error']}"
    py = legsight.fk_batch(legs, dirs, errors="nan")
    assert py["errors"] == {2: docs[2]["error"], 4: docs[4]["error"]}
    assert py["n_real"][2] == -1 and py["n_real"][4] == -1
    assert np.isnan(py["position"][[2, 4]]).all()
    good = [i for i in range(6) if i not in (2, 4)]
    assert all(py["n_real"][i] == docs[i]["n_real"] for i in good)


@pytest.mark.parametrize(
    "legs, dirs, message",
    [
        ([1, 2, 4], np.zeros((4, 3)), "directions must have shape (n, 3, 3)"),
        ([1, 2, 4], np.zeros((4, 2, 3)), "directions must have shape (n, 3, 3)"),
        (np.ones((3, 3)), np.zeros((4, 3, 3)), "legs must be one triple or an (4, 3) array"),
        ([1, 2], np.zeros((4, 3, 3)), "invalid leg set: expected 3 to 6 legs, got 2"),
        ([1, 2, 3, 4], np.zeros((4, 3, 3)), "fk needs exactly 3 legs"),
        ([1, 2, 4], np.zeros((1, 3, 3)), "instance 0: invalid direction: direction of leg 1 is zero"),
        (np.array([[1, 2, 4.5]]), np.zeros((1, 3, 3)), "instance 0: invalid leg set"),
    ],
)
def test_bad_batch_input(legs, dirs, message):
    with pytest.raises(ValueError) as e:
        legsight.fk_batch(legs, dirs)
    assert message in str(e.value)
    with pytest.raises(ValueError):
        legsight.fk_batch([1, 2, 4], np.zeros((1, 3, 3)), errors="ignore")


def test_gil_is_released():
    """Another Python thread keeps running while a large batch is solved: the longest pause
    it sees is a small part of the solve (with the GIL held it would be the whole solve)."""
    import time

    legs, dirs = instances(np.random.default_rng(1), 2000)
    dirs = np.tile(dirs, (40, 1, 1))
    span = {}

    def solve():
        span["start"] = time.perf_counter()
        legsight.fk_batch("1,2,4", dirs)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=solve)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
    worker.join()
    during = [t for t in stamps if span["start"] <= t <= span["end"]]
    edges = [span["start"], *during, span["end"]]
    longest = max(b - a for a, b in zip(edges, edges[1:]))
    duration = span["end"] - span["start"]
    assert longest < 0.5 * duration, (longest, duration)
