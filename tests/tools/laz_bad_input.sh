#!/usr/bin/env bash
# Bad LAZ input through the tool: a truncated file, a corrupted chunk, a
# wrong chunk table, an unknown compressor or item version, and a point
# count that disagrees with the chunks. Each is exit 1 with a message that
# names the file (and the chunk, where one is at fault) and leaves no
# output; a chunk table that is missing or fails its checks is rebuilt by
# reading the chunks (exit 0, a warning, the same points).
#   tests/tools/laz_bad_input.sh SSPC
set -u
sspc="${1:?usage: laz_bad_input.sh SSPC}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 passed=0
fail() { echo "FAIL: $*"; cat "$work/err"; failures=$((failures + 1)); }

# 120 K points in chunks of 50 K: three chunks, the last of 20 K.
"$sspc" synth --points 120K -o "$work/in.ply" -q || { echo "FAIL: synth"; exit 1; }
"$sspc" convert "$work/in.ply" "$work/good.laz" -q || { echo "FAIL: convert to LAZ"; exit 1; }
"$sspc" convert "$work/good.laz" "$work/good.las" -q || { echo "FAIL: convert the good LAZ"; exit 1; }

# patch IN OUT WHAT: a copy of IN with one thing broken (python3: the LAS
# header and the LASzip VLR are parsed, not assumed).
patch() {
  python3 - "$1" "$2" "$3" <<'PY'
import struct, sys
src, dst, what = sys.argv[1:]
b = bytearray(open(src, 'rb').read())
header_size = struct.unpack_from('<H', b, 94)[0]
data = struct.unpack_from('<I', b, 96)[0]
vlrs = struct.unpack_from('<I', b, 100)[0]
at, payload = header_size, None
for _ in range(vlrs):
    user = bytes(b[at + 2:at + 18]).rstrip(b'\0')
    length = struct.unpack_from('<H', b, at + 20)[0]
    if user == b'laszip encoded':
        payload = at + 54
    at += 54 + length
table = struct.unpack_from('<q', b, data)[0]
def set_count(delta):
    n = struct.unpack_from('<I', b, 107)[0]
    if n:
        struct.pack_into('<I', b, 107, n + delta)
    if b[25] >= 4:
        struct.pack_into('<Q', b, 247, struct.unpack_from('<Q', b, 247)[0] + delta)
if what == 'truncated':
    del b[len(b) // 2:]
elif what == 'chunk':
    for k in range(8):
        b[data + 8 + 3000 + k] ^= 0xFF
elif what == 'table-offset':
    struct.pack_into('<q', b, data, -1)
elif what == 'table-count':
    struct.pack_into('<I', b, table + 4, 7)
elif what == 'compressor':
    struct.pack_into('<H', b, payload, 9)
elif what == 'item-version':
    struct.pack_into('<H', b, payload + 34 + 4, 9)
elif what == 'fewer-points':
    set_count(-1000)
elif what == 'more-points':
    set_count(1000)
open(dst, 'wb').write(b)
PY
}

# refused WHAT TEXT...: the broken file is exit 1, every TEXT in the
# message, and no output.
refused() {
  local what="$1"; shift
  patch "$work/good.laz" "$work/$what.laz" "$what"
  "$sspc" convert "$work/$what.laz" "$work/$what.las" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq 1 ] || { fail "$what: exit $got, expected 1"; return; }
  for text in "$what.laz" "$@"; do
    grep -q -- "$text" "$work/err" || { fail "$what: the message does not say '$text'"; return; }
  done
  [ -e "$work/$what.las" ] && { fail "$what: output left behind"; return; }
  passed=$((passed + 1))
  echo "ok: $what: exit 1, $(head -c 300 "$work/err")"
}

# rebuilt WHAT: exit 0, a warning that the table was rebuilt, the same LAS.
rebuilt() {
  local what="$1"
  patch "$work/good.laz" "$work/$what.laz" "$what"
  "$sspc" convert "$work/$what.laz" "$work/$what.las" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq 0 ] || { fail "$what: exit $got, expected 0"; return; }
  grep -q "warning: .*rebuilt by reading the 3 chunks" "$work/err" || { fail "$what: no warning that the table was rebuilt"; return; }
  cmp -s "$work/$what.las" "$work/good.las" || { fail "$what: other points than the good file's"; return; }
  passed=$((passed + 1))
  echo "ok: $what: read with the table rebuilt"
}

# refused_copy SRC WHAT TEXT...: as refused, for a copy of SRC broken so.
refused_copy() {
  local src="$1" what="$2"; shift 2
  local name="copy-$what"
  patch "$src" "$work/$name.laz" "$what"
  "$sspc" convert "$work/$name.laz" "$work/$name.las" >"$work/out" 2>"$work/err"
  local got=$?
  [ "$got" -eq 1 ] || { fail "$name: exit $got, expected 1"; return; }
  for text in "$name.laz" "$@"; do
    grep -q -- "$text" "$work/err" || { fail "$name: the message does not say '$text'"; return; }
  done
  [ -e "$work/$name.las" ] && { fail "$name: output left behind"; return; }
  passed=$((passed + 1))
  echo "ok: $name: exit 1, $(head -c 300 "$work/err")"
}

refused truncated "chunk"
refused chunk "chunk 0"
refused compressor "compressor 9"
refused item-version "version 9"
refused fewer-points "chunk 2"
refused more-points "chunk 2"
rebuilt table-offset
rebuilt table-count

# Chunks of variable size (COPC) cannot be found without their table.
copc="$(cd "$(dirname "$0")/../.." && pwd)/../shared/data/las/lone-star.copc.laz"
if [ -f "$copc" ]; then
  refused_copy "$copc" table-offset "vary in size"
else
  echo "skipped: COPC without its table ($copc is absent)"
fi

echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
