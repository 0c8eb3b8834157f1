"""The paper's Section V from Python: the FK table, the Fig. 4 accuracy maps and the
simulations (Figs. 5-7), notebook style (each `# %%` cell runs on its own in Jupyter or VS Code).

    python examples/python/section_v.py [--out DIR] [--grid N]

Prints the tables and writes the figures to DIR (PNG, with matplotlib; without matplotlib the
tables are still printed and the figures skipped with a message).
"""

# %% Setup
import argparse
import sys
from pathlib import Path

import numpy as np

import legsight

try:
    import matplotlib

    matplotlib.use("Agg")  # headless; drop this line in a notebook
    import matplotlib.pyplot as plt
except ImportError:  # pragma: no cover - exercised where matplotlib is absent
    plt = None

START = (0.0, 0.0, 0.3)
GOAL_1 = (-0.1, 0.1, 0.3)
GOAL_2 = (0.0, -0.06, 0.4)
PAPER_SECOND_MODE = (-0.066, 0.090, 0.239)


# %% 1. Forward geometry of the hidden robot of legs {1, 2, 4} at the desired pose (eq. 14)
def fk_table():
    r = legsight.fk("1,2,4", pose=GOAL_1, certify=True)
    print(f"legs {{1,2,4}} at {GOAL_1}: {len(r['solutions'])} solutions, {r['n_real']} real, "
          f"proved complete: {r['complete']}")
    print(f"{'#':>2} {'real':<5} {'cert':<5} {'position (m)':<28} {'quaternion (w,x,y,z)':<34}")
    for i, s in enumerate(r["solutions"], 1):
        if s["real"]:
            pos = "(" + ", ".join(f"{v:.4f}" for v in s["position"]) + ")"
            quat = "(" + ", ".join(f"{v:.4f}" for v in s["quaternion"]) + ")"
        else:
            pos = quat = "-"
        print(f"{i:>2} {str(s['real']):<5} {str(s['certified']):<5} {pos:<28} {quat:<34}")
    return r


# %% 2. Fig. 4: maximal position error at z = 0.4 m, zero orientation, phi = 0.01 deg
def fig4(out, n):
    maps = {}
    for legs in ("1,2,5", "1,3,5"):
        m = legsight.accuracy_map(legs, 0.4, x=(-0.15, 0.15, n), y=(-0.15, 0.15, n))
        maps[legs] = m
        print(f"legs {{{legs}}}: max position error {1e3 * m['min_max_position_error_m']:.3f} "
              f"to {1e3 * m['max_max_position_error_m']:.3f} mm, {m['locus_cells']} cells on "
              f"the singularity locus")
    if plt is None:
        return maps, []
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
    for ax, (legs, m) in zip(axes, maps.items()):
        g = m["grid"]
        err_mm = np.log10(1e3 * np.where(np.isfinite(g["max_position_error_m"]),
                                         g["max_position_error_m"], np.nan))
        im = ax.pcolormesh(g["x"], g["y"], err_mm, shading="nearest", cmap="viridis")
        iy, ix = np.nonzero(g["locus"])
        ax.plot(g["x"][ix], g["y"][iy], "w.", ms=2, label="singularity locus")
        ax.set(title=f"legs {{{legs}}}", xlabel="x (m)", ylabel="y (m)", aspect="equal")
        fig.colorbar(im, ax=ax, label="log10 max position error (mm)")
    path = out / "fig4.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return maps, [path]


# %% 3. Simulations (lambda = 5, leg ranges not considered, as in the paper)
def simulations(out):
    runs = {
        "{2,3,6} to goal 1": legsight.simulate("2,3,6", START, GOAL_1, ignore_leg_range=True),
        # The paper's run: the joint rates of eq. 4 about the platform centre (docs/servo.md).
        "{1,2,4} to goal 1, centre map": legsight.simulate(
            "1,2,4", START, GOAL_1, joint_map="centre", ignore_leg_range=True),
        "{1,2,4} to goal 1, base map": legsight.simulate(
            "1,2,4", START, GOAL_1, ignore_leg_range=True),
    }
    for legs in ("1,2,5", "1,3,5", "1,2,3,4,5,6"):
        runs[f"{{{legs}}} to goal 2, noise"] = legsight.simulate(
            legs, START, GOAL_2, noise_deg=0.01, seed=1, ignore_leg_range=True)
    for name, s in runs.items():
        p = s["final_position"]
        print(f"{name:<30} {s['verdict']:<20} final ({p[0]:.3f}, {p[1]:.3f}, {p[2]:.3f}) m, "
              f"error {1e3 * s['final_position_error_m']:.3f} mm")
    if plt is None:
        return runs, []
    figures = []
    # Fig. 5: e_n^T e_n of every leg over time.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True, constrained_layout=True)
    for ax, name in zip(axes, ["{2,3,6} to goal 1", "{1,2,4} to goal 1, centre map"]):
        s = runs[name]["series"]
        for leg in range(6):
            ax.semilogy(s["t"], np.maximum(s["leg_errors"][:, leg], 1e-20), label=f"leg {leg + 1}")
        ax.set(title=f"observed legs {name.split()[0]}", xlabel="t (s)", ylabel="e^T e")
        ax.legend(fontsize=7)
    figures.append(out / "fig5.png")
    fig.savefig(figures[-1], dpi=110)
    plt.close(fig)
    # Fig. 6: platform trajectories.
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    for name in ["{2,3,6} to goal 1", "{1,2,4} to goal 1, centre map"]:
        p = runs[name]["series"]["position"]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], label=name.split()[0])
    ax.set(xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
    ax.legend()
    figures.append(out / "fig6.png")
    fig.savefig(figures[-1], dpi=110)
    plt.close(fig)
    # Fig. 7: pose error under 0.01 deg noise.
    fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
    for name, s in runs.items():
        if "noise" in name:
            ax.semilogy(s["series"]["t"], 1e3 * s["series"]["position_error_m"],
                        label=name.split()[0])
    ax.set(xlabel="t (s)", ylabel="position error (mm)", title="0.01 deg noise")
    ax.legend()
    figures.append(out / "fig7.png")
    fig.savefig(figures[-1], dpi=110)
    plt.close(fig)
    return runs, figures


# %% Run everything
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("section-v"))
    parser.add_argument("--grid", type=int, default=101, help="map points per axis")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if plt is None:
        print("matplotlib is not installed: tables only, figures skipped "
              "(pip install matplotlib)")
    fk = fk_table()
    maps, figures = fig4(args.out, args.grid)
    runs, more = simulations(args.out)
    figures += more
    for f in figures:
        print(f"wrote {f}")
    return {"fk": fk, "maps": maps, "runs": runs, "figures": figures}


if __name__ == "__main__":
    main(sys.argv[1:])
