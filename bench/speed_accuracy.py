#!/usr/bin/python3
"""Speed against accuracy: error against wall time over resolution, kernel, density form, integrator and time step.

Usage: /usr/bin/python3 bench/speed_accuracy.py --sph build/sph [--problems shock_tube taylor_green]
           [--variants NAME ...] [--levels K ...] [--tgv-levels N ...] [--repeat 3] [--threads 2]
           [--out out/speed_accuracy] [--docs docs] [--replot] [--clean]

Problems
  shock_tube    scenes/lecture/shock_tube_liu.toml (Liu & Liu 2003) at level k: spacings, particle mass, h and the fixed
                dt divided by k, so the moving particles number 400 k and the CFL number stays fixed; levels
                k = 0.5, 1, 2, ..., 64 give 200 ... 25 600 particles. Each closed end is a layer of fixed boundary
                particles 2 kappa h thick (kappa h: the kernel's support radius), so the wall particles that
                touch the gas have a full kernel themselves, whatever the kernel. Error: mean over the particles
                in -0.4 < x < 0.4 at t = 0.2 of |q - q_exact| for q = rho, u, p, e, with the exact Riemann
                solution evaluated at each particle's position (riemann_exact, checked against the file's `exact`
                group, which is sampled at 2000 points only: too coarse beside 25 600 particles). With leap_frog
                the snapshot's u and e are the half-step values the scheme carries (docs/running.md, Output files).
  sod           the issue's standard Sod tube, (1, 0, 1) | (0.125, 0, 0.1), gamma 1.4, in the gas-dynamics schemes
                (docs/gas_dynamics.md): scenes/gas/sod_gradh.toml (grad-h + Morris & Monaghan switch, the
                baseline), the Cullen & Dehnen switch, the conductivity, scenes/gas/sod_pressure_energy.toml and
                scenes/gas/sod_godunov.toml (second and first order), at 8n + n equal-mass particles, n = 80, 160, 320
                (--sod-levels; 720 ... 2880), six wall layers beyond each end; adaptive step, CFL 0.3. Error as for
                the shock tube, over -0.4 < x < 0.4 at t = 0.2. Not in the default --problems: --problems sod.
  taylor_green  scenes/water/taylor_green_shifting.toml (2-D periodic unit square, Re = 100) on n x n lattices, n = 25, 50, 100;
                every kernel at the scene's support radius in units of dx; errors from tools/taylor_green_error.py
                (kinetic-energy decay and mean |v - v_exact| / (U e^{bt}) at t = 1).

Variants vary one factor at a time from the problem's baseline (SHOCK_VARIANTS, TGV_VARIANTS; EXTRA_VARIANTS are
picked by name with --variants). Time: the time-stepping loop that `sph run` reports in its summary, minus the HDF5
writing it reports (process start-up, scene set-up and writing excluded; the process wall and CPU times are in the
CSV too): the median of --repeat runs (--repeat-cheap for runs under CHEAP_S), run one pass over all
configurations after the other so that a burst of load from other processes lands on one run of many
configurations. Every run gets --threads threads (default OMP_NUM_THREADS, else 2) and OMP_WAIT_POLICY=passive
unless set (see main); the CSV records both and the share of the CPUs other processes used during the runs
(others_load_median). --clean times only runs during which the rest of the machine stayed nearly idle. The errors
do not depend on the repeat (the runs are deterministic).

Writes to OUT and copies to DOCS: speed_accuracy.csv (one row per configuration), speed_accuracy_orders.csv
(convergence order p per method and error, error ~ dx^p, least squares over N >= --fit-from for the shock tube,
over all n for the vortex), speed_accuracy_best.csv (the fastest run reaching each error level), and the charts
speed_accuracy.png (shock tube) and speed_accuracy_tgv.png (Taylor-Green): error against time, log-log, one line
per method, the Pareto front over all runs marked. Rows of a problem not run this time are kept, so the problems
can be run one at a time. --replot redraws from OUT's CSV. Needs Debian's python3-numpy, python3-matplotlib and
python3-h5py.
"""
import argparse
import csv
import json
import math
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

sys.path.insert(0, os.path.join(ROOT, "tools"))
from shipped_scenes import scene_path  # noqa: E402

try:
    import h5py
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as e:
    sys.exit(f"speed_accuracy: {e}; run with /usr/bin/python3 after tools/setup.sh")

KAPPA = {"cubic_spline": 2, "wendland_c2": 2, "wendland_c4": 2, "wendland_c6": 2, "quintic_spline": 3,
         "gaussian": 3}  # support radius / h (kernels/*.hpp)

# The baseline of each problem: the shock tube's as scenes/lecture/shock_tube_liu.toml has it; the Taylor-Green vortex's
# as scenes/water/taylor_green_shifting.toml has it (read from the file in main()).
BASELINE = {"shock_tube": {"kernel": "cubic_spline", "density": "summation_density", "integrator": "leap_frog",
                           "dt": "fixed"},
            "sod": {"kernel": "cubic_spline", "density": "gradh_density", "integrator": "velocity_verlet",
                    "dt": "adaptive"}}

# name, factor varied, changes from the baseline; the baseline is listed once, the others differ in one factor.
SHOCK_VARIANTS = [
    ("baseline", "baseline", {}),
    ("wendland_c2", "kernel", {"kernel": "wendland_c2"}),
    ("quintic_spline", "kernel", {"kernel": "quintic_spline"}),
    ("continuity_density", "density", {"density": "continuity_density"}),
    ("normalised_density", "density", {"density": "normalised_density"}),
    ("velocity_verlet", "integrator", {"integrator": "velocity_verlet"}),
    ("predictor_corrector", "integrator", {"integrator": "predictor_corrector"}),
    ("rk4", "integrator", {"integrator": "rk4"}),
    ("adaptive_cfl", "dt", {"dt": "adaptive"}),
    ("adaptive_cfl_0.6", "dt", {"dt": "adaptive", "cfl": 0.6}),
]
# Taylor-Green: the kernels at the baseline's support radius (3 dx: h = 1.5 dx for the kernels of support 2h).
TGV_VARIANTS = [
    ("baseline", "baseline", {}),
    ("wendland_c2", "kernel", {"kernel": "wendland_c2"}),
    ("cubic_spline", "kernel", {"kernel": "cubic_spline"}),
]
# Not in the default sweep (--variants picks them): the Gaussian gives the quintic spline's errors at its cost.
EXTRA_VARIANTS = [
    ("gaussian", "kernel", {"kernel": "gaussian"}),
    ("wendland_c4", "kernel", {"kernel": "wendland_c4"}),
    ("continuity_density", "density", {"density": "continuity_density"}),
    ("leap_frog", "integrator", {"integrator": "leap_frog"}),
]
# Sod in the gas-dynamics schemes: a scene and --set overrides of it (passes.2 is the switch, passes.3 gas_force).
SOD_VARIANTS = [
    ("baseline", "baseline", {}),
    ("cullen_dehnen", "switch", {"sets": ["passes.2.form=cullen_dehnen"]}),
    ("conductivity", "conductivity", {"sets": ["passes.3.conductivity=1.0"]}),
    ("pressure_energy", "formulation", {"scene": "sod_pressure_energy"}),
    ("godunov", "scheme", {"scene": "sod_godunov"}),
    ("godunov_first_order", "scheme", {"scene": "sod_godunov", "sets": ["passes.2.order=1"]}),
]
VARIANTS = {"shock_tube": SHOCK_VARIANTS, "taylor_green": TGV_VARIANTS, "sod": SOD_VARIANTS}
# Variants swept only up to a level, to keep the default sweep within ~20 minutes on 2 cores: normalised density
# alone does not converge (its error stays near 0.17 at every N; see docs/speed_accuracy.md); the adaptive step at
# C_cfl = 0.6 takes the fixed step's steps and gives its errors; RK4 costs 4 evaluations a step (76 s at 25 600
# particles).
# The Taylor-Green kernels other than the baseline's stop at 71 x 71 (100 x 100 costs ~2 min a run under load).
MAX_LEVEL = {("shock_tube", "normalised_density"): 8, ("shock_tube", "adaptive_cfl_0.6"): 16,
             ("shock_tube", "rk4"): 32, ("taylor_green", "wendland_c2"): 71, ("taylor_green", "cubic_spline"): 71}

SHOCK_LEVELS = [0.5, 1, 2, 4, 8, 16, 32, 64]  # 200 ... 25 600 moving particles
SHOCK_WINDOW = (-0.4, 0.4)
ERRORS = {"shock_tube": ["density", "velocity", "pressure", "internal_energy"],
          "sod": ["density", "velocity", "pressure", "internal_energy"],
          "taylor_green": ["kinetic_energy", "velocity"]}
SYMBOL_TEXT = {("shock_tube", "density"): "rho", ("shock_tube", "velocity"): "u", ("shock_tube", "pressure"): "p",
               ("shock_tube", "internal_energy"): "e", ("taylor_green", "kinetic_energy"): "E",
               ("sod", "density"): "rho", ("sod", "velocity"): "u", ("sod", "pressure"): "p",
               ("sod", "internal_energy"): "e",
               ("taylor_green", "velocity"): "v"}
FIT_HIGH = 6400  # the shock tube's orders are also fitted over N >= FIT_HIGH, where the kernels part ways
ERROR_LABEL = {("shock_tube", "density"): r"mean $|\rho - \rho_{exact}|$",
               ("shock_tube", "velocity"): r"mean $|u - u_{exact}|$",
               ("shock_tube", "pressure"): r"mean $|p - p_{exact}|$",
               ("shock_tube", "internal_energy"): r"mean $|e - e_{exact}|$",
               ("sod", "density"): r"mean $|\rho - \rho_{exact}|$", ("sod", "velocity"): r"mean $|u - u_{exact}|$",
               ("sod", "pressure"): r"mean $|p - p_{exact}|$", ("sod", "internal_energy"): r"mean $|e - e_{exact}|$",
               ("taylor_green", "kinetic_energy"): r"$|E(t)/E(0) - e^{2bt}| / e^{2bt}$ (a signed error's size)",
               ("taylor_green", "velocity"): r"mean $|\mathbf{v} - \mathbf{v}_{exact}|\, /\, U e^{bt}$"}


def config(problem, changes):
    c = dict(BASELINE[problem])
    c.update({k: v for k, v in changes.items() if k not in ("scene", "sets")})
    return c


def label(problem, name, changes):
    if not changes and problem == "sod":
        return "baseline: grad-h + Morris & Monaghan switch (scenes/gas/sod_gradh.toml)"
    if not changes:
        b = BASELINE[problem]
        kernel = {"cubic_spline": "cubic", "quintic_spline": "quintic"}.get(b["kernel"], b["kernel"])
        return (f"baseline: {kernel}, {b['density'].split('_')[0]}, {b['integrator'].replace('_', ' ')}, "
                f"{b['dt']} dt")
    return name.replace("_", " ")


# ---- the exact Riemann solution of an ideal gas (Toro 2009, ch. 4), at any x ------------------------------------

def riemann_exact(left, right, gamma, x0, t, x):
    """Density, velocity, pressure, internal energy of the exact solution at positions x (array) and time t."""
    g = gamma
    (rl, ul, pl), (rr, ur, pr) = map(float, left), map(float, right)
    cl, cr = math.sqrt(g * pl / rl), math.sqrt(g * pr / rr)

    def f(p, rk, pk, ck):  # Toro (4.6)-(4.7) and their derivatives
        if p > pk:
            a, b = 2 / ((g + 1) * rk), (g - 1) / (g + 1) * pk
            q = math.sqrt(a / (p + b))
            return (p - pk) * q, q * (1 - (p - pk) / (2 * (b + p)))
        return (2 * ck / (g - 1) * ((p / pk) ** ((g - 1) / (2 * g)) - 1),
                (p / pk) ** (-(g + 1) / (2 * g)) / (rk * ck))

    p = max(1e-8, 0.5 * (pl + pr))
    for _ in range(100):  # Newton on f_L(p) + f_R(p) + u_R - u_L = 0
        fl, dl = f(p, rl, pl, cl)
        fr, dr = f(p, rr, pr, cr)
        step = (fl + fr + ur - ul) / (dl + dr)
        p_new = max(1e-12, p - step)
        if abs(p_new - p) < 1e-15 * (p_new + p):
            p = p_new
            break
        p = p_new
    fl, _ = f(p, rl, pl, cl)
    fr, _ = f(p, rr, pr, cr)
    us = 0.5 * (ul + ur) + 0.5 * (fr - fl)
    s = (np.asarray(x, dtype=float) - x0) / t
    rho, u, pp = np.empty_like(s), np.empty_like(s), np.empty_like(s)

    def side(mask, rk, uk, pk, ck, sign):  # sign = -1: left wave, +1: right wave (Toro 4.5 sampling)
        ss = s[mask]
        r_, u_, p_ = np.full(ss.shape, rk), np.full(ss.shape, uk), np.full(ss.shape, pk)
        if p > pk:  # shock
            rs = rk * ((p / pk + (g - 1) / (g + 1)) / ((g - 1) / (g + 1) * p / pk + 1))
            sk = uk + sign * ck * math.sqrt((g + 1) / (2 * g) * p / pk + (g - 1) / (2 * g))
            star = sign * ss < sign * sk
            r_[star], u_[star], p_[star] = rs, us, p
        else:  # rarefaction
            rs = rk * (p / pk) ** (1 / g)
            cs = ck * (p / pk) ** ((g - 1) / (2 * g))
            head, tail = uk + sign * ck, us + sign * cs
            star = sign * ss < sign * tail
            r_[star], u_[star], p_[star] = rs, us, p
            fan = (sign * ss >= sign * tail) & (sign * ss < sign * head)
            c_fan = 2 / (g + 1) * (ck - sign * (g - 1) / 2 * (uk - ss[fan]))
            r_[fan] = rk * (c_fan / ck) ** (2 / (g - 1))
            u_[fan] = 2 / (g + 1) * (-sign * ck + (g - 1) / 2 * uk + ss[fan])
            p_[fan] = pk * (c_fan / ck) ** (2 * g / (g - 1))
        rho[mask], u[mask], pp[mask] = r_, u_, p_

    side(s <= us, rl, ul, pl, cl, -1)
    side(s > us, rr, ur, pr, cr, +1)
    return {"density": rho, "velocity": u, "pressure": pp, "internal_energy": pp / ((g - 1) * rho)}


# ---- shock tube ------------------------------------------------------------------------------------------------

def shock_tube_sets(k, cfg):
    """--set overrides of scenes/lecture/shock_tube_liu.toml at level k for the configuration cfg."""
    dl, dr, h, m = 0.001875 / k, 0.0075 / k, 0.015 / k, 0.001875 / k
    wall = 2 * KAPPA[cfg["kernel"]] * h  # wall thickness: 2 x the support radius
    nl, nr = round(wall / dl), round(wall / dr)
    sets = [f"time_step.dt={0.005 / k!r}", "output.interval=0", "output.every=0", f"kernel.type={cfg['kernel']}",
            f"integrator.type={cfg['integrator']}", f"passes.0.type={cfg['density']}"]
    cfl = cfg.get("cfl", 0.3)
    if cfg["dt"] == "adaptive":  # the policy's C_cfl (default 0.3; 0.6 takes as many steps as the fixed dt)
        sets += ["time_step.mode=adaptive", f"time_step.cfl={cfl!r}"]
    for i, (spacing, lo, hi) in enumerate([(dl, -0.6, 0.0), (dr, 0.0, 0.6), (dl, -0.6 - nl * dl, -0.6),
                                           (dr, 0.6, 0.6 + nr * dr)]):
        sets += [f"particles.{i}.spacing={spacing!r}", f"particles.{i}.mass={m!r}",
                 f"particles.{i}.smoothing_length={h!r}", f"particles.{i}.lo=[{lo!r}]", f"particles.{i}.hi=[{hi!r}]"]
    return sets, {"N": round(400 * k), "h": h, "dx": dl,
                  "dt": f"adaptive (cfl {cfl})" if cfg["dt"] == "adaptive" else repr(0.005 / k)}


SOD_STATES = ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1))
SOD_LEVELS = [80, 160, 320]  # n: 8n + n moving particles, 720 ... 2880


def sod_sets(n, changes):
    """--set overrides of the sod_*.toml scenes (720 particles, n = 80) for 8n + n particles, walls of 6 layers."""
    dl, dr = 0.5 / (8 * n), 0.5 / n
    sets = ["output.interval=0", "output.every=0"]
    for i, (spacing, lo, hi) in enumerate([(dl, -0.5, 0.0), (dr, 0.0, 0.5), (dl, -0.5 - 6 * dl, -0.5),
                                           (dr, 0.5, 0.5 + 6 * dr)]):
        sets += [f"particles.{i}.spacing={spacing!r}", f"particles.{i}.lo=[{lo!r}]", f"particles.{i}.hi=[{hi!r}]"]
    return sets + changes.get("sets", []), {"N": 9 * n, "h": dl, "dx": dl, "dt": "adaptive (cfl 0.3)"}


def shock_tube_errors(h5, states=((1.0, 0.0, 1.0), (0.25, 0.0, 0.1795))):
    with h5py.File(h5, "r") as f:
        snap = f["snapshots"][sorted(f["snapshots"])[-1]]
        t = float(snap.attrs["time"])
        x = snap["position"][:, 0]
        sph_fields = {"density": snap["density"][()], "velocity": snap["velocity"][:, 0],
                      "pressure": snap["pressure"][()], "internal_energy": snap["internal_energy"][()]}
        file_exact = {k: snap["exact"][k][()] for k in ("x", "density", "velocity", "pressure")}
    # scenes/lecture/shock_tube_liu.toml [verification].riemann (Sod: the sod_*.toml scenes')
    (left, right), gamma, x0 = states, 1.4, 0.0
    check = riemann_exact(left, right, gamma, x0, t, file_exact["x"])
    for key in ("density", "velocity", "pressure"):  # same solution as sph's, but for points on a wave
        bad = np.abs(check[key] - file_exact[key]) > 1e-9 * (1 + np.abs(file_exact[key]))
        if bad.sum() > 4:
            sys.exit(f"speed_accuracy: the exact {key} here differs from {h5}'s exact group at {bad.sum()} points")
    window = (x > SHOCK_WINDOW[0]) & (x < SHOCK_WINDOW[1])
    exact = riemann_exact(left, right, gamma, x0, t, x[window])
    return {key: float(np.mean(np.abs(sph_fields[key][window] - exact[key]))) for key in ERRORS["shock_tube"]}


# ---- runs -------------------------------------------------------------------------------------------------------

def seconds(text):
    """Parse apps/progress.cpp formatDuration: '0.019 s', '12 s', '1m05s', '1h02m'."""
    text = text.strip()
    if m := re.fullmatch(r"([\d.e+-]+) s", text):
        return float(m.group(1))
    if m := re.fullmatch(r"(\d+)m(\d+)s", text):
        return 60 * int(m.group(1)) + int(m.group(2))
    if m := re.fullmatch(r"(\d+)h(\d+)m", text):
        return 3600 * int(m.group(1)) + 60 * int(m.group(2))
    raise ValueError(f"cannot read the duration '{text}'")


SUMMARY = re.compile(r"(\d+) steps to t = \S+ in (.+?) \((.+?) writing \d+ snapshots")
EVALS = re.compile(r"\((\d+) pairs, (\d+) evaluations\)")


def cpu_jiffies():
    """(busy, total) clock ticks of all CPUs since boot (/proc/stat)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    return sum(v) - v[3] - v[4], sum(v)  # idle and iowait are not busy


def wait_for_quiet(limit_s):
    """Waits (at most limit_s) until the other processes leave the CPUs nearly idle; returns the seconds waited."""
    t0 = time.perf_counter()
    while time.perf_counter() - t0 < limit_s:
        b0, n0 = cpu_jiffies()
        time.sleep(0.3)
        b1, n1 = cpu_jiffies()
        if (b1 - b0) / max(1, n1 - n0) < QUIET_BUSY:
            break
    return time.perf_counter() - t0


QUIET_BUSY = 0.15  # busy fraction of all CPUs below which the machine counts as quiet (0.3 of 2 cores)
CLEAN_LOAD = 0.1  # a run is clean when the other processes used less than this fraction of the CPUs during it
TICK = os.sysconf("SC_CLK_TCK")


def run_once(cmd, env, quiet_s=0, previous_clean=True):
    """One run of `sph run`: its time-stepping loop time (summary line, HDF5 writing subtracted), the process's
    wall and CPU time, and the CPU time the other processes of the machine used meanwhile. After a run that was
    not clean, first waits (at most quiet_s) for the machine to become quiet."""
    waited = 0.0 if previous_clean else wait_for_quiet(quiet_s)
    b0, _ = cpu_jiffies()
    c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    process = time.perf_counter() - t0
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    b1, _ = cpu_jiffies()
    if r.returncode != 0:
        sys.exit(f"speed_accuracy: `{' '.join(cmd)}` failed ({r.returncode}):\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    text = r.stdout + r.stderr
    m, e = SUMMARY.search(text), EVALS.search(text)
    if not m or not e:
        sys.exit(f"speed_accuracy: no run summary in the output of `{' '.join(cmd)}`:\n{text[-2000:]}")
    cpu = (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime)
    others = max(0.0, (b1 - b0) / TICK - cpu)
    ncpu = os.cpu_count() or 1
    return {"steps": int(m.group(1)), "loop": seconds(m.group(2)) - seconds(m.group(3)), "process": process,
            "cpu": cpu, "evaluations": int(e.group(2)), "pairs": int(e.group(1)),
            "waited": waited, "others": others / (process * ncpu),
            "clean": others <= max(2.0 / TICK, CLEAN_LOAD * process * ncpu)}


def jobs_of(problem, variants, levels, a):
    jobs = []
    for name, factor, changes in variants:
        cfg = config(problem, changes)
        for level in levels:
            if level > MAX_LEVEL.get((problem, name), math.inf):
                continue
            if problem == "shock_tube":
                sets, info = shock_tube_sets(level, cfg)
                scene = "shock_tube_liu"
            elif problem == "sod":
                sets, info = sod_sets(int(level), changes)
                scene = scene_path(changes.get("scene", "sod_gradh"))
            else:
                sets, info = taylor_green_sets(level, cfg)
                scene = TGV_SCENE
            run_dir = os.path.join(a.out, problem, f"{name}_{level:g}")
            cmd = [a.sph, "run", scene, "--out", run_dir, "--threads", str(a.threads)]
            for s in sets:
                cmd += ["--set", s]
            jobs.append({"problem": problem, "name": name, "factor": factor, "cfg": cfg, "level": level,
                         "info": info, "cmd": cmd, "dir": run_dir, "runs": []})
    return jobs


def sweep(jobs, a, env):
    """Runs every job until it has --repeat clean runs (--repeat-cheap for jobs under CHEAP_S, where a scheduling
    hiccup is large beside a run of milliseconds), in at most 6 more attempts; one pass over all jobs after
    the other, so that a burst of load from other processes lands on one run of many jobs rather than on every run
    of one. A run is clean when the rest of the machine stayed nearly idle during it (CLEAN_LOAD)."""
    if not a.clean:  # --repeat runs each (--repeat-cheap for the cheap ones), whatever the load
        for rep in range(max(a.repeat, a.repeat_cheap)):
            for job in jobs:
                if rep >= a.repeat and (rep >= a.repeat_cheap or min(r["loop"] for r in job["runs"]) > CHEAP_S):
                    continue
                r = run_once(job["cmd"], env)
                job["runs"].append(r)
                print(f"  pass {rep + 1}: {job['problem']} {job['name']} level {job['level']:g}: {r['loop']:.3f} s "
                      f"(the other processes used {r['others']:.0%} of the CPUs)", flush=True)

    def wanted(job):
        if not job["runs"]:
            return a.repeat
        return a.repeat_cheap if min(r["loop"] for r in job["runs"]) <= CHEAP_S else a.repeat

    passes, previous_clean = 0, False
    while a.clean:
        todo = [j for j in jobs if sum(r["clean"] for r in j["runs"]) < wanted(j) and len(j["runs"]) < wanted(j) + 6]
        if not todo:
            break
        passes += 1
        for job in todo:
            r = run_once(job["cmd"], env, a.quiet_wait, previous_clean)
            job["runs"].append(r)
            previous_clean = r["clean"]
            note = "" if r["clean"] else f" (not clean: the other processes used {r['others']:.0%} of the CPUs)"
            print(f"  pass {passes}: {job['problem']} {job['name']} level {job['level']:g}: {r['loop']:.3f} s{note}",
                  flush=True)
    rows = []
    for job in jobs:
        info, cfg = job["info"], job["cfg"]
        clean = [r for r in job["runs"] if r["clean"]]
        runs = clean if a.clean and len(clean) >= min(a.repeat, wanted(job)) else job["runs"]
        if job["problem"] == "shock_tube":
            errors = shock_tube_errors(os.path.join(job["dir"], "run.h5"))
        elif job["problem"] == "sod":
            errors = shock_tube_errors(os.path.join(job["dir"], "run.h5"), SOD_STATES)
        else:
            errors = taylor_green_errors(job["dir"])
        row = {"problem": job["problem"], "variant": job["name"], "factor": job["factor"],
               **{k: cfg[k] for k in BASELINE["shock_tube"]}, "level": f"{job['level']:g}", **info,
               "steps": runs[0]["steps"], "evaluations": runs[0]["evaluations"],
               "pair_interactions": runs[0]["pairs"] * runs[0]["evaluations"],  # work: the final list's pairs
               "time_median_s": statistics.median(r["loop"] for r in runs),
               "time_min_s": min(r["loop"] for r in runs),
               "process_median_s": statistics.median(r["process"] for r in runs),
               "cpu_median_s": statistics.median(r["cpu"] for r in runs),
               "repeats": len(runs), "clean_runs": len(clean), "all_runs": len(job["runs"]), "threads": a.threads,
               "others_load_median": statistics.median(r["others"] for r in runs),
               "omp_wait_policy": env.get("OMP_WAIT_POLICY", ""),
               "quiet_wait_s": round(sum(r["waited"] for r in job["runs"]), 1)}
        row.update({f"err_{k}": v for k, v in errors.items()})
        rows.append(row)
        print(f"{row['problem']:12s} {row['variant']:20s} N={info['N']:6d} steps={row['steps']:5d} "
              f"t={row['time_median_s']:8.3f}s  " + "  ".join(f"{k}={v:.3e}" for k, v in errors.items()),
              flush=True)
    return rows


CHEAP_S = 0.5


# ---- Taylor-Green vortex (scenes/water/taylor_green_shifting.toml) --------------------------------------------------------------

TGV_SCENE = scene_path("taylor_green_shifting")


def taylor_green_scene():
    if not os.path.exists(TGV_SCENE):
        sys.exit(f"speed_accuracy: no {TGV_SCENE}; run with --problems shock_tube")
    with open(TGV_SCENE, "rb") as f:
        return tomllib.load(f)


def taylor_green_baseline():
    sc = taylor_green_scene()
    return {"kernel": sc.get("kernel", {}).get("type", "cubic_spline"), "density": sc["passes"][0]["type"],
            "integrator": sc.get("integrator", {}).get("type", "leap_frog"),
            "dt": sc.get("time_step", {}).get("mode", "fixed")}


def taylor_green_sets(n, cfg):
    """--set overrides of scenes/water/taylor_green_shifting.toml for an n x n lattice and the configuration cfg: h keeps the
    scene's support radius (kappa h) in units of dx whatever the kernel; dt follows from the scene's CFL limit."""
    sc = taylor_green_scene()
    block = sc["particles"][0]
    support = block["smoothing_length_factor"] * KAPPA[sc.get("kernel", {}).get("type", "cubic_spline")]
    factor = support / KAPPA[cfg["kernel"]]
    sets = [f"passes.{i}.spacing={1.0 / n!r}" for i, ps in enumerate(sc["passes"]) if "spacing" in ps]  # shifting
    sets += [f"particles.0.spacing={1.0 / n!r}", f"particles.0.smoothing_length_factor={factor!r}",
            f"kernel.type={cfg['kernel']}", f"integrator.type={cfg['integrator']}", f"passes.0.type={cfg['density']}",
            "output.interval=0", "output.every=0"]
    ts = sc.get("time_step", {})
    dt = f"adaptive (cfl {ts.get('cfl', 0.3)})" if ts.get("mode") == "adaptive" else str(ts.get("dt"))
    return sets, {"N": n * n, "h": factor / n, "dx": 1.0 / n, "dt": dt}


def taylor_green_errors(run_dir):
    """tools/taylor_green_error.py's kinetic-energy decay error and L1 velocity error (relative to U e^{bt})."""
    tool = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tools", "taylor_green_error.py")
    r = subprocess.run([sys.executable, tool, run_dir], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"speed_accuracy: {tool} {run_dir} failed: {r.stderr}")
    e = json.loads(r.stdout)
    return {"kinetic_energy": e["kinetic_energy_error"], "velocity": e["l1_velocity_error"],
            "kinetic_energy_signed": e["kinetic_energy_ratio"] / e["kinetic_energy_exact"] - 1}


# ---- analysis ----------------------------------------------------------------------------------------------------

def convergence_order(rows, key, fit_from, fit_to=math.inf):
    """p in error ~ dx^p: the least-squares slope of log error against log dx over the runs with fit_from <= N <=
    fit_to (in 1-D N ~ 1/dx, so p is also the slope against 1/N; in 2-D N ~ 1/dx^2)."""
    pts = [(r["dx"], r[key]) for r in rows if fit_from <= r["N"] <= fit_to and r[key] > 0]
    if len(pts) < 2:
        return float("nan")
    dx, e = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(dx, e, 1)[0])


def pareto(rows, key):
    """Runs no other run beats in both time and error, in order of time."""
    front, best = [], math.inf
    for r in sorted(rows, key=lambda r: (r["time_median_s"], r[key])):
        if r[key] < best:
            front.append(r)
            best = r[key]
    return front


COLOURS = {"baseline": "black", "kernel": ["tab:blue", "tab:cyan", "tab:purple"],
           "density": ["tab:green", "olive"], "integrator": ["tab:red", "tab:orange", "tab:brown"],
           "dt": ["tab:pink", "magenta"], "combo": ["tab:gray", "gold"], "switch": ["tab:blue"],
           "conductivity": ["tab:green"], "formulation": ["tab:purple"], "scheme": ["tab:red", "tab:orange"]}


def style(variants):
    used, out = {}, {}
    for name, factor, _ in variants:
        c = COLOURS.get(factor, "black")
        if isinstance(c, list):
            i = used.get(factor, 0)
            used[factor] = i + 1
            c = c[i % len(c)]
        out[name] = c
    return out


def chart(problem, rows, variants, orders, a, png, title):
    keys = ERRORS[problem]
    cols = 2
    nrows = math.ceil(len(keys) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(13, 4.6 * nrows + 1.5), squeeze=False)
    colours = style(variants)
    handles = []
    for n_ax, (ax, key) in enumerate(zip(axes.flat, keys)):
        for name, _, changes in variants:
            r = sorted((x for x in rows if x["variant"] == name), key=lambda x: x["N"])
            if not r:
                continue
            order = ", ".join(f"{SYMBOL_TEXT[(problem, k)]} {orders[(name, k)]:.2f}" for k in keys)
            (line,) = ax.loglog([x["time_median_s"] for x in r], [x[f"err_{key}"] for x in r], "o-", ms=3.5,
                                lw=1.3 if name != "baseline" else 2, color=colours[name],
                                label=f"{label(problem, name, changes)}   (order: {order})")
            if n_ax == 0:
                handles.append(line)
        front = pareto(rows, f"err_{key}")
        (step,) = ax.step([x["time_median_s"] for x in front], [x[f"err_{key}"] for x in front], where="post",
                          color="0.4", lw=6, alpha=0.22, zorder=0, label="Pareto front over all runs (squares)")
        ax.plot([x["time_median_s"] for x in front], [x[f"err_{key}"] for x in front], "s", ms=9, mfc="none",
                mec="0.35", zorder=0)
        if n_ax == 0:
            handles.append(step)
        base = sorted((x for x in rows if x["variant"] == "baseline"), key=lambda x: x["N"])
        for x in base:  # particle counts along the baseline
            ax.annotate(f"{x['N']}", (x["time_median_s"], x[f"err_{key}"]), textcoords="offset points",
                        xytext=(-4, -12), fontsize=7)
        ax.set_xlabel(f"time-stepping wall time (s): median of >= {a.repeat} runs, OMP_NUM_THREADS={a.threads}")
        ax.set_ylabel(ERROR_LABEL[(problem, key)])
        ax.grid(alpha=0.3, which="both")
    for ax in axes.flat[len(keys):]:
        ax.set_visible(False)
    fig.suptitle(title, fontsize=10)
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=7.5, frameon=False)
    height = 4.6 * nrows + 0.5 + 0.17 * math.ceil(len(handles) / 2)  # inches: panels + legend rows
    fig.set_size_inches(13, height)
    fig.tight_layout(rect=(0, (0.3 + 0.17 * math.ceil(len(handles) / 2)) / height, 1, 1))
    fig.savefig(png, dpi=110)
    plt.close(fig)
    print(f"speed_accuracy: wrote {png}")


def read_csv(path):
    def value(v):
        try:
            return int(v)
        except ValueError:
            try:
                return float(v)
            except ValueError:
                return v
    with open(path) as f:
        return [{k: value(v) if k not in ("level", "dt") else v for k, v in r.items() if v != ""}
                for r in csv.DictReader(f)]


def merge_csv(path, rows, problems):
    """rows, after the rows of path for the problems not in this run (so the problems can be run one at a time)."""
    kept = [r for r in read_csv(path) if r.get("problem") not in problems] if os.path.exists(path) else []
    write_csv(path, kept + rows)


def write_csv(path, rows):
    fields = []
    for r in rows:
        fields += [k for k in r if k not in fields]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sph", default="build/sph")
    ap.add_argument("--out", default="out/speed_accuracy")
    ap.add_argument("--docs", default="docs", help="where the charts and CSVs go ('' = only --out)")
    ap.add_argument("--problems", nargs="+", default=["shock_tube", "taylor_green"], choices=list(ERRORS))
    ap.add_argument("--variants", nargs="+", help="variant names (default: all)")
    ap.add_argument("--levels", type=float, nargs="+", help="shock-tube levels k (default 0.5 1 2 ... 64)")
    ap.add_argument("--tgv-levels", type=int, nargs="+", help="Taylor-Green particles per side")
    ap.add_argument("--sod-levels", type=int, nargs="+", help="Sod: n, the right side's particles (default 80 160 320)")
    ap.add_argument("--repeat", type=int, default=3, help="runs per configuration (the median is charted)")
    ap.add_argument("--repeat-cheap", type=int, default=7, help=f"runs of a configuration under {CHEAP_S} s")
    ap.add_argument("--clean", action="store_true",
                    help="time only clean runs (the other processes left the CPUs nearly idle); up to 6 more attempts")
    ap.add_argument("--quiet-wait", type=float, default=20,
                    help="with --clean: after a run that was not clean, wait up to this long for a quiet machine")
    ap.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", "2") or 2))
    ap.add_argument("--replot", action="store_true", help="redraw the charts and tables from OUT's CSV, run nothing")
    ap.add_argument("--fit-from", type=int, default=800, help="smallest N in the convergence-order fit")
    a = ap.parse_args()
    if not os.path.exists(a.sph):
        sys.exit(f"speed_accuracy: no sph executable at {a.sph}; build it (cmake --build --preset release) or "
                 f"pass --sph")
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
    # Threads that sleep at a barrier instead of spinning: on a machine shared with other work, a spinning thread
    # waits a whole time slice for a descheduled partner (measured on this project's 2 cores, both shared: 29 s
    # spinning against 3.6 s passive for the same 6400-particle run); set OMP_WAIT_POLICY to override.
    env.setdefault("OMP_WAIT_POLICY", "passive")
    os.makedirs(a.out, exist_ok=True)
    started = time.perf_counter()
    rows, orders_rows, charts, jobs, plan = [], [], [], [], []
    for problem in a.problems:
        if problem == "shock_tube":
            levels = a.levels or SHOCK_LEVELS
        elif problem == "sod":
            levels = a.sod_levels or SOD_LEVELS
        else:
            levels = a.tgv_levels or TGV_LEVELS
        if problem == "taylor_green":
            BASELINE[problem] = taylor_green_baseline()
        known = VARIANTS[problem] + [v for v in EXTRA_VARIANTS if v not in VARIANTS[problem]]
        vs = [v for v in known if v[0] in a.variants] if a.variants else VARIANTS[problem]
        jobs += jobs_of(problem, vs, levels, a)
        plan.append((problem, vs))
    all_rows = read_csv(os.path.join(a.out, "speed_accuracy.csv")) if a.replot else sweep(jobs, a, env)
    for problem, vs in plan:
        prows = [r for r in all_rows if r["problem"] == problem]
        rows += prows
        orders = {}
        for name, factor, _ in vs:
            r = [x for x in prows if x["variant"] == name]
            row = {"problem": problem, "variant": name, "factor": factor}
            for key in ERRORS[problem]:
                orders[(name, key)] = convergence_order(r, f"err_{key}", a.fit_from if problem == "shock_tube"
                                                        else 0)
                row[f"order_{key}"] = orders[(name, key)]
            if problem == "shock_tube":  # the two regimes apart
                for key in ERRORS[problem]:
                    row[f"order_{key}_N<{FIT_HIGH}"] = convergence_order(r, f"err_{key}", a.fit_from, FIT_HIGH - 1)
                for key in ERRORS[problem]:
                    row[f"order_{key}_N>={FIT_HIGH}"] = convergence_order(r, f"err_{key}", FIT_HIGH)
            orders_rows.append(row)
        png = {"shock_tube": "speed_accuracy.png", "sod": "speed_accuracy_sod.png"}.get(problem,
                                                                                       "speed_accuracy_tgv.png")
        charts.append((problem, prows, vs, orders, png))
    merge_csv(os.path.join(a.out, "speed_accuracy.csv"), rows, a.problems)
    merge_csv(os.path.join(a.out, "speed_accuracy_orders.csv"), orders_rows, a.problems)
    for problem, prows, vs, orders, png in charts:
        # the share of the CPUs other processes used, weighted by run time (a run of milliseconds reads it coarsely)
        load = sum(r["others_load_median"] * r["time_median_s"] for r in prows) / sum(r["time_median_s"] for r in prows)
        shared = f"; other processes used {load:.0%} of the CPUs during the runs (time-weighted)" if load > 0.05 else ""
        if problem == "sod":
            title = (f"Sod tube (the issue's standard set-up) at t = 0.2 in the gas-dynamics schemes, error over "
                     f"-0.4 < x < 0.4; {min(r['N'] for r in prows)} ... {max(r['N'] for r in prows)} particles "
                     f"(labels: the baseline's N)\norder p: error ~ dx^p, least squares over all N{shared}")
        elif problem == "shock_tube":
            title = (f"Liu & Liu shock tube at t = 0.2, error over {SHOCK_WINDOW[0]} < x < {SHOCK_WINDOW[1]}; "
                     f"{min(r['N'] for r in prows)} ... {max(r['N'] for r in prows)} particles (labels: the "
                     f"baseline's N)\norder p: error ~ dx^p, least squares over N >= {a.fit_from}{shared}")
        else:
            ns = ", ".join(str(r["N"]) for r in prows if r["variant"] == "baseline")
            title = (f"Taylor-Green vortex, Re = 100, at t = 1: {ns} particles (labels: the baseline's N)\n"
                     f"order p: error ~ dx^p, least squares over all N{shared}")
        chart(problem, prows, vs, orders, a, os.path.join(a.out, png), title)
    if a.docs:
        os.makedirs(a.docs, exist_ok=True)
        for name in ["speed_accuracy.csv", "speed_accuracy_orders.csv"] + [c[4] for c in charts]:
            shutil.copy(os.path.join(a.out, name), os.path.join(a.docs, name))
    print("\nconvergence order p (error ~ dx^p; in 1-D dx ~ 1/N)")
    for r in orders_rows:
        print(f"  {r['problem']:12s} {r['variant']:20s} " +
              "  ".join(f"{k[6:]} {v:5.2f}" for k, v in r.items() if k.startswith("order_")))
    print(f"  (shock tube: the first four over N >= {a.fit_from}, then over {a.fit_from} <= N < {FIT_HIGH}, then "
          f"over N >= {FIT_HIGH})")
    print("\nfastest run reaching each error level (from the Pareto front over all runs)")
    best_rows = []
    for problem in a.problems:
        prows = [r for r in rows if r["problem"] == problem]
        for key in ERRORS[problem]:
            front = pareto(prows, f"err_{key}")
            # the levels some run reaches; of those the fastest run already reaches, only the smallest
            reached = [lv for lv in LEVELS_OF_ERROR if front[-1][f"err_{key}"] <= lv]
            trivial = [lv for lv in reached if front[0][f"err_{key}"] <= lv]
            for level in [lv for lv in reached if lv not in trivial[:-1]]:
                hit = next(r for r in front if r[f"err_{key}"] <= level)
                best_rows.append({"problem": problem, "error": key, "at_most": level, "variant": hit["variant"],
                                  "N": hit["N"], "time_median_s": hit["time_median_s"],
                                  "achieved": hit[f"err_{key}"]})
                print(f"  {problem:12s} {key:16s} <= {level:.0e}: {hit['variant']:20s} N={hit['N']:6d} "
                      f"{hit['time_median_s']:8.3f} s ({hit[f'err_{key}']:.2e})")
    merge_csv(os.path.join(a.out, "speed_accuracy_best.csv"), best_rows, a.problems)
    if a.docs:
        shutil.copy(os.path.join(a.out, "speed_accuracy_best.csv"), os.path.join(a.docs, "speed_accuracy_best.csv"))
    if a.replot:
        print(f"\nspeed_accuracy: {len(rows)} configurations redrawn from {a.out}")
    else:
        print(f"\nspeed_accuracy: {len(rows)} configurations, >= {a.repeat} runs each, in "
              f"{time.perf_counter() - started:.0f} s ({a.threads} threads, OMP_WAIT_POLICY={env['OMP_WAIT_POLICY']})")


LEVELS_OF_ERROR = [1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5]
TGV_LEVELS = [25, 35, 50, 71, 100]  # n x n particles

if __name__ == "__main__":
    main()
