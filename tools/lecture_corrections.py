#!/usr/bin/python3
"""The lecture's consistency corrections side by side: plain SPH, CSPM, the kernel-gradient correction, Johnson &
Beissel's normalised derivatives, Krongauz & Belytschko's pseudo-derivatives and the moment method (RKPM) and MLSPH
of order 1 and 2 on one smooth field with free edges, error against cost.

Usage: /usr/bin/python3 tools/lecture_corrections.py [--sph build/sph] [--out out/lecture_corrections]
                                                      [--figures DIR] [--repeats N] [--check]

Runs the scene corrections_compared (scenes/lecture/) once per form (`--set passes.0.form=...`, `passes.0.order=2`)
and spacing (`--set particles.0.spacing=...`: 20, 40 and 80 particles across the unit square); the table keeps each
row's command. The errors are those of the first snapshot (t = 0, where the exact field is the velocity perturbation
v_x = sin(2 pi (x + y)) / sqrt(2) at the particles) in `field_estimate` and `field_gradient`: the largest over every
particle (a free edge or corner) and over the interior (particles more than the kernel support 2h from every edge),
relative to the amplitudes 1/sqrt(2) and 2 pi. The cost is the wall time per evaluation (a step: the neighbour
search, the pass, the drift) from runs of 10 steps and of 200 (80 per side) to 3,200 (20 per side) steps, each
writing its first and last state, so that set-up and output cancel; the least of --repeats tries, on one thread
(OMP_NUM_THREADS=1). Writes DIR/lecture_corrections.png and DIR/lecture_corrections.csv (DIR = --figures, default
the --out directory). Needs Debian's python3-numpy, python3-matplotlib and python3-h5py (tools/setup.sh). `--check`
runs nothing: it builds every variant with `sph info --build` (the ctest `lecture_corrections_variants`).
"""
import argparse
import csv
import os
import re
import subprocess
import sys
import time

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:  # the pyenv python3 first on PATH has no numpy
    sys.exit(f"lecture_corrections: {e}; run with /usr/bin/python3 after tools/setup.sh")

SCENE = "corrections_compared"
FORMS = [  # (label, --set overrides)
    ("plain SPH", ["passes.0.form=sph"]),
    ("CSPM", ["passes.0.form=cspm"]),
    ("kernel-gradient correction", ["passes.0.form=kernel"]),
    ("Johnson-Beissel", ["passes.0.form=johnson_beissel"]),
    ("Krongauz-Belytschko", ["passes.0.form=krongauz_belytschko"]),
    ("moment k = 1", []),
    ("moment k = 2", ["passes.0.order=2"]),
    ("MLSPH k = 1", ["passes.0.form=mls"]),
    ("MLSPH k = 2", ["passes.0.form=mls", "passes.0.order=2"]),
]
PER_SIDE = (20, 40, 80)  # particles across the unit square
H_FACTOR = 1.7  # the scene's smoothing_length_factor; the kernel support is 2h
SHORT = 1e-8  # end time: 10 steps of 1e-9


def long_end(n):
    """The timing run's end time: 200 steps at 80 per side, as many particle-steps at fewer (3,200 at 20)."""
    return (10 + 190 * (80 / n) ** 2) * 1e-9
MARKERS = ("o", "s", "^", "<", ">", "D", "v", "P", "X")


def run(sph, sets, out, end_time):
    """Runs the scene; returns the command, its wall time and the pass evaluations of its summary."""
    cmd = [sph, "run", SCENE, "--out", out, "--force", "--set", f"scene.end_time={end_time}"]
    for s in sets:
        cmd += ["--set", s]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"})
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"lecture_corrections: `{' '.join(cmd)}` failed ({done.returncode}):\n{done.stderr.strip()}")
    evaluations = re.search(r"pairs, ([0-9.]+) evaluations", done.stderr)
    if not evaluations:
        sys.exit(f"lecture_corrections: no evaluation count in the summary of `{' '.join(cmd)}`")
    return cmd, seconds, float(evaluations.group(1))


def errors(run_h5, spacing):
    """The largest relative errors of the first snapshot's estimate and gradient: everywhere and in the interior."""
    with h5py.File(run_h5, "r") as f:
        snaps = f["snapshots"]
        snap = snaps[sorted(snaps.keys())[0]]
        x = snap["position"][()]
        v = snap["velocity"][()][:, 0]
        value = snap["field_estimate"][()]
        grad = snap["field_gradient"][()]
    phase = 2 * np.pi * (x[:, 0] + x[:, 1])
    exact = np.sin(phase) / np.sqrt(2)
    if np.max(np.abs(v - exact)) > 1e-12:
        sys.exit(f"lecture_corrections: {run_h5}: the velocity is not the scene's sin(2 pi (x + y)) / sqrt(2)")
    exact_grad = np.sqrt(2) * np.pi * np.cos(phase)  # d/dx = d/dy
    ev = np.abs(value - exact) * np.sqrt(2)
    eg = np.max(np.abs(grad - exact_grad[:, None]), axis=1) / (2 * np.pi)
    support = 2 * H_FACTOR * spacing
    inner = np.all((x > support) & (x < 1 - support), axis=1)
    return float(ev.max()), float(eg.max()), float(ev[inner].max()), float(eg[inner].max())


def check(sph):
    failed = 0
    for label, sets in FORMS:
        for n in PER_SIDE:
            cmd = [sph, "info", SCENE, "--build", "--set", f"particles.0.spacing={1 / n}"]
            cmd += [a for s in sets for a in ("--set", s)]
            done = subprocess.run(cmd, capture_output=True, text=True)
            if done.returncode != 0:
                failed += 1
                print(f"FAIL: {label}: `{' '.join(cmd)}` exit {done.returncode}: {done.stderr.strip()}")
    print(f"lecture_corrections --check: {len(FORMS) * len(PER_SIDE)} variants built, {failed} failed")
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sph", default="build/sph", help="the sph binary (default build/sph)")
    ap.add_argument("--out", default="out/lecture_corrections", help="where the runs go")
    ap.add_argument("--figures", help="where the figure and table go (default: --out)")
    ap.add_argument("--repeats", type=int, default=3, help="timing tries per run, the least kept (default 3)")
    ap.add_argument("--check", action="store_true", help="only build every variant (sph info --build)")
    a = ap.parse_args()
    if not os.access(a.sph, os.X_OK):
        sys.exit(f"lecture_corrections: no sph binary at {a.sph} (build it, or pass --sph PATH)")
    if a.check:
        return check(a.sph)
    figures = a.figures or a.out
    os.makedirs(figures, exist_ok=True)
    table = []
    for label, sets in FORMS:
        for n in PER_SIDE:
            spacing = 1 / n
            out = os.path.join(a.out, f"form_{len(table) // len(PER_SIDE)}_n{n}")
            variant = sets + [f"particles.0.spacing={spacing}"]
            cmd, _, _ = run(a.sph, variant, out, SHORT)
            e = errors(os.path.join(out, "run.h5"), spacing)
            brief = min(run(a.sph, variant, out, SHORT)[1:] for _ in range(a.repeats))
            longer = min(run(a.sph, variant, out, long_end(n))[1:] for _ in range(a.repeats))
            ms = 1e3 * (longer[0] - brief[0]) / (longer[1] - brief[1])
            g3 = [float(f"{v:.3g}") for v in e]  # three significant digits
            table.append({"form": label, "per_side": n, "particles": n * n, "ms_per_evaluation": float(f"{ms:.3g}"),
                          "value_error": g3[0], "gradient_error": g3[1], "value_error_interior": g3[2],
                          "gradient_error_interior": g3[3],
                          "command": " ".join(["sph", "run", SCENE] + [f"--set {s}" for s in variant])})
            print(f"  {label:28s} {n:3d}^2 {ms:8.3f} ms/eval  value {e[0]:.2e} ({e[2]:.2e} inside)"
                  f"  gradient {e[1]:.2e} ({e[3]:.2e} inside)", flush=True)
    fig, axes = plt.subplots(1, 2, figsize=(15, 5.5))
    for k, (label, _) in enumerate(FORMS):
        rows = [r for r in table if r["form"] == label]
        cost = [r["ms_per_evaluation"] for r in rows]
        for ax, key in zip(axes, ("value_error", "gradient_error")):
            line, = ax.loglog(cost, [r[key] for r in rows], marker=MARKERS[k], label=f"{label} (every particle)")
            ax.loglog(cost, [r[key + "_interior"] for r in rows], marker=MARKERS[k], ls=":", color=line.get_color(),
                      alpha=0.6, label=f"{label} (interior)")
    for ax, what in zip(axes, ("value", "gradient")):
        ax.set_xlabel("wall time per evaluation [ms] (one thread; 20, 40, 80 particles per side)")
        ax.set_ylabel(f"largest relative error of the {what}")
        ax.grid(alpha=0.3, which="both")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="center right")
    fig.suptitle("v_x = sin(2 pi (x + y)) / sqrt(2) on a jittered unit square with free edges (h = 1.7 dx)")
    fig.tight_layout(rect=(0, 0, 0.79, 1))
    png = os.path.join(figures, "lecture_corrections.png")
    fig.savefig(png, dpi=100)
    plt.close(fig)
    with open(os.path.join(figures, "lecture_corrections.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    print(f"wrote {png} and lecture_corrections.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
