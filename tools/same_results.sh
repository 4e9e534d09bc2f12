#!/usr/bin/env bash
# Two sph binaries on every shipped scene, a few steps each, their final snapshots compared bit for bit (every dataset
# of the last snapshot file; attributes such as the run date are not compared). The check behind a structural change
# ("the same results as before"): an older build against this one, both reading this tree's scene files.
# Usage: tools/same_results.sh OLD_SPH NEW_SPH [STEPS=20]      (exit 1 and the differing scenes when any differ)
set -u
old=${1:?old sph binary} new=${2:?new sph binary} steps=${3:-20}
cd "$(dirname "$0")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
bad=0 n=0
for scene in scenes/*/*.toml; do
  name=$(basename "$scene" .toml)
  for b in old new; do
    bin=$old; [ $b = new ] && bin=$new
    OMP_NUM_THREADS=2 "$bin" run "$scene" --out "$work/$b/$name" --quiet --set scene.max_steps="$steps" \
      --set output.interval=1000 >"$work/$b.$name.log" 2>&1 || echo "$name: $b exited $? ($(tail -1 "$work/$b.$name.log"))"
  done
  n=$((n + 1))
  /usr/bin/python3 - "$work/old/$name" "$work/new/$name" "$name" <<'PY' || bad=$((bad + 1))
import glob, os, sys
import h5py, numpy as np
old, new, name = sys.argv[1:]
def last(d):
    files = sorted(f for f in glob.glob(os.path.join(d, "*.snapshots", "[0-9]*.h5")))
    return files[-1] if files else None
a, b = last(old), last(new)
if not a or not b:
    sys.exit(print(f"{name}: no snapshot ({a}, {b})") or 1)
da, db = {}, {}
for f, d in ((a, da), (b, db)):
    with h5py.File(f, "r") as h:
        h.visititems(lambda k, o: d.__setitem__(k, o[()]) if isinstance(o, h5py.Dataset) else None)
diff = sorted(k for k in set(da) | set(db) if k not in da or k not in db or not np.array_equal(da[k], db[k], equal_nan=True))
if diff:
    sys.exit(print(f"{name}: differs in {', '.join(diff)}") or 1)
print(f"{name}: identical ({len(da)} datasets, {os.path.basename(b)})")
PY
done
echo "same_results: $((n - bad)) of $n scenes identical"
[ "$bad" -eq 0 ]
