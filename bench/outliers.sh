#!/usr/bin/env bash
# The merged bunny with 10 % outliers uniform in its bounding box, compressed
# and compared with the clean scan, beside the clean scan's own run: the
# outliers must leave no artefact in the decoded cloud.
# Usage: bench/outliers.sh [DATA_DIR] [SSPC]   (defaults: ../shared/data, build/tools/sspc)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
data="${1:-$here/../../shared/data}"
sspc="${2:-$here/../build/tools/sspc}"
clean="$data/bunny-scans-merged.ply"
[ -f "$clean" ] || { echo "no $clean: nothing to measure" >&2; exit 0; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python3 "$here/py/add_outliers.py" "$clean" "$work/dirty.ply" --share 0.1 --seed 11 >&2
echo "input,summary,d2_rmse,d2_ref_to_test,d2_test_to_ref,points_out,hausdorff_trimmed"
for input in "$clean" "$work/dirty.ply"; do
  summary=$("$sspc" compress "$input" -o "$work/out.sspc" -f --error 0.00012 2>&1 | grep -E "seeds|points coded" | tail -1)
  "$sspc" decompress "$work/out.sspc" -o "$work/out.ply" -f -q
  metrics=$("$sspc" compare "$clean" "$work/out.ply" --json | python3 -c '
import json, sys
d = json.load(sys.stdin)
print(",".join(str(d[k]) for k in ("d2_rmse", "d2_rmse_ref_to_test", "d2_rmse_test_to_ref", "points_test", "hausdorff_trimmed")))')
  echo "$(basename "$input"),\"${summary#sspc: }\",$metrics"
done
