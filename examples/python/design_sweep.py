"""Robot designs x the 20 observed leg triples: accuracy-map statistics over a workspace
slice, on Dask distributed.

    python examples/python/design_sweep.py [--scheduler ADDRESS] [--workers 2]
        [--base-radius 0.24,0.27,0.30] [--platform-radius 0.17,0.195,0.22]
        [--base-half-angle 4.25,10] [--platform-half-angle 5.885,12]
        [--z 0.4] [--grid 21] [--extent 0.1] [--phi-deg 0.01] [--out design-sweep]

Each design is a symmetric robot with the DeltaLab pairing (base and platform radii, half
angles in degrees). For every design and triple, the accuracy map (eq. 15) over the slice
|x|, |y| <= extent at height z (zero orientation) gives: the median and the worst maximal
position error over the regular points, the share of singular points (a Type 2 singularity
or on its locus: unbounded or untrustworthy errors) and the share of undefined points (a leg
of zero length: no observation). One Dask task per design (its 20 maps); results as a CSV
table (one row per design and triple) and a figure (the best triple of each design).

Without --scheduler a LocalCluster of --workers processes is started on this machine; with
--scheduler tcp://HOST:8786 the sweep runs on that cluster, whose workers must have the
`legsight` package installed (docs/python.md).
"""

import argparse
import csv
import itertools
import sys
from pathlib import Path

import numpy as np

import legsight

TRIPLES = [
    (i, j, k) for i in range(1, 7) for j in range(i + 1, 7) for k in range(j + 1, 7)
]
COLUMNS = [
    "base_radius", "platform_radius", "base_half_angle_deg", "platform_half_angle_deg",
    "legs", "median_error_mm", "worst_error_mm", "share_singular", "share_undefined", "error",
]


def designs(base_radius, platform_radius, base_half_angle, platform_half_angle):
    """Every combination of the parameter lists, as robot `symmetric` tables."""
    return [
        {"base_radius": rb, "platform_radius": re, "base_half_angle_deg": a,
         "platform_half_angle_deg": b}
        for rb, re, a, b in itertools.product(
            base_radius, platform_radius, base_half_angle, platform_half_angle)
    ]


def map_statistics(grid):
    """Statistics of one map's grids: median and worst finite error (mm), shares of singular
    (infinite error or on the singularity locus) and undefined (NaN) points."""
    err = grid["max_position_error_m"]
    undefined = np.isnan(err)
    singular = np.isinf(err) | grid["locus"]
    regular = ~(undefined | singular)
    values = err[regular]
    n = err.size
    return {
        "median_error_mm": float(1e3 * np.median(values)) if values.size else float("nan"),
        "worst_error_mm": float(1e3 * values.max()) if values.size else float("nan"),
        "share_singular": float((singular & ~undefined).sum() / n),
        "share_undefined": float(undefined.sum() / n),
    }


def evaluate_design(design, z, grid, extent, phi_deg):
    """The rows of one design: one per leg triple (a refused design gives rows with `error`)."""
    robot = {"symmetric": design}
    axis = (-extent, extent, grid)
    rows = []
    for legs in TRIPLES:
        row = dict(design, legs="-".join(map(str, legs)), error="")
        try:
            m = legsight.accuracy_map(legs, z, x=axis, y=axis, phi_deg=phi_deg, robot=robot)
            row.update(map_statistics(m["grid"]))
        except ValueError as e:
            row.update(median_error_mm=float("nan"), worst_error_mm=float("nan"),
                       share_singular=float("nan"), share_undefined=float("nan"), error=str(e))
        rows.append(row)
    return rows


def sweep(all_designs, z=0.4, grid=21, extent=0.1, phi_deg=0.01, client=None):
    """All rows, in design order then triple order: on `client` (one task per design) or,
    without one, serially in this process."""
    args = (z, grid, extent, phi_deg)
    if client is None:
        per_design = [evaluate_design(d, *args) for d in all_designs]
    else:
        futures = client.map(evaluate_design, all_designs, *[[a] * len(all_designs) for a in args],
                             pure=False)
        per_design = client.gather(futures)
    return [row for rows in per_design for row in rows]


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in COLUMNS})


def best_per_design(rows):
    """For each design, the triple of smallest median error among its regular maps."""
    best = {}
    for r in rows:
        key = tuple(r[c] for c in COLUMNS[:4])
        if np.isfinite(r["median_error_mm"]) and (
                key not in best or r["median_error_mm"] < best[key]["median_error_mm"]):
            best[key] = r
    return best


def figure(rows, path):
    """Median error of every design x triple (log scale), the best triple of each marked."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: figure skipped (pip install matplotlib)")
        return None
    keys = list(dict.fromkeys(tuple(r[c] for c in COLUMNS[:4]) for r in rows))
    table = np.full((len(keys), len(TRIPLES)), np.nan)
    for r in rows:
        i = keys.index(tuple(r[c] for c in COLUMNS[:4]))
        table[i, [("-".join(map(str, t))) for t in TRIPLES].index(r["legs"])] = r["median_error_mm"]
    fig, ax = plt.subplots(figsize=(10, 0.25 * len(keys) + 2), constrained_layout=True)
    im = ax.imshow(np.log10(table), aspect="auto", cmap="viridis")
    for i, row in enumerate(table):
        if np.isfinite(row).any():
            ax.plot(np.nanargmin(row), i, "r*", ms=6)
    ax.set_xticks(range(len(TRIPLES)), ["".join(map(str, t)) for t in TRIPLES], rotation=90)
    ax.set_yticks(range(len(keys)), [f"Rb {k[0]} Re {k[1]} a {k[2]} b {k[3]}" for k in keys],
                  fontsize=6)
    ax.set(xlabel="observed legs", title="median max position error (log10 mm); * best triple")
    fig.colorbar(im, ax=ax)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def numbers(text):
    return [float(v) for v in text.split(",")]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scheduler", help="address of a Dask scheduler (default: a LocalCluster)")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    p.add_argument("--serial", action="store_true", help="no Dask: run in this process")
    p.add_argument("--base-radius", type=numbers, default=[0.24, 0.27, 0.30])
    p.add_argument("--platform-radius", type=numbers, default=[0.17, 0.195, 0.22])
    p.add_argument("--base-half-angle", type=numbers, default=[4.25, 10.0])
    p.add_argument("--platform-half-angle", type=numbers, default=[5.885, 12.0])
    p.add_argument("--z", type=float, default=0.4)
    p.add_argument("--grid", type=int, default=21, help="points per axis of the slice")
    p.add_argument("--extent", type=float, default=0.1, help="|x|, |y| <= extent (m)")
    p.add_argument("--phi-deg", type=float, default=0.01)
    p.add_argument("--out", type=Path, default=Path("design-sweep"))
    a = p.parse_args(argv)
    todo = designs(a.base_radius, a.platform_radius, a.base_half_angle, a.platform_half_angle)
    kwargs = dict(z=a.z, grid=a.grid, extent=a.extent, phi_deg=a.phi_deg)
    if a.serial:
        rows = sweep(todo, **kwargs)
    else:
        from dask.distributed import Client, LocalCluster

        if a.scheduler:
            with Client(a.scheduler) as client:
                rows = sweep(todo, client=client, **kwargs)
        else:
            with LocalCluster(n_workers=a.workers, threads_per_worker=1,
                              dashboard_address=None) as cluster, Client(cluster) as client:
                rows = sweep(todo, client=client, **kwargs)
    a.out.mkdir(parents=True, exist_ok=True)
    write_csv(rows, a.out / "design-sweep.csv")
    fig = figure(rows, a.out / "design-sweep.png")
    print(f"{len(todo)} designs x {len(TRIPLES)} triples: {a.out / 'design-sweep.csv'}"
          + (f", {fig}" if fig else ""))
    for key, r in list(best_per_design(rows).items())[:10]:
        print(f"  Rb {key[0]} Re {key[1]} alpha {key[2]} beta {key[3]}: best legs {r['legs']}, "
              f"median {r['median_error_mm']:.3f} mm, worst {r['worst_error_mm']:.3f} mm, "
              f"singular {100 * r['share_singular']:.1f} %")
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
