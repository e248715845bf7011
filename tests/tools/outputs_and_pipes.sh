#!/usr/bin/env bash
# Outputs that are not regular files, and pipes (docs/robustness.md,
# "Outputs and pipes"): stdout, /dev/stdout, /dev/null, a FIFO and a
# symbolic link are written through (or followed), never replaced; "-" is
# stdin and stdout for compress, decompress and convert, and a piped input
# gives exactly the points the same file gives; default output names.
# Each case says the command, the exit status, the message and what is
# left on disk.
# Usage: outputs_and_pipes.sh SSPC
set -u
sspc="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
export TMPDIR="$work/tmp"  # spools and buckets of stream outputs go here: checked empty at the end
mkdir -p "$TMPDIR"
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

# check STATUS DESCRIPTION cmd...: runs cmd with stdout to $work/out and stderr to $work/err.
check() {
  local want="$1" what="$2"; shift 2
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then fail "$what: exit $got, expected $want"; cat "$work/err"; else ok "$what"; fi
}
says() { grep -q -- "$1" "$work/err" || { fail "$2: stderr lacks \"$1\""; cat "$work/err"; }; }
same() { cmp -s "$1" "$2" && ok "$3" || fail "$3: $1 and $2 differ"; }

cd "$work" || exit 1
"$sspc" synth --points 20K -o x.ply > /dev/null 2>&1 || exit 1
"$sspc" convert x.ply x.las -q && "$sspc" convert x.ply x.xyz -q || exit 1
"$sspc" compress x.ply -o ref.sspc -q && "$sspc" decompress ref.sspc -o ref.ply -q || exit 1

# /dev/null: exit 0, and it is still a character device (as root the old
# code renamed a regular file over it).
check 0 "compress -o /dev/null -f" "$sspc" compress x.ply -o /dev/null -f -q
[ -c /dev/null ] && ok "/dev/null is still a character device ($(id -u) is the uid)" || fail "/dev/null replaced"
check 0 "decompress -o /dev/null (no -f needed for a device)" "$sspc" decompress ref.sspc -o /dev/null -q
[ -c /dev/null ] || fail "/dev/null replaced by decompress"

# /dev/stdout and -c: the bytes arrive on stdout, equal to a file output's;
# through a pipe as well as a redirected file. Nothing named "stdout" appears.
check 0 "compress -o /dev/stdout > file" "$sspc" compress x.ply -o /dev/stdout -q
same out ref.sspc "compress -o /dev/stdout gives the file's bytes"
"$sspc" compress x.ply -o /dev/stdout -q | cat > piped.sspc
same piped.sspc ref.sspc "compress -o /dev/stdout | cat gives the file's bytes"
check 0 "compress -c" "$sspc" compress -c x.ply -q
same out ref.sspc "compress -c gives the file's bytes"
"$sspc" decompress ref.sspc -o - -q | cat > piped.ply
same piped.ply ref.ply "decompress -o - | cat (PLY spooled, then copied) gives the file's bytes"
"$sspc" decompress ref.sspc -o ref.las -q
check 0 "decompress -c --format las" "$sspc" decompress ref.sspc -c --format las -q
same out ref.las "decompress -c --format las gives the .las file's bytes"
check 2 "--format that disagrees with -o's extension" "$sspc" decompress ref.sspc -o wrong.ply --format las
says "disagrees" "--format against the extension"; [ -e wrong.ply ] && fail "a refused run left wrong.ply"

# A FIFO: written through (read by cat in the background), still a FIFO.
mkfifo fifo.sspc
cat fifo.sspc > from-fifo.sspc & reader=$!
check 0 "compress -o FIFO" "$sspc" compress x.ply -o fifo.sspc -q
wait "$reader"
same from-fifo.sspc ref.sspc "a FIFO gets the file's bytes"
[ -p fifo.sspc ] && ok "the FIFO is still a FIFO" || fail "the FIFO was replaced"
mkfifo fifo.ply
cat fifo.ply > from-fifo.ply & reader=$!
check 0 "decompress -o FIFO.ply (header filled in, then sent)" "$sspc" decompress ref.sspc -o fifo.ply -q
wait "$reader"
same from-fifo.ply ref.ply "a FIFO gets the decoded file's bytes"

# A symbolic link: the file it names is replaced (with -f), the link stays.
mkdir -p real && cp x.ply real/old.sspc && ln -s real/old.sspc link.sspc
check 2 "compress onto a link to an existing file, no -f" "$sspc" compress x.ply -o link.sspc
says "link.sspc (a link to real/old.sspc): exists; use -f" "refusal names the link and its target"
check 0 "compress onto the link with -f" "$sspc" compress x.ply -o link.sspc -f -q
[ -L link.sspc ] && ok "the link is still a link" || fail "the link was replaced"
same real/old.sspc ref.sspc "the link's target holds the output"
ln -s real/new.sspc dangling.sspc
check 0 "compress onto a dangling link" "$sspc" compress x.ply -o dangling.sspc -q
[ -L dangling.sspc ] && same real/new.sspc ref.sspc "a dangling link's target is created" || fail "dangling link replaced"
[ "$(ls real)" = "$(printf 'new.sspc\nold.sspc')" ] || fail "temporary files beside the link's target: $(ls real)"

# Pipes end to end, for PLY, XYZ and LAS input: the same points as the file
# commands, byte for byte; /dev/stdin (a pipe) as an input name too.
for f in ply xyz las; do
  "$sspc" compress "x.$f" -o "file-$f.sspc" -q && "$sspc" decompress "file-$f.sspc" -o "file-$f.ply" -q
  cat "x.$f" | "$sspc" compress - -o - -q | "$sspc" decompress - -o "pipe-$f.ply" -q
  status=("${PIPESTATUS[@]}")
  [ "${status[*]}" = "0 0 0" ] || fail "cat x.$f | compress - -o - | decompress - -o pipe-$f.ply: exit ${status[*]}"
  same "pipe-$f.ply" "file-$f.ply" "cat x.$f | compress - -o - | decompress - gives the file commands' points"
done
cat x.ply | "$sspc" compress /dev/stdin -o stdin.sspc -q && "$sspc" decompress stdin.sspc -o stdin.ply -q
same stdin.ply file-ply.ply "compress /dev/stdin from a pipe"
check 0 "info of a piped compress names its source stdin" "$sspc" info stdin.sspc
grep -q "stdin" out || fail "info does not name the source stdin"
cat x.ply | "$sspc" convert - - -q --format xyz > conv.xyz
"$sspc" convert x.ply conv-file.xyz -q
same conv.xyz conv-file.xyz "convert - - --format xyz equals the file conversion"
check 1 "compress of an empty stdin" "$sspc" compress - -o empty.sspc < /dev/null
says "stdin" "the empty stdin's error names stdin"; [ -e empty.sspc ] && fail "empty stdin left empty.sspc"

# A reader that goes away: exit 1 on the broken pipe, not a kill by SIGPIPE.
"$sspc" decompress ref.sspc -o - 2> "$work/err" | head -c 10 > /dev/null
status=("${PIPESTATUS[@]}")
[ "${status[0]}" -eq 1 ] && ok "decompress into a closed pipe exits 1" || fail "closed pipe: exit ${status[0]}"
says "Broken pipe" "closed pipe message"

# Default names: IN.ply -> IN.sspc -> IN.ply, refusing to overwrite.
mkdir -p d && cp x.ply d/scan.ply
check 0 "compress d/scan.ply (no -o)" "$sspc" compress d/scan.ply -q
[ -f d/scan.sspc ] && ok "compress d/scan.ply writes d/scan.sspc" || fail "no d/scan.sspc"
check 2 "decompress d/scan.sspc: d/scan.ply exists" "$sspc" decompress d/scan.sspc
says "d/scan.ply: exists; use -f to overwrite it" "default-name refusal"
same d/scan.ply x.ply "the refused default name is untouched"
check 0 "decompress d/scan.sspc -f" "$sspc" decompress d/scan.sspc -f -q
same d/scan.ply ref.ply "decompress d/scan.sspc writes d/scan.ply"
check 2 "compress again without -f" "$sspc" compress d/scan.ply
says "d/scan.sspc: exists; use -f to overwrite it" "second compress refusal"
check 2 "decompress of a name without .sspc, no -o" "$sspc" decompress x.ply
says "no .sspc extension" "underivable name"
check 2 "compress of two inputs, no -o" "$sspc" compress x.ply x.las
says "give -o OUT.sspc" "several inputs need -o"

# XYZ columns chosen on the command line: a file whose first numbers are
# not x y z (an index, then z, x, y) reads as the plain file does.
awk 'NR > 0 { printf "%d %s %s %s\n", NR, $3, $1, $2 }' x.xyz > shuffled.txt
check 0 "convert --columns 2,3,1 of shuffled columns" "$sspc" convert shuffled.txt cols.xyz --columns 2,3,1 -q
same cols.xyz x.xyz "--columns reads the shuffled file as the plain one"
check 0 "compress --columns 2,3,1" "$sspc" compress shuffled.txt -o cols.sspc --columns 2,3,1 -q
"$sspc" decompress cols.sspc -o cols.ply -q && "$sspc" compress x.xyz -o plain.sspc -q && "$sspc" decompress plain.sspc -o plain.ply -q
same cols.ply plain.ply "compress --columns decodes to the plain file's points"
check 2 "--columns with two indices" "$sspc" convert shuffled.txt bad.xyz --columns 1,2
says "give 3 (x,y,z) or 6" "--columns count"; [ -e bad.xyz ] && fail "a refused --columns left bad.xyz"
check 1 "--columns past the line's columns" "$sspc" convert shuffled.txt bad.xyz --columns 1,2,7
[ -e bad.xyz ] && fail "a failed --columns read left bad.xyz"

# A float PLY converts to text in a float's digits, which read back to the
# same floats; the same points from doubles keep a double's.
printf 'ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0.1 0.2 0.3\n1.25 -7.1 1e-3\n' > f32.ply
check 0 "convert a float PLY to XYZ" "$sspc" convert f32.ply f32.xyz -q
[ "$(head -1 f32.xyz)" = "0.1 0.2 0.3" ] && ok "float PLY to XYZ prints 0.1 0.2 0.3" || fail "float PLY to XYZ: $(head -1 f32.xyz)"
"$sspc" convert f32.xyz f32-back.ply -q && "$sspc" convert f32-back.ply f32-again.xyz -q
same f32-again.xyz f32.xyz "a float PLY's text reads back to the same values"
sed 's/property float/property double/' f32.ply > f64.ply
check 0 "convert a double PLY to XYZ" "$sspc" convert f64.ply f64.xyz -q
[ "$(head -1 f64.xyz)" = "0.1 0.2 0.3" ] && ok "double PLY keeps the shortest double digits" || fail "double PLY to XYZ: $(head -1 f64.xyz)"

[ -z "$(ls -A "$TMPDIR")" ] || fail "temporary files left in TMPDIR: $(ls -A "$TMPDIR")"
[ -z "$(ls -A | grep -e partial -e sspc-stdin -e sspc-buckets)" ] || fail "temporary files left: $(ls -A)"
[ "$failures" -eq 0 ] && echo "all passed" || { echo "$failures failure(s)"; exit 1; }
