# Shared by the end-to-end shell tests of mcpl: source it, then (for the usual arguments)
# call cli_args "$@". check NAME EXIT PATTERN -- COMMAND... runs the command and wants that
# exit code and, if PATTERN is not empty, a line of its output matching it; finish prints
# "N passed, N failed".
set -u
# cli_args MCPL SOURCE_DIR OUTDIR (or MCPL OUTDIR): sets $mcpl, $src and $out, and empties $out
# (the folder for the logs).
cli_args() {
  mcpl=$1
  if [ $# -ge 3 ]; then src=$2; out=$3; else out=$2; fi
  rm -rf "$out"
  mkdir -p "$out"
}
pass=0
fail=0
ok() { echo "ok   $1"; pass=$((pass + 1)); }
bad() { echo "FAIL $1"; fail=$((fail + 1)); }
check() {
  local name=$1 want=$2 pattern=$3
  shift 4
  local log="$out/$name.log"
  "$@" >"$log" 2>&1
  local got=$?
  if [ "$got" -ne "$want" ]; then
    bad "$name: exit $got, expected $want"; sed 's/^/    /' "$log" | head -20; return
  fi
  if [ -n "$pattern" ] && ! grep -Eq -- "$pattern" "$log"; then
    bad "$name: output lacks /$pattern/"; sed 's/^/    /' "$log" | head -20; return
  fi
  ok "$name"
}
exists() { if [ -s "$1" ]; then ok "exists $1"; else bad "missing $1"; fi; }
finish() {
  echo "$pass passed, $fail failed"
  [ "$fail" -eq 0 ]
}
