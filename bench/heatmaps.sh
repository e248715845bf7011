#!/usr/bin/env bash
# The heat maps of docs/benchmarks.md: each cloud compressed at sspc's
# default, decoded, and `sspc compare REF DECODED --heatmap` drawn from the
# top (a reference point's colour is its D1 distance to the decoded cloud,
# the worst 0.1 % marked). Writes docs/img/heat-NAME.png, small enough to
# commit (warns past 100 KB). bench/run.sh runs it before writing the page;
# run alone, place the pictures with
#   python3 bench/py/report.py bench/results --docs docs --peers ../shared/peers/peers.csv --keep-plots
#
#   bench/heatmaps.sh [--sspc PATH] [--data DIR] [--docs DIR] [--width PX] [NAME...]
#
# NAME: a PLY of the data directory without .ply, or synth-KIND-POINTS
# (synth-city-1M) as bench/run.sh names its generated clouds. Default: every
# PLY of the data directory and the generated clouds of bench/run.sh
# (synth-relief-1M, synth-city-1M, synth-relief-10M, synth-city-10M).
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
sspc="$src/build/tools/sspc"
data="$src/../shared/data"
docs="$src/docs"
width=480
names=()
while (($#)); do
  case "$1" in
    --sspc) sspc="$2"; shift ;;
    --data) data="$2"; shift ;;
    --docs) docs="$2"; shift ;;
    --width) width="$2"; shift ;;
    -h|--help) sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "heatmaps: unknown option $1" >&2; exit 2 ;;
    *) names+=("$1") ;;
  esac
  shift
done
if ((${#names[@]} == 0)); then
  for f in "$data"/*.ply; do [ -e "$f" ] && names+=("$(basename "$f" .ply)"); done
  names+=(synth-relief-1M synth-city-1M synth-relief-10M synth-city-10M)
fi
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$docs/img"

for name in "${names[@]}"; do
  ref="$data/$name.ply"
  if [[ "$name" =~ ^synth-([a-z]+)-([0-9]+[KM]?)$ ]]; then
    ref="$scratch/$name.ply"
    "$sspc" synth --kind "${BASH_REMATCH[1]}" --points "${BASH_REMATCH[2]}" -o "$ref" -f >/dev/null
  fi
  [ -f "$ref" ] || { echo "heatmaps: $name: no $ref, skipped" >&2; continue; }
  "$sspc" compress "$ref" -o "$scratch/$name.sspc" -q -f
  "$sspc" decompress "$scratch/$name.sspc" -o "$scratch/$name.decoded.ply" -q -f
  out="$docs/img/heat-$name.png"
  start=$(date +%s.%N)
  "$sspc" compare "$ref" "$scratch/$name.decoded.ply" --heatmap "$out" --width "$width" -f >/dev/null
  seconds=$(echo "$(date +%s.%N) - $start" | bc)
  bytes=$(stat -c %s "$out")
  echo "heatmaps: $out: $bytes bytes, compare --heatmap ${seconds} s wall" >&2
  ((bytes <= 100000)) || echo "heatmaps: warning: $out is over 100 KB" >&2
  rm -f "$scratch/$name".*
done
