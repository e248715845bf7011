#!/usr/bin/env bash
# A `compress --resume` run killed part way, by SIGKILL or SIGTERM, leaves
# no output and its journal; run again, it takes the tiles the journal holds
# and writes the bytes of a run never stopped, then removes the journal.
# Usage: resume_after_kill.sh SSPC
set -u
sspc="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$sspc" synth --kind city --points 1M -o "$work/city.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }
compress() { "$sspc" compress "$work/city.ply" --tile-points 40K -T 2 "$@"; }
compress -o "$work/plain.sspc" -q || { echo "compress failed"; exit 1; }
plain_bytes=$(stat -c %s "$work/plain.sspc")

for sig in KILL TERM; do
  out="$work/out-$sig.sspc"
  # Not through the function: $! must be sspc itself, not a subshell.
  "$sspc" compress "$work/city.ply" --tile-points 40K -T 2 -o "$out" -q --resume &
  pid=$!
  # Killed once the journal holds about a third of the tiles' bytes.
  killed=0
  for ((i = 0; i < 1200; i++)); do
    size=$(stat -c %s "$out.journal" 2>/dev/null || echo 0)
    if [ "$size" -gt $((plain_bytes / 3)) ]; then
      kill -s "$sig" "$pid" && killed=1
      break
    fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.02
  done
  wait "$pid" 2>/dev/null
  status=$?
  [ "$killed" -eq 1 ] || { fail "SIG$sig: the run ended before it could be stopped"; continue; }
  [ "$status" -ne 0 ] || fail "SIG$sig: exit 0 after the signal"
  [ -e "$out" ] && fail "SIG$sig: output left under its name"
  [ -s "$out.journal" ] || fail "SIG$sig: no journal left"
  compress -o "$out" --resume 2>"$work/log" || fail "SIG$sig: the resumed run failed: $(cat "$work/log")"
  grep -q "resumed: [1-9][0-9]* of" "$work/log" || fail "SIG$sig: no tile taken from the journal: $(cat "$work/log")"
  cmp "$work/plain.sspc" "$out" || fail "SIG$sig: resumed output differs from the run never stopped"
  compgen -G "$out.journal*" >/dev/null && fail "SIG$sig: journal left after the output was complete"
  compgen -G "$work/sspc-buckets-*" >/dev/null && fail "SIG$sig: bucket directory left after the resumed run"
  echo "ok: SIG$sig at $size journal bytes (exit $status), $(grep -o 'resumed: [0-9]* of [0-9]* tiles' "$work/log")"
done

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all resume checks passed"
