#!/usr/bin/env bash
# Installs the build tree $1 into a scratch prefix, configures the example
# project $2 against it alone (find_package(sspc) with that prefix), builds
# it and runs it: what a user of the installed package does. With a Python
# interpreter $5, the installed module is imported and used too.
set -euo pipefail
build=$1 examples=$2 cmake=$3 cxx=$4 python=${5:-}
scratch=$(mktemp -d "${TMPDIR:-/tmp}/sspc-installed-XXXXXX")
trap 'rm -rf "$scratch"' EXIT

"$cmake" --install "$build" --prefix "$scratch/prefix" > "$scratch/install.log"
for f in include/sspc/sspc.hpp include/sspc/core/error/error.hpp lib/cmake/sspc/sspcConfig.cmake bin/sspc; do
  [ -e "$scratch/prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
ls "$scratch/prefix"/lib*/libsspc.so* > /dev/null
# The public headers name no Eigen and no TBB header.
if grep -rlE '#include [<"](Eigen|tbb|oneapi)' "$scratch/prefix/include/sspc"; then
  echo "public headers include Eigen or TBB"; exit 1
fi

"$cmake" -S "$examples" -B "$scratch/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
         -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF > "$scratch/configure.log"
"$cmake" --build "$scratch/build" -j2 > "$scratch/build.log"
out=$("$scratch/build/sspc_example" "$scratch/example.sspc")
echo "$out"
# The example checks its own results and says so last.
[ "$(tail -n 1 <<< "$out")" = "ok" ]

if [ -n "$python" ]; then
  PYTHONPATH="$scratch/prefix/lib/python3/dist-packages" PYTHONDONTWRITEBYTECODE=1 "$python" -c "
import sspc, sys
xyz, _ = sspc.Container(sys.argv[1]).query((0, 0, -1, 0.5, 0.5, 1))
assert sspc.__file__.startswith(sys.argv[2]), sspc.__file__
print('python: %d points in the corner' % len(xyz))
" "$scratch/example.sspc" "$scratch/prefix"
fi
