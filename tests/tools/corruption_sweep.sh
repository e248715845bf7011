#!/usr/bin/env bash
# Damaged containers as a user meets them. A multi-tile .sspc file of a
# generated city gets, one case at a time, a single flipped byte (at random
# offsets, and once at every byte of the footer) or a cut at a random
# length, all drawn from a seeded generator, so a run is reproducible. For
# every case:
# - `sspc verify` exits 3 (or 1), never 0 and never by a signal, and its
#   message names the part that was hit: "tile N" for a tile frame, the
#   header (or one of its blobs), the tile index or the footer;
# - `sspc decompress --skip-corrupt` exits 0 when only a tile was hit and
#   writes exactly the points that the intact file decodes to without that
#   tile (the same bytes as `--tiles` with every other tile); when the tile
#   index or the footer was hit, or the file was cut after some whole
#   frames, it salvages (docs/robustness.md): exits 1, says what it
#   recovered, and writes exactly the points of the tiles before the damage
#   (the same bytes as `--tiles 0,...,k-1` of the intact file); otherwise
#   (header, blobs, or a cut before the first whole frame) it exits 1 and
#   writes nothing;
# - no temporary file or directory is left behind.
# Usage: corruption_sweep.sh SSPC [FLIPS] [TRUNCATIONS] [SEED]
set -u
sspc="$1"
flips="${2:-20}"
cuts="${3:-20}"
state="${4:-1}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

# A 64-bit linear congruential generator (Knuth's MMIX constants), in
# bash's wrapping 64-bit arithmetic, so that a seed gives the same cases on
# every machine; the high 31 bits go to $drawn. (Called directly, not in
# $(...), whose subshell would not keep the state.)
draw() {
  state=$(( state * 6364136223846793005 + 1442695040888963407 ))
  drawn=$(( (state >> 33) & 0x7fffffff ))
}

u32_at() { od -An -t u4 -j "$2" -N 4 "$1" | tr -d ' '; }
u64_at() { od -An -t u8 -j "$2" -N 8 "$1" | tr -d ' '; }

"$sspc" synth --kind city --points 300000 -o "$work/city.ply" >/dev/null 2>&1 &&
  "$sspc" compress "$work/city.ply" -o "$work/good.sspc" --tile-points 40000 -q ||
  { echo "cannot make the container"; exit 1; }
good="$work/good.sspc"
size=$(stat -c %s "$good")

# The parts of the file (docs/format.md): header and blobs, tile frames,
# tile index, footer.
# (The attribute blob's size at 116 is 0 in a version 5 file.)
blobs_end=$(( 128 + $(u32_at "$good" 104) + $(u32_at "$good" 108) + $(u32_at "$good" 112) + $(u32_at "$good" 116) ))
footer=$(( size - 32 ))
index=$(u64_at "$good" "$footer")
tiles=$(u64_at "$good" $(( footer + 8 )))
frame_end=()
for ((t = 0; t < tiles; t++)); do
  entry=$(( index + 88 * t ))
  frame_end[t]=$(( $(u64_at "$good" $(( entry + 48 ))) + $(u64_at "$good" $(( entry + 56 ))) ))
done
echo "container: $size bytes, header and blobs [0, $blobs_end), $tiles tiles, index at $index, footer at $footer"
[ "$tiles" -ge 4 ] || { echo "expected a multi-tile container"; exit 1; }

# What a decode without tile t gives, for every t.
mkdir "$work/ref" "$work/case"
for ((t = 0; t < tiles; t++)); do
  others=$(for ((u = 0; u < tiles; u++)); do [ "$u" -ne "$t" ] && echo "$u"; done | paste -sd,)
  "$sspc" decompress "$good" -o "$work/ref/without-$t.ply" --tiles "$others" -q ||
    { echo "cannot decode the intact file without tile $t"; exit 1; }
done

# What a salvage of the first k tiles gives, for every k > 0.
for ((k = 1; k <= tiles; k++)); do
  "$sspc" decompress "$good" -o "$work/ref/first-$k.ply" --tiles "$(seq -s, 0 $((k - 1)))" -q ||
    { echo "cannot decode the first $k tiles of the intact file"; exit 1; }
done

# salvaged_by LENGTH: the reference a salvage of the first LENGTH bytes must
# give (the tiles whose frames lie wholly within them), or nothing when no
# tile can come back.
salvaged_by() {
  local length="$1" k=0
  [ "$length" -ge "$blobs_end" ] || return 0
  while [ "$k" -lt "$tiles" ] && [ "${frame_end[k]}" -le "$length" ]; do k=$((k + 1)); done
  [ "$k" -gt 0 ] && echo "$work/ref/first-$k.ply"
  return 0
}

part_of() {  # part_of OFFSET: "tile N", "header", "index" or "footer"
  local at="$1" t
  if [ "$at" -lt "$blobs_end" ]; then echo header; return; fi
  if [ "$at" -ge "$footer" ]; then echo footer; return; fi
  for ((t = 0; t < tiles; t++)); do
    if [ "$at" -lt "${frame_end[t]}" ]; then echo "tile $t"; return; fi
  done
  echo index
}

# check CASE PART FILE [SALVAGED]: runs both commands on FILE and checks the
# outcomes; SALVAGED is what a salvage must write, when one can.
check() {
  local what="$1" part="$2" bad="$3" salvaged="${4:-}" problems="" status pattern
  "$sspc" verify "$bad" >"$work/verify.out" 2>&1
  status=$?
  [ "$status" -eq 1 ] || [ "$status" -eq 3 ] || problems+=" verify exited $status;"
  case "$part" in
    tile*) pattern="^${part}: FAILED" ;;
    header) pattern="header|blob" ;;  # the header's size fields name their blob
    index) pattern="index" ;;
    footer) pattern="footer|index|tiles" ;;  # the tile count is a footer field
    cut) pattern="footer|header" ;;  # what is lost first: the header's blobs, else the footer
  esac
  grep -Eq "$pattern" "$work/verify.out" || problems+=" verify did not name the $part;"

  rm -f "$work/case/out.ply"
  "$sspc" decompress "$bad" -o "$work/case/out.ply" --skip-corrupt -q 2>"$work/decompress.err"
  status=$?
  if [[ "$part" == tile* ]]; then
    if [ "$status" -ne 0 ]; then
      problems+=" decompress --skip-corrupt exited $status;"
    elif ! cmp -s "$work/case/out.ply" "$work/ref/without-${part#tile }.ply"; then
      problems+=" decompress --skip-corrupt gave other points than the intact tiles;"
    fi
  elif [ -n "$salvaged" ]; then
    [ "$status" -eq 1 ] || problems+=" a salvaging decompress --skip-corrupt exited $status, expected 1;"
    cmp -s "$work/case/out.ply" "$salvaged" || problems+=" the salvage gave other points than the tiles before the damage;"
    grep -q "recovered .* is lost" "$work/decompress.err" || problems+=" the salvage did not say what it recovered and lost;"
  else
    [ "$status" -eq 1 ] || problems+=" decompress --skip-corrupt exited $status, expected 1;"
    [ -e "$work/case/out.ply" ] && problems+=" a failed decompress left its output;"
    grep -q "sspc: error: " "$work/decompress.err" || problems+=" decompress gave no error message;"
  fi
  ls "$work/case" | grep -q "partial\|sspc-" && problems+=" temporary files left: $(ls "$work/case");"
  if [ -n "$problems" ]; then
    failed=$((failed + 1))
    echo "FAIL: $what ($part):$problems"
    sed 's/^/    verify: /' "$work/verify.out" | head -3
  else
    passed=$((passed + 1))
  fi
}

flip() {  # flip OFFSET MASK: the damaged copy of the container
  local byte
  cp "$good" "$work/case/bad.sspc"
  byte=$(od -An -t u1 -j "$1" -N 1 "$good" | tr -d ' ')
  printf "\\$(printf '%03o' $(( byte ^ $2 )))" |
    dd of="$work/case/bad.sspc" bs=1 seek="$1" conv=notrunc status=none
}

declare -A per_part
count_part() { per_part["$1"]=$(( ${per_part["$1"]:-0} + 1 )); }

for ((i = 0; i < flips; i++)); do
  draw; at=$(( drawn % size ))
  draw; mask=$(( drawn % 255 + 1 ))
  part=$(part_of "$at")
  flip "$at" "$mask"
  # Damage to the index or the footer leaves every frame whole: a salvage
  # gives them all (as the footer's own loop below expects).
  salvaged=""
  [ "$part" = index ] || [ "$part" = footer ] && salvaged="$work/ref/first-$tiles.ply"
  check "flip $i: byte $at ^ $mask" "$part" "$work/case/bad.sspc" "$salvaged"
  count_part "${part%% *}"
done
for ((at = footer; at < size; at++)); do
  draw; mask=$(( drawn % 255 + 1 ))
  flip "$at" "$mask"
  check "footer flip: byte $at ^ $mask" footer "$work/case/bad.sspc" "$work/ref/first-$tiles.ply"
  count_part footer
done
for ((i = 0; i < cuts; i++)); do
  draw; length=$(( drawn % size ))
  head -c "$length" "$good" >"$work/case/bad.sspc"
  # A cut file has lost its footer, and maybe part of the header's blobs.
  check "cut $i: first $length bytes" cut "$work/case/bad.sspc" "$(salvaged_by "$length")"
  count_part truncation
done

for p in "${!per_part[@]}"; do echo "cases by part: $p ${per_part[$p]}"; done | sort
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
