#!/usr/bin/env bash
# Issue 18's fast-path check: every shipped scene's pair interactions/s (its whole step as shipped) against the best
# fused kernel's rate at the same dimension, particle count and row length (bench/fast_path_bench.cpp, BM_FastPath),
# and the list of the scenes below half of it. Exit status 1 when any scene is below half, 0 when none is.
#
# Usage: bench/fast_path_check.sh [path/to/sph_bench] [extra benchmark flags]   (default ./build/sph_bench; about 2 min)
# OMP_NUM_THREADS=2 and OMP_WAIT_POLICY=PASSIVE unless set (on a shared machine a spinning thread waits out its
# descheduled partner's time slice, and the small scenes' figures then mean nothing).
set -eu
BENCH=${1:-./build/sph_bench}
shift $(( $# > 0 ? 1 : 0 ))
[ -x "$BENCH" ] || { echo "fast_path_check.sh: no sph_bench at $BENCH" >&2; exit 2; }
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
json=$(mktemp)
trap 'rm -f "$json"' EXIT
"$BENCH" --benchmark_filter='BM_FastPath/' --benchmark_format=json "$@" >"$json"
/usr/bin/python3 - "$json" <<'PY'
import json, sys
runs = json.load(open(sys.argv[1]))["benchmarks"]
rows, failed = [], []
for r in runs:
    name = r["name"].split("/")[1]
    if r.get("error_occurred"):
        failed.append((name, r.get("error_message", "")))
        continue
    share = r["scene-pairs/s"] / r["fused-pairs/s"] if r["fused-pairs/s"] > 0 else 0.0
    rows.append((share, name, r))
rows.sort()
print(f"{'scene':32} {'particles':>9} {'threads':>7} {'row':>6} {'scene pairs/s':>13} {'fused pairs/s':>13} {'share':>6}")
for share, name, r in rows:
    print(f"{name:32} {r['particles']:9.0f} {r['threads']:7.0f} {r['row']:6.1f} {r['scene-pairs/s']:13.3e} "
          f"{r['fused-pairs/s']:13.3e} {share:6.2f}")
for name, why in failed:
    print(f"{name:32} did not run: {why}")
below = [name for share, name, _ in rows if share < 0.5]
print(f"\n{len(below)} of {len(rows)} scenes below half of the fused kernel's rate" + (": " + ", ".join(below) if below else ""))
sys.exit(1 if below else 0)
PY
