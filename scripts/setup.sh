#!/usr/bin/env bash
# Installs the Debian 12 packages sspc builds with, then configures and builds
# it (Release) in ./build, and its libFuzzer targets (clang, Release with
# AddressSanitizer and UBSan) in ./build-fuzz, which ./build's ctest runs
# (label "fuzz"). Safe to run again: apt and cmake skip what is done.
set -euo pipefail
cd "$(dirname "$0")/.."

# clang and libclang-rt-dev (libFuzzer and the sanitizer runtimes) for the
# fuzz targets; llvm for llvm-symbolizer, which puts names in their reports.
packages=(cmake g++ make pkg-config libeigen3-dev libtbb-dev libzstd-dev
          libnanoflann-dev catch2 libcli11-dev libxxhash-dev
          clang libclang-rt-dev llvm)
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

# Only the fuzz targets and the libraries they link: the tools, tests and
# benchmarks are built once, by g++, below.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++ \
      -DSSPC_BUILD_FUZZERS=ON -DSSPC_BUILD_TESTS=OFF
cmake --build build-fuzz -j"$(nproc)" --target sspc_fuzzers

# Warnings are errors here: this is the build the tests and CI check.
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSSPC_FUZZ_BUILD_DIR="$PWD/build-fuzz" -DSSPC_WERROR=ON
cmake --build build -j"$(nproc)"
