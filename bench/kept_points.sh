#!/usr/bin/env bash
# Kept points (`compress --keep-points`): every input point once, within M
# of itself, every attribute exact. For each LAS scan with a LASzip pair,
# the file's bytes at M from the LAS scale (the default: records back byte
# for byte, checked here) up to a few feet, its share of the .laz, how many
# tiles went in sequence, and encode and decode seconds at the default
# (median of 5). Writes bench/results/kept_points.csv.
#   bench/kept_points.sh [SSPC]
set -euo pipefail
cd "$(dirname "$0")/.."
SSPC=${1:-build/tools/sspc}
DATA=../shared/data/las
OUT=bench/results/kept_points.csv
if [ ! -d "$DATA" ]; then echo "kept_points: skipped, $DATA is absent"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
seconds() { for _ in 1 2 3 4 5; do /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; done | median; }
records() {  # the point records of a LAS file, as one hex line per record, sorted
  python3 - "$1" <<'PY'
import struct, sys
f = open(sys.argv[1], 'rb').read()
off, = struct.unpack_from('<I', f, 96); rl, = struct.unpack_from('<H', f, 105); n, = struct.unpack_from('<I', f, 107)
if n == 0 and f[25] >= 4: n, = struct.unpack_from('<Q', f, 247)
print('\n'.join(sorted(f[off + i * rl:off + (i + 1) * rl].hex() for i in range(n))))
PY
}
echo "cloud,max_error,bytes,laz_bytes,share_of_laz,point_bytes,attribute_bytes,tiles,tiles_in_sequence,records_identical,encode_s,decode_s" > "$OUT"
for name in autzen_trim lone-star simple; do
  laz=$(stat -c %s "$DATA/$name.laz")
  scale=$(python3 -c "import struct;print(struct.unpack_from('<d',open('$DATA/$name.las','rb').read(),131)[0])")
  for factor in 1 2 5 10 20 50 100; do
    m=$(python3 -c "print(repr($scale * $factor))")
    args=(--keep-points)
    [ "$factor" = 1 ] || args+=(--max-error "$m")
    "$SSPC" compress "$DATA/$name.las" -o "$work/k.sspc" -f -q "${args[@]}"
    "$SSPC" info "$work/k.sspc" --json --tiles > "$work/info.json"
    identical=-
    enc=-; dec=-
    if [ "$factor" = 1 ]; then
      "$SSPC" decompress "$work/k.sspc" -o "$work/k.las" -f -q
      if cmp -s <(records "$DATA/$name.las") <(records "$work/k.las"); then identical=yes; else identical=no; fi
      enc=$(seconds "$SSPC" compress "$DATA/$name.las" -o "$work/t.sspc" -f -q --keep-points)
      dec=$(seconds "$SSPC" decompress "$work/k.sspc" -o "$work/t.las" -f -q)
    fi
    python3 - "$name" "$m" "$laz" "$identical" "$enc" "$dec" "$work/info.json" >> "$OUT" <<'PY'
import json, sys
name, m, laz, identical, enc, dec, info = sys.argv[1:8]
j = json.load(open(info))
attr = sum(a['bytes'] for a in j['attributes'])
tiles = j['tile_list']
seq = sum(1 for t in tiles if t['direct_form'] == 'kept in sequence')
print(f"{name},{m},{j['file_bytes']},{laz},{j['file_bytes'] / int(laz):.4f},{j['stream_bytes']['direct']},{attr},"
      f"{len(tiles)},{seq},{identical},{enc},{dec}")
PY
  done
done
column -s, -t "$OUT"
