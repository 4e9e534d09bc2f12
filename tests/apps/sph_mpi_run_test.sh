#!/usr/bin/env bash
# End to end: `sph run` under mpirun (a build with SPH_MPI=ON). The 2-D dam break on 3 ranks writes the same snapshots
# as on one process, every dataset of every snapshot to the bit; a checkpoint written by 2 ranks continues on 3 ranks
# and on one process to the same final snapshot; a Verlet list and a k-d tree run as sorted cells, said once; what a
# distributed run refuses (mirror walls with multilevel cells, a missing checkpoint, one missing on some ranks only,
# another scene's) ends every rank with exit code 2 and one message; a rank killed part-way ends the launch with a
# non-zero exit code, never a hang; SIGTERM to mpirun writes the state reached and a checkpoint that continues the run;
# an unstable run exits 3 with its state flagged; [distributed]'s repartitions and rebuilds are logged.
# Usage: sph_mpi_run_test.sh SPH_EXECUTABLE MPIEXEC WORK_DIR
set -u
sph=$1 mpiexec=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
export OMPI_MCA_plm=isolated OMPI_MCA_btl_vader_single_copy_mechanism=none OMP_NUM_THREADS=1
mpi=("$mpiexec" --oversubscribe --allow-run-as-root -np 3)
short=(--set scene.end_time=0.02)

"${mpi[@]}" "$sph" run dam_break_2d --out "$work/ranks" "${short[@]}" >"$work/ranks.out" 2>"$work/ranks.err" \
  || fail "the run on 3 ranks exited $?: $(cat "$work/ranks.err")"
grep -q "3 rank(s)" "$work/ranks.err" || fail "the summary does not name the ranks: $(cat "$work/ranks.err")"
[ "$(grep -c "steps to t = 0.02" "$work/ranks.err")" -eq 1 ] || fail "the summary is not printed once: $(cat "$work/ranks.err")"
"$sph" run dam_break_2d --out "$work/one" "${short[@]}" --quiet || fail "the run in one process exited $?"

# same SNAPSHOTS_A SNAPSHOTS_B [last]: every dataset of every snapshot file (or of the last of each) to the bit.
same() {
/usr/bin/python3 - "$@" <<'PY'
import os, sys
import h5py
a, b = sys.argv[1], sys.argv[2]
snapshots = lambda d: sorted(n for n in os.listdir(d) if n.split(".")[0].isdigit())  # 000000.h5, ...; not the topology
names, others = snapshots(a), snapshots(b)
pairs = [(names[-1], others[-1])] if len(sys.argv) > 3 else list(zip(names, others))
if len(sys.argv) <= 3 and names != others:
    sys.exit(f"not the same snapshot files: {names} / {others}")
datasets, differ = 0, []
for x, y in pairs:
    with h5py.File(os.path.join(a, x)) as fa, h5py.File(os.path.join(b, y)) as fb:
        def visit(path, obj):
            global datasets
            if isinstance(obj, h5py.Dataset):
                datasets += 1
                u, v = obj[()], fb[path][()]
                if u.shape != v.shape or u.tobytes() != v.tobytes():
                    differ.append(f"{x}:{path}")
        fa.visititems(visit)
print(f"{len(pairs)} snapshot file(s), {datasets} datasets, {len(differ)} differ {differ[:5]}")
sys.exit(1 if differ or datasets == 0 else 0)
PY
}
same "$work/ranks/run.snapshots" "$work/one/run.snapshots" || fail "the snapshots on 3 ranks differ from one process's"

# A checkpoint written by 2 ranks at t = 0.01, continued to t = 0.02 on 3 ranks and on one process: the final
# snapshot of each is the uninterrupted run's.
mpi2=("$mpiexec" --oversubscribe --allow-run-as-root -np 2)
"${mpi2[@]}" "$sph" run dam_break_2d --out "$work/ck" --set scene.end_time=0.01 --set output.checkpoint_every=100000 \
  --quiet || fail "the checkpointing run on 2 ranks exited $?"
[ -s "$work/ck/checkpoint.h5" ] || fail "no checkpoint written by the distributed run"
"${mpi[@]}" "$sph" run dam_break_2d --out "$work/ck" "${short[@]}" --restart "$work/ck/checkpoint.h5" --quiet \
  2>"$work/ck3.err" || fail "the restart on 3 ranks exited $?: $(cat "$work/ck3.err")"
"$sph" run dam_break_2d --out "$work/ck1" "${short[@]}" --restart "$work/ck/checkpoint.h5" --quiet \
  2>"$work/ck1.err" || fail "the restart in one process exited $?: $(cat "$work/ck1.err")"
same "$work/one/run.snapshots" "$(ls -d "$work"/ck/run_from_step_*.snapshots)" last || fail "the restart on 3 ranks differs"
same "$work/one/run.snapshots" "$(ls -d "$work"/ck1/run_from_step_*.snapshots)" last || fail "the restart in one process differs"

"${mpi[@]}" "$sph" run hydrostatic_tank_2d_mirror --out "$work/refused" --set 'search.type="multilevel_cells"' \
  >"$work/refused.out" 2>"$work/refused.err"
rc=$?
[ $rc -eq 2 ] || fail "mirror walls with multilevel cells should exit 2, got $rc: $(cat "$work/refused.err")"
[ "$(grep -c "multilevel_cells" "$work/refused.err")" -eq 1 ] || fail "the refusal is not said once: $(cat "$work/refused.err")"
"${mpi[@]}" "$sph" run sod_gradh --out "$work/kd" --set 'search.type="kd_tree"' --set scene.end_time=0.01 \
  2>"$work/kd.err" || fail "sod_gradh on a k-d tree exited $?: $(cat "$work/kd.err")"
[ "$(grep -c '"kd_tree" runs as "sorted_cells"' "$work/kd.err")" -eq 1 ] || fail "the k-d tree's substitute is not said once"
"${mpi[@]}" "$sph" run sod_gradh --out "$work/verlet" --set scene.end_time=0.01 2>"$work/verlet.err" \
  || fail "sod_gradh as shipped (a Verlet list) exited $?: $(cat "$work/verlet.err")"
[ "$(grep -c 'runs as "sorted_cells"' "$work/verlet.err")" -eq 1 ] || fail "the Verlet list's substitute is not said once"
"${mpi[@]}" "$sph" run dam_break_2d --out "$work/restart" --restart "$work/none.h5" 2>"$work/restart.err"
[ $? -eq 2 ] || fail "a missing checkpoint should be refused with exit 2: $(cat "$work/restart.err")"
[ "$(grep -c "cannot restart" "$work/restart.err")" -eq 1 ] || fail "the refusal is not said once: $(cat "$work/restart.err")"
# A checkpoint that one rank cannot read (an MPMD launch: rank 0 is given the file, ranks 1 and 2 a missing one): every
# rank stops, with exit code 2 and the failing rank's message, said once.
"$mpiexec" --oversubscribe --allow-run-as-root -np 1 "$sph" run dam_break_2d --out "$work/one_rank" \
  --restart "$work/ck/checkpoint.h5" : -np 2 "$sph" run dam_break_2d --out "$work/one_rank" --restart "$work/none.h5" \
  2>"$work/one_rank.err"
[ $? -eq 2 ] || fail "a checkpoint unreadable on two of three ranks should end with exit 2: $(cat "$work/one_rank.err")"
[ "$(grep -c "cannot restart: rank 1 of 3: checkpoint .*none.h5.*: no such file" "$work/one_rank.err")" -eq 1 ] \
  || fail "the unreadable checkpoint is not named once, with its rank: $(cat "$work/one_rank.err")"
"${mpi[@]}" "$sph" run hydrostatic_tank_2d --out "$work/other" --restart "$work/ck/checkpoint.h5" 2>"$work/other.err"
[ $? -eq 2 ] || fail "another scene's checkpoint should be refused with exit 2: $(cat "$work/other.err")"
# An unstable run (the lecture's tube at 6x its stable step) on 3 ranks: exit 3, one message, and the state reached
# appended by the ranks together, flagged failed = 1 by rank 0.
"${mpi[@]}" "$sph" run shock_tube_liu --out "$work/unstable" --set time_step.dt=0.03 2>"$work/unstable.err"
rc=$?
[ $rc -eq 3 ] || fail "an unstable run should exit 3, got $rc: $(cat "$work/unstable.err")"
[ "$(grep -c "sph: unstable:" "$work/unstable.err")" -eq 1 ] || fail "the instability is not said once: $(cat "$work/unstable.err")"
/usr/bin/python3 - "$work/unstable/run.h5" <<'PY' || fail "the unstable run's last snapshot is not flagged failed = 1"
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    last = f["snapshots"][sorted(f["snapshots"])[-1]]
    sys.exit(0 if last.attrs.get("failed") == 1 and last["density"].shape[0] == 422 else 1)
PY

# [distributed]: a bound the work always exceeds cuts the partition again at every rebuild, a thin halo margin rebuilds
# often; sph run logs each repartition and, with each snapshot, the rebuilds and migrations since the last.
"${mpi2[@]}" "$sph" run dam_break_2d --out "$work/cuts" --set scene.end_time=0.01 \
  --set distributed.rebalance_imbalance=1.0001 --set distributed.halo_margin=0.02 2>"$work/cuts.err" \
  || fail "the run with [distributed] settings exited $?: $(cat "$work/cuts.err")"
grep -q "repartition at step .*rebalance_imbalance = 1.0001" "$work/cuts.err" || fail "no repartition logged: $(cat "$work/cuts.err")"
grep -q "snapshot 1: .*since the last: [1-9][0-9]* rebuilds of the domains, [0-9]* particles migrated" "$work/cuts.err" \
  || fail "the rebuilds and migrations are not logged with the snapshot: $(cat "$work/cuts.err")"

# SIGTERM to mpirun part-way: OpenMPI passes it on to the ranks odls_base_sigkill_timeout seconds later (5 here; its
# default, 1 s, would do for this scene but not on a loaded machine) and kills them as long after that. The ranks
# finish the step under way, agree, write the state reached (interrupted = 1) and a checkpoint, and exit 130; the
# checkpoint continues the run.
OMPI_MCA_odls_base_sigkill_timeout=5 "${mpi[@]}" "$sph" run dam_break_2d --out "$work/term" --set scene.end_time=5 \
  --quiet 2>"$work/term.err" &
launcher=$!
for _ in $(seq 1 600); do [ -s "$work/term/run.h5" ] && break; sleep 0.05; done
sleep 0.5
kill -TERM $launcher
for _ in $(seq 1 300); do kill -0 $launcher 2>/dev/null || break; sleep 0.1; done
if kill -0 $launcher 2>/dev/null; then kill -9 $launcher; fail "mpirun did not end within 30 s of SIGTERM"; fi
wait $launcher
[ $? -ne 0 ] || fail "an interrupted launch exited 0"
[ "$(grep -c "sph: interrupted at step" "$work/term.err")" -eq 1 ] || fail "the interruption is not said once: $(cat "$work/term.err")"
[ -s "$work/term/checkpoint.h5" ] || fail "no checkpoint after SIGTERM: $(cat "$work/term.err")"
/usr/bin/python3 - "$work/term/run.h5" <<'PY' || fail "the last snapshot is not flagged interrupted = 1"
import sys, h5py
with h5py.File(sys.argv[1]) as f:
    last = sorted(f["snapshots"])[-1]
    sys.exit(0 if f["snapshots"][last].attrs.get("interrupted") == 1 else 1)
PY
step=$(/usr/bin/python3 -c 'import sys, h5py; print(int(h5py.File(sys.argv[1]).attrs["step"]))' "$work/term/checkpoint.h5")
"${mpi2[@]}" "$sph" run dam_break_2d --out "$work/term" --set scene.end_time=5 --set scene.max_steps=$((step + 10)) \
  --restart "$work/term/checkpoint.h5" --quiet 2>"$work/term2.err" \
  || fail "the interrupted run does not continue from its checkpoint: $(cat "$work/term2.err")"

# A rank killed part-way: the launch ends (every rank, with a non-zero exit code) within a minute, never a hang.
"${mpi[@]}" "$sph" run dam_break_2d --out "$work/killed" --set scene.end_time=5 --quiet 2>"$work/killed.err" &
launcher=$!
for _ in $(seq 1 600); do [ -s "$work/killed/run.h5" ] && break; sleep 0.05; done
# The ranks are the launcher's children (plm=isolated); read from /proc, as procps may not be installed.
ranks=()
for stat in /proc/[0-9]*/stat; do
  read -r pid _ _ ppid _ <"$stat" 2>/dev/null || continue
  [ "$ppid" = "$launcher" ] && ranks+=("$pid")
done
[ ${#ranks[@]} -gt 0 ] || { kill -9 $launcher; fail "no rank process found under the launcher"; }
kill -9 "${ranks[-1]}"
for _ in $(seq 1 600); do kill -0 $launcher 2>/dev/null || break; sleep 0.1; done
if kill -0 $launcher 2>/dev/null; then
  kill -9 "${ranks[@]}" $launcher 2>/dev/null
  fail "the launch hung after a rank was killed"
fi
wait $launcher
rc=$?
[ $rc -ne 0 ] || fail "a launch with a killed rank exited 0"
echo "PASS"
