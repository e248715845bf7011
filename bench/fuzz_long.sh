#!/usr/bin/env bash
# One long libFuzzer run per target, to a fixed number of executions, with
# the counts and any finding recorded. CI fuzzes for 30 s per target; this
# is the archive-grade run (10 M executions each by default).
# Usage: bench/fuzz_long.sh FUZZ_BUILD_DIR [RUNS] [OUT_DIR] [TARGET...]
#   FUZZ_BUILD_DIR  a tree configured with -DSSPC_BUILD_FUZZERS=ON and
#                   built with --target sspc_fuzzers (scripts/setup.sh makes build-fuzz)
#   RUNS            executions per target (default 10000000)
#   OUT_DIR         logs, the grown corpus and crash artefacts (default a new temporary dir);
#                   inputs already in OUT_DIR/corpus-<target> (an earlier run's) are kept
#   TARGET...       only these targets (default every one in fuzz_targets.cmake)
# One process per target, one after another: one core.
# Writes OUT_DIR/summary.csv: target,runs,seconds,exit,corpus_files. A
# non-zero exit is a finding: its input is OUT_DIR/<target>-crash-*.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
fuzz_build="${1:?usage: bench/fuzz_long.sh FUZZ_BUILD_DIR [RUNS] [OUT_DIR] [TARGET...]}"
runs="${2:-10000000}"
out="${3:-$(mktemp -d)}"
shift $(( $# < 3 ? $# : 3 ))
only=" $* "
mkdir -p "$out"
corpus_root="$here/../tests/fuzz/corpus"

# target:corpus, as tests/fuzz/fuzz_targets.cmake lists them
targets=$(sed -n 's/^ *\(fuzz_[a-z_]*:[a-z_]*\)$/\1/p' "$here/../tests/fuzz/fuzz_targets.cmake")
[ -n "$targets" ] || { echo "no fuzz targets found in tests/fuzz/fuzz_targets.cmake" >&2; exit 2; }

echo "target,runs,seconds,exit,corpus_files" > "$out/summary.csv"
status=0
for entry in $targets; do
  target="${entry%%:*}"
  corpus="${entry#*:}"
  [ "$only" = "  " ] || [[ "$only" == *" $target "* ]] || continue
  binary="$fuzz_build/tests/fuzz/$target"
  [ -x "$binary" ] || { echo "$binary: not built (build target sspc_fuzzers)" >&2; exit 2; }
  work="$out/corpus-$target"
  mkdir -p "$work"
  start=$(date +%s)
  "$binary" -runs="$runs" -seed=1 -print_final_stats=1 -rss_limit_mb=2048 -timeout=60 \
    -artifact_prefix="$out/$target-" "$work" "$corpus_root/$corpus" > "$out/$target.log" 2>&1
  rc=$?
  seconds=$(( $(date +%s) - start ))
  done_runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$target.log" | tail -1)
  echo "$target,${done_runs:-?},$seconds,$rc,$(ls "$work" | wc -l)" >> "$out/summary.csv"
  [ "$rc" -eq 0 ] || status=1
done
column -s, -t < "$out/summary.csv"
echo "logs and corpora in $out" >&2
exit $status
