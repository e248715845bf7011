#!/usr/bin/env bash
# A run that cannot finish leaves nothing half written:
# - a write refused by the file system (a file size limit, `ulimit -f`, with
#   SIGXFSZ ignored so that write() fails with EFBIG as on a full disk):
#   compress (on its bucket files or on its output) and decompress exit 1
#   with a message naming the file and the reason;
# - SIGINT, SIGTERM or SIGHUP in the middle of a run: exit 1 and a message;
# - in both cases nothing under the output name, no temporary file, no
#   bucket directory, and an existing output (-f) untouched;
# - SIGKILL: still nothing under the output name and no temporary output
#   (it is an unnamed file until complete); only the bucket directory
#   "sspc-buckets-<pid>-XXXXXX" of a compress run remains, as documented,
#   and the next compress under the same --tmp removes it.
# Usage: no_partial_output.sh SSPC
set -u
sspc="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$sspc" synth --kind city --points 2M -o "$work/big.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }
"$sspc" compress "$work/big.ply" -o "$work/big.sspc" --tile-points 100K -q || { echo "compress failed"; exit 1; }
"$sspc" synth --kind city --points 300K -o "$work/small.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }

# Every run writes into $work/out, which must hold only what `keep` lists.
mkdir "$work/out"
clean_out() { rm -rf "$work/out"; mkdir "$work/out"; }
expect_left() {  # expect_left WHAT NAME...: the exact entries of $work/out
  local want got
  want=$(printf '%s\n' "${@:2}" | sed '/^$/d' | sort)
  got=$(ls -A "$work/out" | sort)
  [ "$got" = "$want" ] || fail "$1: left [$(echo $got)], expected [$(echo $want)]"
}

# expect_refused WHAT LIMIT_KB FILE cmd...: runs cmd under a file size
# limit; the message must name FILE (a pattern) and the reason.
expect_refused() {
  local what="$1" limit="$2" file="$3" status
  shift 3
  (trap '' XFSZ; ulimit -f "$limit"; exec "$@") >"$work/log" 2>&1
  status=$?
  [ "$status" -eq 1 ] || fail "$what: exit $status, expected 1: $(cat "$work/log")"
  grep -Eq "sspc: error: .*$file.*File too large" "$work/log" ||
    fail "$what: no clear message: $(cat "$work/log")"
  echo "ok: $what: $(grep 'sspc: error' "$work/log")"
}

clean_out
expect_refused "compress, bucket files over the limit" 200 "sspc-buckets-.*/tile-" \
  "$sspc" compress "$work/small.ply" -o "$work/out/a.sspc" --tile-points 40K -q
expect_left "compress refused on its buckets"
# One tile: coded from memory, so only the output is written.
expect_refused "compress, output over the limit" 2 "out/a.sspc" \
  "$sspc" compress "$work/small.ply" -o "$work/out/a.sspc" -q
expect_left "compress refused on its output"
expect_refused "decompress, output over the limit" 1000 "out/a.ply" \
  "$sspc" decompress "$work/big.sspc" -o "$work/out/a.ply" -q
expect_left "decompress refused"
printf 'old' >"$work/out/a.ply"
expect_refused "decompress -f over an existing output" 1000 "out/a.ply" \
  "$sspc" decompress "$work/big.sspc" -o "$work/out/a.ply" -f -q
[ "$(cat "$work/out/a.ply")" = "old" ] || fail "a refused decompress -f changed the existing output"
expect_left "decompress -f refused" a.ply

# wait_until PID CONDITION: polls CONDITION while PID runs; false if PID ended first.
wait_until() {
  local pid="$1" i
  for ((i = 0; i < 1200; i++)); do
    eval "$2" && return 0
    kill -0 "$pid" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
# The run has its unnamed output (or named temporary) open in $work/out.
writing_output() { ls -l "/proc/$1/fd" 2>/dev/null | grep -q "$work/out/"; }
buckets_exist() { compgen -G "$work/out/sspc-buckets-*" >/dev/null; }

# interrupt WHAT SIGNAL STAGE cmd...: starts cmd, sends SIGNAL once STAGE holds.
interrupt() {
  local what="$1" signal="$2" stage="$3" pid status
  shift 3
  "$@" >"$work/log" 2>&1 &
  pid=$!
  if ! wait_until "$pid" "$stage $pid"; then
    wait "$pid"
    fail "$what: the run ended before it reached the stage to interrupt"
    return
  fi
  kill -s "$signal" "$pid"
  killed_pid="$pid"
  wait "$pid" 2>/dev/null
  status=$?
  if [ "$signal" = KILL ]; then
    [ "$status" -eq 137 ] || fail "$what: exit $status, expected death by SIGKILL (137)"
  else
    [ "$status" -eq 1 ] || fail "$what: exit $status, expected 1: $(cat "$work/log")"
    grep -q "interrupted by SIG$signal" "$work/log" || fail "$what: no message: $(cat "$work/log")"
  fi
  echo "ok: $what: $(grep 'sspc: error' "$work/log" || echo "killed")"
}

compress_big=("$sspc" compress "$work/big.ply" -o "$work/out/c.sspc" --tile-points 100K -T 2 -q --tmp "$work/out")
clean_out
interrupt "SIGINT while compress buckets" INT buckets_exist "${compress_big[@]}"
expect_left "compress after SIGINT"
interrupt "SIGTERM while compress codes" TERM "writing_output" "${compress_big[@]}"
expect_left "compress after SIGTERM"
printf 'old' >"$work/out/c.sspc"
interrupt "SIGHUP while compress -f codes" HUP "writing_output" "${compress_big[@]}" -f
[ "$(cat "$work/out/c.sspc")" = "old" ] || fail "an interrupted compress -f changed the existing output"
expect_left "compress -f after SIGHUP" c.sspc
clean_out
interrupt "SIGINT while decompress writes" INT "writing_output" \
  "$sspc" decompress "$work/big.sspc" -o "$work/out/d.ply" -T 2 -q
expect_left "decompress after SIGINT"

interrupt "SIGKILL while decompress writes" KILL "writing_output" \
  "$sspc" decompress "$work/big.sspc" -o "$work/out/d.ply" -T 2 -q
expect_left "decompress after SIGKILL"
interrupt "SIGKILL while compress codes" KILL "writing_output" "${compress_big[@]}"
left=$(ls -A "$work/out")
[[ "$left" =~ ^sspc-buckets-${killed_pid}-[A-Za-z0-9]{6}$ ]] ||
  fail "compress after SIGKILL: left [$left], expected only the bucket directory sspc-buckets-$killed_pid-XXXXXX"
"$sspc" compress "$work/big.ply" -o "$work/out/c.sspc" --tile-points 100K -T 2 -q --tmp "$work/out" ||
  fail "compress after a killed one failed"
left=$(ls -A "$work/out")
[ "$left" = "c.sspc" ] || fail "the next compress left [$left], expected only c.sspc (the killed run's buckets removed)"

[ "$failures" -eq 0 ] && echo "all passed" || { echo "$failures failure(s)"; exit 1; }
