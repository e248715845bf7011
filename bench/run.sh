#!/usr/bin/env bash
# The benchmark of sspc against Draco and PCL's octree codec: builds, runs
# every codec at a sweep of settings on every cloud pinned to 2 cores, checks
# the numbers, runs the stage micro-benchmarks and writes docs/benchmarks.md
# with its plots. Every distortion figure comes from `sspc compare --json`.
#
#   bench/run.sh --install   install the peers and build packages (Debian), then all of the below
#   bench/run.sh             build, measure, write bench/results/*.csv and docs/benchmarks.md
#   bench/run.sh --smoke     one small generated cloud, two settings per codec, results under
#                            BUILD/bench-smoke; peers that are not installed are skipped
#
# Options: --codecs sspc,draco,pcl  --build DIR  --sspc PATH  --python PY  --out DIR  --docs DIR
#          --data DIR  --peers FILE  --no-build  --no-micro
set -euo pipefail
started=$(date +%s)
src="$(cd "$(dirname "$0")/.." && pwd)"
build="$src/build"
data="$src/../shared/data"
peers="$src/../shared/peers/peers.csv"
codecs="sspc,draco,pcl"
smoke=0 install=0 do_build=1 do_micro=1
sspc="" python="" out="" docs=""
peer_packages=(draco libpcl-dev python3-matplotlib libbenchmark-dev time)

usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
say() { echo "bench: $*" >&2; }

while (($#)); do
  case "$1" in
    --install) install=1 ;;
    --smoke) smoke=1 ;;
    --no-build) do_build=0 ;;
    --no-micro) do_micro=0 ;;
    --codecs|--build|--sspc|--python|--out|--docs|--data|--peers)
      (($# >= 2)) || usage
      declare "${1#--}=$2"; shift ;;
    -h|--help) usage ;;
    *) say "unknown option $1"; usage ;;
  esac
  shift
done
sspc="${sspc:-$build/tools/sspc}"
if ((smoke)); then
  out="${out:-$build/bench-smoke}"
  docs="${docs:-$out/docs}"
else
  out="${out:-$src/bench/results}"
  docs="${docs:-$src/docs}"
fi

install_packages() {
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${peer_packages[@]}"
  # The build packages, then a Release build in build/ that now finds PCL and Google Benchmark.
  "$src/scripts/setup.sh"
}

build_targets() {
  cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  local targets=(sspc) listed
  listed="$(cmake --build "$build" --target help)"
  for t in sspc_pcl_codec sspc_micro_bench; do
    grep -qw "$t" <<<"$listed" && targets+=("$t")
  done
  say "building ${targets[*]}"
  cmake --build "$build" -j2 --target "${targets[@]}"
}

# The first Python that has matplotlib (the Debian package installs into the
# system interpreter, which need not be the first python3 on PATH).
pick_python() {
  local p
  for p in python3 /usr/bin/python3; do
    if command -v "$p" >/dev/null && "$p" -c 'import matplotlib' 2>/dev/null; then
      echo "$p"; return
    fi
  done
  command -v python3 || echo /usr/bin/python3
}

micro_benchmarks() {
  local binary="$build/bench/micro/sspc_micro_bench" json="$out/micro.json"
  if [ ! -x "$binary" ]; then
    say "no $binary (built only with Google Benchmark, Debian libbenchmark-dev): no stage timings"
    rm -f "$out/micro.csv"
    return 0
  fi
  local args=(--benchmark_out="$json" --benchmark_out_format=json)
  ((smoke)) && args+=(--points=20K --benchmark_min_time=0.01)
  say "stage micro-benchmarks (one core)"
  if ! taskset -c 0 "$binary" "${args[@]}" >/dev/null 2>"$out/micro.log"; then
    cat "$out/micro.log" >&2
    exit 1
  fi
  rm -f "$out/micro.log"
  "$python" "$src/bench/py/micro.py" "$json" "$out/micro.csv"
  rm -f "$json"
}

((install)) && install_packages
((do_build)) && build_targets
python="${python:-$(pick_python)}"
if ((!smoke)) && ! "$python" -c 'import matplotlib' 2>/dev/null; then
  say "$python has no matplotlib: install python3-matplotlib (or run bench/run.sh --install)"
  exit 1
fi
mkdir -p "$out"
sweep_args=(--codecs "$codecs" --source "$src" --build "$build" --sspc "$sspc" --out "$out" --data "$data")
((smoke)) && sweep_args+=(--smoke)
"$python" "$src/bench/py/sweep.py" "${sweep_args[@]}"
if ((do_micro)); then micro_benchmarks; else rm -f "$out/micro.csv"; fi
"$python" "$src/bench/py/check.py" "$out"
# The heat maps beside the plots: where sspc's default errs on each cloud.
((smoke)) || "$src/bench/heatmaps.sh" --sspc "$sspc" --data "$data" --docs "$docs"
"$python" "$src/bench/py/report.py" "$out" --docs "$docs" --peers "$peers" \
  --elapsed "$(($(date +%s) - started))"
say "done in $(($(date +%s) - started)) s: $docs/benchmarks.md"
