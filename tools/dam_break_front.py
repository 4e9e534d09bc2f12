#!/usr/bin/python3
"""Surge front of a dam-break run against Martin & Moyce (1952).

Usage: /usr/bin/python3 tools/dam_break_front.py OUT_DIR [--a 0.05715] [--column-lo 0.0] [--png FILE]

Reads OUT_DIR/run.h5 (written by `sph run dam_break_2d` or `dam_break_3d`), takes the front as the largest x of the
moving particles plus half a spacing (the fixed wall particles are the ones whose position never changes between the
first and the last snapshot), and writes
OUT_DIR/front.csv (t, T = t sqrt(2 g / a), Z = front / a) and a chart against the experiment (OUT_DIR/front.png, or
--png). Prints the error against each experimental point as JSON on stdout.
"""
import argparse
import csv
import json
import os
import sys

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "..", "shared", "reference", "data", "martin_moyce_1952_pysph_fig3.csv")
G = 9.81


def martin_moyce(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#") and r[0] != "case"]
    out = {}
    for case, T, Z in rows:
        out.setdefault(case, []).append((float(T), float(Z)))
    return {k: np.array(v) for k, v in out.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="the run's output directory (holding run.h5)")
    ap.add_argument("--a", type=float, default=0.05715, help="column width a in metres (default: 2.25 in)")
    ap.add_argument("--column-lo", type=float, default=0.0, help="x of the column's back wall (default 0)")
    ap.add_argument("--png", default=None, help="chart file (default OUT/front.png)")
    ap.add_argument("--data", default=DATA, help="Martin & Moyce CSV (default: ../shared/reference/data/...)")
    args = ap.parse_args()

    with h5py.File(os.path.join(args.out, "run.h5"), "r") as f:
        snaps = f["snapshots"]
        keys = sorted(snaps.keys())
        if len(keys) < 2:
            sys.exit("dam_break_front: %s holds fewer than two snapshots" % args.out)
        x0 = snaps[keys[0]]["position"][:]
        ids0 = snaps[keys[0]]["id"][:]
        x1 = snaps[keys[-1]]["position"][:]
        ids1 = snaps[keys[-1]]["id"][:]
        moved = np.zeros(ids0.max() + 1, bool)
        pos0 = np.zeros((ids0.max() + 1, x0.shape[1]))
        pos0[ids0] = x0
        moved[ids1] = np.any(pos0[ids1] != x1, axis=1)
        h = snaps[keys[0]]["smoothing_length"][:]
        times, fronts = [], []
        for k in keys:
            s = snaps[k]
            ids = s["id"][:]
            fluid = moved[ids]
            x = s["position"][:][fluid, 0]
            times.append(float(s.attrs["time"]))
            fronts.append(x.max())
    # The spacing from the lattice: the smallest distinct x step among the first snapshot's fluid particles.
    xs = np.unique(np.round(pos0[moved, 0], 12))
    dx = float(np.min(np.diff(xs))) if len(xs) > 1 else 0.0
    t = np.array(times)
    T = t * np.sqrt(2 * G / args.a)
    Z = (np.array(fronts) + dx / 2 - args.column_lo) / args.a
    with open(os.path.join(args.out, "front.csv"), "w") as f:
        f.write("t,T,Z\n")
        for a, b, c in zip(t, T, Z):
            f.write("%.9g,%.6g,%.6g\n" % (a, b, c))
    mm = martin_moyce(args.data)
    report = []
    for Tm, Zm in mm["a=2.25in"]:
        if Tm > T[-1]:
            break
        Zs = float(np.interp(Tm, T, Z))
        report.append({"T": Tm, "Z_experiment": Zm, "Z_sph": round(Zs, 4), "error": round((Zs - Zm) / Zm, 4)})
    json.dump({"dx": dx, "points": report}, sys.stdout, indent=1)
    print()

    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(T, Z, "-", color="C0", label="sph (a/%d)" % round(args.a / dx) if dx > 0 else "sph")
    for case, marker in (("a=2.25in", "o"), ("a=1.125in", "s")):
        if case in mm:
            d = mm[case]
            ax.plot(d[:, 0], d[:, 1], marker, mfc="none", color="k" if marker == "o" else "0.5",
                    label="Martin & Moyce 1952, " + case.replace("a=", "a = ").replace("in", " in"))
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = surge front / a")
    ax.set_xlim(0, max(T[-1], 1))
    ax.set_ylim(1, max(Z.max(), 2) * 1.05)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Dam break: surge front")
    fig.tight_layout()
    fig.savefig(args.png or os.path.join(args.out, "front.png"), dpi=110)


if __name__ == "__main__":
    main()
