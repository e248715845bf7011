#!/usr/bin/env bash
# Whether two builds code the same bytes: the shared clouds, the LiDAR
# frames of bench/clouds-split.txt, the posed and tilted frames of
# bench/py/posed_frames.py and a moved KITTI frame, at the default and at
# --max-error, each output compared with cmp. For changes meant to keep the
# bytes (speed); prints each file that differs and a count.
# Usage: bench/same_bytes.sh OLD_SSPC NEW_SSPC [WORKDIR]
#   CITY (environment): a generated city PLY to add (e.g. city-5M.ply)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
old="$1"; new="$2"; work="${3:-$(mktemp -d)}"
data="$here/../../shared/data"
mkdir -p "$work/clouds" "$work/old" "$work/new"
c="$work/clouds"
synth() { "$new" synth -q -f "$@"; }
if [ ! -e "$c/done" ]; then
  synth -o "$c/lidar-64.ply" --points 60K --kind lidar --seed 1
  for spec in "2 60K rings:2 near-returns lidar-32-near" "3 80K duplicates lidar-64-duplicates" \
              "4 60K rings:2 lidar-32" "5 90K rings:4 near-returns lidar-16-near"; do
    set -- $spec; seed=$1; points=$2; shift 2; name="${*: -1}"; kinds=("${@:1:$#-1}")
    synth -o "$c/plain.ply" --points "$points" --kind lidar --seed "$seed"
    python3 "$here/py/variants.py" "$c/plain.ply" "$c/$name.ply" "${kinds[@]}" --seed "$seed"
  done
  rm -f "$c/plain.ply"
  for r in 16 32 64 128; do
    common=(--kind lidar --points $((r * 1875)) --rings $r --elevations uneven --mount-height 1.8)
    synth -o "$c/l$r-origin.ply" "${common[@]}"
    synth -o "$c/l$r-world.ply" "${common[@]}" --pose 512300.5,4181200.25,35.7,0.7,0.02,-0.01
    synth -o "$c/l$r-tilted.ply" "${common[@]}" --pose 100.5,-40.25,3.7,0.3,0.05,-0.03
  done
  [ -e "$data/kitti-000000.ply" ] && python3 "$here/py/translate_ply.py" "$data/kitti-000000.ply" "$c/kitti-world.ply" 512300.5 4181200.25 35.7
  touch "$c/done"
fi
inputs=()
for f in bunny-scans-merged.ply dragon-stand-merged.ply autzen.ply las/autzen_trim.las kitti-000000.ply \
         lille-street.ply las/lone-star.las; do
  if [ -e "$data/$f" ]; then inputs+=("$data/$f"); else echo "skipped (absent): $data/$f"; fi
done
inputs+=("$c"/*.ply)
[ -n "${CITY:-}" ] && inputs+=("$CITY")
same=0; differ=0
for in in "${inputs[@]}"; do
  for setting in "" "--max-error 0.0436" "--max-error 0.02" "--error 0.00012"; do
    name="$(basename "$in" | tr . _)${setting// /}"
    for side in old new; do
      bin="$old"; [ $side = new ] && bin="$new"
      $bin compress "$in" -o "$work/$side/$name.sspc" -f -q $setting 2>/dev/null || echo "failed" > "$work/$side/$name.sspc"
    done
    if cmp -s "$work/old/$name.sspc" "$work/new/$name.sspc"; then same=$((same + 1)); else
      differ=$((differ + 1)); echo "differs: $name ($(stat -c%s "$work/old/$name.sspc") -> $(stat -c%s "$work/new/$name.sspc") B)"; fi
  done
done
echo "same: $same, differ: $differ"
[ "$differ" -eq 0 ]
