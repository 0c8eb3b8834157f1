"""The examples run headless: Section V (Agg backend) and the design sweep (Dask)."""

import importlib.util
import pathlib

import numpy as np
import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_section_v_numbers_and_figures(tmp_path):
    pytest.importorskip("matplotlib", reason="matplotlib is not installed: example skipped")
    r = load("section_v").main(["--out", str(tmp_path), "--grid", "61"])
    # FK at the desired pose, legs {1, 2, 4}: two real assembly modes, the goal and the
    # paper's second mode {-0.066, 0.090, 0.239, q = (0.931, -0.290, -0.101, -0.197)}.
    real = [s for s in r["fk"]["solutions"] if s["real"]]
    assert len(real) == 2 and r["fk"]["complete"] is True
    np.testing.assert_allclose(real[0]["position"], [-0.1, 0.1, 0.3], atol=1e-12)
    np.testing.assert_allclose(real[1]["position"], [-0.066, 0.090, 0.239], atol=5e-4)
    np.testing.assert_allclose(real[1]["quaternion"], [0.931, -0.290, -0.101, -0.197], atol=5e-4)
    # Fig. 4: {1, 2, 5} crosses singularity loci over the slice, {1, 3, 5} far less.
    maps = r["maps"]
    assert maps["1,2,5"]["locus_cells"] > 2 * maps["1,3,5"]["locus_cells"]
    # Fig. 5-6: {2, 3, 6} reaches the goal; {1, 2, 4} (eq. 4 map) the second mode.
    runs = r["runs"]
    assert runs["{2,3,6} to goal 1"]["verdict"] == "converged_to_goal"
    other = runs["{1,2,4} to goal 1, centre map"]
    assert other["verdict"] == "converged_elsewhere"
    np.testing.assert_allclose(other["final_position"], real[1]["position"], atol=1e-6)
    # Fig. 7: every noisy run converges.
    noisy = {k: v for k, v in runs.items() if "noise" in k}
    assert all(v["verdict"] == "converged_to_goal" for v in noisy.values())
    assert len(r["figures"]) == 4
    for f in r["figures"]:
        assert pathlib.Path(f).stat().st_size > 10_000
