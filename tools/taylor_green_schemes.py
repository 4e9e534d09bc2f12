#!/usr/bin/python3
"""The Taylor-Green vortex (Re = 100) with each weakly compressible scheme at 25^2, 50^2 and 100^2: errors against the
exact decay and wall time, as docs/taylor_green_schemes.csv and docs/taylor_green_schemes.png (issue 8's chart).

Usage: /usr/bin/python3 tools/taylor_green_schemes.py [--sph build/sph] [--out /tmp/tg_schemes] [--sizes 25 50 100]
       [--end 2.0] [--threads 2] [--schemes NAME ...] [--plot-only]

Schemes (scene files; the resolution set with --set particles.0.spacing=1/n, and the shifting pass's spacing):
  plain               scenes/water/taylor_green_shifting.toml with particle_shifting's coefficient = 0
  particle_shifting   scenes/water/taylor_green_shifting.toml (delta+-SPH shifting, Sun et al. 2017)
  transport_velocity  scenes/failures/taylor_green_tvf_lattice.toml (Adami et al. 2013)
  tvf_jitter          the same with the lattice jittered by 0.01 dx (breaks the lattice's symmetry)
  tvf_relaxed         the same jittered by 0.2 dx and relaxed before the run (particles.relax, [relaxation])
  tvf_kgc_relaxed     scenes/water/taylor_green_tvf_kgc.toml (relaxed start + the corrected pressure gradient)
  eulerian            scenes/water/taylor_green.toml (Eulerian WCSPH: fixed lattice, convective terms)
Rows of schemes not run this time are kept from the existing docs/taylor_green_schemes.csv (--schemes runs a subset).
Errors at t = 0.5 and t = end (tools/taylor_green_error.py): max_velocity_error = |max|v| - U e^{bt}| / U e^{bt},
l1_velocity_error, kinetic_energy_error. Convergence orders are the slopes of log(error) over log(n) between sizes.
Needs Debian's python3-numpy, python3-h5py, python3-matplotlib.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

SCHEMES = {
    "plain": ("scenes/water/taylor_green_shifting.toml", ["--set", "passes.3.coefficient=0.0"]),
    "particle_shifting": ("scenes/water/taylor_green_shifting.toml", []),
    "transport_velocity": ("scenes/failures/taylor_green_tvf_lattice.toml", []),
    "tvf_jitter": ("scenes/failures/taylor_green_tvf_lattice.toml", ["--set", "particles.0.jitter=0.01"]),
    "tvf_relaxed": ("scenes/failures/taylor_green_tvf_lattice.toml", ["--set", "particles.0.jitter=0.2", "--set", "particles.0.relax=true"]),
    "tvf_kgc_relaxed": ("scenes/water/taylor_green_tvf_kgc.toml", []),
    "eulerian": ("scenes/water/taylor_green.toml", []),
}


def run(args, scheme, n):
    scene, extra = SCHEMES[scheme]
    dx = 1.0 / n
    out = os.path.join(args.out, f"{scheme}_{n}")
    sets = ["--set", f"particles.0.spacing={dx!r}", "--set", f"scene.end_time={args.end!r}",
            "--set", "output.interval=0.5"]
    if "taylor_green_shifting.toml" in scene:
        sets += ["--set", f"passes.3.spacing={dx!r}"]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads), OMP_WAIT_POLICY="PASSIVE")
    t0 = time.time()
    subprocess.run([args.sph, "run", scene, "--out", out, "--quiet"] + sets + extra, check=True, env=env,
                   stdout=subprocess.DEVNULL)
    wall = time.time() - t0
    res = json.loads(subprocess.run([sys.executable, "tools/taylor_green_error.py", out, "--all"], check=True,
                                    capture_output=True, text=True).stdout)
    rows = []
    for r in res:
        if r["time"] in (0.5, args.end):
            rows.append({"scheme": scheme, "n": n, "time": r["time"], "wall_s": round(wall, 2),
                         "max_velocity_error": r["max_velocity_error"], "l1_velocity_error": r["l1_velocity_error"],
                         "kinetic_energy_error": r["kinetic_energy_error"]})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sph", default="build/sph")
    ap.add_argument("--out", default="/tmp/tg_schemes")
    ap.add_argument("--sizes", type=int, nargs="+", default=[25, 50, 100])
    ap.add_argument("--end", type=float, default=2.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--schemes", nargs="+", default=list(SCHEMES))
    ap.add_argument("--plot-only", action="store_true", help="redraw the chart from docs/taylor_green_schemes.csv")
    args = ap.parse_args()
    if args.plot_only:
        args.schemes = []
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = []
    for scheme in args.schemes:
        for n in args.sizes:
            rows += run(args, scheme, n)
            print(json.dumps(rows[-1]), flush=True)
    os.makedirs("docs", exist_ok=True)
    if os.path.exists("docs/taylor_green_schemes.csv"):  # keep the rows of the schemes not run now
        with open("docs/taylor_green_schemes.csv", newline="") as f:
            kept = [r for r in csv.DictReader(f) if r["scheme"] not in args.schemes]
        for r in kept:
            for k in ("n", "time", "wall_s", "max_velocity_error", "l1_velocity_error", "kinetic_energy_error"):
                r[k] = float(r[k]) if k != "n" else int(r[k])
        rows = kept + rows
    schemes = list(dict.fromkeys(r["scheme"] for r in rows))
    with open("docs/taylor_green_schemes.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    for si, scheme in enumerate(schemes):
        color = plt.cm.tab10(si % 10)
        for t, style in ((0.5, "--"), (args.end, "-")):
            sel = [r for r in rows if r["scheme"] == scheme and r["time"] == t]
            n = np.array([r["n"] for r in sel], float)
            for k, key in enumerate(("max_velocity_error", "l1_velocity_error")):
                e = np.array([r[key] for r in sel])
                order = np.polyfit(np.log(n), np.log(e), 1)[0] if len(n) > 1 else float("nan")
                ax[k].loglog(n, e, style, marker="o", color=color, label=f"{scheme}, t = {t:g} (order {-order:.1f})")
            if t == args.end:
                ax[2].loglog([r["wall_s"] for r in sel], [r["max_velocity_error"] for r in sel], marker="o",
                             color=color, label=scheme)
    ax[0].axhline(0.005, color="grey", lw=0.8, ls="--")
    ax[0].axhline(0.02, color="grey", lw=0.8)
    ax[0].set_title("max-velocity error (targets: 0.5 % at t = 0.5, 2 % at t = 2)")
    ax[1].set_title("L1 velocity error / U e^{bt}")
    ax[2].set_title(f"max-velocity error at t = {args.end:g} against wall time (runs of the csv)")
    for a in ax[:2]:
        a.set_xlabel("particles per side n")
    ax[2].set_xlabel("wall time [s]")
    for a in ax:
        a.legend(fontsize=7)
        a.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig("docs/taylor_green_schemes.png", dpi=90)


if __name__ == "__main__":
    main()
