#!/usr/bin/env bash
# sph against PySPH (Debian's python3-pysph 1.0b1, an outside reference like nanoflann): one run, case by case,
# PySPH's own example and then the matching sph scenes, on the same machine, OMP_NUM_THREADS=2 throughout
# (docs/performance.md, Against PySPH; issue 18). Prints case, PySPH particles, PySPH particle-steps/s, evaluations
# per step, sph scene, sph particles, sph particle-steps/s, evaluations per step, and the ratio sph / PySPH.
#
# PySPH, as issue 18 gives the commands (plus --disable-output -d TMP: nothing written to the repo, no snapshots timed):
#   dam_break_3d --max-steps 50 | dam_break_2d --tf 0.7 | taylor_green --scheme edac --nx 50 --re 100 --tf 0.5 |
#   gas_dynamics.sod_shocktube --scheme tsph --nl 2560 --tf 0.2
# sph: dam_break_3d at a/40 for 50 steps (nearer PySPH's size) and as shipped (a/20, to t = 0.25); dam_break_2d as
# shipped (to t = 0.25); taylor_green (Eulerian) and taylor_green_shifting (50 x 50) to t = 0.5; sod_shock_tube
# as shipped (400 particles) and with every spacing / 8 (3,200 + 112 walls, nearer PySPH's 2,880); sod_gradh with
# every spacing / 4 (PySPH's 2,560 + 320 particles on the same tube, 48 walls beside them).
#
# How each rate is taken:
#   PySPH: particles x steps / "Run took" seconds. "Run took" is PySPH's own timer around Solver.solve, printed at
#     the end (its compilation and set-up, "Setup took", excluded). The example runs through pysph_run.py (the same
#     as `python3 -m`), which then loads the example's particle arrays and prints the particles integrated (the sum
#     of num_real_particles: fixed walls included; not the periodic or mirror ghosts that PySPH's own "No of
#     particles" count includes: 3,844 for Taylor-Green's 2,500, 2,945 for Sod's 2,880) and the steps (Solver.count).
#     Evaluations: the calls of acceleration_eval in its profile_info.csv.
#   sph: the run summary's "N particles, T thread(s): R particle-steps/s" (every particle, walls included, over the
#     run loop; the output interval set beyond the end, so only the first and last snapshot are written), and its
#     evaluations over its step count.
#
# Usage: bench/peers/run.sh            (SPH=path/to/sph bench/peers/run.sh; default ./build/sph)
# Takes about 10 minutes on 2 quiet cores, over 20 under load: PySPH about 4 (plus ~10 s of compilation per
# example on its first run, cached in ~/.pysph), sph about 6, most of it dam_break_3d as shipped (5,800 steps).
set -u
SPH=${SPH:-./build/sph}
PY=/usr/bin/python3 # Debian's python3 with python3-pysph, never a pyenv one earlier on PATH
export OMP_NUM_THREADS=2
[ -x "$SPH" ] || { echo "run.sh: no sph binary at $SPH (set SPH=...)" >&2; exit 2; }
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rows=()

pysph() { # case module args... -> prints "particles rate evaluations-per-step"
  local case=$1 mod=$2; shift 2
  local log=$tmp/$case.pysph.txt
  if ! $PY "$here/pysph_run.py" "pysph.examples.$mod" --openmp --disable-output -d "$tmp/$case.pysph" "$@" \
    >"$log" 2>&1; then
    echo "run.sh: PySPH $mod failed, see the log:" >&2; tail -20 "$log" >&2; echo "- - -"; return
  fi
  local n s t e
  read -r n s < <(awk '/^peers: / {print $2, $4}' "$log")
  t=$(awk '/^Run took:/ {print $3}' "$log")
  e=$(awk -F, '$2 == 0 && $3 ~ /^acceleration_eval/ {e += $4} END {print e + 0}' "$tmp/$case.pysph/profile_info.csv")
  echo "  PySPH $mod: $n particles, $s steps, $e evaluations, run took $t s" >&2
  awk -v n="$n" -v s="$s" -v t="$t" -v e="$e" 'BEGIN {printf "%d %.2e %.2f\n", n, n * s / t, e / s}'
}

sph() { # scene args... -> prints "particles rate evaluations-per-step"
  local scene=$1; shift
  local out; out=$(mktemp -d "$tmp/$scene.XXXX")
  local log=$out.txt
  if ! "$SPH" run "$scene" --out "$out" --set output.interval=1000 "$@" >"$log" 2>&1; then
    echo "run.sh: sph $scene failed, see the log:" >&2; tail -20 "$log" >&2; echo "- - -"; return
  fi
  local s; s=$(grep -m1 ' steps to t = ' "$log" | awk '{print $3}')
  grep -m1 ' steps to t = ' "$log" | sed 's/^/  /' >&2
  grep -m1 ' thread(s): ' "$log" | sed 's/^/  /' >&2
  grep -m1 ' thread(s): ' "$log" | awk -v s="$s" '{printf "%s %s %.2f\n", $1, $5, $12 / s}'
}

row() { # case "pysph-particles pysph-rate pysph-evals" sph-label "sph-particles sph-rate sph-evals"
  rows+=("$1 $2 $3 $4")
}

echo "load before: $(uptime)"
# Case by case, PySPH then the sph scenes, so that the two sides of a ratio run close together in time.
a40=0.00142875 # a / 40: 128,000 water particles (the scene's header)
p=$(pysph dam_break_3d dam_break_3d --max-steps 50)
row dam_break_3d "$p" dam_break_3d@a/40,50steps "$(sph dam_break_3d --set particles.0.spacing=$a40 \
  --set particles.1.spacing=$a40 --set scene.max_steps=50)"
row dam_break_3d "$p" dam_break_3d "$(sph dam_break_3d)"
p=$(pysph dam_break_2d dam_break_2d --tf 0.7)
row dam_break_2d "$p" dam_break_2d "$(sph dam_break_2d)"
p=$(pysph taylor_green taylor_green --scheme edac --nx 50 --re 100 --tf 0.5)
# The Eulerian scene is `taylor_green` and the particle-shifting one `taylor_green_shifting` since the scenes moved
# into group folders; a binary from before calls them taylor_green_eulerian and taylor_green.
tge=taylor_green tgs=taylor_green_shifting
"$SPH" info $tgs >/dev/null 2>&1 || tge=taylor_green_eulerian tgs=taylor_green
row taylor_green "$p" $tge,t=0.5 "$(sph $tge --set scene.end_time=0.5)"
row taylor_green "$p" $tgs,t=0.5 "$(sph $tgs --set scene.end_time=0.5)"
p=$(pysph sod_shocktube gas_dynamics.sod_shocktube --scheme tsph --nl 2560 --tf 0.2)
row sod_shocktube "$p" sod_shock_tube "$(sph sod_shock_tube)"
# Every spacing / 8 (fluid and walls alike, so the masses and the 8:1 jump stay as shipped): 2,848 + 352 fluid.
row sod_shocktube "$p" sod_shock_tube,dx/8 "$(sph sod_shock_tube --set particles.0.spacing=0.000234375 \
  --set particles.1.spacing=0.001875 --set particles.2.spacing=0.000234375 --set particles.3.spacing=0.001875)"
# sod_gradh (grad-h, viscosity switch: nearer TSPH) with every spacing / 4: PySPH's 2,560 + 320 on [-0.5, 0.5].
row sod_shocktube "$p" sod_gradh,dx/4 "$(sph sod_gradh --set particles.0.spacing=0.0001953125 \
  --set particles.1.spacing=0.0015625 --set particles.2.spacing=0.0001953125 --set particles.3.spacing=0.0015625)"
echo "load after: $(uptime)"

printf '\n%-14s %8s %11s %5s  %-27s %8s %11s %5s %9s\n' case "PySPH N" "PySPH p-s/s" "ev/st" "sph scene" "sph N" \
  "sph p-s/s" "ev/st" "sph/PySPH"
for r in "${rows[@]}"; do
  set -- $r
  printf '%-14s %8s %11s %5s  %-27s %8s %11s %5s %9s\n' "$1" "$2" "$3" "$4" "$5" "$6" "$7" "$8" \
    "$(awk -v a="$7" -v b="$3" 'BEGIN {if (a + 0 > 0 && b + 0 > 0) printf "%.2f", a / b; else print "-"}')"
done
