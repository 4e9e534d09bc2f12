#!/usr/bin/python3
"""Pressure on the opposite wall of a dam-break run against Lobovsky et al. (2014).

Usage: /usr/bin/python3 tools/dam_break_pressure.py OUT_DIR [OUT_DIR ...] [--label NAME ...] [--png FILE]
       [--sensors 0.003,0.015,0.03,0.08] [--window 3,6] [--smooth 0.02] [--data docs/lobovsky_2014_sensors.csv]

Reads OUT_DIR/run.h5 (written by `sph run dam_break_lobovsky`) and the scene stored in it (attribute scene_toml: the
water column's height H and spacing dx, the tank's right wall x = hi[0] of the container block, the Tait equation of
state and the kernel support). At every snapshot the pressure at each sensor point (x_wall, y_k) on the right wall's
face is the Shepard-normalised SPH interpolation over the fluid particles,
    p(x) = sum_j p_j V_j W(x - x_j, h) / sum_j V_j W(x - x_j, h),   V_j = m_j / rho_j,
with the run's kernel (quintic spline) and h = dx x smoothing_length_factor; m_j = rho0 dx^d and rho_j from the Tait
equation inverted, rho = rho0 (1 + p/B)^(1/gamma), B = rho0 c0^2 / gamma (c0 = "auto" is 10 sqrt(2 g H), as the
engine sets it). Points with no fluid within the support read 0 (the sensor is dry). The same interpolation over the
dummy wall particles (their pressure extrapolated from the fluid by the wall_pressure pass, Adami et al. 2012) is
written too, as p_wall. The fixed wall particles are the ones whose position never changes between the first and the
last snapshot. Writes OUT_DIR/pressure.csv (t, t sqrt(g/H) and, per sensor, p [Pa] from the fluid and from the
wall particles), prints per run and sensor, as JSON, the impact time (the first time p > 0.1 rho g H), the first
peak (the largest p before t sqrt(g/H) = 3) and its time, and the mean p over the window (default t sqrt(g/H) in
[3, 6]) against the same figures of the experiment where docs/lobovsky_2014_sensors.csv has the sensor, the same
again for the centred running mean over --smooth seconds (default 20 ms, a few periods of the weakly compressible
water's acoustic ringing, applied to the experiment too), and charts p/(rho g H) against t sqrt(g/H) for the
sensors (default docs/dam_break_lobovsky.png; the running means of every run, the raw series of the last one).
"""
import argparse
import csv
import json
import math
import os
import tomllib

import h5py
import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "docs", "lobovsky_2014_sensors.csv")
PNG = os.path.join(HERE, "..", "docs", "dam_break_lobovsky.png")
IMPACT = 0.1  # p/(rho g H) that marks the water's arrival at a sensor (above the experiment's noise, |p| < 0.01)


def quintic(q):
    """Quintic spline (Morris 1997) without its normalisation, support q < 3: the Shepard ratio cancels the constant."""
    w = np.clip(3 - q, 0, None) ** 5 - 6 * np.clip(2 - q, 0, None) ** 5 + 15 * np.clip(1 - q, 0, None) ** 5
    return w


def scene_parameters(f):
    """H, dx, h, wall x, rho0, B, gamma, g, kernel of the run, from its stored scene."""
    text = f.attrs["scene_toml"]
    sc = tomllib.loads(text.decode() if isinstance(text, bytes) else text)
    kernel = sc.get("kernel", {}).get("type", "cubic_spline")
    if kernel != "quintic_spline":
        raise SystemExit("dam_break_pressure: the run's kernel is %s; this tool interpolates with the quintic spline"
                         % kernel)
    column = next(b for b in sc["particles"] if b.get("generator", "lattice") == "lattice")
    tank = next(b for b in sc["particles"] if b.get("generator") == "container")
    eos = next(p for p in sc["passes"] if p["type"] == "equation_of_state")
    momentum = next(p for p in sc["passes"] if p["type"] == "momentum")
    g = abs(momentum["body_force"][1])
    H = column["hi"][1] - column["lo"][1]
    dx = column["spacing"]
    rho0 = eos.get("rho0", 1000.0)
    gamma = eos.get("gamma", 7.0)
    c0 = eos["c0"]
    if c0 == "auto":
        c0 = 10 * math.sqrt(2 * g * H)  # as the engine sets c0 = "auto" (10 x the fastest speed, sqrt(2 g H))
    return dict(H=H, dx=dx, h=dx * column.get("smoothing_length_factor", 1.0), wall=tank["hi"][0], rho0=rho0,
                B=rho0 * c0 * c0 / gamma, gamma=gamma, g=g, dim=len(column["lo"]))


def shepard(points, pos, p, vol, h):
    """Shepard interpolation of p at each point from the particles (pos, p, vol); 0 where no particle is in range."""
    out = np.zeros(len(points))
    for k, x in enumerate(points):
        r = np.hypot(pos[:, 0] - x[0], pos[:, 1] - x[1]) / h
        near = r < 3
        w = quintic(r[near]) * vol[near]
        if w.sum() > 0:
            out[k] = (w * p[near]).sum() / w.sum()
    return out


def read_run(out_dir, sensors):
    with h5py.File(os.path.join(out_dir, "run.h5"), "r") as f:
        c = scene_parameters(f)
        snaps = f["snapshots"]
        keys = sorted(snaps.keys())
        first, last = snaps[keys[0]], snaps[keys[-1]]
        n = int(first["id"][:].max()) + 1
        pos0 = np.zeros((n, 2))
        pos0[first["id"][:]] = first["position"][:, :2]
        fixed = np.zeros(n, bool)
        ids = last["id"][:]
        fixed[ids] = np.all(pos0[ids] == last["position"][:, :2], axis=1)
        points = np.array([[c["wall"], y] for y in sensors])
        mass = c["rho0"] * c["dx"] ** c["dim"]
        near_wall = c["wall"] - 3 * c["h"]
        t, p_fluid, p_wall = [], [], []
        for k in keys:
            s = snaps[k]
            pos = s["position"][:, :2]
            sel = pos[:, 0] > near_wall  # only the particles that can reach the sensors
            pos, p, wall = pos[sel], s["pressure"][:][sel], fixed[s["id"][:][sel]]
            rho = c["rho0"] * np.maximum(1 + p / c["B"], 1e-6) ** (1 / c["gamma"])
            vol = mass / rho
            t.append(float(s.attrs["time"]))
            p_fluid.append(shepard(points, pos[~wall], p[~wall], vol[~wall], c["h"]))
            p_wall.append(shepard(points, pos[wall], p[wall], vol[wall], c["h"]))
    return c, np.array(t), np.array(p_fluid), np.array(p_wall)


def experiment(path):
    """{sensor: (t_star, p_star)} from docs/lobovsky_2014_sensors.csv."""
    out = {}
    rows = csv.DictReader(line for line in open(path) if not line.startswith("#"))
    for r in rows:
        out.setdefault(int(r["sensor"]), []).append((float(r["t_star"]), float(r["p_star"])))
    return {k: np.array(v).T for k, v in out.items()}


def running_mean(ts, ps, width):
    """The centred running mean of p* over a width in t* (ps resampled on a uniform grid of width/40 first)."""
    grid = np.arange(ts[0], ts[-1], width / 40)
    box = np.ones(40) / 40
    values = np.pad(np.interp(grid, ts, ps), (20, 19), mode="edge")  # no fall-off at the ends
    return grid, np.convolve(values, box, mode="valid")


def figures(ts, ps, window, impact=True):
    """Impact time, first peak (before t* = 3) and its time, window mean, of one series in t*, p*; no impact time
    for a running mean (the centred mean rises half its width early)."""
    wet = np.nonzero(ps > IMPACT)[0] if impact else []
    early = ts < 3
    i = int(np.argmax(np.where(early, ps, -np.inf)))
    in_win = (ts >= window[0]) & (ts <= window[1])
    return {"impact_t_star": round(float(ts[wet[0]]), 4) if len(wet) else None,
            "peak_p_star": round(float(ps[i]), 3), "peak_t_star": round(float(ts[i]), 4),
            "mean_p_star_%g_%g" % tuple(window): round(float(ps[in_win].mean()), 3) if in_win.any() else None}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="+", help="run output directories (holding run.h5)")
    ap.add_argument("--label", nargs="*", default=None, help="a legend label per run (default: the resolution)")
    ap.add_argument("--sensors", default="0.003,0.015,0.03,0.08", help="sensor heights [m] (Lobovsky's 1..4)")
    ap.add_argument("--window", default="3,6", help="t sqrt(g/H) window of the mean pressure (default 3,6)")
    ap.add_argument("--data", default=DATA, help="experiment CSV (default docs/lobovsky_2014_sensors.csv)")
    ap.add_argument("--png", default=PNG, help="chart file (default docs/dam_break_lobovsky.png)")
    ap.add_argument("--smooth", type=float, default=0.02,
                    help="width [s] of the running mean also reported and drawn (0: none; default 0.02)")
    args = ap.parse_args()
    sensors = [float(v) for v in args.sensors.split(",")]
    window = [float(v) for v in args.window.split(",")]
    exp = experiment(args.data) if os.path.exists(args.data) else {}

    runs = []
    for k, out_dir in enumerate(args.out):
        c, t, pf, pw = read_run(out_dir, sensors)
        scale = c["rho0"] * c["g"] * c["H"]
        ts = t * math.sqrt(c["g"] / c["H"])
        with open(os.path.join(out_dir, "pressure.csv"), "w") as f:
            f.write("t,t_star," + ",".join("p%d_fluid" % (i + 1) for i in range(len(sensors))) + "," +
                    ",".join("p%d_wall" % (i + 1) for i in range(len(sensors))) + "\n")
            for j in range(len(t)):
                f.write("%.6g,%.6g," % (t[j], ts[j]) + ",".join("%.6g" % v for v in pf[j]) + "," +
                        ",".join("%.6g" % v for v in pw[j]) + "\n")
        label = args.label[k] if args.label and k < len(args.label) else "sph, H/%d" % round(c["H"] / c["dx"])
        report = {"run": out_dir, "label": label, "sensors": []}
        width = args.smooth * math.sqrt(c["g"] / c["H"])
        for i, y in enumerate(sensors):
            row = {"sensor": i + 1, "y_m": y, "sph": figures(ts, pf[:, i] / scale, window),
                   "sph_wall_particles": figures(ts, pw[:, i] / scale, window)}
            if width > 0:
                row["sph_running_mean"] = figures(*running_mean(ts, pf[:, i] / scale, width), window, False)
            if i + 1 in exp:
                row["experiment"] = figures(exp[i + 1][0], exp[i + 1][1], window)
                if width > 0:
                    row["experiment_running_mean"] = figures(*running_mean(*exp[i + 1], width), window, False)
            report["sensors"].append(row)
        print(json.dumps(report))
        runs.append((label, ts, pf / scale, width))

    fig, axes = plt.subplots(len(sensors), 1, figsize=(7, 2.3 * len(sensors)), sharex=True)
    for i, ax in enumerate(np.atleast_1d(axes)):
        if i + 1 in exp:
            e = exp[i + 1]
            ax.plot(e[0], e[1], "-", color="0.55", lw=1.2, label="Lobovsky et al. 2014")
        top = max(4.0, 1.3 * exp[i + 1][1].max()) if i + 1 in exp else 4.0
        for k, (label, ts, p, width) in enumerate(runs):
            j = int(np.argmax(p[:, i]))
            off = " (peak %.1f at %.2f, off scale)" % (p[j, i], ts[j]) if p[j, i] > top else ""
            if k == len(runs) - 1 or width <= 0:  # the raw series of the last run only: the others' means
                ax.plot(ts, p[:, i], "-", color="C%d" % k, lw=0.5, alpha=0.6, label=label + off)
            if width > 0:
                ax.plot(*running_mean(ts, p[:, i], width), "-", color="C%d" % k, lw=1.6,
                        label="%s, %g ms running mean" % (label, args.smooth * 1000))
        ax.set_ylim(-1.5, top)  # the acoustic spike of the impact would flatten the rest of the history
        ax.set_ylabel("p / (rho g H)")
        ax.set_title("sensor %d, %g mm%s" % (i + 1, sensors[i] * 1000,
                                             "" if i + 1 in exp else " (experiment not in the public files)"),
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.set_xlim(0, 8)
        ax.legend(loc="upper left", fontsize=7)
    np.atleast_1d(axes)[-1].set_xlabel("t sqrt(g / H)")
    fig.suptitle("Dam break, H = 0.3 m: pressure on the opposite wall", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)


if __name__ == "__main__":
    main()
