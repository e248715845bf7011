#!/usr/bin/env bash
# Out-of-core scaling on generated city scans: peak RSS, throughput and
# temporary disk of compress and decompress at several input sizes, a box
# query of about one tile, and 1 vs 2 threads. Pinned to 2 cores.
# Usage: bench/city_scale.sh [SIZES] [SSPC] [WORKDIR]
#   SIZES    space-separated point counts (default "5M 50M 500M")
#   APPEND=1 (environment): add rows to the CSV instead of starting it afresh
#   ONE_THREAD_SIZES (environment, default "5M 50M"): sizes also compressed with -T 1
#   WORKDIR  where the clouds and containers go (default a temporary directory;
#            500M points need about 6 GB for the PLY, 6 GB of buckets and the output)
# Writes bench/results/city_scale.csv and prints it.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
sizes="${1:-5M 50M 500M}"
sspc="${2:-$here/../build/tools/sspc}"
work="${3:-}"
cleanup=""
if [ -z "$work" ]; then work="$(mktemp -d)"; cleanup="$work"; fi
trap '[ -n "$cleanup" ] && rm -rf "$cleanup"' EXIT
mkdir -p "$work/tmp" "$here/results"
out="$here/results/city_scale.csv"
pin=""
command -v taskset >/dev/null && pin="taskset -c 0,1"

. "$here/timed.sh"

# peak_du DIR PIDFILE: largest size in bytes DIR reaches while the process runs
watch_du() {
  local dir="$1" peak=0 s
  while [ -e "$work/watching" ]; do
    s=$(du -sb "$dir" 2>/dev/null | cut -f1 || true)  # files vanish as the run ends
    [ "${s:-0}" -gt "$peak" ] && peak=$s
    sleep 0.5
  done
  echo "$peak" > "$work/du_peak"
}

[ -n "${APPEND:-}" ] || echo "points,input_bytes,container_bytes,bpp,tiles,encode_s,encode_mpts_s,encode_rss_mib,tmp_peak_bytes,tmp_over_input,decode_s,decode_mpts_s,decode_rss_mib,query_points,query_s,query_tile_bytes,query_bytes_read,encode_1t_s,speedup_2t" > "$out"
for n in $sizes; do
  ply="$work/city-$n.ply"; sspcf="$work/city-$n.sspc"; dec="$work/city-$n.out.ply"
  [ -f "$ply" ] || "$sspc" synth --kind city --points "$n" -o "$ply" -f >/dev/null 2>&1
  in_bytes=$(stat -c %s "$ply")
  touch "$work/watching"; watch_du "$work/tmp" & wpid=$!
  read -r es er < <(timed "$work/enc.log" "$sspc" compress "$ply" -o "$sspcf" -f -q --tmp "$work/tmp")
  rm -f "$work/watching"; wait "$wpid"; tmp_peak=$(cat "$work/du_peak")
  read -r ds dr < <(timed "$work/dec.log" "$sspc" decompress "$sspcf" -o "$dec" -f -q)
  "$sspc" info "$sspcf" --json --tiles > "$work/info.json"
  # The middle tile's region, shrunk a little so no neighbour is touched.
  read -r box tile_bytes < <(python3 -c '
import json, sys
i = json.load(open(sys.argv[1])); t = i["tile_list"][len(i["tile_list"]) // 2]
lo, hi = t["bbox_min"], t["bbox_max"]
e = [1e-6 * max(1.0, hi[k] - lo[k]) for k in range(3)]
print(",".join(str(lo[k] + e[k]) for k in range(3)) + "," + ",".join(str(hi[k] - e[k]) for k in range(3)), t["bytes"])' "$work/info.json")
  qlog="$work/query.err"
  read -r qs qr < <(timed "$work/q.log" "$sspc" decompress "$sspcf" -o "$work/query.ply" -f --bbox "$box")
  qline=$(grep "points from" "$work/q.log.err" || true)
  qpoints=$(echo "$qline" | awk '{print $2}')
  qread=$(echo "$qline" | sed -n 's/.*read \([0-9]*\) tile bytes.*/\1/p')
  e1s=0
  if [[ " ${ONE_THREAD_SIZES:-5M 50M} " == *" $n "* ]]; then
    read -r e1s e1r < <(timed "$work/enc1.log" "$sspc" compress "$ply" -o "$work/one.sspc" -f -q -T 1 --tmp "$work/tmp")
  fi
  python3 - "$n" "$in_bytes" "$work/info.json" "$es" "$er" "$tmp_peak" "$ds" "$dr" "$qpoints" "$qs" "$tile_bytes" "$qread" "$e1s" >> "$out" <<'PY'
import json, sys
n, in_bytes, info, es, er, tmp, ds, dr, qp, qs, tb, qr, e1 = sys.argv[1:14]
i = json.load(open(info))
pts = i["points_in"]; es, ds, e1 = float(es), float(ds), float(e1)
row = [pts, in_bytes, i["file_bytes"], f'{i["bpp"]:.4f}', i["tiles"], f"{es:.1f}", f"{pts/es/1e6:.3f}",
       f"{int(er)/1024:.0f}", tmp, f"{int(tmp)/int(in_bytes):.3f}", f"{ds:.1f}", f"{pts/ds/1e6:.3f}",
       f"{int(dr)/1024:.0f}", qp, qs, tb, qr, f"{e1:.1f}" if e1 else "-", f"{e1/es:.2f}" if e1 else "-"]
print(",".join(map(str, row)))
PY
  rm -f "$dec" "$work/query.ply" "$work/one.sspc"
done
column -s, -t < "$out"
