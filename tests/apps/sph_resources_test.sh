#!/usr/bin/env bash
# The scene estimate at the command line: sph info answers from the scene alone (fast at any size) and --build adds
# the built figures; sph run refuses, with exit 2 and before it writes anything, a scene whose estimated memory or
# output exceeds what the machine has (faked here with SPH_MEMORY_AVAILABLE / SPH_DISK_AVAILABLE, bytes), names the
# numbers and the fix, and --force goes on; off a terminal the construction reports one line per phase; a finished
# run compares its peak memory and its output on disk with the estimate.
# Usage: sph_resources_test.sh SPH_EXECUTABLE SOURCE_DIR WORK_DIR
set -u
sph=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# One refusal (or its --force) per row: name, expected exit code, environment, extra arguments, texts of stderr.
row() {
  local name=$1 rc=$2 env=$3 args=$4 texts=$5
  # shellcheck disable=SC2086
  env $env "$sph" run shock_tube_liu --out "$work/$name" $args >"$work/$name.out" 2>"$work/$name.err"
  local got=$?
  [ $got -eq "$rc" ] || fail "$name: exit $got, expected $rc: $(cat "$work/$name.err")"
  IFS=';' read -ra parts <<<"$texts"
  for t in "${parts[@]}"; do
    grep -qF -- "$t" "$work/$name.err" || fail "$name: '$t' not in: $(cat "$work/$name.err")"
  done
  if [ "$rc" -eq 2 ]; then [ ! -e "$work/$name" ] || fail "$name: a refused run created its output directory"; fi
}
row memory_refused 2 "SPH_MEMORY_AVAILABLE=6800000" "--quiet" \
  "needs about;of memory for 422 particles;more than 85 % of the 6.48 MiB available (SPH_MEMORY_AVAILABLE);the largest spacing that fits is about;--set particles.0.spacing=;--force"
row memory_none_fits 2 "SPH_MEMORY_AVAILABLE=10000" "--quiet" "of the 9.77 kiB available;no resolution fits;--force"
row memory_forced 0 "SPH_MEMORY_AVAILABLE=10000" "--force" "sph: shock_tube_liu: 40 steps"
row disk_refused 2 "SPH_DISK_AVAILABLE=10000" "--quiet" \
  "writes about;of output (5 snapshot(s) of;more than 95 % of the 9.77 kiB free for;(SPH_DISK_AVAILABLE);output.interval;--force"
row disk_forced 0 "SPH_DISK_AVAILABLE=10000" "--force --quiet" ""
row enough 0 "SPH_MEMORY_AVAILABLE=1e12 SPH_DISK_AVAILABLE=1e12" "" "sph: parse;sph: particles;sph: first evaluation"

# The disk check counts as free the earlier run's output that a run replaces (its snapshots, run file and XDMF), and
# not on a restart: with room for half the output, a fresh directory is refused and one holding that output is not.
"$sph" run shock_tube_liu --out "$work/replaced" --quiet >/dev/null 2>&1 || fail "replaced: the first run failed"
old=$(du -sb "$work/replaced" | cut -f1)
env SPH_DISK_AVAILABLE=$((old / 2)) "$sph" run shock_tube_liu --out "$work/fresh_half" --quiet >/dev/null 2>&1
[ $? -eq 2 ] || fail "fresh_half: a run with room for half its output was not refused"
env SPH_DISK_AVAILABLE=$((old / 2)) "$sph" run shock_tube_liu --out "$work/replaced" --quiet >"$work/replaced.out" \
  2>"$work/replaced.err" || fail "replaced: the earlier output it replaces was not counted: $(cat "$work/replaced.err")"

# A run expected to take longer than SPH_LONG_RUN_SECONDS (180 s unless set) says so after its first 3 steps.
env SPH_LONG_RUN_SECONDS=0 "$sph" run shock_tube_liu --out "$work/long" >/dev/null 2>"$work/long.err" \
  || fail "long: exit $?: $(cat "$work/long.err")"
grep -Eq '^sph: shock_tube_liu: expected to take about .* more: ~37 steps x .* per step \(the first 3\)$' \
  "$work/long.err" || fail "long: no long-run notice: $(cat "$work/long.err")"
grep -q 'expected to take about' "$work/enough.err" && fail "enough: a run of a second announced itself as long"

# On a terminal (script(1) gives the run one) a phase shows its share done as it goes: the particle blocks, the
# relaxation's iterations. A machine that cannot open a pseudo-terminal (a chroot or container without /dev/pts)
# skips these checks, saying so, rather than failing on what it cannot provide.
if script -qec true /dev/null >/dev/null 2>&1; then
  script -qec "$sph run taylor_green_tvf_kgc --out $work/tty --set scene.max_steps=1" /dev/null >"$work/tty.txt" 2>&1 \
    || fail "tty: exit $?: $(tr '\r' '\n' <"$work/tty.txt" | tail -3)"
  for t in "particles 100 % ..." "relaxation [0-9]+ % ..." "relaxation [0-9.]+ m?s"; do
    tr '\r' '\n' <"$work/tty.txt" | grep -Eq "$t" || fail "tty: no '$t' in: $(tr '\r' '\n' <"$work/tty.txt" | head -20)"
  done
else
  echo "sph_resources: terminal checks skipped: script(1) cannot open a pseudo-terminal here ($(script -qec true /dev/null 2>&1 | head -1))"
fi

# Off a terminal: one line per construction phase, then the run; the summary holds the measured memory and output.
grep -Eq '^sph: first evaluation [0-9.]+ (s|ms)' "$work/enough.err" || fail "no phase line: $(cat "$work/enough.err")"
grep -qF "peak resident above the start (estimated" "$work/enough.err" || fail "no memory line: $(cat "$work/enough.err")"
grep -qF "on disk (estimated" "$work/enough.err" || fail "no output line: $(cat "$work/enough.err")"

# sph info at about 24 million particles (the 3-D dam break at a / 200) answers from the scene alone in well under a
# second; --build adds the built figures on a small scene.
start=$(date +%s%N)
"$sph" info dam_break_3d --set particles.0.spacing=0.00028575 --set particles.1.spacing=0.00028575 \
  >"$work/info_big.txt" 2>&1 || fail "sph info at a/200 exited $?: $(cat "$work/info_big.txt")"
ms=$((($(date +%s%N) - start) / 1000000))
[ $ms -lt 1000 ] || fail "sph info at a/200 took $ms ms"
grep -Eq '^particles +2[0-9]{7} ' "$work/info_big.txt" || fail "no 2x million particles: $(cat "$work/info_big.txt")"
grep -q '^memory .*estimated at the peak' "$work/info_big.txt" || fail "no memory estimate: $(cat "$work/info_big.txt")"
"$sph" info shock_tube_liu --build >"$work/info_build.txt" 2>&1 || fail "sph info --build exited $?"
grep -q '^built  *422 particles' "$work/info_build.txt" || fail "no built line: $(cat "$work/info_build.txt")"

# The estimate against what runs use (bench/estimate_accuracy.sh has more rows): the peak resident memory above the
# start and the bytes on disk within 20 % (the issue's bar), on a 3-D water scene with walls and a 3-D gas scene.
accuracy() {
  local scene=$1
  shift
  "$sph" run "$scene" --out "$work/acc_$scene" --set scene.max_steps=3 "$@" >"$work/acc_$scene.log" 2>&1 \
    || fail "$scene: exit $?: $(cat "$work/acc_$scene.log")"
  for what in memory output; do
    ratio=$(grep -E "^  $what " "$work/acc_$scene.log" | grep -oE 'measured / estimated [0-9.]+' | grep -oE '[0-9.]+$')
    [ -n "$ratio" ] || fail "$scene: no $what ratio: $(cat "$work/acc_$scene.log")"
    awk -v r="$ratio" 'BEGIN { exit !(r >= 0.8 && r <= 1.2) }' || fail "$scene: $what measured / estimated = $ratio"
    echo "$scene: $what measured / estimated = $ratio"
  done
}
accuracy dam_break_3d
accuracy sedov_3d

echo "sph resources: all checks passed ($ms ms for sph info at 24 million particles)"
