#!/usr/bin/env bash
# Attributes at the default settings, resampled, on the scans that carry
# them: for each attribute its bytes, what it reaches (attribute PSNR for
# continuous ones, agreement for categorical ones, RMS for GPS time and scan
# angle) and the transfer ceiling (each decoded point holding its nearest
# input point's value at no cost), as `sspc compare` defines them; and the
# whole file's bytes, encode and decode seconds against the same run with
# --attributes none (median of 5 paired runs). Writes
# bench/results/attributes.csv.
#   bench/attributes.sh [SSPC]
set -euo pipefail
cd "$(dirname "$0")/.."
SSPC=${1:-build/tools/sspc}
DATA=../shared/data/las
OUT=bench/results/attributes.csv
if [ ! -d "$DATA" ]; then echo "attributes: skipped, $DATA is absent"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
seconds() { for _ in 1 2 3 4 5; do /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; done | median; }
echo "cloud,attribute,kind,bytes,achieved,ceiling,measure" > "$OUT"
summary="$work/summary.txt"
for input in autzen_trim.las kitti-000000-intensity.ply lone-star.las; do
  name=${input%.*}
  "$SSPC" compress "$DATA/$input" -o "$work/$name.sspc" -f -q
  "$SSPC" compress "$DATA/$input" -o "$work/$name.none.sspc" -f -q --attributes none
  "$SSPC" decompress "$work/$name.sspc" -o "$work/$name.ply" -f -q
  "$SSPC" info "$work/$name.sspc" --json > "$work/$name.info.json"
  "$SSPC" compare "$DATA/$input" "$work/$name.ply" --json > "$work/$name.compare.json"
  python3 - "$name" "$work/$name.info.json" "$work/$name.compare.json" >> "$OUT" <<'PY'
import json, sys
name, info, compare = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
sizes = {a['name']: a['bytes'] for a in info['attributes']}
for a in compare['attributes']:
    if 'only_in' in a: continue
    if a['kind'] == 'categorical':
        got, ceil, what = a['agreement'], a['agreement_ceiling'], 'agreement'
    elif a.get('psnr') is not None or a.get('psnr_ceiling') is not None:
        got, ceil, what = a.get('psnr'), a.get('psnr_ceiling'), 'psnr_db'
    else:
        got, ceil, what = a.get('rms'), a.get('rms_ceiling'), 'rms'
    print(f"{name},{a['name']},{a['kind']},{sizes.get(a['name'], '')},{got},{ceil},{what}")
if compare.get('colour'):
    c = compare['colour']
    rgb = sum(sizes.get(k, 0) for k in ('red', 'green', 'blue'))
    print(f"{name},colour_luma,continuous,{rgb},{c.get('psnr')},{c.get('psnr_ceiling')},psnr_db")
PY
  enc=$(seconds "$SSPC" compress "$DATA/$input" -o "$work/t.sspc" -f -q)
  enc0=$(seconds "$SSPC" compress "$DATA/$input" -o "$work/t.sspc" -f -q --attributes none)
  dec=$(seconds "$SSPC" decompress "$work/$name.sspc" -o "$work/t.ply" -f -q)
  dec0=$(seconds "$SSPC" decompress "$work/$name.none.sspc" -o "$work/t.ply" -f -q)
  echo "$name: file $(stat -c %s "$work/$name.sspc") B (geometry alone $(stat -c %s "$work/$name.none.sspc") B); encode $enc s (geometry alone $enc0 s), decode $dec s ($dec0 s)" >> "$summary"
done
column -s, -t "$OUT"
cat "$summary"
