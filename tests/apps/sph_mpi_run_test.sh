#!/usr/bin/env bash
# End to end: `sph run` under mpirun (a build with SPH_MPI=ON). The 2-D dam break on 3 ranks writes the same snapshots
# as on one process, every dataset of every snapshot to the bit; what a distributed run refuses (a Verlet-list scene,
# --restart) ends every rank with exit code 2 and one message.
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

/usr/bin/python3 - "$work/ranks" "$work/one" <<'PY' || fail "the snapshots differ"
import os, sys
import h5py, numpy as np
a, b = sys.argv[1], sys.argv[2]
names = sorted(os.listdir(os.path.join(a, "run.snapshots")))
assert names == sorted(os.listdir(os.path.join(b, "run.snapshots"))), "not the same snapshot files"
datasets, differ = 0, []
for name in names:
    with h5py.File(os.path.join(a, "run.snapshots", name)) as fa, h5py.File(os.path.join(b, "run.snapshots", name)) as fb:
        def visit(path, obj):
            global datasets
            if isinstance(obj, h5py.Dataset):
                datasets += 1
                x, y = obj[()], fb[path][()]
                if x.shape != y.shape or x.tobytes() != y.tobytes():
                    differ.append(f"{name}:{path}")
        fa.visititems(visit)
print(f"{len(names)} snapshot files, {datasets} datasets, {len(differ)} differ")
sys.exit(1 if differ or datasets == 0 else 0)
PY

"${mpi[@]}" "$sph" run sod_gradh --out "$work/verlet" >"$work/verlet.out" 2>"$work/verlet.err"
rc=$?
[ $rc -eq 2 ] || fail "a Verlet-list scene should exit 2, got $rc: $(cat "$work/verlet.err")"
[ "$(grep -c "verlet_list" "$work/verlet.err")" -eq 1 ] || fail "the refusal is not said once: $(cat "$work/verlet.err")"
"${mpi[@]}" "$sph" run dam_break_2d --out "$work/restart" --restart "$work/none.h5" 2>"$work/restart.err"
[ $? -eq 2 ] || fail "--restart should be refused with exit 2: $(cat "$work/restart.err")"
grep -q "cannot restart" "$work/restart.err" || fail "the refusal does not say why: $(cat "$work/restart.err")"
echo "PASS"
