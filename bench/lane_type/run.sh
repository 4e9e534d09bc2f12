#!/usr/bin/env bash
# The lane type's benchmark (gcc_vectors.cpp says what it measures): sph's GCC-vector lanes against xsimd 8 on one
# kernel sum, AVX-512. Needs Debian's libxsimd-dev (not a dependency of the build). Usage: bench/lane_type/run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
flags=(-O3 -std=c++20 -ffp-contract=off -fno-math-errno -fno-trapping-math -Wno-psabi)
g++ "${flags[@]}" -mavx512f -mavx512bw -mavx512dq -mavx512vl -c "$here/xsimd_kernel.cpp" -o "$tmp/x.o"
g++ "${flags[@]}" -I"$root" "$here/gcc_vectors.cpp" "$tmp/x.o" -o "$tmp/lanes"
"$tmp/lanes"
