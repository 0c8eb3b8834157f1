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


def test_design_sweep_on_a_local_cluster_equals_the_serial_sweep(tmp_path):
    pytest.importorskip("dask", reason="dask is not installed: sweep test skipped")
    distributed = pytest.importorskip("distributed", reason="distributed is not installed")
    ds = load("design_sweep")
    todo = ds.designs([0.25, 0.3], [0.195], [4.25], [5.885, 15.0]) + [
        # A degenerate design (coincident platform points) is reported, not fatal.
        {"base_radius": 0.27, "platform_radius": 0.195, "base_half_angle_deg": 4.25,
         "platform_half_angle_deg": 0.0}]
    kwargs = dict(z=0.4, grid=11, extent=0.1, phi_deg=0.01)
    serial = ds.sweep(todo, **kwargs)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            assert len(client.scheduler_info()["workers"]) == 2
            parallel = ds.sweep(todo, client=client, **kwargs)
    assert len(serial) == len(parallel) == 5 * 20
    for a, b in zip(serial, parallel):
        assert a.keys() == b.keys()
        for k in a:
            if isinstance(a[k], float) and np.isnan(a[k]):
                assert np.isnan(b[k]), (k, a, b)
            else:
                assert a[k] == b[k], (k, a, b)
    assert all(r["error"] == "" for r in serial[:80])
    assert all(r["error"].startswith("invalid robot") for r in serial[80:])
    finite = [r for r in serial[:80] if np.isfinite(r["median_error_mm"])]
    assert finite and all(0 < r["median_error_mm"] <= r["worst_error_mm"] for r in finite)
    # The table and the figure of the command line.
    ds.write_csv(serial, tmp_path / "t.csv")
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert lines[0].split(",") == ds.COLUMNS and len(lines) == 101
