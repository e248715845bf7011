#!/usr/bin/env bash
# LAZ in and out, measured: for every LAS of ../shared/data/las, sspc writes
# LAZ; laz-perf (an independent decoder, installed with npm into a
# temporary directory, never a dependency of sspc) and sspc itself must both
# give back the LAS point records byte for byte. Then the paired LAZ files
# read by sspc against their LAS, the sizes against LASzip's, and decode and
# encode speed (median of 5 runs, 2 cores). Writes bench/results/laz.csv.
#   bench/laz/laz_check.sh [SSPC]
set -euo pipefail
cd "$(dirname "$0")/../.."
SSPC=${1:-build/tools/sspc}
DATA=../shared/data/las
OUT=bench/results/laz.csv
if [ ! -d "$DATA" ]; then echo "laz_check: skipped, $DATA is absent"; exit 0; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if command -v npm >/dev/null; then
  (cd "$work" && npm install --silent laz-perf >/dev/null 2>&1) || echo "laz_check: laz-perf could not be installed; the independent check is skipped"
fi
records() {  # the point records of a LAS file, as hex digest
  python3 - "$1" <<'PY'
import hashlib, struct, sys
b = open(sys.argv[1], 'rb').read()
off = struct.unpack_from('<I', b, 96)[0]; rl = struct.unpack_from('<H', b, 105)[0]
n = struct.unpack_from('<I', b, 107)[0]
if b[25] >= 4: n = struct.unpack_from('<Q', b, 247)[0]
print(hashlib.sha256(b[off:off + rl * n]).hexdigest())
PY
}
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
timed() {  # median wall seconds of 5 runs of "$@"
  for _ in 1 2 3 4 5; do /usr/bin/time -f %e "$@" 2>&1 >/dev/null | tail -1; done | median
}
echo "file,points,laz_bytes_sspc,laz_bytes_laszip,sspc_roundtrip,laz_perf,decode_s,encode_s" > "$OUT"
fail=0
for las in "$DATA"/*.las; do
  name=$(basename "$las" .las)
  "$SSPC" convert "$las" "$work/$name.laz" -f -q
  "$SSPC" convert "$work/$name.laz" "$work/$name.back.las" -f -q
  same=no; [ "$(records "$las")" = "$(records "$work/$name.back.las")" ] && same=yes
  [ $same = yes ] || fail=1
  lp=skipped
  if [ -d "$work/node_modules/laz-perf" ]; then
    if node bench/laz/laz_perf_records.js "$work" "$work/$name.laz" "$las"; then lp=yes; else lp=no; fail=1; fi
  fi
  points=$(python3 -c "import struct,sys;b=open(sys.argv[1],'rb').read(96+16);print(struct.unpack_from('<I',b,107)[0] or '')" "$las")
  given=""; [ -f "$DATA/$name.laz" ] && given=$(stat -c %s "$DATA/$name.laz")
  dec=$(timed "$SSPC" convert "$work/$name.laz" "$work/t.las" -f -q)
  enc=$(timed "$SSPC" convert "$las" "$work/t.laz" -f -q)
  echo "$name,$points,$(stat -c %s "$work/$name.laz"),$given,$same,$lp,$dec,$enc" >> "$OUT"
done
for laz in "$DATA"/*.laz; do
  name=$(basename "$laz" .laz)
  [ -f "$DATA/$name.las" ] || continue
  "$SSPC" convert "$laz" "$work/$name.read.las" -f -q
  same=no; [ "$(records "$DATA/$name.las")" = "$(records "$work/$name.read.las")" ] && same=yes
  echo "read $name.laz: records equal to $name.las: $same"
  [ $same = yes ] || fail=1
done
column -s, -t "$OUT"
exit $fail
