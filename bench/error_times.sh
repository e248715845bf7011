#!/usr/bin/env bash
# Encode time of one cloud at --error steps: per step the least task-clock
# of RUNS runs (`perf stat -e task-clock`, one thread), and the file's
# bytes. A step is a multiple of NOISE (the default's target error, which
# `sspc info --json` gives as "error" for a default file); "default" runs
# without --error. CPU time, least of several: the figure a loaded machine
# disturbs least.
# Usage: bench/error_times.sh SSPC CLOUD NOISE [STEP...]   (default steps:
#        default 8 16 32 64 128 256)
#   RUNS (environment): runs per step, 5 unless set
#   WORK (environment): where the files go, a fresh temporary directory unless set
set -euo pipefail
sspc="$1"; cloud="$2"; noise="$3"; shift 3
steps=("$@"); [ ${#steps[@]} -eq 0 ] && steps=(default 8 16 32 64 128 256)
runs="${RUNS:-5}"; work="${WORK:-$(mktemp -d)}"
mkdir -p "$work"
printf '| --error | E | task-clock ms (least of %s) | bytes |\n|---|---:|---:|---:|\n' "$runs"
for step in "${steps[@]}"; do
  setting=(); e=default
  if [ "$step" != default ]; then
    e=$(python3 -c "print('%g' % ($step * $noise))"); setting=(--error "$e")
  fi
  out="$work/$(basename "$cloud")-$step.sspc"
  best=""
  for _ in $(seq "$runs"); do
    ms=$(perf stat -x, -e task-clock -- "$sspc" compress "$cloud" -o "$out" -f -q -T 1 "${setting[@]}" 2>&1 >/dev/null |
         awk -F, '/task-clock/{print $1}')
    [ -z "$ms" ] && { echo "failed: $sspc compress $cloud ${setting[*]}" >&2; exit 1; }
    best=$(python3 -c "print(min(float('$ms'), float('${best:-inf}')))")
  done
  label="${step}x"; [ "$step" = default ] && label=default
  printf '| %s | %s | %.0f | %s |\n' "$label" "$e" "$best" "$(stat -c%s "$out")"
done
