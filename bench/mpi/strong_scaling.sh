#!/usr/bin/env bash
# Strong scaling of docs/distributed.md ("What it costs"): the 3-D dam break at a/60 (914,706 particles) and Sedov at
# 100^3 (10^6), each in one process on 1 thread, distributed on 1 rank, in one process on 2 threads and on 2 ranks x 1
# thread, one after another (sph_mpi_bench: the median of 3 rounds of 3 steps; the distributed runs print the parts
# of a step rank by rank). Needs a build with SPH_MPI=ON. Usage: bench/mpi/strong_scaling.sh [BUILD_DIR=build]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
export OMPI_MCA_plm=isolated OMPI_MCA_btl_vader_single_copy_mechanism=none
M=(mpirun --oversubscribe --allow-run-as-root --bind-to none)
dam=(dam_break_3d 3 particles.0.spacing=0.0009525 particles.1.spacing=0.0009525)
sedov=(sedov_3d 3 particles.0.spacing=0.01)
for scene in dam sedov; do
  declare -n args=$scene
  echo "=== ${args[*]}"
  OMP_NUM_THREADS=1 "${M[@]}" -np 1 "$build/sph_mpi_bench" "${args[@]}" --shared
  OMP_NUM_THREADS=1 "${M[@]}" -np 1 "$build/sph_mpi_bench" "${args[@]}"
  OMP_NUM_THREADS=2 "${M[@]}" -np 1 "$build/sph_mpi_bench" "${args[@]}" --shared
  OMP_NUM_THREADS=1 "${M[@]}" -np 2 "$build/sph_mpi_bench" "${args[@]}"
done
