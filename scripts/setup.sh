#!/usr/bin/env bash
# Installs the Debian 12 packages sspc builds with, then configures and builds
# it (Release, warnings as errors) in ./build. Safe to run again: apt and
# cmake skip what is done.
#
#   scripts/setup.sh           the command line only, build/tools/sspc: what
#                              the demo needs, in a few minutes
#   scripts/setup.sh --tests   also the test suites, the libFuzzer targets
#                              (clang, with AddressSanitizer and UBSan, in
#                              ./build-fuzz, run by ./build's ctest under the
#                              label "fuzz"), the Python module and the MPI job
set -euo pipefail
cd "$(dirname "$0")/.."

tests=0
case "${1:-}" in
  "") ;;
  --tests) tests=1 ;;
  *) echo "usage: scripts/setup.sh [--tests]" >&2; exit 2 ;;
esac

packages=(cmake g++ make pkg-config libeigen3-dev libtbb-dev libzstd-dev
          libnanoflann-dev libcli11-dev libxxhash-dev libpng-dev)
# catch2 for the suites; clang and libclang-rt-dev (libFuzzer and the
# sanitizer runtimes) for the fuzz targets, llvm for llvm-symbolizer, which
# puts names in their reports; pybind11-dev, python3-numpy and python3-pytest
# for the Python module and its tests; libopenmpi-dev and openmpi-bin
# (mpirun) for the MPI job.
((tests)) && packages+=(catch2 clang libclang-rt-dev llvm
                        pybind11-dev python3-numpy python3-pytest
                        libopenmpi-dev openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
fi

if ((!tests)); then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSSPC_WERROR=ON \
        -DSSPC_BUILD_TESTS=OFF -DSSPC_BUILD_PYTHON=OFF -DSSPC_MPI=OFF
  cmake --build build -j"$(nproc)" --target sspc
  exit 0
fi

# Only the fuzz targets and the libraries they link: the tools, tests and
# benchmarks are built once, by g++, below.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
      -DSSPC_BUILD_FUZZERS=ON -DSSPC_BUILD_TESTS=OFF -DSSPC_BUILD_PYTHON=OFF -DSSPC_MPI=OFF
cmake --build build-fuzz -j"$(nproc)" --target sspc_fuzzers

# Warnings are errors here: this is the build the tests and CI check.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSSPC_FUZZ_BUILD_DIR="$PWD/build-fuzz" -DSSPC_WERROR=ON \
      -DSSPC_BUILD_TESTS=ON -DSSPC_BUILD_PYTHON=ON -DSSPC_MPI=ON
cmake --build build -j"$(nproc)"

# Debian's python3 (the one with python3-numpy) finds the module built in
# build/python through a .pth file in this user's site-packages.
site=$(/usr/bin/python3 -m site --user-site)
mkdir -p "$site"
echo "$PWD/build/python" > "$site/sspc.pth"
