#!/usr/bin/python3
"""Centreline velocities of a lid-driven cavity run against Ghia, Ghia & Shin (1982).

Usage: /usr/bin/python3 tools/cavity_ghia.py OUT_DIR [OUT_DIR ...] [--re 100] [--time T] [--average-from T0]
       [--png FILE] [--label NAME ...]

Reads OUT_DIR/run.h5 (written by `sph run cavity_re100` or `cavity_re1000`; the cavity is the unit square, lid speed
U = 1) and interpolates the velocity to Ghia's points, u along x = 0.5 and v along y = 0.5, by the Shepard-normalised
SPH interpolation with the run's kernel and smoothing length,
    u(x) = sum_j u_j W(x - x_j, h_j) / sum_j W(x - x_j, h_j),
over the fluid particles and the wall particles, the walls carrying their no-slip ghost velocity `viscous_velocity`
(2 u_w - v~, Adami et al. 2012) so that a point beside a wall is not averaged one-sidedly (the particles all have
the same volume dx^d: the weights V_j cancel). The L2 error is
    sqrt(mean over the interior Ghia points of (u_sph - u_ghia)^2) / U,
the 15 + 15 points inside the cavity (the points on the walls are the boundary condition, not a result). Prints
JSON (per line and both together) for the snapshot nearest --time (default the last), or for the profiles averaged
over the snapshots from --average-from on, and, with --png, plots the runs' centreline profiles against the table.
"""
import argparse
import csv
import json
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "docs", "cavity_ghia_1982.csv")
U_LID = 1.0


def ghia(path, re):
    """{'u': (coord, value), 'v': (coord, value)} for Re = 100 or 1000 from the CSV."""
    col = {100: "re100", 1000: "re1000"}[re]
    rows = [r for r in csv.DictReader(line for line in open(path) if not line.startswith("#"))]
    out = {}
    for line in ("u", "v"):
        sel = [r for r in rows if r["line"] == line]
        out[line] = (np.array([float(r["coord"]) for r in sel]), np.array([float(r[col]) for r in sel]))
    return out


def kernel_shape(name):
    """(f(q), support kappa) of the kernel's shape, q = r / h; the normalisation cancels in the Shepard sum."""
    if name == "quintic_spline":
        def f(q):
            a, b, c = np.clip(3 - q, 0, None), np.clip(2 - q, 0, None), np.clip(1 - q, 0, None)
            return a**5 - 6 * b**5 + 15 * c**5
        return f, 3.0
    if name == "cubic_spline":
        def f(q):
            a, b = np.clip(2 - q, 0, None), np.clip(1 - q, 0, None)
            return a**3 - 4 * b**3
        return f, 2.0
    if name == "wendland_c2":
        def f(q):
            t = np.clip(1 - q / 2, 0, None)
            return t**4 * (1 + 2 * q)
        return f, 2.0
    sys.exit("cavity_ghia: kernel %r not supported (quintic_spline, cubic_spline, wendland_c2)" % name)


def snapshot_times(path):
    with h5py.File(path, "r") as f:
        return sorted(float(s.attrs["time"]) for s in f["snapshots"].values())


def read_snapshot(path, time):
    with h5py.File(path, "r") as f:
        kernel = f.attrs["kernel"]
        kernel = kernel.decode() if isinstance(kernel, bytes) else str(kernel)
        snaps = f["snapshots"]
        keys = sorted(snaps.keys())
        times = np.array([snaps[k].attrs["time"] for k in keys])
        k = keys[-1] if time is None else keys[int(np.argmin(np.abs(times - time)))]
        s = snaps[k]
        x = s["position"][:]
        v = s["velocity"][:]
        # The wall particles (outside the unit square, where the wall guard keeps every fluid particle from) carry
        # their no-slip ghost velocity instead of their own.
        wall = np.any((x < 0) | (x > 1), axis=1)
        if "viscous_velocity" in s:
            v[wall] = s["viscous_velocity"][:][wall]
        return dict(t=float(s.attrs["time"]), x=x, v=v, h=s["smoothing_length"][:], kernel=kernel)


def interpolate(snap, points, comp):
    f, kappa = kernel_shape(snap["kernel"])
    out = np.empty(len(points))
    for k, p in enumerate(points):
        r = np.sqrt(((snap["x"] - p) ** 2).sum(axis=1))
        w = f(r / snap["h"]) / snap["h"] ** 2
        w[r >= kappa * snap["h"]] = 0
        out[k] = (w * snap["v"][:, comp]).sum() / w.sum()
    return out


def profiles(snaps, ys, xs):
    """u(0.5, ys) and v(xs, 0.5), averaged over the snapshots."""
    u = np.mean([interpolate(s, np.column_stack([np.full_like(ys, 0.5), ys]), 0) for s in snaps], axis=0)
    v = np.mean([interpolate(s, np.column_stack([xs, np.full_like(xs, 0.5)]), 1) for s in snaps], axis=0)
    return u, v


def compare(snaps, table):
    """Per line: (coords, sph values, ghia values)."""
    yu, u = table["u"]
    xv, v = table["v"]
    us, vs = profiles(snaps, yu, xv)
    return {"u": (yu, us, u), "v": (xv, vs, v)}


def l2(res):
    errs = {}
    both = []
    for line, (c, s, g) in res.items():
        inside = (c > 0) & (c < 1)
        d = (s - g)[inside] / U_LID
        errs[line] = float(np.sqrt(np.mean(d**2)))
        both.append(d)
    d = np.concatenate(both)
    errs["both"] = float(np.sqrt(np.mean(d**2)))
    errs["max"] = float(np.abs(d).max())
    return errs


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="+", help="run output directories (holding run.h5)")
    ap.add_argument("--re", type=int, default=100, choices=[100, 1000], help="Reynolds number of the table (100)")
    ap.add_argument("--time", type=float, default=None, help="snapshot time (default: the last snapshot)")
    ap.add_argument("--average-from", type=float, default=None,
                    help="average the profiles over the snapshots from this time to --time (the steady state's "
                         "pressure noise; tests/verification/cavity_test.cpp averages t = 6 ... 10)")
    ap.add_argument("--label", nargs="*", default=None, help="legend labels, one per run")
    ap.add_argument("--png", default=None, help="write the chart to this file (e.g. docs/cavity_ghia.png)")
    ap.add_argument("--data", default=DATA, help="Ghia table CSV (default docs/cavity_ghia_1982.csv)")
    args = ap.parse_args()
    table = ghia(args.data, args.re)
    labels = args.label or [os.path.basename(os.path.normpath(o)) for o in args.out]
    results = []
    for out, label in zip(args.out, labels):
        path = os.path.join(out, "run.h5")
        last = read_snapshot(path, args.time)
        snaps = [last]
        if args.average_from is not None:
            ts = [t for t in snapshot_times(path) if args.average_from - 1e-9 <= t <= last["t"] + 1e-9]
            snaps = [read_snapshot(path, t) for t in ts]
        res = compare(snaps, table)
        e = l2(res)
        span = "%g" % last["t"] if len(snaps) == 1 else "%g..%g" % (snaps[0]["t"], last["t"])
        print(json.dumps({"run": out, "label": label, "re": args.re, "time": span, "snapshots": len(snaps),
                          "l2_u": round(e["u"], 5), "l2_v": round(e["v"], 5), "l2": round(e["both"], 5),
                          "max_abs": round(e["max"], 5)}))
        results.append((label, span, snaps, e))
    if args.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4.6))
        fine = np.linspace(0, 1, 201)
        for label, span, snaps, e in results:
            uf, vf = profiles(snaps, fine, fine)
            tag = "%s, t = %s: L2 %.2f %%" % (label, span, 100 * e["both"])
            a.plot(uf, fine, "-", label=tag)
            b.plot(fine, vf, "-", label=tag)
        a.plot(table["u"][1], table["u"][0], "ko", mfc="white", label="Ghia et al. 1982")
        b.plot(table["v"][0], table["v"][1], "ko", mfc="white", label="Ghia et al. 1982")
        a.set_xlabel("u (x = 0.5)"), a.set_ylabel("y"), b.set_xlabel("x"), b.set_ylabel("v (y = 0.5)")
        a.set_title("Re = %d: u on the vertical centreline" % args.re)
        b.set_title("v on the horizontal centreline")
        for ax in (a, b):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(args.png, dpi=110)


if __name__ == "__main__":
    main()
