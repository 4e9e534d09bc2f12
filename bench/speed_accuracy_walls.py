#!/usr/bin/python3
"""Speed against accuracy for water in a box: error against wall time over resolution, kernel and wall treatment.

Usage: /usr/bin/python3 bench/speed_accuracy_walls.py --sph build/sph [--problems poiseuille dam_break]
           [--threads 2] [--out out/speed_accuracy_walls] [--docs docs]

Problems (the shipped scenes, changed only through --set and, for the wall treatment, one pass line):
  poiseuille  scenes/walls/poiseuille_2d.toml from rest to t = 0.5 s with 20, 25, 30, 40 rows across the channel; error: the
              L2 norm of u - u_series over the fluid particles at t = 0.5, relative (Morris et al. 1997, eq. 22).
  dam_break   scenes/water/dam_break_2d.toml to T = t sqrt(2 g / a) = 3 at a/10, a/15, a/20, a/25; error: the mean of
              |Z - Z_MM| / Z_MM over Martin & Moyce's four points with T <= 3 (the front Z from
              tools/dam_break_front.py). This error does not go to zero: the experiment lags (docs/walls.md).
Methods: the kernel (quintic h = dx, the scenes' choice; Wendland C2 h = 1.3 dx) and, for the channel, the wall
treatment (`dummy`: Adami's extrapolated pressure and no-slip velocity; `dynamic`: fixed particles at rest).
Time: the time-stepping loop that `sph run` reports, minus its HDF5 writing; one run per configuration (the
machine's load is in the CSV as the run's CPU time beside its wall time).
Writes OUT/speed_accuracy_walls.csv and OUT/speed_accuracy_walls.png, copied to DOCS.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from shipped_scenes import scene_path  # noqa: E402

A = 0.05715  # the dam-break column width


def poiseuille_exact(y, t, F=1e-4, nu=1e-6, L=1e-3):
    u = F / (2 * nu) * y * (L - y)
    for n in range(200):
        k = 2 * n + 1
        u -= 4 * F * L * L / (nu * math.pi**3 * k**3) * np.sin(k * math.pi * y / L) * math.exp(
            -k * k * math.pi**2 * nu * t / L**2)
    return u


def scene_text(name, dynamic_walls):
    text = open(scene_path(name[:-5] if name.endswith(".toml") else name)).read()
    if dynamic_walls:  # fixed particles at rest instead of Adami's dummy walls
        text = re.sub(r'\[\[passes\]\]\ntype = "wall_pressure"\nslip = "[a-z_]+"\n\n', "", text)
        text = text.replace('generator = "container"\n', 'generator = "container"\nboundary = "dynamic"\n')
    return text


def run(sph, scene_file, sets, out, threads):
    cmd = [sph, "run", scene_file, "--out", out] + sum((["--set", s] for s in sets), [])
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), OMP_WAIT_POLICY=os.environ.get("OMP_WAIT_POLICY", "passive"))
    t0 = time.time()
    c0 = os.times()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    c1 = os.times()
    if r.returncode != 0:
        sys.exit("speed_accuracy_walls: %s failed:\n%s" % (" ".join(cmd), r.stderr[-2000:]))
    m = re.search(r"steps to t = \S+ in (.+?) \((.+?) writing", r.stdout + r.stderr)

    def seconds(s):
        total = 0.0
        for value, unit in re.findall(r"([0-9.]+)\s*(ms|h|m|s)", s):
            total += float(value) * {"ms": 1e-3, "s": 1, "m": 60, "h": 3600}[unit]
        return total

    loop = seconds(m.group(1)) - seconds(m.group(2)) if m else time.time() - t0
    cpu = (c1.children_user + c1.children_system) - (c0.children_user + c0.children_system)
    return loop, cpu, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sph", default=os.path.join(ROOT, "build", "sph"))
    ap.add_argument("--problems", nargs="+", default=["poiseuille", "dam_break"])
    ap.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", "2")))
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "speed_accuracy_walls"))
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    kernels = {"quintic h=dx": ("quintic_spline", 1.0), "wendland_c2 h=1.3dx": ("wendland_c2", 1.3)}
    rows = []
    if "poiseuille" in args.problems:
        for walls in ("dummy", "dynamic"):
            scene = os.path.join(args.out, "poiseuille_%s.toml" % walls)
            open(scene, "w").write(scene_text("poiseuille_2d.toml", walls == "dynamic"))
            for kname, (kernel, hf) in kernels.items():
                for nrows in (20, 25, 30, 40):  # the channel, 0.4 mm long, holds whole cells
                    dx = 1e-3 / nrows
                    out = os.path.join(args.out, "poiseuille_%s_%s_%d" % (walls, kernel, nrows))
                    sets = ["scene.end_time=0.5", "output.interval=0.5", "kernel.type=" + kernel,
                            "particles.0.spacing=%r" % dx, "particles.1.spacing=%r" % dx,
                            "particles.0.smoothing_length_factor=%r" % hf, "particles.1.smoothing_length_factor=%r" % hf]
                    loop, cpu, wall = run(args.sph, scene, sets, out, args.threads)
                    with h5py.File(os.path.join(out, "run.h5"), "r") as f:
                        s = f["snapshots"][sorted(f["snapshots"].keys())[-1]]
                        x, v = s["position"][:], s["velocity"][:]
                        t = float(s.attrs["time"])
                    fluid = (x[:, 1] > 0) & (x[:, 1] < 1e-3)
                    ue = poiseuille_exact(x[fluid, 1], t)
                    err = float(np.sqrt(((v[fluid, 0] - ue) ** 2).sum() / (ue**2).sum()))
                    rows.append({"problem": "poiseuille", "method": "%s, %s walls" % (kname, walls), "resolution": nrows,
                                 "error": err, "loop_s": loop, "cpu_s": cpu, "wall_s": wall})
                    print(json.dumps(rows[-1]), flush=True)
    if "dam_break" in args.problems:
        for kname, (kernel, hf) in kernels.items():
            for n in (10, 15, 20, 25):
                dx = A / n
                cells = math.floor(5.36 * n)
                out = os.path.join(args.out, "dam_break_%s_%d" % (kernel, n))
                sets = ["scene.end_time=%r" % (3.0 / math.sqrt(2 * 9.81 / A)), "output.interval=0.004",
                        "kernel.type=" + kernel, "particles.0.spacing=%r" % dx, "particles.1.spacing=%r" % dx,
                        "particles.1.hi=[%r, %r]" % (cells * dx, 3 * A), "domain.lo=[-0.03, -0.03]",
                        "particles.0.smoothing_length_factor=%r" % hf, "particles.1.smoothing_length_factor=%r" % hf]
                loop, cpu, wall = run(args.sph, scene_path("dam_break_2d"), sets, out, args.threads)
                r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "dam_break_front.py"), out],
                                   capture_output=True, text=True, check=True)
                points = [p for p in json.loads(r.stdout)["points"] if p["T"] <= 3]
                err = float(np.mean([abs(p["error"]) for p in points]))
                rows.append({"problem": "dam_break", "method": kname, "resolution": n, "error": err,
                             "loop_s": loop, "cpu_s": cpu, "wall_s": wall})
                print(json.dumps(rows[-1]), flush=True)
    csv_path = os.path.join(args.out, "speed_accuracy_walls.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    problems = sorted({r["problem"] for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, len(problems), figsize=(5.5 * len(problems), 4.2), squeeze=False)
    titles = {"poiseuille": "Poiseuille from rest (L2 at t = 0.5 s; 20 ... 40 rows)",
              "dam_break": "Dam break front vs Martin & Moyce (T <= 3; a/10 ... a/25)"}
    for ax, problem in zip(axes[0], problems):
        sel = [r for r in rows if r["problem"] == problem]
        for k, method in enumerate(sorted({r["method"] for r in sel})):
            m = sorted((r for r in sel if r["method"] == method), key=lambda r: r["resolution"])
            ax.loglog([r["loop_s"] for r in m], [r["error"] for r in m], "o-", color="C%d" % k, label=method)
            for r in m:
                ax.annotate(str(r["resolution"]), (r["loop_s"], r["error"]), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_xlabel("time-stepping loop [s] (%d threads)" % args.threads)
        ax.set_ylabel("relative error")
        ax.set_title(titles[problem], fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(args.out, "speed_accuracy_walls.png")
    fig.savefig(png, dpi=110)
    if args.docs:
        os.makedirs(args.docs, exist_ok=True)
        for p in (csv_path, png):
            shutil.copy(p, args.docs)


if __name__ == "__main__":
    main()
