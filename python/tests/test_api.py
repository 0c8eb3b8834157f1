"""The package surface: every function exported, documented, and its stub in agreement
(signature and docstring) with the compiled module."""

import ast
import inspect
import pathlib

import numpy as np
import pytest

import legsight
from legsight import _legsight

STUB = pathlib.Path(legsight.__file__).with_name("_legsight.pyi")
FUNCTIONS = [
    "fk", "fk_batch", "accuracy", "accuracy_map", "track", "simulate", "select", "observe",
    "plan", "gsfk", "inverse", "load_robot",
]


def stub_functions():
    tree = ast.parse(STUB.read_text())
    return {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}


def test_exports():
    assert sorted(legsight.__all__) == sorted(FUNCTIONS + ["__version__"])
    assert sorted(stub_functions()) == sorted(FUNCTIONS)
    for name in FUNCTIONS:
        assert getattr(legsight, name) is getattr(_legsight, name)


@pytest.mark.parametrize("name", FUNCTIONS)
def test_docstring_and_signature_match_the_stub(name):
    stub = stub_functions()[name]
    runtime = getattr(legsight, name)
    assert inspect.getdoc(runtime) == inspect.cleandoc(ast.get_docstring(stub, clean=False))
    params = list(inspect.signature(runtime).parameters.values())
    args = stub.args.args
    defaults = [None] * (len(args) - len(stub.args.defaults)) + list(stub.args.defaults)
    assert [p.name for p in params] == [a.arg for a in args]
    for p, d in zip(params, defaults):
        if d is None:
            assert p.default is inspect.Parameter.empty, p
        else:
            assert p.default == ast.literal_eval(d), p


def test_fk_result_shapes():
    r = legsight.fk([1, 2, 4], pose=(-0.1, 0.1, 0.3))
    assert r["id"] is None and r["legs"] == [1, 2, 4] and r["complete"] is None
    s = r["solutions"][0]
    assert s["t"].shape == (3, 2) and s["t"].dtype == np.float64
    assert s["position"].shape == (3,) and s["quaternion"].shape == (4,)
    assert all(x["position"] is None for x in r["solutions"] if not x["real"])


def test_inverse_and_load_robot():
    one = legsight.inverse("0,0,0.3")
    assert one["directions"].shape == (6, 3) and one["lengths"].shape == (6,)
    np.testing.assert_allclose(np.linalg.norm(one["directions"], axis=1), 1.0, rtol=1e-15)
    many = legsight.inverse(np.array([[0, 0, 0.3], [0.01, 0, 0.3]]))
    assert many["directions"].shape == (2, 6, 3)
    np.testing.assert_array_equal(many["directions"][0], one["directions"])
    with pytest.raises(ValueError, match="pose 1: invalid pose"):
        legsight.inverse(np.array([[0, 0, 0.3], [0, 0, np.nan]]))
    with pytest.raises(ValueError, match="shape"):
        legsight.inverse(np.zeros((2, 4)))
    robot = legsight.load_robot()
    assert robot["base"].shape == (6, 3) and robot["leg_range"].tolist() == [0.345, 0.485]
    # The returned dict is a robot argument: the same answers as the preset.
    a = legsight.fk("1,2,4", pose="0,0,0.3", robot=robot)
    b = legsight.fk("1,2,4", pose="0,0,0.3")
    np.testing.assert_array_equal(a["solutions"][0]["t"], b["solutions"][0]["t"])


def test_functions_pickle_for_distributed_workers():
    import pickle

    for name in FUNCTIONS:
        assert pickle.loads(pickle.dumps(getattr(legsight, name))) is getattr(legsight, name)
