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

expect 2 "refuse to overwrite without -f" "$sspc" compress "$work/in.ply" -o "$work/a.sspc" -q
expect 2 "a box of five numbers" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --bbox 0,0,0,1,1
expect 2 "an inverted box" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --bbox 1,0,0,0,1,1
expect 2 "a tile that does not exist" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --tiles 0,999
expect 2 "--bbox with --tiles" "$sspc" decompress "$work/a.sspc" -o "$work/q.ply" --tiles 0 --bbox 0,0,0,1,1,1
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
printf 'ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n0 0 0 nan\n' > "$work/nan.ply"
expect 1 "an attribute that is not a number" "$sspc" compress "$work/nan.ply" -o "$work/nan.sspc"
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\nend_header\n0 0 0 0.25\n1 0 0 0.75\n' > "$work/fi.ply"
expect 0 "a float intensity into LAS" "$sspc" convert "$work/fi.ply" "$work/fi.las"
grep -q "intensity (float32) is rounded" "$work/err" || { echo "FAIL: no warning for a rounded intensity"; failures=$((failures + 1)); }
head -c 2000 "$work/attr.laz" > "$work/cut.laz"
expect 1 "a truncated LAZ" "$sspc" convert "$work/cut.laz" "$work/cut.las"
[ -e "$work/dup.sspc" ] || [ -e "$work/nan.sspc" ] || [ -e "$work/n.sspc" ] || [ -e "$work/cut.las" ] &&
  { echo "FAIL: a refused run left output"; failures=$((failures + 1)); }

[ "$failures" -eq 0 ] && echo "all passed" || { echo "$failures failure(s)"; exit 1; }
