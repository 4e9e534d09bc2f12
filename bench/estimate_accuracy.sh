#!/usr/bin/env bash
# The scene estimate (scenes/scene_estimate.hpp) against what runs use: each row runs a shipped scene at a size for a
# few steps and prints the run summary's measured / estimated ratios of the peak resident memory (VmHWM less the
# resident memory before the build) and of the bytes on disk. The issue's bar: within 20 % (0.8 - 1.2).
# Usage: bench/estimate_accuracy.sh [SPH_EXECUTABLE] [WORK_DIR]      (default build/sph, /tmp/sph_estimate_accuracy)
# Environment: STEPS (default 5), OMP_NUM_THREADS (default 2).
set -u
sph=${1:-build/sph} work=${2:-/tmp/sph_estimate_accuracy}
steps=${STEPS:-5}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
mkdir -p "$work"
printf '%-22s %-8s %10s %10s %10s %6s %10s %10s %6s\n' scene size particles memory estimate ratio disk estimate ratio
run() {
  local scene=$1 label=$2
  shift 2
  local out="$work/$scene"
  rm -rf "$out"
  "$sph" run "$scene" --out "$out" --force --set scene.max_steps="$steps" "$@" >"$work/$scene.log" 2>&1 || {
    echo "$scene $label: exit $?: $(tail -3 "$work/$scene.log")"
    return
  }
  local n mem disk
  n=$(grep -oE '^  [0-9]+ particles' "$work/$scene.log" | grep -oE '[0-9]+')
  mem=$(grep -E '^  memory ' "$work/$scene.log" | sed -E 's/^  memory +(.*) peak resident above the start \(estimated (.*): measured \/ estimated (.*)\)$/\1|\2|\3/')
  disk=$(grep -E '^  output ' "$work/$scene.log" | sed -E 's/^  output +(.*) on disk \(estimated (.*) for .*: measured \/ estimated (.*)\)$/\1|\2|\3/')
  IFS='|' read -r m me mr <<<"$mem"
  IFS='|' read -r d de dr <<<"$disk"
  printf '%-22s %-8s %10s %10s %10s %6s %10s %10s %6s\n' "$scene" "$label" "$n" "$m" "$me" "$mr" "$d" "$de" "$dr"
  rm -rf "$out"
}
a20=0.0028575 a40=0.00142875 a60=0.0009525
run dam_break_3d "a/20" --set particles.0.spacing=$a20 --set particles.1.spacing=$a20
run dam_break_3d "a/40" --set particles.0.spacing=$a40 --set particles.1.spacing=$a40
run dam_break_3d "a/60" --set particles.0.spacing=$a60 --set particles.1.spacing=$a60
run hydrostatic_tank_3d "default"
run sedov_3d "default"
run sedov_3d "48^3" --set particles.0.spacing=0.0208333333333 --set particles.0.energy_deposit.radius=0.04
run gas_lattice_3d "default"
run taylor_green_tvf_lattice "default"
run sod_shock_tube "default"
run dam_break_2d "default"
run cavity_re100 "default"
