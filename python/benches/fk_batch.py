"""Throughput of `legsight.fk_batch` on 100,000 DeltaLab instances, beside the CLI's
`fk --batch` on the same instances.

    python python/benches/fk_batch.py [--cli target/release/legsight] [--n 100000] [--repeat 5]

The instances are those of the Rust benchmark `fk_batch_in_process_100000` (benches/fk_batch.rs):
the same 64-bit LCG draws x, y, z, roll, pitch, yaw of random workspace poses, instance n
observes the triple n mod 20 (in lexicographic order). Prints instances per second: the best of
`--repeat` runs of `fk_batch` (numpy in, numpy out, all cores) and of `fk --batch` (a JSON-lines
file of the directions in, JSON lines out, all cores; the process start included), by the wall
clock and per CPU second (user + system time of all threads: less sensitive to other load on
the machine).
"""

import argparse
import json
import os
import resource
import subprocess
import tempfile
import time

import numpy as np

import legsight

TRIPLES = [
    (i, j, k) for i in range(1, 7) for j in range(i + 1, 7) for k in range(j + 1, 7)
]
MASK = (1 << 64) - 1


def lcg_numbers(count, state=0x0123_4567_89AB_CDEF):
    """`count` numbers in [0, 1) from the LCG of the Rust benchmark (high 53 bits)."""
    out = np.empty(count)
    for i in range(count):
        state = (state * 6364136223846793005 + 1442695040888963407) & MASK
        out[i] = (state >> 11) / float(1 << 53)
    return out


def euler_quaternion(roll, pitch, yaw):
    """nalgebra's `UnitQuaternion::from_euler_angles`: yaw about z, then pitch about y, then
    roll about x (R = Rz Ry Rx), as (w, x, y, z)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    cy, sy = np.cos(yaw / 2), np.sin(yaw / 2)
    return np.column_stack([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


def instances(n):
    u = lcg_numbers(6 * n).reshape(n, 6)
    d = np.pi / 180
    position = np.column_stack([0.2 * u[:, 0] - 0.1, 0.2 * u[:, 1] - 0.1, 0.25 + 0.2 * u[:, 2]])
    q = euler_quaternion(40 * d * (u[:, 3] - 0.5), 40 * d * (u[:, 4] - 0.5),
                         60 * d * (u[:, 5] - 0.5))
    legs = np.array([TRIPLES[i % 20] for i in range(n)])
    all_dirs = legsight.inverse(np.hstack([position, q]))["directions"]
    dirs = np.take_along_axis(all_dirs, (legs - 1)[:, :, None], axis=1)
    return legs, np.ascontiguousarray(dirs)


def cpu_seconds():
    """User + system time of this process (all threads) and of its finished children."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def best_rate(n, repeat, run):
    """(instances per wall second, best wall time, instances per CPU second): best of runs."""
    walls, cpus = [], []
    for _ in range(repeat):
        c0, t0 = cpu_seconds(), time.perf_counter()
        run()
        walls.append(time.perf_counter() - t0)
        cpus.append(cpu_seconds() - c0)
    return n / min(walls), min(walls), n / min(cpus)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cli", help="legsight binary (default: no CLI comparison)")
    p.add_argument("--n", type=int, default=100_000)
    p.add_argument("--repeat", type=int, default=5)
    a = p.parse_args()
    legs, dirs = instances(a.n)
    check = legsight.fk_batch(legs, dirs)
    assert (check["n_real"] >= 1).all(), "every instance holds its own pose"
    rate, best, per_cpu = best_rate(a.n, a.repeat, lambda: legsight.fk_batch(legs, dirs))
    print(f"fk_batch: {a.n} instances in {best * 1e3:.1f} ms: {rate:,.0f} instances/s "
          f"({os.cpu_count()} cores), {per_cpu:,.0f} per CPU second")
    if a.cli:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "batch.jsonl")
            with open(path, "w") as f:
                for i in range(a.n):
                    f.write(json.dumps({"id": i, "legs": legs[i].tolist(),
                                        "directions": dirs[i].tolist()}) + "\n")

            def cli():
                out = subprocess.run([a.cli, "fk", "--batch", path], capture_output=True,
                                     check=True)
                assert out.stdout.count(b"\n") == a.n

            cli_rate, cli_best, cli_cpu = best_rate(a.n, max(1, a.repeat // 2), cli)
        print(f"fk --batch: {a.n} lines in {cli_best * 1e3:.1f} ms: {cli_rate:,.0f} lines/s, "
              f"{cli_cpu:,.0f} per CPU second; fk_batch / fk --batch = {rate / cli_rate:.1f} "
              f"(wall), {per_cpu / cli_cpu:.1f} (CPU)")


if __name__ == "__main__":
    main()
