#!/usr/bin/env bash
# End-to-end check of the sph command: a run writes HDF5 + XDMF that the plot script reads; bad input is exit 2
# with the key named; list and info work. Usage: sph_cli_test.sh SPH_EXECUTABLE SOURCE_DIR WORK_DIR
set -u
sph=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$sph" run shock_tube_liu --out "$work/liu" --quiet || fail "sph run shock_tube_liu exited $?"
[ -s "$work/liu/run.h5" ] || fail "no run.h5"
[ -s "$work/liu/run.xmf" ] || fail "no run.xmf"
[ -s "$work/liu/run.snapshots/000000.h5" ] || fail "no run.snapshots/000000.h5"
grep -q '<Grid' "$work/liu/run.xmf" || fail "run.xmf has no grids"
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import h5py, matplotlib' 2>/dev/null; then
  /usr/bin/python3 "$src/tools/plot_shock_tube.py" "$work/liu" >/dev/null || fail "plot_shock_tube.py failed"
  [ -s "$work/liu/shock_tube.png" ] || fail "no shock_tube.png"
fi

"$sph" run shock_tube_liu --out "$work/bad" --set kernal.type=gaussian 2>"$work/bad.err"
rc=$?
[ $rc -eq 2 ] || fail "an unknown key should exit 2, got $rc"
grep -q "kernal" "$work/bad.err" || fail "the error does not name the key: $(cat "$work/bad.err")"

"$sph" run "$work/missing.toml" 2>/dev/null
[ $? -eq 2 ] || fail "a missing scene file should exit 2"

# Errors found only when the simulation is built are placed in the file too: a pass reading a field nothing
# provides (at its [[passes]] line) and a particle outside the domain (at its [[particles]] line).
cat >"$work/late.toml" <<'TOML'
[scene]
dimension = 1
end_time = 0.1
[time_step]
dt = 0.001
[domain]
lo = [0.0]
hi = [1.0]
[[particles]]
lo = [0.0]
hi = [1.0]
spacing = 0.1
density = 1.0
smoothing_length = 0.2
[[passes]]
type = "summation_density"

[[passes]]
type = "momentum"
TOML
"$sph" run "$work/late.toml" --out "$work/late" 2>"$work/late.err"
[ $? -eq 2 ] || fail "a pipeline error should exit 2"
grep -qF "late.toml:18: scene 'late': pass 1 ('momentum') reads 'pressure'" "$work/late.err" \
  || fail "the pipeline error is not placed at passes[1]'s line: $(cat "$work/late.err")"
"$sph" run "$work/late.toml" --out "$work/late" --set domain.hi=[0.5] 2>"$work/late.err"
grep -qF "late.toml:9: scene 'late': particles[0]: particle 5 at x[0] = 0.55 lies outside the [domain]" "$work/late.err" \
  || fail "the domain error is not placed at particles[0]'s line: $(cat "$work/late.err")"

"$sph" list >"$work/list.txt" || fail "sph list exited $?"
grep -q '^  shock_tube_liu ' "$work/list.txt" || fail "sph list does not show shock_tube_liu: $(cat "$work/list.txt")"
# sph list groups the scenes by their folder, each under its title, the failure gallery last.
for g in water walls gas lecture failures; do
  grep -q "(scenes/$g)\$" "$work/list.txt" || fail "sph list has no heading for scenes/$g: $(cat "$work/list.txt")"
done
[ "$(grep -c '(scenes/' "$work/list.txt")" -eq 5 ] || fail "sph list: not 5 group headings: $(cat "$work/list.txt")"
tail -n +"$(grep -n '(scenes/failures)$' "$work/list.txt" | cut -d: -f1)" "$work/list.txt" | grep -q '^  taylor_green_wcsph ' \
  || fail "sph list: taylor_green_wcsph is not under the failure gallery: $(cat "$work/list.txt")"
"$sph" info sod_shock_tube --set time_step.cfl=0.2 | grep -q "particles" || fail "sph info prints no particle count"

# Every shipped scene: sph info works, and each pass line is "N. name" or "N. name (parameters)" with key=value in
# the parameters (every pass describes itself; a pass without parameters prints its name only).
for scene in "$src"/scenes/*/*.toml; do
  name=$(basename "$scene" .toml)
  "$sph" info "$scene" >"$work/info_$name.txt" 2>&1 || fail "sph info $name exited $?: $(cat "$work/info_$name.txt")"
  grep -Eq '^passes +1\. ' "$work/info_$name.txt" || fail "sph info $name lists no passes"
  grep -E '^(passes)? +[0-9]+\. ' "$work/info_$name.txt" | grep -E '\(' | grep -vq '=' \
    && fail "sph info $name: a pass's parameters without key=value: $(cat "$work/info_$name.txt")"
  # --passes-toml: one [[passes]] block per pass line (tests/scenes/pass_round_trip_test.cpp reads them back).
  "$sph" info "$scene" --passes-toml >"$work/passes_$name.toml" 2>&1 \
    || fail "sph info $name --passes-toml exited $?: $(cat "$work/passes_$name.toml")"
  [ "$(grep -c '^\[\[passes\]\]$' "$work/passes_$name.toml")" -eq "$(grep -Ec '^(passes)? +[0-9]+\. ' "$work/info_$name.txt")" ] \
    || fail "sph info $name --passes-toml: not one block per pass: $(cat "$work/passes_$name.toml")"
done
"$sph" info sod_shock_tube --passes-toml --build >/dev/null 2>&1
[ $? -eq 2 ] || fail "sph info --passes-toml --build should be refused (exit 2)"

# A time step 6x the stable-step estimate: the run blows up, a health check of the engine stops it with exit code 3
# and the cause named, and the snapshots written before stay readable (h5py; every dataset the XDMF names exists).
"$sph" run shock_tube_liu --out "$work/unstable" --quiet --set time_step.dt=0.02 --set output.interval=0.02 \
  2>"$work/unstable.err"
rc=$?
[ $rc -eq 3 ] || fail "an unstable run should exit 3, got $rc: $(cat "$work/unstable.err")"
for text in "became unstable" "the total energy" "particle id" "lower time_step.dt" \
  "the last good state is snapshot 1 (step 1, t = 0.02)"; do
  grep -qF "$text" "$work/unstable.err" || fail "the unstable run's message lacks '$text': $(cat "$work/unstable.err")"
done
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null; then
  /usr/bin/python3 - "$work/unstable" <<'EOF' || fail "the unstable run's output is not readable as expected"
import os, re, sys
import h5py, numpy as np
d = os.path.abspath(sys.argv[1])
with h5py.File(d + "/run.h5", "r") as f:
    snaps = sorted(f["snapshots"])
    assert len(snaps) == 3, snaps                      # t = 0, the last good state (t = 0.02), the failed state
    good = f["snapshots"][snaps[1]]
    assert "failed" not in good.attrs and abs(good.attrs["time"] - 0.02) < 1e-12, dict(good.attrs)
    for name, data in good.items():
        if isinstance(data, h5py.Dataset):
            assert np.all(np.isfinite(data[...])), name
    assert f["snapshots"][snaps[2]].attrs["failed"] == 1
    # The XDMF names each snapshot's own file (run.snapshots/NNNNNN.h5:/field), the same data run.h5 links in.
    items = re.findall(r">(run\.snapshots/[^:<]+):(/[^<]+)</DataItem>", open(d + "/run.xmf").read())
    assert any(name == "run.snapshots/%s.h5" % snaps[1] for name, _ in items), items[:3]
    for name, path in items:
        with h5py.File(d + "/" + name, "r") as g:
            assert path in g, (name, path)
        stem = name.split("/")[1][:-3]
        assert (("/xdmf" + path) if stem.startswith("polyvertex_") else ("/snapshots/" + stem + path)) in f, name
    # run.h5 links each snapshot's file by a name relative to its own directory: it reads from any working directory.
    assert f["snapshots"].get(snaps[1], getlink=True).filename == "run.snapshots/%s.h5" % snaps[1]
os.chdir("/")
with h5py.File(os.path.relpath(d + "/run.h5"), "r") as f:
    assert [s.attrs["step"] for s in f["snapshots"].values()][1] == 1
    assert f["snapshots"][snaps[1]]["density"].shape == f["snapshots"][snaps[1]]["id"].shape
EOF
fi

echo "sph command: all checks passed"
