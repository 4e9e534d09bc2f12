"""Runs one PySPH example as `python3 -m pysph.examples.MODULE ARGS` does, then prints the particles it integrated
(num_real_particles of every array: fixed walls included, periodic and mirror ghosts not) and its step count
(Solver.count). Usage: /usr/bin/python3 bench/peers/pysph_run.py pysph.examples.dam_break_2d --openmp ..."""
import runpy
import sys

module = sys.argv[1]
sys.argv = [module] + sys.argv[2:]
app = runpy.run_module(module, run_name="__main__", alter_sys=True)["app"]
n = sum(pa.num_real_particles for pa in app.particles)
print(f"peers: {n} particles, {app.solver.count} steps")
