# Shared by the end-to-end shell tests of mcpl: source it after setting $out (the folder for the
# logs). check NAME EXIT PATTERN -- COMMAND... runs the command and wants that exit code and, if
# PATTERN is not empty, a line of its output matching it; finish prints "N passed, N failed".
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
