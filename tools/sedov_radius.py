#!/usr/bin/python3
"""Shock radius and density peak of a 3-D Sedov-Taylor run (scenes/gas/sedov_3d.toml) against the similarity solution,
as JSON on stdout.

Usage: /usr/bin/python3 tools/sedov_radius.py OUT_DIR_OR_RUN_H5 [--snapshot N] [--bins B]

The exact shock radius is R = xi0 (E t^2 / rho0)^(1/5), with xi0 integrated here from the similarity equations
(the same integration as tests/support/sedov.hpp; 1.15167 for gamma = 5/3). E, rho0, the centre and gamma come from
the scene stored in the run (attribute scene_toml: the energy_deposit of particles[0], its density, the first
ideal-gas equation_of_state pass). The measured profile: the particles' mass-weighted mean density in B radial
shells of width dr = R_exact / 40 about the centre (minimum image on periodic axes). Reported:
    peak_density        the largest shell density, and peak_ratio = peak_density / ((gamma+1)/(gamma-1) rho0)
    r_shock             the shock radius from the swept mass: (3 M_fast / (4 pi rho0 (1 - f)))^(1/3), M_fast the mass
                        moving out faster than half the post-shock velocity v2 = 2/(gamma+1) dR/dt (dR/dt = 0.4 r/t,
                        iterated to a fixed point), f the similarity solution's own slow mass fraction (0.015);
                        shock_radius_error = r_shock / r_exact - 1 (tests/verification/sedov_test.cpp gives the reasons)
    r_peak              the radius of the densest shell (parabola through it and its two neighbours): inside R
    r_half              where the profile falls, outside the peak, to (peak_density + rho0) / 2: outside R
    r_exact, half_radius_error = r_half / r_exact - 1, peak_radius_error = r_peak / r_exact - 1
Needs Debian's python3-numpy and python3-h5py (run with /usr/bin/python3).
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
    sys.exit(f"sedov_radius: {e}; run with /usr/bin/python3 after tools/setup.sh")


def sedov_xi0(gamma, steps=20000):
    """xi0 of the spherical blast and the profiles xi, psi = rho/rho0, phi = v/R': RK4 on the similarity equations
    in s = ln xi from the shock to xi = 1e-4."""
    def rhs(xi, y):
        psi, phi, pi = y
        a = phi - xi
        dphi = (1.5 * phi * a * psi - 3 * pi + 2 * gamma * pi * phi / xi) / (a * a * psi - gamma * pi)
        dpsi = (-2 * psi * phi / xi - psi * dphi) / a
        dpi = (3 * pi - gamma * pi * (2 * phi / xi + dphi)) / a
        return xi * np.array([dpsi, dphi, dpi])

    def energy(s, y):
        xi = np.exp(s)
        return (0.5 * y[0] * y[1] ** 2 + y[2] / (gamma - 1)) * xi ** 3

    y = np.array([(gamma + 1) / (gamma - 1), 2 / (gamma + 1), 2 / (gamma + 1)])
    ds = np.log(1e-4) / steps
    s, integral = 0.0, 0.0
    xis, psis, phis = [1.0], [y[0]], [y[1]]
    for _ in range(steps):
        f = lambda ss, yy: rhs(np.exp(ss), yy)
        k1 = f(s, y)
        k2 = f(s + ds / 2, y + ds / 2 * k1)
        k3 = f(s + ds / 2, y + ds / 2 * k2)
        k4 = f(s + ds, y + ds * k3)
        nxt = y + ds / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        integral += -ds / 2 * (energy(s, y) + energy(s + ds, nxt))
        y, s = nxt, s + ds
        xis.append(np.exp(s))
        psis.append(max(0.0, y[0]))
        phis.append(y[1])
    return (25 / (16 * np.pi * integral)) ** 0.2, np.array(xis), np.array(psis), np.array(phis)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="output directory of `sph run`, or its .h5 file")
    ap.add_argument("--snapshot", type=int, default=-1, help="snapshot index (default: the last)")
    ap.add_argument("--bins", type=int, default=60, help="radial shells out to 1.5 R_exact (default 60)")
    a = ap.parse_args()
    path = os.path.join(a.run, "run.h5") if os.path.isdir(a.run) else a.run
    if not os.path.exists(path):
        sys.exit(f"sedov_radius: no such file {path}")
    with h5py.File(path, "r") as f:
        text = f.attrs["scene_toml"]
        scene = tomllib.loads(text.decode() if isinstance(text, bytes) else text)
        snap = f["snapshots"][sorted(f["snapshots"])[a.snapshot]]
        t = float(snap.attrs["time"])
        x = snap["position"][()]
        m = snap["mass"][()]
        rho = snap["density"][()]
        v = snap["velocity"][()]
    block = scene["particles"][0]
    dep = block.get("energy_deposit")
    if dep is None:
        sys.exit("sedov_radius: particles[0] has no energy_deposit")
    rho0 = float(block["density"])
    lo, hi = np.asarray(block["lo"], float), np.asarray(block["hi"], float)
    centre = np.asarray(dep.get("centre", (lo + hi) / 2), float)
    gammas = [p.get("gamma", 1.4) for p in scene["passes"]
              if p["type"] == "equation_of_state" and p.get("eos", "ideal_gas") == "ideal_gas"]
    gamma = float(gammas[0]) if gammas else 1.4
    domain = scene.get("domain", {})
    d = x - centre
    periodic = domain.get("periodic", False)
    periodic = [periodic] * 3 if isinstance(periodic, bool) else periodic
    for ax in range(3):
        if periodic[ax]:
            length = domain["hi"][ax] - domain["lo"][ax]
            d[:, ax] -= length * np.round(d[:, ax] / length)
    r = np.linalg.norm(d, axis=1)

    xi0, xis, psis, phis = sedov_xi0(gamma)
    energy = float(dep["energy"])
    r_exact = xi0 * (energy * t * t / rho0) ** 0.2

    # The swept-mass radius (the primary measure; tests/verification/sedov_test.cpp explains it).
    slow = (phis[1:] < 0.5 * phis[0]) & (phis[:-1] < 0.5 * phis[0])
    f_slow = float(np.sum((1.5 * (psis[1:] * xis[1:] ** 2 + psis[:-1] * xis[:-1] ** 2) * (xis[:-1] - xis[1:]))[slow]))
    vr = np.sum(d * v, axis=1) / np.maximum(r, 1e-300)
    r_mass = r_exact
    for _ in range(20):
        v2 = 2 / (gamma + 1) * 0.4 * r_mass / t
        r_mass = (3 * np.sum(m[vr > 0.5 * v2]) / (4 * np.pi * rho0 * (1 - f_slow))) ** (1 / 3)
    edges = np.linspace(0, 1.5 * r_exact, a.bins + 1)
    shell = np.digitize(r, edges) - 1
    inside = (shell >= 0) & (shell < a.bins)
    mass = np.bincount(shell[inside], weights=m[inside], minlength=a.bins)
    profile = np.bincount(shell[inside], weights=(m * rho)[inside], minlength=a.bins) / np.maximum(mass, 1e-300)
    centres = 0.5 * (edges[1:] + edges[:-1])
    k = int(np.argmax(profile))
    r_peak = centres[k]
    if 0 < k < a.bins - 1:  # vertex of the parabola through the three shells
        y0, y1, y2 = profile[k - 1:k + 2]
        den = y0 - 2 * y1 + y2
        if den < 0:
            r_peak += 0.5 * (y0 - y2) / den * (edges[1] - edges[0])
    half = 0.5 * (profile[k] + rho0)
    r_half = float("nan")
    for q in range(k, a.bins - 1):
        if profile[q] >= half > profile[q + 1]:
            r_half = centres[q] + (profile[q] - half) / (profile[q] - profile[q + 1]) * (centres[q + 1] - centres[q])
            break
    jump = (gamma + 1) / (gamma - 1) * rho0
    json.dump({"time": t, "particles": int(len(m)), "gamma": gamma, "xi0": xi0, "r_exact": r_exact,
               "r_shock": r_mass, "shock_radius_error": r_mass / r_exact - 1, "slow_mass_fraction": f_slow,
               "r_half": r_half, "half_radius_error": r_half / r_exact - 1, "r_peak": r_peak,
               "peak_radius_error": r_peak / r_exact - 1, "peak_density": float(profile[k]),
               "peak_density_exact": jump, "peak_ratio": float(profile[k]) / jump}, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
