#!/usr/bin/env bash
# `sspc compare` on clouds with attributes, end to end: the JSON is one
# object that parses, with an entry per attribute and the colour's luma, and
# the table lists them. Exit 77 (skipped) without python3.
# Usage: compare_attributes.sh SSPC SHARED_DATA_DIR
set -u
sspc="$1"
data="$2"
command -v python3 >/dev/null || { echo "skipped: no python3 to parse the JSON"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# A 10 x 10 grid with intensity, class and colour; TEST differs in the
# intensity of one point and the class of another.
write_ply() {  # write_ply FILE CHANGED
  {
    printf 'ply\nformat ascii 1.0\nelement vertex 100\n'
    printf 'property float x\nproperty float y\nproperty float z\n'
    printf 'property ushort intensity\nproperty uchar classification\n'
    printf 'property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n'
    for i in $(seq 0 99); do
      local intensity=$((i * 7 % 500)) class=$((i % 4 + 1))
      if [ "$2" = 1 ] && [ "$i" = 10 ]; then intensity=$((intensity + 10)); fi
      if [ "$2" = 1 ] && [ "$i" = 20 ]; then class=9; fi
      echo "$((i % 10)) $((i / 10)) 0 $intensity $class $((i * 2)) $((200 - i)) 50"
    done
  } >"$1"
}
write_ply "$work/ref.ply" 0
write_ply "$work/test.ply" 1

"$sspc" compare "$work/ref.ply" "$work/test.ply" --json >"$work/out.json" 2>"$work/err" ||
  { fail "compare --json"; cat "$work/err"; }
python3 - "$work/out.json" <<'PY' || fail "the JSON of the synthetic pair"
import json, math, sys
d = json.load(open(sys.argv[1]))
a = {e["name"]: e for e in d["attributes"]}
assert set(a) == {"intensity", "classification", "red", "green", "blue"}, a
assert a["intensity"]["kind"] == "continuous"
# One point of 100 off by 10, peak 693 (the largest of i * 7 mod 500).
want = 10 * math.log10(max(i * 7 % 500 for i in range(100)) ** 2 / 1.0)
assert abs(a["intensity"]["psnr"] - want) < 1e-9, a["intensity"]
assert a["intensity"]["psnr_ceiling"] is None  # infinite
assert a["classification"]["kind"] == "categorical"
assert abs(a["classification"]["agreement"] - 0.99) < 1e-12, a["classification"]
assert a["classification"]["agreement_ceiling"] == 1
assert a["red"]["psnr"] is None and a["red"]["peak"] == 255
assert d["colour"]["peak"] == 255 and d["colour"]["psnr"] is None
PY

"$sspc" compare "$work/ref.ply" "$work/test.ply" >"$work/table" 2>"$work/err" || fail "compare"
grep -q '^intensity .*continuous' "$work/table" || fail "no intensity row"
grep -q '^classification .*categorical .*99.000 %' "$work/table" || fail "no classification row"
grep -q '^colour (luma)' "$work/table" || fail "no colour row"

las="$data/las/autzen_trim.las"
if [ -f "$las" ]; then
  "$sspc" compare "$las" "$las" --json >"$work/autzen.json" 2>"$work/err" ||
    { fail "compare autzen_trim.las"; cat "$work/err"; }
  python3 - "$work/autzen.json" <<'PY' || fail "the JSON of autzen_trim.las against itself"
import json, sys
d = json.load(open(sys.argv[1]))
a = {e["name"]: e for e in d["attributes"]}
for name in ("intensity", "classification", "gps_time", "red", "green", "blue"):
    assert name in a, name
assert "colour" in d
PY
else
  echo "skipped: autzen_trim.las is absent from $data/las"
fi

[ "$failures" -eq 0 ] && echo "all passed"
exit $((failures > 0))
