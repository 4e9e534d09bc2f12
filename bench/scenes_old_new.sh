#!/usr/bin/env bash
# The shipped scenes with two `sph` binaries in turn (an older build and this one), 3 rounds, on the same machine:
# prints scene, binary, threads and the run summary's particle-steps/s (docs/performance.md, The shipped scenes).
# Usage: OLD=path/to/old/sph NEW=./build/sph [T=2] bench/scenes_old_new.sh
set -u
: "${OLD:?set OLD to the older sph binary}" "${NEW:=./build/sph}"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() { # label binary scene args...
  local label=$1 bin=$2 scene=$3; shift 3
  local r=$(OMP_NUM_THREADS=${T:-2} $bin run $scene --out "$out" --set output.interval=1000 "$@" 2>&1 | grep -o "thread(s): [0-9.e+]* particle-steps/s" | awk '{print $2}')
  echo "$scene $label ${T:-2} $r"
}
for round in 1 2 3; do
  for b in old new; do bin=$OLD; [ $b = new ] && bin=$NEW
    run $b $bin dam_break_2d
    run $b $bin dam_break_3d --set particles.0.spacing=0.0009525 --set particles.1.spacing=0.0009525 --set scene.max_steps=6
    run $b $bin hydrostatic_tank_3d --set scene.max_steps=300
    run $b $bin taylor_green --set scene.max_steps=1500
    run $b $bin cavity_re100_wcsph --set scene.max_steps=1500
    run $b $bin poiseuille_2d --set scene.max_steps=3000
    run $b $bin dam_break_lobovsky --set scene.max_steps=1500
  done
done
