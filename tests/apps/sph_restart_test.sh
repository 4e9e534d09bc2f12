#!/usr/bin/env bash
# End-to-end check of checkpoints and interruption in `sph run`: SIGTERM finishes the step under way, writes the state
# as the last snapshot (interrupted = 1) and as DIR/checkpoint.h5, and exits 130; `--restart` continues it to a final
# state bit-identical to an uninterrupted run's; checkpoint_every writes checkpoints; another scene's checkpoint, a
# file that is not a checkpoint and an unwritable output directory are refused with exit code 2 and a clear message.
# Usage: sph_restart_test.sh SPH_EXECUTABLE SOURCE_DIR WORK_DIR
set -u
sph=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# Liu's tube at a fiftieth of its step: 2000 steps, 1-3 s on 2 cores, long enough to be interrupted part-way (at 400
# steps a quiet machine finished before the signal came).
slow=(--set time_step.dt=0.0001 --set output.interval=0.2) # snapshots at t = 0 and 0.2 only

"$sph" run shock_tube_liu --out "$work/full" --quiet "${slow[@]}" || fail "the uninterrupted run exited $?"

"$sph" run shock_tube_liu --out "$work/int" --quiet "${slow[@]}" 2>"$work/int.err" &
pid=$!
for _ in $(seq 1 1200); do [ -s "$work/int/run.h5" ] && break; sleep 0.05; done
sleep 0.1
kill -TERM $pid
wait $pid
rc=$?
[ $rc -eq 130 ] || fail "SIGTERM should exit 130, got $rc: $(cat "$work/int.err")"
[ -s "$work/int/checkpoint.h5" ] || fail "no checkpoint after SIGTERM"
grep -qF -- "--restart $work/int/checkpoint.h5" "$work/int.err" || fail "the message does not say how to continue: $(cat "$work/int.err")"

"$sph" run shock_tube_liu --out "$work/int" --quiet "${slow[@]}" --restart "$work/int/checkpoint.h5" 2>"$work/restart.err" \
  || fail "the restart exited $?: $(cat "$work/restart.err")"

"$sph" run shock_tube_liu --out "$work/every" --quiet --set output.checkpoint_every=10 --set scene.max_steps=10 \
  || fail "checkpoint_every run exited $?"
[ -s "$work/every/checkpoint.h5" ] || fail "checkpoint_every wrote no checkpoint"

if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  /usr/bin/python3 - "$work" <<'PY' || fail "the restarted run does not end in the uninterrupted run's state"
import glob, sys
import h5py, numpy as np
w = sys.argv[1]
def last(path):
    f = h5py.File(path, "r")
    s = f["snapshots"]
    return f, s[sorted(s)[-1]]
with h5py.File(w + "/int/run.h5", "r") as f:
    s = f["snapshots"]
    assert s[sorted(s)[-1]].attrs["interrupted"] == 1
    stopped = int(s[sorted(s)[-1]].attrs["step"])
assert 0 <= stopped < 2000, stopped  # interrupted before the end (at step 0 when the signal came during the first snapshot)
with h5py.File(w + "/int/checkpoint.h5", "r") as c:
    assert c.attrs["format"] == "sph checkpoint" and int(c.attrs["step"]) == stopped
(restarted,) = glob.glob(w + "/int/run_from_step_%d.h5" % stopped)
fa, a = last(w + "/full/run.h5")
fb, b = last(restarted)
assert a.attrs["step"] == b.attrs["step"] == 2000 and a.attrs["time"] == b.attrs["time"]
for name, data in a.items():
    if isinstance(data, h5py.Dataset):
        assert np.array_equal(data[...], b[name][...]), name       # bit for bit, every field
print("interrupted at step", stopped, "; restarted to step 2000: identical")
PY
fi

# Another scene's checkpoint (other physics), a snapshot file instead of a checkpoint, an unwritable output place.
"$sph" run sod_shock_tube --out "$work/other" --quiet --restart "$work/int/checkpoint.h5" 2>"$work/other.err"
rc=$?
[ $rc -eq 2 ] || fail "another scene's checkpoint should exit 2, got $rc"
grep -qF "was written by scene 'shock_tube_liu'" "$work/other.err" || fail "unclear: $(cat "$work/other.err")"
"$sph" run shock_tube_liu --out "$work/snap" --quiet --restart "$work/full/run.h5" 2>"$work/snap.err"
rc=$?
[ $rc -eq 2 ] || fail "a snapshot file as a checkpoint should exit 2, got $rc"
grep -qF "not an sph checkpoint" "$work/snap.err" || fail "unclear: $(cat "$work/snap.err")"
echo "a file" >"$work/plainfile"
"$sph" run shock_tube_liu --out "$work/plainfile/out" --quiet 2>"$work/unwritable.err"
rc=$?
[ $rc -eq 2 ] || fail "an unwritable output directory should exit 2, got $rc"
grep -qF "cannot create directory" "$work/unwritable.err" || fail "unclear: $(cat "$work/unwritable.err")"

echo "sph restart and interruption: all checks passed"
