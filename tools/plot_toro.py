#!/usr/bin/python3
"""Toro's tests 2-5 (scenes/toro_*.toml) against the exact Riemann solution: density, velocity, pressure.

Usage: /usr/bin/python3 tools/plot_toro.py [--sph BUILD/sph] [--out DIR] [--output docs/toro_tests.png]

Runs each scene with `sph run` (one thread) into DIR/<scene> unless its run.h5 is there already, then plots the
last snapshot of each against the `exact` group `sph run` writes for a scene with [verification].riemann, and
prints the mean |q - q_exact| over -0.4 < x < 0.4 and the smallest density and pressure of each run. Needs
Debian's python3-numpy, python3-matplotlib and python3-h5py (tools/setup.sh installs them).
"""
import argparse
import os
import subprocess
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the pyenv python3 first on PATH has no numpy
    sys.exit(f"plot_toro: {e}; run with /usr/bin/python3 after tools/setup.sh")

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
from shipped_scenes import scene_path  # noqa: E402 (this directory)

SCENES = [("toro_123", "test 2: 123 problem"), ("toro_blast_left", "test 3: left blast wave"),
          ("toro_blast_right", "test 4: right blast wave"), ("toro_colliding", "test 5: colliding shocks")]
FIELDS = [("density", r"$\rho$"), ("velocity", "$u$"), ("pressure", "$p$")]


def last_snapshot(path):
    with h5py.File(path, "r") as f:
        snap = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
        x = snap["position"][:, 0]
        data = {k: snap[k][()] for k, _ in FIELDS}
        data["velocity"] = data["velocity"][:, 0]
        exact = {k: snap["exact"][k][()] for k in snap["exact"]}
        return float(snap.attrs["time"]), x, data, exact


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sph", default=os.path.join(ROOT, "build", "sph"), help="the sph command")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "toro"), help="directory of the runs")
    ap.add_argument("--output", default=os.path.join(ROOT, "docs", "toro_tests.png"), help="PNG to write")
    a = ap.parse_args()
    fig, axes = plt.subplots(len(FIELDS), len(SCENES), figsize=(15, 9))
    for col, (scene, title) in enumerate(SCENES):
        run = os.path.join(a.out, scene)
        h5 = os.path.join(run, "run.h5")
        if not os.path.exists(h5):
            env = dict(os.environ, OMP_NUM_THREADS="1")
            subprocess.run([a.sph, "run", scene_path(scene), "--out", run, "-q"],
                           check=True, env=env)
        t, x, data, exact = last_snapshot(h5)
        order = np.argsort(x)
        window = (x > -0.4) & (x < 0.4)  # the walls' fixed particles lie beyond +-0.5
        errors = []
        for row, (key, label) in enumerate(FIELDS):
            ax = axes[row][col]
            ax.plot(exact["x"], exact[key], "k-", lw=1.2, label="exact")
            ax.plot(x[order], data[key][order], "o", ms=2.0, mfc="none", color="tab:blue", label="SPH")
            ax.set_xlim(-0.5, 0.5)
            ax.grid(alpha=0.3)
            if key == "pressure" and scene != "toro_123":
                ax.set_yscale("log")
            if col == 0:
                ax.set_ylabel(label)
            if row == 0:
                ax.set_title(f"{title}, t = {t:g}")
            if row == len(FIELDS) - 1:
                ax.set_xlabel("x")
            ref = np.interp(x[window], exact["x"], exact[key])
            errors.append(np.mean(np.abs(data[key][window] - ref)))
        axes[0][0].legend(loc="best", fontsize=8)
        print(f"{scene}: {len(x)} particles, mean |rho, u, p - exact| over -0.4 < x < 0.4 "
              f"= {errors[0]:.3e}, {errors[1]:.3e}, {errors[2]:.3e}; min rho {data['density'].min():.3e}, "
              f"min p {data['pressure'].min():.3e}")
    fig.suptitle("Toro's tests 2-5: grad-h SPH with the Morris & Monaghan switch (dx = 1/400) against the exact "
                 "Riemann solution")
    fig.tight_layout()
    os.makedirs(os.path.dirname(a.output) or ".", exist_ok=True)
    fig.savefig(a.output, dpi=110)
    print(f"wrote {a.output}")


if __name__ == "__main__":
    main()
