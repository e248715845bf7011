#!/usr/bin/env bash
# Rate, distortion and speed of sspc on the real scans, pinned to 2 cores.
# Usage: bench/object_scans.sh [DATA_DIR] [SSPC]   (defaults: ../shared/data, build/tools/sspc)
# Writes bench/results/object_scans.csv and prints it as a Markdown table.
# Every metric comes from `sspc compare`; times and peak RSS from GNU time.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
data="${1:-$here/../../shared/data}"
sspc="${2:-$here/../build/tools/sspc}"
out="$here/results/object_scans.csv"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -d "$data" ] || { echo "no data directory at $data: nothing to measure" >&2; exit 0; }
pin=""
command -v taskset >/dev/null && pin="taskset -c 0,1"

# cloud, --error (scanner noise in file units; empty = sspc's own estimate), D2 threshold (3x noise)
clouds=(
  "bunny-scans-merged 0.00012 0.00035"
  "dragon-stand-merged 0.00013 0.00039"
  "bunny-bun000-scan - -"
  "lille-street - -"
  "kitti-000000 - -"
  "autzen - -"
)

. "$here/timed.sh"

echo "cloud,error,points_in,points_out,bytes,bpp,encode_s,decode_s,encode_mpts_s,decode_mpts_s,encode_rss_mib,decode_rss_mib,d1_rmse,d2_rmse,d1_psnr,d2_psnr,hausdorff,hausdorff_trimmed,threshold,share_d1_above,share_d2_above" > "$out"
for entry in "${clouds[@]}"; do
  read -r name err thr <<<"$entry"
  ply="$data/$name.ply"
  [ -f "$ply" ] || { echo "skipped $name: $ply absent" >&2; continue; }
  args=(); [ "$err" = "-" ] || args=(--error "$err")
  targs=(); [ "$thr" = "-" ] || targs=(--threshold "$thr")
  read -r es er < <(timed "$work/enc.log" "$sspc" compress "$ply" -o "$work/$name.sspc" -f -q "${args[@]}")
  read -r ds dr < <(timed "$work/dec.log" "$sspc" decompress "$work/$name.sspc" -o "$work/$name.out.ply" -f -q)
  json="$("$sspc" compare "$ply" "$work/$name.out.ply" --json "${targs[@]}")"
  info="$("$sspc" info "$work/$name.sspc" --json)"
  python3 - "$name" "$err" "$es" "$ds" "$er" "$dr" "$json" "$info" >> "$out" <<'PY'
import json, sys
name, err, es, ds, er, dr, m, i = sys.argv[1:9]
m, i = json.loads(m), json.loads(i)
es, ds = float(es), float(ds)
n_in, n_out, b = m["points_ref"], m["points_test"], i["file_bytes"]
row = [name, i["error"], n_in, n_out, b, f"{8*b/n_in:.4f}", f"{es:.3f}", f"{ds:.3f}",
       f"{n_in/es/1e6:.3f}", f"{n_out/ds/1e6:.3f}", f"{int(er)/1024:.0f}", f"{int(dr)/1024:.0f}"]
row += [f"{m[k]:.6g}" if m[k] is not None else "inf" for k in
        ("d1_rmse", "d2_rmse", "d1_psnr", "d2_psnr", "hausdorff", "hausdorff_trimmed", "threshold",
         "share_d1_above_threshold", "share_d2_above_threshold")]
print(",".join(map(str, row)))
PY
done
python3 - "$out" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
print("| " + " | ".join(rows[0]) + " |")
print("|" + "---|" * len(rows[0]))
for r in rows[1:]:
    print("| " + " | ".join(r) + " |")
PY
