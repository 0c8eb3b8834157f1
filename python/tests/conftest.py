"""Shared fixtures: the `legsight` command-line binary (to compare against) and helpers."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _binary():
    """The CLI binary: $LEGSIGHT_BIN, else built here (`cargo build --profile wheel`, the
    profile the wheel was built with, so the solver's compiled code is reused)."""
    env = os.environ.get("LEGSIGHT_BIN")
    if env:
        return pathlib.Path(env)
    subprocess.run(
        ["cargo", "build", "--quiet", "--profile", "wheel", "--bin", "legsight"],
        cwd=ROOT,
        check=True,
    )
    return ROOT / "target" / "wheel" / "legsight"


@pytest.fixture(scope="session")
def cli():
    """`cli(*args)` runs the binary: (exit code, stdout, stderr)."""
    binary = _binary()
    if not binary.exists():
        pytest.fail(f"legsight binary {binary} not found")

    def run(*args, stdin=None):
        p = subprocess.run(
            [str(binary), *map(str, args)], capture_output=True, text=True, input=stdin
        )
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """`cli_json(*args)` runs the binary with `--json` and returns the parsed document."""

    def run(*args):
        code, out, err = cli(*args, "--json")
        assert code == 0, err
        return json.loads(out)

    return run


@pytest.fixture(scope="session")
def cli_error(cli):
    """`cli_error(*args)`: the one-line message the binary prints for refused input."""

    def run(*args):
        code, out, err = cli(*args)
        assert code == 2, (args, code, out, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error: "), err
        return lines[0][len("error: ") :]

    return run


def plain(value):
    """A returned value with numpy arrays and scalars as lists and Python numbers."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def assert_same(py, js, path="doc"):
    """`py` (a returned dict, arrays turned to lists) equals the parsed JSON `js`: the same keys
    at every level, the same values (floats to 1e-12 relative)."""
    if isinstance(js, dict):
        assert isinstance(py, dict), path
        assert sorted(py) == sorted(js), f"{path}: keys {sorted(py)} != {sorted(js)}"
        for k in js:
            assert_same(py[k], js[k], f"{path}.{k}")
    elif isinstance(js, list):
        assert isinstance(py, list) and len(py) == len(js), f"{path}: {py} != {js}"
        for i, (a, b) in enumerate(zip(py, js)):
            assert_same(a, b, f"{path}[{i}]")
    elif isinstance(js, float) or (isinstance(py, float) and isinstance(js, int)):
        assert isinstance(py, (int, float)), f"{path}: {py!r} != {js!r}"
        assert math.isclose(py, js, rel_tol=1e-12, abs_tol=1e-300), f"{path}: {py!r} != {js!r}"
    else:
        assert py == js and type(py) is type(js), f"{path}: {py!r} != {js!r}"


def same_document(py_doc, js_doc, extra=()):
    """The returned dict equals the CLI's JSON document, apart from the documented extra keys
    (numpy arrays the JSON does not carry)."""
    for k in extra:
        assert k in py_doc, f"missing extra key {k}"
    rest = {k: v for k, v in py_doc.items() if k not in extra}
    assert_same(plain(rest), js_doc)
