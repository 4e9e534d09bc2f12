#!/usr/bin/python3
"""Errors of a Taylor-Green run (scenes/water/taylor_green_shifting.toml) against the analytic vortex, as JSON on stdout.

Usage: /usr/bin/python3 tools/taylor_green_error.py OUT_DIR_OR_RUN_H5 [--snapshot N] [--all]

The exact solution on the periodic square of side L (from the block's lo/hi), k = 2 pi n / L:
    u = -U e^{bt} cos(k x) sin(k y),  v = U e^{bt} sin(k x) cos(k y),  b = -2 nu k^2  (-8 pi^2 nu on the unit square)
with U, n from the first [[particles]] block's velocity_field and nu = viscosity / density of the momentum pass and
that block (all read from the scene stored in the run file, attribute scene_toml). Errors at the snapshot's time t:
    kinetic_energy_error  = |E(t)/E(0) - e^{2bt}| / e^{2bt},   E = sum_i m_i |v_i|^2 / 2   (E(0): the first snapshot)
    l1_velocity_error     = mean_i |v_i - v_exact(x_i, t)| / (U e^{bt})   (|.|: the Euclidean norm of the vector)
    l1_velocity_error_abs = mean_i |v_i - v_exact(x_i, t)|
    max_velocity_error    = |max_i |v_i| - U e^{bt}| / (U e^{bt})   (the decay of the peak speed: issue 8's measure)
Output: one JSON object {"time", "particles", "spacing", "kinetic_energy_ratio", "kinetic_energy_exact",
"kinetic_energy_error", "max_velocity_error", "l1_velocity_error", "l1_velocity_error_abs", "U", "nu", "b"}; with --all a JSON list, one
object per snapshot. Needs Debian's python3-numpy and python3-h5py (run with /usr/bin/python3).
"""
import argparse
import json
import os
import sys
import tomllib

try:
    import h5py
    import numpy as np
except ImportError as e:  # the pyenv python3 first on PATH has no numpy
    sys.exit(f"taylor_green_error: {e}; run with /usr/bin/python3 after tools/setup.sh")


def parameters(scene):
    """U, n, nu, lo, side and spacing from the merged scene of the run."""
    block = scene["particles"][0]
    field = block.get("velocity_field")
    if field is None or field.get("type", "taylor_green") != "taylor_green":
        sys.exit("taylor_green_error: particles[0] has no velocity_field of type taylor_green")
    momentum = [p for p in scene["passes"] if p["type"] == "momentum"]
    if not momentum:
        sys.exit("taylor_green_error: the scene has no momentum pass")
    nu = float(momentum[0].get("viscosity", 0.0)) / float(block["density"])
    return {"U": float(field["amplitude"]), "n": float(field.get("wavenumber", 1)), "nu": nu,
            "lo": np.asarray(block["lo"], float), "side": float(block["hi"][0] - block["lo"][0]),
            "spacing": float(block.get("spacing", float("nan")))}


def errors(snap, c, e0):
    t = float(snap.attrs["time"])
    x = snap["position"][()] - c["lo"]
    v = snap["velocity"][()]
    m = snap["mass"][()]
    k = 2 * np.pi * c["n"] / c["side"]
    b = -2 * c["nu"] * k * k
    amp = c["U"] * np.exp(b * t)
    exact = np.column_stack((-amp * np.cos(k * x[:, 0]) * np.sin(k * x[:, 1]),
                             amp * np.sin(k * x[:, 0]) * np.cos(k * x[:, 1])))
    l1 = float(np.mean(np.linalg.norm(v - exact, axis=1)))
    ratio = float(0.5 * np.sum(m * np.sum(v * v, axis=1)) / e0)
    decay = float(np.exp(2 * b * t))
    vmax = float(np.max(np.linalg.norm(v, axis=1)))
    return {"time": t, "particles": int(len(m)), "spacing": c["spacing"], "kinetic_energy_ratio": ratio,
            "kinetic_energy_exact": decay, "kinetic_energy_error": abs(ratio - decay) / decay,
            "max_velocity": vmax, "max_velocity_error": abs(vmax - amp) / amp,
            "l1_velocity_error": l1 / amp, "l1_velocity_error_abs": l1, "U": c["U"], "nu": c["nu"], "b": b}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="output directory of `sph run`, or its .h5 file")
    ap.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default: the last)")
    ap.add_argument("--all", action="store_true", help="every snapshot, as a JSON list")
    a = ap.parse_args()
    path = os.path.join(a.run, "run.h5") if os.path.isdir(a.run) else a.run
    if not os.path.exists(path):
        sys.exit(f"taylor_green_error: no such file {path}")
    with h5py.File(path, "r") as f:
        if int(f.attrs.get("dimension", 0)) != 2:
            sys.exit(f"taylor_green_error: {path} is not a 2-D run")
        toml_text = f.attrs["scene_toml"]
        c = parameters(tomllib.loads(toml_text.decode() if isinstance(toml_text, bytes) else toml_text))
        snaps = [f["snapshots"][k] for k in sorted(f["snapshots"])]
        for s in snaps:
            if "velocity" not in s or "mass" not in s:
                sys.exit("taylor_green_error: the snapshots need the velocity and mass fields ([output].fields)")
        first = snaps[0]
        e0 = 0.5 * np.sum(first["mass"][()] * np.sum(first["velocity"][()] ** 2, axis=1))
        if float(first.attrs["time"]) != 0.0:
            sys.exit("taylor_green_error: the first snapshot is not at t = 0 (E(0) is needed)")
        result = [errors(s, c, e0) for s in snaps] if a.all else errors(snaps[a.snapshot], c, e0)
    json.dump(result, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
