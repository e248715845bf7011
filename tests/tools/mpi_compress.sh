#!/usr/bin/env bash
# One compression job over MPI ranks (mpirun --oversubscribe on any core
# count) against `sspc compress` in one process:
# - 2 and 3 ranks write the same bytes, each rank reading its share of the
#   input in pass 1 (none the whole of it); so do 3 ranks on a cloud of one
#   tile (ranks with nothing to code);
# - the same on a scene of three files (LAS, PLY, XYZ), on two XYZ files
#   over 3 ranks, and on two LAZ files of one chunk each over 3 ranks, one
#   of which has nothing to read;
# - the same on one XYZ file (CRLF, a header line, comments), one ascii
#   PLY, one binary and one ascii PCD, one COPC file (the shared data's;
#   skipped when absent), each cut among the ranks (text by bytes of its
#   lines, COPC at its nodes' chunks): no rank reads the whole file;
# - an ascii PLY and an ascii PCD short of the points their headers
#   declare: every rank fails with the message of one process, no output;
#   with lines past the count: the bytes of one process;
# - ranks that see different inputs: a clear error, no output;
# - a rank that fails (its bucket part refused by a file size limit) ends
#   the job non-zero with no output, no partial file and no bucket directory;
# - a rank killed with SIGKILL part way, or the whole job stopped by SIGTERM,
#   ends the job non-zero with no output; `--resume` on another rank count
#   then takes the finished tiles from the journal parts and writes the
#   same bytes, leaving no partial output or bucket directory;
# - decompress --split on 3 ranks: the rank files in order hold the points
#   of a whole decode, in its order; without --split, one file of the bytes
#   one process writes (PLY, LAS, LAZ, XYZ on 2 to 5 ranks).
# Usage: mpi_compress.sh MPIEXEC SSPC [SHARED_DATA]
set -u
mpiexec="$1"
sspc="$2"
data="${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# OpenMPI refuses root unless told; CI runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ranks() { local n="$1"; shift; "$mpiexec" -np "$n" --oversubscribe "$@"; }

"$sspc" synth --kind city --points 600K -o "$work/city.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }
"$sspc" synth --kind city --points 60K --seed 2 -o "$work/small.ply" >/dev/null 2>&1 || { echo "synth failed"; exit 1; }
opts=(--tile-points 25K -T 1)
"$sspc" compress "$work/city.ply" -o "$work/one.sspc" "${opts[@]}" -q || { echo "compress failed"; exit 1; }
"$sspc" compress "$work/small.ply" -o "$work/small-one.sspc" -T 1 -q || { echo "compress failed"; exit 1; }
left_over() { compgen -G "$work/$1.partial-*" >/dev/null || compgen -G "$work/sspc-buckets-*" >/dev/null; }

# "sspc: pass 1: points read by rank: A B C of T": N counts, every one below
# T when N >= 2 (no rank reads the whole input), together T; at least
# `empty` of them 0.
check_reads() {
  local log="$1" n="$2" what="$3" empty="${4:-0}" line sum=0 zeros=0 total c
  line=$(grep -o 'points read by rank: .*' "$log") || { fail "$what: no count of the points each rank read"; return; }
  read -r -a words <<<"${line#points read by rank: }"
  total="${words[-1]}"
  [ "${#words[@]}" -eq $((n + 2)) ] && [ "${words[-2]}" = of ] || { fail "$what: not $n counts: $line"; return; }
  for c in "${words[@]:0:n}"; do
    [ "$c" -lt "$total" ] || fail "$what: a rank read the whole input: $line"
    sum=$((sum + c))
    [ "$c" -eq 0 ] && zeros=$((zeros + 1))
  done
  [ "$sum" -eq "$total" ] || fail "$what: the ranks read $sum points of $total: $line"
  [ "$zeros" -ge "$empty" ] || fail "$what: no rank without a share: $line"
}

# "sspc: coding: tiles by rank: A B C; M points/s by rank: ...": N tile
# counts that add up to the file's, each rank with a share coding some.
check_coding() {
  local log="$1" n="$2" tiles="$3" what="$4" line sum=0 c
  line=$(grep -o 'coding: tiles by rank: [0-9 ]*' "$log") || { fail "$what: no tiles by rank"; return; }
  read -r -a words <<<"${line#coding: tiles by rank: }"
  [ "${#words[@]}" -eq "$n" ] || { fail "$what: not $n tile counts: $line"; return; }
  for c in "${words[@]}"; do
    [ "$c" -gt 0 ] || fail "$what: a rank coded no tile: $line"
    sum=$((sum + c))
  done
  [ "$sum" -eq "$tiles" ] || fail "$what: the ranks coded $sum tiles of $tiles: $line"
}

for n in 2 3; do
  ranks "$n" "$sspc" compress "$work/city.ply" -o "$work/np$n.sspc" "${opts[@]}" 2>"$work/log" ||
    fail "-np $n: exit $?: $(cat "$work/log")"
  cmp "$work/one.sspc" "$work/np$n.sspc" && echo "ok: -np $n: the bytes of one process ($(grep -o '[0-9]* tiles' "$work/log" | head -1))" ||
    fail "-np $n: output differs from one process"
  check_reads "$work/log" "$n" "-np $n"
  echo "ok: -np $n: pass 1 split, $(grep -o 'points read by rank: .*' "$work/log")"
  check_coding "$work/log" "$n" "$(grep -o '^sspc: [0-9]* tiles' "$work/log" | grep -o '[0-9]*')" "-np $n"
  echo "ok: -np $n: $(grep -o 'coding: tiles by rank: .*' "$work/log")"
done

# The city cut into three files of three formats: LAS and binary PLY are cut
# at records, XYZ at bytes. Two LAZ files of one chunk each on three ranks
# leave one rank with nothing to read.
mkdir -p "$work/scene" "$work/text"
"$sspc" convert "$work/city.ply" "$work/scene/a.las" --bbox=-inf,-inf,-inf,-5,inf,inf -q &&
  "$sspc" convert "$work/city.ply" "$work/scene/b.ply" --bbox=-5,-inf,-inf,5,inf,inf -q &&
  "$sspc" convert "$work/city.ply" "$work/scene/c.xyz" --bbox=5,-inf,-inf,inf,inf,inf -q &&
  "$sspc" convert "$work/scene/b.ply" "$work/text/b.xyz" -q && cp "$work/scene/c.xyz" "$work/text/" ||
  { echo "cutting the city failed"; exit 1; }
mkdir -p "$work/chunks"
"$sspc" convert "$work/city.ply" "$work/chunks/a.laz" --bbox=-inf,-inf,-inf,-12,inf,inf -q &&
  "$sspc" convert "$work/city.ply" "$work/chunks/b.laz" --bbox=12,-inf,-inf,inf,inf,inf -q ||
  { echo "cutting the city to LAZ failed"; exit 1; }
scene_opts=("${opts[@]}" --attributes none)
for scene in scene text chunks; do
  "$sspc" compress "$work/$scene" -o "$work/$scene-one.sspc" "${scene_opts[@]}" -q || { echo "compress $scene failed"; exit 1; }
done
for n in 2 3; do
  ranks "$n" "$sspc" compress "$work/scene" -o "$work/scene-np$n.sspc" "${scene_opts[@]}" 2>"$work/log" ||
    fail "three files, -np $n: exit $?: $(cat "$work/log")"
  cmp "$work/scene-one.sspc" "$work/scene-np$n.sspc" || fail "three files, -np $n: output differs from one process"
  check_reads "$work/log" "$n" "three files, -np $n"
  echo "ok: three files (LAS, PLY, XYZ), -np $n: the same bytes, $(grep -o 'points read by rank: .*' "$work/log")"
done
ranks 3 "$sspc" compress "$work/text" -o "$work/text-np3.sspc" "${scene_opts[@]}" 2>"$work/log" ||
  fail "two XYZ files, -np 3: exit $?: $(cat "$work/log")"
cmp "$work/text-one.sspc" "$work/text-np3.sspc" || fail "two XYZ files, -np 3: output differs from one process"
check_reads "$work/log" 3 "two XYZ files, -np 3"
echo "ok: two XYZ files on 3 ranks, cut by bytes: the same bytes, $(grep -o 'points read by rank: .*' "$work/log")"
ranks 3 "$sspc" compress "$work/chunks" -o "$work/chunks-np3.sspc" "${scene_opts[@]}" 2>"$work/log" ||
  fail "two LAZ files, -np 3: exit $?: $(cat "$work/log")"
cmp "$work/chunks-one.sspc" "$work/chunks-np3.sspc" || fail "two LAZ files, -np 3: output differs from one process"
check_reads "$work/log" 3 "two LAZ files of one chunk, -np 3" 1
echo "ok: two LAZ files of one chunk on 3 ranks, one with nothing to read: the same bytes, $(grep -o 'points read by rank: .*' "$work/log")"

# One file alone, of each format a share begins in by other means than a
# record's offset: text (XYZ with CRLF line ends, a header line and
# comments; ascii PLY; ascii PCD) at the lines that start in its bytes,
# binary PCD at any record, COPC at its octree nodes' chunks.
mkdir -p "$work/alone"
"$sspc" synth --kind city --points 60K --seed 3 -o "$work/mid.ply" >/dev/null 2>&1 &&
  "$sspc" convert "$work/mid.ply" "$work/mid.xyz" -q &&
  "$sspc" convert "$work/mid.ply" "$work/alone/binary.pcd" -q &&
  "$sspc" synth --kind city --points 60K --seed 4 --ascii -o "$work/alone/ascii.ply" >/dev/null 2>&1 ||
  { echo "making the single files failed"; exit 1; }
{ printf '# the city, with a header line\r\nx y z\r\n'; awk 'NR % 2000 == 0 { print "# line " NR "\r" } { print $0 "\r" }' "$work/mid.xyz"; } >"$work/alone/crlf.xyz"
points=$(wc -l <"$work/mid.xyz")
{ printf '# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n'
  printf 'WIDTH %d\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n' "$points" "$points"
  cat "$work/mid.xyz"; } >"$work/alone/ascii.pcd"
alone=("$work"/alone/*)
# The COPC scan cropped to a tenth (its nodes that meet the box, their
# chunks in file order), to keep the test short.
copc="$data/las/lone-star.copc.laz"
if [ -n "$data" ] && [ -f "$copc" ]; then alone+=("$copc"); else echo "skipped: COPC alone ($copc is absent)"; fi
for input in "${alone[@]}"; do
  name=$(basename "$input")
  alone_opts=(--tile-points 15K -T 1)
  [ "$input" = "$copc" ] && alone_opts=(--tile-points 20K -T 1 --bbox=-inf,-inf,-inf,515385,inf,inf)
  "$sspc" compress "$input" -o "$work/alone-one.sspc" "${alone_opts[@]}" -f -q || { fail "$name: one process: exit $?"; continue; }
  for n in 2 3; do
    ranks "$n" "$sspc" compress "$input" -o "$work/alone-np$n.sspc" "${alone_opts[@]}" -f 2>"$work/log" ||
      { fail "$name, -np $n: exit $?: $(cat "$work/log")"; continue; }
    cmp "$work/alone-one.sspc" "$work/alone-np$n.sspc" || fail "$name, -np $n: output differs from one process"
    check_reads "$work/log" "$n" "$name, -np $n"
    echo "ok: $name alone, -np $n: the same bytes, $(grep -o 'points read by rank: .*' "$work/log")"
  done
done

# An ascii PLY and an ascii PCD whose headers declare 8000 points: short
# of 10 lines, one process fails (the reader's message: the file, the line
# at its end, the points found and declared) and so does every rank of a
# job, with that message, leaving no output; with 3 lines past the count,
# which one process does not read, the job writes its bytes.
mkdir -p "$work/declared"
declared() {  # NAME LINES: the first LINES lines of mid.xyz under a header declaring 8000
  local header
  case "$1" in
    *.ply) header='ply\nformat ascii 1.0\nelement vertex 8000\nproperty double x\nproperty double y\nproperty double z\nend_header\n' ;;
    *.pcd) header='# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 8000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 8000\nDATA ascii\n' ;;
  esac
  { printf "$header"; head -n "$2" "$work/mid.xyz"; } >"$work/declared/$1"
}
declared_opts=(--tile-points 2K -T 1)
for kind in ply pcd; do
  declared "short.$kind" 7990
  "$sspc" compress "$work/declared/short.$kind" -o "$work/short.sspc" "${declared_opts[@]}" -q 2>"$work/log"
  status=$?
  alone_says=$(sed -n 's/^sspc: error: //p' "$work/log")
  [ "$status" -eq 1 ] && [[ "$alone_says" == *"short.$kind: line "*": file ends after 7990 of 8000 "* ]] ||
    { fail "short.$kind, one process: exit $status, $(cat "$work/log")"; continue; }
  for n in 2 3; do
    # mpirun told not to end the other ranks when one exits non-zero, so
    # that each rank's own exit is seen (mpirun's is then 0).
    ranks "$n" --mca orte_abort_on_non_zero_status 0 bash -c \
      '"$@"; status=$?; echo "$status" >"'"$work"'/rank-exit.$OMPI_COMM_WORLD_RANK"; exit "$status"' _ \
      "$sspc" compress "$work/declared/short.$kind" -o "$work/short.sspc" "${declared_opts[@]}" -q 2>"$work/log"
    exits=$(cat "$work"/rank-exit.* 2>/dev/null | tr '\n' ' ')
    rm -f "$work"/rank-exit.*
    [ "$exits" = "$(printf '1 %.0s' $(seq "$n"))" ] || fail "short.$kind, -np $n: exits by rank: $exits"
    grep -qxF "sspc: error: rank 0 of $n: $alone_says" "$work/log" ||
      fail "short.$kind, -np $n: not the message of one process ($alone_says): $(cat "$work/log")"
    [ -e "$work/short.sspc" ] && { fail "short.$kind, -np $n: output left"; rm -f "$work/short.sspc"; }
    left_over short.sspc && fail "short.$kind, -np $n: partial output or bucket directory left"
    echo "ok: short.$kind, -np $n: exits by rank $exits, the message of one process: $alone_says"
  done
  declared "long.$kind" 8003
  "$sspc" compress "$work/declared/long.$kind" -o "$work/long-one.sspc" "${declared_opts[@]}" -f -q ||
    { fail "long.$kind, one process: exit $?"; continue; }
  for n in 2 3; do
    ranks "$n" "$sspc" compress "$work/declared/long.$kind" -o "$work/long-np$n.sspc" "${declared_opts[@]}" -f 2>"$work/log" ||
      { fail "long.$kind, -np $n: exit $?: $(cat "$work/log")"; continue; }
    cmp "$work/long-one.sspc" "$work/long-np$n.sspc" || fail "long.$kind, -np $n: output differs from one process"
    grep -q "points read by rank: .* of 8000$" "$work/log" || fail "long.$kind, -np $n: not 8000 points read: $(cat "$work/log")"
    echo "ok: long.$kind (3 lines past its 8000), -np $n: the bytes of one process, $(grep -o 'points read by rank: .*' "$work/log")"
  done
done

# Ranks that see different inputs (here told different directories): a
# clear error, no output, nothing left.
"$mpiexec" --oversubscribe -np 1 "$sspc" compress "$work/scene" -o "$work/views.sspc" "${scene_opts[@]}" -q : \
  -np 1 "$sspc" compress "$work/text" -o "$work/views.sspc" "${scene_opts[@]}" -q 2>"$work/log"
status=$?
[ "$status" -ne 0 ] || fail "different inputs: exit 0"
grep -q "rank 1 of 2: .*the input differs between the processes of the job" "$work/log" ||
  fail "different inputs: no clear message: $(cat "$work/log")"
[ -e "$work/views.sspc" ] && fail "different inputs: output left"
left_over views && fail "different inputs: partial output or bucket directory left"
echo "ok: ranks that see different inputs: exit $status, $(grep -o 'the input differs[^:]*' "$work/log" | head -1)"
ranks 3 "$sspc" compress "$work/small.ply" -o "$work/small-np3.sspc" -T 1 -q || fail "-np 3, one tile: exit $?"
cmp "$work/small-one.sspc" "$work/small-np3.sspc" && echo "ok: -np 3 on one tile: the same bytes" ||
  fail "-np 3, one tile: output differs"
# Under a bound far below the city's noise its one tile codes no patch, and
# the file carries one zero atom, not the learnt dictionary: so do the ranks'.
"$sspc" compress "$work/small.ply" -o "$work/bare-one.sspc" --max-error 0.001 -T 1 -q || fail "compress, no patches: exit $?"
ranks 2 "$sspc" compress "$work/small.ply" -o "$work/bare-np2.sspc" --max-error 0.001 -T 1 -q ||
  fail "-np 2, one tile without patches: exit $?"
cmp "$work/bare-one.sspc" "$work/bare-np2.sspc" &&
  echo "ok: -np 2 on one tile without patches: the same bytes ($("$sspc" info "$work/bare-one.sspc" | grep -o 'atoms [0-9]*'))" ||
  fail "-np 2, one tile without patches: output differs"

# decompress --split on 3 ranks: the rank files in order hold a whole decode's points.
"$sspc" decompress "$work/one.sspc" -o "$work/whole.ply" -q || fail "decompress: exit $?"
ranks 3 "$sspc" decompress "$work/one.sspc" -o "$work/part.ply" --split -q || fail "decompress --split: exit $?"
body() {  # the vertex bytes of a binary PLY
  local at
  at=$(grep -abo "end_header" "$1" | head -1 | cut -d: -f1)
  tail -c +$((at + 12)) "$1"
}
cat <(body "$work/part.0.ply") <(body "$work/part.1.ply") <(body "$work/part.2.ply") | cmp - <(body "$work/whole.ply") &&
  echo "ok: decompress --split on 3 ranks: the points of a whole decode, in its order" ||
  fail "decompress --split: the rank files differ from a whole decode"
# Without --split, one file: the bytes of a single process, in every
# format (LAS with the city's attributes through a LAS copy), whatever the
# rank count, with rank 0 taking the one tile of a --tiles run that the
# share would give another rank; no part left beside it.
"$sspc" convert "$work/city.ply" "$work/city.las" -q && "$sspc" compress "$work/city.las" -o "$work/las.sspc" "${opts[@]}" -q ||
  fail "compress of the LAS copy: exit $?"
for case in "one.sspc ply 3" "las.sspc las 2" "las.sspc laz 3" "one.sspc xyz 5"; do
  read -r file ext n <<<"$case"
  "$sspc" decompress "$work/$file" -o "$work/single.$ext" -q -T 1 || fail "decompress $file to .$ext: exit $?"
  ranks "$n" "$sspc" decompress "$work/$file" -o "$work/ordered.$ext" -T 1 2>"$work/log" ||
    fail "-np $n decompress to .$ext: exit $?: $(cat "$work/log")"
  cmp "$work/single.$ext" "$work/ordered.$ext" && echo "ok: -np $n decompress to one .$ext: the bytes of one process" ||
    fail "-np $n decompress to one .$ext: differs from one process"
done
"$sspc" decompress "$work/one.sspc" --tiles 0 -o "$work/single.ply" -q -f -T 1
ranks 3 "$sspc" decompress "$work/one.sspc" --tiles 0 -o "$work/ordered.ply" -q -f -T 1 || fail "-np 3 --tiles 0: exit $?"
cmp "$work/single.ply" "$work/ordered.ply" && echo "ok: -np 3 decompress of one tile: the bytes of one process" ||
  fail "-np 3 decompress of one tile differs"
compgen -G "$work/.sspc-ranks-*" >/dev/null && fail "decompress under mpirun left its parts behind"
# Rank 1 cannot write its part: every rank fails, and neither the output
# nor any part is left.
ranks 2 bash -c 'trap "" XFSZ; [ "$OMPI_COMM_WORLD_RANK" = 1 ] && ulimit -f 1; exec "$@"' _ \
  "$sspc" decompress "$work/one.sspc" -o "$work/failed.ply" -T 1 2>"$work/log"
status=$?
[ "$status" -eq 1 ] && [ ! -e "$work/failed.ply" ] && ! compgen -G "$work/.sspc-ranks-*" >/dev/null &&
  ! compgen -G "$work/failed.ply.partial-*" >/dev/null &&
  echo "ok: a rank that cannot write its part: exit 1, nothing left, $(grep -o 'rank 1 of 2[^:]*' "$work/log" | head -1)" ||
  fail "a failing part: exit $status, left: $(ls -a "$work" | grep -e failed -e sspc-ranks | tr '\n' ' ') $(cat "$work/log")"

# Rank 1 cannot write files past 1 KB: its first bucket part in pass 1
# fails, every rank fails, nothing is left but the journal.
ranks 2 bash -c 'trap "" XFSZ; [ "$OMPI_COMM_WORLD_RANK" = 1 ] && ulimit -f 1; exec "$@"' _ \
  "$sspc" compress "$work/city.ply" -o "$work/fail.sspc" "${opts[@]}" --resume -q 2>"$work/log"
status=$?
[ "$status" -ne 0 ] || fail "failing rank: exit 0"
grep -q "rank 1 of 2: .*/tile-[0-9]*-own.1.bin: cannot write bucket file: File too large" "$work/log" ||
  fail "failing rank: no clear message: $(cat "$work/log")"
[ -e "$work/fail.sspc" ] && fail "failing rank: output left"
left_over fail && fail "failing rank: partial output or bucket directory left"
echo "ok: a failing rank: exit $status, $(grep -o 'rank 1 of 2: .*' "$work/log" | head -1)"

# SIGKILL of rank 1 once its journal part holds a few tiles, then a resume on 3 ranks.
ranks 2 "$sspc" compress "$work/city.ply" -o "$work/kill.sspc" "${opts[@]}" --resume -q 2>"$work/log" &
launcher=$!
killed=0
for ((i = 0; i < 1500; i++)); do
  if [ "$(stat -c %s "$work/kill.sspc.journal-1" 2>/dev/null || echo 0)" -gt 6000 ]; then
    for p in $(pgrep -f "compress $work/city.ply -o $work/kill.sspc"); do
      if tr '\0' '\n' <"/proc/$p/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then
        kill -KILL "$p" && killed=1
      fi
    done
    break
  fi
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.02
done
wait "$launcher"
status=$?
if [ "$killed" -eq 0 ]; then
  fail "kill: the job ended before rank 1 could be killed"
else
  [ "$status" -ne 0 ] || fail "kill: exit 0 after a rank was killed"
  [ -e "$work/kill.sspc" ] && fail "kill: output left"
  ranks 3 "$sspc" compress "$work/city.ply" -o "$work/kill.sspc" "${opts[@]}" --resume 2>"$work/log" ||
    fail "resume on 3 ranks: exit $?: $(cat "$work/log")"
  grep -q "resumed: [1-9][0-9]* of" "$work/log" || fail "resume: no tile taken from the journal: $(cat "$work/log")"
  cmp "$work/one.sspc" "$work/kill.sspc" || fail "resume: output differs from one process"
  compgen -G "$work/kill.sspc.journal*" >/dev/null && fail "resume: journal left after the output was complete"
  left_over kill && fail "resume: partial output or bucket directory left"
  echo "ok: rank 1 killed (exit $status), resumed on 3 ranks: $(grep -o 'resumed: [0-9]* of [0-9]* tiles' "$work/log")"
fi

# SIGTERM to the whole job, ranks and launcher, as a scheduler sends it at a
# time limit (mpirun alone passes it on late), then a resume on one rank.
ranks 2 "$sspc" compress "$work/city.ply" -o "$work/term.sspc" "${opts[@]}" --resume -q 2>"$work/log" &
launcher=$!
stopped=0
for ((i = 0; i < 1500; i++)); do
  if [ "$(stat -c %s "$work/term.sspc.journal-1" 2>/dev/null || echo 0)" -gt 6000 ]; then
    kill -TERM $(pgrep -f "compress $work/city.ply -o $work/term.sspc") "$launcher" && stopped=1
    break
  fi
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.02
done
wait "$launcher"
status=$?
if [ "$stopped" -eq 0 ]; then
  fail "SIGTERM: the job ended before it could be stopped"
else
  [ "$status" -ne 0 ] || fail "SIGTERM: exit 0"
  [ -e "$work/term.sspc" ] && fail "SIGTERM: output left"
  ranks 1 "$sspc" compress "$work/city.ply" -o "$work/term.sspc" "${opts[@]}" --resume 2>"$work/log" ||
    fail "resume on 1 rank: exit $?: $(cat "$work/log")"
  grep -q "resumed: [1-9][0-9]* of" "$work/log" || fail "resume after SIGTERM: no tile taken from the journal: $(cat "$work/log")"
  cmp "$work/one.sspc" "$work/term.sspc" || fail "resume after SIGTERM: output differs from one process"
  left_over term && fail "resume after SIGTERM: partial output or bucket directory left"
  echo "ok: SIGTERM to the job (exit $status), resumed on 1 rank: $(grep -o 'resumed: [0-9]* of [0-9]* tiles' "$work/log")"
fi

[ "$failures" -eq 0 ] || { echo "$failures failure(s)"; exit 1; }
echo "all MPI checks passed"
