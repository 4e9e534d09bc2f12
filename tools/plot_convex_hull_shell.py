#!/usr/bin/python3
"""The convex-hull shell of every particle of a 2-D run (the `convex_hull_shell` pass): particles coloured by their
shell size, the ones the shell does not surround (a free surface, a corner) ringed, and a histogram of the sizes.

Usage: /usr/bin/python3 tools/plot_convex_hull_shell.py OUT_DIR_OR_RUN_H5 [--output FILE.png]

Reads the last snapshot's `shell_count` and `surrounded` fields and prints the mean shell size of the surrounded
particles left and right of x = 1.1 (the nnps_convex_hull scene's random cloud and its lattice). Needs Debian's python3-numpy, python3-matplotlib and python3-h5py (tools/setup.sh).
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
    sys.exit(f"plot_convex_hull_shell: {e}; run with /usr/bin/python3 after tools/setup.sh")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="output directory of `sph run`, or its .h5 file")
    ap.add_argument("--output", help="PNG to write (default: RUN_DIR/convex_hull_shell.png)")
    a = ap.parse_args()
    path = os.path.join(a.run, "run.h5") if os.path.isdir(a.run) else a.run
    if not os.path.exists(path):
        sys.exit(f"plot_convex_hull_shell: no such file {path}")
    out = a.output or os.path.join(os.path.dirname(path) or ".", "convex_hull_shell.png")
    with h5py.File(path, "r") as f:
        if f.attrs.get("dimension") != 2:
            sys.exit(f"plot_convex_hull_shell: {path} is a {f.attrs.get('dimension')}-D run; this plots 2-D runs")
        snaps = f["snapshots"]
        snap = snaps[sorted(snaps.keys())[-1]]
        for key in ("shell_count", "surrounded"):
            if key not in snap:
                sys.exit(f"plot_convex_hull_shell: {path} has no field {key} (run a scene with a convex_hull_shell pass)")
        x = snap["position"][()]
        count = snap["shell_count"][()]
        surrounded = snap["surrounded"][()] > 0.5
    fig, (ax, hist) = plt.subplots(1, 2, figsize=(13, 5), gridspec_kw={"width_ratios": [2.2, 1]})
    sc = ax.scatter(x[:, 0], x[:, 1], c=count, s=6, cmap="viridis", vmin=2, vmax=10)
    ax.scatter(x[~surrounded, 0], x[~surrounded, 1], s=28, facecolors="none", edgecolors="tab:red", lw=0.7,
               label="not surrounded (free surface)")
    ax.set_aspect("equal")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.06), fontsize=8)
    fig.colorbar(sc, ax=ax, label="shell size")
    left = x[:, 0] < 1.1
    print(f"plot_convex_hull_shell: {len(count)} particles, {int((~surrounded).sum())} not surrounded")
    for name, part in (("x < 1.1", left), ("x > 1.1", ~left)):
        inner = part & surrounded
        if inner.any():
            print(f"  {name}: {int(part.sum())} particles, mean shell of the surrounded {count[inner].mean():.3f}, "
                  f"{int((part & ~surrounded).sum())} not surrounded")
            hist.hist(count[inner], bins=np.arange(1.5, 16.5, 1.0), alpha=0.6, label=f"{name} (surrounded)")
    hist.set_xlabel("shell size")
    hist.set_ylabel("particles")
    hist.legend(fontsize=8)
    fig.suptitle("Convex-hull shells: inverse-square mapping and the hull of the mapped neighbours")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    print(f"plot_convex_hull_shell: wrote {out}")


if __name__ == "__main__":
    main()
