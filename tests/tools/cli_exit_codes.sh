#!/usr/bin/env bash
# The sspc executable as a user meets it: exit statuses (0 ok, 1 runtime or
# corrupt, 2 usage, 3 verification failed), no output left behind by a
# refused run, and queries on a tiled file.
# Usage: cli_exit_codes.sh SSPC
set -u
sspc="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0

expect() {  # expect STATUS DESCRIPTION cmd...
  local want="$1" what="$2"; shift 2
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; cat "$work/err"; failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}

expect 0 "synth" "$sspc" synth --points 40K -o "$work/in.ply"
expect 0 "synth -q" "$sspc" synth --points 1K -o "$work/quiet.ply" -q
[ -s "$work/err" ] && { echo "FAIL: synth -q printed: $(cat "$work/err")"; failures=$((failures + 1)); }
expect 0 "compress into many tiles" "$sspc" compress "$work/in.ply" -o "$work/a.sspc" --tile-points 8K -q
expect 0 "verify a good file" "$sspc" verify "$work/a.sspc"
expect 0 "compress with flat tiles' radius grown" "$sspc" compress "$work/in.ply" -o "$work/g.sspc" --tile-points 8K --flat-radius -q
expect 0 "verify it" "$sspc" verify "$work/g.sspc" --reference "$work/in.ply"
expect 0 "verify against the reference" "$sspc" verify "$work/a.sspc" --reference "$work/in.ply" --json
grep -q '"d2_rmse"' "$work/out" || { echo "FAIL: verify --json printed no metrics"; failures=$((failures + 1)); }
expect 0 "info lists the tiles" "$sspc" info "$work/a.sspc" --json --tiles
grep -q '"tile_list"' "$work/out" || { echo "FAIL: info --tiles listed nothing"; failures=$((failures + 1)); }
expect 0 "synth a spinning LiDAR frame" "$sspc" synth --kind lidar --points 30K -o "$work/lidar.ply"
expect 0 "compress it at scanner precision" "$sspc" compress "$work/lidar.ply" -o "$work/l.sspc" --max-error 0.02
grep -q 'as sensor sweeps' "$work/err" || { echo "FAIL: compress reported no sweeps"; failures=$((failures + 1)); }
expect 0 "info counts the swept points" "$sspc" info "$work/l.sspc" --json --tiles
grep -q '"direct_form":"sweeps"' "$work/out" || { echo "FAIL: info --tiles shows no swept tile"; failures=$((failures + 1)); }
expect 0 "the bound holds on the sweeps" "$sspc" verify "$work/l.sspc" --reference "$work/lidar.ply"
expect 0 "info on a bound" "$sspc" info "$work/l.sspc" --json
grep -q '"error_moving_direct_points":null' "$work/out" || { echo "FAIL: info has --error moving a bound's direct points"; failures=$((failures + 1)); }
# At 2 cm the frame's one tile codes no patch: its file holds one zero atom, and info says so.
grep -q '"seeds":0' "$work/out" && grep -q '"atoms":1' "$work/out" ||
  { echo "FAIL: a frame coded only directly kept a learnt dictionary: $(cat "$work/out")"; failures=$((failures + 1)); }
expect 0 "info on it as text" "$sspc" info "$work/l.sspc"
grep -q 'no patches (the points are coded directly)' "$work/out" ||
  { echo "FAIL: info does not say that the frame has no patches"; failures=$((failures + 1)); }
expect 0 "compress the frame at its defaults" "$sspc" compress "$work/lidar.ply" -o "$work/ld.sspc"
grep -q 'rate floor: not reached: a larger --error still widens R' "$work/err" || { echo "FAIL: compress does not say a larger --error still widens the default R"; failures=$((failures + 1)); }
expect 0 "info on it" "$sspc" info "$work/ld.sspc"
grep -q 'rate floor' "$work/out" || { echo "FAIL: info names no rate floor on a frame coded mostly directly"; failures=$((failures + 1)); }
grep -q 'rate floor *not reached: a larger --error still widens R' "$work/out" || { echo "FAIL: info does not say, as compress did, that a larger --error still widens R"; failures=$((failures + 1)); }
grep -q 'standing for' "$work/out" || { echo "FAIL: info names no filled direct points"; failures=$((failures + 1)); }
expect 0 "compress the frame with R given" "$sspc" compress "$work/lidar.ply" -o "$work/lr.sspc" -f --radius 2
grep -q 'rate floor: R does not follow --error (--radius)' "$work/err" || { echo "FAIL: compress does not say a given R is held"; failures=$((failures + 1)); }

expect 2 "refuse to overwrite without -f" "$sspc" compress "$work/in.ply" -o "$work/a.sspc" -q
expect 2 "a box of five numbers" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --bbox 0,0,0,1,1
expect 2 "an inverted box" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --bbox 1,0,0,0,1,1
expect 2 "a tile that does not exist" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --tiles 0,999
expect 2 "--bbox with --tiles" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --tiles 0 --bbox 0,0,0,1,1,1
expect 2 "--spacing with --points-per-unit-area" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --spacing 0.1 --points-per-unit-area 100
expect 2 "--spacing 0" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --spacing 0
grep -q "positive and finite" "$work/err" || { echo "FAIL: --spacing 0 named no cause"; failures=$((failures + 1)); }
expect 2 "a negative --spacing" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --spacing -0.5
expect 2 "--spacing inf" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --spacing inf
expect 2 "--points-per-unit-area 0" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --points-per-unit-area 0
expect 2 "a negative --points-per-unit-area" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --points-per-unit-area -4
expect 2 "--flat-radius with a given --radius" "$sspc" compress "$work/in.ply" -o "$work/r.sspc" --radius 0.01 --flat-radius
expect 2 "--keep-points with a patch --error" "$sspc" compress "$work/in.ply" -o "$work/k.sspc" --keep-points --error 0.01
expect 2 "--keep-points of a PLY without --max-error" "$sspc" compress "$work/in.ply" -o "$work/k.sspc" --keep-points
expect 0 "--keep-points of a PLY within a bound" "$sspc" compress "$work/in.ply" -o "$work/k.sspc" --keep-points --max-error 0.001 --tile-points 8K -q
expect 0 "kept points verify against their input" "$sspc" verify "$work/k.sspc" --reference "$work/in.ply"
expect 2 "a memory budget too small" "$sspc" compress "$work/in.ply" -o "$work/m.sspc" --memory 1M
expect 2 "a memory budget that is not a size" "$sspc" compress "$work/in.ply" -o "$work/m.sspc" --memory lots
[ -e "$work/q.ply" ] || [ -e "$work/m.sspc" ] && { echo "FAIL: a refused run left output"; failures=$((failures + 1)); }
expect 0 "a box query" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --bbox -1,-1,-1,0,0,1
expect 0 "a tile query" "$sspc" decompress "$work/a.sspc" -o "$work/t.ply" --tiles 0,1
expect 0 "a coarse --spacing" "$sspc" decompress "$work/a.sspc" -o "$work/s.ply" --spacing 0.05
grep -q "points from" "$work/err" || { echo "FAIL: decompress --spacing printed no summary"; failures=$((failures + 1)); }

# Damage one tile: verify names it and fails; decompress fails; skip-corrupt decodes the rest.
cp "$work/a.sspc" "$work/bad.sspc"
size=$(stat -c %s "$work/bad.sspc")
printf '\xff' | dd of="$work/bad.sspc" bs=1 seek=$((size / 2)) conv=notrunc 2>/dev/null
expect 3 "verify a damaged file" "$sspc" verify "$work/bad.sspc"
grep -q "^tile [0-9]*: FAILED" "$work/out" || { echo "FAIL: verify did not name the bad tile"; failures=$((failures + 1)); }
expect 1 "decompress a damaged file" "$sspc" decompress "$work/bad.sspc" -o "$work/bad.ply"
[ -e "$work/bad.ply" ] && { echo "FAIL: a failed decompress left output"; failures=$((failures + 1)); }
expect 0 "decompress --skip-corrupt" "$sspc" decompress "$work/bad.sspc" -o "$work/bad.ply" --skip-corrupt
grep -q "skipped corrupt tile" "$work/err" || { echo "FAIL: no warning for the skipped tile"; failures=$((failures + 1)); }
head -c 100 "$work/a.sspc" > "$work/short.sspc"
expect 3 "verify a truncated file" "$sspc" verify "$work/short.sspc"
expect 1 "decompress a truncated file" "$sspc" decompress "$work/short.sspc" -o "$work/short.ply"
ls "$work" | grep -q "partial\|sspc-buckets" && { echo "FAIL: temporary files left: $(ls "$work")"; failures=$((failures + 1)); }

# An error bound: verify holds the decoded cloud to it, and fails (3) for a
# reference with a point the file never saw.
expect 0 "compress with --max-error" "$sspc" compress "$work/in.ply" -o "$work/b.sspc" --max-error 0.05 -q
expect 0 "verify the bound" "$sspc" verify "$work/b.sspc" --reference "$work/in.ply"
grep -q "error bound held" "$work/out" || { echo "FAIL: verify did not report the bound"; failures=$((failures + 1)); }
"$sspc" decompress "$work/b.sspc" -o "$work/b.xyz" -q
echo "1000 1000 1000" >> "$work/b.xyz"
expect 3 "verify a bound the reference breaks" "$sspc" verify "$work/b.sspc" --reference "$work/b.xyz"
grep -q "error bound FAILED" "$work/err" || { echo "FAIL: verify did not say the bound failed"; failures=$((failures + 1)); }

# Attributes: kept through compress, decompress and convert (LAS and LAZ);
# bad attribute input is exit 1 and leaves nothing; an unknown name is usage.
printf 'x,y,z,intensity,classification\n' > "$work/attr.csv"
awk 'NR > 1 { printf "%s,%s,%s,%d,%d\n", $1, $2, $3, 100 + NR % 50, NR % 3 }' FS=' ' "$work/b.xyz" | head -20000 >> "$work/attr.csv"
expect 0 "compress a cloud with attributes" "$sspc" compress "$work/attr.csv" -o "$work/attr.sspc" -q
expect 0 "info lists them" "$sspc" info "$work/attr.sspc" --json
grep -q '"name": *"intensity"' "$work/out" || { echo "FAIL: info did not list intensity"; failures=$((failures + 1)); }
expect 0 "decompress them to LAZ" "$sspc" decompress "$work/attr.sspc" -o "$work/attr.laz" -q
expect 0 "LAZ back to LAS" "$sspc" convert "$work/attr.laz" "$work/attr.las" -q
expect 0 "compare the attributes" "$sspc" compare "$work/attr.csv" "$work/attr.las" --json
grep -q '"agreement"' "$work/out" || { echo "FAIL: compare gave no agreement"; failures=$((failures + 1)); }
expect 2 "an attribute the input lacks" "$sspc" compress "$work/attr.csv" -o "$work/n.sspc" --attributes nir
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nproperty float Intensity\nend_header\n0 0 0 1 2\n' > "$work/dup.ply"
expect 1 "two properties with one name" "$sspc" compress "$work/dup.ply" -o "$work/dup.sspc"
# What the reader cannot keep is said at compression and stays in the file.
awk 'NR <= 3000 { printf "%s %s %s 2 %d %d\n", $1, $2, $3, NR % 5, NR % 7 }' FS=' ' "$work/b.xyz" > "$work/lists.body"
{ printf 'ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n' "$(wc -l < "$work/lists.body")"
  printf 'property list uchar int labels\nend_header\n'; cat "$work/lists.body"; } > "$work/lists.ply"
expect 0 "compress a PLY with a list property" "$sspc" compress "$work/lists.ply" -o "$work/lists.sspc"
grep -q "not kept: vertex property 'labels'" "$work/err" || { echo "FAIL: compress did not say the list was not kept"; failures=$((failures + 1)); }
expect 0 "info says what was not kept" "$sspc" info "$work/lists.sspc" --json
grep -q '"not_kept": *\["vertex property '"'"'labels'"'"' (a list)"\]' "$work/out" ||
  { echo "FAIL: info --json did not list what was not kept: $(cat "$work/out")"; failures=$((failures + 1)); }
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n0 0 0 nan\n' > "$work/nan.ply"
expect 1 "an attribute that is not a number" "$sspc" compress "$work/nan.ply" -o "$work/nan.sspc"
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n0 0 0 0.25\n1 0 0 0.75\n' > "$work/fi.ply"
expect 0 "a float intensity into LAS" "$sspc" convert "$work/fi.ply" "$work/fi.las"
grep -q "intensity (float32) is rounded" "$work/err" || { echo "FAIL: no warning for a rounded intensity"; failures=$((failures + 1)); }
head -c 2000 "$work/attr.laz" > "$work/cut.laz"
expect 1 "a truncated LAZ" "$sspc" convert "$work/cut.laz" "$work/cut.las"
[ -e "$work/dup.sspc" ] || [ -e "$work/nan.sspc" ] || [ -e "$work/n.sspc" ] || [ -e "$work/cut.las" ] &&
  { echo "FAIL: a refused run left output"; failures=$((failures + 1)); }

# outputs and pipes: a device, stdout, a pipe and default names; each line
# says the exit status, the message and what is left on disk
# (tests/tools/outputs_and_pipes.sh has FIFOs, links and every format).
outputs_fail() { echo "FAIL: $*"; cat "$work/err"; failures=$((failures + 1)); }
expect 0 "compress -o /dev/null -f: written through" "$sspc" compress "$work/in.ply" -o /dev/null -f -q
[ -c /dev/null ] || outputs_fail "/dev/null is no longer a character device"
expect 0 "compress -o /dev/stdout" "$sspc" compress "$work/in.ply" -o /dev/stdout --tile-points 8K -q
cmp -s "$work/out" "$work/a.sspc" || outputs_fail "-o /dev/stdout gave other bytes than the file output"
expect 0 "compress prints sizes, ratio and output" "$sspc" compress "$work/in.ply" -o "$work/sum.sspc" --max-error 0.05
grep -q "in.ply: 40000 points, [0-9]* bytes -> .*sum.sspc: [0-9]* bytes, ratio [0-9.]*:1" "$work/err" ||
  outputs_fail "the compress summary lacks input and output sizes"
grep -q "outlier" "$work/err" && outputs_fail "outliers reported under --max-error"
grep -q "target error" "$work/err" || outputs_fail "the compress summary does not call the target a target"
cat "$work/in.ply" | "$sspc" compress - -o - --tile-points 8K -q | "$sspc" decompress - -o "$work/pipe.ply" -q
"$sspc" decompress "$work/a.sspc" -o "$work/file.ply" -q
cmp -s "$work/pipe.ply" "$work/file.ply" || outputs_fail "cat in.ply | compress - -o - | decompress - gave other points"
expect 0 "decompress prints points out, points in and output" "$sspc" decompress "$work/a.sspc" -o "$work/sum.ply"
grep -q "points from .* to .*sum.ply, .* s; 40000 points in" "$work/err" || outputs_fail "the decompress summary"
mkdir -p "$work/names" && cp "$work/in.ply" "$work/names/scan.ply"
expect 0 "compress names/scan.ply with no -o" "$sspc" compress "$work/names/scan.ply" -q
[ -f "$work/names/scan.sspc" ] || outputs_fail "no names/scan.sspc"
expect 2 "compress again: names/scan.sspc exists" "$sspc" compress "$work/names/scan.ply"
grep -q "names/scan.sspc: exists; use -f to overwrite it" "$work/err" || outputs_fail "the refusal does not name the file"
expect 2 "decompress names/scan.sspc: names/scan.ply exists" "$sspc" decompress "$work/names/scan.sspc"
cmp -s "$work/names/scan.ply" "$work/in.ply" || outputs_fail "the refused default output was touched"
expect 0 "compress -o oops.ply: a container under a point name" "$sspc" compress "$work/in.ply" -o "$work/oops.ply" -q
grep -q "sspc: warning: .*oops.ply: an .sspc container is written there, but the name says .ply" "$work/err" ||
  outputs_fail "no warning for the extension"
expect 1 "compress --bbox holding no point" "$sspc" compress "$work/in.ply" -o "$work/nobox.sspc" --bbox 100,100,100,101,101,101
grep -q "no point inside --bbox 100,100,100,101,101,101: nothing to compress" "$work/err" || outputs_fail "empty box message"
[ -e "$work/nobox.sspc" ] && outputs_fail "an empty box left nobox.sspc"
expect 0 "decompress --bbox holding no point" "$sspc" decompress "$work/a.sspc" -o "$work/nobox.ply" --bbox 100,100,100,101,101,101
grep -q "sspc: warning: --bbox 100,100,100,101,101,101 holds no decoded point" "$work/err" || outputs_fail "empty box warning"
# outputs and pipes end

# salvage: a file cut in half has lost its index and footer; --skip-corrupt
# gives back every tile whose frame lies whole before the cut (the same
# bytes as --tiles with those tiles), says what it recovered and lost, and
# still exits 1: a salvaged file is damaged. verify fails on it.
salvage_u64() { od -An -t u8 -j "$2" -N 8 "$1" | tr -d ' '; }
salvage_size=$(stat -c %s "$work/a.sspc")
salvage_cut=$((salvage_size / 2))
head -c "$salvage_cut" "$work/a.sspc" > "$work/cut.sspc"
salvage_index=$(salvage_u64 "$work/a.sspc" $((salvage_size - 32)))
salvage_whole=""
for ((t = 0; t < $(salvage_u64 "$work/a.sspc" $((salvage_size - 24))); t++)); do
  salvage_entry=$((salvage_index + 88 * t))
  [ $(( $(salvage_u64 "$work/a.sspc" $((salvage_entry + 48))) + $(salvage_u64 "$work/a.sspc" $((salvage_entry + 56))) )) \
    -le "$salvage_cut" ] && salvage_whole+="${salvage_whole:+,}$t"
done
expect 1 "decompress --skip-corrupt a cut file" "$sspc" decompress "$work/cut.sspc" -o "$work/cut.ply" --skip-corrupt
grep -q "recovered [0-9]* tiles (tiles 0 to [0-9]*).*any tile after tile [0-9]* is lost" "$work/err" ||
  { echo "FAIL: the salvage did not say what it recovered and lost"; cat "$work/err"; failures=$((failures + 1)); }
[ -n "$salvage_whole" ] && "$sspc" decompress "$work/a.sspc" -o "$work/whole.ply" --tiles "$salvage_whole" -q &&
  cmp -s "$work/cut.ply" "$work/whole.ply" ||
  { echo "FAIL: the salvage did not write the tiles $salvage_whole of the intact file"; failures=$((failures + 1)); }
expect 1 "decompress a cut file without --skip-corrupt" "$sspc" decompress "$work/cut.sspc" -o "$work/strict.ply"
[ -e "$work/strict.ply" ] && { echo "FAIL: a refused cut file left output"; failures=$((failures + 1)); }
expect 3 "verify a cut file" "$sspc" verify "$work/cut.sspc"
grep -q "recovered" "$work/out" || { echo "FAIL: verify did not report the salvage"; failures=$((failures + 1)); }
# The same cut with a byte of the first tile's payload changed: the scan
# goes on past it, tile 0 is reported lost, the others come back.
salvage_first=$(salvage_u64 "$work/a.sspc" $((salvage_index + 48)))
salvage_first_size=$(salvage_u64 "$work/a.sspc" $((salvage_index + 56)))
cp "$work/cut.sspc" "$work/hurt.sspc"
printf '\x5a' | dd of="$work/hurt.sspc" bs=1 seek=$((salvage_first + salvage_first_size / 2)) conv=notrunc status=none
expect 1 "decompress --skip-corrupt a cut file with a damaged frame" \
  "$sspc" decompress "$work/hurt.sspc" -o "$work/hurt.ply" --skip-corrupt
grep -q "tile 0 is lost, bytes $salvage_first to" "$work/err" ||
  { echo "FAIL: the salvage did not name the lost tile"; cat "$work/err"; failures=$((failures + 1)); }
salvage_rest=${salvage_whole#0}; salvage_rest=${salvage_rest#,}
[ -n "$salvage_rest" ] && "$sspc" decompress "$work/a.sspc" -o "$work/rest.ply" --tiles "$salvage_rest" -q &&
  cmp -s "$work/hurt.ply" "$work/rest.ply" ||
  { echo "FAIL: the salvage past a damaged frame did not write the tiles $salvage_rest"; failures=$((failures + 1)); }
# salvage end

# messages and verify: parser errors say sspc: error: and suggest the near
# miss; verify --json prints one document whatever the outcome; a container
# checked against an unrelated cloud fails.
expect 2 "a mistyped command" "$sspc" compres "$work/in.ply"
grep -q "^sspc: error: unknown command 'compres': did you mean 'compress'?" "$work/err" ||
  { echo "FAIL: no suggestion for compres"; cat "$work/err"; failures=$((failures + 1)); }
expect 2 "a mistyped option" "$sspc" compress "$work/in.ply" -o "$work/t.sspc" --eror 0.1
grep -q "did you mean --error?" "$work/err" || { echo "FAIL: no suggestion for --eror"; failures=$((failures + 1)); }
grep -q "/" "$work/err" && { echo "FAIL: a path in the usage message"; cat "$work/err"; failures=$((failures + 1)); }
expect 2 "a negative tile number" "$sspc" decompress "$work/a.sspc" -o "$work/n.ply" --tiles -1
grep -q "tile numbers start at 0" "$work/err" || { echo "FAIL: --tiles -1 not explained"; failures=$((failures + 1)); }
expect 0 "verify --json without a reference" "$sspc" verify "$work/a.sspc" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["passed"] is True' "$work/out" ||
  { echo "FAIL: verify --json is not one JSON document"; failures=$((failures + 1)); }
"$sspc" synth --kind lidar --points 20K -o "$work/other.ply" > /dev/null 2>&1
expect 3 "verify against an unrelated cloud" "$sspc" verify "$work/a.sspc" --reference "$work/other.ply" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["passed"] is False and d["bound"]["held"] is False' "$work/out" ||
  { echo "FAIL: verify against an unrelated cloud did not fail in its JSON"; failures=$((failures + 1)); }
expect 2 "a negative thread count" "$sspc" compress "$work/in.ply" -o "$work/t.sspc" -T -3
expect 0 "a box open in z" "$sspc" decompress "$work/a.sspc" -o "$work/open.ply" --bbox -inf,-inf,-inf,0,inf,inf -q
expect 0 "demo takes 10K as synth does" "$sspc" demo --points 10K
expect 0 "info --json gives bounds and the source format" "$sspc" info "$work/a.sspc" --json
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert len(d["bbox_min"]) == 3 and d["source_format"] == "PLY" and d["crs"] is None' "$work/out" ||
  { echo "FAIL: info --json lacks bounds, source format or crs"; failures=$((failures + 1)); }

[ "$failures" -eq 0 ] && echo "all passed" || { echo "$failures failure(s)"; exit 1; }
