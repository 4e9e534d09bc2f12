#!/usr/bin/python3
"""The colliding rubber rings (scenes/lecture/rubber_rings.toml and scenes/failures/rubber_rings_plain.toml): the
particles of each run at a few times, one row per run, and the smallest pair distance of each snapshot.

Usage: /usr/bin/python3 tools/plot_rubber_rings.py OUT_DIR [OUT_DIR ...] [--times T ...] [--output FILE.png]

Reads each run's run.h5 (`sph run rubber_rings`, `sph run rubber_rings_plain`); the times default to the start, the
contact, the rebound and the end (0, 1e-4, 2.4e-4, 4e-4), each drawn from the nearest snapshot. Prints, for each
run, the smallest pair distance over its snapshots in units of the initial one (without artificial stress the
rings' particles pair up: a few hundredths) and the left ring's mean x velocity at the end. Needs Debian's
python3-numpy, python3-matplotlib and python3-h5py (tools/setup.sh installs them).
"""
import argparse
import os
import sys

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the pyenv python3 first on PATH has no numpy
    sys.exit(f"plot_rubber_rings: {e}; run with /usr/bin/python3 after tools/setup.sh")


def min_distance(x):
    d2 = ((x[:, None, :] - x[None, :, :]) ** 2).sum(axis=2)
    np.fill_diagonal(d2, np.inf)
    return float(np.sqrt(d2.min()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="output directories of `sph run` (or their .h5 files)")
    ap.add_argument("--times", nargs="+", type=float, default=[0.0, 1e-4, 2.4e-4, 4e-4], help="times to draw")
    ap.add_argument("--output", help="PNG to write (default: the first run's directory/rubber_rings.png)")
    a = ap.parse_args()
    paths = [os.path.join(r, "run.h5") if os.path.isdir(r) else r for r in a.runs]
    for p in paths:
        if not os.path.exists(p):
            sys.exit(f"plot_rubber_rings: no such file {p}")
    out = a.output or os.path.join(os.path.dirname(paths[0]) or ".", "rubber_rings.png")
    fig, axes = plt.subplots(len(paths), len(a.times), figsize=(3.2 * len(a.times), 2.6 * len(paths)), squeeze=False)
    for row, path in zip(axes, paths):
        with h5py.File(path, "r") as f:
            scene = f.attrs.get("scene", os.path.basename(os.path.dirname(path)))
            snaps = [f["snapshots"][k] for k in sorted(f["snapshots"].keys())]
            times = np.array([float(s.attrs["time"]) for s in snaps])
            first = snaps[0]["position"][()]
            dp = min_distance(first)
            worst = min(min_distance(s["position"][()]) for s in snaps) / dp
            ids = snaps[-1]["id"][()]
            left = ids < len(ids) // 2  # the first block's ids: the left ring
            u = snaps[-1]["velocity"][()][:, 0]
            print(f"plot_rubber_rings: {scene}: smallest pair distance {worst:.3f} dp over {len(snaps)} snapshots; "
                  f"left ring's mean x velocity at t = {times[-1]:.3g}: {u[left].mean():.1f}")
            for ax, t in zip(row, a.times):
                s = snaps[int(np.argmin(np.abs(times - t)))]
                x = s["position"][()]
                sid = s["id"][()]
                ax.scatter(x[:, 0], x[:, 1], s=1.5, c=np.where(sid < len(sid) // 2, "tab:blue", "tab:orange"))
                ax.set_aspect("equal")
                ax.set_xlim(-0.12, 0.12)
                ax.set_ylim(-0.07, 0.07)
                ax.set_xticks([])
                ax.set_yticks([])
                ax.set_title(f"{scene}, t = {float(s.attrs['time']):.2e}", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_rubber_rings: wrote {out}")


if __name__ == "__main__":
    main()
