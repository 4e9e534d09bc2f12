#!/usr/bin/env bash
# Formatting is part of the build's contract: every tracked C++ source must be what clang-format (14, the
# .clang-format at the root) makes of it. Usage: tools/check-format.sh          (exit 1 and the files on drift)
#                                                 tools/check-format.sh --fix    (formats them in place)
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.inc')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
drift=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || drift+=("$f")
done
if [ ${#drift[@]} -ne 0 ]; then
  echo "check-format: ${#drift[@]} file(s) differ from clang-format's output; run tools/check-format.sh --fix:" >&2
  printf '  %s\n' "${drift[@]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted"
