#!/usr/bin/env bash
# Installs what sph needs to build, test, benchmark and plot, from Debian packages only.
# As root it runs apt-get for whatever is missing; otherwise it prints the exact command to run.
# Usage: tools/setup.sh            (idempotent: does nothing when everything is there)
#        tools/setup.sh --mpi      (also what the distributed run needs: cmake -DSPH_MPI=ON, README "Several ranks")
set -euo pipefail

packages=(
  g++ make cmake pkg-config          # toolchain (OpenMP comes with g++)
  libeigen3-dev                      # Eigen
  libhdf5-dev                        # HDF5 output
  googletest libgtest-dev            # tests
  libbenchmark-dev                   # micro-benchmarks
  libnanoflann-dev                   # outside reference in the NNPS benchmark
  libtomlplusplus-dev                # scene files
  libcli11-dev                       # the sph command line
  libqhull-dev                       # convex hulls (the convex-hull neighbour shell)
  python3-numpy python3-matplotlib python3-h5py   # plots, run with /usr/bin/python3
)
if [ "${1:-}" = "--mpi" ]; then
  packages+=(libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev libhdf5-openmpi-dev)   # ranks, partition, parallel HDF5
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages: ${missing[*]}" >&2
  echo "setup: run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
