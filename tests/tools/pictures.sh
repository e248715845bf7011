#!/usr/bin/env bash
# `compare --heatmap` and `render` end to end: the PNGs they write have the
# asked width and a PNG header, and every refused argument exits 2 (a file
# that cannot be read: 1) with no picture left behind, an existing one
# untouched. The pictures' contents are checked by sspc_render_tests.
# Usage: pictures.sh SSPC
set -u
sspc="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A plane and the same plane with a few points lifted.
awk 'BEGIN { for (j = 0; j < 60; j++) for (i = 0; i < 60; i++) print i, j, 0 }' >"$work/ref.xyz"
awk 'BEGIN { for (j = 0; j < 60; j++) for (i = 0; i < 60; i++) print i, j, ((i * 7 + j) % 13 == 0 ? 3 : 0.01 * i) }' >"$work/test.xyz"
"$sspc" synth --kind city --points 200K -o "$work/city.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }
"$sspc" compress "$work/city.ply" -o "$work/city.sspc" -q || { echo "compress failed"; exit 1; }

# png_width FILE: the width in the IHDR chunk, or nothing for a non-PNG.
png_width() {
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || return 0
  echo $((16#$(od -An -tx1 -j16 -N4 "$1" | tr -d ' \n')))
}

expect_png() {  # expect_png WHAT FILE WIDTH cmd...
  local what="$1" file="$2" width="$3" status
  shift 3
  "$@" >"$work/log" 2>&1
  status=$?
  [ "$status" -eq 0 ] || { fail "$what: exit $status: $(cat "$work/log")"; return; }
  [ -f "$file" ] || { fail "$what: no $file"; return; }
  local got
  got=$(png_width "$file")
  [ "$got" = "$width" ] || fail "$what: width '$got', expected $width"
  echo "ok: $what ($(stat -c %s "$file") bytes)"
}

expect_png "compare --heatmap" "$work/heat.png" 480 \
  "$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$work/heat.png"
grep -q "D1 RMSE" "$work/log" || fail "compare --heatmap: no table printed"
expect_png "compare --heatmap --view front --width 300" "$work/heat-front.png" 300 \
  "$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$work/heat-front.png" --view front --width 300
expect_png "render" "$work/city.png" 320 \
  "$sspc" render "$work/city.sspc" -o "$work/city.png" --width 320 -q
for view in front side; do
  "$sspc" render "$work/city.sspc" -o "$work/city-$view.png" --view "$view" --width 200 -q ||
    fail "render --view $view"
  w=$(png_width "$work/city-$view.png")
  [ -n "$w" ] && [ "$w" -le 200 ] || fail "render --view $view: width '$w'"
done
expect_png "render --spacing" "$work/city-coarse.png" 320 \
  "$sspc" render "$work/city.sspc" -o "$work/city-coarse.png" --width 320 --spacing 2
grep -q "points decoded at spacing 2 " "$work/log" || fail "render --spacing: summary $(cat "$work/log")"

# expect_refused WHAT STATUS FILE cmd...: exits STATUS, FILE not there after.
expect_refused() {
  local what="$1" want="$2" file="$3" status
  shift 3
  "$@" >"$work/log" 2>&1
  status=$?
  [ "$status" -eq "$want" ] || fail "$what: exit $status, expected $want: $(cat "$work/log")"
  [ ! -e "$file" ] || fail "$what: left $file"
  grep -q "sspc: error\|Run with --help\|--" "$work/log" || fail "$what: no message"
  echo "ok: $what: $(head -1 "$work/log")"
}

out="$work/out.png"
expect_refused "heatmap, unknown view" 2 "$out" \
  "$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$out" --view back
expect_refused "heatmap, width too small" 2 "$out" \
  "$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$out" --width 50
expect_refused "heatmap, not a .png name" 2 "$work/out.jpg" \
  "$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$work/out.jpg"
mkdir "$work/dir.png"
"$sspc" compare "$work/ref.xyz" "$work/test.xyz" --heatmap "$work/dir.png" >"$work/log" 2>&1
[ $? -eq 2 ] || fail "heatmap onto a directory: not exit 2"
[ -z "$(ls -A "$work/dir.png")" ] || fail "heatmap onto a directory: wrote into it"
expect_refused "heatmap, missing test file" 1 "$out" \
  "$sspc" compare "$work/ref.xyz" "$work/nothing.xyz" --heatmap "$out"
expect_refused "render, no -o" 2 "$out" "$sspc" render "$work/city.sspc"
expect_refused "render, negative spacing" 2 "$out" "$sspc" render "$work/city.sspc" -o "$out" --spacing -1
expect_refused "render, spacing nan" 2 "$out" "$sspc" render "$work/city.sspc" -o "$out" --spacing nan
expect_refused "render, width 0" 2 "$out" "$sspc" render "$work/city.sspc" -o "$out" --width 0
expect_refused "render, unknown view" 2 "$out" "$sspc" render "$work/city.sspc" -o "$out" --view under
expect_refused "render, not a container" 1 "$out" "$sspc" render "$work/ref.xyz" -o "$out"
cp "$work/city.sspc" "$work/keep.sspc"
"$sspc" render "$work/city.sspc" -o "$work/city.sspc" -f >"$work/log" 2>&1
[ $? -eq 2 ] || fail "render onto its own input: not exit 2"
cmp -s "$work/city.sspc" "$work/keep.sspc" || fail "render onto its own input: changed it"
head -c 3000 "$work/city.sspc" >"$work/cut.sspc"
expect_refused "render, container cut short" 1 "$out" "$sspc" render "$work/cut.sspc" -o "$out"

# An existing picture needs -f and is untouched without it.
printf 'old' >"$out"
"$sspc" render "$work/city.sspc" -o "$out" -q >"$work/log" 2>&1
[ $? -eq 2 ] || fail "render over an existing file without -f: not exit 2"
[ "$(cat "$out")" = "old" ] || fail "render over an existing file without -f: changed it"
"$sspc" render "$work/city.sspc" -o "$out" -q -f || fail "render -f"
[ -n "$(png_width "$out")" ] || fail "render -f: no PNG"

# No temporaries left beside the outputs.
leftovers=$(ls -A "$work" | grep -c partial || true)
[ "$leftovers" -eq 0 ] || fail "temporary files left: $(ls -A "$work")"

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all picture checks passed"
