# Sourced by the bench scripts. timed LOG cmd...: runs cmd under GNU time
# (pinned with $pin when set), its stderr kept in LOG.err; prints
# "seconds peak_kib". Exits the script, showing that stderr, if cmd fails.
timed() {
  local log="$1"; shift
  /usr/bin/time -v -o "$log" ${pin:-} "$@" >/dev/null 2>"$log.err" || { cat "$log.err" >&2; exit 1; }
  awk -F': ' '/Elapsed \(wall clock\)/{n=split($2,t,":"); s=(n==3)?t[1]*3600+t[2]*60+t[3]:t[1]*60+t[2]}
              /Maximum resident set size/{m=$2} END{printf "%.3f %d\n", s, m}' "$log"
}
