#!/usr/bin/env bash
# End to end: `sph run` under mpirun (a build with SPH_MPI=ON). The 2-D dam break on 3 ranks writes the same snapshots
# as on one process, every dataset of every snapshot to the bit; a checkpoint written by 2 ranks continues on 3 ranks
# and on one process to the same final snapshot; a Verlet list runs as sorted cells, said once; what a distributed run
# refuses (a k-d tree, a missing checkpoint, one missing on some ranks only, another scene's) ends every rank with exit code 2 and one message; a rank
# killed part-way ends the launch with a non-zero exit code, never a hang.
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

"${mpi[@]}" "$sph" run sod_gradh --out "$work/kd" --set 'search.type="kd_tree"' >"$work/kd.out" 2>"$work/kd.err"
rc=$?
[ $rc -eq 2 ] || fail "a k-d tree scene should exit 2, got $rc: $(cat "$work/kd.err")"
[ "$(grep -c "kd_tree" "$work/kd.err")" -eq 1 ] || fail "the refusal is not said once: $(cat "$work/kd.err")"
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
